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
    """``$SPECDESC_CACHE/spectra`` if set, else ``~/.cache/specdesc/spectra``."""
    return cache_root() / "spectra"


def spectrum_key(mesh_fingerprint: str, operator: str, params: dict[str, Any], extra: dict[str, Any] | None = None) -> str:
    return store_key(CACHE_VERSION, mesh=mesh_fingerprint, op=operator, params=params, extra=extra or {})


class SpectrumCache:
    """A directory of cached spectra.

    Parameters
    ----------
    root : path, optional
        Default :func:`default_cache_dir`.
    keep_vectors : bool, default True
        Store eigenvectors (and the mass) with the eigenvalues. False keeps eigenvalues only (what the
        batch pipeline does for transformed shapes, whose features are cached instead): a spectrum read
        back from such an entry has ``mass=None``, and a later request for eigenvectors of that shape is
        a miss, and solves again.
    """

    def __init__(self, root: str | os.PathLike | None = None, *, keep_vectors: bool = True,
                 dataset: str | None = None):
        self.root = Path(root) if root is not None else default_cache_dir()
        self.keep_vectors = bool(keep_vectors)
        self.dataset = dataset  # recorded in the entries it writes (``specdesc cache`` shows them by dataset)
        self._store = NpzStore(self.root, "spectrum")

    def path(self, key: str) -> Path:
        return self._store.path(key)

    def load(self, key: str, n_nonzero: int | None = None, k: int | None = None,
             vectors: bool | int = False, *, quiet: bool = False) -> Spectrum | None:
        """The cached spectrum for ``key`` if it holds enough eigenpairs, else None.

        The request is as for :func:`~specdesc.spectrum.record.wanted`; the result is truncated to
        what was asked.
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
                area_mass=bool(meta.get("area_mass", True)),
            )

        return self._store.read(key, reader, quiet=quiet)

    def store(self, key: str, spec: Spectrum) -> None:
        """Write ``spec`` (without its eigenvectors unless :attr:`keep_vectors`) unless the cached entry
        already holds at least as much."""
        if not self.keep_vectors and spec.evecs is not None:
            spec = replace(spec, evecs=None)
        n_vec = spec.n_vectors - spec.n_components if spec.n_vectors else False
        if self.load(key, k=spec.k, vectors=n_vec, quiet=True) is not None:
            return
        meta = {
            "k": spec.k, "n_vectors": spec.n_vectors, "n_components": spec.n_components, "area": spec.area,
            "volume": spec.volume, "n_verts": spec.n_verts, "operator": spec.operator, "params": spec.params,
            "source": spec.source, "cleaning": spec.cleaning, "area_mass": spec.area_mass, "dataset": self.dataset,
        }
        # without eigenvectors a transformed shape's entry keeps no mass either: only descriptors that read
        # eigenvectors read it, and it was 8 bytes a vertex, nearly all of such an entry (43 MB of a TOSCA cell)
        arrays = {"evals": spec.evals} if (not self.keep_vectors or spec.mass is None) else {"evals": spec.evals,
                                                                                            "mass": spec.mass}
        if spec.evecs is not None:
            arrays["evecs"] = spec.evecs
        self._store.write(key, meta, **arrays)

    def clear(self) -> int:
        """Delete every entry; returns how many were removed."""
        return self._store.clear()
