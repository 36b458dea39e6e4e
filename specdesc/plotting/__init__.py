"""Figures (matplotlib, Agg): PCA scatter, distance matrix, confusion matrix, spectra.

Every function returns a Figure and draws nothing on import; callers save it (``fig.savefig``)
and close it (:func:`save`). Classes get a colour and a marker of their own (two classes are told
apart in print and where their points overlap), PCA axes say how much variance they hold, and
distance matrices use a perceptually uniform colour map (:data:`DISTANCE_CMAP`). Grids of panels
are laid out by matplotlib's constrained layout, so a title sits right above its panels.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "cairo") and not _interactive():
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _interactive() -> bool:
    try:
        from IPython import get_ipython  # noqa: F401

        return get_ipython() is not None
    except ImportError:
        return False


#: distance matrices: perceptually uniform (equal steps of distance look like equal steps of colour)
DISTANCE_CMAP = "viridis"
#: one marker per class, cycled (filled shapes, each distinct from the others at 5 points)
MARKERS = "osD^vP<>Xph*"


def class_colors(classes):
    """A colour per class, in the classes' order: matplotlib's ``tab10``, or ``tab20`` for more than ten
    classes (cycled: past 20 classes the colours repeat, and the markers of :func:`class_markers` tell
    them apart).

    Parameters
    ----------
    classes : sequence
        The classes, in the order they are drawn.

    Returns
    -------
    dict
        class -> RGBA tuple of four floats in [0, 1].

    See Also
    --------
    class_markers : the marker of each class.

    Examples
    --------
    >>> colors = class_colors(["a", "b"])
    >>> [round(float(x), 3) for x in colors["a"]]  # tab10's first colour, blue
    [0.122, 0.467, 0.706, 1.0]
    >>> len(set(class_colors([str(i) for i in range(25)]).values()))
    20
    """
    plt = _plt()
    cmap = plt.get_cmap("tab10" if len(classes) <= 10 else "tab20")
    return {c: cmap(i % cmap.N) for i, c in enumerate(classes)}


def class_markers(classes):
    """A marker per class, in the classes' order (two neighbouring classes never share one).

    The markers are :data:`MARKERS`, cycled (the 13th class gets the first's).

    Parameters
    ----------
    classes : sequence
        The classes, in the order they are drawn.

    Returns
    -------
    dict
        class -> matplotlib marker string.

    See Also
    --------
    class_colors : the colour of each class.

    Examples
    --------
    >>> class_markers(["a", "b", "c"])
    {'a': 'o', 'b': 's', 'c': 'D'}
    """
    return {c: MARKERS[i % len(MARKERS)] for i, c in enumerate(classes)}


def _pca(X):
    """(n, 2) PCA coordinates of the rows of ``X`` and the fraction of variance of each axis."""
    from sklearn.decomposition import PCA

    X = np.asarray(X, dtype=np.float64)
    if len(X) >= 2 and X.shape[1] >= 2 and np.ptp(X, axis=0).any():
        pca = PCA(n_components=2)
        return pca.fit_transform(X), pca.explained_variance_ratio_
    return np.zeros((len(X), 2)), np.zeros(2)


def pca_scatter(X, labels, *, title: str = "", classes=None):
    """2-D PCA projection of the rows of ``X``, a colour and a marker per class, with a legend.

    The axes say the share of the variance they hold; the legend gives each class's count. With fewer
    than two rows or two columns, or constant columns, every point is drawn at the origin.

    Parameters
    ----------
    X : (n, d) array_like of float
        One descriptor vector per shape.
    labels : (n,) array_like
        The class of each shape.
    title : str, default ""
        The axes' title.
    classes : sequence, optional
        The classes drawn, in this order (colours and markers follow it); default: the labels' order
        of first appearance. A label not among them is not drawn.

    Returns
    -------
    matplotlib.figure.Figure
        One axes.

    See Also
    --------
    pca_grid : one panel per descriptor.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> X = np.vstack([rng.normal(0.0, 1.0, (5, 3)), rng.normal(3.0, 1.0, (5, 3))])
    >>> fig = pca_scatter(X, ["a"] * 5 + ["b"] * 5, title="toy")
    >>> ax = fig.axes[0]
    >>> ax.get_xlabel(), [t.get_text() for t in ax.get_legend().get_texts()]
    ('PC 1 (90.7% of variance)', ['a (5)', 'b (5)'])
    """
    plt = _plt()
    labels = np.asarray(labels)
    classes = list(dict.fromkeys(labels)) if classes is None else list(classes)
    fig, ax = plt.subplots(figsize=(6.4, 5.2))
    Y, ev = _pca(X)
    colors, markers = class_colors(classes), class_markers(classes)
    for c in classes:
        sel = labels == c
        ax.scatter(Y[sel, 0], Y[sel, 1], s=30, color=colors[c], marker=markers[c], label=f"{c} ({int(sel.sum())})",
                   edgecolor="k", linewidth=0.3, alpha=0.85)
    ax.set_xlabel(f"PC 1 ({100 * ev[0]:.1f}% of variance)")
    ax.set_ylabel(f"PC 2 ({100 * ev[1]:.1f}% of variance)")
    ax.set_title(title)
    ax.legend(title="class", fontsize=8, title_fontsize=9, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    return fig


def distance_matrix(D, labels, *, title: str = "", classes=None):
    """The pairwise distance matrix, rows and columns ordered by class, with class ticks and a colour bar.

    Within a class the shapes keep their order; white lines separate the classes, and the colour map is
    :data:`DISTANCE_CMAP`.

    Parameters
    ----------
    D : (n, n) array_like of float
        The distances (:func:`~specdesc.evaluation.pairwise_distances`).
    labels : (n,) array_like
        The class of each shape.
    title : str, default ""
        The axes' title.
    classes : sequence, optional
        The order of the classes; default: the labels' order of first appearance. Every label must be
        among them.

    Returns
    -------
    matplotlib.figure.Figure
        The matrix's axes and its colour bar's.

    Raises
    ------
    KeyError
        A label is not in ``classes``.

    See Also
    --------
    distance_grid : one panel per descriptor.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.array([0.0, 1.0, 10.0, 11.0])
    >>> fig = distance_matrix(np.abs(x[:, None] - x[None, :]), ["b", "a", "b", "a"], classes=["a", "b"])
    >>> len(fig.axes), [t.get_text() for t in fig.axes[0].get_yticklabels()]
    (2, ['a', 'b'])
    """
    plt = _plt()
    D = np.asarray(D, dtype=np.float64)
    labels = np.asarray(labels)
    classes = list(dict.fromkeys(labels)) if classes is None else list(classes)
    rank = {c: i for i, c in enumerate(classes)}
    order = np.argsort([rank[x] for x in labels], kind="stable")
    fig, ax = plt.subplots(figsize=(6.4, 5.6))
    im = ax.imshow(D[np.ix_(order, order)], cmap=DISTANCE_CMAP, interpolation="nearest")
    cb = fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04)
    cb.set_label("distance")
    sl = labels[order]
    bounds = [0] + [i for i in range(1, len(sl)) if sl[i] != sl[i - 1]] + [len(sl)]
    mids = [(a + b - 1) / 2 for a, b in zip(bounds[:-1], bounds[1:])]
    for b in bounds[1:-1]:
        ax.axhline(b - 0.5, color="w", lw=0.6)
        ax.axvline(b - 0.5, color="w", lw=0.6)
    names = [sl[a] for a in bounds[:-1]]
    ax.set_xticks(mids, names, rotation=60, ha="right", fontsize=8)
    ax.set_yticks(mids, names, fontsize=8)
    ax.set_xlabel("shape (grouped by class)")
    ax.set_ylabel("shape (grouped by class)")
    ax.set_title(title)
    fig.tight_layout()
    return fig


def confusion(cm, classes, *, title: str = "", normalize: bool = True):
    """A confusion matrix (rows: true class), as fractions of each row when ``normalize``.

    Each non-zero cell is written in (a fraction to two decimals, or the count).

    Parameters
    ----------
    cm : (k, k) array_like of int
        Counts, rows the true class and columns the predicted one
        (:func:`~specdesc.evaluation.cross_validate`'s ``confusion``).
    classes : sequence of str
        The ``k`` class names, in the rows' order.
    title : str, default ""
        The axes' title.
    normalize : bool, default True
        Divide each row by its total (the colour scale then runs from 0 to 1).

    Returns
    -------
    matplotlib.figure.Figure
        The matrix's axes and its colour bar's.

    See Also
    --------
    specdesc.evaluation.classify : where the counts come from.

    Examples
    --------
    >>> fig = confusion([[5, 1], [0, 6]], ["a", "b"])
    >>> [t.get_text() for t in fig.axes[0].texts], fig.axes[1].get_ylabel()
    (['0.83', '0.17', '1.00'], 'fraction of the true class')
    >>> [t.get_text() for t in confusion([[5, 1], [0, 6]], ["a", "b"], normalize=False).axes[0].texts]
    ['5', '1', '6']
    """
    plt = _plt()
    cm = np.asarray(cm, dtype=np.float64)
    M = cm / np.maximum(cm.sum(axis=1, keepdims=True), 1) if normalize else cm
    fig, ax = plt.subplots(figsize=(1.0 + 0.5 * len(classes) + 1.5, 0.5 * len(classes) + 1.8))
    im = ax.imshow(M, cmap="Greens", vmin=0, vmax=1 if normalize else None)
    cb = fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04)
    cb.set_label("fraction of the true class" if normalize else "count")
    for i in range(len(classes)):
        for j in range(len(classes)):
            if cm[i, j]:
                ax.text(j, i, f"{M[i, j]:.2f}" if normalize else f"{int(cm[i, j])}", ha="center", va="center",
                        fontsize=7, color="w" if M[i, j] > 0.6 * (M.max() or 1) else "k")
    ax.set_xticks(range(len(classes)), classes, rotation=60, ha="right", fontsize=8)
    ax.set_yticks(range(len(classes)), classes, fontsize=8)
    ax.set_xlabel("predicted class")
    ax.set_ylabel("true class")
    ax.set_title(title)
    fig.tight_layout()
    return fig


def save(fig, path: str | Path, dpi: int = 120) -> Path:
    """Save ``fig`` to ``path`` and close it.

    A figure laid out by its own engine (constrained or tight) is saved as it is laid out; the others are
    cropped to what they draw (``bbox_inches="tight"``, which costs a second drawing of the figure).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or Path
        Where to write it; the format follows the suffix (``.png``, ``.pdf``, ``.svg``, ...). Missing
        parent directories are made.
    dpi : int, default 120
        Resolution of a raster format.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> fig = confusion([[5, 1], [0, 6]], ["a", "b"])
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     out = save(fig, Path(tmp) / "figures" / "confusion.png")
    ...     print(out.name, out.is_file())
    confusion.png True
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, bbox_inches=None if fig.get_layout_engine() is not None else "tight")
    _plt().close(fig)
    return path


def _grid(n: int, ncols: int | None = None, size=(3.6, 3.3)):
    """A figure of ``n`` panels in rows of ``ncols`` (constrained layout: titles, colour bars and
    legends placed without overlap and without blank bands)."""
    plt = _plt()
    ncols = ncols or min(n, 5)
    nrows = (n + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(size[0] * ncols + 1.6, size[1] * nrows + 0.4), squeeze=False,
                             layout="constrained")
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    return fig, axes.ravel()[:n]


def pca_grid(panels: dict, *, title: str = "", classes=None, ncols: int | None = None):
    """One 2-D PCA panel per entry ``title -> (X, labels)``, a colour and a marker per class, one
    shared class legend; ``ncols`` per row; each axis labelled with its share of the variance.

    Parameters
    ----------
    panels : dict
        Panel title -> ``(X, labels)``: an (n, d) feature matrix and its (n,) classes.
    title : str, default ""
        The figure's title.
    classes : sequence, optional
        The classes drawn, in this order; default: every panel's labels in order of first appearance.
    ncols : int, optional
        Panels per row; default: up to 5.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per panel (and blank ones filling the last row), constrained layout.

    See Also
    --------
    pca_scatter : one panel.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> X = np.vstack([rng.normal(0.0, 1.0, (5, 3)), rng.normal(3.0, 1.0, (5, 3))])
    >>> y = ["a"] * 5 + ["b"] * 5
    >>> fig = pca_grid({"one": (X, y), "two": (X ** 2, y)}, title="two descriptors")
    >>> [ax.get_title() for ax in fig.axes], [t.get_text() for t in fig.legends[0].get_texts()]
    (['one', 'two'], ['a', 'b'])
    """
    fig, axes = _grid(len(panels), ncols)
    all_labels = np.concatenate([np.asarray(l) for _, l in panels.values()]) if panels else np.array([])
    classes = list(dict.fromkeys(all_labels)) if classes is None else list(classes)
    colors, markers = class_colors(classes), class_markers(classes)
    for ax, (name, (X, labels)) in zip(axes, panels.items()):
        labels = np.asarray(labels)
        Y, ev = _pca(X)
        for c in classes:
            sel = labels == c
            ax.scatter(Y[sel, 0], Y[sel, 1], s=16, color=colors[c], marker=markers[c], edgecolor="k", linewidth=0.2,
                       alpha=0.85)
        ax.set_title(name, fontsize=10)
        ax.set_xlabel(f"PC 1 ({100 * ev[0]:.0f}%)", fontsize=8)
        ax.set_ylabel(f"PC 2 ({100 * ev[1]:.0f}%)", fontsize=8)
        ax.tick_params(labelsize=7)
    handles = [_plt().Line2D([], [], marker=markers[c], ls="", color=colors[c], markeredgecolor="k", label=c)
               for c in classes]
    fig.legend(handles=handles, title="class", loc="outside right center", fontsize=8, title_fontsize=9)
    fig.suptitle(title)
    return fig


def distance_grid(panels: dict, *, title: str = "", classes=None, ncols: int | None = None):
    """One class-ordered distance matrix per entry ``title -> (D, labels)``, each with its colour bar.

    Parameters
    ----------
    panels : dict
        Panel title -> ``(D, labels)``: an (n, n) distance matrix and its (n,) classes.
    title : str, default ""
        The figure's title.
    classes : sequence, optional
        The order of the classes (those a panel lacks are skipped; every label must be among them);
        default: each panel's labels in order of first appearance.
    ncols : int, optional
        Panels per row; default: up to 5.

    Returns
    -------
    matplotlib.figure.Figure
        A matrix and a colour bar per panel, constrained layout.

    Raises
    ------
    KeyError
        A label is not in ``classes``.

    See Also
    --------
    distance_matrix : one panel, with its class boundaries.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.array([0.0, 1.0, 10.0, 11.0])
    >>> D = np.abs(x[:, None] - x[None, :])
    >>> fig = distance_grid({"one": (D, ["a", "a", "b", "b"]), "two": (D ** 2, ["a", "a", "b", "b"])}, ncols=1)
    >>> [ax.get_title() for ax in fig.axes]  # two matrices, then their colour bars
    ['one', 'two', '', '']
    """
    fig, axes = _grid(len(panels), ncols)
    for ax, (name, (D, labels)) in zip(axes, panels.items()):
        D, labels = np.asarray(D, dtype=np.float64), np.asarray(labels)
        cls = list(dict.fromkeys(labels)) if classes is None else [c for c in classes if c in set(labels)]
        rank = {c: i for i, c in enumerate(cls)}
        order = np.argsort([rank[x] for x in labels], kind="stable")
        im = ax.imshow(D[np.ix_(order, order)], cmap=DISTANCE_CMAP, interpolation="nearest")
        cb = fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04)
        cb.ax.tick_params(labelsize=7)
        sl = labels[order]
        bounds = [0] + [i for i in range(1, len(sl)) if sl[i] != sl[i - 1]] + [len(sl)]
        mids = [(a + b - 1) / 2 for a, b in zip(bounds[:-1], bounds[1:])]
        ax.set_xticks(mids, [sl[a] for a in bounds[:-1]], rotation=70, fontsize=6)
        ax.set_yticks(mids, [sl[a] for a in bounds[:-1]], fontsize=6)
        ax.set_title(name, fontsize=10)
    fig.suptitle(title)
    return fig


#: the line styles :func:`curves` cycles through (with ten colours: no two of 20 lines alike)
LINE_STYLES = ("-", "--", "-.", ":")


def curves(panels: dict, *, xlabel: str, ylabel: str, title: str = "", logx: bool = False,
           references: dict | None = None, ncols: int | None = None, failed: dict | None = None):
    """One panel per entry ``title -> {line: (x, y)}``; ``references`` (``title -> {line: y}``) draws
    each line's reference value as a dashed horizontal line of the same colour; ``failed``
    (``title -> {line: [x, ...]}``) marks the x where a line has no value because the computation
    failed, as a cross of its colour on the x axis (a missing point is never left unexplained).

    Every line keeps one colour, line style and (hollow) marker across the panels, and one legend names
    them all; colour and style together tell up to 20 lines apart.

    Parameters
    ----------
    panels : dict
        Panel title -> ``{line: (x, y)}``; a None in ``y`` leaves a gap.
    xlabel : str
        Every panel's x label.
    ylabel : str
        Every panel's y label.
    title : str, default ""
        The figure's title.
    logx : bool, default False
        A logarithmic x axis.
    references : dict, optional
        Panel title -> ``{line: y}``: dashed horizontal lines (None or NaN: none).
    ncols : int, optional
        Panels per row; default: up to 5.
    failed : dict, optional
        Panel title -> ``{line: [x, ...]}``: the x where the line failed, marked with crosses (the legend
        then says "every shape failed").

    Returns
    -------
    matplotlib.figure.Figure
        One axes per panel, constrained layout.

    Examples
    --------
    >>> fig = curves({"noise": {"lesi": ([1, 2, 3], [0.9, 0.8, None]), "gps": ([1, 2, 3], [0.7, 0.6, 0.5])}},
    ...              xlabel="strength", ylabel="mAP", references={"noise": {"lesi": 0.95}},
    ...              failed={"noise": {"lesi": [3]}})
    >>> [t.get_text() for t in fig.legends[0].get_texts()]
    ['lesi', 'gps', 'every shape failed']
    """
    plt = _plt()
    fig, axes = _grid(len(panels), ncols, size=(4.6, 3.6))
    names = list(dict.fromkeys(k for lines in panels.values() for k in lines))
    # ten distinct colours (tab20's paired shades were hard to tell apart), and a line style and marker
    # of each line's own, so that a line drawn over another (equal values) still shows both
    cmap = plt.get_cmap("tab10")
    color = {k: cmap(i % 10) for i, k in enumerate(names)}
    style = {k: LINE_STYLES[i % len(LINE_STYLES)] for i, k in enumerate(names)}
    marker = {k: "osD^v<>px*hH"[i % 12] for i, k in enumerate(names)}  # no two lines alike in print either
    for ax, (name, lines) in zip(axes, panels.items()):
        for k, (x, y) in lines.items():
            y = np.array([np.nan if v is None else v for v in y], dtype=float)
            ax.plot(x, y, marker=marker[k], ms=4, color=color[k], ls=style[k], label=k, mfc="none")
            bad = (failed or {}).get(name, {}).get(k) or []
            if bad:  # at the foot of the axes, whatever the y range
                ax.plot(bad, [0.02] * len(bad), "x", ms=7, mew=1.6, color=color[k], clip_on=False,
                        transform=ax.get_xaxis_transform())
            ref = (references or {}).get(name, {}).get(k)
            if ref is not None and np.isfinite(ref):
                ax.axhline(ref, color=color[k], ls="--", lw=0.9, alpha=0.8)
        if logx:
            ax.set_xscale("log")
        ax.set_title(name, fontsize=10)
        ax.set_xlabel(xlabel, fontsize=9)
        ax.set_ylabel(ylabel, fontsize=9)
        ax.tick_params(labelsize=8)
        ax.grid(alpha=0.3)
    handles = [plt.Line2D([], [], marker=marker[k], color=color[k], ls=style[k], mfc="none", label=k) for k in names]
    if any(xs for lines in (failed or {}).values() for xs in lines.values()):
        handles.append(plt.Line2D([], [], marker="x", ls="", mew=1.6, color="0.3", label="every shape failed"))
    fig.suptitle(title)
    fig.legend(handles=handles, loc="outside right center", fontsize=8)
    return fig


def sensitivity(panels: dict, *, ylabel: str = "mAP", title: str = "", marks: dict | None = None):
    """One panel per search axis ``axis -> {line: (values, y)}``: the values as evenly spaced
    categories in their order (a number, a rule or a pair alike), one line per dataset; ``marks``
    (``axis -> value``) draws a dashed vertical line at the default's value.

    Parameters
    ----------
    panels : dict
        Search axis -> ``{line: (values, y)}`` (:func:`~specdesc.evaluation.tuning.profile`'s output
        per line); the first line's values are the panel's categories, and every other line's values
        must be among them. A None in ``y`` leaves a gap.
    ylabel : str, default "mAP"
        Every panel's y label.
    title : str, default ""
        The figure's title.
    marks : dict, optional
        Search axis -> the default's value (compared as strings; a value not among the categories is
        not drawn).

    Returns
    -------
    matplotlib.figure.Figure
        One axes per axis, up to 4 per row, constrained layout.

    Raises
    ------
    ValueError
        A line has a value that the panel's first line lacks.

    See Also
    --------
    specdesc.evaluation.tuning.profile : the values and best scores of one axis.

    Examples
    --------
    >>> fig = sensitivity({"n_eigs": {"A": ([10, 33, 50], [0.5, 0.6, 0.55]), "B": ([10, 33, 50], [0.4, None, 0.45])},
    ...                    "t_rule": {"A": (["dmax", "median"], [0.6, 0.58])}}, marks={"n_eigs": 33})
    >>> [t.get_text() for t in fig.axes[0].get_xticklabels()], [t.get_text() for t in fig.legends[0].get_texts()]
    (['10', '33', '50'], ['A', 'B', 'default'])
    """
    plt = _plt()
    fig, axes = _grid(len(panels), min(len(panels), 4), size=(3.4, 2.9))
    names = list(dict.fromkeys(k for lines in panels.values() for k in lines))
    cmap = plt.get_cmap("tab10")
    for ax, (axis, lines) in zip(axes, panels.items()):
        ticks: list[str] = []
        for i, (k, (xs, y)) in enumerate(lines.items()):
            ticks = ticks or [str(x) for x in xs]
            pos = [ticks.index(str(x)) for x in xs]
            yy = np.array([np.nan if v is None else v for v in y], dtype=float)
            ax.plot(pos, yy, marker="osD^v"[names.index(k) % 5], ms=4, color=cmap(names.index(k) % 10), label=k)
        mark = (marks or {}).get(axis)
        if mark is not None and str(mark) in ticks:
            ax.axvline(ticks.index(str(mark)), color="0.5", ls="--", lw=0.9)
        ax.set_xticks(range(len(ticks)))
        ax.set_xticklabels(ticks, rotation=30 if max(map(len, ticks), default=0) > 6 else 0, ha="right"
                           if max(map(len, ticks), default=0) > 6 else "center", fontsize=7)
        ax.set_title(axis, fontsize=9)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.tick_params(axis="y", labelsize=7)
        ax.grid(alpha=0.3)
    handles = [plt.Line2D([], [], marker="osD^v"[i % 5], color=cmap(i % 10), label=k) for i, k in enumerate(names)]
    handles.append(plt.Line2D([], [], color="0.5", ls="--", label="default"))
    fig.suptitle(title, fontsize=10)
    fig.legend(handles=handles, loc="outside right center", fontsize=8)
    return fig


def _surface_axes(fig, nrows, ncols, i):
    ax = fig.add_subplot(nrows, ncols, i + 1, projection="3d")
    ax.set_axis_off()
    return ax


def _points_of(shape) -> np.ndarray:
    return np.asarray(shape.verts if getattr(shape, "kind", "mesh") == "mesh" else shape.points)


def _fit_view(ax, pts: np.ndarray, view) -> None:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    mid, half = (lo + hi) / 2, (hi - lo).max() / 2 or 1.0
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), mid):
        setter(c - half, c + half)
    ax.set_box_aspect((1, 1, 1), zoom=1.4)
    ax.view_init(*view)


def surfaces(panels: dict, *, title: str = "", ncols: int | None = None, cmap: str = "viridis",
             view=(20, -60), size: float = 2.6, colorbar: bool = False, share_rows: bool = False,
             centred: bool = False):
    """One 3-D panel per entry ``title -> (shape, values)``: a mesh drawn as its triangles, coloured by
    ``values`` per vertex (each face the mean of its corners), or shaded grey when ``values`` is None;
    a point cloud as its points, coloured likewise. Each panel is scaled to its own shape, equal axes;
    ``colorbar`` adds one per panel (values are not comparable across panels unless the caller says so).
    A panel whose shape is None shows its ``values`` as text: why that shape is missing. With
    ``share_rows`` the panels of a row share one scale (a scaled or cut shape then looks it). With
    ``centred`` (signed values: eigenfunctions) each panel's colour scale is symmetric about 0, so that a
    diverging ``cmap``'s middle colour is zero and the two signs read as two colours.

    Parameters
    ----------
    panels : dict
        title -> ``(shape, values)``: a Mesh or PointCloud and an (n,) array per vertex (or None: grey), or
        ``(None, reason)`` for a shape that could not be made.
    title : str, optional
        The figure's title.
    ncols : int, optional
        Panels per row (default: up to 4).
    cmap : str, default "viridis"
    view : (float, float), default (20, -60)
        Elevation and azimuth, in degrees.
    size : float, default 2.6
        Inches per panel.
    colorbar : bool, default False
    share_rows : bool, default False
    centred : bool, default False

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> m = icosphere(1)
    >>> fig = surfaces({"z": (m, m.verts[:, 2]), "missing": (None, "no such file")}, centred=True, colorbar=True)
    >>> len(fig.axes)  # two panels and one colour bar
    3
    """
    plt = _plt()
    from matplotlib import colors
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    n = len(panels)
    ncols = ncols or min(n, 4)
    nrows = (n + ncols - 1) // ncols
    fig = plt.figure(figsize=(size * ncols + (0.6 * ncols if colorbar else 0), size * nrows + 0.5),
                     layout="constrained")
    cm = plt.get_cmap(cmap)
    items = list(panels.items())
    row_pts = {}
    if share_rows:
        for i, (_, (shape, _v)) in enumerate(items):
            if shape is not None:
                row_pts.setdefault(i // ncols, []).append(_points_of(shape))
        row_pts = {r: np.vstack(p) for r, p in row_pts.items()}
    for i, (name, (shape, values)) in enumerate(items):
        ax = _surface_axes(fig, nrows, ncols, i)
        if shape is None:  # a shape that could not be made: the panel says why
            ax.text2D(0.5, 0.5, "\n".join(textwrap.wrap(str(values), 28)), ha="center", va="center", fontsize=7,
                      color="0.3", transform=ax.transAxes)
            ax.set_title(name, fontsize=8)
            continue
        pts = _points_of(shape)
        vals = None if values is None else np.asarray(values, dtype=float)
        if vals is None:
            norm = colors.Normalize(0, 1)
        elif centred:
            top = float(np.nanpercentile(np.abs(vals), 99)) or 1.0
            norm = colors.Normalize(-top, top)
        else:
            norm = colors.Normalize(*np.nanpercentile(vals, [1, 99]))
        if getattr(shape, "kind", "mesh") == "mesh":
            tri = pts[shape.faces]
            if vals is None:
                nrm = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
                nrm /= np.linalg.norm(nrm, axis=1, keepdims=True) + 1e-300
                shade = 0.35 + 0.6 * np.abs(nrm @ np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8]))
                fc = np.column_stack([shade, shade, shade * 1.02, np.ones_like(shade)]).clip(0, 1)
            else:
                fc = cm(norm(vals[shape.faces].mean(axis=1)))
            ax.add_collection3d(Poly3DCollection(tri, facecolors=fc, edgecolors="none", linewidths=0))
        else:
            dot = float(np.clip(2500.0 / len(pts), 0.05, 3.0))  # as dense-looking at 2,000 points as at 10,000
            if vals is None:  # grey by depth along the view, so the cloud's shape reads
                el, az = np.radians(view[0]), np.radians(view[1])
                depth = pts @ np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
                col = plt.get_cmap("Greys")(0.35 + 0.5 * (depth - depth.min()) / (np.ptp(depth) or 1.0))
            else:
                col = cm(norm(vals))
            ax.scatter(*pts.T, s=dot, c=col, depthshade=False, linewidths=0)
        _fit_view(ax, row_pts.get(i // ncols, pts), view)
        ax.set_title(name, fontsize=8)
        if colorbar and vals is not None:
            fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cm), ax=ax, shrink=0.6, pad=0.0)
    fig.suptitle(title, fontsize=10)
    return fig


def cutaway(solid, values=None, *, normal=(1.0, 0.0, 0.0), keep: float = 0.5):
    """A solid cut open by a plane: the boundary of the tetrahedra on one side, and the values on it.

    The surface returned is the kept part's boundary: the solid's own surface on that side and, where
    the plane cut it, the inside (its values are those of the interior vertices there). Draw it with
    :func:`surfaces` (``{"cut": cutaway(solid, phi)}``).

    Parameters
    ----------
    solid : TetMesh
    values : (n_verts,) array, optional
        One value per vertex of the solid (an eigenfunction); None: no values.
    normal : (3,) array_like, default (1, 0, 0)
        The tetrahedra whose centroids lie furthest along it are removed.
    keep : float, default 0.5
        The fraction of the tetrahedra kept (by centroid along ``normal``), in (0, 1].

    Returns
    -------
    surface : Mesh
        The kept part's boundary, outward.
    values : (surface.n_verts,) array or None
        ``values`` at its vertices.

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere
    >>> from specdesc.mesh.tetrahedralize import tetrahedralize
    >>> ball = tetrahedralize(icosphere(2), mesher="lattice", edge_length=1.0, cache=False)
    >>> half, z = cutaway(ball, ball.verts[:, 2])
    >>> bool(half.verts[:, 0].max() < 0.5), half.is_closed(), len(z) == half.n_verts
    (True, True, True)
    """
    from ..mesh.tetmesh import TetMesh

    if not 0 < keep <= 1:
        raise ValueError(f"keep must be in (0, 1], got {keep}")
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    tets = np.asarray(solid.tets)
    along = np.asarray(solid.verts)[tets].mean(axis=1) @ n
    part = tets[along <= np.quantile(along, keep)]
    used, inv = np.unique(part, return_inverse=True)
    piece = TetMesh(np.asarray(solid.verts)[used], inv.reshape(part.shape), name=getattr(solid, "name", None))
    surface = piece.boundary()
    vals = None if values is None else np.asarray(values, dtype=float)[used][piece.boundary_vertices]
    return surface, vals


def scale_spectra(rows: dict, *, factor: float, title: str = ""):
    """The paper's Figure 2: per descriptor row, the spectrum of a shape and of its scaled copy,
    their logarithms, and the normalized spectra ``log l_i - log l_1``.

    Parameters
    ----------
    rows : dict
        Name -> ``(evals_original, evals_scaled)``: two (k,) arrays of positive (nonzero) eigenvalues.
    factor : float
        The scale factor, for the legend.
    title : str, default ""
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes per row (spectrum, log spectrum, normalized spectrum), constrained layout.

    References
    ----------
    .. [1] F. S. Bashiri, R. Rostami, P. Peissig, R. M. D'Souza, Z. Yu, "An Application of Manifold
       Learning in Global Shape Descriptors", Algorithms 12(8), 2019 (Figure 2).

    Examples
    --------
    Scaling a surface by 2 divides its Laplace-Beltrami eigenvalues by 4, which the normalized spectrum
    does not see:

    >>> import numpy as np
    >>> lam = np.array([2.0, 6.0, 6.0, 12.0])
    >>> fig = scale_spectra({"sphere": (lam, lam / 4.0)}, factor=2.0)
    >>> [ax.get_title() for ax in fig.axes]
    ['sphere: spectrum', 'sphere: log spectrum', 'sphere: normalized spectrum']
    """
    plt = _plt()
    fig, axes = plt.subplots(len(rows), 3, figsize=(12, 3.2 * len(rows)), squeeze=False, layout="constrained")
    for r, (name, (a, b)) in enumerate(rows.items()):
        a, b = np.asarray(a, float), np.asarray(b, float)
        i = np.arange(1, len(a) + 1)
        panels = [(a, b, "eigenvalue", "spectrum"), (np.log(a), np.log(b), "log eigenvalue", "log spectrum"),
                  (np.log(a) - np.log(a[0]), np.log(b) - np.log(b[0]), "log(l_i) - log(l_1)", "normalized spectrum")]
        for c, (ya, yb, ylab, what) in enumerate(panels):
            ax = axes[r, c]
            ax.plot(i, ya, "o-", color="tab:blue", ms=3, label="original")
            ax.plot(i, yb, "s--", color="tab:red", ms=3, label=f"scaled by {factor:g}")
            ax.set_xlabel("index i")
            ax.set_ylabel(ylab)
            ax.set_title(f"{name}: {what}", fontsize=10)
            ax.legend(fontsize=8)
    fig.suptitle(title)
    return fig
