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


#: The columns of a bracket's row: its ends, the count at the upper end and both margins at
#: both ends.
_BRACKET = ("lo", "hi", "count_hi", "flutter_lo", "flutter_hi", "divergence_lo",
            "divergence_hi")


#: The columns of :data:`_BRACKET` of a bracket's lower and upper end: its Mach number, flutter
#: and divergence margin.
_BELOW, _ABOVE = np.array([0, 3, 5]), np.array([1, 4, 6])


#: The offsets of a cell's two ends in a sequence of points.
_PAIR = np.array([0, 1])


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
    """:func:`_dip_flags` of sequences (R, S), S >= 4, written into ``out`` (R, S - 1)."""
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


def _dip_flags(values: np.ndarray) -> np.ndarray:
    """Cells (..., S-1) of sample sequences (..., S) where the hump guard asks for refinement.

    ``values`` are a positive margin at equally spaced points. A cell is flagged where the
    cubic through the four nearest samples dips inside it below :data:`DIP_FRACTION` of the
    smaller end value (or to zero), or is not finite there. Sequences of fewer than four
    points are interpolated linearly, which cannot dip.
    """
    s = values.shape[-1]
    lead = values.shape[:-1]
    out = np.zeros(lead + (s - 1,), bool)
    if s < 4:
        return out
    first, inner, last = _cubic_maps(7)  # the cubic looked at on seven interior points
    _dip_rows(np.ascontiguousarray(values.reshape(-1, s)), first, inner, last, DIP_FRACTION,
              out.reshape(-1, s - 1))
    return out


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
    p = sample.size
    pts = xlo[:, None] + (xhi - xlo)[:, None] * _fractions(r)  # (P, r)
    c, f, d = _evaluate_points(system, np.repeat(sample, r), pts.ravel(), method)
    c = c.reshape(p, r)
    # each cell's points from end to end (P, r + 2): Mach number, flutter and divergence margin
    seq = np.empty((3, p, r + 2))
    seq[:, :, 0] = xlo, f_ends[:, 0], d_ends[:, 0]
    seq[:, :, -1] = xhi, f_ends[:, 1], d_ends[:, 1]
    seq[0, :, 1:-1] = pts
    seq[1, :, 1:-1] = f.reshape(p, r)
    seq[2, :, 1:-1] = d.reshape(p, r)
    unstable = c > 0
    hit = unstable.any(axis=1)
    # index in the sequence of the first unstable point (r + 2, past the end, where none is)
    first = np.where(hit, unstable.argmax(axis=1) + 1, r + 2)
    h = np.flatnonzero(hit)
    j = first[h]
    # the brackets, rows of _BRACKET: both ends' Mach numbers and margins, the upper's count
    table = np.empty((h.size, 7))
    table[:, _BELOW] = seq[:, h, j - 1].T
    table[:, _ABOVE] = seq[:, h, j].T
    table[:, 2] = c[h, j - 1]
    out = [(sample[h], table)]
    nfev = 1
    if level < REFINE_LEVELS:
        flags = _dip_flags(seq[1:]).any(axis=0)  # (P, r + 1) sub-cells
        flags &= np.arange(r + 1) < (first - 1)[:, None]  # both ends stable
        kk, cc = np.nonzero(flags)
        if kk.size:
            ends = seq[:, kk[:, None], cc[:, None] + _PAIR]  # (3, K, 2) the sub-cells' ends
            s2, v2, nf = _guard(system, sample[kk], ends[0, :, 0], ends[0, :, 1], ends[1],
                                ends[2], method, level + 1)
            nfev += nf
            out.append((s2, v2))
    if len(out) == 1:
        return out[0][0], out[0][1], nfev
    return np.concatenate([o[0] for o in out]), np.concatenate([o[1] for o in out]), nfev
