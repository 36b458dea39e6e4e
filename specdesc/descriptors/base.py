"""The Descriptor base class and the descriptor registry.

A descriptor is a class constructed from keyword parameters only, which it stores verbatim
(scikit-learn style). It declares the operator it needs, with that operator's parameters, how many
nonzero eigenpairs it needs and whether it needs eigenvectors; ``compute(spectrum)`` maps a
:class:`~specdesc.spectrum.Spectrum` to a 1-D float array. Third-party packages register theirs
through the entry-point group ``specdesc.descriptors``.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..errors import SpecdescError
from ..registry import Registry

DESCRIPTORS = Registry("descriptor", entry_point_group="specdesc.descriptors")


def register_descriptor(name: str):
    """Class decorator: register a :class:`Descriptor` subclass under ``name``."""

    def deco(cls):
        if not (isinstance(cls, type) and issubclass(cls, Descriptor)):
            raise SpecdescError(f"{cls!r} registered as descriptor {name!r} is not a Descriptor subclass")
        return DESCRIPTORS.register(name)(cls)

    return deco


@dataclass(frozen=True)
class SpectrumRequest:
    """What a descriptor needs from the eigen-backend."""

    operator: str
    operator_params: tuple[tuple[str, Any], ...]
    n_nonzero: int
    vectors: bool

    @property
    def group(self) -> tuple:
        """Requests with the same group are served by one solve."""
        return (self.operator, self.operator_params)


class Descriptor:
    """Base class of spectral descriptors.

    Subclasses set the class attributes and implement :meth:`n_eigs_required` and
    :meth:`compute`; their ``__init__`` takes keyword parameters with defaults and stores each
    under its own name, nothing else.

    Attributes
    ----------
    name : str
        Registry key (set by :func:`register_descriptor`).
    operator : str
        The operator whose spectrum the descriptor reads: "cotangent" or "graph".
    needs_vectors : bool
        Whether :meth:`compute` reads eigenvectors.
    rtol : float
        Relative tolerance to which the descriptor is reproducible under rigid motion and vertex
        renumbering (used by the contract tests; sampling-based descriptors need more).
    """

    name: ClassVar[str] = ""
    operator: ClassVar[str] = "cotangent"
    needs_vectors: ClassVar[bool] = False
    rtol: ClassVar[float] = 1e-6

    # --- parameters (scikit-learn conventions) ---------------------------------------------------
    @classmethod
    def param_names(cls) -> list[str]:
        sig = inspect.signature(cls.__init__)
        return [p for p, v in sig.parameters.items() if p != "self" and v.kind in (v.KEYWORD_ONLY, v.POSITIONAL_OR_KEYWORD)]

    @classmethod
    def defaults(cls) -> dict[str, Any]:
        sig = inspect.signature(cls.__init__)
        return {p: sig.parameters[p].default for p in cls.param_names()}

    def get_params(self) -> dict[str, Any]:
        return {p: getattr(self, p) for p in self.param_names()}

    def set_params(self, **params) -> "Descriptor":
        bad = set(params) - set(self.param_names())
        if bad:
            raise SpecdescError(f"{type(self).__name__} has no parameter {', '.join(sorted(bad))}")
        for k, v in params.items():
            setattr(self, k, v)
        return self

    # --- what to compute -------------------------------------------------------------------------
    def operator_params(self) -> dict[str, Any]:
        """Parameters passed to the operator (e.g. ``{"mass": "voronoi"}``)."""
        return {}

    def n_eigs_required(self) -> int:
        """Nonzero eigenpairs :meth:`compute` reads."""
        raise NotImplementedError

    def check_params(self) -> None:
        """Raise SpecdescError on invalid parameters (called before any solve)."""

    def request(self) -> SpectrumRequest:
        self.check_params()
        n = self.n_eigs_required()
        if not isinstance(n, (int, np.integer)) or n < 1:
            raise SpecdescError(f"{self!r}: needs a positive number of eigenvalues, got {n!r}")
        return SpectrumRequest(self.operator, tuple(sorted(self.operator_params().items())), int(n), self.needs_vectors)

    def compute(self, spectrum) -> np.ndarray:
        """The descriptor of one spectrum: a (d,) float64 array."""
        raise NotImplementedError

    def __call__(self, spectrum) -> np.ndarray:
        self.check_params()
        if spectrum.operator != self.operator:
            raise SpecdescError(
                f"{self.name} reads the {self.operator!r} spectrum, got a {spectrum.operator!r} one", spectrum.source
            )
        return np.asarray(self.compute(spectrum), dtype=np.float64)

    def __repr__(self) -> str:
        ps = ", ".join(f"{k}={v!r}" for k, v in self.get_params().items())
        return f"{type(self).__name__}({ps})"

    def __eq__(self, other) -> bool:
        return type(self) is type(other) and self.get_params() == other.get_params()

    def __hash__(self) -> int:
        return hash((type(self).__name__, tuple(sorted((k, repr(v)) for k, v in self.get_params().items()))))


def check_positive_int(owner: Descriptor, name: str, minimum: int = 1) -> int:
    v = getattr(owner, name)
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < minimum:
        raise SpecdescError(f"{type(owner).__name__}: {name} must be an integer >= {minimum}, got {v!r}")
    return int(v)


def check_choice(owner: Descriptor, name: str, choices) -> Any:
    v = getattr(owner, name)
    if v not in choices:
        raise SpecdescError(f"{type(owner).__name__}: {name} must be one of {', '.join(map(str, choices))}, got {v!r}")
    return v
