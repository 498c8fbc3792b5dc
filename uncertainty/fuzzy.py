"""Fuzzy numbers with piecewise-linear membership functions, their alpha-cuts and membership.

A fuzzy number here is normal (some point has membership 1), convex (every alpha-cut is one
closed interval) and has a bounded support. Its membership function is piecewise linear: it
rises from 0 to 1 along a *left branch* of points ``(x, alpha)``, stays 1 on the core, and falls
back to 0 along a *right branch*. The alpha-cut at level ``alpha`` is the closed interval
``{x : mu(x) >= alpha}`` for ``alpha > 0`` and the closure of the support for ``alpha = 0``.

:class:`TriangularFuzzy` and :class:`TrapezoidalFuzzy` are the two common special cases;
:meth:`PiecewiseLinearFuzzy.from_cuts` rebuilds a membership function from nested cuts, which is
how the fuzzy propagation mode returns its outputs.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .exceptions import FuzzyNumberError
from .interval import Interval

__all__ = [
    "FuzzyNumber",
    "PiecewiseLinearFuzzy",
    "TrapezoidalFuzzy",
    "TriangularFuzzy",
    "check_alpha",
]


def check_alpha(alpha: float) -> float:
    """Return ``alpha`` as a float after checking ``0 <= alpha <= 1``."""
    try:
        a = float(alpha)
    except (TypeError, ValueError) as e:
        raise FuzzyNumberError(f"alpha level must be a number in [0, 1], got {alpha!r}") from e
    if not 0.0 <= a <= 1.0:  # also rejects NaN
        raise FuzzyNumberError(f"alpha level must lie in [0, 1], got {alpha!r}")
    return a


class FuzzyNumber:
    """A piecewise-linear fuzzy number given by its left and right branches.

    Parameters
    ----------
    left : sequence of (x, alpha)
        Points of the rising branch, ``x`` non-decreasing and ``alpha`` strictly increasing from
        0 to 1 (first point alpha 0, last point alpha 1).
    right : sequence of (x, alpha)
        Points of the falling branch, ``x`` non-decreasing and ``alpha`` strictly decreasing from
        1 to 0; its first ``x`` must not be below the last ``x`` of ``left`` (the core).

    """

    def __init__(
        self, left: Sequence[tuple[float, float]], right: Sequence[tuple[float, float]]
    ) -> None:
        lx, la = _branch(left, "left")
        rx, ra = _branch(right, "right")
        if la[0] != 0.0 or la[-1] != 1.0:
            raise FuzzyNumberError("the left branch must run from alpha 0 to alpha 1")
        if ra[0] != 1.0 or ra[-1] != 0.0:
            raise FuzzyNumberError("the right branch must run from alpha 1 to alpha 0")
        if np.any(np.diff(la) <= 0):
            raise FuzzyNumberError(f"left-branch alphas must increase strictly, got {la.tolist()}")
        if np.any(np.diff(ra) >= 0):
            raise FuzzyNumberError(f"right-branch alphas must decrease strictly, got {ra.tolist()}")
        if np.any(np.diff(lx) < 0):
            raise FuzzyNumberError(f"left-branch x must be non-decreasing, got {lx.tolist()}")
        if np.any(np.diff(rx) < 0):
            raise FuzzyNumberError(f"right-branch x must be non-decreasing, got {rx.tolist()}")
        if rx[0] < lx[-1]:
            raise FuzzyNumberError(
                f"the core is empty: it would run from {lx[-1]!r} to {rx[0]!r}"
            )
        self._lx, self._la, self._rx, self._ra = lx, la, rx, ra

    # ---- description -----------------------------------------------------------------------
    @property
    def support(self) -> Interval:
        """The closure of the support (the alpha = 0 cut)."""
        return Interval(self._lx[0], self._rx[-1])

    @property
    def core(self) -> Interval:
        """The alpha = 1 cut."""
        return Interval(self._lx[-1], self._rx[0])

    @property
    def nominal(self) -> float:
        """The midpoint of the core: the value used by a deterministic analysis."""
        return float(0.5 * self._lx[-1] + 0.5 * self._rx[0])

    def breakpoints(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """All ``(x, mu)`` vertices of the membership function, left to right."""
        x = np.concatenate([self._lx, self._rx])
        mu = np.concatenate([self._la, self._ra])
        return x, mu

    # ---- cuts and membership ---------------------------------------------------------------
    def cut(self, alpha: float) -> Interval:
        """Return the alpha-cut ``{x : mu(x) >= alpha}`` (the support's closure at alpha 0)."""
        a = check_alpha(alpha)
        lo = float(np.interp(a, self._la, self._lx))
        # np.interp needs increasing abscissae: the right branch is read backwards.
        hi = float(np.interp(a, self._ra[::-1], self._rx[::-1]))
        return Interval(lo, hi)

    def cuts(self, levels: Sequence[float]) -> list[Interval]:
        """Return the cuts at several levels."""
        return [self.cut(a) for a in levels]

    def membership(self, x: ArrayLike) -> NDArray[np.float64]:
        """Membership grade ``mu(x)`` in [0, 1], vectorized over ``x``.

        At a vertical edge (two vertices with the same x) the larger grade is returned, which
        makes the function upper semicontinuous, as a fuzzy number's must be.
        """
        xv = np.asarray(x, dtype=np.float64)
        if np.isnan(xv).any():
            raise FuzzyNumberError("membership: x contains NaN")
        mu_l = _branch_grade(xv, self._lx, self._la, rising=True)
        mu_r = _branch_grade(xv, self._rx, self._ra, rising=False)
        core = (xv >= self._lx[-1]) & (xv <= self._rx[0])
        mu = np.where(xv < self._lx[-1], mu_l, mu_r)
        return np.where(core, 1.0, mu)

    def __repr__(self) -> str:
        x, mu = self.breakpoints()
        pts = ", ".join(f"({a:.6g}, {m:.3g})" for a, m in zip(x, mu, strict=True))
        return f"{type(self).__name__}[{pts}]"


def _branch(points: Sequence[tuple[float, float]], name: str) -> tuple[NDArray, NDArray]:
    try:
        arr = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise FuzzyNumberError(f"{name} branch must be a sequence of (x, alpha) pairs") from e
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 2:
        raise FuzzyNumberError(
            f"{name} branch must hold at least two (x, alpha) pairs, got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise FuzzyNumberError(f"{name} branch contains NaN or infinite values: {arr.tolist()}")
    return arr[:, 0].copy(), arr[:, 1].copy()


def _branch_grade(x: NDArray, xs: NDArray, al: NDArray, *, rising: bool) -> NDArray:
    """Grade along one branch; outside the branch's x range it is 0 (beyond the support)."""
    out = np.zeros(x.shape)
    inside = (x >= xs[0]) & (x <= xs[-1])
    xi = x[inside]
    # For the rising branch take the last vertex at or left of x (highest grade on a tie);
    # for the falling one the first vertex at or right of x.
    if rising:
        k = np.clip(np.searchsorted(xs, xi, side="right") - 1, 0, len(xs) - 2)
    else:
        k = np.clip(np.searchsorted(xs, xi, side="left") - 1, 0, len(xs) - 2)
    x0, x1 = xs[k], xs[k + 1]
    a0, a1 = al[k], al[k + 1]
    span = x1 - x0
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(span > 0, (xi - x0) / span, 0.0 if not rising else 1.0)
    g = a0 + t * (a1 - a0)
    # on a vertical edge take the higher grade
    g = np.where(span > 0, g, np.maximum(a0, a1))
    out[inside] = np.clip(g, 0.0, 1.0)
    return out


class PiecewiseLinearFuzzy(FuzzyNumber):
    """A general piecewise-linear fuzzy number (see :class:`FuzzyNumber` for the parameters)."""

    @classmethod
    def from_cuts(cls, levels: Sequence[float], cuts: Sequence[Interval]) -> PiecewiseLinearFuzzy:
        """Rebuild a membership function from nested alpha-cuts.

        Parameters
        ----------
        levels : sequence of float
            Alpha levels, strictly increasing, the first 0 and the last 1.
        cuts : sequence of Interval
            Scalar intervals, one per level; each must contain the next (nested).

        Notes
        -----
        Between two levels the branches are linear, so the result interpolates the cuts.

        """
        lv = [check_alpha(a) for a in levels]
        if len(lv) != len(cuts) or len(lv) < 2:
            raise FuzzyNumberError("from_cuts needs as many cuts as levels, and at least two")
        if lv[0] != 0.0 or lv[-1] != 1.0 or any(b <= a for a, b in zip(lv, lv[1:], strict=False)):
            raise FuzzyNumberError(
                f"from_cuts levels must increase strictly from 0 to 1, got {lv}"
            )
        lo = [float(c.lo) for c in cuts]
        hi = [float(c.hi) for c in cuts]
        for k in range(len(lv) - 1):
            if lo[k + 1] < lo[k] or hi[k + 1] > hi[k]:
                raise FuzzyNumberError(
                    f"cuts are not nested: the cut at alpha {lv[k + 1]} "
                    f"[{lo[k + 1]}, {hi[k + 1]}] is not inside the cut at alpha {lv[k]} "
                    f"[{lo[k]}, {hi[k]}]"
                )
        left = list(zip(lo, lv, strict=True))
        right = list(zip(hi[::-1], lv[::-1], strict=True))
        return cls(left, right)


class TrapezoidalFuzzy(FuzzyNumber):
    """Trapezoidal fuzzy number: support ``[a, d]``, core ``[b, c]``, ``a <= b <= c <= d``."""

    def __init__(self, a: float, b: float, c: float, d: float) -> None:
        vals = [float(v) for v in (a, b, c, d)]
        if any(np.isnan(v) for v in vals):
            raise FuzzyNumberError(f"trapezoidal fuzzy number with NaN: {vals}")
        if not (vals[0] <= vals[1] <= vals[2] <= vals[3]):
            raise FuzzyNumberError(
                f"trapezoidal fuzzy number needs a <= b <= c <= d, got {vals}"
            )
        self.a, self.b, self.c, self.d = vals
        super().__init__([(vals[0], 0.0), (vals[1], 1.0)], [(vals[2], 1.0), (vals[3], 0.0)])


class TriangularFuzzy(FuzzyNumber):
    """Triangular fuzzy number ``tri(lower, mode, upper)``, ``lower <= mode <= upper``."""

    def __init__(self, lower: float, mode: float, upper: float) -> None:
        vals = [float(v) for v in (lower, mode, upper)]
        if any(np.isnan(v) for v in vals):
            raise FuzzyNumberError(f"triangular fuzzy number with NaN: {vals}")
        if vals[0] > vals[1]:
            raise FuzzyNumberError(
                f"triangular fuzzy number needs lower <= mode, got lower={vals[0]!r} > "
                f"mode={vals[1]!r}"
            )
        if vals[1] > vals[2]:
            raise FuzzyNumberError(
                f"triangular fuzzy number needs mode <= upper, got mode={vals[1]!r} > "
                f"upper={vals[2]!r}"
            )
        self.lower, self.mode, self.upper = vals
        super().__init__([(vals[0], 0.0), (vals[1], 1.0)], [(vals[1], 1.0), (vals[2], 0.0)])
