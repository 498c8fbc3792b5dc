"""What every interval propagation method shares: boxes, results, the registry, shared functions.

A method bounds the outputs of a black-box model over one or several nested *boxes* (one per
alpha level, lowest alpha first). Its signature is::

    method(evaluator, boxes, **options) -> list[IntervalResult]

with an :class:`~uncertainty.model.Evaluator` that evaluates the model at points and counts the
evaluations (the "arithmetic" method calls the model itself, on intervals).
"""

from __future__ import annotations

import enum
import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InputError, UnknownNameError
from ..interval import Interval
from ..model import Evaluator

__all__ = [
    "BoundKind",
    "Box",
    "IntervalResult",
    "available_methods",
    "get_method",
    "register_method",
]


class BoundKind(enum.StrEnum):
    """What a method's bounds are."""

    #: Guaranteed to contain the exact range (interval arithmetic without truncation).
    ENCLOSURE = "enclosure"
    #: Equal to the exact range under the stated conditions (e.g. monotonicity); otherwise an
    #: inner estimate, because the bounds are attained model values.
    EXACT_IF = "exact under conditions"
    #: Attained model values: inside the exact range, possibly narrower.
    INNER = "inner estimate"
    #: Neither inside nor outside for sure (e.g. truncated interval arithmetic).
    ESTIMATE = "estimate"


@dataclass(frozen=True)
class Box:
    """An axis-aligned box of the uncertain inputs: ``lo[i] <= x[i] <= hi[i]``."""

    names: tuple[str, ...]
    lo: NDArray[np.float64]
    hi: NDArray[np.float64]

    @property
    def free(self) -> NDArray[np.bool_]:
        """Inputs with positive width."""
        return self.hi > self.lo

    @property
    def mid(self) -> NDArray[np.float64]:
        """Centre of the box."""
        return 0.5 * self.lo + 0.5 * self.hi

    def from_unit(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Map points of the unit cube (``(k, n)``) into the box."""
        return np.clip(self.lo + t * (self.hi - self.lo), self.lo, self.hi)

    def vertices(self) -> NDArray[np.float64]:
        """All corners, each free input at either bound (``2**n_free`` rows)."""
        choices = [(lo, hi) if hi > lo else (lo,) for lo, hi in zip(self.lo, self.hi, strict=True)]
        return np.array(list(itertools.product(*choices)), dtype=np.float64).reshape(
            -1, len(self.names)
        )

    def contains(self, X: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Which rows of ``X`` lie in the box."""
        return np.all((X >= self.lo) & (X <= self.hi), axis=-1)


@dataclass
class IntervalResult:
    """Bounds of every output over one box, with what they are and what they cost.

    Attributes
    ----------
    bounds : dict of str to Interval
        One interval (of the output's trailing shape) per output.
    kind : BoundKind
        Enclosure, exact under conditions, inner estimate or estimate.
    conditions : str
        The conditions under which the bounds are exact, or why they are only an estimate.
    nfev : int
        Model evaluations spent on this box (points; an interval evaluation counts as one).
    method : str
        Registry name of the method.
    success : bool
        False when the method's own check failed (the message says which).
    message : str
        Human-readable account of what happened.
    argmin, argmax : dict of str to ndarray, optional
        Input points (``(..., n_inputs)``, in the box's input order) where each output element
        attains its lower / upper bound, for point-evaluating methods.
    info : dict
        Method-specific details (optimizer used, steps of "auto", ...).

    """

    bounds: dict[str, Interval]
    kind: BoundKind
    conditions: str
    nfev: int
    method: str
    success: bool = True
    message: str = ""
    argmin: dict[str, NDArray[np.float64]] | None = None
    argmax: dict[str, NDArray[np.float64]] | None = None
    info: dict[str, Any] = field(default_factory=dict)

    def __getitem__(self, name: str) -> Interval:
        return self.bounds[name]


MethodFn = Callable[..., list[IntervalResult]]
_REGISTRY: dict[str, MethodFn] = {}


def register_method(name: str) -> Callable[[MethodFn], MethodFn]:
    """Class or function decorator adding a propagation method to the registry."""

    def deco(fn: MethodFn) -> MethodFn:
        if name in _REGISTRY:
            raise ValueError(f"propagation method {name!r} registered twice")
        _REGISTRY[name] = fn
        return fn

    return deco


def get_method(name: str) -> MethodFn:
    """Return the registered method called ``name``; unknown names list the available ones."""
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        raise UnknownNameError("propagation method", str(name), _REGISTRY) from None


def available_methods() -> list[str]:
    """Names of the registered propagation methods."""
    return sorted(_REGISTRY)


# ------------------------------------------------------------------------------------------
# functions shared by the point-evaluating methods
# ------------------------------------------------------------------------------------------
def check_options(method: str, options: dict[str, Any], allowed: Sequence[str]) -> None:
    """Reject unknown options loudly, naming the accepted ones."""
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise InputError(
            f"method {method!r} got unknown option(s) {', '.join(unknown)}; "
            f"accepted: {', '.join(sorted(allowed)) or 'none'}"
        )


def bounds_from_points(
    evaluator: Evaluator, X: NDArray[np.float64], F: NDArray[np.float64]
) -> tuple[dict[str, Interval], dict[str, NDArray], dict[str, NDArray], NDArray, NDArray]:
    """Hull of the output values ``F`` (``(k, m)``) at points ``X`` (``(k, n)``).

    Returns the bounds per output, the argmin/argmax points per output, and the flat lower and
    upper values (``(m,)``).
    """
    if np.isnan(F).any():
        bad = np.flatnonzero(np.isnan(F).any(axis=1))[0]
        raise InputError(f"the model returned NaN at the input point {X[bad].tolist()}")
    imin = np.argmin(F, axis=0)
    imax = np.argmax(F, axis=0)
    cols = np.arange(F.shape[1])
    flo = F[imin, cols]
    fhi = F[imax, cols]
    return (
        pack_bounds(evaluator, flo, fhi),
        points_by_output(evaluator, X[imin]),
        points_by_output(evaluator, X[imax]),
        flo,
        fhi,
    )


def points_by_output(evaluator: Evaluator, P: NDArray[np.float64]) -> dict[str, NDArray]:
    """Split per-output-element points ``P`` (``(m, n)``) by output name."""
    res: dict[str, NDArray] = {}
    i = 0
    for name, shp in evaluator.output_shapes.items():
        size = int(np.prod(shp)) if shp else 1
        res[name] = P[i : i + size].reshape(tuple(shp) + (P.shape[1],))
        i += size
    return res


def pack_bounds(
    evaluator: Evaluator, flo: NDArray[np.float64], fhi: NDArray[np.float64]
) -> dict[str, Interval]:
    """Flat lower/upper output vectors (``(m,)``) to one Interval per output."""
    lo = evaluator.unflatten(np.asarray(flo, dtype=np.float64))
    hi = evaluator.unflatten(np.asarray(fhi, dtype=np.float64))
    return {n: Interval(lo[n], hi[n]) for n in lo}


def flatten_points(argx: dict[str, NDArray], evaluator: Evaluator) -> NDArray[np.float64]:
    """Inverse of :func:`_points_by_output`: ``(m, n)`` points."""
    n = len(evaluator.names)
    return np.concatenate([argx[name].reshape(-1, n) for name in evaluator.output_shapes])


def unit_design(sampler: str, n: int, d: int, seed: Any) -> NDArray[np.float64]:
    """``n`` points of the unit cube ``[0, 1]^d`` from a seeded sampler."""
    from scipy.stats import qmc

    if d == 0:
        return np.zeros((n, 0))
    if sampler == "random":
        return np.random.default_rng(seed).random((n, d))
    if sampler == "lhs":
        return qmc.LatinHypercube(d=d, rng=np.random.default_rng(seed)).random(n)
    if sampler == "sobol":
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # n not a power of 2: still valid
            return qmc.Sobol(d=d, scramble=True, rng=np.random.default_rng(seed)).random(n)
    raise UnknownNameError("sampler", sampler, ("lhs", "random", "sobol"))
