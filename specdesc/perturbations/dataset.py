"""A dataset seen through a perturbation, with perturbed meshes cached on disk."""

from __future__ import annotations

import hashlib
import json
import logging
from pathlib import Path

import numpy as np

from .._cachedir import atomic_savez, cache_root
from ..datasets.base import Dataset, ShapeRecord
from ..mesh.core import Mesh
from . import perturb, perturbation_defaults, shape_seed

log = logging.getLogger(__name__)


def default_mesh_cache_dir() -> Path:
    return cache_root() / "meshes"


class PerturbedDataset(Dataset):
    """``base`` with every mesh perturbed by ``perturbation`` (a registered name).

    Each shape gets its own seed, :func:`shape_seed` of ``seed`` and its name. Perturbed meshes are
    cached (``cache=True``: ``$SPECDESC_CACHE/meshes``; a path; or False), keyed by the input
    mesh's fingerprint, the perturbation, its parameters and the seed; writes are atomic.
    """

    def __init__(self, base: Dataset, perturbation: str, params: dict | None = None, *, seed: int = 0, cache=True):
        super().__init__()
        self.base = base
        self.perturbation = perturbation
        self.params = {**perturbation_defaults(perturbation), **(params or {})}
        self.seed = int(seed)
        self.name = f"{base.name}+{perturbation}"
        self.cache_dir = None if cache is False or cache is None else (
            default_mesh_cache_dir() if cache is True else Path(cache))
        self._records = base.records()

    def load(self, record: ShapeRecord) -> Mesh:
        mesh = self.base.load(record)
        seed = shape_seed(self.seed, record.name)
        key = None
        if self.cache_dir is not None:
            blob = json.dumps({"mesh": mesh.fingerprint(), "p": self.perturbation, "params": self.params,
                               "seed": seed}, sort_keys=True, default=repr)
            key = hashlib.sha256(blob.encode()).hexdigest()
            hit = self._load_cached(key, mesh.name)
            if hit is not None:
                return hit
        out = perturb(mesh, self.perturbation, seed=seed, **self.params)
        if key is not None:
            self._store(key, out)
        return out

    def _path(self, key: str) -> Path:
        return self.cache_dir / key[:2] / f"{key}.npz"

    def _load_cached(self, key: str, name: str | None) -> Mesh | None:
        p = self._path(key)
        if not p.exists():
            return None
        try:
            with np.load(p, allow_pickle=False) as z:
                return Mesh._from_csr(z["verts"], z["face_data"], z["face_offsets"], name)
        except Exception as exc:
            log.warning("ignoring unreadable perturbed-mesh cache entry %s: %s", p, exc)
            return None

    def _store(self, key: str, mesh: Mesh) -> None:
        p = self._path(key)
        try:
            atomic_savez(p, verts=mesh.verts, face_data=mesh.face_data, face_offsets=mesh.face_offsets)
        except OSError as exc:
            log.warning("could not cache a perturbed mesh in %s: %s", p.parent, exc)
