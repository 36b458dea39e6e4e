"""Dataset records and the dataset registry.

A dataset yields :class:`ShapeRecord` objects ``(name, label, path)`` and loads one shape (a mesh or
a point cloud) at a time on demand (:meth:`Dataset.load`); it never holds every shape in memory.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh
from ..mesh.io import read_shape
from ..mesh.pointcloud import PointCloud
from ..registry import Registry
from ..store import file_digest, store_key

DATASETS = Registry("dataset", entry_point_group="specdesc.datasets")


def register_dataset(name: str):
    """Class decorator: register a :class:`Dataset` subclass under ``name``."""
    return DATASETS.register(name)


@dataclass(frozen=True)
class ShapeRecord:
    """One shape of a dataset: its name, class label and file (None for generated shapes)."""

    name: str
    label: str
    path: str | None = None
    spec: tuple = ()  # how a generated shape is made (generator arguments), else empty


class Dataset:
    """Base class: subclasses build ``self._records`` and may override :meth:`load`."""

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    label: ClassVar[str] = ""  # how reports name it (default: the registry name)
    reference: ClassVar[str] = ""
    #: what its shapes are ("mesh" or "pointcloud"), when every one is the same; None: not known before
    #: they are read (a folder may hold either)
    kind: str | None = None

    def __init__(self):
        self._records: list[ShapeRecord] = []

    def records(self) -> list[ShapeRecord]:
        return list(self._records)

    def __len__(self) -> int:
        return len(self._records)

    def __iter__(self):
        return iter(self._records)

    @property
    def labels(self) -> np.ndarray:
        return np.array([r.label for r in self._records])

    @property
    def classes(self) -> list[str]:
        """Class names in order of first appearance."""
        return list(dict.fromkeys(r.label for r in self._records))

    def keep_classes(self, classes) -> None:
        """Keep only the shapes of ``classes`` (None keeps all), in dataset order.

        Every registered dataset takes this as its ``classes`` parameter (Hydra:
        ``dataset.params.classes=[ant,hand]``). An unknown name is an error listing the classes.
        """
        if classes is None:
            return
        wanted = [classes] if isinstance(classes, str) else list(classes)
        known = self.classes
        unknown = [c for c in wanted if c not in known]
        if unknown or not wanted:
            raise SpecdescError(f"dataset {self.name or type(self).__name__!r} has no class "
                                f"{', '.join(map(repr, unknown)) or '(none given)'}; its classes: {', '.join(known)}")
        keep = set(wanted)
        self._records = [r for r in self._records if r.label in keep]

    def load(self, record: ShapeRecord) -> Mesh | PointCloud:
        """The shape of one record, read from its file (:func:`specdesc.read_shape`: a mesh, or a point
        cloud when the file has no faces)."""
        if record.path is None:
            raise SpecdescError(f"record {record.name!r} has no file and {type(self).__name__} cannot generate it")
        return read_shape(record.path)

    def content_key(self, record: ShapeRecord) -> str | None:
        """A key for the shape :meth:`load` gives for ``record``, known without reading it (the feature
        cache's key): the SHA-256 of its file's bytes. None, meaning "not known, do not cache", for a record
        without a file and for a subclass that overrides :meth:`load` without overriding this too."""
        if record.path is None or type(self).load is not Dataset.load:
            return None
        return store_key(1, file=file_digest(record.path))

    def subset(self, n_per_class: int | None = None, classes: list[str] | None = None) -> "Dataset":
        """A view with at most ``n_per_class`` shapes of each of ``classes`` (all by default)."""
        out = _Subset(self)
        out._records = list(self._records)
        out.keep_classes(classes)
        kept, out._records = out._records, []
        counts: dict[str, int] = {}
        for r in kept:
            if n_per_class is not None and counts.get(r.label, 0) >= n_per_class:
                continue
            counts[r.label] = counts.get(r.label, 0) + 1
            out._records.append(r)
        return out

    def summary(self) -> dict[str, Any]:
        return {"name": self.name, "n_shapes": len(self), "classes": {c: int(np.sum(self.labels == c)) for c in self.classes}}

    def __repr__(self) -> str:
        return f"{type(self).__name__}({len(self)} shapes, {len(self.classes)} classes)"


class _Subset(Dataset):
    def __init__(self, parent: Dataset):
        super().__init__()
        self.parent = parent
        self.name = parent.name

    def load(self, record: ShapeRecord) -> Mesh | PointCloud:
        return self.parent.load(record)

    def content_key(self, record: ShapeRecord) -> str | None:
        return self.parent.content_key(record)


def build_dataset(name: str, **params) -> Dataset:
    """The dataset registered as ``name``, built from keyword parameters (checked by the registry)."""
    return DATASETS.build(name, **params)
