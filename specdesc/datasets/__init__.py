"""Datasets: a registry of loaders yielding (name, label, path) records, meshes loaded on demand."""

from .archive import benchmark_dir, data_root
from .base import DATASETS, Dataset, ShapeRecord, build_dataset, register_dataset
from . import benchmarks, folder, synthetic  # noqa: F401  (registration)
from .benchmarks import MCGILL_CLASSES, SHREC07, TOSCA, McGill, SHREC07McGill
from .folder import FolderDataset
from .synthetic import Synthetic

__all__ = ["DATASETS", "Dataset", "FolderDataset", "MCGILL_CLASSES", "McGill", "SHREC07", "SHREC07McGill",
           "ShapeRecord", "Synthetic", "TOSCA",
           "benchmark_dir", "build_dataset", "data_root", "register_dataset"]
