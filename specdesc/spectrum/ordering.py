"""A fill-reducing ordering from the geometry: nested dissection along a kd-tree of the vertices.

The supernodal factorization's cost is set by its ordering. CHOLMOD as cvxopt ships it has AMD and no
METIS. AMD is excellent on shapes made of limbs and tubes (TOSCA's: michael0's factor has 43 entries a
vertex and costs 0.09 GFlop) and poor on surfaces that are two-dimensional everywhere, where a nested
dissection's separators of about ``sqrt(n)`` vertices win: on the 164k-vertex sphere AMD gives 17.7M
entries and 7.3 GFlop, this ordering 13.9M and 3.0 GFlop (METIS, through pymetis, 11.6M and 2.3 GFlop, but
its ordering alone took 1.4 s).

The vertices' coordinates split the problem: scipy's kd-tree (median splits along the widest axis,
leaves of at most ``leaf`` vertices) is the dissection tree; an edge of the matrix's graph whose ends lie
on the two sides of a split is cut there, and of every cut edge whose ends are both still in the graph,
the end on the split's upper side joins that split's separator. Leaves come first (in the tree's
order), then the separators, deepest first. One tree build and one pass over the edges: 0.14 s at 164k
vertices.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

#: the kd-tree's leaf size (measured on the 164k sphere: 16, 32 and 64 give 13.80M, 13.89M and 14.04M
#: factor entries; 32 was the quickest to order)
LEAF = 32


def kd_nested_dissection(M, coords: np.ndarray, leaf: int = LEAF) -> np.ndarray:
    """A nested-dissection ordering of the symmetric pattern of ``M`` from ``coords``.

    Parameters
    ----------
    M : (n, n) sparse matrix
        Only its pattern is read, as a symmetric one (both triangles, or either).
    coords : (n, d) float array
        A position per unknown (a mesh's vertices, a cloud's points).
    leaf : int
        Largest leaf of the kd-tree.

    Returns
    -------
    (n,) int64 array
        ``perm``: the unknown eliminated ``i``-th is ``perm[i]``.

    Raises
    ------
    ValueError
        ``M`` is not (n, n) for n coordinates.

    Examples
    --------
    A path of 100 unknowns on a line: a permutation, whose last unknown is a separator in the middle.

    >>> import scipy.sparse as sp
    >>> M = sp.diags([np.ones(99), 2 * np.ones(100), np.ones(99)], [-1, 0, 1])
    >>> perm = kd_nested_dissection(M, np.arange(100.0)[:, None], leaf=8)
    >>> sorted(perm.tolist()) == list(range(100)), 30 <= int(perm[-1]) <= 70
    (True, True)
    """
    from scipy.spatial import cKDTree

    X = np.ascontiguousarray(coords, dtype=np.float64)
    n = X.shape[0]
    if M.shape != (n, n):
        raise ValueError(f"an ordering of a {M.shape} matrix from {n} coordinates")
    tree = cKDTree(X, leafsize=int(leaf), balanced_tree=True, compact_nodes=False, copy_data=False)
    # the leaves, each with its heap number (root 1, children 2h and 2h + 1) and depth
    starts, sizes, heap, depth = [], [], [], []
    stack = [(tree.tree, 1, 0)]
    while stack:
        node, h, d = stack.pop()
        if node.lesser is None:
            starts.append(node.start_idx)
            sizes.append(node.children)
            heap.append(h)
            depth.append(d)
        else:
            stack.append((node.greater, 2 * h + 1, d + 1))
            stack.append((node.lesser, 2 * h, d + 1))
    by_start = np.argsort(starts)
    sizes = np.asarray(sizes, dtype=np.int64)[by_start]
    h = np.empty(n, dtype=np.int64)
    d = np.empty(n, dtype=np.int64)
    h[tree.indices] = np.repeat(np.asarray(heap, dtype=np.int64)[by_start], sizes)
    d[tree.indices] = np.repeat(np.asarray(depth, dtype=np.int64)[by_start], sizes)
    # the edges (i < j) and the depth of the split that separates their ends (their leaves' lowest
    # common ancestor): both heap numbers brought to the shallower leaf's depth, the highest differing bit
    E = sp.coo_matrix(M)
    off = E.row != E.col
    i = np.minimum(E.row[off], E.col[off]).astype(np.int64)  # an edge given twice is cut once: harmless
    j = np.maximum(E.row[off], E.col[off]).astype(np.int64)
    dm = np.minimum(d[i], d[j])
    x = (h[i] >> (d[i] - dm)) ^ (h[j] >> (d[j] - dm))
    cut = x > 0
    i, j, dm, x = i[cut], j[cut], dm[cut], x[cut]
    level = dm - (np.floor(np.log2(x)).astype(np.int64) + 1)
    upper = np.where((h[i] >> (d[i] - level - 1)) & 1 == 1, i, j)  # the end on the split's upper side
    # separators, top split first: an edge already broken by a shallower separator needs none
    sep = np.full(n, -1, dtype=np.int64)
    if len(level):
        by_level = np.argsort(level, kind="stable")
        bounds = np.searchsorted(level[by_level], np.arange(int(level.max()) + 2))
        for lv in range(len(bounds) - 1):
            e = by_level[bounds[lv] : bounds[lv + 1]]
            open_ = (sep[i[e]] < 0) & (sep[j[e]] < 0)
            sep[upper[e][open_]] = lv
    position = np.empty(n, dtype=np.int64)
    position[tree.indices] = np.arange(n)
    key = np.where(sep < 0, int(d.max()) + 1, sep)
    return np.lexsort((position, -key)).astype(np.int64)
