"""The hump guard: where a margin's cubic model dips inside a cell, refine the cell."""

from __future__ import annotations

from functools import lru_cache

import numba
import numpy as np

from fuzzywing.analysis.flutter.margins import _evaluate_points
from fuzzywing.analysis.flutter.system import AeroelasticSystem

__all__ = ["DIP_FRACTION", "REFINE_LEVELS", "REFINE_POINTS"]


#: Interior points of a cell refined by the hump guard (the cell is split into this many plus
#: one sub-cells), and the refinement depth: a flagged cell of the default grid is resolved
#: down to ``0.25 / 8^3 = 5e-4`` in Mach.
REFINE_POINTS = 7


REFINE_LEVELS = 3


#: The hump guard flags a cell where the cubic through the margin's four nearest samples dips
#: inside the cell below this fraction of the smaller end value (a root approaches the
#: imaginary axis there and may touch it between the samples).
DIP_FRACTION = 0.5


#: Interior points of a cell at which the dip test evaluates the cubic.
_DIP_POINTS = 7


#: The columns of a bracket's row: its ends, the count at the upper end and both margins at
#: both ends.
_BRACKET = ("lo", "hi", "count_hi", "flutter_lo", "flutter_hi", "divergence_lo",
            "divergence_hi")


@lru_cache(maxsize=16)
def _fractions(points: int) -> np.ndarray:
    """The interior points ``1/(points + 1), ..., points/(points + 1)`` of a unit cell."""
    out = np.arange(1, points + 1) / (points + 1)
    out.flags.writeable = False
    return out


@lru_cache(maxsize=16)
def _cubic_weights(points: int) -> np.ndarray:
    """Weights (3, points, 4) of the cubic through four equally spaced samples.

    For a cell between samples ``1, 2`` of the window (``[0]``), ``0, 1`` (``[1]``, the first
    cell of a sequence) and ``2, 3`` (``[2]``, the last), the cubic's values at ``points``
    interior points of the cell.
    """
    t = np.arange(1, points + 1) / (points + 1)
    nodes = np.arange(4.0)
    out = np.empty((3, points, 4))
    for w, start in enumerate((1.0, 0.0, 2.0)):
        x = start + t
        for j in range(4):
            others = nodes[nodes != j]
            out[w, :, j] = np.prod((x[:, None] - others) / (j - others), axis=1)
    out.flags.writeable = False
    return out


@lru_cache(maxsize=16)
def _cubic_maps(points: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The weights of :func:`_cubic_weights` as the right factors (4, points) of products.

    The first cell's, an interior cell's and the last cell's (read-only views).
    """
    w = _cubic_weights(points)
    return w[1].T, w[0].T, w[2].T


# error_model='numpy': a division by zero gives inf or NaN, as in numpy
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _dip_rows(values: np.ndarray, first: np.ndarray, inner: np.ndarray, last: np.ndarray,
              fraction: float, out: np.ndarray) -> None:
    """Cells (R, S - 1) of sample sequences (R, S), S >= 4, where the guard asks to refine.

    ``values`` are a positive margin at equally spaced points. A cell is flagged (in ``out``)
    where the cubic through the four nearest samples dips inside it below ``fraction`` of the
    smaller end value (or to zero), or is not finite there; the weights ``first``, ``inner``
    and ``last`` (4, points) of :func:`_cubic_maps` give the cubic's values at the cell's
    interior points (the first and the last cell take the window at their end).
    """
    rows, s = values.shape
    points = inner.shape[1]
    for r in range(rows):
        v = values[r]
        for k in range(s - 1):
            # the window of four samples around cell k: k-1..k+2, or the one at its end
            if k == 0:
                start, weights = 0, first
            elif k == s - 2:
                start, weights = s - 4, last
            else:
                start, weights = k - 1, inner
            low = np.inf
            nan = False
            for q in range(points):
                x = (v[start] * weights[0, q] + v[start + 1] * weights[1, q]
                     + v[start + 2] * weights[2, q] + v[start + 3] * weights[3, q])
                if np.isnan(x):
                    nan = True
                elif x < low:
                    low = x
            a, b = v[k], v[k + 1]
            end = a if a < b else b
            ends_nan = np.isnan(a) or np.isnan(b)
            out[r, k] = nan or np.isinf(low) or (not ends_nan and low < fraction * end)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _refine_level(xlo: np.ndarray, xhi: np.ndarray, f_ends: np.ndarray, d_ends: np.ndarray,
                  pts: np.ndarray, c: np.ndarray, f: np.ndarray, d: np.ndarray,
                  first_w: np.ndarray, inner_w: np.ndarray, last_w: np.ndarray,
                  fraction: float, dip: bool
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One level of :func:`_guard` on the values at the cells' interior points.

    ``xlo``, ``xhi`` (P,) the cells, ``f_ends``, ``d_ends`` (P, 2) the margins at their ends,
    ``pts`` (P, r) the interior points and ``c``, ``f``, ``d`` (P r,) the count and margins
    there. Returns the cells with an unstable interior point (H,), their brackets (H, 7) of
    :data:`_BRACKET` values (the sub-cell below the first unstable point), and, with ``dip``,
    the cells (K,) and ends (3, K, 2) (Mach number, flutter and divergence margin) of the
    stable sub-cells (both ends below the first unstable point) that the cubic test flags.
    """
    p, r = pts.shape
    n = r + 2
    # each cell's points from end to end: Mach number (P, n), then the flutter margins of
    # every cell and the divergence margins of every cell (2P, n)
    xs = np.empty((p, n))
    vals = np.empty((2 * p, n))
    first = np.empty(p, np.int64)  # the first unstable point, n (past the end) where none is
    hits = 0
    for i in range(p):
        xs[i, 0], xs[i, n - 1] = xlo[i], xhi[i]
        vals[i, 0], vals[i, n - 1] = f_ends[i, 0], f_ends[i, 1]
        vals[p + i, 0], vals[p + i, n - 1] = d_ends[i, 0], d_ends[i, 1]
        first[i] = n
        for q in range(r):
            xs[i, q + 1] = pts[i, q]
            vals[i, q + 1] = f[i * r + q]
            vals[p + i, q + 1] = d[i * r + q]
            if first[i] == n and c[i * r + q] > 0:
                first[i] = q + 1
        if first[i] < n:
            hits += 1
    cells = np.empty(hits, np.int64)
    table = np.empty((hits, 7))
    k = 0
    for i in range(p):
        j = first[i]
        if j < n:
            cells[k] = i
            table[k, 0], table[k, 1], table[k, 2] = xs[i, j - 1], xs[i, j], c[i * r + j - 1]
            table[k, 3], table[k, 4] = vals[i, j - 1], vals[i, j]
            table[k, 5], table[k, 6] = vals[p + i, j - 1], vals[p + i, j]
            k += 1
    if not dip:
        return cells, table, np.empty(0, np.int64), np.empty((3, 0, 2))
    flags = np.zeros((2 * p, n - 1), np.bool_)
    _dip_rows(vals, first_w, inner_w, last_w, fraction, flags)
    flagged = 0
    for i in range(p):
        for q in range(min(n - 1, first[i] - 1)):  # both ends stable
            if flags[i, q] or flags[p + i, q]:
                flagged += 1
    sub = np.empty(flagged, np.int64)
    ends = np.empty((3, flagged, 2))
    k = 0
    for i in range(p):
        for q in range(min(n - 1, first[i] - 1)):
            if flags[i, q] or flags[p + i, q]:
                sub[k] = i
                ends[0, k, 0], ends[0, k, 1] = xs[i, q], xs[i, q + 1]
                ends[1, k, 0], ends[1, k, 1] = vals[i, q], vals[i, q + 1]
                ends[2, k, 0], ends[2, k, 1] = vals[p + i, q], vals[p + i, q + 1]
                k += 1
    return cells, table, sub, ends


def _guard(system: AeroelasticSystem, sample: np.ndarray, xlo: np.ndarray, xhi: np.ndarray,
           f_ends: np.ndarray, d_ends: np.ndarray, method: str, level: int
           ) -> tuple[np.ndarray, np.ndarray, int]:
    """Refine the flagged cells ``[xlo, xhi]`` of samples ``sample`` (one entry per cell).

    ``f_ends``, ``d_ends`` (P, 2) are the margins at the cell ends. Each cell is split by
    :data:`REFINE_POINTS` interior points; a sub-cell whose upper end is unstable brackets a
    crossing, and stable sub-cells that the cubic guard flags again are refined in turn,
    :data:`REFINE_LEVELS` deep. Returns the brackets found, any number per sample: their
    samples and a table (K, 7) of :data:`_BRACKET` values, and the batched evaluations made.
    """
    r = REFINE_POINTS
    pts = xlo[:, None] + (xhi - xlo)[:, None] * _fractions(r)  # (P, r)
    c, f, d = _evaluate_points(system, np.repeat(sample, r), pts.ravel(), method)
    first_w, inner_w, last_w = _cubic_maps(_DIP_POINTS)
    cells, table, sub, ends = _refine_level(
        np.ascontiguousarray(xlo, float), np.ascontiguousarray(xhi, float),
        np.ascontiguousarray(f_ends, float), np.ascontiguousarray(d_ends, float), pts,
        np.ascontiguousarray(c, np.int64), np.ascontiguousarray(f, float),
        np.ascontiguousarray(d, float), first_w, inner_w, last_w, DIP_FRACTION,
        level < REFINE_LEVELS)
    nfev = 1
    if sub.size == 0:
        return sample[cells], table, nfev
    s2, v2, nf = _guard(system, sample[sub], ends[0, :, 0], ends[0, :, 1], ends[1], ends[2],
                        method, level + 1)
    return (np.concatenate([sample[cells], s2]), np.concatenate([table, v2]), nfev + nf)
