r"""Landing impact: an airplane descending at the sink velocity onto a nonlinear tire.

Model (paper Tables 1 and 3; docs/loads.md)
--------------------------------------------------------------
One main gear carries its share of the airplane (a half-airplane model: one wing, one main gear).
The generalized coordinates are the rigid heave ``z`` of the sprung mass and ``n`` mass-normalized
cantilever modes ``q`` of the wing (the paper: rigid body + first bending mode; more modes as an
option). The gear is attached to the wing at the stated span station, where the modes have the
values ``phi_g``; the unsprung mass ``m_u`` sits at the gear and moves with it (the paper gives
no shock-strut law for landing, so the strut is taken as locked during the impact). The tire
acts along the strut, inclined by ``theta`` from the vertical, with

.. math:: F = \alpha\,\delta^{\beta}\quad (\delta > 0),\qquad F = 0 \text{ otherwise},

``delta`` being the tire compression along the strut. Its vertical component ``F cos(theta)``
loads the gear point. Lift is ``lift_factor`` times the weight and acts through the whole
impact (no lift dump). The analysis works in increments about the in-flight state at touchdown:
the airplane descends at ``V_v`` with the constant acceleration ``(lift_factor - 1) g`` and the
wing is in the quasi-steady deflection of that state, so the increments ``x = (zeta, dq)`` obey

.. math:: \mathbf{M}_g \ddot{\mathbf{x}} + \mathbf{C}\dot{\mathbf{x}} + \mathbf{K}\mathbf{x}
          = \mathbf{b}\,F\cos\theta,\qquad \mathbf{b} = (1, \phi_g),

with ``M_g`` the rigid-plus-modal mass matrix
(:func:`~fuzzywing.analysis._dynamics.rigid_modal_mass`,
plus ``m_u b b^T``), ``K = diag(0, omega^2)``, ``C = diag(0, 2 zeta_j omega_j)`` and the gear
point's descent ``w_g = -V_v t + (lift_factor - 1) g t^2 / 2 + b . x``, ``delta = -w_g cos(theta)``.
The horizontal velocity at contact does not enter this vertical model (no wheel spin-up law is
given); it is kept in the result for the ground-roll distance.

Contact and lift-off are located by ``scipy.integrate.solve_ivp`` events, and the integration is
restarted at each, so the integrator never steps across the kink of the tire law; the maximum
compression is located by an event on ``d delta/dt = 0``. The stress is the wing's stress of the
elastic increment ``Phi dq`` (the 1 g flight stress before touchdown is not included; see
docs/loads.md).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.optimize
from scipy.integrate import solve_ivp

from fuzzywing.analysis._dynamics import (
    StressRecovery,
    batch_param,
    batch_size,
    expm_small,
    half_airplane_mass,
    modal_basis,
    modal_data,
    rigid_modal_mass,
    stress_history,
)
from fuzzywing.analysis._dynamics import max_stress as _max_stress
from fuzzywing.analysis.registry import AnalysisContext, register_analysis
from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import StructuralModel
from fuzzywing.units import G0

__all__ = [
    "LandingCase",
    "LandingResult",
    "landing_analysis",
    "landing_of_model",
    "landing_response",
    "tire_deflection_energy",
]

#: Integrator tolerances: the energy-balance check (0.5 %) needs far less, but the peak of the
#: tire force sets the landing stress and is cheap to resolve.
_RTOL = 1e-6
_ATOL_SCALE = 1e-10
#: From this many samples on, the batch is integrated together (:func:`_integrate_batched`).
BATCHED_MIN = 8
#: Samples per sub-batch of the batched path (each sub-batch has its own common step).
SUB_BATCH = 2048
#: Largest ``h * omega_max`` of the batched path's common RK4 step (``omega_max`` the highest
#: frequency of the system linearized on the tire): the smooth-part error of classical RK4 is
#: ``O((h omega)^4)`` per unit time, ~1e-8 relative here, below the reference's 1e-6.
_H_OMEGA = 0.03
#: RK4 sub-steps of the batched path's steps that begin or end at a kink of the tire law.
_KINK_SUBSTEPS = 8


@dataclass(frozen=True)
class LandingResult:
    """Time histories of a landing impact (batch axis first, SI units).

    Attributes
    ----------
    t : ndarray, shape (B, k)
        Output times [s].
    tire_force : ndarray, shape (B, k)
        Vertical tire force on the gear [N].
    tire_deflection : ndarray, shape (B, k)
        Tire compression along the strut [m] (0 in the air).
    heave : ndarray, shape (B, k)
        Rigid heave increment ``zeta`` relative to the steady descent [m].
    modal : ndarray, shape (B, n, k)
        Modal coordinate increments ``dq`` [kg^(1/2) m].
    stress : ndarray, shape (B, k)
        Stress magnitude of the elastic increment [Pa] (shape (B, 0) without ``keep_stress``).
    max_stress : ndarray, shape (B,)
        Maximum of ``stress`` over time [Pa] (the landing stress of Eq. (6)).
    max_tire_deflection : ndarray, shape (B,)
        Maximum tire compression [m], located by an event (exact to the integrator tolerance).
    max_tire_force : ndarray, shape (B,)
        ``alpha * max_tire_deflection**beta * cos(theta)`` [N].
    ground_distance : ndarray, shape (B, k)
        Distance rolled since touchdown at the horizontal velocity [m].
    nfev : int
        Right-hand-side evaluations over all samples.
    success : bool
        Every integration succeeded.
    message : str
        The integrator's message of the last failure, or ``"ok"``.

    """

    t: np.ndarray
    tire_force: np.ndarray
    tire_deflection: np.ndarray
    heave: np.ndarray
    modal: np.ndarray
    stress: np.ndarray
    max_stress: np.ndarray
    max_tire_deflection: np.ndarray
    max_tire_force: np.ndarray
    ground_distance: np.ndarray
    nfev: int
    success: bool
    message: str


def tire_deflection_energy(mass: float, sink_velocity: float, alpha: float, beta: float) -> float:
    r"""Maximum tire compression of a rigid mass with lift = weight, by the energy balance.

    The kinetic energy of the descent is stored in the tire:
    ``m V^2 / 2 = alpha delta^(beta+1) / (beta+1)``, so

    .. math:: \delta_{max} = \left(\frac{(\beta+1) m V_v^2}{2\alpha}\right)^{1/(\beta+1)}.

    Parameters
    ----------
    mass : float
        Mass [kg].
    sink_velocity : float
        Sink velocity [m/s].
    alpha : float
        Tire coefficient [N / m^beta].
    beta : float
        Tire exponent [-].

    Returns
    -------
    float
        Maximum compression [m].

    """
    return float(((beta + 1.0) * mass * sink_velocity**2 / (2.0 * alpha)) ** (1.0 / (beta + 1.0)))


def landing_response(
    *,
    mass: float | np.ndarray,
    sink_velocity: float | np.ndarray,
    tire_alpha: float | np.ndarray,
    tire_beta: float | np.ndarray,
    duration: float | np.ndarray,
    omega: np.ndarray | None = None,
    coupling: np.ndarray | None = None,
    gear_shape: np.ndarray | None = None,
    stress: StressRecovery | None = None,
    unsprung_mass: float | np.ndarray = 0.0,
    lift_factor: float | np.ndarray = 1.0,
    strut_inclination: float | np.ndarray = 0.0,
    horizontal_velocity: float | np.ndarray = 0.0,
    damping: float | np.ndarray = 0.0,
    gravity: float = G0,
    n_out: int = 601,
    batched: bool | None = None,
    rtol: float = _RTOL,
    keep_stress: bool = True,
) -> LandingResult:
    """Integrate a landing impact of rigid heave + ``n`` wing modes on a nonlinear tire.

    Parameters
    ----------
    mass : float or ndarray (B,)
        Sprung mass in rigid heave carried by this gear [kg] (airframe share + wing, without the
        unsprung mass).
    sink_velocity : float or ndarray (B,)
        Vertical velocity at touchdown ``V_v`` [m/s], > 0 downward.
    tire_alpha, tire_beta : float or ndarray (B,)
        Tire law ``F = alpha delta^beta``: alpha [N / m^beta], beta [-].
    duration : float or ndarray (B,)
        Length of the transient analysis [s], > 0.
    omega : ndarray (B, n) or (n,), optional
        Cantilever natural frequencies of the wing [rad/s]; omitted for a rigid airplane (n = 0).
    coupling : ndarray (B, n) or (n,), optional
        Modal participation in heave ``L = Phi^T M r`` [kg^(1/2)].
    gear_shape : ndarray (B, n) or (n,), optional
        Mode shapes at the gear point [m per unit modal coordinate].
    stress : ndarray (B, n) / (B, S, n) or callable, optional
        Stress recovery of the modal increments (see
        :data:`~fuzzywing.analysis._dynamics.StressRecovery`); zero stress if omitted.
    unsprung_mass : float or ndarray (B,)
        Mass below the strut, moving with the gear point [kg].
    lift_factor : float or ndarray (B,)
        Lift divided by weight during the impact [-].
    strut_inclination : float or ndarray (B,)
        Strut angle from the vertical [rad], ``|theta| < pi/2``.
    horizontal_velocity : float or ndarray (B,)
        Horizontal velocity at contact [m/s] (ground distance only).
    damping : float or ndarray (B,)
        Modal damping ratio of the wing modes [-].
    gravity : float
        Acceleration of gravity [m/s^2].
    n_out : int
        Number of output times over the duration.
    batched : bool, optional
        Integrate the whole batch together by fixed-step RK4 (:func:`_integrate_batched`)
        instead of ``solve_ivp`` per sample (the reference). Default: batched from
        :data:`BATCHED_MIN` samples on.
    rtol : float
        Relative tolerance of the per-sample reference path (``solve_ivp``) [-].
    keep_stress : bool
        Form the stress history. Without it, ``stress`` is empty (B, 0) and the maximum stress of
        a callable recovery is found by the exact bounded search of
        :func:`~fuzzywing.analysis._dynamics.max_stress` (the same value from few evaluations).

    Returns
    -------
    LandingResult

    Raises
    ------
    DomainError
        On a non-positive mass, tire coefficient, exponent, sink velocity or duration, on a
        non-positive natural frequency (zero stiffness) or non-finite data.

    """
    n = 0 if omega is None else np.shape(omega)[-1]
    b = batch_size(mass, sink_velocity, tire_alpha, tire_beta, duration, unsprung_mass,
                   lift_factor, strut_inclination, horizontal_velocity, damping,
                   None if omega is None or np.ndim(omega) < 2 else omega)
    m = batch_param("mass", mass, b, positive=True)
    vv = batch_param("sink_velocity", sink_velocity, b, positive=True)
    alpha = batch_param("tire_alpha", tire_alpha, b, positive=True)
    beta = batch_param("tire_beta", tire_beta, b, positive=True)
    dur = batch_param("duration", duration, b, positive=True)
    mu = batch_param("unsprung_mass", unsprung_mass, b, nonnegative=True)
    lf = batch_param("lift_factor", lift_factor, b, nonnegative=True)
    theta = batch_param("strut_inclination", strut_inclination, b)
    vh = batch_param("horizontal_velocity", horizontal_velocity, b)
    zeta = batch_param("damping", damping, b, nonnegative=True)
    if np.any(np.abs(theta) >= 0.5 * np.pi):
        raise DomainError("strut_inclination must lie in (-90, 90) degrees",
                          quantity="strut_inclination")
    if n:
        om = modal_data("omega", omega, b, n, positive=True)
        cp = modal_data("coupling", np.zeros(n) if coupling is None else coupling, b, n)
        phi = modal_data("gear_shape", np.zeros(n) if gear_shape is None else gear_shape, b, n)
    else:
        om = cp = phi = np.zeros((b, 0))
    mg = rigid_modal_mass(m, cp)
    bvec = np.concatenate([np.ones((b, 1)), phi], axis=1)
    mg = mg + mu[:, None, None] * np.einsum("bi,bj->bij", bvec, bvec)
    if n_out < 2:
        raise DomainError("n_out must be at least 2", quantity="n_out")

    k_out = n_out
    if not rtol > 0.0:
        raise DomainError("rtol must be positive", quantity="rtol")
    t_all = np.zeros((b, k_out))
    x_all = np.zeros((b, n + 1, k_out))
    d_all = np.zeros((b, k_out))
    dmax = np.zeros(b)
    nfev = 0
    ok = True
    message = "ok"
    if b >= BATCHED_MIN if batched is None else batched:
        for lo in range(0, b, SUB_BATCH):
            sl = slice(lo, min(lo + SUB_BATCH, b))
            res_b = _integrate_batched(mg[sl], om[sl], zeta[sl], bvec[sl], alpha[sl], beta[sl],
                                       vv[sl], (lf[sl] - 1.0) * gravity, np.cos(theta[sl]),
                                       dur[sl], k_out)
            t_all[sl], x_all[sl], d_all[sl], dmax[sl], nf = res_b
            nfev += nf
        if not (np.all(np.isfinite(x_all)) and np.all(np.isfinite(dmax))):
            ok, message = False, "the batched integration produced non-finite values"
    else:
        for s in range(b):
            res = _integrate_one(mg[s], om[s], zeta[s], bvec[s], alpha[s], beta[s], vv[s],
                                 (lf[s] - 1.0) * gravity, np.cos(theta[s]), dur[s], k_out,
                                 rtol)
            t_all[s], x_all[s], d_all[s], dmax[s], nf, ok_s, msg = res
            nfev += nf
            if not ok_s:
                ok, message = False, msg
    cos_t = np.cos(theta)
    force = alpha[:, None] * np.maximum(d_all, 0.0) ** beta[:, None] * cos_t[:, None]
    q = x_all[:, 1:, :]
    if stress is None or n == 0:
        sig = np.zeros((b, k_out))
        smax = sig.max(axis=1)
    elif keep_stress:
        sig = stress_history(stress, q)
        smax = sig.max(axis=1)
    else:
        smax = _max_stress(stress, q)
    if not keep_stress:
        sig = np.zeros((b, 0))
    return LandingResult(
        t=t_all, tire_force=force, tire_deflection=np.maximum(d_all, 0.0), heave=x_all[:, 0, :],
        modal=q, stress=sig, max_stress=smax, max_tire_deflection=dmax,
        max_tire_force=alpha * dmax**beta * cos_t, ground_distance=vh[:, None] * t_all,
        nfev=nfev, success=ok, message=message)


def _integrate_one(mg: np.ndarray, om: np.ndarray, zeta: float, bvec: np.ndarray, alpha: float,
                   beta: float, vv: float, a0: float, cos_t: float, duration: float,
                   k_out: int, rtol: float = _RTOL
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, int, bool, str]:
    """One sample: contact phases by ``solve_ivp`` with events, flight phases exactly.

    In the air the system is linear and unforced, so it is advanced by the matrix exponential
    over the output step; a re-contact is bracketed on the output grid and located by
    ``brentq`` on the exact solution, and the contact phase restarts there.
    """
    n1 = bvec.size
    minv = np.linalg.inv(mg)
    kk = np.zeros(n1)
    kk[1:] = om**2
    cc = np.zeros(n1)
    cc[1:] = 2.0 * zeta * om
    minv_b = minv @ bvec
    minv_k = minv * kk[None, :]
    minv_c = minv * cc[None, :]
    amat = np.zeros((2 * n1, 2 * n1))  # the unforced (flight) system y' = A y
    amat[:n1, n1:] = np.eye(n1)
    amat[n1:, :n1] = -minv_k
    amat[n1:, n1:] = -minv_c

    def compression(t: float, y: np.ndarray) -> float:
        return -(-vv * t + 0.5 * a0 * t * t + bvec @ y[:n1]) * cos_t

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        x, v = y[:n1], y[n1:]
        d = -(-vv * t + 0.5 * a0 * t * t + bvec @ x) * cos_t
        f = alpha * d**beta * cos_t if d > 0.0 else 0.0
        out = np.empty(2 * n1)
        out[:n1] = v
        out[n1:] = minv_b * f - minv_k @ x - minv_c @ v
        return out

    def lift_off(t: float, y: np.ndarray) -> float:
        return compression(t, y)

    lift_off.terminal = True  # type: ignore[attr-defined]
    lift_off.direction = -1.0  # type: ignore[attr-defined]

    def peak(t: float, y: np.ndarray) -> float:
        return -(-vv + a0 * t + bvec @ y[n1:]) * cos_t

    peak.direction = -1.0  # type: ignore[attr-defined]

    t_out = np.linspace(0.0, duration, k_out)
    dt_out = t_out[1] - t_out[0]
    step = expm_small(amat * dt_out)
    x_out = np.zeros((n1, k_out))
    d_out = np.zeros(k_out)
    y = np.zeros(2 * n1)
    t0 = 0.0
    dmax = 0.0
    nfev = 0
    # scale of the displacements for the absolute tolerance: the rigid-mass energy balance
    scale = max(tire_deflection_energy(mg[0, 0], vv, alpha, beta), 1e-12)
    atol = _ATOL_SCALE * scale * rtol / _RTOL
    max_phases = 32  # a bouncing gear re-contacts a few times in 0.3 s; guard against chatter
    for _ in range(max_phases):
        # -- on the tire (delta = 0 and growing at t0) ------------------------------------------
        sol = solve_ivp(rhs, (t0, duration), y, method="RK45", rtol=rtol, atol=atol,
                        events=[lift_off, peak], dense_output=True)
        nfev += sol.nfev
        if not sol.success:
            return t_out, x_out, d_out, dmax, nfev, False, sol.message
        t_end = sol.t[-1]
        sel = (t_out >= t0) & (t_out <= t_end)
        if np.any(sel):
            ys = sol.sol(t_out[sel])
            x_out[:, sel] = ys[:n1]
            tt = t_out[sel]
            d_out[sel] = -(-vv * tt + 0.5 * a0 * tt**2 + bvec @ ys[:n1]) * cos_t
        if sol.t_events[1].size:
            dmax = max(dmax, max(compression(tt, yy) for tt, yy in
                                 zip(sol.t_events[1], sol.y_events[1], strict=True)))
        if not (sol.status == 1 and t_end < duration):
            dmax = max(dmax, compression(t_end, sol.y[:, -1]))  # still compressing at the end
            break
        # -- in the air: exact, until the compression turns positive again ---------------------
        t0, y = t_end, sol.y[:, -1].copy()
        first = int(np.searchsorted(t_out, t0, side="right"))
        if first >= k_out:
            break
        cur = expm_small(amat * (t_out[first] - t0)) @ y
        t_prev, y_prev = t0, y
        contact_at = None
        for k in range(first, k_out):
            if k > first:
                cur = step @ cur
            x_out[:, k] = cur[:n1]
            d_out[k] = compression(t_out[k], cur)
            if d_out[k] > 0.0:
                contact_at = (t_prev, y_prev, k)
                break
            t_prev, y_prev = t_out[k], cur
        if contact_at is None:
            break
        ta, ya, k = contact_at

        def gap(t: float, ta: float = ta, ya: np.ndarray = ya) -> float:
            return compression(t, expm_small(amat * (t - ta)) @ ya)

        t0 = scipy.optimize.brentq(gap, ta, t_out[k], xtol=1e-12 * max(duration, 1.0))
        y = expm_small(amat * (t0 - ta)) @ ya
        d_out[k] = 0.0
    return t_out, x_out, d_out, max(dmax, float(d_out.max())), nfev, True, "ok"


# -- the batched path ----------------------------------------------------------------------------


def _hermite(d0: np.ndarray, m0: np.ndarray, d1: np.ndarray, m1: np.ndarray, h: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Coefficients ``p(s) = a s^3 + b s^2 + c s + d`` of the cubic Hermite interpolant on a step.

    ``s`` in [0, 1] is the fraction of the step ``h`` [s]; ``d0, d1`` are the end values and
    ``m0, m1`` the end slopes (per second).
    """
    c = h * m0
    hm1 = h * m1
    return 2.0 * d0 - 2.0 * d1 + c + hm1, -3.0 * d0 + 3.0 * d1 - 2.0 * c - hm1, c, d0


def _bisect(fun: Any, n: int, iterations: int = 30) -> np.ndarray:
    """Root in [0, 1] of ``fun`` by bisection, vectorized over ``n`` brackets.

    ``fun(0) >= 0 >= fun(1)`` (the caller normalizes the sign).
    """
    lo = np.zeros(n)
    hi = np.ones(n)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        pos = fun(mid) > 0.0
        lo = np.where(pos, mid, lo)
        hi = np.where(pos, hi, mid)
    return 0.5 * (lo + hi)


class _Batch:
    """The equations of motion of several samples, as arrays with the batch axis first."""

    def __init__(self, amat: np.ndarray, gvec: np.ndarray, bvec: np.ndarray, alpha: np.ndarray,
                 beta: np.ndarray, vv: np.ndarray, a0: np.ndarray, cos_t: np.ndarray) -> None:
        self.amat, self.gvec, self.bvec = amat, gvec, bvec
        self.alpha, self.beta, self.vv, self.a0, self.cos_t = alpha, beta, vv, a0, cos_t
        self.n1 = bvec.shape[1]

    def sub(self, idx: np.ndarray) -> _Batch:
        return _Batch(self.amat[idx], self.gvec[idx], self.bvec[idx], self.alpha[idx],
                      self.beta[idx], self.vv[idx], self.a0[idx], self.cos_t[idx])

    def compression(self, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Tire compression ``delta`` [m] (negative in the air)."""
        bx = np.einsum("bi,bi->b", self.bvec, y[:, :self.n1])
        return self.cos_t * (self.vv * t - 0.5 * self.a0 * t * t - bx)

    def compression_rate(self, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """``d delta / dt`` [m/s]."""
        bv = np.einsum("bi,bi->b", self.bvec, y[:, self.n1:])
        return self.cos_t * (self.vv - self.a0 * t - bv)

    def rhs(self, t: np.ndarray, y: np.ndarray, contact: np.ndarray) -> np.ndarray:
        d = np.where(contact, self.compression(t, y), 0.0)
        f = self.alpha * np.maximum(d, 0.0) ** self.beta
        return np.einsum("bij,bj->bi", self.amat, y) + self.gvec * f[:, None]

    def rk4(self, t: np.ndarray, y: np.ndarray, h: np.ndarray, contact: np.ndarray
            ) -> np.ndarray:
        """One classical Runge-Kutta step of length ``h`` (B,) [s] in a fixed contact state."""
        hc = h[:, None]
        k1 = self.rhs(t, y, contact)
        k2 = self.rhs(t + 0.5 * h, y + 0.5 * hc * k1, contact)
        k3 = self.rhs(t + 0.5 * h, y + 0.5 * hc * k2, contact)
        k4 = self.rhs(t + h, y + hc * k3, contact)
        return y + hc / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)

    def rk4_fine(self, t: np.ndarray, y: np.ndarray, h: np.ndarray, contact: np.ndarray
                 ) -> np.ndarray:
        """``_KINK_SUBSTEPS`` RK4 steps over ``h``: a step ending or starting at a kink.

        The force ``alpha delta^beta`` is not smooth where ``delta = 0``, so RK4's error on a
        step touching it is of order ``h^(beta+1)`` rather than ``h^5``; the sub-steps reduce it.
        """
        hs = h / _KINK_SUBSTEPS
        for i in range(_KINK_SUBSTEPS):
            y = self.rk4(t + i * hs, y, hs, contact)
        return y


class _StepOperator:
    """Classical RK4 steps of fixed length ``h`` for ``y' = A y + g f(delta)``, precomputed.

    The right-hand side is linear but for the scalar tire force ``f = alpha delta^beta`` of
    the compression ``delta = c(t) - w . y`` (``c(t) = cos(theta) (V_v t - a_0 t^2 / 2)``,
    ``w`` the gear point's row times ``cos(theta)``). Each stage state of one RK4 step is
    therefore a linear map of the step's start ``y`` and the earlier stages' forces
    ``f_1 .. f_{i-1}``: with these maps formed once per sample (the stage formulas of
    :meth:`_Batch.rk4` applied to a basis), a step is one product ``R y`` giving the end
    state's linear part and the four stages' ``w . Y_i``, four scalar force evaluations, and
    ``y_1 = M y + U f``. That is the same polynomial in ``h A`` as :meth:`_Batch.rk4` (equal to
    rounding) in a fraction of its array operations, which for batches of tens to hundreds of
    samples are what the time goes into.

    The tire coefficient ``alpha`` (0 for a sample in the air) is folded into the force
    columns, so the stage forces are carried as ``delta^beta``; :meth:`set_contact` updates the
    samples whose contact state changes.

    Attributes
    ----------
    rows : ndarray (ns, ns + 5, B)
        ``R = [M; w Y_1; w Y_2; w Y_3; w Y_4; w_v]`` on ``y``, column-major over ``y``:
        ``M`` the end state's linear part, ``w Y_i`` the stage compressions' linear parts,
        ``w_v`` the compression rate's.
    forces : ndarray (ns, 4, B)
        ``alpha U``: the end state per unit ``delta_i^beta`` of each stage (0 in the air).
    coupling : list of ndarray
        ``alpha w Y_i`` per unit ``delta_j^beta`` of the earlier stages, (i - 1, B) for stages
        i = 2, 3, 4 [m].

    """

    #: Stage times as fractions of the step.
    NODES = (0.0, 0.5, 0.5, 1.0)

    def __init__(self, eq: _Batch, h: np.ndarray, contact: np.ndarray) -> None:
        amat, gvec, bvec, cos_t = eq.amat, eq.gvec, eq.bvec, eq.cos_t
        self.eq, self.h = eq, h
        b, ns, _ = amat.shape
        n1 = bvec.shape[1]
        hc = h[:, None, None]
        y1 = np.zeros((b, ns, ns + 4))
        y1[:, :, :ns] = np.eye(ns)

        def slope(y: np.ndarray, i: int) -> np.ndarray:  # K_i = A Y_i + g e_{f_i}
            k = np.matmul(amat, y)
            k[:, :, ns + i] += gvec
            return k

        k1 = slope(y1, 0)
        y2 = y1 + 0.5 * hc * k1
        k2 = slope(y2, 1)
        y3 = y1 + 0.5 * hc * k2
        k3 = slope(y3, 2)
        y4 = y1 + hc * k3
        k4 = slope(y4, 3)
        end = y1 + hc / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
        w = np.zeros((b, ns))
        w[:, :n1] = bvec * cos_t[:, None]
        wv = np.zeros((b, ns))
        wv[:, n1:] = bvec * cos_t[:, None]
        stage = [np.einsum("bi,bij->bj", w, yi) for yi in (y1, y2, y3, y4)]  # (B, ns + 4)
        rows = np.concatenate([end[:, :, :ns]] + [st[:, None, :ns] for st in stage]
                              + [wv[:, None, :]], axis=1)  # (B, ns + 5, ns)
        # component-major: the products below are a multiply and a sum over the few columns
        # with the batch contiguous, far cheaper than a stacked matmul or einsum of these sizes
        self.rows = np.ascontiguousarray(np.transpose(rows, (2, 1, 0)))  # (ns, ns + 5, B)
        self._unit_forces = np.ascontiguousarray(np.transpose(end[:, :, ns:], (1, 2, 0)))
        self._unit_coupling = [np.ascontiguousarray(stage[i][:, ns:ns + i].T) for i in (1, 2, 3)]
        self.alpha = eq.alpha
        self.forces = np.empty_like(self._unit_forces)  # (ns, 4, B)
        self.coupling = [np.empty_like(c) for c in self._unit_coupling]
        self.ns = ns
        self._work = np.empty(b)
        self.set_contact(np.arange(b), contact)

    def set_contact(self, idx: np.ndarray, contact: np.ndarray) -> None:
        """Set the contact state of samples ``idx`` (``contact`` for the whole batch)."""
        gain = np.where(contact[idx], self.alpha[idx], 0.0)
        self.forces[:, :, idx] = self._unit_forces[:, :, idx] * gain
        for c, unit in zip(self.coupling, self._unit_coupling, strict=True):
            c[:, idx] = unit[:, idx] * gain

    def offsets(self, first: int, count: int) -> np.ndarray:
        """Stage compressions' time terms and the rate's of steps ``first .. first+count-1``.

        Returns ``c(t_i)`` at the four stages [m] and ``cos(theta) (V_v - a_0 t)`` at the
        step's start [m/s] (step ``k`` begins at ``k h``), shape (count, 5, B).
        """
        eq, h = self.eq, self.h
        steps = np.arange(first, first + count, dtype=float)
        ts = (steps[:, None, None] + np.array(self.NODES)[None, :, None]) * h  # (c, 4, B)
        out = np.empty((count, 5, h.size))
        out[:, :4] = eq.cos_t * (eq.vv * ts - 0.5 * eq.a0 * ts * ts)
        out[:, 4] = eq.cos_t * (eq.vv - eq.a0 * (steps[:, None] * h))
        return out

    def project(self, y: np.ndarray) -> np.ndarray:
        """``R y`` (ns + 5, B) of states ``y`` (ns, B).

        The end state's linear part, the four stage compressions' and the compression rate's.
        """
        return np.add.reduce(self.rows * y[:, None, :], axis=0)

    def step(self, z: np.ndarray, delta: np.ndarray, beta: np.ndarray,
             p: np.ndarray) -> np.ndarray:
        """End state (ns, B) of the step from ``z = R y`` and the stage offsets ``delta``.

        ``delta`` (>= 4, B) holds ``c(t_i) - w Y_i(y)`` in its first rows (the stage
        compressions without the forces' share) and ``p`` (4, B) is a work array for the
        stages' ``delta_i^beta``.
        """
        mx, pw, red = np.maximum, np.power, np.add.reduce
        s2, s3, s4 = self.coupling
        w = self._work
        pw(mx(delta[0], 0.0, out=w), beta, out=p[0])
        pw(mx(delta[1] - s2[0] * p[0], 0.0, out=w), beta, out=p[1])
        pw(mx(delta[2] - red(s3 * p[:2], axis=0), 0.0, out=w), beta, out=p[2])
        pw(mx(delta[3] - red(s4 * p[:3], axis=0), 0.0, out=w), beta, out=p[3])
        return z[:self.ns] + red(self.forces * p, axis=1)


def _integrate_batched(mg: np.ndarray, om: np.ndarray, zeta: np.ndarray, bvec: np.ndarray,
                       alpha: np.ndarray, beta: np.ndarray, vv: np.ndarray, a0: np.ndarray,
                       cos_t: np.ndarray, duration: np.ndarray, k_out: int
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """All samples together: classical RK4 with a common step, contact states by masks.

    Time runs in the outer loop, the samples are the leading axis of every array. The step is
    common in the time normalized by each sample's duration: ``m_sub`` steps per output
    interval, ``m_sub`` the smallest for which ``h * omega_max <= _H_OMEGA`` holds for the
    fastest sample (``omega_max`` the highest frequency of the system linearized on the tire at
    twice the rigid-mass compression). A step in which a sample's tire leaves the ground or
    touches it again is redone in two parts meeting at the crossing (the root of the cubic
    Hermite interpolant of the compression through the trial step), so that, as in the
    reference, no step straddles the kink of the tire law. The peak compression of a step whose
    compression rate turns from positive to negative is the maximum of that interpolant. The
    steps clear of a kink are :class:`_StepOperator`'s (the RK4 step as precomputed linear maps,
    the states kept component-major); the first step and the parts of a switching step are
    :meth:`_Batch.rk4_fine`'s.

    Returns the output times (B, k), coordinates (B, n+1, k), compressions (B, k), the peak
    compressions (B,) and the number of right-hand-side evaluations (per sample, summed).
    """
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
    eq = _Batch(amat, gvec, bvec, alpha, beta, vv, a0, cos_t)

    # the common step: highest frequency on the tire, linearized at twice the rigid compression
    d_ref = 2.0 * np.array([tire_deflection_energy(mg[s, 0, 0], vv[s], alpha[s], beta[s])
                            for s in range(b)])
    k_tire = alpha * beta * d_ref ** (beta - 1.0) * cos_t**2
    kmat = np.zeros((b, n1, n1))
    kmat[:, np.arange(n1), np.arange(n1)] = kk
    kmat += k_tire[:, None, None] * np.einsum("bi,bj->bij", bvec, bvec)
    w2 = np.linalg.eigvals(minv @ kmat).real.max(axis=1)
    om_max = np.sqrt(np.maximum(w2, 0.0))
    m_sub = max(1, int(np.ceil(np.max(duration * om_max) / ((k_out - 1) * _H_OMEGA))))
    n_steps = (k_out - 1) * m_sub
    h = duration / n_steps

    t_out = np.linspace(0.0, 1.0, k_out)[None, :] * duration[:, None]
    x_out = np.zeros((b, n1, k_out))
    d_out = np.zeros((b, k_out))
    ns = 2 * n1
    y = np.zeros((ns, b))  # states component-major, as the step operator takes them
    contact = np.ones(b, dtype=bool)  # delta = 0 and growing at touchdown
    op = _StepOperator(eq, h, contact)
    sign = np.where(contact, 1.0, -1.0)  # a switch is sign * delta turning negative
    t = np.zeros(b)
    d0 = np.zeros(b)
    m0 = eq.compression_rate(t, y.T)
    dmax = np.zeros(b)
    nfev = 0
    fwork = np.empty((4, b))
    block = 16  # steps per block of stage offsets (small work arrays)

    z = op.project(y)
    off = np.zeros((5, b))  # c(t) - (R y)[ns:] at the step's start (set for k >= 1)
    rising = m0 > 0.0
    x_hist = np.zeros((k_out, n1, b))  # outputs batch-last, transposed at the end
    d_hist = np.zeros((k_out, b))
    for k in range(n_steps):
        if k % block == 0:
            cst = op.offsets(k, min(block, n_steps - k) + 1)
        if k == 0:  # touchdown: the kink at the start of the first step
            y1 = np.ascontiguousarray(eq.rk4_fine(t, y.T, h, contact).T)
            nfev += 4 * _KINK_SUBSTEPS * b
        else:
            y1 = op.step(z, off, beta, fwork)
            nfev += 4 * b
        z1 = op.project(y1)
        off1 = cst[k % block + 1] - z1[ns:]
        d1 = off1[0]
        signed = sign * d1
        switch = None
        if signed.min() < 0.0:
            switch = signed < 0.0
            idx = np.flatnonzero(switch)
            part = eq.sub(idx)
            # crossing of the trial step (Hermite through its ends), then the two parts
            coef = _hermite(d0[idx], m0[idx], d1[idx], off1[4, idx], h[idx])
            side = np.where(contact[idx], 1.0, -1.0)

            def gap(s: np.ndarray, coef: tuple = coef, side: np.ndarray = side) -> np.ndarray:
                a3, a2, a1, a0_ = coef
                return side * (((a3 * s + a2) * s + a1) * s + a0_)

            frac = _bisect(gap, idx.size)
            t = k * h
            ha = frac * h[idx]
            ya = part.rk4_fine(t[idx], y[:, idx].T, ha, contact[idx])
            contact[idx] = ~contact[idx]
            op.set_contact(idx, contact)
            sign[idx] = -sign[idx]
            y1[:, idx] = part.rk4_fine(t[idx] + ha, ya, h[idx] - ha, contact[idx]).T
            nfev += 8 * _KINK_SUBSTEPS * idx.size
            z1 = op.project(y1)
            off1 = cst[k % block + 1] - z1[ns:]
            d1 = off1[0]
            dmax[idx] = np.maximum(dmax[idx], part.compression(t[idx] + ha, ya))
        m1 = off1[4]
        # a peak of the compression inside the step: its rate turns from positive to
        # non-positive in contact (not across a switch: the tire left the ground there)
        rising1 = m1 > 0.0
        peak = rising > rising1
        if peak.any():
            peak &= contact if switch is None else contact & ~switch
            idx = np.flatnonzero(peak)
            a3, a2, a1, a0_ = _hermite(d0[idx], m0[idx], d1[idx], m1[idx], h[idx])
            frac = _bisect(lambda s, a3=a3, a2=a2, a1=a1: (3.0 * a3 * s + 2.0 * a2) * s + a1,
                           idx.size)
            dmax[idx] = np.maximum(dmax[idx], ((a3 * frac + a2) * frac + a1) * frac + a0_)
        np.maximum(dmax, d1, out=dmax)
        y, d0, m0, z, off, rising = y1, d1, m1, z1, off1, rising1
        if (k + 1) % m_sub == 0:
            j = (k + 1) // m_sub
            x_hist[j] = y[:n1]
            d_hist[j] = d1
    x_out[:] = np.transpose(x_hist, (2, 1, 0))
    d_out[:] = d_hist.T
    return t_out, x_out, d_out, dmax, nfev


# -- the landing case of a structural model ------------------------------------------------------


@dataclass(frozen=True)
class LandingCase:
    """A landing analysis of a structural model: the result and the derived histories.

    Attributes
    ----------
    result : LandingResult
        The modal time histories.
    tip_deflection : ndarray (B, k)
        Elastic tip deflection increment [m].
    gear_mass : ndarray (B,)
        Unsprung mass [kg]. sprung_mass : ndarray (B,) the sprung mass in heave [kg].

    """

    result: LandingResult
    tip_deflection: np.ndarray
    gear_mass: np.ndarray
    sprung_mass: np.ndarray


def landing_of_model(model: StructuralModel, params: Mapping[str, Any],
                     options: Mapping[str, Any],
                     modes: Any = None, n_out: int = 601, batched: bool | None = None,
                     keep_stress: bool = True, rtol: float = _RTOL) -> LandingCase:
    """Run the landing case of ``[landing]`` on a structural model (B samples).

    The half airplane (half the trim's gross weight) lands on one main gear at
    ``landing.gear_station``; the wing keeps ``options["landing_modes"]`` modes (default 1, the
    paper's first bending mode) with damping ratio ``options["structural_damping"]``.

    Parameters
    ----------
    model : StructuralModel
        The wing (B samples).
    params : Mapping[str, ndarray]
        Parameters by dotted key [SI].
    options : Mapping[str, Any]
        The problem's options.
    modes : ModalResult, optional
        Precomputed modes.
    n_out : int
        Output times.
    batched, keep_stress : bool
        As in :func:`landing_response`.
    rtol : float
        Relative tolerance of the per-sample reference path [-].

    Returns
    -------
    LandingCase

    """
    n = int(options["landing_modes"])
    basis = modal_basis(model, n, modes)
    b = model.batch
    unsprung = batch_param("landing.unsprung_weight", params["landing.unsprung_weight"], b,
                           positive=True) / G0
    half = half_airplane_mass(model, params, options)
    sprung = half - unsprung
    if np.any(sprung <= 0):
        raise DomainError("the unsprung mass exceeds half the airplane's mass",
                          quantity="landing.unsprung_weight")
    res = landing_response(
        mass=sprung, unsprung_mass=unsprung, sink_velocity=params["landing.sink_velocity"],
        tire_alpha=params["landing.tire_alpha"], tire_beta=params["landing.tire_beta"],
        duration=params["landing.duration"], lift_factor=params["landing.lift_factor"],
        strut_inclination=params["landing.strut_inclination"],
        horizontal_velocity=params["landing.horizontal_velocity"],
        damping=float(options["structural_damping"]), omega=basis.omega,
        coupling=basis.coupling, gear_shape=basis.at_station(params["landing.gear_station"]),
        stress=basis.stress, n_out=n_out, batched=batched, keep_stress=keep_stress,
        rtol=rtol)
    tip = np.einsum("bn,bnk->bk", basis.tip, res.modal)
    return LandingCase(result=res, tip_deflection=tip, gear_mass=unsprung, sprung_mass=sprung)


@register_analysis("landing", responses={"stress_landing": "Pa", "landing_tire_force": "N",
                                         "landing_tire_deflection": "m"})
def landing_analysis(ctx: AnalysisContext) -> dict[str, np.ndarray]:
    """Landing impact of ``[landing]``: maximum wing stress, tire force and deflection."""
    case = landing_of_model(ctx.model, ctx.params, ctx.options,
                            modes=ctx.modes(int(ctx.options["landing_modes"])),
                            keep_stress="landing" in ctx.keep)
    ctx.store["landing"] = case
    return {"stress_landing": case.result.max_stress,
            "landing_tire_force": case.result.max_tire_force,
            "landing_tire_deflection": case.result.max_tire_deflection}
