"""The embedded default dataset: generated tubular shapes, deterministic from a seed, in seconds.

Each class is a closed generalized cylinder with its own radius profile and aspect ratio (capsule,
spindle, dumbbell, three beads, cone, ripples, bulb, hourglass). Inside a class the shapes differ
the way non-rigid benchmarks do:

* the centreline bends with a random curvature (arc length kept: a near-isometric deformation);
* a random uniform scale in [0.6, 1.7] (which raw Shape-DNA sees and scale-invariant ones do not);
* a random resolution (rings and segments, about 0.6k to 2k vertices), which sampling-sensitive
  descriptors see;
* a small random perturbation of the profile (about 3%).

So descriptors differ in how well they retrieve it: nothing is trivially 1.0 across the board.
"""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError
from ..mesh.core import Mesh
from ..store import file_digest, store_key
from .base import Dataset, ShapeRecord, register_dataset


def _profile(kind: str, u: np.ndarray, jitter: np.ndarray) -> np.ndarray:
    """Radius multiplier of class ``kind`` at arc parameter ``u`` in (0, 1)."""
    x = 2 * u - 1
    if kind == "capsule":
        p = np.ones_like(u)
    elif kind == "spindle":
        p = 1.2 * np.sqrt(np.clip(1 - x**2, 0, None)) + 0.1
    elif kind == "dumbbell":
        p = 0.55 + 0.6 * np.cos(np.pi * u) ** 2
    elif kind == "beads":
        p = 0.6 + 0.45 * np.abs(np.sin(3 * np.pi * u))
    elif kind == "cone":
        p = 1.3 - 0.9 * u
    elif kind == "ripples":
        p = 1.0 + 0.18 * np.sin(10 * np.pi * u)
    elif kind == "bulb":
        p = 0.5 + 0.9 * np.exp(-((u - 0.8) ** 2) / 0.02)
    elif kind == "hourglass":
        p = 0.45 + 0.9 * x**2
    else:
        raise SpecdescError(f"unknown synthetic class {kind!r}")
    p = p * (1 + jitter[0] * np.sin(np.pi * u * (2 + jitter[1])))
    envelope = np.sqrt(np.clip(1 - x**4, 0, None))  # closes the tube at both ends
    return p * envelope


#: (class, length / radius) of the generated classes, in order
CLASSES = [("capsule", 6.0), ("spindle", 5.0), ("dumbbell", 6.5), ("beads", 7.0), ("cone", 5.5),
           ("ripples", 6.0), ("bulb", 6.0), ("hourglass", 5.0)]


def tube_mesh(kind: str, aspect: float, *, bend: float, bend_phase: float, scale: float, n_rings: int,
              n_segments: int, jitter=(0.0, 0.0), name: str | None = None) -> Mesh:
    """A closed tube of class ``kind`` along a planar centreline of length ``aspect`` (radius 1).

    ``bend`` is the peak curvature times the length; rings are uniform in arc length, with one
    pole vertex at each end.
    """
    L = float(aspect)
    s = np.linspace(0.0, L, 2001)
    kappa = (bend / L) * np.sin(2 * np.pi * s / L + bend_phase)
    ang = np.concatenate([[0.0], np.cumsum(0.5 * (kappa[1:] + kappa[:-1]) * np.diff(s))])
    cx = np.concatenate([[0.0], np.cumsum(0.5 * (np.cos(ang[1:]) + np.cos(ang[:-1])) * np.diff(s))])
    cy = np.concatenate([[0.0], np.cumsum(0.5 * (np.sin(ang[1:]) + np.sin(ang[:-1])) * np.diff(s))])
    u = np.arange(1, n_rings + 1) / (n_rings + 1)
    si = u * L
    px, py, a = np.interp(si, s, cx), np.interp(si, s, cy), np.interp(si, s, ang)
    nx, ny = -np.sin(a), np.cos(a)  # in-plane normal; the binormal is z
    rho = _profile(kind, u, np.asarray(jitter, dtype=np.float64))
    th = np.arange(n_segments) * (2 * np.pi / n_segments)
    ring = np.stack(
        [px[:, None] + rho[:, None] * np.cos(th)[None, :] * nx[:, None],
         py[:, None] + rho[:, None] * np.cos(th)[None, :] * ny[:, None],
         rho[:, None] * np.sin(th)[None, :]],
        axis=-1,
    ).reshape(-1, 3)
    start = np.array([[cx[0], cy[0], 0.0]])
    end = np.array([[cx[-1], cy[-1], 0.0]])
    verts = np.vstack([start, ring, end]) * scale
    idx = lambda i, j: 1 + i * n_segments + (j % n_segments)  # noqa: E731
    faces = []
    j = np.arange(n_segments)
    faces.append(np.stack([np.zeros(n_segments, int), idx(0, j + 1), idx(0, j)], 1))
    for i in range(n_rings - 1):
        faces.append(np.stack([idx(i, j), idx(i, j + 1), idx(i + 1, j + 1)], 1))
        faces.append(np.stack([idx(i, j), idx(i + 1, j + 1), idx(i + 1, j)], 1))
    last = len(verts) - 1
    faces.append(np.stack([np.full(n_segments, last), idx(n_rings - 1, j), idx(n_rings - 1, j + 1)], 1))
    return Mesh(verts, np.vstack(faces), name=name)


@register_dataset("synthetic")
class Synthetic(Dataset):
    """Generated tubes: ``n_classes`` classes of ``per_class`` near-isometric variants each.

    Parameters
    ----------
    n_classes : int, default 6
        At most 8 (see :data:`CLASSES`).
    per_class : int, default 10
        (10, so that the default 10-fold cross-validation of ``task=classification`` runs)
    seed : int, default 0
    scale_range : (float, float), default (0.6, 1.7)
    classes : list of str, optional
        Keep only these of the generated classes (see :meth:`Dataset.keep_classes`).
    """

    description = "generated tubes: 6 classes x 10 near-isometric variants with random scale and resolution"
    kind = "mesh"

    def __init__(self, n_classes: int = 6, per_class: int = 10, seed: int = 0, scale_range=(0.6, 1.7),
                 classes: str | list[str] | None = None):
        super().__init__()
        if not 1 <= n_classes <= len(CLASSES):
            raise SpecdescError(f"synthetic: n_classes must be 1..{len(CLASSES)}, got {n_classes}")
        if per_class < 1:
            raise SpecdescError(f"synthetic: per_class must be positive, got {per_class}")
        self.n_classes, self.per_class, self.seed = n_classes, per_class, seed
        rng = np.random.default_rng(seed)
        for kind, aspect in CLASSES[:n_classes]:
            for i in range(per_class):
                n_seg = int(rng.integers(14, 27))
                n_rings = int(round(n_seg * aspect / (2 * np.pi) * rng.uniform(1.9, 2.3)))
                spec = (
                    ("kind", kind), ("aspect", aspect),
                    ("bend", float(rng.uniform(-2.5, 2.5))), ("bend_phase", float(rng.uniform(0, 2 * np.pi))),
                    ("scale", float(rng.uniform(*scale_range))), ("n_rings", n_rings), ("n_segments", n_seg),
                    ("jitter", (float(rng.uniform(-0.03, 0.03)), float(rng.uniform(0, 2)))),
                )
                self._records.append(ShapeRecord(f"{kind}{i}", kind, None, spec))
        self.keep_classes(classes)

    def load(self, record: ShapeRecord) -> Mesh:
        if not record.spec:
            return super().load(record)
        return tube_mesh(name=f"synthetic:{record.name}", **dict(record.spec))

    def content_key(self, record: ShapeRecord) -> str | None:
        """The generator's recipe for the record (its arguments), or the file's bytes for a file record."""
        if not record.spec:
            if record.path is None or type(self).load is not Synthetic.load:
                return None
            return store_key(1, file=file_digest(record.path))
        return store_key(1, generator="tube_mesh", spec=record.spec)
