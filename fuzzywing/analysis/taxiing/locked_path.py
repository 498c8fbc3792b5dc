"""The locked solution of a batch: chunk jumps, and steps only where the bounds leave it open.

For every sample (each over its own number of steps; the batch runs on one grid of whole
chunks up to its longest sample, the steps after a sample's own end masked):

1. pass 1 (:func:`~fuzzywing.analysis.taxiing.bounds.scan`) jumps over every chunk and bounds
   the outputs within it;
2. the exact stress at the chunk ends of largest seminorm bound gives a lower bound of the
   peak; a chunk is visited step by step only if its stress bound (its start stress, by the
   tight bound about the best chunk end, plus the rise bound) exceeds that lower bound, its
   tire-force bound exceeds the largest tire force found, or the bounds do not prove the
   friction limits and the contact (for Example 1 about one chunk in six). The chunk in which
   a sample's run ends is bounded as a whole chunk (the bounds of all its steps hold for the
   steps the run has), but its end is not a value of the run;
3. pass 2 steps through the visited chunks from their checkpoints, all (sample, chunk) pairs
   of a block as the rows of one time loop (:func:`~fuzzywing.analysis.taxiing.locked.
   step_rows`): exact tire forces and admissibility checks there, and the steps whose stress
   bound exceeds the lower bound become :class:`~fuzzywing.analysis.taxiing.peaks.Candidates`.

With ``keep`` every chunk of every sample is stepped through (the same checkpoints) and the
outputs of every step are returned.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fuzzywing.analysis._dynamics import StressRecovery, stress_history
from fuzzywing.analysis.taxiing.bounds import CHUNK, scan
from fuzzywing.analysis.taxiing.locked import LockedSteps, outputs, step_rows
from fuzzywing.analysis.taxiing.peaks import Candidates, mode_stress, seminorm_bound
from fuzzywing.analysis.taxiing.road import flat_after, runway_at
from fuzzywing.analysis.taxiing.system import CHECK_TOL, TaxiSystem

__all__ = ["LockedRun", "locked_run"]

#: Samples per sub-batch of pass 1 (larger ones stream their per-chunk arrays through memory).
SUB_BATCH = 256
#: Chunk ends of largest seminorm bound per sample at which the exact stress gives the lower
#: bound.
TOP_CHUNKS = 16
#: (sample, chunk) pairs stepped together in pass 2 (bounds its work arrays to some MB).
PAIR_BLOCK = 2048


@dataclass(frozen=True)
class LockedRun:
    """The locked solution of a batch.

    Attributes
    ----------
    lower : ndarray (B,)
        An exact stress of each sample [Pa] (0 without a stress recovery).
    candidates : Candidates
        The states that may exceed ``lower``.
    max_tire_force : ndarray (B, 2)
        Largest total tire force of the main and nose gear [N].
    admissible : ndarray of bool (B,)
        The friction limits and the contact held at every step of the sample's run.
    good : ndarray of bool (B,)
        The step matrix was safely diagonalizable (otherwise the other fields are void).
    outputs : ndarray (B, n_a + 4, k_max + 1) or None
        With ``keep``: airframe DOFs, tire and oleo force increments [N] of every step
        (rows as :class:`~fuzzywing.analysis.taxiing.locked.LockedSteps`), NaN after a
        sample's own end.

    """

    lower: np.ndarray
    candidates: Candidates
    max_tire_force: np.ndarray
    admissible: np.ndarray
    good: np.ndarray
    outputs: np.ndarray | None


def _pair_runway(road: np.ndarray, rows: np.ndarray, chunks: np.ndarray) -> np.ndarray:
    """Runway (P, 2, CHUNK + 1) [m] of the pairs (``rows``, ``chunks``) of a sub-batch's road."""
    shared = road.shape[0] > 1 and road.strides[0] == 0
    src = road[:1] if shared else road
    tix = (chunks * CHUNK)[:, None, None] + np.arange(CHUNK + 1)[None, None, :]
    r = np.zeros(rows.size, dtype=int) if shared else rows
    return src[r[:, None, None], np.arange(2)[None, :, None], tix]


def locked_run(system: TaxiSystem, profile: Callable[[np.ndarray], np.ndarray],
               stress: StressRecovery | None, keep: bool) -> LockedRun:
    """Solve the locked system of every sample over its own run (see the module notes).

    Parameters
    ----------
    system : TaxiSystem
        The assembled batch.
    profile : callable
        Runway elevation [m] of the ground position [m].
    stress : StressRecovery or None
        Stress recovery of the modal coordinates (``None``: no stress).
    keep : bool
        Step through every chunk and return the outputs of every step.

    Returns
    -------
    LockedRun

    """
    b, na, n = system.b, system.na, system.n
    steps = system.steps
    nch_s = -(-steps // CHUNK)          # chunks of each sample's run
    full_s = steps // CHUNK             # of them, those that end within it
    nch = int(nch_s.max())
    t = system.h * np.arange(nch * CHUNK + 1)
    cidx = np.arange(nch)[None, :]
    valid = cidx < full_s[:, None]      # chunks that end within the run
    # chunks that may see the runway: those starting before both gears are on the flat
    forced_s = np.minimum(np.searchsorted(t[:-1:CHUNK], flat_after(profile, system.v,
                                                                   system.dist),
                                          side="right"), nch)
    has_stress = stress is not None and n > 0
    per_mode = mode_stress(stress, b, n) if stress is not None and n > 0 else np.zeros((b, n))
    lim = system.fr * (1.0 + CHECK_TOL) + CHECK_TOL
    floor = -CHECK_TOL * system.t0

    # -- pass 1: every chunk in one jump, with bounds over its steps ------------------------
    q_end = np.zeros((b, nch, n))        # modal coordinates at the last step of each chunk
    s_rise = np.zeros((b, nch))          # bound of the stress rise within a chunk [Pa]
    s_chord = np.zeros((b, nch))         # the same about the chord [Pa]
    q_chord = np.zeros((b, nch, n))      # end point of the chord
    tire_ub = np.zeros((b, nch, 2))      # bound of the tire forces within a chunk [N]
    proven = np.zeros((b, nch), dtype=bool)  # friction and contact hold within the chunk
    tmax = np.zeros((b, 2))              # largest tire force at the steps computed exactly
    ok = np.ones(b, dtype=bool)          # the exact steps admit the locked solution
    good = np.ones(b, dtype=bool)
    o_first_all: list[np.ndarray] = []
    subs = []
    for lo in range(0, b, SUB_BATCH):
        idx = np.arange(lo, min(lo + SUB_BATCH, b))
        sb = LockedSteps(system.subset(idx), dofs=keep)
        good[idx] = sb.good
        forced = int(forced_s[idx].max())
        road = runway_at(profile, system.v[idx], system.dist[idx], t[:forced * CHUNK + 1])
        sc = scan(sb, road, forced, nch)
        qr, ft, fo = sb.q_rows, sb.ft_rows, sb.fo_rows
        t0 = system.t0[idx]
        tire_start = t0[:, None, :] + sc.o_start[:, :, ft]
        tire_end = t0[:, None, :] + sc.o_end[:, :, ft]
        tire_first = t0 + sc.o_first[:, ft]
        q_end[idx] = sc.o_end[:, :, qr]
        s_rise[idx] = np.einsum("bcn,bn->bc", sc.change[:, :, qr], per_mode[idx])
        s_chord[idx] = np.einsum("bcn,bn->bc", sc.change_c[:, :, qr], per_mode[idx])
        q_chord[idx] = sc.o_tip[:, :, qr]
        # the tire forces are linear along the chord: the larger end bounds them there
        tire_ub[idx] = np.minimum(tire_start + sc.change[:, :, ft], np.maximum(
            tire_start, t0[:, None, :] + sc.o_tip[:, :, ft]) + sc.change_c[:, :, ft])
        li, fl = lim[idx][:, None, :], floor[idx][:, None, :]
        proven[idx] = (np.all(np.abs(sc.o_start[:, :, fo]) + sc.change[:, :, fo] <= li, axis=2)
                       & np.all(tire_start - sc.change[:, :, ft] >= fl, axis=2))
        v_end = valid[idx][:, :, None]
        tmax[idx] = np.maximum(tire_first, np.where(v_end, tire_end, -np.inf).max(axis=1))
        ok[idx] = (np.all(np.abs(sc.o_first[:, fo]) <= lim[idx], axis=1)
                   & np.all(tire_first >= floor[idx], axis=1)
                   & np.all((np.abs(sc.o_end[:, :, fo]) <= li) | ~v_end, axis=(1, 2))
                   & np.all((tire_end >= fl) | ~v_end, axis=(1, 2)))
        o_first_all.append(sc.o_first)
        subs.append((idx, sb, sc.ckpt, road, forced))

    # -- the lower bound: the exact stress at the chunk ends of largest seminorm bound; a
    # chunk whose start stress (by the tight bound about the best of them) plus its rise
    # bound stays below it, and whose tire forces and admissibility the bounds settle, needs
    # no step of its own
    lower = np.zeros(b)
    d_end = np.zeros((b, n))
    if stress is not None and n > 0:
        sem_end = np.where(valid, np.einsum("bn,bcn->bc", per_mode, np.abs(q_end)), -np.inf)
        top = np.argsort(-sem_end, axis=1, kind="stable")[:, :min(TOP_CHUNKS, nch)]
        q_try = np.take_along_axis(q_end, top[:, :, None], axis=1)         # (B, m, n)
        s_try = np.where(np.take_along_axis(valid, top, axis=1), stress_history(
            stress, np.ascontiguousarray(np.transpose(q_try, (0, 2, 1)))), -np.inf)
        best = np.argmax(s_try, axis=1)
        found = np.isfinite(s_try[np.arange(b), best])
        lower = np.where(found, s_try[np.arange(b), best], 0.0)
        d_end = np.where(found[:, None], q_try[np.arange(b), best], 0.0)   # s(d_end) = lower
        # a chunk starts where the one before ends; the first at rest (q = 0)
        q_start = np.concatenate([np.zeros((b, 1, n)), q_end[:, :-1]], axis=1)
        s_start = seminorm_bound(np.transpose(q_start, (0, 2, 1)), per_mode, d_end, lower)
        # the stress is a seminorm, hence convex: on the chord it stays below its larger end
        ub = np.minimum(s_start + s_rise, np.maximum(
            s_start, seminorm_bound(np.transpose(q_chord, (0, 2, 1)), per_mode, d_end, lower))
            + s_chord)
        need = ub > lower[:, None] * (1.0 + 1e-12)
    else:
        need = np.zeros((b, nch), dtype=bool)
    need |= ~proven | np.any(tire_ub > tmax[:, None, :], axis=2)
    # a chunk in which a run ends is bounded as a whole chunk (over steps it does not have as
    # well): its bounds hold for the steps it has, only its end is no exact value of the run
    in_run = cidx < nch_s[:, None]
    need = in_run if keep else need & in_run
    need &= good[:, None]

    # -- pass 2: the needed chunks step by step, the pairs of a block as the rows of one time
    # loop: exact tire forces and checks, and the steps whose tight stress bound exceeds the
    # lower bound -------------------------------------------------------------------------------
    thresh = lower * (1.0 + 1e-12)
    cands = Candidates(b, n)
    hist = np.full((b, na + 4, nch * CHUNK + 1), np.nan) if keep else None
    if hist is not None:
        hist[:, :, 0] = np.concatenate(o_first_all, axis=0)
    for idx, sb, ckpt, road, forced in subs:
        loc, chk = np.nonzero(need[idx])
        on = chk < forced  # on the runway first, then the flat (free-motion blocks)
        for sel in (np.flatnonzero(on), np.flatnonzero(~on)):
            for blk in range(0, sel.size, PAIR_BLOCK):
                pr = sel[blk:blk + PAIR_BLOCK]
                r_l, c_l = loc[pr], chk[pr]
                sg = idx[r_l]
                rr = (_pair_runway(road, r_l, c_l) if c_l[0] < forced
                      else np.zeros((pr.size, 2, CHUNK + 1)))
                y = step_rows(sb.lam[r_l], sb.vin[r_l], ckpt[r_l, c_l].copy(), rr)
                out = outputs(sb.gout[r_l], sb.dout[r_l], y, rr)      # (P, n_out, L)
                # a run that ends inside its chunk: its last step repeated over the rest (a
                # repeated step changes no maximum and no check)
                last = steps[sg] - c_l * CHUNK
                cut = np.flatnonzero(last < CHUNK)
                if cut.size:
                    m = np.arange(CHUNK)[None, None, :]
                    end = out[cut, :, last[cut] - 1][:, :, None]
                    out[cut] = np.where(m < last[cut, None, None], out[cut], end)
                tire = system.t0[sg][:, :, None] + out[:, sb.ft_rows]
                np.maximum.at(tmax, sg, tire.max(axis=2))
                fine = (np.all(np.abs(out[:, sb.fo_rows]) <= lim[sg][:, :, None], axis=(1, 2))
                        & np.all(tire >= floor[sg][:, :, None], axis=(1, 2)))
                ok[sg[~fine]] = False
                if hist is not None:
                    tix = (c_l * CHUNK + 1)[:, None] + np.arange(CHUNK)[None, :]
                    hist[sg[:, None], :, tix] = np.transpose(out, (0, 2, 1))
                elif has_stress:
                    q = out[:, sb.q_rows]                                  # (P, n, L)
                    # the bound about d_end first: it leaves few steps (5 % for Example 1)
                    tight = seminorm_bound(q, per_mode[sg], d_end[sg], lower[sg], plain=False)
                    p_i, m_i = np.nonzero(tight > thresh[sg][:, None])
                    q_c = q[p_i, :, m_i]
                    cands.add(sg[p_i], q_c, np.minimum(tight[p_i, m_i], np.einsum(
                        "kn,kn->k", per_mode[sg[p_i]], np.abs(q_c))))
    if hist is not None:
        hist[np.broadcast_to((np.arange(hist.shape[2])[None, :] > steps[:, None])[:, None, :],
                             hist.shape)] = np.nan
        hist = hist[:, :, :int(steps.max()) + 1]
    return LockedRun(lower=lower, candidates=cands, max_tire_force=tmax, admissible=ok & good,
                     good=good, outputs=hist)
