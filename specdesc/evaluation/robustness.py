"""The SHREC'10 robustness measures on feature sets (Bronstein et al. 2010): transformed shapes
queried against the clean database, and how far each descriptor moved."""

from __future__ import annotations

import numpy as np

from .distances import pairwise_distances
from .retrieval import retrieve_across


def within_class_scale(clean, distance: str = "euclidean") -> float:
    """The median distance between two clean shapes of one class: what displacements are divided by.

    Parameters
    ----------
    clean : FeatureSet
        The clean shapes' features.
    distance : str, default "euclidean"
        A distance :func:`~specdesc.evaluation.pairwise_distances` knows.

    Returns
    -------
    float
        The median over the pairs of shapes of one class; NaN when no class has two shapes.

    Examples
    --------
    >>> from specdesc.features import FeatureSet
    >>> fs = FeatureSet("toy", {}, np.array([[0.0], [1.0], [10.0], [13.0]]), np.array(["a0", "a1", "b0", "b1"]),
    ...                 np.array(["a", "a", "b", "b"]))
    >>> within_class_scale(fs)  # the pairs of one class are 1 and 3 apart
    2.0
    """
    D = pairwise_distances(clean.X, distance)
    lab = np.asarray(clean.labels)
    same = np.triu(lab[:, None] == lab[None, :], k=1)
    return float(np.median(D[same])) if same.any() else float("nan")


def displacement(clean, moved, distance: str = "euclidean", scale: float | None = None) -> np.ndarray:
    """Per shape described in both, ``d(x', x)`` over the clean set's median within-class distance.

    A transformed shape is matched to its clean original by name; a distance of 1 is as far as two
    clean shapes of one class are apart (in the median), so displacements compare across descriptors.

    Parameters
    ----------
    clean : FeatureSet
        The clean shapes' features.
    moved : FeatureSet
        The transformed shapes' features, of the same descriptor (any subset of the names, any order).
    distance : str, default "euclidean"
        A distance :func:`~specdesc.evaluation.pairwise_distances` knows.
    scale : float, optional
        What to divide by; default :func:`within_class_scale` of ``clean`` (NaN when no class of it has
        two shapes, and then every displacement is NaN).

    Returns
    -------
    (n_pairs,) ndarray of float
        One normalized displacement per shape of ``moved`` whose name ``clean`` holds, in ``moved``'s
        order; empty when there is none.

    Raises
    ------
    SpecdescError
        An unknown distance, or features that it cannot compare.

    See Also
    --------
    against_clean : the displacement's summary beside the retrieval scores.

    Examples
    --------
    The clean pairs of one class are 1 and 3 apart (scale 2):

    >>> import numpy as np
    >>> from specdesc.features import FeatureSet
    >>> clean = FeatureSet("toy", {}, np.array([[0.0], [1.0], [10.0], [13.0]]), np.array(["a0", "a1", "b0", "b1"]),
    ...                    np.array(["a", "a", "b", "b"]))
    >>> moved = FeatureSet("toy", {}, np.array([[13.5], [0.5], [9.0]]), np.array(["b1", "a0", "b0"]),
    ...                    np.array(["b", "a", "b"]))
    >>> displacement(clean, moved).tolist(), displacement(clean, moved, scale=1.0).tolist()
    ([0.25, 0.25, 0.5], [0.5, 0.5, 1.0])
    """
    row = {n: i for i, n in enumerate(clean.names)}
    pairs = [(row[n], j) for j, n in enumerate(moved.names) if n in row]
    if not pairs:
        return np.zeros(0)
    i, j = np.asarray(pairs).T
    d = np.array([pairwise_distances(moved.X[b:b + 1], distance, Y=clean.X[a:a + 1])[0, 0] for a, b in zip(i, j)])
    return d / (within_class_scale(clean, distance) if scale is None else scale)


def against_clean(clean, moved, distance: str = "euclidean", scale: float | None = None) -> dict:
    """The SHREC'10 scores of one transformed set: its shapes queried against the clean database
    (NN, FT, ST, E, DCG, mAP, own first) and their normalized displacement (mean, median, max);
    NaN scores when no transformed shape was described.

    Parameters
    ----------
    clean : FeatureSet
        The clean database's features.
    moved : FeatureSet
        The features of one transformation at one strength, of the same descriptor.
    distance : str, default "euclidean"
        A distance :func:`~specdesc.evaluation.pairwise_distances` knows.
    scale : float, optional
        What displacements are divided by (:func:`displacement`); default: the clean set's
        :func:`within_class_scale`.

    Returns
    -------
    dict
        ``n_queries`` and ``n_failed`` (``moved``'s shapes described and failed); then
        :func:`~specdesc.evaluation.retrieve_across`'s ``NN``, ``FT``, ``ST``, ``E``, ``DCG``, ``mAP``,
        ``self_match`` (own first) and ``per_class``, and ``displacement`` (mean),
        ``displacement_median`` and ``displacement_max``. When either set is empty: only ``n_queries``,
        ``n_failed`` and NaN ``NN``, ``FT``, ``mAP``, ``self_match`` and ``displacement``.

    Raises
    ------
    SpecdescError
        An unknown distance, features it cannot compare, or no transformed shape of a class the
        clean set holds.

    See Also
    --------
    retrieve_across : the retrieval half.
    displacement : the displacement half.

    References
    ----------
    .. [1] A. M. Bronstein, M. M. Bronstein et al., "SHREC 2010: robust large-scale shape retrieval
       benchmark", Eurographics Workshop on 3D Object Retrieval, 2010.

    Examples
    --------
    >>> import numpy as np
    >>> from specdesc.features import FeatureSet
    >>> clean = FeatureSet("toy", {}, np.array([[0.0], [1.0], [10.0], [13.0]]), np.array(["a0", "a1", "b0", "b1"]),
    ...                    np.array(["a", "a", "b", "b"]))
    >>> moved = FeatureSet("toy", {}, np.array([[13.5], [0.5], [9.0]]), np.array(["b1", "a0", "b0"]),
    ...                    np.array(["b", "a", "b"]))
    >>> cell = against_clean(clean, moved)
    >>> cell["n_queries"], cell["mAP"], cell["self_match"], cell["displacement_median"], cell["displacement_max"]
    (3, 1.0, 1.0, 0.25, 0.5)
    """
    out = {"n_queries": moved.n_shapes, "n_failed": moved.n_failed}
    if moved.n_shapes == 0 or clean.n_shapes == 0:
        return {**out, **{k: float("nan") for k in ("NN", "FT", "mAP", "self_match", "displacement")}}
    entry, _ = retrieve_across(moved, clean, distance)
    disp = displacement(clean, moved, distance, scale)
    return {**out, **{k: entry[k] for k in ("NN", "FT", "ST", "E", "DCG", "mAP", "self_match", "per_class")},
            "displacement": float(disp.mean()), "displacement_median": float(np.median(disp)),
            "displacement_max": float(disp.max())}


# --- the decisions drawn from a benchmark's cells ----------------------------------------------------------
# A cell is what :func:`against_clean` gives for one descriptor, transformation and strength, with the number
# of queries (``n_queries``) and of shapes the descriptor failed on (``n_failed``): a mapping such as
# ``{"mAP": 0.9, "FT": 0.8, "displacement": 0.3, "n_queries": 20, "n_failed": 0}``.

#: the states of a cell (:func:`cell_state`)
COMPLETE, PARTIAL, FAILED = "complete", "with failures", "failed"

#: the mean-mAP gain per step of ``n_eigs`` that counts as a larger output helping (below it: the noise of
#: the protocol), in :func:`output_size_verdict`
SIZE_GAIN = 0.01


def cell_state(cell) -> str:
    """:data:`COMPLETE`, :data:`PARTIAL` (some shapes failed) or :data:`FAILED` (no value: every shape
    failed, or the cell is missing).

    Parameters
    ----------
    cell : mapping or None
        One cell: ``mAP``, ``n_queries``, ``n_failed``.

    Returns
    -------
    str
        The state.

    Examples
    --------
    >>> cell_state({"mAP": 0.8, "n_queries": 19, "n_failed": 1}), cell_state(None)
    ('with failures', 'failed')
    """
    m = None if not cell else cell.get("mAP")
    if not cell or not cell.get("n_queries") or m is None or not np.isfinite(m):
        return FAILED
    return PARTIAL if cell.get("n_failed") else COMPLETE


def mean_over(cells, key: str = "mAP") -> tuple[float | None, str]:
    """The mean of ``key`` over ``cells`` and its state: no mean (None, :data:`FAILED`) when any cell has
    no value, for a mean over fewer cells than asked is not that mean; :data:`PARTIAL` when any has
    failures.

    Parameters
    ----------
    cells : sequence of mapping or None
        The cells (``mAP``, ``n_queries``, ``n_failed`` and ``key``); None stands for a missing cell.
        Whether a cell has a value is judged by :func:`cell_state`, on its ``mAP``.
    key : str, default "mAP"
        The entry averaged.

    Returns
    -------
    mean : float or None
        The mean of ``key``; None when ``cells`` is empty or any cell is :data:`FAILED`.
    state : str
        :data:`COMPLETE`, :data:`PARTIAL` or :data:`FAILED`.

    See Also
    --------
    benchmark_summary : the means of a descriptor's row.

    Examples
    --------
    >>> ok = {"mAP": 0.8, "n_queries": 20, "n_failed": 0}
    >>> part = {"mAP": 0.6, "n_queries": 19, "n_failed": 1}
    >>> gone = {"mAP": float("nan"), "n_queries": 0, "n_failed": 20}
    >>> mean_over([ok, part])
    (0.7, 'with failures')
    >>> mean_over([ok, gone])
    (None, 'failed')
    """
    states = [cell_state(c) for c in cells]
    if not cells or FAILED in states:
        return None, FAILED
    return float(np.mean([c[key] for c in cells])), PARTIAL if PARTIAL in states else COMPLETE


def _less(a, b) -> bool:
    return a is not None and b is not None and bool(np.isfinite(a)) and bool(np.isfinite(b)) and a < b


def triangulation_verdict(cells, descriptor: str, against, strengths) -> dict:
    """Bashiri et al.'s claim that ``descriptor`` (LESI) is robust to the triangulation where the
    ``against`` ones (the cotangent descriptors) are not, judged on ``cells[transformation][label]
    [strength]`` for the transformations given (those that change the triangulation and keep the surface).

    The claim holds when ``descriptor`` moves less (``displacement``) than every one of ``against`` at
    every strength of every transformation. It is judged on complete cells only: with any cell of these
    incomplete, ``holds`` is None and ``incomplete`` names them.

    Parameters
    ----------
    cells : mapping
        ``{transformation: {label: {strength: cell}}}`` for the transformations judged.
    descriptor : str
        The label of the descriptor the claim is about.
    against : sequence of str
        The labels it must move less than.
    strengths : sequence of int
        The strengths judged.

    Returns
    -------
    dict
        ``by_transformation``: per transformation, ``less_displaced_than`` and ``higher_mAP_than`` (for
        each of ``against``, at how many strengths) and ``holds``; ``holds`` (bool or None);
        ``incomplete`` (``"label at transformation strength"`` of the incomplete cells).

    Examples
    --------
    >>> def cell(mAP, moved):
    ...     return {"mAP": mAP, "displacement": moved, "n_queries": 20, "n_failed": 0}
    >>> cells = {"remesh": {"LESI": {1: cell(0.9, 0.1), 5: cell(0.8, 0.4)},
    ...                     "Shape-DNA": {1: cell(0.8, 0.9), 5: cell(0.6, 0.3)}}}
    >>> v = triangulation_verdict(cells, "LESI", ["Shape-DNA"], [1, 5])
    >>> v["by_transformation"]["remesh"]["less_displaced_than"], v["holds"]  # 0.4 > 0.3 at strength 5
    ({'Shape-DNA': 1}, False)
    """
    strengths = list(strengths)
    by_t, gaps = {}, []
    for t, by_label in cells.items():
        for label in [descriptor, *against]:
            gaps += [f"{label} at {t} {s}" for s in strengths if cell_state(by_label.get(label, {}).get(s)) != COMPLETE]
        mine = by_label.get(descriptor, {})

        def wins(key, sign, other):
            return sum(1 for s in strengths if _less(sign * _get(mine.get(s), key), sign * _get(other.get(s), key)))

        less = {c: wins("displacement", 1, by_label.get(c, {})) for c in against}
        by_t[t] = {"less_displaced_than": less,
                   "higher_mAP_than": {c: wins("mAP", -1, by_label.get(c, {})) for c in against},
                   "holds": all(v == len(strengths) for v in less.values())}
    holds = None if gaps else all(v["holds"] for v in by_t.values())
    return {"by_transformation": by_t, "holds": holds, "incomplete": gaps}


def _get(cell, key):
    v = None if not cell else cell.get(key)
    return np.nan if v is None else v


def output_size_verdict(cells_by_size, strengths, min_gain: float = SIZE_GAIN) -> dict:
    """The paper's remark that LESI's loss under downsampling "could also be improved by increasing the
    size of the output vector", judged on ``cells_by_size[n_eigs][strength]`` (one descriptor, one
    transformation, output sizes that differ in ``n_eigs`` only).

    It holds when the mean mAP over ``strengths`` grows by at least ``min_gain`` at every step from one
    size to the next larger; on incomplete cells there is no verdict (``larger_d_better`` None).

    Parameters
    ----------
    cells_by_size : mapping
        ``{n_eigs: {strength: cell}}``.
    strengths : sequence of int
        The strengths averaged over.
    min_gain : float, default :data:`SIZE_GAIN`
        The mean-mAP gain per step that counts.

    Returns
    -------
    dict
        ``by_d``: per size, ``mean_mAP`` and ``mean_state``; ``steps`` (the gains, smallest size first);
        ``larger_d_better`` (bool or None); ``incomplete`` (``"d = n at strength s"``).

    Examples
    --------
    >>> ok = lambda m: {"mAP": m, "n_queries": 20, "n_failed": 0}
    >>> v = output_size_verdict({33: {5: ok(0.50)}, 66: {5: ok(0.58)}, 100: {5: ok(0.585)}}, [5])
    >>> [round(x, 3) for x in v["steps"]], v["larger_d_better"]  # the last step adds under 0.01
    ([0.08, 0.005], False)
    """
    strengths = list(strengths)
    by_d, gaps = {}, []
    for d in sorted(cells_by_size):
        by_s = cells_by_size[d]
        mean, st = mean_over([by_s.get(s) for s in strengths])
        gaps += [f"d = {d} at strength {s}" for s in strengths if cell_state(by_s.get(s)) != COMPLETE]
        by_d[d] = {"mean_mAP": mean, "mean_state": st}
    if gaps or len(by_d) < 2:
        return {"by_d": by_d, "steps": None, "larger_d_better": None, "incomplete": gaps}
    ds = sorted(by_d)
    steps = [by_d[b]["mean_mAP"] - by_d[a]["mean_mAP"] for a, b in zip(ds, ds[1:])]
    return {"by_d": by_d, "steps": steps, "larger_d_better": all(x >= min_gain for x in steps), "incomplete": []}


def benchmark_summary(cells_by_transformation, strengths, top) -> dict:
    """One descriptor's row of the SHREC'10 table from its cells ``{transformation: {strength: cell}}``:
    per transformation the mean mAP over ``strengths`` and the mAP at strength ``top``, and over every
    transformation the mean of all its cells (``mean_mAP``) and of its cells at ``top`` (``top_mAP``),
    each with its state (:func:`mean_over`: no mean over an incomplete set of cells).

    Parameters
    ----------
    cells_by_transformation : mapping
        ``{transformation: {strength: cell}}`` of one descriptor.
    strengths : sequence of int
        The strengths averaged over.
    top : int
        The strength of the "at strength" column (SHREC'10's 5).

    Returns
    -------
    dict
        ``by_transformation``: ``{t: {"mean": (value, state), "top": (value, state)}}``; ``mean_mAP``,
        ``mean_state``, ``top_mAP``, ``top_state``.

    Examples
    --------
    >>> ok = lambda m: {"mAP": m, "n_queries": 20, "n_failed": 0}
    >>> row = benchmark_summary({"noise": {1: ok(0.9), 5: ok(0.5)}, "holes": {1: ok(0.8), 5: ok(0.6)}}, [1, 5], 5)
    >>> round(row["mean_mAP"], 3), round(row["top_mAP"], 3), row["by_transformation"]["noise"]["top"]
    (0.7, 0.55, (0.5, 'complete'))
    """
    strengths = list(strengths)
    by_t = {}
    for t, by_s in cells_by_transformation.items():
        c = by_s.get(top)
        by_t[t] = {"mean": mean_over([by_s.get(s) for s in strengths]),
                   "top": (None if cell_state(c) == FAILED else c.get("mAP"), cell_state(c))}
    overall = mean_over([by_s.get(s) for by_s in cells_by_transformation.values() for s in strengths])
    at_top = mean_over([by_s.get(top) for by_s in cells_by_transformation.values()])
    return {"by_transformation": by_t, "mean_mAP": overall[0], "mean_state": overall[1], "top_mAP": at_top[0],
            "top_state": at_top[1]}


def point_cloud_claim(mesh_FT, cloud_FT, others_cloud_FT, tolerance: float = 0.05) -> dict:
    """Bashiri et al.'s claim that a descriptor (LESI) "is not limited to triangulated mesh structures",
    in numbers: its FT on the meshes (``mesh_FT``) and on point clouds of each size (``cloud_FT``:
    ``{size: FT}``), beside the other descriptors' on the same clouds (``others_cloud_FT``: ``{name:
    {size: FT}}``).

    Parameters
    ----------
    mesh_FT : float or None
        The descriptor's first tier on the meshes (None: missing).
    cloud_FT : mapping
        ``{size: FT or None}``: its first tier on point clouds of each size.
    others_cloud_FT : mapping
        ``{name: {size: FT or None}}``: the other descriptors' on the same clouds.
    tolerance : float, default 0.05
        How far below the mesh FT a cloud FT may be and still keep it.

    Returns
    -------
    dict
        ``keeps``: the cloud FT is at most ``tolerance`` below the mesh FT at every size; ``best_other``:
        ``{size: (name, FT)}`` of the best other descriptor (``(None, None)`` when there are no others:
        then nothing beats);
        ``beats``: the descriptor's cloud FT is at least the best other's at every size. A missing cloud FT
        (None) of the descriptor neither keeps nor beats, and a missing ``mesh_FT`` does not keep; an
        other descriptor's missing FT counts as 0.0. With no sizes at all, ``keeps`` and ``beats`` are
        both True.

    References
    ----------
    .. [1] F. S. Bashiri, R. Rostami, P. Peissig, R. M. D'Souza, Z. Yu, "An Application of Manifold
       Learning in Global Shape Descriptors", Algorithms 12(8), 2019.

    Examples
    --------
    >>> v = point_cloud_claim(0.80, {500: 0.74, 1000: 0.78}, {"gps": {500: 0.70, 1000: 0.79}})
    >>> v["keeps"], v["beats"]  # 0.74 is more than 0.05 below 0.80; GPS's 0.79 beats 0.78 at 1000 points
    (False, False)
    """
    sizes = list(cloud_FT)
    keeps = all(v is not None and mesh_FT is not None and v >= mesh_FT - tolerance for v in cloud_FT.values())
    best_other = {s: max(((n, o.get(s) or 0.0) for n, o in others_cloud_FT.items()), key=lambda t: t[1],
                         default=(None, None)) for s in sizes}
    beats = all(cloud_FT[s] is not None and best_other[s][1] is not None and cloud_FT[s] >= best_other[s][1]
                for s in sizes)
    return {"keeps": keeps, "best_other": best_other, "beats": beats}
