"""The immutable :class:`PointCloud`: points (and optionally normals), no connectivity."""

from __future__ import annotations

import hashlib

import numpy as np

from ..errors import SpecdescError


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


def _coords(x, what: str, src: str) -> np.ndarray:
    try:
        a = np.array(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise SpecdescError(f"{what} are not numeric: {exc}", src) from None
    if a.ndim != 2 or a.shape[1] != 3:
        raise SpecdescError(f"{what} should have shape (n_points, 3), shape is {a.shape}", src)
    bad = ~np.isfinite(a).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise SpecdescError(f"{int(bad.sum())} {what} have NaN or infinite coordinates "
                            f"(first: point {i} = {a[i].tolist()})", src)
    return a


class PointCloud:
    """A set of points in 3-D, with optional per-point normals. Immutable, like :class:`Mesh`.

    A point cloud has no faces: the operators that accept one build their own neighbourhoods (the
    ``graph`` operator a k-nearest-neighbour graph, ``robust`` Sharp and Crane's tufted cover).

    Parameters
    ----------
    points : (n_points, 3) array_like of float
        Converted to float64.
    normals : (n_points, 3) array_like of float, optional
        Per-point normals (kept as given; nothing here needs them to be unit length).
    name : str, optional
        Where the cloud came from (a file path, usually); used in error messages.

    Raises
    ------
    SpecdescError
        On a wrong shape, no points, NaN/inf coordinates or normals, or not one normal per point;
        the message names ``name``.

    Examples
    --------
    >>> from specdesc import PointCloud, SpecdescError
    >>> square = PointCloud([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], name="square")
    >>> square, square.n_points, square.normals is None
    (PointCloud(n_points=4, name='square'), 4, True)
    >>> try:
    ...     PointCloud([[0, 0, 0], [0, 0, float("nan")]], name="scan.xyz")
    ... except SpecdescError as e:
    ...     print(e)
    scan.xyz: 1 points have NaN or infinite coordinates (first: point 1 = [0.0, 0.0, nan])
    """

    kind = "pointcloud"

    def __init__(self, points, normals=None, *, name: str | None = None):
        self.name = name
        src = name or "point cloud"
        p = _coords(points, "points", src)
        if p.shape[0] == 0:
            raise SpecdescError("point cloud has no points", src)
        n = None
        if normals is not None:
            n = _coords(normals, "normals", src)
            if n.shape != p.shape:
                raise SpecdescError(f"{n.shape[0]} normals for {p.shape[0]} points", src)
        self._points = _readonly(p)
        self._normals = None if n is None else _readonly(n)

    @classmethod
    def _from_arrays(cls, points: np.ndarray, normals: np.ndarray | None, name: str | None) -> PointCloud:
        """Internal constructor for already-validated arrays (no checks)."""
        c = cls.__new__(cls)
        c.name = name
        c._points = _readonly(np.ascontiguousarray(points, dtype=np.float64))
        c._normals = None if normals is None else _readonly(np.ascontiguousarray(normals, dtype=np.float64))
        return c

    # --- data -----------------------------------------------------------------------------------
    @property
    def points(self) -> np.ndarray:
        """(n_points, 3) float64, read-only."""
        return self._points

    @property
    def verts(self) -> np.ndarray:
        """The points (the name the mesh code reads; a point cloud's vertices are its points)."""
        return self._points

    @property
    def normals(self) -> np.ndarray | None:
        """(n_points, 3) float64 or None."""
        return self._normals

    @property
    def n_points(self) -> int:
        """Number of points (also readable as ``n_verts``, the name the mesh code reads)."""
        return int(self._points.shape[0])

    n_verts = n_points

    @property
    def bbox_diagonal(self) -> float:
        """Length of the diagonal of the points' axis-aligned bounding box."""
        return float(np.linalg.norm(self._points.max(axis=0) - self._points.min(axis=0)))

    def affine_rank(self, rtol: float = 1e-9) -> int:
        """Dimension of the affine hull: 0 (one position), 1 (collinear), 2 (coplanar) or 3.

        Counted as the singular values of the centred points above ``rtol`` times the largest one.

        Parameters
        ----------
        rtol : float, default 1e-9
            Singular values at most this fraction of the largest are taken as zero.

        Returns
        -------
        int
            0, 1, 2 or 3 (0 for a single point, or points all at one position).

        Examples
        --------
        >>> from specdesc import PointCloud
        >>> PointCloud([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]).affine_rank()  # a flat square
        2
        >>> PointCloud([[0, 0, 0], [1, 1, 1], [2, 2, 2]]).affine_rank()  # on a line
        1
        """
        if self.n_points < 2:
            return 0
        c = self._points - self._points.mean(axis=0)
        s = np.linalg.svd(c, compute_uv=False)
        return int((s > rtol * max(s[0], 1e-300)).sum()) if s[0] > 0 else 0

    # --- derived clouds -------------------------------------------------------------------------
    def select(self, keep) -> PointCloud:
        """The points where the boolean mask (or the index array) ``keep`` selects, normals with them.

        Parameters
        ----------
        keep : (n_points,) array_like of bool, or array_like of int
            A mask of the points to keep, or their indices (in the order wanted; repeats allowed).

        Returns
        -------
        PointCloud
            The selected points (and normals), with the same name. Nothing is checked: a mask
            selecting nothing gives a cloud without points (which the constructor would refuse).

        Examples
        --------
        >>> from specdesc import PointCloud
        >>> square = PointCloud([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
        >>> square.select([True, False, False, True]).points.tolist()
        [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]
        >>> square.select([2, 0]).n_points
        2
        """
        n = None if self._normals is None else self._normals[keep]
        return PointCloud._from_arrays(self._points[keep], n, self.name)

    def with_points(self, points) -> PointCloud:
        """The same cloud (normals and name kept) at new positions (validated).

        Also available as ``with_verts``, the name the mesh code calls.

        Parameters
        ----------
        points : (n_points, 3) array_like of float
            The new positions, one row per point of this cloud; converted to float64.

        Returns
        -------
        PointCloud
            A new cloud; this one is unchanged.

        Raises
        ------
        SpecdescError
            When ``points`` is not numeric, holds NaN or infinite values, or does not have this
            cloud's shape ``(n_points, 3)``.

        Examples
        --------
        >>> from specdesc import PointCloud
        >>> square = PointCloud([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])
        >>> round(square.with_points(3 * square.points).bbox_diagonal, 4)
        4.2426
        """
        p = _coords(points, "points", self.name or "point cloud")
        if p.shape != self._points.shape:
            raise SpecdescError(f"new points have shape {p.shape}, expected {self._points.shape}", self.name)
        return PointCloud._from_arrays(p, self._normals, self.name)

    with_verts = with_points

    def renamed(self, name: str | None) -> PointCloud:
        """The same cloud under another name (the arrays are shared, not copied).

        Parameters
        ----------
        name : str or None
            The new name (None for no name).

        Returns
        -------
        PointCloud
            A cloud equal to this one (``==``, same :meth:`fingerprint`) named ``name``.

        Examples
        --------
        >>> from specdesc import PointCloud
        >>> PointCloud([[0, 0, 0], [1, 0, 0]]).renamed("pair.xyz")
        PointCloud(n_points=2, name='pair.xyz')
        """
        return PointCloud._from_arrays(self._points, self._normals, name)

    # --- identity -------------------------------------------------------------------------------
    def fingerprint(self) -> str:
        """SHA-256 of the points and normals (a point cloud never shares one with a mesh).

        The name is not part of it (as it is not of ``==``); the normals are, when there are any.

        Returns
        -------
        str
            The 64-character hexadecimal digest.

        Examples
        --------
        >>> from specdesc import PointCloud
        >>> pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
        >>> fp = PointCloud(pts).fingerprint()
        >>> len(fp), fp == PointCloud(pts, name="copy").fingerprint(), fp == PointCloud(pts, pts).fingerprint()
        (64, True, False)
        """
        h = hashlib.sha256(b"pointcloud")
        h.update(np.asarray(self._points.shape, dtype=np.int64).tobytes())
        h.update(self._points.tobytes())
        if self._normals is not None:
            h.update(b"normals")
            h.update(self._normals.tobytes())
        return h.hexdigest()

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, PointCloud):
            return NotImplemented
        if (self._normals is None) != (other._normals is None):
            return False
        return np.array_equal(self._points, other._points) and (
            self._normals is None or np.array_equal(self._normals, other._normals))

    __hash__ = None

    def __getstate__(self):
        return {"name": self.name, "p": self._points, "n": self._normals}

    def __setstate__(self, state):
        self.name = state["name"]
        self._points = _readonly(np.array(state["p"]))
        self._normals = None if state["n"] is None else _readonly(np.array(state["n"]))

    def __repr__(self) -> str:
        nm = f", name={self.name!r}" if self.name else ""
        nr = ", with normals" if self._normals is not None else ""
        return f"PointCloud(n_points={self.n_points}{nr}{nm})"
