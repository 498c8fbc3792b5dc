"""The Illinois variant of regula falsi, batched and on Python floats."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

__all__: list[str] = []


def _illinois(func: Callable[[np.ndarray, np.ndarray], np.ndarray], lo: np.ndarray,
              hi: np.ndarray, flo: np.ndarray, fhi: np.ndarray, xtol: float, maxiter: int
              ) -> tuple[np.ndarray, int]:
    """Vectorized Illinois regula falsi for roots bracketed by ``flo > 0 >= fhi``.

    ``func(x, idx)`` evaluates the samples ``idx`` at ``x``; only unconverged samples are
    evaluated. A sample has converged when its bracket or its last step is below
    ``xtol * x``.
    """
    lo, hi, flo, fhi = lo.copy(), hi.copy(), flo.copy(), fhi.copy()
    # a residual far below the bracket's values: for the nearly linear margins the root is then
    # within about 1e-3 xtol times the bracket width
    ftol = 1e-3 * xtol * np.maximum(np.abs(flo), np.abs(fhi))
    side = np.zeros(lo.shape, int)
    x = 0.5 * (lo + hi)
    active = np.arange(lo.size)
    nfev = 0
    for _ in range(maxiter):
        a = active
        with np.errstate(divide="ignore", invalid="ignore"):
            xa = hi[a] - fhi[a] * (hi[a] - lo[a]) / (fhi[a] - flo[a])
        xa = np.where(np.isfinite(xa) & (xa > lo[a]) & (xa < hi[a]), xa, 0.5 * (lo[a] + hi[a]))
        step = np.abs(xa - x[a])
        x[a] = xa
        fx = func(xa, a)
        nfev += 1
        pos = fx > 0  # root in (x, hi] when f(x) > 0, else in [lo, x]
        lo[a] = np.where(pos, xa, lo[a])
        hi[a] = np.where(pos, hi[a], xa)
        fl = np.where(pos, fx, flo[a])
        fh = np.where(pos, fhi[a], fx)
        # Illinois: halve the value kept at an end point that survives twice in a row
        fhi[a] = np.where(pos & (side[a] == 1), 0.5 * fh, fh)
        flo[a] = np.where(~pos & (side[a] == -1), 0.5 * fl, fl)
        side[a] = np.where(pos, 1, -1)
        done = (hi[a] - lo[a] <= xtol * hi[a]) | (step <= xtol * xa) | (np.abs(fx) <= ftol[a])
        active = a[~done]
        if active.size == 0:
            break
    return x, nfev


def _illinois_one(func: Callable[[float], float], lo: float, hi: float, flo: float,
                  fhi: float, xtol: float, maxiter: int) -> tuple[float, int]:
    """:func:`_illinois` of one bracket, on Python floats (the same updates and tests)."""
    ftol = 1e-3 * xtol * max(abs(flo), abs(fhi))
    side = 0
    x = 0.5 * (lo + hi)
    nfev = 0
    for _ in range(maxiter):
        den = fhi - flo
        xa = hi - fhi * (hi - lo) / den if den != 0.0 else math.nan
        if not (math.isfinite(xa) and lo < xa < hi):
            xa = 0.5 * (lo + hi)
        step = abs(xa - x)
        x = xa
        fx = func(xa)
        nfev += 1
        pos = fx > 0  # root in (x, hi] when f(x) > 0, else in [lo, x]
        if pos:
            lo, fl, fh = xa, fx, fhi
        else:
            hi, fl, fh = xa, flo, fx
        # Illinois: halve the value kept at an end point that survives twice in a row
        fhi = 0.5 * fh if pos and side == 1 else fh
        flo = 0.5 * fl if not pos and side == -1 else fl
        side = 1 if pos else -1
        if hi - lo <= xtol * hi or step <= xtol * xa or abs(fx) <= ftol:
            break
    return x, nfev
