"""The Illinois variant of regula falsi, batched and on scalars: one update for both.

:func:`_illinois` runs on arrays (the unconverged samples of a batch), :func:`_illinois_one`
on the Python floats of one bracket; both take their trial point from :func:`_trial`, update
the bracket by :func:`_illinois_update` and stop by :func:`_converged`. Those three are
written once for both: each choice between two values goes through ``pick(cond, a, b)``,
:func:`numpy.where` on arrays and :func:`_pick` on scalars.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

__all__: list[str] = []


def _pick(cond: Any, a: Any, b: Any) -> Any:
    """``a`` where ``cond`` holds, else ``b``: :func:`numpy.where` of one scalar condition."""
    return a if cond else b


def _ftol(flo: Any, fhi: Any, xtol: float) -> Any:
    """The residual that stops the iteration: far below the bracket's values.

    For the nearly linear margins the root is then within about ``1e-3 xtol`` times the
    bracket width.
    """
    return 1e-3 * xtol * np.maximum(abs(flo), abs(fhi))


def _trial(pick: Callable[[Any, Any, Any], Any], finite: Callable[[Any], Any], lo: Any, hi: Any,
           flo: Any, fhi: Any) -> Any:
    """The next point: the secant root of the bracket, or its midpoint where that is not inside.

    A zero denominator is replaced by NaN, so that floats do not raise: the point is then not
    finite and the midpoint is taken, as for the infinite quotient of arrays. The caller
    silences the floating-point warnings of arrays.
    """
    den = fhi - flo
    xa = hi - fhi * (hi - lo) / pick(den != 0, den, math.nan)
    return pick(finite(xa) & (xa > lo) & (xa < hi), xa, 0.5 * (lo + hi))


def _illinois_update(pick: Callable[[Any, Any, Any], Any], lo: Any, hi: Any, flo: Any,
                     fhi: Any, side: Any, xa: Any, fx: Any) -> tuple[Any, Any, Any, Any, Any]:
    """The bracket after the value ``fx`` at its point ``xa``: ``lo, hi, flo, fhi, side``.

    The root is in ``(xa, hi]`` when ``fx > 0``, else in ``[lo, xa]``. Illinois: the value
    kept at an end point that survives twice in a row is halved. ``side`` is ``1`` after a
    move of the lower end, ``-1`` after one of the upper end (``0`` before the first).
    """
    pos = fx > 0
    fl = pick(pos, fx, flo)
    fh = pick(pos, fhi, fx)
    return (pick(pos, xa, lo), pick(pos, hi, xa),
            pick(pos, fl, pick(side == -1, 0.5 * fl, fl)),
            pick(pos & (side == 1), 0.5 * fh, fh), pick(pos, 1, -1))


def _on_end(fhi: Any, ftol: Any) -> Any:
    """Whether the bracket's upper end is the root: its value meets the residual test.

    A crossing on a grid point leaves the margin zero (or within rounding of it) at that
    end. The secant's point is then the end itself, not inside the bracket, so the midpoint
    would be taken at every step: the end is the answer, without an evaluation. Arrays or
    floats.
    """
    return abs(fhi) <= ftol


def _converged(lo: Any, hi: Any, step: Any, xa: Any, fx: Any, ftol: Any, xtol: float) -> Any:
    """Whether the bracket or the last step is below ``xtol * x``, or ``|fx|`` below ``ftol``."""
    return (hi - lo <= xtol * hi) | (step <= xtol * xa) | (abs(fx) <= ftol)


def _illinois(func: Callable[[np.ndarray, np.ndarray], np.ndarray], lo: np.ndarray,
              hi: np.ndarray, flo: np.ndarray, fhi: np.ndarray, xtol: float, maxiter: int
              ) -> tuple[np.ndarray, int]:
    """Vectorized Illinois regula falsi for roots bracketed by ``flo > 0 >= fhi``.

    ``func(x, idx)`` evaluates the samples ``idx`` at ``x``; only unconverged samples are
    evaluated. A sample has converged when its bracket or its last step is below
    ``xtol * x``.
    """
    lo, hi, flo, fhi = lo.copy(), hi.copy(), flo.copy(), fhi.copy()
    ftol = _ftol(flo, fhi, xtol)
    side = np.zeros(lo.shape, int)
    x = np.full(lo.shape, np.nan)  # no point yet: the first step is not a small step
    on_end = _on_end(fhi, ftol)
    x[on_end] = hi[on_end]
    active = np.flatnonzero(~on_end)
    nfev = 0
    for _ in range(maxiter if active.size else 0):
        a = active
        with np.errstate(divide="ignore", invalid="ignore"):
            xa = _trial(np.where, np.isfinite, lo[a], hi[a], flo[a], fhi[a])
        step = abs(xa - x[a])
        x[a] = xa
        fx = func(xa, a)
        nfev += 1
        lo[a], hi[a], flo[a], fhi[a], side[a] = _illinois_update(
            np.where, lo[a], hi[a], flo[a], fhi[a], side[a], xa, fx)
        done = _converged(lo[a], hi[a], step, xa, fx, ftol[a], xtol)
        active = a[~done]
        if active.size == 0:
            break
    return x, nfev


def _illinois_one(func: Callable[[float], float], lo: float, hi: float, flo: float,
                  fhi: float, xtol: float, maxiter: int) -> tuple[float, int]:
    """:func:`_illinois` of one bracket on Python floats (the same trial, update and test)."""
    lo, hi, flo, fhi = float(lo), float(hi), float(flo), float(fhi)
    ftol = float(_ftol(flo, fhi, xtol))
    if _on_end(fhi, ftol):  # as in _illinois: the upper end is the root
        return hi, 0
    side = 0
    x = math.nan  # no point yet: the first step is not a small step
    nfev = 0
    for _ in range(maxiter):
        xa = _trial(_pick, math.isfinite, lo, hi, flo, fhi)
        step = abs(xa - x)
        x = xa
        fx = func(xa)
        nfev += 1
        lo, hi, flo, fhi, side = _illinois_update(_pick, lo, hi, flo, fhi, side, xa, fx)
        if _converged(lo, hi, step, xa, fx, ftol, xtol):
            break
    return x, nfev
