"""A dataset seen through a perturbation (a transformation, or sampling into point clouds), its
perturbed shapes cached on disk."""

from __future__ import annotations

from pathlib import Path

from ..mesh.core import Mesh
from ..mesh.pointcloud import PointCloud
from ..store import NpzStore, cache_root, store_key
from ..perturbations.base import PERTURBATIONS, perturb, shape_seed
from .base import Dataset, ShapeRecord

#: bump when a perturbation's meaning changes (2: remesh by quadric collapse, no longer isotropic remeshing)
MESH_CACHE_VERSION = 2


def default_mesh_cache_dir() -> Path:
    return cache_root() / "meshes"


class PerturbedDataset(Dataset):
    """``base`` with every mesh perturbed by ``perturbation`` (a registered name).

    Each shape gets its own seed, :func:`shape_seed` of ``seed`` and its name. Perturbed meshes are
    cached (``cache=True``: ``$SPECDESC_CACHE/meshes``; a path; or False) in the same kind of store
    as spectra, keyed by the input mesh's fingerprint, the perturbation, its parameters and the seed,
    when ``keep`` says so: by default for the transformations that cost much more to redo than to read
    and whose outputs are small (registered with ``keep=True``: remesh, 26-45 s on michael0's 52k
    vertices, and sampling, 5-8 s, both to fewer vertices; sample_points). The others are redone when a
    shape is read again: 0.2-2 s on michael0 (noise, shot noise, scale, local scale, holes, micro-holes,
    partial), 2-4 s for flips and topology, whose full-size outputs would add about 2.4 GB to the
    SHREC'10 benchmark's cache on TOSCA (keeping every transformed mesh took 9.9 GB). A rerun reads its
    features and needs none of them; ``keep=True`` keeps them anyway.

    The dataset is ``transformed``: the batch pipeline then keeps its shapes' eigenvalues in the
    spectrum cache, not their eigenvectors (their features are cached instead).

    Parameters
    ----------
    base : Dataset
        The dataset perturbed; its records are the records of this one (same names and labels).
    perturbation : str
        A registered perturbation (``specdesc.perturbations.PERTURBATIONS.names()``).
    params : dict, optional
        Its parameters; checked, and completed with its defaults, when the dataset is made.
    seed : int, default 0
        The run's seed; shape ``name`` is perturbed with ``shape_seed(seed, name)``.
    cache : bool or path, default True
        Where kept shapes are stored: True for ``$SPECDESC_CACHE/meshes``, a folder, or False (or None)
        for no store.
    keep : bool, optional
        Whether to store the perturbed shapes at all; default the perturbation's registered ``keep``.

    Attributes
    ----------
    name : str
        ``"<base name>+<perturbation>"``.
    kind : {"mesh", "pointcloud"} or None
        ``"pointcloud"`` for ``sample_points``, else the base's kind.
    params : dict
        Every parameter of the perturbation, defaults included.
    store : NpzStore or None
        The store of perturbed shapes; None when nothing is kept.

    Raises
    ------
    SpecdescError
        An unknown perturbation, or a parameter it does not have or of the wrong type.

    See Also
    --------
    specdesc.datasets.as_point_clouds : A dataset sampled into point clouds.

    Examples
    --------
    >>> from specdesc.datasets import Synthetic
    >>> ds = Synthetic(n_classes=2, per_class=3)
    >>> noisy = PerturbedDataset(ds, "noise", {"strength": 2}, seed=1, cache=False)
    >>> noisy, noisy.name, noisy.params
    (PerturbedDataset(6 shapes, 2 classes), 'synthetic+noise', {'level': None, 'strength': 2})
    >>> r = noisy.records()[0]
    >>> noisy.load(r) == noisy.load(r), noisy.load(r) == ds.load(r)  # the same draw each time; moved vertices
    (True, False)
    """

    #: its shapes are derived ones: their eigenvectors are not kept by default
    transformed = True

    def __init__(self, base: Dataset, perturbation: str, params: dict | None = None, *, seed: int = 0, cache=True,
                 keep: bool | None = None):
        super().__init__()
        self.base = base
        self.perturbation = perturbation
        self.params = PERTURBATIONS.resolve(perturbation, params or {})
        self.seed = int(seed)
        self.name = f"{base.name}+{perturbation}"
        #: what its shapes are: point clouds when the perturbation samples them, else the base's kind
        self.kind = "pointcloud" if perturbation == "sample_points" else getattr(base, "kind", None)
        self.keep = bool(PERTURBATIONS.meta(perturbation).get("keep", False)) if keep is None else bool(keep)
        root = None if cache is False or cache is None or not self.keep else (
            default_mesh_cache_dir() if cache is True else Path(cache))
        self.store = None if root is None else NpzStore(root, "perturbed-mesh")
        self._records = base.records()

    def content_key(self, record: ShapeRecord) -> str | None:
        """The base shape's key, the perturbation, its parameters and the shape's seed (None when the
        base's is not known).

        Parameters
        ----------
        record : ShapeRecord
            One of the dataset's records.

        Returns
        -------
        str or None
            A 64-character hex key, known without reading or perturbing the shape.

        Examples
        --------
        >>> from specdesc.datasets import Synthetic
        >>> ds = Synthetic(n_classes=2, per_class=3)
        >>> r = ds.records()[0]
        >>> a = PerturbedDataset(ds, "noise", {"strength": 2}, cache=False).content_key(r)
        >>> b = PerturbedDataset(ds, "noise", {"strength": 3}, cache=False).content_key(r)
        >>> len(a), a == b, a == ds.content_key(r)
        (64, False, False)
        """
        base = self.base.content_key(record)
        if base is None:
            return None
        return store_key(MESH_CACHE_VERSION, base=base, p=self.perturbation, params=self.params,
                         seed=shape_seed(self.seed, record.name))

    def load(self, record: ShapeRecord) -> Mesh | PointCloud:
        """The base's shape of ``record``, perturbed with the shape's own seed.

        With a store, a shape perturbed before (the same input mesh, perturbation, parameters and seed) is
        read back from it, and a new one is written to it.

        Parameters
        ----------
        record : ShapeRecord
            One of the dataset's records.

        Returns
        -------
        Mesh or PointCloud
            What the perturbation makes (a PointCloud for ``sample_points``).

        Raises
        ------
        SpecdescError
            The base cannot load the shape, or the perturbation refuses it.

        Examples
        --------
        >>> import tempfile
        >>> from specdesc.datasets import Synthetic
        >>> ds = Synthetic(n_classes=2, per_class=3)
        >>> tmp = tempfile.TemporaryDirectory()
        >>> clouds = PerturbedDataset(ds, "sample_points", {"n_points": 100}, cache=tmp.name)
        >>> first = clouds.load(clouds.records()[0])
        >>> first
        PointCloud(n_points=100, with normals, name='synthetic:capsule0 (100 uniform samples)')
        >>> len(list(Path(tmp.name).rglob("*.npz")))  # kept: sample_points registers keep=True
        1
        >>> clouds.load(clouds.records()[0]) == first  # read back from the store
        True
        >>> tmp.cleanup()
        """
        mesh = self.base.load(record)
        seed = shape_seed(self.seed, record.name)
        if self.store is None:
            return perturb(mesh, self.perturbation, seed=seed, **self.params)
        key = store_key(MESH_CACHE_VERSION, mesh=mesh.fingerprint(), p=self.perturbation, params=self.params, seed=seed)
        hit = self.store.read(key, lambda meta, z: _shape_from(z, meta.get("name", mesh.name)))
        if hit is not None:
            return hit
        out = perturb(mesh, self.perturbation, seed=seed, **self.params)
        self.store.write(key, {"perturbation": self.perturbation, "source": mesh.name, "name": out.name,
                               "dataset": self.name},
                         **_arrays_of(out))
        return out


def _arrays_of(shape: Mesh | PointCloud) -> dict:
    if isinstance(shape, PointCloud):
        return {"points": shape.points, **({} if shape.normals is None else {"normals": shape.normals})}
    return {"verts": shape.verts, "face_data": shape.face_data, "face_offsets": shape.face_offsets}


def _shape_from(z, name: str | None) -> Mesh | PointCloud:
    if "points" in z:
        return PointCloud._from_arrays(z["points"], z["normals"] if "normals" in z else None, name)
    return Mesh._from_csr(z["verts"], z["face_data"], z["face_offsets"], name)
