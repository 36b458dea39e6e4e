"""Evaluation on feature matrices and labels, or on feature sets: distances, retrieval metrics,
classification with paired comparisons, the SHREC'10 robustness measures, and the decisions the
experiments draw from them (a robustness claim's verdict, a default moved by tuning) as plain functions."""

from .classification import (check_folds, classify, compare, corrected_resampled_t, cross_validate, holm,
                             make_classifier, paired_ttest)
from .fitted import is_fold_features, vocabulary_split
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
from .robustness import (against_clean, benchmark_summary, cell_state, displacement, mean_over, output_size_verdict,
                         point_cloud_claim, triangulation_verdict, within_class_scale)
from .tuning import DefaultVerdict, choose_complete, propose_default

__all__ = ["METRIC_NAMES", "RECALL_LEVELS", "DefaultVerdict", "against_clean", "benchmark_summary", "bootstrap_ci", "cell_state",
           "check_distance", "check_folds", "choose_complete", "classify", "compare", "corrected_resampled_t",
           "cross_retrieval_metrics", "cross_validate", "displacement", "evaluate_cross_retrieval",
           "evaluate_retrieval", "holm", "make_classifier", "mean_over", "output_size_verdict", "paired_ttest",
           "pairwise_distances", "point_cloud_claim", "propose_default", "retrieval_metrics", "retrieve", "retrieve_across",
           "triangulation_verdict", "vocabulary_split", "within_class_scale", "is_fold_features"]
