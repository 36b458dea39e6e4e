"""A scikit-learn transformer: shapes in, descriptor matrix out.

    from sklearn.pipeline import Pipeline
    from sklearn.svm import LinearSVC
    from sklearn.model_selection import GridSearchCV
    from specdesc.sklearn import DescriptorTransformer

    pipe = Pipeline([("d", DescriptorTransformer("lesi")), ("svm", LinearSVC())])
    GridSearchCV(pipe, {"d__n_eigs": [10, 20, 33], "d__operator": ["graph", "cotangent"]}).fit(paths, y)

The transformer is stateless (``fit`` only checks the parameters); spectra come from the on-disk
cache, so a grid over descriptor parameters that read the same operator solves each shape once.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin

from .pipeline import compute_features
from .datasets.base import Dataset, ShapeRecord
from .descriptors.base import Descriptor, build_descriptor
from .errors import SpecdescError
from .mesh.core import Mesh
from .mesh.pointcloud import PointCloud
from .spectrum.compute import as_shape

#: the transformer's own parameters; every other one belongs to the descriptor
OWN = ("descriptor", "cache", "check", "n_jobs")


class _Shapes(Dataset):
    """The shapes of one ``transform`` call (paths, Mesh or PointCloud objects) as a dataset."""

    def __init__(self, shapes):
        super().__init__()
        self.name = "shapes"
        self._meshes = {}
        for i, s in enumerate(shapes):
            if isinstance(s, (Mesh, PointCloud)):
                self._meshes[str(i)] = s
                self._records.append(ShapeRecord(str(i), "", None))
            else:
                self._records.append(ShapeRecord(str(i), "", str(s)))

    def load(self, record: ShapeRecord) -> Mesh | PointCloud:
        return self._meshes[record.name] if record.path is None else as_shape(record.path)


class DescriptorTransformer(TransformerMixin, BaseEstimator):
    """Map a list of shape files (or Mesh / PointCloud objects) to their descriptor matrix ``(n_shapes, d)``.

    A shape that cannot be described raises :class:`~specdesc.SpecdescError` naming it (a feature
    matrix cannot leave a row out).

    Parameters
    ----------
    descriptor : str or Descriptor, default "lesi"
        A registered name, or an instance (then no further parameters).
    cache : bool or path, default True
        The spectrum cache.
    check : bool, default False
        Verify eigenvalue counts by Sylvester's law of inertia.
    n_jobs : int, default 1
        Worker processes for the shapes.
    **params
        The descriptor's parameters (``n_eigs``, ``operator``, ``operator_params``, ...): each is a
        parameter of the transformer too, so ``GridSearchCV`` can search them.
    """

    def __init__(self, descriptor: str | Descriptor = "lesi", *, cache=True, check: bool = False, n_jobs: int = 1,
                 **params: Any):
        self.descriptor = descriptor
        self.cache = cache
        self.check = check
        self.n_jobs = n_jobs
        self._params = dict(params)

    # scikit-learn reads parameters from the signature; the descriptor's come from the registry
    def get_params(self, deep: bool = True) -> dict[str, Any]:
        return {"descriptor": self.descriptor, "cache": self.cache, "check": self.check, "n_jobs": self.n_jobs,
                **self._params}

    def set_params(self, **params: Any) -> "DescriptorTransformer":
        for k, v in params.items():
            if k in OWN:
                setattr(self, k, v)
            else:
                self._params[k] = v
        return self

    def __getattr__(self, name: str) -> Any:  # descriptor parameters read like attributes
        params = self.__dict__.get("_params", {})
        if name in params:
            return params[name]
        raise AttributeError(name)

    def make_descriptor(self) -> Descriptor:
        """The descriptor these parameters build (checked)."""
        d = build_descriptor(self.descriptor, **self._params)
        d.request()
        return d

    def fit(self, X=None, y=None) -> "DescriptorTransformer":
        """Check the parameters; nothing is learnt."""
        self.n_features_out_ = self.make_descriptor().n_features()
        return self

    def transform(self, X) -> np.ndarray:
        """``(len(X), d)`` descriptor matrix of the shapes ``X`` (paths or Mesh objects)."""
        d = self.make_descriptor()
        shapes = list(X)
        if not shapes:
            return np.zeros((0, d.n_features()))
        fs = compute_features(_Shapes(shapes), {"x": d}, n_jobs=self.n_jobs, cache=self.cache, check=self.check,
                              progress=False)["x"]
        if fs.failures:
            f = fs.failures[0]
            raise SpecdescError(f"shape {int(f.name)} of {len(shapes)} cannot be described ({f.stage}): {f.error}")
        return fs.X

    def get_feature_names_out(self, input_features=None) -> np.ndarray:
        d = self.make_descriptor()
        return np.array([f"{d.name}{i}" for i in range(d.n_features())], dtype=object)

    def __sklearn_is_fitted__(self) -> bool:
        return True


__all__ = ["DescriptorTransformer"]
