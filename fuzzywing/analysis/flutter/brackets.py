"""The bracket of each sample's first loss of stability, from the scan and the hump guard.

The second stage of the search (:func:`~fuzzywing.analysis.flutter.search.find_flutter`):
from the scan's counts and margins, the cell of each sample's first unstable grid point, and
the cells the hump guard refines (:mod:`~fuzzywing.analysis.flutter.guard`), of which the
earliest unstable point wins. The bookkeeping over cells and samples is compiled (numba).
"""

from __future__ import annotations

import numba
import numpy as np

from fuzzywing.analysis.flutter.guard import (
    _DIP_POINTS,
    DIP_FRACTION,
    _cubic_maps,
    _dip_rows,
    _guard,
)
from fuzzywing.analysis.flutter.system import AeroelasticSystem

__all__: list[str] = []


def _brackets(system: AeroelasticSystem, grid: np.ndarray, count: np.ndarray,
              margins: np.ndarray, stop: np.ndarray, method: str
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The bracket of each sample's first loss of stability, from the scan and the hump guard.

    The cell of the first unstable grid point, unless a refined cell holds an earlier unstable
    point: the hump guard refines each sample's stable cells that the cubic test flags and
    the cell of its first unstable grid point (a hump before the crossing there leaves the
    cell's lower end and perhaps its midpoint stable, and halving on the count would step
    over it). Arguments as :func:`_scan` returns them.

    Returns
    -------
    bracket : numpy.ndarray, shape (B, 7)
        Rows of :data:`~fuzzywing.analysis.flutter.guard._BRACKET` values (meaningful where
        ``has``).
    has : numpy.ndarray of bool, shape (B,)
        Samples with a bracket.
    unstable0 : numpy.ndarray of bool, shape (B,)
        Samples unstable at the first grid point.
    nfev : int
        Batched evaluations of the guard.

    """
    first_w, inner_w, last_w = _cubic_maps(_DIP_POINTS)  # the dip test's cubic, as the guard's
    brk, has, unstable0, kk, cc, ends = _scan_brackets(grid, count, margins, stop, first_w,
                                                       inner_w, last_w, DIP_FRACTION)
    if kk.size == 0:
        return brk, has, unstable0, 0
    s, found, nfev = _guard(system, kk, grid[cc], grid[cc + 1], ends[0], ends[1], method, 1)
    _take_earliest(s, found, brk, has)
    return brk, has, unstable0, nfev


# error_model='numpy' on the kernels: inf and NaN as in numpy, no exception


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _scan_brackets(grid: np.ndarray, count: np.ndarray, margins: np.ndarray, stop: np.ndarray,
                   first_w: np.ndarray, inner_w: np.ndarray, last_w: np.ndarray,
                   fraction: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                             np.ndarray, np.ndarray]:
    """The scan's brackets and the cells the hump guard refines (:func:`_brackets`).

    Returns the bracket rows (B, 7), ``has`` and ``unstable0`` (B,), and the cells to refine:
    their samples and lower grid indices (K,) in the order of :func:`numpy.nonzero` over
    (sample, cell), and both margins at both their ends (2, K, 2).
    """
    g, b = count.shape
    brk = np.empty((b, 7))
    has = np.empty(b, np.bool_)
    unstable0 = np.empty(b, np.bool_)
    top = 0
    for i in range(b):
        unstable0[i] = count[0, i] > 0
        has[i] = stop[i] < g and not unstable0[i]
        k1 = min(stop[i], g - 1)
        k0 = max(k1 - 1, 0)
        brk[i, 0], brk[i, 1], brk[i, 2] = grid[k0], grid[k1], count[k1, i]
        brk[i, 3], brk[i, 4] = margins[0, k0, i], margins[0, k1, i]
        brk[i, 5], brk[i, 6] = margins[1, k0, i], margins[1, k1, i]
        top = max(top, stop[i])
    reach = min(g, top + 2)
    # the stable stretch of each sample: its flutter margins in rows 0..B-1, its divergence
    # margins in rows B..2B-1, the grid up to the last stop
    vals = np.empty((2 * b, reach))
    for m in range(2):
        for i in range(b):
            for k in range(reach):
                vals[m * b + i, k] = margins[m, k, i]
    dip = np.zeros((2 * b, reach - 1), np.bool_)
    if reach >= 4:
        _dip_rows(vals, first_w, inner_w, last_w, fraction, dip)
    flags = np.zeros((b, reach - 1), np.bool_)
    n = 0
    for i in range(b):
        if unstable0[i]:
            continue
        for c in range(min(reach - 1, stop[i] - 1)):  # both ends stable, flagged
            if dip[i, c] or dip[b + i, c]:
                flags[i, c] = True
        if has[i]:  # and the cell of the first unstable grid point
            flags[i, stop[i] - 1] = True
        for c in range(reach - 1):
            if flags[i, c]:
                n += 1
    kk = np.empty(n, np.int64)
    cc = np.empty(n, np.int64)
    ends = np.empty((2, n, 2))
    j = 0
    for i in range(b):
        for c in range(reach - 1):
            if flags[i, c]:
                kk[j], cc[j] = i, c
                for m in range(2):
                    ends[m, j, 0], ends[m, j, 1] = margins[m, c, i], margins[m, c + 1, i]
                j += 1
    return brk, has, unstable0, kk, cc, ends


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _take_earliest(samples: np.ndarray, found: np.ndarray, brk: np.ndarray,
                   has: np.ndarray) -> None:
    """Keep, for each sample, the guard's bracket of its earliest unstable point.

    ``found`` (K, 7) are the guard's brackets of ``samples`` (K,); a sample's bracket ``brk``
    (B, 7) is replaced by the one of smallest upper end (the first of equals) where it has
    none or that one ends earlier.
    """
    best = np.full(brk.shape[0], -1, np.int64)
    for j in range(samples.size):
        i = samples[j]
        if best[i] < 0 or found[j, 1] < found[best[i], 1]:
            best[i] = j
    for i in range(brk.shape[0]):
        j = best[i]
        if j >= 0 and (not has[i] or found[j, 1] < brk[i, 1]):
            brk[i, :] = found[j, :]
            has[i] = True
