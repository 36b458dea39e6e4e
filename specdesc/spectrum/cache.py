"""On-disk spectrum cache.

An entry is one ``.npz`` file named by a key: the SHA-256 of the input mesh's arrays, the operator,
its parameters and the cleaning settings (not ``k``). It holds the largest spectrum computed so
far for that key; a request for fewer eigenvalues, or for no eigenvectors, is served from it.
Writes go to a temporary file in the same directory and are renamed into place, so an interrupted
run never leaves a half-written entry; an unreadable entry is ignored and recomputed.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from pathlib import Path
from typing import Any

import numpy as np

from .._cachedir import atomic_savez, cache_root
from .record import Spectrum, wanted

log = logging.getLogger(__name__)

#: bump when the meaning of a cached spectrum changes (solver, cleaning, operator conventions)
CACHE_VERSION = 2


def default_cache_dir() -> Path:
    """``$SPECDESC_CACHE/spectra`` if set, else ``~/.cache/specdesc/spectra``."""
    return cache_root() / "spectra"


def spectrum_key(mesh_fingerprint: str, operator: str, params: dict[str, Any], extra: dict[str, Any] | None = None) -> str:
    blob = json.dumps(
        {"v": CACHE_VERSION, "mesh": mesh_fingerprint, "op": operator, "params": params, "extra": extra or {}},
        sort_keys=True,
        default=repr,
    )
    return hashlib.sha256(blob.encode()).hexdigest()


class SpectrumCache:
    """A directory of cached spectra.

    Parameters
    ----------
    root : path, optional
        Default :func:`default_cache_dir`.
    """

    def __init__(self, root: str | os.PathLike | None = None):
        self.root = Path(root) if root is not None else default_cache_dir()

    def path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.npz"

    def load(self, key: str, n_nonzero: int | None = None, k: int | None = None,
             vectors: bool | int = False) -> Spectrum | None:
        """The cached spectrum for ``key`` if it holds enough eigenpairs, else None.

        The request is as for :func:`~specdesc.spectrum.record.wanted`; the result is truncated to
        what was asked.
        """
        p = self.path(key)
        if not p.exists():
            return None
        try:
            with np.load(p, allow_pickle=False) as z:
                meta = json.loads(str(z["meta"]))
                if meta.get("key") != key:
                    raise ValueError("key mismatch")
                n_comp = int(meta["n_components"])
                want_k, want_v = wanted(n_comp, k, n_nonzero, vectors)
                if want_k > int(meta["k"]) or want_v > int(meta["n_vectors"]):
                    return None
                evals = np.array(z["evals"][:want_k])
                evecs = np.array(z["evecs"][:, :want_v]) if want_v else None
                mass = np.array(z["mass"])
            if evals.shape != (want_k,) or (evecs is not None and evecs.shape != (len(mass), want_v)):
                raise ValueError("array shapes do not match the metadata")
        except Exception as exc:  # corrupt or foreign file: recompute
            log.warning("ignoring unreadable spectrum cache entry %s: %s", p, exc)
            return None
        return Spectrum(
            evals=evals,
            evecs=evecs,
            mass=mass,
            n_components=n_comp,
            area=float(meta["area"]),
            volume=float(meta["volume"]),
            n_verts=int(meta["n_verts"]),
            operator=meta["operator"],
            params=meta["params"],
            source=meta.get("source"),
            cleaning=meta.get("cleaning", {}),
        )

    def store(self, key: str, spec: Spectrum) -> None:
        """Write ``spec`` unless the cached entry already holds at least as much."""
        p = self.path(key)
        if self.load(key, k=spec.k, vectors=spec.n_vectors - spec.n_components if spec.n_vectors else False) is not None:
            return
        meta = {
            "key": key,
            "k": spec.k,
            "n_vectors": spec.n_vectors,
            "n_components": spec.n_components,
            "area": spec.area,
            "volume": spec.volume,
            "n_verts": spec.n_verts,
            "operator": spec.operator,
            "params": spec.params,
            "source": spec.source,
            "cleaning": spec.cleaning,
        }
        arrays = {"evals": spec.evals, "mass": spec.mass, "meta": np.array(json.dumps(meta, default=repr))}
        if spec.evecs is not None:
            arrays["evecs"] = spec.evecs
        atomic_savez(p, **arrays)

    def clear(self) -> int:
        """Delete every entry; returns how many were removed."""
        n = 0
        for f in self.root.glob("*/*.npz"):
            f.unlink()
            n += 1
        return n
