"""A scikit-learn transformer: shapes in, descriptor matrix out.

    from sklearn.pipeline import Pipeline
    from sklearn.svm import LinearSVC
    from sklearn.model_selection import GridSearchCV
    from specdesc.sklearn import DescriptorTransformer

    pipe = Pipeline([("d", DescriptorTransformer("lesi")), ("svm", LinearSVC())])
    GridSearchCV(pipe, {"d__n_eigs": [10, 20, 33], "d__operator": ["graph", "cotangent"]}).fit(paths, y)

The transformer is stateless for a fixed descriptor (``fit`` only checks the parameters); a fitted one
(BoF, SS-BoF) is fitted by ``fit`` on the shapes it is given, so inside a cross-validation the vocabulary
sees the training fold alone. Spectra come from the on-disk cache, so a grid over descriptor parameters
that read the same operator solves each shape once.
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

def _descriptor_class(descriptor):
    """The class of a descriptor given by name or instance (None for an unknown name)."""
    from .descriptors import DESCRIPTORS

    if isinstance(descriptor, Descriptor):
        return type(descriptor)
    return DESCRIPTORS.get(descriptor) if descriptor in DESCRIPTORS.names() else None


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
        parameter of the transformer too, so ``GridSearchCV`` can search them. They are checked when
        the descriptor is built (:meth:`make_descriptor`, by :meth:`fit` and :meth:`transform`), not here.

    Attributes
    ----------
    n_features_out_ : int
        The descriptor's output length, set by :meth:`fit`.
    descriptor_ : FittedDescriptor
        A fitted descriptor's copy, fitted by :meth:`fit` on the shapes given to it (fixed descriptors have none).

    See Also
    --------
    specdesc.pipeline.compute_features : the descriptor matrices of a whole dataset.

    Examples
    --------
    >>> from specdesc.mesh.shapes import icosphere, torus
    >>> t = DescriptorTransformer("shapedna", cache=False, n_eigs=10)
    >>> t.fit_transform([icosphere(1), torus()]).shape
    (2, 10)
    >>> t.get_params()["n_eigs"], t.n_eigs
    (10, 10)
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
        """The transformer's parameters: its own four and the descriptor's, as scikit-learn reads them.

        Parameters
        ----------
        deep : bool, default True
            Accepted for scikit-learn; there are no sub-estimators, so it changes nothing.

        Returns
        -------
        dict
            ``descriptor``, ``cache``, ``check``, ``n_jobs`` and every descriptor parameter given.

        Examples
        --------
        >>> DescriptorTransformer("shapedna", cache=False, n_eigs=10).get_params()
        {'descriptor': 'shapedna', 'cache': False, 'check': False, 'n_jobs': 1, 'n_eigs': 10}
        """
        return {"descriptor": self.descriptor, "cache": self.cache, "check": self.check, "n_jobs": self.n_jobs,
                **self._params}

    def set_params(self, **params: Any) -> "DescriptorTransformer":
        """Set parameters: the transformer's own (``descriptor``, ``cache``, ``check``, ``n_jobs``) or the
        descriptor's (any other name, stored unchecked until the descriptor is built).

        Parameters
        ----------
        **params
            Parameter name -> new value.

        Returns
        -------
        DescriptorTransformer
            This transformer.

        Examples
        --------
        >>> t = DescriptorTransformer("shapedna", cache=False).set_params(n_eigs=20, n_jobs=2)
        >>> t.n_eigs, t.n_jobs
        (20, 2)
        """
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
        """The descriptor these parameters build (checked).

        Returns
        -------
        Descriptor
            :func:`~specdesc.descriptors.build_descriptor` of ``descriptor`` and the descriptor
            parameters, its spectrum request checked too.

        Raises
        ------
        SpecdescError
            An unknown descriptor, parameters it refuses, or parameters given beside an instance.

        Examples
        --------
        >>> DescriptorTransformer("shapedna", cache=False, n_eigs=10).make_descriptor()
        ShapeDNA(n_eigs=10, normalize='reweight', operator='cotangent', operator_params=None)
        >>> try:
        ...     DescriptorTransformer("shapedna", n_eigs=0).make_descriptor()
        ... except SpecdescError as e:
        ...     print(e)
        ShapeDNA: n_eigs must be an integer >= 1, got 0
        """
        d = build_descriptor(self.descriptor, **self._params)
        d.request()
        return d

    def fit(self, X=None, y=None) -> "DescriptorTransformer":
        """Check the parameters; a fitted descriptor (BoF, SS-BoF) is also fitted on the shapes ``X``, and on
        nothing else: in a scikit-learn pipeline under cross-validation, on the training fold alone.

        Parameters
        ----------
        X : iterable, optional
            The training shapes; read only by a fitted descriptor, which needs them.
        y : array_like, optional
            Their labels; not read (the fit is unsupervised).

        Returns
        -------
        DescriptorTransformer
            This transformer, with ``n_features_out_`` set to the descriptor's output length, and for a
            fitted descriptor ``descriptor_``, the descriptor fitted on ``X``.

        Raises
        ------
        SpecdescError
            The descriptor or its parameters are refused (:meth:`make_descriptor`), or a fitted descriptor
            is given no shapes, or one of them cannot be sampled (named).

        Examples
        --------
        >>> DescriptorTransformer("shapedna", cache=False, n_eigs=10).fit().n_features_out_
        10
        >>> from specdesc.mesh.shapes import blob, icosphere, torus
        >>> t = DescriptorTransformer("bof", cache=False, n_words=4, n_samples=50).fit([icosphere(2), torus()])
        >>> t.transform([blob(2)]).shape, t.descriptor_.is_fitted
        ((1, 4), True)
        """
        d = self.make_descriptor()
        self.n_features_out_ = d.n_features()
        if getattr(d, "needs_fit", False):
            if X is None:
                raise SpecdescError(f"{d.name} is fitted on training shapes: give them to fit(X)")
            shapes = list(X)
            if not shapes:
                raise SpecdescError(f"{d.name} is fitted on training shapes: fit(X) was given none")
            fs = compute_features(_Shapes(shapes), {"sample": d.unfitted().sampler()}, n_jobs=self.n_jobs,
                                  cache=self.cache, check=self.check, progress=False)["sample"]
            if fs.failures:
                f = fs.failures[0]
                raise SpecdescError(f"training shape {int(f.name)} of {len(shapes)} cannot be sampled ({f.stage}): "
                                    f"{f.error}")
            self.descriptor_ = d.unfitted().fit(fs.X)
        return self

    def transform(self, X) -> np.ndarray:
        """``(len(X), d)`` descriptor matrix of the shapes ``X`` (paths or Mesh objects).

        The shapes go through :func:`~specdesc.pipeline.compute_features` (``cache``, ``check`` and
        ``n_jobs`` as set; the feature cache follows ``cache``).

        Parameters
        ----------
        X : iterable
            Shape files (paths) or Mesh / PointCloud objects.

        Returns
        -------
        (len(X), d) ndarray of float64
            One row per shape, in the order given; ``(0, d)`` for no shapes.

        Raises
        ------
        SpecdescError
            The descriptor or its parameters are refused, or a shape cannot be described (the first
            such one is named, with its stage and error).

        Examples
        --------
        >>> from specdesc.mesh.shapes import icosphere, torus
        >>> t = DescriptorTransformer("shapedna", cache=False, n_eigs=10)
        >>> t.transform([icosphere(1), torus()]).shape, t.transform([]).shape
        ((2, 10), (0, 10))
        """
        d = self.make_descriptor()
        if getattr(d, "needs_fit", False):
            fitted = self.__dict__.get("descriptor_")
            if fitted is None or fitted.get_params() != d.get_params():
                raise SpecdescError(f"{d.name} is fitted on training shapes: call fit(X) before transform "
                                    "(fit_transform does both)")
            d = fitted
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
        """The names of the output columns: the descriptor's registry name and the column index.

        Parameters
        ----------
        input_features : array_like of str, optional
            Accepted for scikit-learn; not read (the input is shapes, not columns).

        Returns
        -------
        (d,) ndarray of object
            ``"{name}0"``, ``"{name}1"``, ... (``shapedna0``, ...).

        Raises
        ------
        SpecdescError
            The descriptor or its parameters are refused.

        Examples
        --------
        >>> DescriptorTransformer("shapedna", cache=False, n_eigs=3).get_feature_names_out().tolist()
        ['shapedna0', 'shapedna1', 'shapedna2']
        """
        d = self.make_descriptor()
        return np.array([f"{d.name}{i}" for i in range(d.n_features())], dtype=object)

    def __sklearn_is_fitted__(self) -> bool:
        return "descriptor_" in self.__dict__ or not getattr(_descriptor_class(self.descriptor), "needs_fit", False)


__all__ = ["DescriptorTransformer"]
