"""Datasets: a registry of loaders yielding (name, label, path) records, meshes loaded on demand
(every module of this package is imported; each registers its datasets with :func:`register_dataset`)."""

from .._plugins import import_submodules
from .archive import benchmark_dir, data_root
from .base import DATASETS, Dataset, ShapeRecord, build_dataset, register_dataset

import_submodules(__name__, __path__)
from .representation import as_point_clouds  # noqa: E402
from .transformed import PerturbedDataset  # noqa: E402
from .benchmarks import MCGILL_CLASSES, SHREC07, TOSCA, McGill, SHREC07McGill
from .folder import FolderDataset
from .synthetic import Synthetic

__all__ = ["DATASETS", "Dataset", "FolderDataset", "MCGILL_CLASSES", "McGill", "PerturbedDataset", "SHREC07",
           "SHREC07McGill", "ShapeRecord", "Synthetic", "TOSCA", "as_point_clouds", "benchmark_dir", "build_dataset",
           "data_root", "register_dataset"]
