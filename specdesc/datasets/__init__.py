"""Datasets. For now: locating and unpacking the benchmark archives."""

from .archive import benchmark_dir, data_root

__all__ = ["benchmark_dir", "data_root"]
