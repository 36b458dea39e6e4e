"""Tuning a descriptor fairly: its declared search space, scored by retrieval, chosen on one dataset.

Every descriptor declares a small search space on its class (``Descriptor.search_space``): axis ->
values. An axis is

* a constructor parameter (``"n_eigs"``),
* several parameters that move together, joined by ``+`` (``"t_min+t_max": [(0.01, 1.0), ...]``),
* a parameter of the operator it reads (``"operator_params.t_rule"``),
* or ``"distance"``, the distance the retrieval compares descriptors with (it changes no feature).

:func:`grid` makes the settings of a space (its Cartesian product, the descriptor's defaults always
among them and first), each checked by building it; the ones the descriptor refuses are returned
apart, with the reason. Settings that differ only in distance share one feature matrix
(:attr:`Setting.features`), so a dataset's grid needs one feature set per distinct descriptor, and
since the pipeline serves all descriptors of a shape with one solve per operator spec, one solve per
shape and operator spec.

Choosing never looks at the data it is reported on:

* :func:`choose` picks the setting of highest ``metric`` (mAP) on a source dataset, the earliest of
  equals (the default first); the transferred score is that setting's on another dataset;
* the oracle, the best setting on the reported dataset itself, is an upper bound, not a result;
* :func:`nested_cv` gives a linear SVM's accuracy with the setting and ``C`` chosen in an inner
  cross-validation of each outer training fold only.

Moving a default takes two datasets that agree (:func:`propose_default`): ``experiment=tuning``
applies that rule, which a notebook can call on its own scores.
"""

from __future__ import annotations

import itertools
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import SpecdescError
from .fitted import is_fold_features

#: the axis that chooses the retrieval distance
DISTANCE = "distance"
#: the prefix of an axis on the operator's parameters
OPERATOR = "operator_params."
#: the retrieval scores a tuning table keeps
SCORES = ("mAP", "FT", "NN", "ST", "E", "DCG")
#: the SVM's C values an inner cross-validation tries by default (the first is the untuned default)
C_GRID = (1.0, 0.1, 10.0)


@dataclass(frozen=True)
class Setting:
    """One point of a descriptor's search space.

    A frozen dataclass: its fields are also its attributes. :func:`grid` makes the settings of a space,
    :func:`default_setting` the default one.

    Parameters
    ----------
    descriptor : str
        The registry name.
    values : tuple of (axis, value)
        The value of every axis of the space, in the space's order (coupled axes give a tuple).
    distance : str, default "euclidean"
        The retrieval distance (the value of the ``distance`` axis when there is one).
    default : bool, default False
        Whether every axis is at the descriptor's default: True for the setting
        :func:`default_setting` makes, the first of a grid.

    See Also
    --------
    grid : the settings of a search space.

    Examples
    --------
    >>> s = Setting("lesi", (("n_eigs", 50), ("operator_params.t_rule", "median")))
    >>> s.label
    'n_eigs=50, operator_params.t_rule=median'
    >>> s.kwargs()
    {'n_eigs': 50, 'operator_params': {'t_rule': 'median'}}
    >>> s.features, s.distance, s.default
    ('lesi[n_eigs=50, operator_params.t_rule=median]', 'euclidean', False)
    """

    descriptor: str
    values: tuple
    distance: str = "euclidean"
    default: bool = False

    def kwargs(self) -> dict[str, Any]:
        """The descriptor's constructor keywords of this setting (operator parameters merged into
        ``operator_params``).

        The ``distance`` axis gives no keyword, and a coupled axis (``"t_min+t_max"``) gives one per
        parameter it joins.

        Returns
        -------
        dict
            Parameter name -> value, for :meth:`build`.

        Examples
        --------
        >>> Setting("heat_trace", (("t_min+t_max", (0.003, 0.3)), ("distance", "l1"))).kwargs()
        {'t_min': 0.003, 't_max': 0.3}
        """
        out: dict[str, Any] = {}
        ops: dict[str, Any] = {}
        for axis, value in self.values:
            if axis == DISTANCE:
                continue
            for name, v in zip(axis.split("+"), value if "+" in axis else (value,)):
                if name.startswith(OPERATOR):
                    ops[name[len(OPERATOR):]] = v
                else:
                    out[name] = v
        if ops:
            out["operator_params"] = {**(out.get("operator_params") or {}), **ops}
        return out

    def build(self):
        """The Descriptor of this setting.

        Returns
        -------
        Descriptor
            The registry's descriptor built with :meth:`kwargs` (its other parameters at their defaults).

        Raises
        ------
        SpecdescError
            The descriptor refuses these parameters.

        Examples
        --------
        >>> d = Setting("heat_trace", (("t_min+t_max", (0.003, 0.3)),)).build()
        >>> type(d).__name__, d.t_min, d.t_max, d.n_eigs
        ('HeatTrace', 0.003, 0.3, 100)
        """
        from ..descriptors import DESCRIPTORS

        return DESCRIPTORS.build(self.descriptor, **self.kwargs())

    @property
    def label(self) -> str:
        """``axis=value`` for every axis, comma-separated: how reports name the setting."""
        return ", ".join(f"{a}={format_value(v)}" for a, v in self.values) or "defaults"

    @property
    def features(self) -> str:
        """A key shared by the settings that have the same features (all axes but the distance)."""
        return f"{self.descriptor}[" + ", ".join(f"{a}={format_value(v)}" for a, v in self.values if a != DISTANCE) + "]"

    def changed(self) -> str:
        """The axes where this setting leaves the descriptor's default, ``axis=value`` (``defaults``: none).

        The defaults are :func:`default_setting`'s, and values are compared by :func:`same_value`.

        Returns
        -------
        str
            ``axis=value`` of every axis moved, comma-separated, or ``"defaults"``.

        Examples
        --------
        >>> Setting("lesi", (("n_eigs", 50), ("operator_params.t_rule", "dmax"))).changed()
        'n_eigs=50'
        >>> Setting("lesi", (("n_eigs", 33),)).changed()
        'defaults'
        """
        base = dict(default_setting(self.descriptor, [a for a, _ in self.values]).values)
        moved = [f"{a}={format_value(v)}" for a, v in self.values if not same_value(base.get(a), v)]
        return ", ".join(moved) or "defaults"


def format_value(v) -> str:
    """A value as reports show it: floats in ``%g`` form, tuples and lists in parentheses.

    Parameters
    ----------
    v : object
        A value of a search axis (a number, a string, a bool, or a tuple or list of them).

    Returns
    -------
    str
        ``f"{v:g}"`` for a float, ``"(a, b, ...)"`` (each formatted alike) for a tuple or list,
        ``str(v)`` otherwise.

    See Also
    --------
    same_value : equality by this form.

    Examples
    --------
    >>> format_value(0.01), format_value(1e-5), format_value(100.0), format_value(True)
    ('0.01', '1e-05', '100', 'True')
    >>> format_value((0.003, 0.3))
    '(0.003, 0.3)'
    """
    if isinstance(v, (tuple, list)):
        return "(" + ", ".join(format_value(x) for x in v) + ")"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def same_value(a, b) -> bool:
    """Equal as a report shows them (0.01 and 1e-2 alike, True and 1 not).

    Parameters
    ----------
    a, b : object
        Two values of a search axis.

    Returns
    -------
    bool
        Whether :func:`format_value` writes them alike (so 1 and 1.0 are equal too).

    Examples
    --------
    >>> same_value(0.01, 1e-2), same_value(True, 1), same_value(50, 50.0)
    (True, False, True)
    """
    return format_value(a) == format_value(b)


def _cls(descriptor):
    from ..descriptors import DESCRIPTORS

    return DESCRIPTORS.get(descriptor) if isinstance(descriptor, str) else descriptor


def search_space(descriptor, override: Mapping[str, Any] | None = None, *,
                 declared: Mapping[str, Any] | None = None) -> dict[str, list]:
    """The search space of ``descriptor`` (a registry name or class): its declared
    ``search_space`` (or ``declared``), with the axes of ``override`` replacing (or adding) axes; an
    axis set to None or an empty list is removed. Every axis name is checked against the
    descriptor's parameters.

    Parameters
    ----------
    descriptor : str or Descriptor class
        A registry name, or the class.
    override : mapping, optional
        axis -> list of values (None or ``[]``: remove the axis).
    declared : mapping, optional
        The space to start from instead of the class's ``search_space``.

    Returns
    -------
    dict
        axis -> list of values, the declared axes first, in their order.

    Raises
    ------
    SpecdescError
        An axis of ``override`` set to a single value (a string or a non-sequence) rather than a list;
        an axis that names neither a parameter of the descriptor, an operator parameter
        (``operator_params.NAME``, not checked further) nor ``distance``; a value of a coupled axis that
        does not list one value per parameter.

    See Also
    --------
    grid : the settings of the space.

    Examples
    --------
    >>> search_space("lesi")
    {'n_eigs': [10, 20, 33, 50, 66, 100], 'operator_params.t_rule': ['dmax', 'median']}
    >>> search_space("lesi", {"n_eigs": [20, 50], "operator_params.t_rule": None})
    {'n_eigs': [20, 50]}
    >>> try:
    ...     search_space("lesi", {"n_eig": [20]})
    ... except SpecdescError as e:
    ...     print(str(e)[:57])
    lesi: search axis 'n_eig' names 'n_eig', which is not one
    """
    cls = _cls(descriptor)
    base = getattr(cls, "search_space", {}) if declared is None else declared
    space = {k: list(v) for k, v in dict(base or {}).items()}
    for k, v in (override or {}).items():
        if v is None or (isinstance(v, Sequence) and not isinstance(v, str) and len(v) == 0):
            space.pop(str(k), None)
        elif isinstance(v, str) or not isinstance(v, Sequence):
            raise SpecdescError(f"{cls.name or cls.__name__}: the search axis {k!r} needs a list of values, got {v!r}")
        else:
            space[str(k)] = list(v)
    params = set(cls.param_names())
    for axis, values in space.items():
        if axis == DISTANCE:
            continue
        parts = axis.split("+")
        for p in parts:
            if not (p.startswith(OPERATOR) and len(p) > len(OPERATOR)) and p not in params:
                raise SpecdescError(f"{cls.name or cls.__name__}: search axis {axis!r} names {p!r}, which is not one of "
                                    f"its parameters ({', '.join(sorted(params))}), an operator parameter "
                                    f"(operator_params.NAME) or 'distance'")
        if len(parts) > 1:
            for v in values:
                if not isinstance(v, Sequence) or isinstance(v, str) or len(v) != len(parts):
                    raise SpecdescError(f"{cls.name or cls.__name__}: each value of the coupled axis {axis!r} must "
                                        f"list {len(parts)} values, got {v!r}")
    return space


def default_setting(descriptor, axes: Sequence[str]) -> Setting:
    """The setting of ``descriptor`` with every one of ``axes`` at its default (distance: euclidean;
    an operator parameter: the operator's default, as the descriptor sets it).

    Parameters
    ----------
    descriptor : str or Descriptor class
        A registry name, or the class.
    axes : sequence of str
        The axes of the space (as :func:`search_space` names them).

    Returns
    -------
    Setting
        The default setting, ``default=True``.

    Raises
    ------
    AttributeError
        An axis names no attribute of the descriptor (check it with :func:`search_space` first).

    Examples
    --------
    >>> s = default_setting("lesi", ["n_eigs", "operator_params.t_rule", "distance"])
    >>> s.label, s.default
    ('n_eigs=33, operator_params.t_rule=dmax, distance=euclidean', True)
    """
    cls = _cls(descriptor)
    d = cls()
    ops = d.request().operator_params
    vals = []
    for axis in axes:
        if axis == DISTANCE:
            vals.append((axis, "euclidean"))
            continue
        got = []
        for p in axis.split("+"):
            got.append(ops.get(p[len(OPERATOR):]) if p.startswith(OPERATOR) else getattr(d, p))
        vals.append((axis, tuple(got) if "+" in axis else got[0]))
    return Setting(cls.name, tuple(vals), dict(vals).get(DISTANCE, "euclidean"), default=True)


def grid(descriptor, space: Mapping[str, Any] | None = None, *, override: Mapping[str, Any] | None = None
         ) -> tuple[list[Setting], list[tuple[Setting, str]]]:
    """The settings of a search space, the default first, and the settings the descriptor refuses.

    A point is refused when building the descriptor or its spectrum request fails, or when its
    distance cannot compare the descriptor's values (:func:`~specdesc.evaluation.check_distance`:
    ``wesd`` on features that are not eigenvalues). Points are told apart by :attr:`Setting.label`.

    Parameters
    ----------
    descriptor : str or Descriptor class
        A registry name, or the class.
    space : mapping, optional
        The space to take instead of the declared one (then ``override`` applies to it).
    override : mapping, optional
        Axes replacing the declared ones (see :func:`search_space`).

    Returns
    -------
    settings : list of Setting
        The settings, each built and checked, the default first (even when its values are not among
        the space's), each once.
    refused : list of (Setting, str)
        ``(setting, reason)`` for every point of the product that the descriptor refuses.

    Raises
    ------
    SpecdescError
        The space is wrong (:func:`search_space`), or the descriptor refuses its own defaults.

    See Also
    --------
    search_space : the axes.
    choose : the setting of highest score.

    Examples
    --------
    >>> settings, refused = grid("lesi", override={"n_eigs": [20], "operator_params.t_rule": None,
    ...                                            "distance": ["euclidean", "wesd"]})
    >>> [s.label for s in settings]  # the default (33 eigenvalues) first
    ['n_eigs=33, distance=euclidean', 'n_eigs=20, distance=euclidean']
    >>> [(s.label, reason[:50]) for s, reason in refused]
    [('n_eigs=20, distance=wesd', 'wesd is a distance between spectra (positive eigen')]
    """
    cls = _cls(descriptor)
    axes = search_space(cls, override, declared=space)
    names = list(axes)
    base = default_setting(cls, names)
    settings, refused, seen = [], [], set()
    points = [base] + [Setting(cls.name, tuple(zip(names, combo)), dict(zip(names, combo)).get(DISTANCE, "euclidean"))
                       for combo in itertools.product(*axes.values())]
    from .distances import check_distance

    for s in points:
        key = s.label
        if key in seen:
            continue
        seen.add(key)
        try:
            d = s.build()
            d.request()
            check_distance(s.distance, eigenvalues=d.values_are_eigenvalues(), what=cls.name)
        except SpecdescError as exc:
            if s.default:
                raise SpecdescError(f"{cls.name}: its defaults are refused in its own search space: {exc}") from None
            refused.append((s, str(exc)))
            continue
        settings.append(s)
    return settings, refused


def score(fs, distance: str = "euclidean") -> dict[str, float]:
    """The retrieval scores (:data:`SCORES`) of a FeatureSet under ``distance`` (each shape a query;
    no bootstrap intervals: a grid's hundreds of scores report none).

    Parameters
    ----------
    fs : FeatureSet
        The features of one setting over a dataset.
    distance : str, default "euclidean"
        A distance :func:`~specdesc.evaluation.pairwise_distances` knows.

    Returns
    -------
    dict
        ``mAP``, ``FT``, ``NN``, ``ST``, ``E``, ``DCG`` (floats) of
        :func:`~specdesc.evaluation.retrieval_metrics`.

    Raises
    ------
    SpecdescError
        An unknown distance or features it cannot compare, fewer than two shapes, or every class of a
        single shape.

    Examples
    --------
    >>> import numpy as np
    >>> from specdesc.features import FeatureSet
    >>> fs = FeatureSet("toy", {}, np.array([[0.0], [1.0], [10.0], [13.0], [0.5], [12.0]]), np.array(list("uvwxyz")),
    ...                 np.array(["a", "a", "b", "b", "b", "a"]))
    >>> {k: round(v, 4) for k, v in score(fs).items()}
    {'mAP': 0.4556, 'FT': 0.3333, 'NN': 0.0, 'ST': 0.8333, 'E': 0.5714, 'DCG': 0.6769}
    """
    from .distances import pairwise_distances
    from .retrieval import retrieval_metrics

    m = retrieval_metrics(pairwise_distances(fs.X, distance), fs.labels, ci=False)
    return {k: float(m[k]) for k in SCORES if k in m}


def choose(scores: Sequence[Mapping[str, float] | None], metric: str = "mAP") -> int:
    """The index of the best of ``scores`` by ``metric`` (None or a missing metric: never chosen);
    the earliest of equals, so that with the default first a tie keeps the default.

    Parameters
    ----------
    scores : sequence of mapping or None
        One score per setting (:func:`score`), in the grid's order; a NaN score is not chosen either.
    metric : str, default "mAP"
        The score to choose by (higher is better).

    Returns
    -------
    int
        The index of the chosen setting.

    Raises
    ------
    SpecdescError
        No setting has a finite ``metric``.

    See Also
    --------
    choose_complete : the same among the settings that fail on the fewest shapes.

    Examples
    --------
    >>> choose([{"mAP": 0.5}, None, {"mAP": 0.7}, {"mAP": 0.7}, {"FT": 0.9}])
    2
    >>> try:
    ...     choose([None, {"FT": 0.9}])
    ... except SpecdescError as e:
    ...     print(e)
    no setting has a mAP score to choose by
    """
    best, top = -1, -np.inf
    for i, s in enumerate(scores):
        v = None if s is None else s.get(metric)
        if v is not None and np.isfinite(v) and v > top:
            best, top = i, float(v)
    if best < 0:
        raise SpecdescError(f"no setting has a {metric} score to choose by")
    return best


def fewest_failed(scores: Sequence[Mapping[str, Any]]) -> list[bool]:
    """Which settings fail on the fewest shapes (``n_failed``): the only ones compared, for a setting that
    leaves shapes out is not compared with one scored on all of them.

    Parameters
    ----------
    scores : sequence of mapping
        One score per setting, each with its ``n_failed`` (missing: 0).

    Returns
    -------
    list of bool
        True for the settings with the fewest failures.

    Examples
    --------
    >>> fewest_failed([{"mAP": 0.5, "n_failed": 0}, {"mAP": 0.9, "n_failed": 2}, {"mAP": 0.6}])
    [True, False, True]
    """
    fewest = min(s.get("n_failed", 0) for s in scores)
    return [s.get("n_failed", 0) == fewest for s in scores]


def choose_complete(scores: Sequence[Mapping[str, Any]], metric: str = "mAP") -> int | None:
    """:func:`choose` among the settings that fail on the fewest shapes (:func:`fewest_failed`); None when
    none of them has a score.

    Parameters
    ----------
    scores : sequence of mapping
        One score per setting (:func:`score` with ``n_failed``), the default first.
    metric : str, default "mAP"
        The score to choose by.

    Returns
    -------
    int or None
        The index of the chosen setting (the earliest of equals).

    Examples
    --------
    >>> choose_complete([{"mAP": 0.5, "n_failed": 0}, {"mAP": 0.9, "n_failed": 2}, {"mAP": 0.6, "n_failed": 0}])
    2
    """
    try:
        return choose([s if ok else None for s, ok in zip(scores, fewest_failed(scores))], metric)
    except SpecdescError:
        return None


def beats(s: Mapping[str, Any], base: Mapping[str, Any], metric: str = "mAP") -> bool:
    """Whether score ``s`` is higher than ``base`` by ``metric``, failing on no more shapes.

    Parameters
    ----------
    s, base : mapping
        Two scores (``metric`` and ``n_failed``).
    metric : str, default "mAP"

    Returns
    -------
    bool

    Examples
    --------
    >>> beats({"mAP": 0.6, "n_failed": 0}, {"mAP": 0.5}), beats({"mAP": 0.6, "n_failed": 1}, {"mAP": 0.5})
    (True, False)
    """
    x, y = s.get(metric), base.get(metric)
    return x is not None and y is not None and s.get("n_failed", 0) <= base.get("n_failed", 0) and x > y


def agreeing_axes(settings: Sequence[Setting], i: int, j: int) -> dict[str, Any]:
    """The axes on which settings ``i`` and ``j`` agree and leave the default (``settings[0]``), with their
    common value.

    Parameters
    ----------
    settings : sequence of Setting
        A grid, its default first (:func:`grid`).
    i, j : int
        Two settings of it.

    Returns
    -------
    dict
        axis -> the value both moved it to.

    Examples
    --------
    >>> settings, _ = grid("shapedna", {"n_eigs": [33, 50], "normalize": ["reweight", "none"]})
    >>> [s.label for s in settings]
    ['n_eigs=33, normalize=reweight', 'n_eigs=33, normalize=none', 'n_eigs=50, normalize=reweight',
     'n_eigs=50, normalize=none']
    >>> agreeing_axes(settings, 2, 3)  # both moved n_eigs to 50; they differ on normalize
    {'n_eigs': 50}
    >>> settings[moved_alike(settings, 2, 3)].label
    'n_eigs=50, normalize=reweight'
    """
    base, si, sj = dict(settings[0].values), dict(settings[i].values), dict(settings[j].values)
    return {a: v for a, v in si.items() if same_value(v, sj[a]) and not same_value(v, base[a])}


def moved_alike(settings: Sequence[Setting], i: int, j: int) -> int | None:
    """The index of the default with only the axes that settings ``i`` and ``j`` both moved to one value
    moved (None: no such setting in the grid).

    Parameters
    ----------
    settings : sequence of Setting
        A grid, its default first (:func:`grid`).
    i, j : int
        Two settings of it.

    Returns
    -------
    int or None

    Examples
    --------
    See :func:`agreeing_axes`.
    """
    want = {**dict(settings[0].values), **agreeing_axes(settings, i, j)}
    for k, s in enumerate(settings):
        if all(same_value(v, want[a]) for a, v in s.values):
            return k
    return None


@dataclass(frozen=True)
class DefaultVerdict:
    """What :func:`propose_default` decided.

    Parameters
    ----------
    setting : int or None
        The index of the proposed default in the grid; None to keep the default.
    reason : str
        Why: ``"change: ..."`` (the axes moved), ``"keep (...)"`` or ``"no score"``.

    See Also
    --------
    propose_default : the rule.

    Examples
    --------
    >>> v = DefaultVerdict(None, "keep (both chose the default)")
    >>> v.setting is None, v.reason
    (True, 'keep (both chose the default)')
    """

    setting: int | None
    reason: str


def propose_default(settings: Sequence[Setting], chosen_a: int | None, chosen_b: int | None,
                    scores_a: Sequence[Mapping[str, Any]], scores_b: Sequence[Mapping[str, Any]],
                    metric: str = "mAP") -> DefaultVerdict:
    """The rule that moves a default on the evidence of two datasets A and B.

    A setting becomes the default where the two transfer directions agree: both chose it, and it is
    not the default; or, where the choices differ, the axes on which both left the default for the
    same value, moved alone (:func:`moved_alike`), beat the default by ``metric`` on both A and B
    (:func:`beats`). Otherwise the default stays. ``experiment=tuning`` applies it to every descriptor.

    Parameters
    ----------
    settings : sequence of Setting
        A descriptor's grid, its default first (:func:`grid`).
    chosen_a, chosen_b : int or None
        The settings chosen on A and on B (:func:`choose_complete`; None: nothing could be chosen).
    scores_a, scores_b : sequence of mapping
        Every setting's scores on A and on B, in the grid's order.
    metric : str, default "mAP"
        The score that a moved setting must beat the default by on both.

    Returns
    -------
    DefaultVerdict
        ``setting``, the index of the proposed default (None: keep), and ``reason``.

    Examples
    --------
    >>> settings, _ = grid("shapedna", {"n_eigs": [33, 50]})
    >>> [s.label for s in settings]
    ['n_eigs=33', 'n_eigs=50']
    >>> sc = [{"mAP": 0.5, "n_failed": 0}, {"mAP": 0.7, "n_failed": 0}]
    >>> propose_default(settings, 1, 1, sc, sc)
    DefaultVerdict(setting=1, reason='change: n_eigs=50')
    >>> propose_default(settings, 1, 0, sc, sc).reason
    'keep (the directions differ)'
    """
    if chosen_a is None or chosen_b is None:
        return DefaultVerdict(None, "no score")
    if chosen_a == chosen_b:
        if chosen_a == 0:
            return DefaultVerdict(None, "keep (both chose the default)")
        return DefaultVerdict(chosen_a, f"change: {settings[chosen_a].changed()}")
    agree = agreeing_axes(settings, chosen_a, chosen_b)
    said = ", ".join(f"{a}={format_value(v)}" for a, v in agree.items())
    j = moved_alike(settings, chosen_a, chosen_b) if agree else None
    if j is not None and beats(scores_a[j], scores_a[0], metric) and beats(scores_b[j], scores_b[0], metric):
        return DefaultVerdict(j, f"change: {said} (the axes both directions moved alike)")
    why = "" if not agree else (f"; they agree on {said}, which alone " + (
        "is not in the grid" if j is None else f"does not beat the default on both by {metric}"))
    return DefaultVerdict(None, f"keep (the directions differ{why})")


def profile(settings: Sequence[Setting], scores: Sequence[Mapping[str, float] | None], axis: str,
            metric: str = "mAP", order: Sequence | None = None) -> tuple[list, list]:
    """Sensitivity along one axis: for each of its values, the best ``metric`` over the settings with
    that value (the other axes at their best). ``(values, best scores)``, the values as reports show
    them, in the order of ``order`` (the space's values of the axis; a value not in it comes after),
    else in the order they first appear in ``settings``.

    Parameters
    ----------
    settings : sequence of Setting
        A grid (:func:`grid`); every setting must have ``axis``.
    scores : sequence of mapping or None
        One score per setting, in the same order (None, a missing or a NaN ``metric``: not counted).
    axis : str
        The axis profiled.
    metric : str, default "mAP"
        The score maximized.
    order : sequence, optional
        The order of the axis's values (compared as :func:`format_value` writes them); values of
        ``order`` that no setting has are left out.

    Returns
    -------
    values : list of str
        The axis's values, as :func:`format_value` writes them.
    best : list of float or None
        The best ``metric`` at each value; None where no setting of that value has one.

    Raises
    ------
    KeyError
        A setting has no ``axis``.

    See Also
    --------
    specdesc.plotting.sensitivity : draws these profiles.

    Examples
    --------
    >>> settings, _ = grid("shapedna", {"n_eigs": [33, 50], "normalize": ["reweight", "none"]})
    >>> sc = [{"mAP": 0.6}, {"mAP": 0.7}, {"mAP": 0.65}, None]
    >>> profile(settings, sc, "n_eigs")
    (['33', '50'], [0.7, 0.65])
    >>> profile(settings, sc, "normalize", order=["none", "reweight"])
    (['none', 'reweight'], [0.7, 0.65])
    """
    seen = list(dict.fromkeys(format_value(dict(s.values)[axis]) for s in settings))
    keys = [format_value(v) for v in (order or [])]
    order = [k for k in keys if k in seen] + [k for k in seen if k not in keys]
    best: dict = {k: None for k in order}
    for s, sc in zip(settings, scores):
        k = format_value(dict(s.values)[axis])
        x = None if sc is None else sc.get(metric)
        if x is not None and np.isfinite(x) and (best[k] is None or x > best[k]):
            best[k] = float(x)
    return order, [best[k] for k in order]


def _inner_score(X, y, splits, C, scale) -> tuple[float, int]:
    from .classification import fit_classifier

    accs, capped = [], 0
    for tr, te in splits:
        clf, cap = fit_classifier(X[tr], y[tr], scale=scale, C=C)
        capped += cap
        accs.append(float(np.mean(clf.predict(X[te]) == y[te])))
    return float(np.mean(accs)), capped


def _outer_fold(Xs, y, train, test, Cs, inner_splits, seed, scale):
    from sklearn.model_selection import StratifiedKFold

    from .classification import fit_classifier

    ytr = y[train]
    with warnings.catch_warnings():  # a class smaller than the inner fold count spreads over fewer folds
        warnings.filterwarnings("ignore", message="The least populated class", category=UserWarning)
        inner = list(StratifiedKFold(n_splits=inner_splits, shuffle=True, random_state=seed).split(train, ytr))
    best, top, capped = (0, Cs[0]), -1.0, 0
    for i, X in enumerate(Xs):
        Xtr = X[train]
        for C in Cs:
            acc, cap = _inner_score(Xtr, ytr, inner, C, scale)
            capped += cap
            if acc > top + 1e-12:  # strictly better: ties keep the earlier (the default setting, the first C)
                best, top = (i, C), acc
    i, C = best
    clf, cap = fit_classifier(Xs[i][train], ytr, scale=scale, C=C)
    return float(np.mean(clf.predict(Xs[i][test]) == y[test])), i, float(C), top, capped + cap


def nested_cv(Xs: Sequence[np.ndarray], y, *, Cs: Sequence[float] = C_GRID, n_splits: int = 10, n_repeats: int = 3,
              inner_splits: int = 3, seed: int = 0, scale: bool = True, n_jobs: int = 1) -> dict:
    """Nested cross-validation of a linear SVM over feature matrices of one descriptor's settings.

    The outer loop is ``n_repeats`` x ``n_splits`` stratified folds (the same folds as
    :func:`~specdesc.evaluation.cross_validate` with the same seed, so two descriptors are compared
    fold by fold). In each outer training fold, an inner ``inner_splits``-fold stratified
    cross-validation chooses the setting (a matrix of ``Xs``) and ``C`` of ``Cs`` of highest mean
    accuracy (the earliest of equals); the SVM so chosen is refitted on the whole training fold and
    scored on the outer test fold, which took no part in the choice.

    Parameters
    ----------
    Xs : sequence of (n, d_i) array_like of float, or of FoldFeatures
        The features of every setting, rows in the same order as ``y`` (the default setting first, so
        that ties keep it). A fitted descriptor's setting is its
        :class:`~specdesc.fitting.FoldFeatures`: it is fitted on each outer training fold alone,
        and that fold's inner cross-validation and final SVM read that fit (the outer test fold never
        reaches it; the inner folds share their outer fold's vocabulary).
    y : (n,) array_like
        The class of each row.
    Cs : sequence of float, default :data:`C_GRID`
        The SVM's C values tried, ``(1.0, 0.1, 10.0)`` (ties keep the earlier).
    n_splits : int, default 10
        Outer folds per repeat.
    n_repeats : int, default 3
        Repeats of the outer split.
    inner_splits : int, default 3
        Folds of the inner cross-validation (shuffled with seed ``seed + j`` in the ``j``-th outer fold).
    seed : int, default 0
        The seed of the outer splits.
    scale : bool, default True
        Standardize each feature on the training rows first.
    n_jobs : int, default 1
        Outer folds run in parallel by joblib (1: in this process).

    Returns
    -------
    dict
        ``accuracy_mean``, ``accuracy_std`` (``ddof=1``), ``fold_accuracies`` (repeat-major),
        ``chosen`` (the setting index and C of every outer fold), ``inner_accuracies`` (the chosen
        pair's inner mean accuracy per outer fold), the fold counts (``n_splits``, ``n_repeats``,
        ``inner_splits``), ``n_fits`` and ``n_capped`` (the SVM fits that stopped at libsvm's iteration
        cap, :data:`~specdesc.evaluation.classification.MAX_ITER`), and ``test_over_train`` (the mean
        outer test size over the rest, for :func:`~specdesc.evaluation.corrected_resampled_t`).

    Raises
    ------
    SpecdescError
        ``Xs`` is empty; a matrix is not 2-D or has not one row per label; ``y`` has fewer than two
        classes or none with ``n_splits`` rows; ``inner_splits`` is below 2.

    See Also
    --------
    specdesc.evaluation.cross_validate : the same outer folds, one matrix and C.

    References
    ----------
    .. [1] S. Varma, R. Simon, "Bias in error estimation when using cross-validation for model
       selection", BMC Bioinformatics 7, 91 (2006).

    Examples
    --------
    Noise and informative features as two "settings": every outer fold chooses the second:

    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> X = np.vstack([rng.normal(0.0, 1.0, (6, 2)), rng.normal(4.0, 1.0, (6, 2))])
    >>> noise = rng.normal(0.0, 1.0, (12, 2))
    >>> r = nested_cv([noise, X], ["a"] * 6 + ["b"] * 6, Cs=(1.0, 10.0), n_splits=3, n_repeats=1, inner_splits=2)
    >>> r["accuracy_mean"], r["chosen"], r["n_fits"]
    (1.0, [(1, 1.0), (1, 1.0), (1, 1.0)], 27)
    """
    from sklearn.model_selection import RepeatedStratifiedKFold

    from .classification import _check

    fold = [is_fold_features(X) for X in Xs]
    Xs = [X if f else np.asarray(X, dtype=np.float64) for X, f in zip(Xs, fold)]
    y = np.asarray(y)
    if not Xs:
        raise SpecdescError("nested cross-validation needs at least one feature matrix")
    for X in Xs:
        _check(X, y, n_splits)
    if inner_splits < 2:
        raise SpecdescError(f"the inner cross-validation needs at least 2 folds, got {inner_splits}")
    cv = RepeatedStratifiedKFold(n_splits=n_splits, n_repeats=n_repeats, random_state=seed)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="The least populated class", category=UserWarning)
        splits = list(cv.split(np.zeros((len(y), 1)), y))
    for X, f in zip(Xs, fold):  # a fitted descriptor: fitted on each outer training fold, all in one pass
        if f and hasattr(X, "prepare"):
            X.prepare([tr for tr, _ in splits])
    jobs = [([np.asarray(X(tr), dtype=np.float64) if f else X for X, f in zip(Xs, fold)], y, tr, te, tuple(Cs),
             inner_splits, seed + j, scale) for j, (tr, te) in enumerate(splits)]
    if n_jobs == 1 or len(jobs) == 1:
        out = [_outer_fold(*a) for a in jobs]
    else:
        from joblib import Parallel, delayed

        # one outer fold per task: folds differ in cost (a fit may run to libsvm's iteration cap), and
        # joblib's automatic batching left one of two workers idle for minutes
        out = Parallel(n_jobs=n_jobs, batch_size=1)(delayed(_outer_fold)(*a) for a in jobs)
    accs = np.array([o[0] for o in out])
    n_test = float(np.mean([len(te) for _, te in splits]))
    return {"accuracy_mean": float(accs.mean()), "accuracy_std": float(accs.std(ddof=1)) if len(accs) > 1 else 0.0,
            "fold_accuracies": accs.tolist(), "chosen": [(int(o[1]), float(o[2])) for o in out],
            "inner_accuracies": [float(o[3]) for o in out], "n_splits": n_splits, "n_repeats": n_repeats,
            "n_fits": len(splits) * (len(Xs) * len(Cs) * inner_splits + 1), "n_capped": int(sum(o[4] for o in out)),
            "inner_splits": inner_splits, "test_over_train": n_test / (len(y) - n_test)}
