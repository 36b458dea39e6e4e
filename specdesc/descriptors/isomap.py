"""Landmark Isomap's spectrum (de Silva and Tenenbaum 2003): classical MDS of geodesic distances."""

from __future__ import annotations

import weakref

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components, dijkstra

from ..errors import SpecdescError
from ..mesh.clean import clean_shape
from ..mesh.geodesic import edge_length_graph
from ..spectrum.backend import dense_eigenvalues
from .base import Descriptor, check_positive_int, register_descriptor


def geodesic_graph(shape, n_neighbors: int) -> sp.csr_matrix:
    """The graph geodesics run over, weighted by Euclidean edge lengths: the mesh's edges, or the
    symmetrized kNN graph of a point cloud (the ``graph`` operator's)."""
    from ..operators.graph import knn_edges

    if shape.kind == "pointcloud":
        if shape.n_points <= n_neighbors:
            raise SpecdescError(f"{shape.n_points} points: a {n_neighbors}-nearest-neighbour graph needs at least "
                                f"{n_neighbors + 1}", shape.name)
        e = knn_edges(shape.points, int(n_neighbors))
    else:
        e = shape.edges
    return edge_length_graph(shape.verts, e)


def farthest_point_geodesics(G: sp.csr_matrix, x: np.ndarray, m: int) -> tuple[np.ndarray, np.ndarray]:
    """``m`` landmarks by geodesic farthest-point sampling and their (m, n) geodesic distances.

    The start is the vertex farthest (in space) from the centroid, so that the landmarks do not
    depend on the numbering or placement of the shape; each next landmark is the vertex farthest
    from those chosen. One Dijkstra run per landmark (``scipy.sparse.csgraph``)."""
    return _Sampler(G, x).take(m)


class _Sampler:
    """Geodesic farthest-point sampling that can be resumed: the first ``m`` landmarks of a longer
    sampling are the sampling of ``m`` (each step is determined by the ones before), so the settings
    of one shape with 50, 100 and 200 landmarks share 200 Dijkstra runs instead of 350."""

    def __init__(self, G: sp.csr_matrix, x: np.ndarray):
        self.G = G
        self.nearest = np.full(G.shape[0], np.inf)
        self.chosen: list[int] = []
        self.rows: list[np.ndarray] = []
        c = x - x.mean(axis=0)
        self.next = int(np.argmax(np.einsum("ij,ij->i", c, c)))

    def take(self, m: int) -> tuple[np.ndarray, np.ndarray]:
        while len(self.chosen) < m:
            row = dijkstra(self.G, directed=False, indices=self.next)
            self.chosen.append(self.next)
            self.rows.append(row)
            self.nearest = np.minimum(self.nearest, row)
            self.next = int(np.argmax(self.nearest))
        return np.asarray(self.chosen[:m], dtype=np.int64), np.vstack(self.rows[:m])


#: id(shape) -> {n_neighbors: its sampler}, while the shape lives: the Isomap settings of one shape (a
#: tuning grid holds several landmark counts) extend one sampling. Keyed by id with a finalizer, as
#: shapes compare by value and are not hashable.
_SAMPLERS: dict[int, dict[int, _Sampler]] = {}


@register_descriptor("isomap")
class Isomap(Descriptor):
    """The leading eigenvalues of landmark Isomap's MDS, divided by the first.

    ``n_landmarks`` vertices are chosen by geodesic farthest-point sampling from a fixed start (the
    vertex farthest from the centroid); geodesic distances run over the mesh's edges, or over the
    ``graph`` operator's kNN graph on a point cloud (``operator_params={"n_neighbors": k}``),
    weighted by edge length (Dijkstra). Classical MDS of the landmarks' squared distances,
    ``K = -1/2 J D^2 J`` with ``J`` the centring matrix, is a dense ``m x m`` eigenproblem, solved
    by the eigen-backend's dense path; the descriptor is ``(k_1, ..., k_d) / k_1`` for its ``d =
    n_eigs`` largest eigenvalues (the first entry is 1): scale invariant, and unchanged by an
    isometric bending as far as the geodesics are. A shape in several pieces is described by its
    largest piece (geodesics between pieces are infinite). The descriptor reads the shape itself,
    not a Laplacian's spectrum (:attr:`needs_shape`), so it accepts only the ``graph`` operator,
    whose neighbourhood it uses.

    Parameters
    ----------
    n_eigs : int, default 33
    n_landmarks : int, default 100
        At least ``n_eigs + 1``, at most the vertices of the shape.
    operator : str, default "graph"
    operator_params : dict, optional
        ``{"n_neighbors": 10}`` on point clouds.

    References
    ----------
    de Silva, V., Tenenbaum, J. B. "Global versus local methods in nonlinear dimensionality
    reduction." NIPS 15, 705-712 (2003). Tenenbaum, J. B., de Silva, V., Langford, J. C. "A global
    geometric framework for nonlinear dimensionality reduction." Science 290, 2319-2323 (2000).

    Examples
    --------
    >>> from specdesc import describe
    >>> from specdesc.mesh.shapes import blob
    >>> d = Isomap(n_eigs=4, n_landmarks=20)
    >>> mesh = blob(2)
    >>> x = describe(mesh, d, cache=False)
    >>> x.round(4).tolist()
    [1.0, 0.9245, 0.8618, 0.1085]
    >>> bool(np.allclose(describe(mesh.with_verts(3.0 * mesh.verts), d, cache=False), x))  # scale invariant
    True
    """

    label = "Isomap"
    reference = "Tenenbaum, de Silva, Langford 2000"
    #: the tuning grid (specdesc.evaluation.tuning)
    search_space = {"n_landmarks": [50, 100, 200]}

    default_operator = "graph"
    needs_shape = True
    n_eigs: int = 33
    n_landmarks: int = 100

    def check_params(self) -> None:
        """Refuse an ``n_landmarks`` that is not an integer >= 2 greater than ``n_eigs``.

        (Whether the shape has that many vertices is known only when it is described:
        :meth:`compute_shape`.)

        Raises
        ------
        SpecdescError
            ``n_landmarks`` is not an integer >= 2, or not greater than ``n_eigs``.

        Examples
        --------
        >>> Isomap(n_eigs=10, n_landmarks=11).check_params()
        >>> try:
        ...     Isomap(n_eigs=10, n_landmarks=10)
        ... except SpecdescError as exc:
        ...     print(exc)
        Isomap: n_landmarks=10 must exceed n_eigs=10
        """
        m = check_positive_int(self, "n_landmarks", 2)
        if m <= int(self.n_eigs):
            raise SpecdescError(f"Isomap: n_landmarks={m} must exceed n_eigs={self.n_eigs}")

    def check_operator(self, op) -> None:
        """Refuse every operator but ``graph``, whose neighbourhood (mesh edges or kNN) the geodesics follow.

        Parameters
        ----------
        op : Operator
            The registered operator (``specdesc.operators.get_operator(name)``).

        Raises
        ------
        SpecdescError
            ``op`` is not the ``graph`` operator.

        Examples
        --------
        >>> from specdesc.operators import get_operator
        >>> Isomap().check_operator(get_operator("graph"))
        >>> try:
        ...     Isomap().check_operator(get_operator("cotangent"))
        ... except SpecdescError as exc:
        ...     print(str(exc).split(": ")[0])
        isomap on 'cotangent'
        """
        if op.name != "graph":
            raise SpecdescError(f"isomap on {op.name!r}: Isomap's geodesics run over the graph operator's "
                                f"neighbourhood (mesh edges or kNN), so it reads operator 'graph' only")

    def compute_shape(self, shape) -> np.ndarray:
        """The ``n_eigs`` largest eigenvalues of the landmarks' MDS over the first, for one shape.

        The shape is cleaned, its geodesic graph made (mesh edges, or the kNN graph with the
        ``n_neighbors`` of :meth:`request`), reduced to its largest connected piece, and sampled by
        geodesic farthest points; a shape's sampling is kept while it lives and extended by settings
        with more landmarks.

        Parameters
        ----------
        shape : Mesh or PointCloud
            The shape, as given.

        Returns
        -------
        (n_eigs,) float64 array
            ``(k_1, ..., k_n_eigs) / k_1``, in decreasing order of the eigenvalues (first entry 1).

        Raises
        ------
        SpecdescError
            More landmarks than the vertices (points) of the largest piece, a point cloud with no more
            points than ``n_neighbors``, or an MDS without a positive eigenvalue.

        Examples
        --------
        >>> from specdesc.mesh.shapes import blob
        >>> Isomap(n_eigs=4, n_landmarks=20).compute_shape(blob(2)).round(4).tolist()
        [1.0, 0.9245, 0.8618, 0.1085]
        >>> try:
        ...     Isomap(n_eigs=4, n_landmarks=200).compute_shape(blob(2))
        ... except SpecdescError as exc:
        ...     print(exc.fault)
        Isomap: 200 landmarks asked (for 4 eigenvalues), the shape has 162 vertices
        """
        cleaned, _ = clean_shape(shape)
        k = self.request().spec.parameters["n_neighbors"]  # the graph operator's, resolved when it was built
        G = geodesic_graph(cleaned, int(k))
        n_comp, label = connected_components(G, directed=False)
        x = cleaned.verts
        if n_comp > 1:  # the largest piece
            big = label == np.bincount(label).argmax()
            idx = np.flatnonzero(big)
            G, x = G[idx][:, idx], x[idx]
        m = int(self.n_landmarks)
        if m > len(x):
            what = "points" if cleaned.kind == "pointcloud" else "vertices"
            raise SpecdescError(f"Isomap: {m} landmarks asked (for {self.n_eigs} eigenvalues), the shape has {len(x)} "
                                f"{what}" + (" in its largest piece" if n_comp > 1 else ""), shape.name)
        chosen, rows = _sampler(shape, int(k), G, x).take(m)
        D = rows[:, chosen]
        D2 = (0.5 * (D + D.T)) ** 2
        J = np.eye(m) - 1.0 / m
        ev = dense_eigenvalues(-0.5 * J @ D2 @ J, int(self.n_eigs), largest=True)
        if not ev[0] > 0:
            raise SpecdescError("Isomap: the landmarks' MDS has no positive eigenvalue", shape.name)
        return ev / ev[0]


def _sampler(shape, k: int, G, x) -> _Sampler:
    """The shape's resumable sampling for neighbourhood ``k`` (a new one for a shape that cannot be
    weakly referenced)."""
    key = id(shape)
    memo = _SAMPLERS.get(key)
    if memo is None:
        try:
            weakref.finalize(shape, _SAMPLERS.pop, key, None)
        except TypeError:  # not weakly referenceable
            return _Sampler(G, x)
        memo = _SAMPLERS[key] = {}
    if k not in memo:
        memo[k] = _Sampler(G, x)
    return memo[k]
