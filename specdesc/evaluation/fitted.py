"""What the evaluation knows of fitted descriptors, which must never see the shapes they are evaluated on.

* :func:`is_fold_features`: features that are fitted anew on each training fold
  (:class:`specdesc.fitting.FoldFeatures`), which :func:`~specdesc.evaluation.cross_validate`,
  :func:`~specdesc.evaluation.paired_ttest`, :func:`~specdesc.evaluation.classify`,
  :func:`~specdesc.evaluation.compare` and the tuning's nested cross-validation take wherever they take a
  feature matrix: they call it with each fold's training rows;
* :func:`vocabulary_split`: a stratified held-out split of a dataset, the vocabulary set on one side and
  the retrieval database on the other, for when no other dataset supplies the vocabulary.
"""

from __future__ import annotations

import numpy as np

from ..errors import SpecdescError

def is_fold_features(X) -> bool:
    """Whether ``X`` is features fitted per training fold (:class:`specdesc.fitting.FoldFeatures` or alike), not a matrix.

    Parameters
    ----------
    X : object
        A feature matrix, a FeatureSet, or fold features.

    Returns
    -------
    bool
        True when ``X`` is called with the training rows to give the matrix.

    Examples
    --------
    >>> import numpy as np
    >>> is_fold_features(np.zeros((2, 2))), is_fold_features(lambda train: np.zeros((2, 2)))
    (False, True)
    """
    return callable(X) and not isinstance(X, np.ndarray)


def vocabulary_split(names, labels, *, fraction: float = 0.5, seed: int = 0) -> tuple[list[str], list[str]]:
    """A stratified split of a dataset into the vocabulary set and the database it leaves.

    Each class gives ``round(fraction * size)`` of its shapes to the vocabulary (at least one, and at
    least one left to the database when it has two or more), chosen by a generator of ``seed``.

    Parameters
    ----------
    names, labels : array_like of str
        The shapes and their classes.
    fraction : float, default 0.5
        The share of each class that goes to the vocabulary, in (0, 1).
    seed : int, default 0
        The choice's seed.

    Returns
    -------
    (list of str, list of str)
        The vocabulary set's names and the database's, each in the order given.

    Raises
    ------
    SpecdescError
        ``fraction`` outside (0, 1), or names and labels of different lengths.

    Examples
    --------
    >>> vocab, db = vocabulary_split(["a0", "a1", "a2", "a3", "b0", "b1"], ["a", "a", "a", "a", "b", "b"])
    >>> len(vocab), len(db), sorted(set(vocab) | set(db)) == ["a0", "a1", "a2", "a3", "b0", "b1"]
    (3, 3, True)
    """
    names = [str(n) for n in names]
    labels = [str(c) for c in labels]
    if len(names) != len(labels):
        raise SpecdescError(f"{len(names)} names and {len(labels)} labels")
    if not (isinstance(fraction, (int, float)) and 0 < fraction < 1):
        raise SpecdescError(f"the vocabulary's fraction must be in (0, 1), got {fraction!r}")
    rng = np.random.default_rng(seed)
    take: set[str] = set()
    for c in sorted(set(labels)):
        members = [n for n, l in zip(names, labels) if l == c]
        k = int(round(fraction * len(members)))
        k = min(max(k, 1), len(members) - 1 if len(members) > 1 else 1)
        take.update(members[i] for i in rng.choice(len(members), size=k, replace=False))
    return [n for n in names if n in take], [n for n in names if n not in take]


__all__ = ["is_fold_features", "vocabulary_split"]
