"""Chunk jumps of the locked solution with rigorous bounds over the steps they jump.

The time axis is cut into chunks of :data:`CHUNK` steps. One pass jumps over each chunk in one
step, ``xi_{k0+L} = lambda^L xi_k0 + sum_s lambda^(L-1-s) d_s`` (the drive sums of all chunks
as one matrix product, the free motion after the runway feature without a drive), and keeps
every chunk's start state (the checkpoint from which it can be stepped through), the outputs
at the chunk ends and a rigorous bound of how far each output can move within the chunk: for
``|lambda| <= 1``, ``|xi_m - xi_0| <= |xi_0| min(2, m |lambda - 1|) + sum_s |d_s|``, or the
same about the quasi-static state ``d_0 / (1 - lambda)`` with the drive's variation
``sum_s |d_s - d_0|`` (the tighter of the two; it is what makes the bound small for the fast
wing modes that follow a slowly varying runway), and a bound of the distance from the chord
between the chunk's end states (second differences, tight for the slow modes).

A chunk on the flat (no drive) is computed with the same expressions as a chunk with a zero
drive, so its numbers do not depend on where the batch's forced chunks end: a sample's
checkpoints and bounds are those it has alone.
"""

from __future__ import annotations

import numpy as np

from fuzzywing.analysis.taxiing.locked import LockedSteps

__all__ = ["CHUNK", "ChunkScan", "scan"]

#: Steps per chunk (a chunk's start state is stored for its step-by-step visit).
CHUNK = 64


def _jump(lam: np.ndarray, steps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Operators of ``steps`` steps of ``xi_{k+1} = lam xi_k + d_k`` at once.

    Returns ``lam^L`` (b, nk), the weights ``P[..., s] = lam^(L-1-s)`` (b, nk, L) of the
    drive, the factor ``c`` (b, nk) with ``|lam^m - 1| <= c`` for ``1 <= m <= L`` and the
    growth ``g = max(1, |lam|)^L`` with ``|lam^m| <= g`` (1 for a stable step matrix; the
    factors keep the bounds rigorous when rounding puts ``|lam|`` a hair above 1).
    """
    pw = np.cumprod(np.broadcast_to(lam[:, :, None], lam.shape + (steps,)), axis=2)
    weights = np.empty_like(pw)
    weights[:, :, -1] = 1.0
    weights[:, :, :-1] = pw[:, :, steps - 2::-1] if steps > 1 else weights[:, :, :0]
    growth = np.maximum(1.0, np.abs(lam)) ** steps
    factor = np.minimum(1.0 + growth, steps * np.abs(lam - 1.0) * growth)
    return pw[:, :, -1], weights, factor, growth


def _per_chunk(v: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Drive ``sum_g v[b, j, g] x[b, g, c]`` (b, count, nk) of per-chunk runway quantities.

    ``v`` (b, nk, 2) are drives per unit runway quantity of the main and nose gear, ``x``
    (b or 1, 2, count) the quantities of each chunk (a matrix product per sample).
    """
    return np.transpose(np.matmul(v, x), (0, 2, 1))


def _group(lam: np.ndarray, vin: np.ndarray, xi0: np.ndarray, steps: int, count: int,
           rr: np.ndarray | None) -> tuple[np.ndarray, ...]:
    """``count`` consecutive chunks of ``steps`` steps each, from the state ``xi0`` (b, nk).

    ``lam`` (b, nk) and ``vin`` (b, nk, 2) are the recursions (:class:`LockedSteps`), ``rr``
    (b, 2, count * steps + 1) the runway over the chunks, ``None`` on the flat. Returns the
    states at the chunk starts (b, count, nk), the bounds ``Delta`` (b, count, nk) of
    ``|xi_m - xi_start|`` within each chunk, the bounds ``E`` (b, count, nk) of the distance of
    ``xi_m`` from the straight line between the chunk's end states, the largest runway change
    from a chunk's start (b, count, 2), the runway at the chunk ends (b, count, 2) and the state
    after the last.

    ``E`` follows from the second differences of the recursion: ``delta_m = xi_{m+1} - xi_m =
    (lam - 1) xi_m + d_m``, so ``|delta_m - delta_{m-1}| <= |lam - 1| (|lam - 1| (|xi_0| +
    Delta) + max |d|) + max |d_m - d_{m-1}| = M``, and a sequence whose second differences stay
    within ``M`` is within ``M m (L - m) / 2 <= M L^2 / 8`` of its chord. It is small for the
    slow modes (``|lam - 1|`` of order 1e-3), whose first-order bound ``Delta`` grows with the
    chunk.
    """
    bs, nk = xi0.shape
    lam_l, weights, factor, growth = _jump(lam, steps)
    slope = np.abs(lam - 1.0)[:, None, :]
    starts = np.empty((bs, count, nk), dtype=complex)
    xi = xi0.copy()
    if rr is None:
        # free motion: the expressions below with a zero drive (x + 0 = x exactly)
        for ci in range(count):
            starts[:, ci] = xi
            xi = lam_l * xi
        delta = np.abs(starts) * factor[:, None, :]
        chord = (steps**2 / 8.0) * (slope * (slope * (np.abs(starts) + delta)))
        zero = np.zeros((bs, count, 2))
        return starts, delta, chord, zero, zero, xi
    # a runway shared by the samples (a stride-0 view) is worked on once
    shared = bs > 1 and rr.strides[0] == 0
    rs = rr[:1] if shared else rr
    u = (rs[:, :, :-1] + rs[:, :, 1:]).reshape(rs.shape[0], 2, count, steps)
    # drive of each chunk, sum_s lam^(L-1-s) u_s, as real matrix products over all chunks
    um = np.ascontiguousarray(np.transpose(u, (0, 3, 1, 2)).reshape(-1, steps, 2 * count))
    if shared:
        wr = weights.reshape(bs * nk, steps)
        drive = (np.ascontiguousarray(wr.real) @ um[0]
                 + 1j * (np.ascontiguousarray(wr.imag) @ um[0])).reshape(bs, nk, 2, count)
    else:
        drive = (np.matmul(weights.real, um) + 1j * np.matmul(weights.imag, um)).reshape(
            bs, nk, 2, count)
    # the drives of the two gears, elementwise (one sample's numbers from its own data only)
    jump = np.transpose(vin[:, :, 0, None] * drive[:, :, 0] + vin[:, :, 1, None] * drive[:, :, 1],
                        (0, 2, 1))  # (bs, count, nk)
    for ci in range(count):
        starts[:, ci] = xi
        xi = lam_l * xi + jump[:, ci]
    # |xi_m - xi_0| <= |xi_0| |lam^m - 1| + sum |d_s|; and the same about the quasi-static
    # state xi* = d_0 / (1 - lam) of the chunk's first drive d_0: xi_m - xi_0 =
    # (lam^m - 1)(xi_0 - xi*) + sum lam^(m-1-s) (d_s - d_0), tight for the fast modes that
    # follow a slowly varying input
    vin_abs = np.abs(vin)
    plain = np.abs(starts) * factor[:, None, :] + growth[:, None, :] * _per_chunk(
        vin_abs, np.abs(u).sum(axis=3))
    d0 = _per_chunk(vin, u[:, :, :, 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        offset = np.abs(starts - d0 / (1.0 - lam[:, None, :]))
    quasi = offset * factor[:, None, :] + growth[:, None, :] * _per_chunk(
        vin_abs, np.abs(u - u[:, :, :, :1]).sum(axis=3))
    delta = np.where(np.isfinite(quasi), np.minimum(plain, quasi), plain)
    d_max = _per_chunk(vin_abs, np.abs(u).max(axis=3))
    dd_max = _per_chunk(vin_abs, np.abs(np.diff(u, axis=3)).max(axis=3) if steps > 1
                        else np.zeros(u.shape[:3]))
    chord = (steps**2 / 8.0) * (slope * (slope * (np.abs(starts) + delta) + d_max) + dd_max)
    r4 = rs[:, :, 1:].reshape(rs.shape[0], 2, count, steps)
    first = rs[:, :, :-1].reshape(rs.shape[0], 2, count, steps)[:, :, :, :1]
    rise = np.transpose(np.abs(r4 - first).max(axis=3), (0, 2, 1))
    r_end = np.transpose(r4[:, :, :, -1], (0, 2, 1))
    return (starts, delta, chord, np.broadcast_to(rise, (bs, count, 2)),
            np.broadcast_to(r_end, (bs, count, 2)), xi)


class ChunkScan:
    """Pass 1 over a batch: every chunk in one jump, with bounds of the outputs within it.

    Attributes (``n_out`` outputs as :class:`LockedSteps` lays them out)
    ----------
    ckpt : ndarray complex (b, nch, nk)
        States at the chunk starts (the checkpoints of the step-by-step visits).
    o_first : ndarray (b, n_out)
        Outputs at step 0 (at rest on the runway at step 0).
    o_start, o_end : ndarray (b, nch, n_out)
        Outputs at each chunk's start and end.
    change : ndarray (b, nch, n_out)
        Bound of ``|o_m - o_start|`` within each chunk.
    change_c, o_tip : ndarray (b, nch, n_out)
        A second bound and its end point: the outputs lie within ``change_c`` of the segment
        from ``o_start`` to ``o_tip`` (the eigen-coordinates whose chord bound beats the first
        one follow their chord, the others and the runway stay at their start values, each
        within its bound).

    """

    def __init__(self, ckpt: np.ndarray, o_first: np.ndarray, o_start: np.ndarray,
                 o_end: np.ndarray, change: np.ndarray, change_c: np.ndarray,
                 o_tip: np.ndarray) -> None:
        self.ckpt, self.o_first, self.o_start, self.o_end = ckpt, o_first, o_start, o_end
        self.change, self.change_c, self.o_tip = change, change_c, o_tip


def scan(sb: LockedSteps, road: np.ndarray, forced: int, nch: int) -> ChunkScan:
    """Pass 1 over the ``nch`` chunks of :data:`CHUNK` steps of a batch, from rest.

    The first ``forced`` chunks run over the runway ``road`` (b, 2, forced * CHUNK + 1) [m]
    (a sample whose runway is flat earlier sees zeros there), the others on the flat.
    """
    r0 = road[:, :, 0]
    parts = []
    xi = np.zeros((road.shape[0], sb.nk), dtype=complex)
    groups = ((0, forced, True), (forced * CHUNK, nch - forced, False))
    for k0, count, on_road in groups:
        if count == 0:
            continue
        rr = road[:, :, k0:k0 + CHUNK * count + 1] if on_road else None
        if rr is not None and not np.any(rr):
            rr = None
        *arrays, xi = _group(sb.lam, sb.vin, xi, CHUNK, count, rr)
        parts.append(arrays)
    ckpt, delta, chord, rise, r_end = (np.concatenate(a, axis=1)
                                       for a in zip(*parts, strict=True))
    xi_end = np.concatenate([ckpt[:, 1:], xi[:, None, :]], axis=1)
    w = sb.gout[:, :, 0::2] - 1j * sb.gout[:, :, 1::2]   # outputs = Re(w xi) + dout r
    wt_re = np.ascontiguousarray(np.transpose(w.real, (0, 2, 1)))
    wt_im = np.ascontiguousarray(np.transpose(w.imag, (0, 2, 1)))
    # contiguous operands: numpy's stacked matmul takes BLAS only for those
    dt = np.ascontiguousarray(np.transpose(sb.dout, (0, 2, 1)))
    o_end = (np.matmul(xi_end.real, wt_re) - np.matmul(xi_end.imag, wt_im)
             + np.matmul(r_end, dt))
    o_first = np.matmul(r0[:, None, :], dt)  # at rest (xi = 0) on the runway at step 0
    o_start = np.concatenate([o_first, o_end[:, :-1]], axis=1)
    w_abs_t = np.ascontiguousarray(np.transpose(np.abs(w), (0, 2, 1)))
    dt_abs = np.abs(dt)
    change = np.matmul(delta, w_abs_t) + np.matmul(rise, dt_abs)
    along = chord < delta                                 # these follow their chord
    change_c = np.matmul(np.where(along, chord, delta), w_abs_t) + np.matmul(rise, dt_abs)
    held = np.where(along, 0.0, xi_end - ckpt)            # the others held at the start,
    r_start = np.concatenate([r0[:, None, :], r_end[:, :-1]], axis=1)  # and the runway too
    o_tip = o_end - (np.matmul(held.real, wt_re) - np.matmul(held.imag, wt_im)
                     + np.matmul(r_end - r_start, dt))
    return ChunkScan(ckpt, o_first[:, 0], o_start, o_end, change, change_c, o_tip)
