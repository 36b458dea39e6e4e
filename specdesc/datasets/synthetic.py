"""The embedded default dataset: generated tubular shapes, deterministic from a seed, in seconds.

Each class is a closed generalized cylinder with its own radius profile and aspect ratio (capsule,
spindle, dumbbell, three beads, cone, ripples, bulb, hourglass). Inside a class the shapes differ
the way non-rigid benchmarks do:

* the centreline bends with a random curvature (arc length kept: a near-isometric deformation);
* a random uniform scale in [0.6, 1.7] (which raw Shape-DNA sees and scale-invariant ones do not);
* a random resolution (rings and segments, about 0.6k to 2k vertices), which sampling-sensitive
  descriptors see;
* a small random perturbation of the profile (about 3%).

With ``coil`` the tubes are coiled into helices instead, whose neighbouring turns lie close: shapes the
``topology`` transformation can weld.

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


#: a coiled tube's gap between neighbouring turns, in tube radii (before the shape's scale)
COIL_GAP = 0.45


def coil_centreline(turns: float, rho, u: np.ndarray):
    """A helix of ``turns`` turns around the z axis carrying a tube of radius ``rho(u)`` at arc parameter
    ``u`` in [0, 1], its height climbing so that each turn lies :data:`COIL_GAP` above the one below it
    wherever they face each other (the height gained over a turn is the two radii there plus the gap).

    Returns the centreline's points at ``u``, unit normals (towards the axis) and binormals, and the
    helix's length."""
    g = np.linspace(0.0, 1.0, 4001)
    rg = rho(g)
    R = 1.5 * float(rg.max()) + 3.0  # the coil's radius: the tube's inner side stays clear of the axis
    th = 2 * np.pi * turns * g
    h = np.empty_like(g)
    first = th <= 2 * np.pi
    h[first] = (2 * float(rg[first].max()) + COIL_GAP) * th[first] / (2 * np.pi)
    for k in range(1, int(np.ceil(turns))):  # turn k rests on turn k - 1, one turn at a time
        sel = (th > 2 * np.pi * k) & (th <= 2 * np.pi * (k + 1))
        below = th[sel] - 2 * np.pi
        h[sel] = np.interp(below, th, h) + np.interp(below, th, rg) + rg[sel] + COIL_GAP
    c = np.stack([R * np.cos(th), R * np.sin(th), h], axis=-1)
    length = float(np.sum(np.linalg.norm(np.diff(c, axis=0), axis=1)))
    tu = 2 * np.pi * turns * u
    hu = np.interp(u, g, h)
    dh = np.interp(u, g, np.gradient(h, th))
    t = np.stack([-R * np.sin(tu), R * np.cos(tu), dh], axis=-1)
    t /= np.linalg.norm(t, axis=-1, keepdims=True)
    n = np.stack([-np.cos(tu), -np.sin(tu), np.zeros_like(tu)], axis=-1)
    return np.stack([R * np.cos(tu), R * np.sin(tu), hu], axis=-1), n, np.cross(t, n), length


def tube_mesh(kind: str, aspect: float, *, bend: float, bend_phase: float, scale: float, n_rings: int,
              n_segments: int, jitter=(0.0, 0.0), coil: float = 0.0, name: str | None = None) -> Mesh:
    """A closed tube of class ``kind`` along a planar centreline of length ``aspect`` (radius 1).

    ``bend`` is the peak curvature times the length; rings are uniform in arc length, with one
    pole vertex at each end. With ``coil`` (a number of turns), the centreline is a helix instead
    (``aspect`` and ``bend`` unused), its turns :data:`COIL_GAP` apart all along (:func:`coil_centreline`): a
    shape whose parts lie close in space and far along the surface, as the ``topology``
    transformation needs.
    """
    if coil:
        u = np.arange(1, n_rings + 1) / (n_rings + 1)
        jit = np.asarray(jitter, dtype=np.float64)
        rho = _profile(kind, u, jit)
        c, nrm, bi, _ = coil_centreline(coil, lambda v: _profile(kind, v, jit), np.concatenate([[0.0], u, [1.0]]))
        th = np.arange(n_segments) * (2 * np.pi / n_segments)
        ring = (c[1:-1, None, :] + rho[:, None, None] * (np.cos(th)[None, :, None] * nrm[1:-1, None, :]
                                                          + np.sin(th)[None, :, None] * bi[1:-1, None, :]))
        return _close(c[0], ring.reshape(-1, 3), c[-1], n_rings, n_segments, scale, name)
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
    return _close(np.array([cx[0], cy[0], 0.0]), ring, np.array([cx[-1], cy[-1], 0.0]), n_rings, n_segments,
                  scale, name)


def _close(start, ring, end, n_rings: int, n_segments: int, scale: float, name) -> Mesh:
    """The tube's mesh: ``n_rings`` rings of ``n_segments`` vertices (``ring``, ring by ring) between two
    pole vertices, scaled."""
    verts = np.vstack([start[None], ring, end[None]]) * scale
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
        The seed of every random draw (resolution, bend, scale, profile jitter): the same seed, the same
        shapes.
    scale_range : (float, float), default (0.6, 1.7)
        The uniform scale of each shape is drawn from this range.
    classes : list of str, optional
        Keep only these of the generated classes (see :meth:`Dataset.keep_classes`).
    coil : float, default 0
        With a number of turns (2 say), every tube is coiled into a helix of that many turns instead of
        bent in a plane (:func:`coil_centreline`), its neighbouring turns close: shapes that the
        ``topology`` transformation can weld (a planar tube has no parts close in space and far
        along the surface). The profiles, and so the classes, stay; a coil has about half the
        rings per unit length of a planar tube (1.5k to 5k vertices).

    Raises
    ------
    SpecdescError
        ``n_classes`` outside 1..8, ``per_class`` < 1, ``coil`` not a number in [0, 10], or a class of
        ``classes`` that is not generated.

    Examples
    --------
    >>> ds = Synthetic(n_classes=2, per_class=3)
    >>> ds, ds.classes
    (Synthetic(6 shapes, 2 classes), ['capsule', 'spindle'])
    >>> r = ds.records()[0]
    >>> r.name, r.label, r.path, dict(r.spec)["n_segments"]
    ('capsule0', 'capsule', None, 25)
    >>> mesh = ds.load(r)
    >>> mesh.n_verts, mesh.is_closed()
    (1202, True)

    The same seed gives the same shapes:

    >>> Synthetic(n_classes=2, per_class=3).load(r) == mesh
    True
    """

    description = "generated tubes: 6 classes x 10 near-isometric variants with random scale and resolution"
    kind = "mesh"

    def __init__(self, n_classes: int = 6, per_class: int = 10, seed: int = 0, scale_range=(0.6, 1.7),
                 classes: str | list[str] | None = None, coil: float = 0.0):
        super().__init__()
        if isinstance(coil, bool) or not isinstance(coil, (int, float)) or not 0 <= coil <= 10:
            raise SpecdescError(f"synthetic: coil must be a number of turns in [0, 10], got {coil!r}")
        if not 1 <= n_classes <= len(CLASSES):
            raise SpecdescError(f"synthetic: n_classes must be 1..{len(CLASSES)}, got {n_classes}")
        if per_class < 1:
            raise SpecdescError(f"synthetic: per_class must be positive, got {per_class}")
        self.n_classes, self.per_class, self.seed = n_classes, per_class, seed
        rng = np.random.default_rng(seed)
        for kind, aspect in CLASSES[:n_classes]:
            for i in range(per_class):
                n_seg = int(rng.integers(14, 27))
                density = rng.uniform(1.9, 2.3)
                n_rings = int(round(n_seg * aspect / (2 * np.pi) * density))
                spec = (
                    ("kind", kind), ("aspect", aspect),
                    ("bend", float(rng.uniform(-2.5, 2.5))), ("bend_phase", float(rng.uniform(0, 2 * np.pi))),
                    ("scale", float(rng.uniform(*scale_range))), ("n_rings", n_rings), ("n_segments", n_seg),
                    ("jitter", (float(rng.uniform(-0.03, 0.03)), float(rng.uniform(0, 2)))),
                )
                if coil:  # as many rings as the helix's length takes, at half the planar density
                    jit = np.asarray(dict(spec)["jitter"])
                    length = coil_centreline(coil, lambda v, k=kind, j=jit: _profile(k, v, j), np.zeros(1))[3]
                    n_rings = int(round(n_seg * length / (2 * np.pi) * density / 2))
                    spec = tuple((k, n_rings if k == "n_rings" else v) for k, v in spec) + (("coil", float(coil)),)
                self._records.append(ShapeRecord(f"{kind}{i}", kind, None, spec))
        self.keep_classes(classes)

    def load(self, record: ShapeRecord) -> Mesh:
        """The generated tube of ``record`` (:func:`tube_mesh` of its spec), or its file for a record
        that has one and no spec.

        Parameters
        ----------
        record : ShapeRecord
            One of the dataset's records.

        Returns
        -------
        Mesh
            A closed triangle mesh named ``"synthetic:<record name>"``.

        Raises
        ------
        SpecdescError
            A record with neither a spec nor a file.

        Examples
        --------
        >>> ds = Synthetic(n_classes=2, per_class=3)
        >>> ds.load(ds.records()[3])
        Mesh(n_verts=296, n_faces=588 triangles, name='synthetic:spindle0')
        """
        if not record.spec:
            return super().load(record)
        return tube_mesh(name=f"synthetic:{record.name}", **dict(record.spec))

    def content_key(self, record: ShapeRecord) -> str | None:
        """The generator's recipe for the record (its arguments), or the file's bytes for a file record.

        Parameters
        ----------
        record : ShapeRecord
            One of the dataset's records.

        Returns
        -------
        str or None
            A 64-character hex key; None for a record with neither a spec nor a file (or a file record
            of a subclass that overrides :meth:`load`).

        Examples
        --------
        >>> a, b = Synthetic(n_classes=2, per_class=3), Synthetic(n_classes=2, per_class=3, seed=1)
        >>> key = a.content_key(a.records()[0])
        >>> len(key), key == a.content_key(a.records()[0]), key == b.content_key(b.records()[0])
        (64, True, False)
        """
        if not record.spec:
            if record.path is None or type(self).load is not Synthetic.load:
                return None
            return store_key(1, file=file_digest(record.path))
        return store_key(1, generator="tube_mesh", spec=record.spec)
