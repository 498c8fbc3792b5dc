"""Independent checks of the search: divergence by ``det K``, flutter by a dense scan."""

from __future__ import annotations

import numpy as np
import scipy.linalg.lapack
import scipy.optimize

from fuzzywing.analysis.flutter.roots import _illinois
from fuzzywing.analysis.flutter.search import DEFAULT_MACH_STEP, _grid, check_search_range
from fuzzywing.analysis.flutter.system import AeroelasticSystem

__all__ = ["divergence_mach", "flutter_mach_by_scan"]


def divergence_mach(system: AeroelasticSystem, *, mach_min: float = 1.0,
                    mach_max: float = 30.0, mach_step: float = DEFAULT_MACH_STEP,
                    xtol: float = 1e-12) -> np.ndarray:
    """Lowest Mach number where ``det(K_s + K_a(M)) = 0`` (static divergence); NaN if none.

    The first sign change of the determinant on the grid, refined by Illinois.
    """
    mach_min, mach_max, mach_step = float(mach_min), float(mach_max), float(mach_step)
    check_search_range(mach_min, mach_max, mach_step)
    grid = _grid(mach_min, mach_max, mach_step)
    b = system.batch
    stiff = system._stiff_poly
    dets = np.stack([np.linalg.det(system._scaled(stiff, m)) for m in grid])  # (G, B)
    bad = dets[1:] <= 0
    hit = bad.any(axis=0) & (dets[0] > 0)
    t = np.argmax(bad, axis=0)
    out = np.full(b, np.nan)
    idx = np.flatnonzero(hit)
    if idx.size:
        sub = system.take(idx)

        def func(m: np.ndarray, i: np.ndarray) -> np.ndarray:
            s = sub if i.size == sub.batch else sub.take(i)
            return np.linalg.det(s._scaled(s._stiff_poly, m))

        ti = t[idx]
        out[idx], _ = _illinois(func, grid[ti], grid[ti + 1], dets[ti, idx],
                                dets[ti + 1, idx], xtol, 100)
    return out


def flutter_mach_by_scan(system: AeroelasticSystem, *, mach_min: float = 1.0,
                         mach_max: float = 30.0, points: int = 900) -> np.ndarray:
    """First loss of stability by a dense eigenvalue scan: an independent check of the search.

    The largest real part of the eigenvalues of the state matrix on ``points`` uniformly spaced
    Mach numbers, its first non-negative value refined by Brent's method on that largest real
    part. It shares neither the Routh count, the Hurwitz margins nor the hump guard with
    :func:`find_flutter`; it misses a hump narrower than its grid spacing. NaN where the scan
    finds no unstable point or the first point is unstable [-].
    """
    grid = np.linspace(float(mach_min), float(mach_max), int(points))
    growth = np.stack([np.linalg.eigvals(system.state_matrix(m)).real.max(axis=1)
                       for m in grid])  # (G, B)
    out = np.full(system.batch, np.nan)
    for i in range(system.batch):
        bad = np.flatnonzero(growth[:, i] >= 0)
        if bad.size == 0 or bad[0] == 0:
            continue
        one = system.take(np.array([i]))

        def largest_real(m: float, one: AeroelasticSystem = one) -> float:
            return float(np.linalg.eigvals(one.state_matrix(m)).real.max())

        out[i] = scipy.optimize.brentq(largest_real, grid[bad[0] - 1], grid[bad[0]],
                                       xtol=1e-12)
    return out
