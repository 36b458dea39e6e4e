"""Evaluation on feature matrices and labels: distances, retrieval metrics, classification."""

from .classification import corrected_resampled_t, cross_validate, holm, make_classifier, paired_ttest
from .distances import check_distance, pairwise_distances
from .retrieval import (
    METRIC_NAMES,
    RECALL_LEVELS,
    cross_retrieval_metrics,
    evaluate_cross_retrieval,
    evaluate_retrieval,
    retrieval_metrics,
)

__all__ = ["METRIC_NAMES", "RECALL_LEVELS", "check_distance", "cross_retrieval_metrics", "cross_validate", "evaluate_cross_retrieval",
           "evaluate_retrieval", "holm", "corrected_resampled_t", "make_classifier", "paired_ttest", "pairwise_distances", "retrieval_metrics"]
