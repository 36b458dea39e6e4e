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
    """One shape that could not be described: which shape, which descriptor, at which stage, why."""

    name: str
    descriptor: str
    stage: str  # "load", "spectrum" or "descriptor"
    error: str

    def as_row(self) -> dict[str, str]:
        return {"name": self.name, "descriptor": self.descriptor, "stage": self.stage, "error": self.error}


@dataclass
class FeatureSet:
    """The descriptor matrix of one descriptor over a dataset.

    Attributes
    ----------
    descriptor : str
        Its label (the registry name unless given otherwise).
    params : dict
        The descriptor's parameters.
    X : (n_ok, d) float64
        One row per shape that succeeded, in dataset order.
    names, labels : (n_ok,) arrays
    failures : list of Failure
    """

    descriptor: str
    params: dict[str, Any]
    X: np.ndarray
    names: np.ndarray
    labels: np.ndarray
    failures: list[Failure] = field(default_factory=list)

    @property
    def n_shapes(self) -> int:
        return int(len(self.names))

    @property
    def n_failed(self) -> int:
        return len(self.failures)

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        np.savez_compressed(path, X=self.X, names=self.names, labels=self.labels,
                            descriptor=np.array(self.descriptor),
                            params=np.array(json.dumps(self.params, default=repr)))
        return path

    def write_failures(self, path: str | Path) -> Path | None:
        """The failed shapes as CSV (name, descriptor, stage, error); nothing (None) when none failed."""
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
        """The rows of the shapes ``names`` (all held here), in that order; failures kept."""
        row = {n: j for j, n in enumerate(self.names)}
        missing = [n for n in names if n not in row]
        if missing:
            raise SpecdescError(f"{self.descriptor} has no row for {', '.join(map(str, missing[:5]))}")
        idx = np.array([row[n] for n in names], dtype=np.int64)
        return FeatureSet(self.descriptor, self.params, self.X[idx], self.names[idx], self.labels[idx],
                          list(self.failures))

    @classmethod
    def load(cls, path: str | Path) -> "FeatureSet":
        with np.load(path, allow_pickle=False) as z:
            return cls(str(z["descriptor"]), json.loads(str(z["params"])), z["X"], z["names"], z["labels"])


def align(*sets: FeatureSet) -> list[FeatureSet]:
    """Each feature set restricted to the shapes all of them hold, in the first set's (dataset) order,
    so that paired comparisons (one set of folds, a t-test) see the same shapes in the same rows."""
    if not sets:
        raise SpecdescError("align needs at least one feature set")
    shared = set(sets[0].names).intersection(*[set(fs.names) for fs in sets[1:]])
    names = [n for n in sets[0].names if n in shared]
    return [fs.subset(names) for fs in sets]
