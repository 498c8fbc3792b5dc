"""Taxiing over a whole batch at once: the locked linear path with the time loop outside.

:func:`fuzzywing.analysis.taxiing.taxi_response` solves one sample at a time (one diagonalized
recursion per eigen-coordinate and sample, by ``scipy.signal.lfilter``), which is fast for one
design but costs milliseconds per sample in a batch of thousands. This module computes the same
trapezoidal-rule solution of the locked system (oleos locked, tires on the ground) for many
samples together:

* the step matrices of every sample are built and diagonalized as stacked small matrices
  (``numpy.linalg.eig`` on ``(B, 2 n_a, 2 n_a)``); of a complex-conjugate pair one
  eigen-coordinate is kept, as in :func:`~fuzzywing.analysis._dynamics.linear_recursion`;
* the first-order recursions ``xi_{k+1} = lambda xi_k + d_k`` run over time in a Python loop
  whose body works on the whole batch (arrays ``(B, n_kept)``), in chunks of steps;
* every output of the step (modal coordinates, tire and oleo forces) is a fixed linear map of
  the eigen-coordinates and the runway input, applied per chunk by a batched matrix product;
* the admissibility of the locked solution (friction limits, no pulling tire) is checked on
  the way; a sample for which it fails, or whose step matrix is not safely diagonalizable, is
  handed back to the per-sample path (the reference, which integrates it step by step);
* the maximum stress is found exactly with few evaluations of the structural model: the
  seminorm bound ``sum_i |q_i| s(phi_i)`` of every step is kept (rounded up to float32), a lower
  bound comes from the exact stress at the steps of largest bound, and only the chunks holding
  steps whose bound exceeds it are computed again (from a stored start state), where the
  tighter bound about the direction of the lower bound picks the steps to evaluate (the bound
  argument of :func:`~fuzzywing.analysis._dynamics.max_stress`).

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
SUB_BATCH = 512
#: Steps per chunk of the time loop (a chunk's start state is stored for the second visit).
CHUNK = 64
#: Chunks of largest bound per sample at which the exact stress gives the lower bound.
TOP_CHUNKS = 16
#: Relative slack of the friction and contact checks (as the per-sample path).
CHECK_TOL = 1e-9
#: Largest condition number of the eigenvector matrix for the diagonalized recursion.
MAX_COND = 1e8


def _runway_chunk(profile: Callable[[np.ndarray], np.ndarray], v: np.ndarray, dist: np.ndarray,
                  t: np.ndarray) -> np.ndarray:
    """Runway elevation under the main and nose gear (b, 2, L) [m] at times ``t`` (L,)."""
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
        self.n, self.nk = n, nk
        self.lam = lamk
        self.vin = vink
        self.gq = np.ascontiguousarray(gx[:, iq:])                            # (b, n, 2nk)
        self.gout = np.concatenate([gx[:, iq:], g_ft, g_fo], axis=1)          # (b, n+4, 2nk)
        self.dout = np.concatenate([np.zeros((b, n, 2)), d_ft, d_fo], axis=1)  # (b, n+4, 2)
        self.d_fo = d_fo
        self.d_ft = d_ft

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
    peak_tire = np.zeros((b, 2))
    locked = np.ones(b, dtype=bool)
    stepped = np.zeros(b, dtype=bool)
    fallback = np.zeros(b, dtype=bool)
    starts = list(range(0, k1 - 1, CHUNK))
    nch = len(starts)
    bound = np.zeros((b, k1), dtype=np.float32)   # rounded up: still an upper bound
    chunk_top = np.zeros((b, nch))
    chunk_q = np.zeros((b, nch, n))
    subs: list[tuple[np.ndarray, _SubBatch, np.ndarray]] = []
    for lo in range(0, b, SUB_BATCH):
        idx = np.arange(lo, min(lo + SUB_BATCH, b))
        sb = _SubBatch(ma[idx], ca[idx], ka[idx], mg_[idx], kt[idx], c[idx], iq, h)
        bs = idx.size
        rows = np.arange(bs)
        r0 = _runway_chunk(profile, v[idx], dist[idx], t[:1])[:, :, 0]
        tire0 = t0[idx] + kt[idx] * r0                # the state starts at rest: x = 0
        fo0 = np.einsum("bij,bj->bi", sb.d_fo, r0)
        tmax = tire0.copy()
        lim = fr[idx] * (1.0 + CHECK_TOL) + CHECK_TOL
        ok = np.all(np.abs(fo0) <= lim, axis=1) & np.all(tire0 >= -CHECK_TOL * t0[idx], axis=1)
        xi = np.zeros((bs, sb.nk), dtype=complex)
        ckpt = np.zeros((bs, nch, sb.nk), dtype=complex)
        for ci, k0 in enumerate(starts):
            ke = min(k0 + CHUNK, k1 - 1)
            ckpt[:, ci] = xi
            rr = _runway_chunk(profile, v[idx], dist[idx], t[k0:ke + 1])
            y = sb.run_chunk(xi, rr)
            out = sb.outputs(y, rr)
            q = out[:, :n]
            tire = t0[idx][:, :, None] + out[:, n:n + 2]
            tmax = np.maximum(tmax, tire.max(axis=2))
            ok &= np.all(np.abs(out[:, n + 2:]) <= lim[:, :, None], axis=(1, 2))
            ok &= np.all(tire >= -CHECK_TOL * t0[idx][:, :, None], axis=(1, 2))
            bnd = np.matmul(per_mode[idx][:, None, :], np.abs(q))[:, 0]  # (b, L)
            b32 = bnd.astype(np.float32)
            bound[idx, k0 + 1:ke + 1] = np.nextafter(b32, np.float32(np.inf))
            top = np.argmax(bnd, axis=1)
            chunk_top[idx, ci] = bnd[rows, top]
            chunk_q[idx, ci] = q[rows, :, top]
        peak_tire[idx] = tmax
        bad = ~sb.good | (~ok if method != "linear" else np.zeros(bs, dtype=bool))
        locked[idx] = ok & sb.good
        fallback[idx] = bad
        subs.append((idx, sb, ckpt))

    # -- the samples the locked solution does not fit: per-sample path, full histories --------
    hist: dict[int, np.ndarray] = {}
    converged = True
    for sidx in np.flatnonzero(fallback).tolist():
        r_s = _runway_chunk(profile, v[sidx:sidx + 1], dist[sidx:sidx + 1], t)[0]
        x_s, tire_s, _, locked[sidx], stepped[sidx], conv = simulate(int(sidx), r_s)
        converged = converged and conv
        peak_tire[sidx] = tire_s.max(axis=1)
        q_s = np.asarray(x_s[iq:])
        hist[int(sidx)] = q_s
        bnd = per_mode[sidx] @ np.abs(q_s)
        bound[sidx] = np.nextafter(bnd.astype(np.float32), np.float32(np.inf))
        for ci, k0 in enumerate(starts):
            seg = bnd[k0 + 1:min(k0 + CHUNK, k1 - 1) + 1]
            j = k0 + 1 + int(np.argmax(seg))
            chunk_top[sidx, ci] = bnd[j]
            chunk_q[sidx, ci] = q_s[:, j]

    # -- lower bound: exact stress at the step of largest bound of the top chunks ------------
    m_top = min(TOP_CHUNKS, nch)
    pick = np.argsort(-chunk_top, axis=1)[:, :m_top]
    q_top = np.take_along_axis(chunk_q, pick[:, :, None], axis=1)  # (B, m, n)
    vals = stress_history(stress, np.ascontiguousarray(np.transpose(q_top, (0, 2, 1))))
    best = vals.max(axis=1)
    d = q_top[np.arange(b), np.argmax(vals, axis=1)]          # s(d) = best
    dd = np.maximum(np.einsum("bn,bn->b", d, d), np.finfo(float).tiny)
    thresh = best * (1.0 + 1e-12)

    # -- second visit of the chunks that can beat it; tight bound picks the steps ------------
    cand: list[list[np.ndarray]] = [[] for _ in range(b)]
    count = np.zeros(b, dtype=int)

    def collect(sidx_all: np.ndarray, q: np.ndarray, live: np.ndarray) -> None:
        """Keep the steps ``live`` (b', L) of ``q`` (b', n, L) whose tight bound beats it."""
        pm = per_mode[sidx_all][:, None, :]
        bnd = np.matmul(pm, np.abs(q))[:, 0]
        dir_ = d[sidx_all][:, :, None]
        a_s = np.matmul(d[sidx_all][:, None, :], q)[:, 0] / dd[sidx_all][:, None]
        rest = np.matmul(pm, np.abs(q - a_s[:, None, :] * dir_))[:, 0]
        tight = np.minimum(bnd, np.abs(a_s) * best[sidx_all][:, None] + rest)
        keep = live & (tight > thresh[sidx_all][:, None])
        for j in np.flatnonzero(keep.any(axis=1)):
            sel = q[j][:, keep[j]].T
            s = int(sidx_all[j])
            cand[s].append(sel)
            count[s] += sel.shape[0]

    for idx, sb, ckpt in subs:
        for ci, k0 in enumerate(starts):
            ke = min(k0 + CHUNK, k1 - 1)
            live = bound[idx, k0 + 1:ke + 1] > thresh[idx][:, None]
            live &= ~fallback[idx][:, None]
            rows = np.flatnonzero(live.any(axis=1))
            if rows.size == 0:
                continue
            sidx_all = idx[rows]
            xi = ckpt[rows, ci].copy()
            rr = _runway_chunk(profile, v[sidx_all], dist[sidx_all], t[k0:ke + 1])
            y = sb.run_chunk(xi, rr, rows)
            q = np.matmul(sb.gq[rows], y)
            collect(sidx_all, q, live[rows])
    for sidx, q_s in hist.items():
        live = bound[sidx:sidx + 1] > thresh[sidx]
        collect(np.array([sidx]), q_s[None], live)

    # -- exact stress at the candidates, in blocks of columns over the batch ------------------
    peak = best.copy()
    flat = [np.concatenate(cs, axis=0) if cs else np.zeros((0, n)) for cs in cand]
    for i in range(0, int(count.max(initial=0)), 256):
        rows = np.flatnonzero(count > i)
        width = min(256, int(count[rows].max()) - i)
        qc = np.zeros((b, n, width))
        for s in rows:
            blk = flat[s][i:i + width]
            qc[s, :, :blk.shape[0]] = blk.T
        peak = np.maximum(peak, stress_history(stress, qc).max(axis=1))
    return peak, peak_tire, locked, stepped, converged
