"""Taxiing over a whole batch at once: the locked linear path with the time loop outside.

:func:`fuzzywing.analysis.taxiing.taxi_response` solves one sample at a time (one diagonalized
recursion per eigen-coordinate and sample, by ``scipy.signal.lfilter``), which is fast for one
design but costs milliseconds per sample in a batch of thousands. This module computes the same
trapezoidal-rule solution of the locked system (oleos locked, tires on the ground) for many
samples together:

* the step matrices of every sample are built and diagonalized as stacked small matrices
  (``numpy.linalg.eig`` on ``(B, 2 n_a, 2 n_a)``); of a complex-conjugate pair one
  eigen-coordinate is kept, as in :func:`~fuzzywing.analysis._dynamics.linear_recursion`;
* the time axis is cut into chunks of :data:`CHUNK` steps. A first pass jumps over each chunk
  in one step: ``xi_{k0+L} = lambda^L xi_k0 + sum_s lambda^(L-1-s) d_s``, the drive sums of
  all chunks as one matrix product, the free motion after the runway feature in closed form.
  It keeps every chunk's start state, the outputs (modal coordinates, tire and oleo forces, a
  fixed linear map of the eigen-coordinates and the runway) at the chunk ends, and a rigorous
  bound of how far each output can move within the chunk: for ``|lambda| <= 1``,
  ``|xi_m - xi_0| <= |xi_0| min(2, m |lambda - 1|) + sum_s |d_s|``, or the same about the
  quasi-static state ``d_0 / (1 - lambda)`` with the drive's variation ``sum_s |d_s - d_0|``
  (the tighter of the two; it is what makes the bound small for the fast wing modes that
  follow a slowly varying runway);
* a chunk is visited step by step only if the bounds leave its outcome open: its stress bound
  (the start stress, by the tight bound about the best chunk end, plus the rise bound)
  exceeds the lower bound given by the exact stress at the chunk ends, its tire-force bound
  exceeds the largest tire force found, or the bounds do not prove the friction limits and
  the contact. For Example 1 about one chunk in six is visited;
* in a visited chunk the recursions run over time in a Python loop whose body works on the
  batch (arrays ``(b, n_kept)``), and the outputs come from a batched matrix product;
* the admissibility of the locked solution (friction limits, no pulling tire) is checked at
  every chunk end and in every visited chunk (elsewhere the bounds prove it); a sample for
  which it fails, or whose step matrix is not safely diagonalizable, is handed back to the
  per-sample path (the reference, which integrates it step by step);
* the maximum stress is found exactly with few evaluations of the structural model: in the
  visited chunks only the steps whose tight bound (about the direction ``d`` of the best chunk
  end, ``s(q) <= |a| s(d) + sum_i |q_i - a d_i| s(phi_i)``, the bound argument of
  :func:`~fuzzywing.analysis._dynamics.max_stress`) exceeds the lower bound are evaluated.

The result equals the per-sample path to rounding (tested to 1e-10 relative).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from fuzzywing.analysis._dynamics import stress_history
from fuzzywing.exceptions import DomainError

__all__ = ["batched_locked_taxi"]

#: Samples per sub-batch (larger ones stream their per-chunk arrays through memory, smaller
#: ones pay the per-step overhead of the time loop more often).
SUB_BATCH = 256
#: Steps per chunk (a chunk's start state is stored for its step-by-step visit).
CHUNK = 64
#: Chunk ends of largest seminorm bound per sample at which the exact stress gives the lower
#: bound.
TOP_CHUNKS = 16
#: Relative slack of the friction and contact checks (as the per-sample path).
CHECK_TOL = 1e-9
#: Largest condition number of the eigenvector matrix for the diagonalized recursion.
MAX_COND = 1e8


def _runway_chunk(profile: Callable[[np.ndarray], np.ndarray], v: np.ndarray, dist: np.ndarray,
                  t: np.ndarray) -> np.ndarray:
    """Runway elevation under the main and nose gear (b, 2, L) [m] at times ``t`` (L,).

    When every sample has the same speed and gear distance (the usual case: they are rarely
    uncertain) the profile is evaluated once and broadcast (a read-only view, stride 0).
    """
    if v.size > 1 and np.all(v == v[0]) and np.all(dist == dist[0]):
        one = _runway_chunk(profile, v[:1], dist[:1], t)
        return np.broadcast_to(one, (v.size,) + one.shape[1:])
    x_nose = v[:, None] * t[None, :]
    rr = np.stack([np.asarray(profile(x_nose - dist[:, None]), dtype=float),
                   np.asarray(profile(x_nose), dtype=float)], axis=1)
    if rr.shape != (x_nose.shape[0], 2, t.size) or not np.all(np.isfinite(rr)):
        raise DomainError("the runway profile must return finite elevations of the shape of x",
                          quantity="runway profile")
    return rr


class _SubBatch:
    """Step matrices, eigen-decomposition and output maps of the locked system of some samples."""

    def __init__(self, ma: np.ndarray, ca: np.ndarray, ka: np.ndarray, mg_: np.ndarray,
                 kt: np.ndarray, c: np.ndarray, iq: int, h: float) -> None:
        b, na = ma.shape[0], ma.shape[1]
        m_l = ma + np.einsum("bi,bin,bim->bnm", mg_, c, c)
        k_l = ka + np.einsum("bi,bin,bim->bnm", kt, c, c)
        inp = np.transpose(c * kt[:, :, None], (0, 2, 1))  # (b, na, 2)
        minv = np.linalg.inv(m_l)
        ns = 2 * na
        a = np.zeros((b, ns, ns))
        a[:, :na, na:] = np.eye(na)
        a[:, na:, :na] = -minv @ k_l
        a[:, na:, na:] = -minv @ ca
        bu = np.zeros((b, ns, 2))
        bu[:, na:] = minv @ inp
        e = np.linalg.inv(np.eye(ns) - 0.5 * h * a)
        ad = e @ (np.eye(ns) + 0.5 * h * a)
        bh = e @ (0.5 * h * bu)
        lam, vec = np.linalg.eig(ad)
        with np.errstate(all="ignore"):
            cond = np.linalg.cond(vec)
        self.good = np.isfinite(cond) & (cond <= MAX_COND)
        vec = np.where(self.good[:, None, None], vec, np.eye(ns))
        lam = np.where(self.good[:, None], lam, 0.0)
        vin = np.linalg.solve(vec, bh.astype(complex))  # (b, ns, 2)
        keep = lam.imag >= 0.0
        nk = int(keep.sum(axis=1).max())
        order = np.argsort(~keep, axis=1, kind="stable")[:, :nk]
        kmask = np.take_along_axis(keep, order, axis=1)
        lamk = np.where(kmask, np.take_along_axis(lam, order, axis=1), 0.0)
        vink = np.take_along_axis(vin, order[:, :, None], axis=1) * kmask[:, :, None]
        weight = np.where(lamk.imag > 0.0, 2.0, 1.0) * kmask
        vw = np.take_along_axis(vec, order[:, None, :], axis=2) * weight[:, None, :]
        # real states s = G y, y = (Re xi_1, Im xi_1, Re xi_2, ...) as laid out in memory
        g = np.empty((b, ns, 2 * nk))
        g[:, :, 0::2] = vw.real
        g[:, :, 1::2] = -vw.imag
        gx, gv = g[:, :na], g[:, na:]
        n = na - iq
        g_ft = -kt[:, :, None] * (c @ gx)                         # tire force increments
        d_ft = np.zeros((b, 2, 2))
        d_ft[:, 0, 0], d_ft[:, 1, 1] = kt[:, 0], kt[:, 1]
        g_acc = -(minv @ ca) @ gv - (minv @ k_l) @ gx            # accelerations
        d_acc = minv @ inp
        g_fo = mg_[:, :, None] * (c @ g_acc) - g_ft               # oleo force increments
        d_fo = mg_[:, :, None] * (c @ d_acc) - d_ft
        self.nk = nk
        self.lam = lamk
        self.vin = vink
        self.gout = np.concatenate([gx[:, iq:], g_ft, g_fo], axis=1)          # (b, n+4, 2nk)
        self.dout = np.concatenate([np.zeros((b, n, 2)), d_ft, d_fo], axis=1)  # (b, n+4, 2)

    def run_chunk(self, xi: np.ndarray, rr: np.ndarray, rows: np.ndarray | slice = slice(None)
                  ) -> np.ndarray:
        """Advance ``xi`` (b', nk) over the steps of ``rr`` (b', 2, L+1); return the states.

        ``xi`` is updated in place; the result is a view (b', 2 nk, L) of the real and
        imaginary parts of the eigen-coordinates after each step (stored time-major, so that
        each step of the loop touches contiguous memory). Elementwise work is laid out with a
        long innermost axis (numpy's loops are slow over an innermost axis of a few entries).
        """
        u = rr[:, :, :-1] + rr[:, :, 1:]
        lam = self.lam[rows]
        steps = u.shape[2]
        if not np.any(u):  # on the flat: free motion (most of a run after the feature)
            out = np.empty((steps,) + xi.shape, dtype=complex)
            for step in range(steps):
                np.multiply(lam, xi, out=xi)
                out[step] = xi
            return np.transpose(out.view(float), (1, 2, 0))
        vin = self.vin[rows]
        v0 = np.ascontiguousarray(vin[:, :, 0])
        v1 = np.ascontiguousarray(vin[:, :, 1])
        # the drive is formed inside the loop: per step the arrays (b', nk) stay in cache,
        # where a (L, b', nk) drive array would stream through memory
        u0 = np.ascontiguousarray(u[:, 0, :].T, dtype=complex)[:, :, None]  # (L, b', 1)
        u1 = np.ascontiguousarray(u[:, 1, :].T, dtype=complex)[:, :, None]
        out = np.empty((steps,) + xi.shape, dtype=complex)
        tmp = np.empty_like(xi)
        for step in range(steps):
            np.multiply(lam, xi, out=xi)
            np.multiply(v0, u0[step], out=tmp)
            xi += tmp
            np.multiply(v1, u1[step], out=tmp)
            xi += tmp
            out[step] = xi
        return np.transpose(out.view(float), (1, 2, 0))

    def outputs(self, y: np.ndarray, rr: np.ndarray, rows: np.ndarray | slice = slice(None)
                ) -> np.ndarray:
        """Modal coordinates, tire and oleo force increments (b', n+4, L) of states ``y``."""
        out = np.matmul(self.gout[rows], y)
        if np.any(rr[:, :, 1:]):
            out += np.matmul(self.dout[rows], rr[:, :, 1:])
        return out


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


def _flat_from(profile: Callable[[np.ndarray], np.ndarray], v: np.ndarray, dist: np.ndarray
               ) -> float:
    """Time [s] after which both gears are on the flat for every sample (inf if unknown).

    A profile with a ``length`` is flat (zero) beyond it (:mod:`fuzzywing.analysis.runway`);
    that is checked at two points before it is relied on.
    """
    length = getattr(profile, "length", None)
    if length is None or not np.isfinite(length):
        return np.inf
    beyond = np.asarray(profile(np.array([length * (1 + 1e-9) + 1e-9, 2.0 * length + 1.0])))
    if beyond.shape != (2,) or np.any(beyond != 0.0):
        return np.inf
    return float(np.max((dist + length) / v))


def _group(sb: _SubBatch, xi0: np.ndarray, steps: int, count: int, rr: np.ndarray | None
           ) -> tuple[np.ndarray, ...]:
    """``count`` consecutive chunks of ``steps`` steps each, from the state ``xi0`` (b, nk).

    ``rr`` (b, 2, count * steps + 1) is the runway over them, ``None`` on the flat. Returns the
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
    lam_l, weights, factor, growth = _jump(sb.lam, steps)
    starts = np.empty((bs, count, nk), dtype=complex)
    if rr is None:
        # free motion: xi_start(c) = lam^(L c) xi0, all chunks at once
        powers = np.cumprod(np.broadcast_to(lam_l[:, None, :], (bs, count, nk)), axis=1)
        starts[:, 0] = xi0
        starts[:, 1:] = powers[:, :-1] * xi0[:, None, :]
        delta = np.abs(starts) * factor[:, None, :]
        slope = np.abs(sb.lam - 1.0)[:, None, :]
        chord = (steps**2 / 8.0) * slope**2 * (np.abs(starts) + delta)
        zero = np.zeros((bs, count, 2))
        return starts, delta, chord, zero, zero, powers[:, -1] * xi0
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
    jump = np.einsum("bjg,bjgc->bcj", sb.vin, drive)  # (bs, count, nk)
    xi = xi0.copy()
    for ci in range(count):
        starts[:, ci] = xi
        xi = lam_l * xi + jump[:, ci]
    # |xi_m - xi_0| <= |xi_0| |lam^m - 1| + sum |d_s|; and the same about the quasi-static
    # state xi* = d_0 / (1 - lam) of the chunk's first drive d_0: xi_m - xi_0 =
    # (lam^m - 1)(xi_0 - xi*) + sum lam^(m-1-s) (d_s - d_0), tight for the fast modes that
    # follow a slowly varying input
    plain = np.abs(starts) * factor[:, None, :] + growth[:, None, :] * np.einsum(
        "bjg,bgc->bcj", np.abs(sb.vin), np.broadcast_to(np.abs(u).sum(axis=3), (bs, 2, count)))
    d0 = np.einsum("bjg,bgc->bcj", sb.vin, np.broadcast_to(u[:, :, :, 0], (bs, 2, count)))
    with np.errstate(divide="ignore", invalid="ignore"):
        offset = np.abs(starts - d0 / (1.0 - sb.lam[:, None, :]))
    var = np.broadcast_to(np.abs(u - u[:, :, :, :1]).sum(axis=3), (bs, 2, count))
    quasi = offset * factor[:, None, :] + growth[:, None, :] * np.einsum(
        "bjg,bgc->bcj", np.abs(sb.vin), var)
    delta = np.where(np.isfinite(quasi), np.minimum(plain, quasi), plain)
    vin_abs = np.abs(sb.vin)
    d_max = np.einsum("bjg,bgc->bcj", vin_abs,
                      np.broadcast_to(np.abs(u).max(axis=3), (bs, 2, count)))
    dd_max = np.einsum("bjg,bgc->bcj", vin_abs, np.broadcast_to(
        np.abs(np.diff(u, axis=3)).max(axis=3) if steps > 1 else np.zeros(u.shape[:3]),
        (bs, 2, count)))
    slope = np.abs(sb.lam - 1.0)[:, None, :]
    chord = (steps**2 / 8.0) * (slope * (slope * (np.abs(starts) + delta) + d_max) + dd_max)
    r4 = rs[:, :, 1:].reshape(rs.shape[0], 2, count, steps)
    first = rs[:, :, :-1].reshape(rs.shape[0], 2, count, steps)[:, :, :, :1]
    rise = np.transpose(np.abs(r4 - first).max(axis=3), (0, 2, 1))
    r_end = np.transpose(r4[:, :, :, -1], (0, 2, 1))
    return (starts, delta, chord, np.broadcast_to(rise, (bs, count, 2)),
            np.broadcast_to(r_end, (bs, count, 2)), xi)


def _scan(sb: _SubBatch, rr_at: Callable[[int, int], np.ndarray], t: np.ndarray,
          starts: list[int], flat_from: float, r0: np.ndarray
          ) -> tuple[np.ndarray, ...]:
    """Pass 1 over a sub-batch: every chunk in one jump, with bounds over its steps.

    ``rr_at(k0, k1)`` is the runway (b, 2, k1 - k0 + 1) over steps ``k0..k1`` and ``r0``
    (b, 2) that at step 0. Returns, per chunk, the outputs at its start and at its end
    (b, nch, n+4), their bounds of change within it (b, nch, n+4), the states at the chunk
    starts (b, nch, nk) (the checkpoints of the step-by-step visits), the outputs at step 0,
    and a second bound (b, nch, n+4) with its end point (b, nch, n+4): the outputs lie within
    that bound of the segment from their start values to the end point (the eigen-coordinates
    whose chord bound ``E`` beats ``Delta`` follow their chord, the others and the runway stay
    at their start values, each within its bound).
    """
    k1 = t.size
    nch = len(starts)
    full = [k0 for k0 in starts if k0 + CHUNK <= k1 - 1]
    n_forced = sum(1 for k0 in full if t[k0] <= flat_from)
    groups = [(CHUNK, n_forced, True), (CHUNK, len(full) - n_forced, False)]
    if len(full) < nch:  # the last chunk is shorter
        groups.append((k1 - 1 - starts[-1], 1, t[starts[-1]] <= flat_from))
    parts = []
    xi = np.zeros((r0.shape[0], sb.nk), dtype=complex)
    k0 = 0
    for steps, count, forced in groups:
        if count == 0:
            continue
        rr = rr_at(k0, k0 + steps * count) if forced else None
        if rr is not None and not np.any(rr):
            rr = None
        *arrays, xi = _group(sb, xi, steps, count, rr)
        parts.append(arrays)
        k0 += steps * count
    ckpt, delta, chord, rise, r_end = (np.concatenate(a, axis=1)
                                       for a in zip(*parts, strict=True))
    xi_end = np.concatenate([ckpt[:, 1:], xi[:, None, :]], axis=1)
    w = sb.gout[:, :, 0::2] - 1j * sb.gout[:, :, 1::2]   # outputs = Re(w xi) + dout r
    wt_re = np.ascontiguousarray(np.transpose(w.real, (0, 2, 1)))
    wt_im = np.ascontiguousarray(np.transpose(w.imag, (0, 2, 1)))
    dt = np.transpose(sb.dout, (0, 2, 1))
    o_end = (np.matmul(xi_end.real, wt_re) - np.matmul(xi_end.imag, wt_im)
             + np.matmul(r_end, dt))
    o_first = np.matmul(r0[:, None, :], dt)  # at rest (xi = 0) on the runway at step 0
    o_start = np.concatenate([o_first, o_end[:, :-1]], axis=1)
    w_abs_t = np.transpose(np.abs(w), (0, 2, 1))
    change = np.matmul(delta, w_abs_t) + np.matmul(rise, np.abs(dt))
    along = chord < delta                                 # these follow their chord
    change_c = np.matmul(np.where(along, chord, delta), w_abs_t) + np.matmul(rise, np.abs(dt))
    held = np.where(along, 0.0, xi_end - ckpt)            # the others held at the start,
    r_start = np.concatenate([r0[:, None, :], r_end[:, :-1]], axis=1)  # and the runway too
    o_tip = o_end - (np.matmul(held.real, wt_re) - np.matmul(held.imag, wt_im)
                     + np.matmul(r_end - r_start, dt))
    return o_start, o_end, change, ckpt, o_first[:, 0], change_c, o_tip


def batched_locked_taxi(*, ma: np.ndarray, ca: np.ndarray, ka: np.ndarray, mg_: np.ndarray,
                        kt: np.ndarray, fr: np.ndarray, t0: np.ndarray, c: np.ndarray, iq: int,
                        h: float, t: np.ndarray, v: np.ndarray, dist: np.ndarray,
                        profile: Callable[[np.ndarray], np.ndarray],
                        stress: Callable[[np.ndarray], np.ndarray] | np.ndarray,
                        simulate: Callable[..., tuple], method: str
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, bool]:
    """Maximum stress and tire forces of a taxi run for a whole batch (locked linear path).

    Parameters
    ----------
    ma, ca, ka : ndarray (B, n_a, n_a)
        Airframe mass, damping and stiffness matrices (heave, pitch, modes).
    mg_, kt, fr, t0 : ndarray (B, 2)
        Unsprung masses [kg], tire stiffnesses [N/m], oleo friction limits [N] and static tire
        forces [N] of the main and nose gear.
    c : ndarray (B, 2, n_a)
        Attachment vectors of the gears.
    iq : int
        Index of the first modal DOF.
    h : float
        Time step [s].
    t : ndarray (k,)
        Times [s].
    v, dist : ndarray (B,)
        Taxi speed [m/s] and gear distance [m].
    profile : callable
        Runway elevation [m] of the ground position [m].
    stress : StressRecovery
        Stress recovery of the modal coordinates (the structural model's, whole batch).
    simulate : callable
        The per-sample path ``simulate(sidx, runway (2, k)) -> (states, tire, oleo, locked,
        stepped, converged)`` for the samples the locked solution does not fit.
    method : {"auto", "linear"}
        As :func:`~fuzzywing.analysis.taxiing.taxi_response`: with ``"linear"`` an inadmissible
        locked solution is kept (and reported as not locked).

    Returns
    -------
    max_stress : ndarray (B,)
        Maximum stress over the run [Pa].
    max_tire_force : ndarray (B, 2)
        Largest total tire force of the main and nose gear [N].
    locked, stepped : ndarray of bool (B,)
        The locked solution was admissible; the sample was integrated step by step.
    converged : bool
        Every step solve of the per-sample path converged.

    """
    b, na = ma.shape[0], ma.shape[1]
    n = na - iq
    k1 = t.size
    per_mode = stress_history(stress, np.broadcast_to(np.eye(n), (b, n, n)).copy())  # (B, n)
    stepped = np.zeros(b, dtype=bool)
    starts = list(range(0, k1 - 1, CHUNK))
    nch = len(starts)
    flat_from = _flat_from(profile, v, dist)
    fo_rows, ft_rows = slice(n + 2, n + 4), slice(n, n + 2)

    # -- pass 1: every chunk in one jump, with bounds over its steps -------------------------
    q_end = np.zeros((b, nch, n))        # modal coordinates at the last step of each chunk
    s_rise = np.zeros((b, nch))          # bound of the stress rise within a chunk [Pa]
    s_chord = np.zeros((b, nch))         # the same about the chord (see _scan) [Pa]
    q_chord = np.zeros((b, nch, n))      # end point of the chord
    tire_ub = np.zeros((b, nch, 2))      # bound of the tire forces within a chunk [N]
    proven = np.zeros((b, nch), dtype=bool)  # friction and contact hold within the chunk
    tmax = np.zeros((b, 2))              # largest tire force at the steps computed exactly
    ok = np.ones(b, dtype=bool)          # the exact steps admit the locked solution
    good = np.ones(b, dtype=bool)
    subs: list[tuple[np.ndarray, _SubBatch, np.ndarray, Callable[[int, int], np.ndarray]]] = []
    for lo in range(0, b, SUB_BATCH):
        idx = np.arange(lo, min(lo + SUB_BATCH, b))
        sb = _SubBatch(ma[idx], ca[idx], ka[idx], mg_[idx], kt[idx], c[idx], iq, h)
        good[idx] = sb.good
        lim = fr[idx] * (1.0 + CHECK_TOL) + CHECK_TOL
        floor = -CHECK_TOL * t0[idx]

        # the runway up to the flat, once per sub-batch (every visit slices it)
        k_flat = int(np.searchsorted(t, flat_from, side="right")) if np.isfinite(flat_from) \
            else k1
        road = _runway_chunk(profile, v[idx], dist[idx], t[:min(k_flat + 1, k1)])

        def rr_at(ka: int, kb: int, road: np.ndarray = road) -> np.ndarray:
            """Runway (bs, 2, kb - ka + 1) over the steps ``ka..kb``."""
            if kb < road.shape[2]:
                return road[:, :, ka:kb + 1]
            shared = road.shape[0] > 1 and road.strides[0] == 0
            src = road[:1] if shared else road
            out = np.zeros((src.shape[0], 2, kb - ka + 1))
            if ka < road.shape[2]:
                out[:, :, :road.shape[2] - ka] = src[:, :, ka:]
            return np.broadcast_to(out, road.shape[:2] + out.shape[2:]) if shared else out

        o_start, o_end, change, ckpt, o_first, change_c, o_tip = _scan(
            sb, rr_at, t, starts, flat_from, rr_at(0, 0)[:, :, 0])
        tire_start = t0[idx][:, None, :] + o_start[:, :, ft_rows]
        tire_end = t0[idx][:, None, :] + o_end[:, :, ft_rows]
        tire_first = t0[idx] + o_first[:, ft_rows]
        q_end[idx] = o_end[:, :, :n]
        s_rise[idx] = np.matmul(change[:, :, :n], per_mode[idx][:, :, None])[:, :, 0]
        s_chord[idx] = np.matmul(change_c[:, :, :n], per_mode[idx][:, :, None])[:, :, 0]
        q_chord[idx] = o_tip[:, :, :n]
        # the tire forces are linear along the chord: the larger end bounds them there
        tire_ub[idx] = np.minimum(tire_start + change[:, :, ft_rows], np.maximum(
            tire_start, t0[idx][:, None, :] + o_tip[:, :, ft_rows]) + change_c[:, :, ft_rows])
        proven[idx] = (np.all(np.abs(o_start[:, :, fo_rows]) + change[:, :, fo_rows]
                              <= lim[:, None, :], axis=2)
                       & np.all(tire_start - change[:, :, ft_rows] >= floor[:, None, :],
                                axis=2))
        tmax[idx] = np.maximum(tire_first, tire_end.max(axis=1))
        ok[idx] = (np.all(np.abs(o_first[:, fo_rows]) <= lim, axis=1)
                   & np.all(tire_first >= floor, axis=1)
                   & np.all(np.abs(o_end[:, :, fo_rows]) <= lim[:, None, :], axis=(1, 2))
                   & np.all(tire_end >= floor[:, None, :], axis=(1, 2)))
        subs.append((idx, sb, ckpt, rr_at))

    # the exact stress at the chunk ends of largest seminorm bound is a lower bound of the
    # peak; a chunk whose start stress (by the tight bound about the best of them) plus its
    # rise bound stays below it, and whose tire forces and admissibility the bounds settle,
    # needs no step of its own
    rows_b = np.arange(b)
    sem_end = np.einsum("bn,bcn->bc", per_mode, np.abs(q_end))
    top_end = np.argsort(-sem_end, axis=1)[:, :min(TOP_CHUNKS, nch)]
    q_try = np.take_along_axis(q_end, top_end[:, :, None], axis=1)       # (B, m, n)
    s_try = stress_history(stress, np.ascontiguousarray(np.transpose(q_try, (0, 2, 1))))
    lower = s_try.max(axis=1)
    d_end = q_try[rows_b, np.argmax(s_try, axis=1)]                        # s(d_end) = lower
    dd_end = np.maximum(np.einsum("bn,bn->b", d_end, d_end), np.finfo(float).tiny)

    def tight(q: np.ndarray) -> np.ndarray:
        """Tight stress bound (B, nch) of states ``q`` (B, nch, n) about ``d_end``."""
        a = np.matmul(q, d_end[:, :, None])[:, :, 0] / dd_end[:, None]
        pm = per_mode[:, :, None]
        return np.minimum(np.matmul(np.abs(q), pm)[:, :, 0], np.abs(a) * lower[:, None]
                          + np.matmul(np.abs(q - a[:, :, None] * d_end[:, None, :]), pm)[:, :, 0])

    # a chunk starts where the one before ends; the first at rest (q = 0)
    s_start = tight(np.concatenate([np.zeros((b, 1, n)), q_end[:, :-1]], axis=1))
    # the stress is a seminorm, hence convex: on the chord it stays below its larger end
    ub = np.minimum(s_start + s_rise, np.maximum(s_start, tight(q_chord)) + s_chord)
    need = (ub > lower[:, None] * (1.0 + 1e-12)) | ~proven
    need |= np.any(tire_ub > tmax[:, None, :], axis=2)
    need &= good[:, None]

    # -- pass 2: the needed chunks step by step: exact tire forces and checks, and the steps
    # whose tight stress bound (about the best chunk end d_end) exceeds the lower bound -------
    thresh = lower * (1.0 + 1e-12)
    cand: list[list[tuple[np.ndarray, np.ndarray]]] = [[] for _ in range(b)]  # (q, bound)
    count = np.zeros(b, dtype=int)
    for idx, sb, ckpt, runway_at in subs:
        lim = fr[idx] * (1.0 + CHECK_TOL) + CHECK_TOL
        for ci in np.flatnonzero(need[idx].any(axis=0)).tolist():
            k0 = starts[ci]
            rows = np.flatnonzero(need[idx, ci])
            ke = min(k0 + CHUNK, k1 - 1)
            sidx = idx[rows]
            xi = ckpt[rows, ci].copy()
            rr = runway_at(k0, ke)[rows]
            y = sb.run_chunk(xi, rr, rows)
            out = sb.outputs(y, rr, rows)
            q = out[:, :n]
            tire = t0[sidx][:, :, None] + out[:, ft_rows]
            tmax[sidx] = np.maximum(tmax[sidx], tire.max(axis=2))
            ok[sidx] &= (np.all(np.abs(out[:, fo_rows]) <= lim[rows][:, :, None], axis=(1, 2))
                         & np.all(tire >= -CHECK_TOL * t0[sidx][:, :, None], axis=(1, 2)))
            pm = per_mode[sidx][:, None, :]
            a_s = np.matmul(d_end[sidx][:, None, :], q)[:, 0] / dd_end[sidx][:, None]
            bound_q = np.minimum(
                np.matmul(pm, np.abs(q))[:, 0],
                np.abs(a_s) * lower[sidx][:, None]
                + np.matmul(pm, np.abs(q - a_s[:, None, :] * d_end[sidx][:, :, None]))[:, 0])
            keep = bound_q > thresh[sidx][:, None]
            for j in np.flatnonzero(keep.any(axis=1)).tolist():
                sel = keep[j]
                cand[int(sidx[j])].append((q[j][:, sel].T, bound_q[j, sel]))
                count[sidx[j]] += int(sel.sum())
    peak_tire = tmax.copy()
    fallback = ~good | (~ok if method != "linear" else np.zeros(b, dtype=bool))
    locked = ok & good
    peak = lower.copy()

    # -- the samples the locked solution does not fit: the per-sample path, whose history
    # gives its own lower bound and candidates ------------------------------------------------
    converged = True
    hist: dict[int, np.ndarray] = {}
    for si in np.flatnonzero(fallback).tolist():
        r_s = _runway_chunk(profile, v[si:si + 1], dist[si:si + 1], t)[0]
        x_s, tire_s, _, locked[si], stepped[si], conv = simulate(int(si), r_s)
        converged = converged and conv
        peak_tire[si] = tire_s.max(axis=1)
        hist[si] = np.asarray(x_s[iq:])
        cand[si], count[si] = [], 0
    if hist:
        probe = np.zeros((b, n, 1))
        for si, q_s in hist.items():
            probe[si, :, 0] = q_s[:, np.argmax(per_mode[si] @ np.abs(q_s))]
        s_probe = stress_history(stress, probe)[:, 0]
        for si, q_s in hist.items():
            d_s, best_s = probe[si, :, 0], s_probe[si]
            peak[si] = best_s
            a_s = (d_s @ q_s) / max(float(d_s @ d_s), np.finfo(float).tiny)
            bound_q = np.minimum(per_mode[si] @ np.abs(q_s), np.abs(a_s) * best_s
                                 + per_mode[si] @ np.abs(q_s - a_s[None, :] * d_s[:, None]))
            keep = bound_q > best_s * (1.0 + 1e-12)
            if np.any(keep):
                cand[si] = [(q_s[:, keep].T, bound_q[keep])]
                count[si] = int(keep.sum())

    # -- exact stress at the candidates, largest bound first, until the bound of the next is
    # below the best value found (blocks of columns over the batch, doubling) -----------------
    qs, bs_ = [], []
    for cs in cand:
        if cs:
            qv = np.concatenate([c[0] for c in cs], axis=0)
            bv = np.concatenate([c[1] for c in cs])
            order = np.argsort(-bv)
            qs.append(qv[order])
            bs_.append(bv[order])
        else:
            qs.append(np.zeros((0, n)))
            bs_.append(np.zeros(0))
    pos, width = 0, 16
    while True:
        live = [s_ for s_ in np.flatnonzero(count > pos).tolist()
                if bs_[s_][pos] > peak[s_] * (1.0 + 1e-12)]
        if not live:
            break
        qc = np.zeros((b, n, width))
        for s_ in live:
            blk = qs[s_][pos:pos + width]
            qc[s_, :, :blk.shape[0]] = blk.T
        peak = np.maximum(peak, stress_history(stress, qc).max(axis=1))
        pos += width
        width *= 2
    return peak, peak_tire, locked, stepped, converged
