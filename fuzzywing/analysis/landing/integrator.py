"""Time integration of a batch of landing impacts: fixed-step RK4, each sample on its own grid.

Each sample takes ``m`` RK4 steps per output interval, ``m`` the smallest for which
``h * omega_max <= H_OMEGA`` holds for that sample (``omega_max`` the highest frequency of its
system linearized on the tire). Samples of equal ``m`` are integrated together (time in the
outer loop, the samples the leading axis of every array); since every operation acts on each
sample alone, the result of a sample is the same alone and inside any batch.

A step in which a sample's tire leaves the ground or touches it again is redone in two parts
meeting at the crossing (the root of the cubic Hermite interpolant of the compression through
the trial step), so that no step straddles the kink of the tire law. The peak compression is
the largest of the step ends, the crossings and the maxima of the Hermite interpolants of the
steps in which the compression rate turns from positive to non-positive on the tire.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from fuzzywing.analysis.landing.stepping import (
    KINK_SUBSTEPS,
    FloatStep,
    LandingEquations,
    StepOperator,
    bisect,
    hermite,
)
from fuzzywing.exceptions import DomainError

__all__ = ["H_OMEGA", "MAX_STEPS", "SUB_BATCH", "Integration", "integrate", "steps_per_output"]

#: Largest ``h * omega_max`` of a sample's RK4 step: the smooth-part error of classical RK4 is
#: ``O((h omega)^4)`` per unit time, ~1e-8 relative here (checked against ``solve_ivp`` at
#: ``rtol = 1e-10`` in the tests).
H_OMEGA = 0.03
#: Most RK4 steps of one sample (the examples take 600): a guard against a design far outside
#: its bounds asking for an unbounded integration before anything is computed.
MAX_STEPS = 2_000_000
#: Samples integrated together at most (the step histories kept for the peak search are
#: ``(steps, SUB_BATCH)`` arrays).
SUB_BATCH = 512


class Integration(NamedTuple):
    """Histories of a batch (SI).

    Output times (B, k) [s], coordinates (B, n+1, k), compressions (B, k) [m], peak
    compressions (B,) [m] and right-hand-side evaluations (summed over the samples).
    """

    t: np.ndarray
    x: np.ndarray
    compression: np.ndarray
    max_compression: np.ndarray
    nfev: int


def _state_matrices(mg: np.ndarray, om: np.ndarray, zeta: np.ndarray, bvec: np.ndarray,
                    cos_t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``A`` (B, 2n1, 2n1), ``g`` (B, 2n1), ``M^-1`` and the stiffness diagonal (B, n1)."""
    b, n1 = bvec.shape
    minv = np.linalg.inv(mg)
    kk = np.zeros((b, n1))
    kk[:, 1:] = om**2
    cc = np.zeros((b, n1))
    cc[:, 1:] = 2.0 * zeta[:, None] * om
    amat = np.zeros((b, 2 * n1, 2 * n1))
    amat[:, :n1, n1:] = np.eye(n1)
    amat[:, n1:, :n1] = -minv * kk[:, None, :]
    amat[:, n1:, n1:] = -minv * cc[:, None, :]
    gvec = np.zeros((b, 2 * n1))
    gvec[:, n1:] = np.einsum("bij,bj->bi", minv, bvec) * cos_t[:, None]
    return amat, gvec, minv, kk


def steps_per_output(mg: np.ndarray, om: np.ndarray, bvec: np.ndarray, alpha: np.ndarray,
                     beta: np.ndarray, cos_t: np.ndarray, duration: np.ndarray,
                     rigid_compression: np.ndarray, k_out: int) -> np.ndarray:
    """RK4 steps per output interval of each sample (B,), from :data:`H_OMEGA`.

    ``omega_max`` is the highest frequency of the system linearized on the tire at twice the
    rigid-mass compression ``rigid_compression`` [m] (the tire stiffens as it compresses).
    """
    b, n1 = bvec.shape
    k_tire = alpha * beta * (2.0 * rigid_compression) ** (beta - 1.0) * cos_t**2
    kmat = np.zeros((b, n1, n1))
    kmat[:, np.arange(n1), np.arange(n1)] = np.concatenate([np.zeros((b, 1)), om**2], axis=1)
    kmat += k_tire[:, None, None] * np.einsum("bi,bj->bij", bvec, bvec)
    w2 = np.linalg.eigvals(np.linalg.solve(mg, kmat)).real.max(axis=1)
    om_max = np.sqrt(np.maximum(w2, 0.0))
    m_sub = np.maximum(np.ceil(duration * om_max / ((k_out - 1) * H_OMEGA)), 1.0)
    if np.any(m_sub * (k_out - 1) > MAX_STEPS):
        k = int(np.argmax(m_sub))
        raise DomainError(f"the landing of sample {k} needs {int(m_sub[k] * (k_out - 1)):,} RK4 "
                          f"steps (highest frequency on the tire {float(om_max[k]):.4g} rad/s "
                          f"over {float(duration[k]):.4g} s), more than the limit of "
                          f"{MAX_STEPS:,}: the design or data lie far outside the model's "
                          f"range", quantity="landing")
    return m_sub.astype(int)


def integrate(mg: np.ndarray, om: np.ndarray, zeta: np.ndarray, bvec: np.ndarray,
              alpha: np.ndarray, beta: np.ndarray, vv: np.ndarray, a0: np.ndarray,
              cos_t: np.ndarray, duration: np.ndarray, m_sub: np.ndarray, k_out: int
              ) -> Integration:
    """Integrate every sample on its own grid of ``m_sub`` steps per output interval.

    Parameters
    ----------
    mg : ndarray (B, n1, n1)
        Mass matrix of the heave and modal coordinates [kg, kg^(1/2), -].
    om : ndarray (B, n)
        Natural frequencies [rad/s].
    zeta : ndarray (B,)
        Modal damping ratio [-].
    bvec : ndarray (B, n1)
        Gear point's displacement per coordinate, ``(1, phi_g)`` [m / unit].
    alpha, beta : ndarray (B,)
        Tire law ``F = alpha delta^beta`` [N / m^beta], [-].
    vv : ndarray (B,)
        Sink velocity [m/s].
    a0 : ndarray (B,)
        Steady acceleration ``(lift_factor - 1) g`` [m/s^2].
    cos_t : ndarray (B,)
        Cosine of the strut inclination [-].
    duration : ndarray (B,)
        Analysed time [s].
    m_sub : ndarray of int (B,)
        Steps per output interval (:func:`steps_per_output`).
    k_out : int
        Output times.

    Returns
    -------
    Integration

    """
    b, n1 = bvec.shape
    t_out = np.linspace(0.0, 1.0, k_out)[None, :] * duration[:, None]
    x_out = np.zeros((b, n1, k_out))
    d_out = np.zeros((b, k_out))
    dmax = np.zeros(b)
    nfev = 0
    for m in np.unique(m_sub).tolist():
        group = np.flatnonzero(m_sub == m)
        for lo in range(0, group.size, SUB_BATCH):
            sel = group[lo:lo + SUB_BATCH]
            x_out[sel], d_out[sel], dmax[sel], nf = _integrate_group(
                mg[sel], om[sel], zeta[sel], bvec[sel], alpha[sel], beta[sel], vv[sel],
                a0[sel], cos_t[sel], duration[sel], int(m), k_out)
            nfev += nf
    return Integration(t_out, x_out, d_out, dmax, nfev)


def _integrate_group(mg: np.ndarray, om: np.ndarray, zeta: np.ndarray, bvec: np.ndarray,
                     alpha: np.ndarray, beta: np.ndarray, vv: np.ndarray, a0: np.ndarray,
                     cos_t: np.ndarray, duration: np.ndarray, m_sub: int, k_out: int
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Samples with ``m_sub`` steps per output interval: (x, delta, peak delta, nfev).

    The steps clear of a kink are :class:`StepOperator`'s (the RK4 step as precomputed linear
    maps, the states kept component-major; for a single sample the same arithmetic on floats,
    :class:`FloatStep`); the first step (touchdown) and the two parts of a switching step are
    :meth:`LandingEquations.rk4_fine`'s. The compression and its rate at every step end are
    kept, and the peaks inside steps are searched after the time loop.
    """
    b, n1 = bvec.shape
    amat, gvec, _, _ = _state_matrices(mg, om, zeta, bvec, cos_t)
    eq = LandingEquations(amat, gvec, bvec, alpha, beta, vv, a0, cos_t)
    n_steps = (k_out - 1) * m_sub
    h = duration / n_steps
    ns = 2 * n1
    contact = np.ones(b, dtype=bool)  # delta = 0 and growing at touchdown
    op = StepOperator(eq, h, contact)
    fast = FloatStep(op) if b == 1 else None
    hist = _Histories(n_steps, k_out, n1, b, m_sub)
    sign = np.ones(b)  # a switch is sign * delta turning negative
    y = np.zeros((ns, b))  # states component-major, as the step operator takes them
    hist.rate[0] = eq.compression_rate(np.zeros(b), y.T)
    cst = op.offsets(0, n_steps + 1)  # the stage compressions' time terms of every step
    dmax = np.zeros(b)
    fwork = np.empty((4, b))
    # touchdown: the kink at the start of the first step
    y1 = np.ascontiguousarray(eq.rk4_fine(np.zeros(b), y.T, h, contact).T)
    nfev = 4 * KINK_SUBSTEPS * b
    z1 = op.project(y1)
    off1 = cst[1] - z1[ns:]
    k = 0
    while True:
        # (y1, z1, off1) is the trial of step k from the state y at its start
        signed = sign * off1[0]
        hist.on_tire[k] = contact
        if signed.min() < 0.0:
            idx = np.flatnonzero(signed < 0.0)
            hist.on_tire[k, idx] = False
            part = eq.sub(idx)
            # crossing of the trial step (Hermite through its ends), then the two parts
            coef = hermite(hist.compression[k, idx], hist.rate[k, idx], off1[0, idx],
                           off1[4, idx], h[idx])
            side = sign[idx]

            def gap(s: np.ndarray, coef: tuple = coef, side: np.ndarray = side) -> np.ndarray:
                a3, a2, a1, a0_ = coef
                return side * (((a3 * s + a2) * s + a1) * s + a0_)

            frac = bisect(gap, idx.size)
            t = k * h[idx]
            ha = frac * h[idx]
            ya = part.rk4_fine(t, y[:, idx].T, ha, contact[idx])
            contact[idx] = ~contact[idx]
            op.set_contact(idx, contact)
            if fast is not None:
                fast.refresh()
            sign[idx] = -sign[idx]
            y1[:, idx] = part.rk4_fine(t + ha, ya, h[idx] - ha, contact[idx]).T
            nfev += 8 * KINK_SUBSTEPS * idx.size
            z1 = op.project(y1)
            off1 = cst[k + 1] - z1[ns:]
            dmax[idx] = np.maximum(dmax[idx], part.compression(t + ha, ya))
        hist.record(k, y1, off1)
        y, z, off = y1, z1, off1
        k += 1
        if k == n_steps:
            break
        if fast is None:
            y1 = op.step(z, off, beta, fwork)
            nfev += 4 * b
            z1 = op.project(y1)
            off1 = cst[k + 1] - z1[ns:]
            continue
        k_end, trial = _float_steps(fast, k, y, z, off, cst, float(sign[0]), hist)
        nfev += 4 * (k_end - k + (trial is not None))
        k = k_end
        if trial is None:
            break
        y, y1, z1, off1 = trial
    dmax = np.maximum(dmax, hist.compression.max(axis=0))
    # a peak of the compression inside a step: its rate turns from positive to non-positive
    # on the tire (not across a switch: the tire left the ground there)
    rising = hist.rate > 0.0
    ks, ss = np.nonzero(rising[:-1] & ~rising[1:] & hist.on_tire)
    if ks.size:
        d, m = hist.compression, hist.rate
        a3, a2, a1, a0_ = hermite(d[ks, ss], m[ks, ss], d[ks + 1, ss], m[ks + 1, ss], h[ss])
        frac = bisect(lambda s: (3.0 * a3 * s + 2.0 * a2) * s + a1, ks.size)
        np.maximum.at(dmax, ss, ((a3 * frac + a2) * frac + a1) * frac + a0_)
    return (np.transpose(hist.x, (2, 1, 0)), hist.compression[::m_sub].T, dmax, nfev)


class _Histories:
    """What the time loop keeps of a group: per step and per output, batch last."""

    def __init__(self, n_steps: int, k_out: int, n1: int, b: int, m_sub: int) -> None:
        self.compression = np.zeros((n_steps + 1, b))  # at the step ends [m]
        self.rate = np.zeros((n_steps + 1, b))  # its rate [m/s]
        self.on_tire = np.zeros((n_steps, b), dtype=bool)  # through step k, no switch in it
        self.x = np.zeros((k_out, n1, b))  # coordinates at the output times
        self.n1, self.m_sub = n1, m_sub

    def record(self, k: int, y1: np.ndarray, off1: np.ndarray) -> None:
        """The end of step ``k``: state ``y1`` (ns, B) and offsets ``off1`` (5, B)."""
        self.compression[k + 1] = off1[0]
        self.rate[k + 1] = off1[4]
        if (k + 1) % self.m_sub == 0:
            self.x[(k + 1) // self.m_sub] = y1[:self.n1]


def _float_steps(fast: FloatStep, k: int, y: np.ndarray, z: np.ndarray, off: np.ndarray,
                 cst: np.ndarray, sign: float, hist: _Histories
                 ) -> tuple[int, tuple[np.ndarray, ...] | None]:
    """Steps ``k, k+1, ...`` of one sample on floats, up to a switch of the contact state.

    Returns the index of the step whose trial crosses the kink with (its start state, the
    trial's end state, ``R y1`` and offsets) as arrays for the switch, or ``n_steps`` and
    ``None`` when the steps reach the end. The steps taken are recorded in ``hist``.
    """
    ns, n1, m_sub = fast.ns, hist.n1, hist.m_sub
    n_steps = hist.on_tire.shape[0]
    on = sign > 0.0  # the contact state of these steps (the sign follows it)
    comp, rate, on_tire, xs = hist.compression[:, 0], hist.rate[:, 0], hist.on_tire[:, 0], hist.x
    cst_rows = cst[:, :, 0]
    yl = y[:, 0].tolist()
    zl = z[:, 0].tolist()
    offl = off[:, 0].tolist()
    while k < n_steps:
        y1 = fast.step(zl, offl)
        z1 = fast.project(y1)
        c1 = cst_rows[k + 1].tolist()
        off1 = [c1[i] - z1[ns + i] for i in range(5)]
        if sign * off1[0] < 0.0:
            def col(v: list[float]) -> np.ndarray:
                return np.array(v)[:, None]
            return k, (col(yl), col(y1), col(z1), col(off1))
        on_tire[k] = on
        comp[k + 1] = off1[0]
        rate[k + 1] = off1[4]
        if (k + 1) % m_sub == 0:
            xs[(k + 1) // m_sub, :, 0] = y1[:n1]
        yl, zl, offl = y1, z1, off1
        k += 1
    return k, None
