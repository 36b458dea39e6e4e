"""Evaluation on feature matrices and labels, or on feature sets: distances, retrieval metrics,
classification with paired comparisons, and the SHREC'10 robustness measures."""

from .classification import (check_folds, classify, compare, corrected_resampled_t, cross_validate, holm,
                             make_classifier, paired_ttest)
from .distances import check_distance, pairwise_distances
from .retrieval import (
    METRIC_NAMES,
    RECALL_LEVELS,
    bootstrap_ci,
    cross_retrieval_metrics,
    evaluate_cross_retrieval,
    evaluate_retrieval,
    retrieval_metrics,
    retrieve,
    retrieve_across,
)
from .robustness import against_clean, displacement, within_class_scale

__all__ = ["METRIC_NAMES", "RECALL_LEVELS", "against_clean", "bootstrap_ci", "check_distance", "check_folds",
           "classify", "compare", "corrected_resampled_t", "cross_retrieval_metrics", "cross_validate", "displacement",
           "evaluate_cross_retrieval", "evaluate_retrieval", "holm", "make_classifier", "paired_ttest",
           "pairwise_distances", "retrieval_metrics", "retrieve", "retrieve_across", "within_class_scale"]
