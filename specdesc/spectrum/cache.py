"""On-disk spectrum cache.

An entry is named by a key: the SHA-256 of the input mesh's arrays, the operator, its parameters
(defaults filled in) and the cleaning settings, not ``k``. It holds the largest spectrum computed
so far for that key; a request for fewer eigenvalues, or for fewer or no eigenvectors, is served
from it. Entries live in a :class:`~specdesc.store.NpzStore` (atomic writes, corrupt entries
ignored and recomputed), the same store as the perturbed meshes'.
"""

from __future__ import annotations

import os
from pathlib import Path
from dataclasses import replace
from typing import Any

import numpy as np

from ..store import NpzStore, cache_root, store_key
from .record import Spectrum, wanted

#: bump when the meaning of a cached spectrum changes (solver, cleaning, operator conventions)
CACHE_VERSION = 3  # 3: cleaning welds coincident vertices


def default_cache_dir() -> Path:
    """``$SPECDESC_CACHE/spectra`` if set, else ``~/.cache/specdesc/spectra``.

    That is ``spectra/`` under :func:`specdesc.store.cache_root` (so ``$XDG_CACHE_HOME/specdesc/spectra``
    where ``XDG_CACHE_HOME`` is set); the folder is not created here.

    Returns
    -------
    pathlib.Path
        The default folder of the spectrum cache (``cache=True``).

    Examples
    --------
    >>> import os
    >>> from unittest import mock
    >>> with mock.patch.dict(os.environ, {"SPECDESC_CACHE": "/data/specdesc-cache"}):
    ...     print(default_cache_dir().as_posix())
    /data/specdesc-cache/spectra
    """
    return cache_root() / "spectra"


def spectrum_key(mesh_fingerprint: str, operator: str, params: dict[str, Any], extra: dict[str, Any] | None = None) -> str:
    return store_key(CACHE_VERSION, mesh=mesh_fingerprint, op=operator, params=params, extra=extra or {})


class SpectrumCache:
    """A directory of cached spectra.

    Parameters
    ----------
    root : str or os.PathLike, optional
        The cache's folder. Default :func:`default_cache_dir`.
    keep_vectors : bool, default True
        Store eigenvectors (and the mass) with the eigenvalues. False keeps eigenvalues only (what the
        batch pipeline does for transformed shapes, whose features are cached instead): a spectrum read
        back from such an entry has ``mass=None``, and a later request for eigenvectors of that shape is
        a miss, and solves again.
    dataset : str, optional
        A dataset name recorded in the entries this cache writes (``specdesc cache`` lists entries by
        dataset); it is not part of the key.

    Examples
    --------
    >>> import tempfile
    >>> import specdesc
    >>> from specdesc.mesh.shapes import icosphere
    >>> with tempfile.TemporaryDirectory() as d:
    ...     cache = SpectrumCache(d)
    ...     first = specdesc.compute_spectrum(icosphere(1), k=6, cache=cache)   # solved, then stored
    ...     again = specdesc.compute_spectrum(icosphere(1), k=4, cache=cache)   # served from the entry
    ...     print(again.k, np.array_equal(again.evals, first.evals[:4]), len(list(Path(d).rglob("*.npz"))))
    4 True 1
    """

    def __init__(self, root: str | os.PathLike | None = None, *, keep_vectors: bool = True,
                 dataset: str | None = None):
        self.root = Path(root) if root is not None else default_cache_dir()
        self.keep_vectors = bool(keep_vectors)
        self.dataset = dataset  # recorded in the entries it writes (``specdesc cache`` shows them by dataset)
        self._store = NpzStore(self.root, "spectrum")

    def path(self, key: str) -> Path:
        """The file of the entry ``key`` (whether or not it exists).

        Parameters
        ----------
        key : str
            A spectrum key (the SHA-256 of the mesh, operator, parameters and cleaning settings).

        Returns
        -------
        pathlib.Path
            ``root / key[:2] / f"{key}.npz"``.

        Examples
        --------
        >>> SpectrumCache("/tmp/spectra").path("ab12cd").as_posix()
        '/tmp/spectra/ab/ab12cd.npz'
        """
        return self._store.path(key)

    def load(self, key: str, n_nonzero: int | None = None, k: int | None = None,
             vectors: bool | int = False, *, quiet: bool = False) -> Spectrum | None:
        """The cached spectrum for ``key`` if it holds enough eigenpairs, else None.

        The request is as for :func:`~specdesc.spectrum.record.wanted`; the result is truncated to
        what was asked. Give ``k`` or ``n_nonzero`` (with neither, the entry cannot be read and is
        treated as unreadable).

        Parameters
        ----------
        key : str
            The spectrum key.
        n_nonzero : int, optional
            Eigenvalues wanted after the zero modes (one per connected component).
        k : int, optional
            Eigenvalues wanted in all, zero modes included; takes precedence over ``n_nonzero``.
        vectors : bool or int, default False
            Eigenvectors wanted: none (False), one per eigenvalue (True), or an int of nonzero ones
            (the zero modes' come along).
        quiet : bool, default False
            Do not log an unreadable entry.

        Returns
        -------
        Spectrum or None
            The cached spectrum cut to ``k`` eigenvalues and the eigenvectors asked; None when there is
            no readable entry or it holds fewer eigenvalues or eigenvectors than asked.

        Examples
        --------
        >>> import tempfile
        >>> from specdesc.mesh.shapes import icosphere
        >>> import specdesc
        >>> spec = specdesc.compute_spectrum(icosphere(1), k=6, vectors=True, cache=False)
        >>> with tempfile.TemporaryDirectory() as d:
        ...     cache = SpectrumCache(d)
        ...     cache.store("ab12", spec)
        ...     print(cache.load("ab12", n_nonzero=3, vectors=2))
        ...     print(cache.load("ab12", k=7))  # more than the entry holds: a miss
        Spectrum(cotangent, k=4, n_vectors=3, n_components=1, n_verts=42, source='icosphere1')
        None
        """

        def reader(meta: dict, z) -> Spectrum | None:
            n_comp = int(meta["n_components"])
            want_k, want_v = wanted(n_comp, k, n_nonzero, vectors)
            if want_k > int(meta["k"]) or want_v > int(meta["n_vectors"]):
                return None
            evals = np.array(z["evals"][:want_k])
            evecs = np.array(z["evecs"][:, :want_v]) if want_v else None
            mass = np.array(z["mass"]) if "mass" in z.files else None  # None: an eigenvalues-only entry
            if evals.shape != (want_k,) or (evecs is not None and evecs.shape != (int(meta["n_verts"]), want_v)):
                raise ValueError("array shapes do not match the metadata")
            return Spectrum(
                evals=evals, evecs=evecs, mass=mass, n_components=n_comp, area=float(meta["area"]),
                volume=float(meta["volume"]), n_verts=int(meta["n_verts"]), operator=meta["operator"],
                params=meta["params"], source=meta.get("source"), cleaning=meta.get("cleaning", {}),
                area_mass=bool(meta.get("area_mass", True)), dim=int(meta.get("dim", 2)),
            )

        return self._store.read(key, reader, quiet=quiet)

    def store(self, key: str, spec: Spectrum) -> None:
        """Write ``spec`` (without its eigenvectors unless :attr:`keep_vectors`) unless the cached entry
        already holds at least as much.

        Otherwise the entry is replaced by ``spec`` (atomically; an unwritable folder is logged, not
        raised).

        Parameters
        ----------
        key : str
            The spectrum key.
        spec : Spectrum
            The spectrum to store.

        Examples
        --------
        >>> import tempfile
        >>> from specdesc.mesh.shapes import icosphere
        >>> import specdesc
        >>> spec = specdesc.compute_spectrum(icosphere(1), k=6, vectors=True, cache=False)
        >>> with tempfile.TemporaryDirectory() as d:
        ...     cache = SpectrumCache(d, keep_vectors=False)
        ...     cache.store("ab12", spec)
        ...     back = cache.load("ab12", k=6)
        ...     print(back.k, back.evecs, back.mass)
        6 None None
        """
        if not self.keep_vectors and spec.evecs is not None:
            spec = replace(spec, evecs=None)
        n_vec = spec.n_vectors - spec.n_components if spec.n_vectors else False
        if self.load(key, k=spec.k, vectors=n_vec, quiet=True) is not None:
            return
        meta = {
            "k": spec.k, "n_vectors": spec.n_vectors, "n_components": spec.n_components, "area": spec.area,
            "volume": spec.volume, "n_verts": spec.n_verts, "operator": spec.operator, "params": spec.params,
            "source": spec.source, "cleaning": spec.cleaning, "area_mass": spec.area_mass, "dim": spec.dim,
            "dataset": self.dataset,
        }
        # without eigenvectors a transformed shape's entry keeps no mass either: only descriptors that read
        # eigenvectors read it, and it was 8 bytes a vertex, nearly all of such an entry (43 MB of a TOSCA cell)
        arrays = {"evals": spec.evals} if (not self.keep_vectors or spec.mass is None) else {"evals": spec.evals,
                                                                                            "mass": spec.mass}
        if spec.evecs is not None:
            arrays["evecs"] = spec.evecs
        self._store.write(key, meta, **arrays)

    def clear(self) -> int:
        """Delete every entry; returns how many were removed.

        Returns
        -------
        int
            How many entry files were deleted.

        Examples
        --------
        >>> import tempfile
        >>> import specdesc
        >>> from specdesc.mesh.shapes import icosphere
        >>> with tempfile.TemporaryDirectory() as d:
        ...     cache = SpectrumCache(d)
        ...     _ = specdesc.compute_spectrum(icosphere(1), k=4, cache=cache)
        ...     print(cache.clear(), cache.clear())
        1 0
        """
        return self._store.clear()
