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
    """Class decorator: register a :class:`Dataset` subclass under ``name``.

    The class gets ``name`` as its class attribute ``name``, and :func:`build_dataset` (and Hydra's
    ``dataset=<name>``) builds it from its constructor's keyword parameters::

        @register_dataset("my_scans")
        class MyScans(Dataset):
            def __init__(self, root=None, classes=None):
                super().__init__()
                self._records = [...]  # ShapeRecord(name, label, path) per shape
                self.keep_classes(classes)

    Parameters
    ----------
    name : str
        The registry name: a non-empty lowercase string not yet taken by another object.

    Returns
    -------
    callable
        The decorator; it returns the class unchanged (but for ``name``).

    Raises
    ------
    SpecdescError
        When the class is decorated: ``name`` is not lowercase, or another object is registered under it.

    Examples
    --------
    >>> from specdesc.datasets import Synthetic
    >>> register_dataset("synthetic")(Synthetic) is Synthetic  # the same class again: nothing changes
    True
    >>> try:
    ...     register_dataset("synthetic")(type("Other", (Dataset,), {}))
    ... except SpecdescError as e:
    ...     print(str(e)[:49])
    a dataset named 'synthetic' is already registered
    """
    return DATASETS.register(name)


@dataclass(frozen=True)
class ShapeRecord:
    """One shape of a dataset: its name, class label and file (None for generated shapes).

    Records are small and picklable: a dataset holds them, and loads a record's shape only when asked
    (:meth:`Dataset.load`).

    Parameters
    ----------
    name : str
        Unique within its dataset: rows, failures and cached results are matched to shapes by name.
    label : str
        The class.
    path : str, optional
        The shape's file; None for a generated shape.
    spec : tuple, default ()
        How a generated shape is made (its generator's ``(argument, value)`` pairs); empty for a file.

    Examples
    --------
    >>> r = ShapeRecord("cat0.off", "cat", "/data/tosca_hires/cat0.off")
    >>> r.label, r.spec
    ('cat', ())
    >>> r == ShapeRecord("cat0.off", "cat", "/data/tosca_hires/cat0.off")
    True
    """

    name: str
    label: str
    path: str | None = None
    spec: tuple = ()  # how a generated shape is made (generator arguments), else empty


class Dataset:
    """Base class: subclasses build ``self._records`` and may override :meth:`load`.

    A dataset is a list of :class:`ShapeRecord` (``len``, iteration, :meth:`records`) whose shapes are
    read one at a time (:meth:`load`); it never holds every shape in memory. A subclass that overrides
    :meth:`load` should override :meth:`content_key` too, or its shapes' features are not cached.

    Attributes
    ----------
    name : str
        The registry name (set by :func:`register_dataset`; "" for an unregistered class).
    kind : {"mesh", "pointcloud"} or None
        What every shape is, when known before reading them.

    See Also
    --------
    build_dataset : A registered dataset by name.

    Examples
    --------
    >>> from specdesc.datasets import Synthetic
    >>> ds = Synthetic(n_classes=2, per_class=3)
    >>> ds
    Synthetic(6 shapes, 2 classes)
    >>> len(ds), ds.classes
    (6, ['capsule', 'spindle'])
    >>> [r.name for r in ds][:4]
    ['capsule0', 'capsule1', 'capsule2', 'spindle0']
    >>> ds.load(ds.records()[0])
    Mesh(n_verts=1202, n_faces=2400 triangles, name='synthetic:capsule0')
    """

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
        """The dataset's records, in dataset order.

        Returns
        -------
        list of ShapeRecord
            A new list (changing it does not change the dataset).

        Examples
        --------
        >>> from specdesc.datasets import Synthetic
        >>> recs = Synthetic(n_classes=2, per_class=3).records()
        >>> len(recs), recs[0].name, recs[0].label, recs[0].path
        (6, 'capsule0', 'capsule', None)
        """
        return list(self._records)

    def __len__(self) -> int:
        return len(self._records)

    def __iter__(self):
        return iter(self._records)

    @property
    def labels(self) -> np.ndarray:
        """(n_shapes,) str array: the class label of every record, in dataset order."""
        return np.array([r.label for r in self._records])

    @property
    def classes(self) -> list[str]:
        """Class names in order of first appearance."""
        return list(dict.fromkeys(r.label for r in self._records))

    def keep_classes(self, classes) -> None:
        """Keep only the shapes of ``classes`` (None keeps all), in dataset order.

        Every registered dataset takes this as its ``classes`` parameter (Hydra:
        ``dataset.params.classes=[ant,hand]``). An unknown name is an error listing the classes.
        The dataset is changed in place.

        Parameters
        ----------
        classes : str, list of str or None
            A class name, or several; None keeps every shape.

        Raises
        ------
        SpecdescError
            A class the dataset does not have, or an empty list; the message lists its classes.

        Examples
        --------
        >>> from specdesc.datasets import Synthetic
        >>> ds = Synthetic(n_classes=2, per_class=3)
        >>> ds.keep_classes("spindle")
        >>> [r.name for r in ds]
        ['spindle0', 'spindle1', 'spindle2']
        >>> try:
        ...     ds.keep_classes(["cone"])
        ... except SpecdescError as e:
        ...     print(e)
        dataset 'synthetic' has no class 'cone'; its classes: spindle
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
        cloud when the file has no faces).

        Parameters
        ----------
        record : ShapeRecord
            One of the dataset's records.

        Returns
        -------
        Mesh or PointCloud
            Named by the file's path.

        Raises
        ------
        SpecdescError
            The record has no file (and this class generates no shapes), or the file cannot be read.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> from specdesc import write_mesh
        >>> from specdesc.datasets import FolderDataset
        >>> from specdesc.mesh.shapes import icosphere
        >>> tmp = tempfile.TemporaryDirectory()
        >>> (pathlib.Path(tmp.name) / "ball").mkdir()
        >>> _ = write_mesh(icosphere(1), pathlib.Path(tmp.name) / "ball" / "a.off")
        >>> ds = FolderDataset(tmp.name)
        >>> ds.load(ds.records()[0])
        Mesh(n_verts=42, n_faces=80 triangles, name='.../ball/a.off')
        >>> tmp.cleanup()
        >>> try:
        ...     Dataset().load(ShapeRecord("blob0", "blob"))
        ... except SpecdescError as e:
        ...     print(e)
        record 'blob0' has no file and Dataset cannot generate it
        """
        if record.path is None:
            raise SpecdescError(f"record {record.name!r} has no file and {type(self).__name__} cannot generate it")
        return read_shape(record.path)

    def content_key(self, record: ShapeRecord) -> str | None:
        """A key for the shape :meth:`load` gives for ``record``, known without reading it (the feature
        cache's key): the SHA-256 of its file's bytes. None, meaning "not known, do not cache", for a record
        without a file and for a subclass that overrides :meth:`load` without overriding this too.

        Parameters
        ----------
        record : ShapeRecord
            One of the dataset's records.

        Returns
        -------
        str or None
            A 64-character hex key, the same for the same file contents wherever the file lies.

        Raises
        ------
        OSError
            The record's file cannot be read.

        Examples
        --------
        >>> import pathlib, tempfile
        >>> from specdesc import write_mesh
        >>> from specdesc.datasets import FolderDataset
        >>> from specdesc.mesh.shapes import icosphere
        >>> tmp = tempfile.TemporaryDirectory()
        >>> root = pathlib.Path(tmp.name)
        >>> for f in ("ball/a.off", "ball/b.off"):
        ...     (root / f).parent.mkdir(exist_ok=True)
        ...     _ = write_mesh(icosphere(1), root / f)
        >>> ds = FolderDataset(root)
        >>> a, b = (ds.content_key(r) for r in ds.records())
        >>> len(a), a == b  # two copies of one mesh: one key
        (64, True)
        >>> tmp.cleanup()
        >>> print(Dataset().content_key(ShapeRecord("blob0", "blob")))
        None
        """
        if record.path is None or type(self).load is not Dataset.load:
            return None
        return store_key(1, file=file_digest(record.path))

    def subset(self, n_per_class: int | None = None, classes: list[str] | None = None) -> "Dataset":
        """A view with at most ``n_per_class`` shapes of each of ``classes`` (all by default).

        The first shapes of each class are kept, in dataset order; the view loads its shapes (and keys
        them) as this dataset does, and this dataset is not changed.

        Parameters
        ----------
        n_per_class : int, optional
            At most this many shapes of each class; None keeps them all.
        classes : str or list of str, optional
            Keep only these classes (see :meth:`keep_classes`); None keeps every class.

        Returns
        -------
        Dataset
            The view, of the same ``name``.

        Raises
        ------
        SpecdescError
            A class the dataset does not have.

        Examples
        --------
        >>> from specdesc.datasets import Synthetic
        >>> ds = Synthetic(n_classes=3, per_class=3)
        >>> small = ds.subset(n_per_class=2, classes=["dumbbell", "capsule"])
        >>> [r.name for r in small]
        ['capsule0', 'capsule1', 'dumbbell0', 'dumbbell1']
        >>> len(ds), small.name
        (9, 'synthetic')
        """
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

    def select(self, names) -> "Dataset":
        """A view of the shapes ``names``, in dataset order (a training set, a held-out split).

        Parameters
        ----------
        names : iterable of str
            Record names of this dataset.

        Returns
        -------
        Dataset
            The view, of the same ``name`` and kind; it loads and keys its shapes as this dataset does.

        Raises
        ------
        SpecdescError
            A name that is not a record here (the first five named).

        Examples
        --------
        >>> from specdesc.datasets import Synthetic
        >>> ds = Synthetic(n_classes=2, per_class=3)
        >>> [r.name for r in ds.select(["spindle1", "capsule0"])]
        ['capsule0', 'spindle1']
        """
        want = {str(n) for n in names}
        records = self.records()
        missing = sorted(want - {r.name for r in records})
        if missing:
            raise SpecdescError(f"{self.name or 'the dataset'} has no shape {', '.join(missing[:5])}")
        out = _Subset(self)
        out._records = [r for r in records if r.name in want]
        return out

    def summary(self) -> dict[str, Any]:
        """The dataset's name, size and shapes per class, for logs and reports.

        Returns
        -------
        dict
            ``{"name": str, "n_shapes": int, "classes": {class: count}}``, classes in order of first
            appearance.

        Examples
        --------
        >>> from specdesc.datasets import Synthetic
        >>> Synthetic(n_classes=2, per_class=3).summary()
        {'name': 'synthetic', 'n_shapes': 6, 'classes': {'capsule': 3, 'spindle': 3}}
        """
        return {"name": self.name, "n_shapes": len(self), "classes": {c: int(np.sum(self.labels == c)) for c in self.classes}}

    def __repr__(self) -> str:
        return f"{type(self).__name__}({len(self)} shapes, {len(self.classes)} classes)"


class _Subset(Dataset):
    def __init__(self, parent: Dataset):
        super().__init__()
        self.parent = parent
        self.name = parent.name
        self.kind = getattr(parent, "kind", None)  # a view of point clouds is one too
        if hasattr(parent, "transformed"):
            self.transformed = parent.transformed

    def load(self, record: ShapeRecord) -> Mesh | PointCloud:
        return self.parent.load(record)

    def content_key(self, record: ShapeRecord) -> str | None:
        return self.parent.content_key(record)


def build_dataset(name: str, **params) -> Dataset:
    """The dataset registered as ``name``, built from keyword parameters (checked by the registry).

    Parameters
    ----------
    name : str
        A registered dataset (``DATASETS.names()``): ``synthetic``, ``folder``, ``tosca``, ...
    **params
        Its constructor's keyword parameters.

    Returns
    -------
    Dataset
        An instance of the registered class.

    Raises
    ------
    SpecdescError
        An unknown name (the message lists the known ones), a parameter the dataset does not have or of
        the wrong type, or whatever the dataset itself refuses (a missing data folder, say).

    Examples
    --------
    >>> build_dataset("synthetic", n_classes=2, per_class=3)
    Synthetic(6 shapes, 2 classes)
    >>> try:
    ...     build_dataset("synthetic", n_class=2)
    ... except SpecdescError as e:
    ...     print(str(e).split(";")[0])
    dataset 'synthetic' has no parameter n_class
    """
    return DATASETS.build(name, **params)
