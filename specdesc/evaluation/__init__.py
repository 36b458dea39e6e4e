"""Evaluation on feature matrices and labels: distances, retrieval metrics, classification."""

from .distances import pairwise_distances
from .retrieval import METRIC_NAMES, retrieval_metrics

__all__ = ["METRIC_NAMES", "pairwise_distances", "retrieval_metrics"]
