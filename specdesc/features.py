"""Feature sets: the descriptor matrix of one descriptor over a dataset, its failures, and their files."""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .errors import SpecdescError


@dataclass(frozen=True)
class Failure:
    """One shape that could not be described: which shape, which descriptor, at which stage, why.

    Parameters
    ----------
    name : str
        The shape's record name.
    descriptor : str
        The descriptor's label.
    stage : {"load", "spectrum", "descriptor"}
        Where it failed: reading the shape, computing its spectrum, or the descriptor itself.
    error : str
        The message (for an unexpected exception: its type, message and where it was raised).

    Examples
    --------
    >>> f = Failure("cat3.off", "shapedna", "load", "cat3.off: face 7 has index 901 >= 900 vertices")
    >>> f.stage
    'load'
    """

    name: str
    descriptor: str
    stage: str  # "load", "spectrum" or "descriptor"
    error: str

    def as_row(self) -> dict[str, str]:
        """The failure as a CSV row (:meth:`FeatureSet.write_failures`).

        Returns
        -------
        dict of str to str
            ``name``, ``descriptor``, ``stage`` and ``error``, in that order.

        Examples
        --------
        >>> Failure("cat3.off", "shapedna", "spectrum", "solver did not converge").as_row()
        {'name': 'cat3.off', 'descriptor': 'shapedna', 'stage': 'spectrum', 'error': 'solver did not converge'}
        """
        return {"name": self.name, "descriptor": self.descriptor, "stage": self.stage, "error": self.error}


@dataclass
class FeatureSet:
    """The descriptor matrix of one descriptor over a dataset.

    :func:`specdesc.pipeline.compute_features` makes them; rows and names are matched by position.

    Parameters
    ----------
    descriptor : str
        Its label (the registry name unless given otherwise).
    params : dict
        The descriptor's parameters.
    X : (n_ok, d) float64 array
        One row per shape that succeeded, in dataset order.
    names : (n_ok,) str array
        The shapes' record names, one per row.
    labels : (n_ok,) str array
        Their class labels, one per row.
    failures : list of Failure, default []
        The shapes that could not be described (they have no row).

    Examples
    --------
    >>> fs = FeatureSet("shapedna", {"n_eigs": 3}, np.arange(9.0).reshape(3, 3), np.array(["a", "b", "c"]),
    ...                 np.array(["x", "x", "y"]), [Failure("d", "shapedna", "load", "d.off: no such file")])
    >>> fs.X.shape, fs.n_shapes, fs.n_failed
    ((3, 3), 3, 1)
    """

    descriptor: str
    params: dict[str, Any]
    X: np.ndarray
    names: np.ndarray
    labels: np.ndarray
    failures: list[Failure] = field(default_factory=list)

    @property
    def n_shapes(self) -> int:
        """The number of shapes described (rows of ``X``), failures not counted."""
        return int(len(self.names))

    @property
    def n_failed(self) -> int:
        """The number of shapes that failed (``len(failures)``)."""
        return len(self.failures)

    def save(self, path: str | Path) -> Path:
        """Write the matrix, names, labels, descriptor and parameters to a compressed ``.npz`` file.

        The failures are not written (:meth:`write_failures` writes them); parameters that JSON cannot
        hold are written as their ``repr``.

        Parameters
        ----------
        path : str or Path
            The file; give it the ``.npz`` suffix (NumPy appends one to a name without it, and the path
            returned is then not the file written).

        Returns
        -------
        Path
            ``path``.

        See Also
        --------
        load : Read it back.

        Examples
        --------
        >>> import tempfile
        >>> fs = FeatureSet("shapedna", {"n_eigs": 2}, np.eye(2), np.array(["a", "b"]), np.array(["x", "y"]))
        >>> tmp = tempfile.TemporaryDirectory()
        >>> fs.save(Path(tmp.name) / "shapedna.npz").name
        'shapedna.npz'
        >>> tmp.cleanup()
        """
        path = Path(path)
        np.savez_compressed(path, X=self.X, names=self.names, labels=self.labels,
                            descriptor=np.array(self.descriptor),
                            params=np.array(json.dumps(self.params, default=repr)))
        return path

    def write_failures(self, path: str | Path) -> Path | None:
        """The failed shapes as CSV (name, descriptor, stage, error); nothing (None) when none failed.

        Parameters
        ----------
        path : str or Path
            The CSV file, overwritten; not created when no shape failed.

        Returns
        -------
        Path or None
            ``path``, or None when there was nothing to write.

        Examples
        --------
        >>> import tempfile
        >>> fs = FeatureSet("shapedna", {}, np.eye(2), np.array(["a", "b"]), np.array(["x", "y"]),
        ...                 [Failure("c", "shapedna", "load", "c.off: no such file")])
        >>> tmp = tempfile.TemporaryDirectory()
        >>> fs.write_failures(Path(tmp.name) / "failures.csv").read_text().splitlines()
        ['name,descriptor,stage,error', 'c,shapedna,load,c.off: no such file']
        >>> print(FeatureSet("lesi", {}, np.eye(2), fs.names, fs.labels).write_failures(Path(tmp.name) / "no.csv"))
        None
        >>> tmp.cleanup()
        """
        if not self.failures:
            return None
        path = Path(path)
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=["name", "descriptor", "stage", "error"])
            w.writeheader()
            for f in self.failures:
                w.writerow(f.as_row())
        return path

    def subset(self, names) -> "FeatureSet":
        """The rows of the shapes ``names`` (all held here), in that order; failures kept.

        Parameters
        ----------
        names : iterable of str
            Record names, each of a row of this set.

        Returns
        -------
        FeatureSet
            A new set with those rows (copies), the same descriptor, parameters and failures.

        Raises
        ------
        SpecdescError
            A name without a row here (the message names the first five).

        Examples
        --------
        >>> fs = FeatureSet("shapedna", {}, np.arange(6.0).reshape(3, 2), np.array(["a", "b", "c"]),
        ...                 np.array(["x", "x", "y"]))
        >>> sub = fs.subset(["c", "a"])
        >>> sub.names.tolist(), sub.X.tolist()
        (['c', 'a'], [[4.0, 5.0], [0.0, 1.0]])
        >>> try:
        ...     fs.subset(["a", "z"])
        ... except SpecdescError as e:
        ...     print(e)
        shapedna has no row for z
        """
        row = {n: j for j, n in enumerate(self.names)}
        missing = [n for n in names if n not in row]
        if missing:
            raise SpecdescError(f"{self.descriptor} has no row for {', '.join(map(str, missing[:5]))}")
        idx = np.array([row[n] for n in names], dtype=np.int64)
        return FeatureSet(self.descriptor, self.params, self.X[idx], self.names[idx], self.labels[idx],
                          list(self.failures))

    @classmethod
    def load(cls, path: str | Path) -> "FeatureSet":
        """A feature set written by :meth:`save` (without failures: they are not saved).

        Parameters
        ----------
        path : str or Path
            The ``.npz`` file.

        Returns
        -------
        FeatureSet
            Its ``failures`` empty.

        Examples
        --------
        >>> import tempfile
        >>> fs = FeatureSet("shapedna", {"n_eigs": 2}, np.eye(2), np.array(["a", "b"]), np.array(["x", "y"]))
        >>> tmp = tempfile.TemporaryDirectory()
        >>> back = FeatureSet.load(fs.save(Path(tmp.name) / "shapedna.npz"))
        >>> back.descriptor, back.params, back.names.tolist(), bool((back.X == fs.X).all())
        ('shapedna', {'n_eigs': 2}, ['a', 'b'], True)
        >>> tmp.cleanup()
        """
        with np.load(path, allow_pickle=False) as z:
            return cls(str(z["descriptor"]), json.loads(str(z["params"])), z["X"], z["names"], z["labels"])


def align(*sets: FeatureSet) -> list[FeatureSet]:
    """Each feature set restricted to the shapes all of them hold, in the first set's (dataset) order,
    so that paired comparisons (one set of folds, a t-test) see the same shapes in the same rows.

    Parameters
    ----------
    *sets : FeatureSet
        One or more feature sets (of one dataset).

    Returns
    -------
    list of FeatureSet
        One per set given, in the same order, each with the shared shapes' rows (see
        :meth:`FeatureSet.subset`); failures kept.

    Raises
    ------
    SpecdescError
        No set given.

    Examples
    --------
    >>> a = FeatureSet("shapedna", {}, np.arange(6.0).reshape(3, 2), np.array(["s1", "s2", "s3"]),
    ...                np.array(["x", "x", "y"]))
    >>> b = FeatureSet("lesi", {}, np.ones((2, 4)), np.array(["s3", "s1"]), np.array(["y", "x"]),
    ...                [Failure("s2", "lesi", "spectrum", "solver did not converge")])
    >>> a2, b2 = align(a, b)
    >>> a2.names.tolist(), b2.names.tolist(), a2.X.shape, b2.X.shape
    (['s1', 's3'], ['s1', 's3'], (2, 2), (2, 4))
    """
    if not sets:
        raise SpecdescError("align needs at least one feature set")
    shared = set(sets[0].names).intersection(*[set(fs.names) for fs in sets[1:]])
    names = [n for n in sets[0].names if n in shared]
    return [fs.subset(names) for fs in sets]
