"""The hump guard: where a margin's cubic model dips inside a cell, refine the cell."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from fuzzywing.analysis.flutter.margins import _evaluate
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


@lru_cache(maxsize=64)
def _windows(points: int) -> np.ndarray:
    """Index (points - 3, 4) of the windows of four consecutive samples (read-only)."""
    out = np.arange(points - 3)[:, None] + np.arange(4)[None, :]
    out.flags.writeable = False
    return out


def _dip_flags(values: np.ndarray) -> np.ndarray:
    """Cells (..., S-1) of sample sequences (..., S) where the hump guard asks for refinement.

    ``values`` are a positive margin at equally spaced points. A cell is flagged where the
    cubic through the four nearest samples dips inside it below :data:`DIP_FRACTION` of the
    smaller end value (or to zero). Sequences of fewer than four points are interpolated
    linearly, which cannot dip.
    """
    s = values.shape[-1]
    cells = s - 1
    if s < 4:
        return np.zeros(values.shape[:-1] + (cells,), bool)
    first, inner, last = _cubic_maps(7)
    # windows of four samples: cell k uses k-1..k+2, the first and the last cells the window at
    # their end of the sequence
    win = values[..., _windows(s)]  # (..., S-3, 4)
    model = np.concatenate([win[..., :1, :] @ first, win @ inner, win[..., -1:, :] @ last],
                           axis=-2)  # (..., S-1, 7)
    ends = np.minimum(values[..., :-1], values[..., 1:])
    low = np.minimum.reduce(model, axis=-1)
    return (low < DIP_FRACTION * ends) | ~np.isfinite(low)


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
    t = np.arange(1, r + 1) / (r + 1)
    pts = xlo[:, None] + (xhi - xlo)[:, None] * t[None, :]  # (P, r)
    c, f, d = _evaluate(system.take(np.repeat(sample, r)), pts.ravel(), method)
    nfev = 1
    c, f, d = c.reshape(p, r), f.reshape(p, r), d.reshape(p, r)
    xs = np.concatenate([xlo[:, None], pts, xhi[:, None]], axis=1)  # (P, r + 2)
    unstable = c > 0
    hit = unstable.any(axis=1)
    # index in xs of the first unstable point (r + 2, past the end, where none is)
    first = np.where(hit, np.argmax(unstable, axis=1) + 1, r + 2)
    seq_f = np.concatenate([f_ends[:, :1], f, f_ends[:, 1:]], axis=1)
    seq_d = np.concatenate([d_ends[:, :1], d, d_ends[:, 1:]], axis=1)
    h, j = np.flatnonzero(hit), first[hit]
    out = [(sample[h], np.stack([xs[h, j - 1], xs[h, j], c[h, j - 1], seq_f[h, j - 1],
                                 seq_f[h, j], seq_d[h, j - 1], seq_d[h, j]], axis=1))]
    if level < REFINE_LEVELS:
        flags = _dip_flags(np.stack([seq_f, seq_d])).any(axis=0)  # (P, r + 1) sub-cells
        flags &= np.arange(r + 1)[None, :] < (first - 1)[:, None]  # both ends stable
        kk, cc = np.nonzero(flags)
        if kk.size:
            s2, v2, nf = _guard(system, sample[kk], xs[kk, cc], xs[kk, cc + 1],
                                np.stack([seq_f[kk, cc], seq_f[kk, cc + 1]], axis=1),
                                np.stack([seq_d[kk, cc], seq_d[kk, cc + 1]], axis=1),
                                method, level + 1)
            nfev += nf
            out.append((s2, v2))
    return np.concatenate([o[0] for o in out]), np.concatenate([o[1] for o in out]), nfev
