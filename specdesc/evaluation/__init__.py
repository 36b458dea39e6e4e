"""Evaluation on feature matrices and labels: distances, retrieval metrics, classification."""

from .classification import cross_validate, make_classifier, paired_ttest
from .distances import pairwise_distances
from .retrieval import METRIC_NAMES, retrieval_metrics

__all__ = ["METRIC_NAMES", "cross_validate", "make_classifier", "paired_ttest", "pairwise_distances",
           "retrieval_metrics"]
