"""Taxiing: the airplane rolling at constant speed over a runway profile on its main and nose gear.

Model (paper Tables 1 and 3; docs/loads.md)
--------------------------------------------------------------
A half-airplane model: one wing with its main gear, and the share of the nose gear that the
caller passes (half of it for a symmetric airplane). Generalized coordinates:

* the rigid heave ``z`` of the sprung mass (airframe share and wing) and, when a pitch inertia is
  given, its pitch ``theta`` (nose up) about the centre of gravity; the wing's modes are not
  coupled inertially to the pitch (the wing's mass centre is taken on the pitch axis);
* ``N`` mass-normalized cantilever modes ``q`` of the wing (Table 1: N = 5) with modal damping
  ratio ``lambda_j`` (Table 1: 0.025, read as a fraction of critical damping);
* the vertical displacement ``y_i`` of each gear's unsprung mass ``m_i``.

Each gear is a tire spring ``k_t`` between the runway and the unsprung mass, and an oleo between
the unsprung mass and the airframe. The oleo is the paper's "nonlinear spring with static value
F_s" and "limiting Coulomb friction F": about the static state its spring force stays at ``F_s``
(the paper gives no stroke law, so its incremental stiffness is zero) and the friction holds the
strut locked while the force it must transmit differs from ``F_s`` by less than ``F``; beyond that
the strut slides against the friction force ``F``. The tire carries ``F_s + m_i g`` statically and
leaves the ground when its force would become negative. The main gear sits at the wing's gear
station (mode values ``phi_g``); the nose gear at ``gear_distance`` ahead of it on the airframe.

Everything is written in increments about the static equilibrium on the ground; the stress is the
stress of the wing's elastic increment (the 1 g ground stress is not included; docs/loads.md).
The runway elevation under the nose gear is ``r(v t)`` and under the main gear
``r(v t - gear_distance)``: the nose reaches the feature at ``t = 0``.

Time integration: the trapezoidal rule (Newmark's average acceleration) with the fixed step of the
paper, ``Delta t = 0.002 s``, second order and unconditionally stable. While the oleos are locked
and the tires on the ground the system is linear: it is then solved exactly in that scheme by a
diagonalized recursion (``scipy.signal.lfilter`` per eigenvalue), which is fast. If the locked
solution needs more than the friction limit in an oleo, or a negative tire force, the sample is
integrated step by step with the oleo friction and the tire lift-off as force unknowns of each
step (a projected Gauss-Seidel solve of four scalars; the stick condition and the contact
condition are enforced at the end of the step, which is first order at the switches). Both give
the same answer while the oleos stay locked (tested).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzywing.analysis._dynamics import (
    StressRecovery,
    batch_param,
    batch_size,
    half_airplane_mass,
    linear_recursion,
    max_stress,
    modal_basis,
    modal_data,
    stress_history,
)
from fuzzywing.analysis._taxi_batched import batched_locked_taxi
from fuzzywing.analysis.registry import AnalysisContext, register_analysis
from fuzzywing.analysis.runway import runway_from_problem
from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import StructuralModel
from fuzzywing.units import G0

__all__ = [
    "GearData",
    "TaxiCase",
    "TaxiResult",
    "default_taxi_duration",
    "taxi_analysis",
    "taxi_of_model",
    "taxi_response",
]

#: Longest settling time added after the gears have crossed the profile [s]: one period of the
#: slowest mode on the tires, but not more than this.
MAX_SETTLE = 30.0
#: Relative slack of the friction and contact checks of the locked solution.
_CHECK_TOL = 1e-9
#: Projected Gauss-Seidel sweeps per step of the nonlinear integration, and their tolerance [N].
_PGS_SWEEPS = 50
_PGS_TOL = 1e-6
#: Time samples per stress evaluation (bounds the work array of the structural model's stress).
_STRESS_CHUNK = 2000
#: Memory-bounded maximum-stress search: every ``_LEAN_COARSE``-th step gives a lower bound,
#: then at most ``_LEAN_CANDIDATES`` times per sample are evaluated exactly per round.
_LEAN_COARSE = 16
_LEAN_CANDIDATES = 1024
#: Below this many modal-history values (B x N x steps; 40 MB) the histories are kept and
#: searched directly (one simulation per sample instead of two).
_LEAN_STORE = 5_000_000
#: Smallest batch solved by the batched locked path (its time loop costs about 3 us per step
#: whatever the batch, the per-sample recursions about 1 ms per sample).
BATCHED_MIN = 8


@dataclass(frozen=True)
class GearData:
    """One landing gear of the taxi model (arrays (B,) or scalars, SI).

    Attributes
    ----------
    mass : unsprung mass [kg], > 0.
    tire_stiffness : tire spring ``k_t`` [N/m], > 0.
    static_force : static oleo force ``F_s`` [N], >= 0.
    friction : limiting Coulomb friction ``F`` of the oleo [N], >= 0.

    """

    mass: float | np.ndarray
    tire_stiffness: float | np.ndarray
    static_force: float | np.ndarray
    friction: float | np.ndarray


@dataclass(frozen=True)
class TaxiResult:
    """Time histories of a taxi run (batch axis first, SI units).

    Attributes
    ----------
    t : ndarray, shape (k,)
        Times [s], ``k * time_step``.
    runway : ndarray, shape (B, 2, k)
        Runway elevation under the main and nose gear [m].
    tire_force : ndarray, shape (B, 2, k)
        Total tire force of the main and nose gear [N] (static value included, >= 0).
    oleo_force : ndarray, shape (B, 2, k)
        Oleo force increment over ``F_s`` on the unsprung mass (upward positive) [N].
    heave, pitch : ndarray, shape (B, k)
        Rigid heave [m] and pitch [rad] increments (pitch 0 without a pitch inertia).
    modal : ndarray, shape (B, N, k)
        Wing modal coordinates [kg^(1/2) m].
    stress : ndarray, shape (B, k), or None
        Stress magnitude of the wing's elastic increment [Pa]. Without ``keep_stress`` every
        history field (``runway`` to ``stress``) is ``None``.
    max_stress : ndarray, shape (B,)
        Maximum over time [Pa] (the taxi stress of Eq. (7)).
    max_tire_force : ndarray, shape (B, 2)
        Largest tire force of the main and nose gear [N].
    locked : ndarray of bool, shape (B,)
        The oleos stayed locked and both tires on the ground (the fast linear path was exact).
    nit : int
        Steps integrated by the nonlinear path (0 when every sample stayed linear).
    success : bool
        Always true unless the nonlinear step solve failed to converge.
    message : str
        Description of the path taken.

    """

    t: np.ndarray
    runway: np.ndarray | None
    tire_force: np.ndarray | None
    oleo_force: np.ndarray | None
    heave: np.ndarray | None
    pitch: np.ndarray | None
    modal: np.ndarray | None
    stress: np.ndarray | None
    max_stress: np.ndarray
    max_tire_force: np.ndarray
    locked: np.ndarray
    nit: int
    success: bool
    message: str


def default_taxi_duration(speed: float, gear_distance: float, profile_length: float,
                          slowest_omega: float) -> float:
    """Time for both gears to cross the profile plus one period of the slowest mode [s].

    Parameters
    ----------
    speed : float
        Taxi speed [m/s].
    gear_distance : float
        Nose-to-main gear distance [m].
    profile_length : float
        Length of the runway feature [m].
    slowest_omega : float
        Lowest natural frequency of the airplane on its tires [rad/s].

    """
    settle = MAX_SETTLE if slowest_omega <= 0 else min(2.0 * math.pi / slowest_omega, MAX_SETTLE)
    return (gear_distance + profile_length) / speed + settle


def _shared_scalar(name: str, value: float | np.ndarray) -> float:
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.size == 0 or not np.all(np.isfinite(arr)):
        raise DomainError(f"{name} must be finite", quantity=name)
    if np.ptp(arr) > 1e-12 * max(1.0, float(np.abs(arr).max())):
        raise DomainError(f"{name} must be the same for every sample (one time grid)",
                          quantity=name)
    return float(arr[0])


def taxi_response(
    *,
    airframe_mass: float | np.ndarray,
    main: GearData,
    nose: GearData,
    speed: float | np.ndarray,
    gear_distance: float | np.ndarray,
    profile: Callable[[np.ndarray], np.ndarray],
    time_step: float,
    duration: float | None = None,
    profile_length: float | None = None,
    omega: np.ndarray | None = None,
    coupling: np.ndarray | None = None,
    gear_shape: np.ndarray | None = None,
    damping: float | np.ndarray = 0.0,
    pitch_inertia: float | np.ndarray | None = None,
    stress: StressRecovery | None = None,
    gravity: float = G0,
    method: str = "auto",
    keep_stress: bool = True,
    batched: bool | None = None,
) -> TaxiResult:
    """Integrate a taxi run over a runway profile.

    Parameters
    ----------
    airframe_mass : float or ndarray (B,)
        Sprung mass in rigid heave (airframe share + wing, without the unsprung gear masses) [kg].
    main, nose : GearData
        Main gear (on the wing) and nose gear (on the airframe) data.
    speed : float or ndarray (B,)
        Taxi speed [m/s], > 0.
    gear_distance : float or ndarray (B,)
        Distance of the nose gear ahead of the main gear [m], > 0.
    profile : callable
        Runway elevation ``r(x)`` [m] of the ground position ``x`` [m] (vectorized).
    time_step : float
        Fixed step ``Delta t`` [s], > 0 (Table 1: 0.002 s).
    duration : float, optional
        Simulated time [s], > 0; default :func:`default_taxi_duration`.
    profile_length : float, optional
        Length of the runway feature [m] for the default duration (``profile.length`` if the
        profile has one).
    omega, coupling, gear_shape : ndarray (B, N) or (N,), optional
        Wing natural frequencies [rad/s], modal participation in heave ``Phi^T M r``
        [kg^(1/2)], mode values at the main gear [m]. Omitted: a rigid airplane.
    damping : float or ndarray (B,)
        Modal damping ratio of the wing modes [-].
    pitch_inertia : float or ndarray (B,), optional
        Pitch moment of inertia of the sprung mass about its centre of gravity [kg m^2]; the
        centre of gravity is placed so that the static oleo forces balance in moment. Omitted:
        heave only (both gears on the rigid heave).
    stress : StressRecovery, optional
        Stress recovery of the modal coordinates; zero stress if omitted.
    gravity : float
        Acceleration of gravity [m/s^2] (static tire forces).
    method : {"auto", "linear", "stepwise"}
        ``"auto"``: the locked linear solution, with the step-by-step nonlinear integration for
        the samples where it is not admissible; ``"linear"``: the locked solution only (ignores
        friction limits and lift-off); ``"stepwise"``: the nonlinear integration for every sample.
    keep_stress : bool
        Return the time histories. If false, samples are simulated one at a time and only the
        candidate times of an exact bounded search for the maximum stress are kept (see
        :func:`~fuzzywing.analysis._dynamics.max_stress`): the memory no longer grows with the
        batch times the number of steps, and the histories are ``None``.
    batched : bool, optional
        Without ``keep_stress``: solve the locked linear system for the whole batch at once
        (:mod:`fuzzywing.analysis._taxi_batched`, time loop outside, batch inside), handing the
        samples it does not fit to the per-sample path; the result is the same to rounding.
        Default: batched from :data:`BATCHED_MIN` samples on (for fewer, the per-sample
        recursions are faster).

    Returns
    -------
    TaxiResult

    Raises
    ------
    DomainError
        On a non-positive mass, stiffness, speed, distance, time step or duration, a zero natural
        frequency, a runway profile that is not finite, or an unknown ``method``.

    """
    if method not in ("auto", "linear", "stepwise"):
        raise DomainError(f"unknown taxi method {method!r}; available: auto, linear, stepwise",
                          quantity="method")
    n = 0 if omega is None else np.shape(omega)[-1]
    b = batch_size(airframe_mass, speed, gear_distance, damping, pitch_inertia,
                   main.mass, main.tire_stiffness, main.static_force, main.friction,
                   nose.mass, nose.tire_stiffness, nose.static_force, nose.friction,
                   None if omega is None or np.ndim(omega) < 2 else omega)
    mass = batch_param("airframe_mass", airframe_mass, b, positive=True)
    v = batch_param("speed", speed, b, positive=True)
    dist = batch_param("gear_distance", gear_distance, b, positive=True)
    zeta = batch_param("damping", damping, b, nonnegative=True)
    gears = []
    for label, g in (("main", main), ("nose", nose)):
        gears.append((batch_param(f"{label} gear mass", g.mass, b, positive=True),
                      batch_param(f"{label} tire stiffness", g.tire_stiffness, b, positive=True),
                      batch_param(f"{label} static force", g.static_force, b, nonnegative=True),
                      batch_param(f"{label} friction", g.friction, b, nonnegative=True)))
    mg_ = np.stack([gears[0][0], gears[1][0]], axis=1)  # (B, 2)
    kt = np.stack([gears[0][1], gears[1][1]], axis=1)
    fs = np.stack([gears[0][2], gears[1][2]], axis=1)
    fr = np.stack([gears[0][3], gears[1][3]], axis=1)
    h = _shared_scalar("time_step", time_step)
    if h <= 0.0:
        raise DomainError(f"time_step must be > 0, got {h:g}", quantity="time_step")
    if n:
        om = modal_data("omega", omega, b, n, positive=True)
        cp = modal_data("coupling", np.zeros(n) if coupling is None else coupling, b, n)
        phi = modal_data("gear_shape", np.zeros(n) if gear_shape is None else gear_shape, b, n)
    else:
        om = cp = phi = np.zeros((b, 0))
    if np.any(np.einsum("bi,bi->b", cp, cp) >= mass):
        raise DomainError("airframe_mass must exceed the wing's modal participation sum(L_i^2)",
                          quantity="airframe_mass")
    pitched = pitch_inertia is not None
    ip = batch_param("pitch_inertia", pitch_inertia, b, positive=True) if pitched else None

    # -- the airframe DOFs: heave, (pitch), modes ----------------------------------------------
    na = 1 + int(pitched) + n
    iq = 1 + int(pitched)  # first modal DOF
    ma = np.zeros((b, na, na))
    ma[:, 0, 0] = mass
    ma[:, 0, iq:] = cp
    ma[:, iq:, 0] = cp
    ma[:, iq:, iq:] = np.eye(n)
    ka = np.zeros((b, na, na))
    ca = np.zeros((b, na, na))
    idx = np.arange(iq, na)
    ka[:, idx, idx] = om**2
    ca[:, idx, idx] = 2.0 * zeta[:, None] * om
    # attachment vectors c_i: vertical displacement of the gear attachment points
    c = np.zeros((b, 2, na))
    c[:, :, 0] = 1.0
    c[:, 0, iq:] = phi
    if pitched:
        assert ip is not None
        ma[:, 1, 1] = ip
        tot = fs[:, 0] + fs[:, 1]
        # moment balance of the static oleo forces about the centre of gravity
        with np.errstate(invalid="ignore", divide="ignore"):
            arm_main = np.where(tot > 0, dist * fs[:, 1] / tot, 0.5 * dist)
        c[:, 0, 1] = -arm_main            # main gear aft of the c.g.: moves down when nose up
        c[:, 1, 1] = dist - arm_main      # nose gear ahead of the c.g.

    # -- time grid and runway input --------------------------------------------------------------
    length = profile_length if profile_length is not None else getattr(profile, "length", None)
    if duration is None:
        if length is None:
            raise DomainError("duration or profile_length is needed", quantity="duration")
        w_min = _slowest_locked_frequency(ma, ka, mg_, kt, c)
        duration = default_taxi_duration(float(v.min()), float(dist.max()), float(length), w_min)
    dur = _shared_scalar("duration", duration)
    if dur <= 0.0:
        raise DomainError(f"duration must be > 0, got {dur:g}", quantity="duration")
    k_steps = int(math.ceil(dur / h - 1e-9))
    t = h * np.arange(k_steps + 1)

    def runway(sl: slice) -> np.ndarray:
        x_nose = v[sl, None] * t[None, :]
        rr = np.stack([np.asarray(profile(x_nose - dist[sl, None]), dtype=float),
                       np.asarray(profile(x_nose), dtype=float)], axis=1)  # (b', 2, k)
        if rr.shape != (x_nose.shape[0], 2, t.size) or not np.all(np.isfinite(rr)):
            raise DomainError("the runway profile must return finite elevations of the shape "
                              "of x", quantity="runway profile")
        return rr

    t0 = fs + mg_ * gravity  # static tire forces

    def simulate(sidx: int, r_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool,
                                                         bool, bool]:
        """(airframe states, tire, oleo, locked, stepped, converged) of sample ``sidx``."""
        if method != "stepwise":
            res = _locked_path(ma[sidx], ca[sidx], ka[sidx], mg_[sidx], kt[sidx], c[sidx], r_s, h)
            if res is not None:
                x_s, acc = res
                ft = kt[sidx][:, None] * (r_s - np.einsum("in,nk->ik", c[sidx], x_s))
                fo = mg_[sidx][:, None] * np.einsum("in,nk->ik", c[sidx], acc) - ft
                tire_s = t0[sidx][:, None] + ft
                ok = (np.all(np.abs(fo) <= fr[sidx][:, None] * (1 + _CHECK_TOL) + _CHECK_TOL)
                      and np.all(tire_s >= -_CHECK_TOL * t0[sidx][:, None]))
                if ok or method == "linear":
                    return x_s, tire_s, fo, bool(ok), False, True
        sl = slice(sidx, sidx + 1)
        xs, ts, os_, conv = _stepwise_path(ma[sl], ca[sl], ka[sl], mg_[sl], kt[sl], fr[sl],
                                           t0[sl], c[sl], r_s[None], h)
        # a sample is 'locked' only if its oleos never slid and its tires never left
        lk = bool(np.all(np.abs(os_[0]) < fr[sidx][:, None] * (1 - 1e-9))
                  and np.all(ts[0] > 0.0))
        return xs[0], ts[0], os_[0], lk, True, conv

    locked = np.ones(b, dtype=bool)
    stepped = np.zeros(b, dtype=bool)
    success = True
    peak_tire = np.zeros((b, 2))
    sig: np.ndarray | None = None
    r_all = xa = tire = oleo = None
    if keep_stress or stress is None or n == 0:
        r_all = runway(slice(None))
        xa = np.zeros((b, na, t.size))
        tire = np.zeros((b, 2, t.size))
        oleo = np.zeros((b, 2, t.size))
        for sidx in range(b):
            xa[sidx], tire[sidx], oleo[sidx], locked[sidx], stepped[sidx], conv = \
                simulate(sidx, r_all[sidx])
            success = success and conv
        peak_tire = tire.max(axis=2)
        q = xa[:, iq:, :]
        if stress is None or n == 0:
            sig = np.zeros((b, t.size))
            peak = np.zeros(b)
        else:
            sig = np.concatenate([stress_history(stress, q[:, :, i:i + _STRESS_CHUNK])
                                  for i in range(0, t.size, _STRESS_CHUNK)], axis=1)
            peak = sig.max(axis=1)
    elif (method != "stepwise" and callable(stress)
          and (b >= BATCHED_MIN if batched is None else batched)):
        peak, peak_tire, locked, stepped, success = batched_locked_taxi(
            ma=ma, ca=ca, ka=ka, mg_=mg_, kt=kt, fr=fr, t0=t0, c=c, iq=iq, h=h, t=t, v=v,
            dist=dist, profile=profile, stress=stress, simulate=simulate, method=method)
    elif b * n * t.size <= _LEAN_STORE:
        # small enough to keep the modal histories: one simulation, bounded search on them
        q_all = np.zeros((b, n, t.size))
        for sidx in range(b):
            x_s, tire_s, _, locked[sidx], stepped[sidx], conv = simulate(
                sidx, runway(slice(sidx, sidx + 1))[0])
            success = success and conv
            peak_tire[sidx] = tire_s.max(axis=1)
            q_all[sidx] = x_s[iq:]
        peak = max_stress(stress, q_all)
    else:
        peak, success = _lean_max_stress(simulate, runway, stress, b, n, iq, t.size, locked,
                                         stepped, peak_tire)
    nit = k_steps if np.any(stepped) else 0
    need = stepped
    path = "stepwise" if method == "stepwise" else (
        f"linear; stepwise for {int(need.sum())} of {b}" if np.any(need) else "linear")
    if xa is None:
        return TaxiResult(t=t, runway=None, tire_force=None, oleo_force=None, heave=None,
                          pitch=None, modal=None, stress=None, max_stress=peak,
                          max_tire_force=peak_tire, locked=locked, nit=nit, success=success,
                          message=path if success else path + "; step solve did not converge")
    assert tire is not None and oleo is not None
    return TaxiResult(t=t, runway=r_all, tire_force=tire, oleo_force=oleo, heave=xa[:, 0, :],
                      pitch=xa[:, 1, :] if pitched else np.zeros((b, t.size)), modal=xa[:, iq:, :],
                      stress=sig, max_stress=peak, max_tire_force=peak_tire, locked=locked,
                      nit=nit, success=success,
                      message=path if success else path + "; step solve did not converge")


def _lean_max_stress(simulate: Callable[..., tuple], runway: Callable[[slice], np.ndarray],
                     stress: Callable[[np.ndarray], np.ndarray] | np.ndarray, b: int, n: int,
                     iq: int, k: int, locked: np.ndarray, stepped: np.ndarray,
                     peak_tire: np.ndarray) -> tuple[np.ndarray, bool]:
    """Exact maximum stress over the run, keeping few times per sample (fills the flags).

    Returns the maximum stress (B,) [Pa] and whether every step solve converged.

    1. Every ``_LEAN_COARSE``-th step of each sample, evaluated in one batch, gives a lower
       bound ``LB`` and a direction ``d`` (the state where it is reached, ``s(d) = LB``).
    2. Re-simulated, each sample gets the seminorm bound
       ``U(t) = min(sum_i |q_i| s(phi_i), |a| s(d) + sum_i |q_i - a d_i| s(phi_i))``; only times
       with ``U > LB`` can beat it, and the highest ``_LEAN_CANDIDATES`` of them are evaluated.
    3. A sample with candidates left over (rare) has its whole history evaluated in chunks.
    """
    per_mode = stress_history(stress, np.broadcast_to(np.eye(n), (b, n, n)).copy())  # (B, n)
    coarse_idx = np.arange(0, k, _LEAN_COARSE)
    coarse = np.zeros((b, n, coarse_idx.size))
    converged = True
    for sidx in range(b):
        x_s, tire_s, _, locked[sidx], stepped[sidx], conv = simulate(sidx, runway(
            slice(sidx, sidx + 1))[0])
        converged = converged and conv
        peak_tire[sidx] = tire_s.max(axis=1)
        coarse[sidx] = x_s[iq:, coarse_idx]
    vals = _chunked_stress(stress, coarse)
    lower = vals.max(axis=1)
    d = coarse[np.arange(b), :, np.argmax(vals, axis=1)]  # (B, n)
    cand = np.zeros((b, n, _LEAN_CANDIDATES))
    left = np.full(b, -np.inf)
    for sidx in range(b):
        q_s = simulate(sidx, runway(slice(sidx, sidx + 1))[0])[0][iq:]
        bound = per_mode[sidx] @ np.abs(q_s)
        dd = float(d[sidx] @ d[sidx])
        if dd > 0.0:
            a_s = (d[sidx] @ q_s) / dd
            bound = np.minimum(bound, np.abs(a_s) * lower[sidx]
                               + per_mode[sidx] @ np.abs(q_s - np.outer(d[sidx], a_s)))
        live = np.flatnonzero(bound > lower[sidx] * (1.0 + 1e-12))
        if live.size > _LEAN_CANDIDATES:
            order = live[np.argsort(-bound[live])]
            live, left[sidx] = order[:_LEAN_CANDIDATES], bound[order[_LEAN_CANDIDATES]]
        cand[sidx, :, :live.size] = q_s[:, live]
    peak = np.maximum(lower, _chunked_stress(stress, cand).max(axis=1))
    rest = np.flatnonzero(left > peak * (1.0 + 1e-12))
    if rest.size:
        hist = {int(sidx): simulate(int(sidx), runway(slice(sidx, sidx + 1))[0])[0][iq:]
                for sidx in rest}
        for start in range(0, k, _LEAN_CANDIDATES):
            chunk = np.zeros((b, n, min(_LEAN_CANDIDATES, k - start)))
            for sidx, q_s in hist.items():
                chunk[sidx] = q_s[:, start:start + chunk.shape[2]]
            peak[rest] = np.maximum(peak[rest], stress_history(stress, chunk).max(axis=1)[rest])
    return peak, converged


def _chunked_stress(stress: Any, q: np.ndarray, chunk: int = 256) -> np.ndarray:
    """``stress_history`` over ``q`` (B, n, k) in time chunks (bounds the model's work arrays)."""
    return np.concatenate([stress_history(stress, q[:, :, i:i + chunk])
                           for i in range(0, q.shape[2], chunk)], axis=1)


def _slowest_locked_frequency(ma: np.ndarray, ka: np.ndarray, mg_: np.ndarray, kt: np.ndarray,
                              c: np.ndarray) -> float:
    """Lowest natural frequency over the batch of the locked airplane on its tires [rad/s]."""
    m_l = ma + np.einsum("bi,bin,bim->bnm", mg_, c, c)
    k_l = ka + np.einsum("bi,bin,bim->bnm", kt, c, c)
    lam = np.linalg.eigvals(np.linalg.solve(m_l, k_l)).real
    return float(np.sqrt(np.clip(lam.min(), 0.0, None)))


def _trapezoid(m: np.ndarray, cmat: np.ndarray, k: np.ndarray, inp: np.ndarray, h: float
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Trapezoidal-rule matrices of ``m x'' + c x' + k x = inp u``.

    Returns ``(Ad, Bh, E)`` with ``s_{k+1} = Ad s_k + Bh (u_k + u_{k+1})`` for the state
    ``s = (x, x')`` and ``E = (I - h A / 2)^-1`` (used for extra step forces).
    """
    n = m.shape[-1]
    minv = np.linalg.inv(m)
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -minv @ k
    a[n:, n:] = -minv @ cmat
    bu = np.zeros((2 * n, inp.shape[1]))
    bu[n:] = minv @ inp
    e = np.linalg.inv(np.eye(2 * n) - 0.5 * h * a)
    return e @ (np.eye(2 * n) + 0.5 * h * a), e @ (0.5 * h * bu), e


def _locked_path(ma: np.ndarray, ca: np.ndarray, ka: np.ndarray, mg_: np.ndarray, kt: np.ndarray,
                 c: np.ndarray, r: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray] | None:
    """Solve the locked linear system by the trapezoidal rule (``None`` if defective)."""
    m_l = ma + np.einsum("i,in,im->nm", mg_, c, c)
    k_l = ka + np.einsum("i,in,im->nm", kt, c, c)
    inp = (c * kt[:, None]).T  # (na, 2): tire spring forces k_i r_i at the attachments
    ad, bh, _ = _trapezoid(m_l, ca, k_l, inp, h)
    s = linear_recursion(ad, bh, bh, r)
    if s is None:
        return None
    na = ma.shape[0]
    x, xd = s[:na], s[na:]
    minv = np.linalg.inv(m_l)
    acc = (minv @ inp) @ r - (minv @ ca) @ xd - (minv @ k_l) @ x
    return x, acc


def _stepwise_path(ma: np.ndarray, ca: np.ndarray, ka: np.ndarray, mg_: np.ndarray,
                   kt: np.ndarray, fr: np.ndarray, t0: np.ndarray, c: np.ndarray, r: np.ndarray,
                   h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
    """Step-by-step integration with oleo friction and tire lift-off, vectorized over samples.

    The full system has the airframe DOFs and the two unsprung masses ``y_i``; the tire springs
    are in the linear part; the unknown step forces ``lam = (f_o1, f_o2, p_1, p_2)`` are the oleo
    forces on the unsprung masses (reaction ``-c_i f_oi`` on the airframe) and the tire
    corrections that cancel a pulling tire.
    """
    bs, na = ma.shape[0], ma.shape[1]
    nf = na + 2
    kst = r.shape[2]
    ad = np.zeros((bs, 2 * nf, 2 * nf))
    bh = np.zeros((bs, 2 * nf, 2))
    hmat = np.zeros((bs, 2 * nf, 4))
    for s in range(bs):
        m = np.zeros((nf, nf))
        m[:na, :na] = ma[s]
        m[na, na], m[na + 1, na + 1] = mg_[s]
        k = np.zeros((nf, nf))
        k[:na, :na] = ka[s]
        k[na, na], k[na + 1, na + 1] = kt[s]
        cm = np.zeros((nf, nf))
        cm[:na, :na] = ca[s]
        inp = np.zeros((nf, 2))
        inp[na, 0], inp[na + 1, 1] = kt[s]
        g = np.zeros((nf, 4))  # generalized directions of (f_o1, f_o2, p1, p2)
        for i in range(2):
            g[:na, i] = -c[s, i]
            g[na + i, i] = 1.0
            g[na + i, 2 + i] = 1.0
        ad[s], bh[s], e = _trapezoid(m, cm, k, inp, h)
        bg = np.zeros((2 * nf, 4))
        bg[nf:] = np.linalg.solve(m, g)
        hmat[s] = e @ (h * bg)  # the step forces act with full weight over the step
    # outputs o = (v_rel1, v_rel2, y1, y2) of the state
    obs = np.zeros((bs, 4, 2 * nf))
    for i in range(2):
        obs[:, i, nf + na + i] = 1.0
        obs[:, i, nf:nf + na] = -c[:, i]
        obs[:, 2 + i, na + i] = 1.0
    w = np.einsum("bos,bsl->bol", obs, hmat)  # (bs, 4, 4)
    xs = np.zeros((bs, na, kst))
    tire = np.zeros((bs, 2, kst))
    oleo = np.zeros((bs, 2, kst))
    converged = True
    for s in range(bs):
        ok = _step_one(ad[s], bh[s], hmat[s], obs[s], w[s], kt[s], fr[s], t0[s], r[s], na,
                       xs[s], tire[s], oleo[s])
        converged = converged and ok
    return xs, tire, oleo, converged


def _step_one(ad: np.ndarray, bh: np.ndarray, hmat: np.ndarray, obs: np.ndarray, w: np.ndarray,
              kt: np.ndarray, fr: np.ndarray, t0: np.ndarray, r: np.ndarray, na: int,
              xs: np.ndarray, tire: np.ndarray, oleo: np.ndarray) -> bool:
    """Step one sample through the run; fills ``xs``, ``tire``, ``oleo`` in place.

    The four step forces are solved by projected Gauss-Seidel in plain floats (four unknowns:
    array calls would cost more than the arithmetic).
    """
    kst = r.shape[1]
    st = np.zeros(ad.shape[0])
    tire[:, 0] = t0
    wl = w.tolist()
    k1, k2 = float(kt[0]), float(kt[1])
    f1, f2 = float(fr[0]), float(fr[1])
    s1, s2 = float(t0[0]), float(t0[1])
    lam = [0.0, 0.0, 0.0, 0.0]
    drive = bh @ (r[:, :-1] + r[:, 1:])  # (2nf, k-1)
    ok = True
    for kk in range(kst - 1):
        pred = ad @ st + drive[:, kk]
        o = (obs @ pred).tolist()
        r1, r2 = float(r[0, kk + 1]), float(r[1, kk + 1])
        for _sweep in range(_PGS_SWEEPS):
            change = 0.0
            for i, lim in ((0, f1), (1, f2)):  # oleo i: stick (v_rel = 0) within the limit
                row = wl[i]
                rest = o[i] + sum(row[j] * lam[j] for j in range(4) if j != i)
                new = min(max(-rest / row[i], -lim), lim)
                change = max(change, abs(new - lam[i]) / (1.0 + abs(new)))
                lam[i] = new
            for i, (kt_i, st_i, r_i) in enumerate(((k1, s1, r1), (k2, s2, r2))):
                jj, row = 2 + i, wl[2 + i]  # tire i: total force >= 0, correction >= 0
                y_rest = o[2 + i] + sum(row[j] * lam[j] for j in range(4) if j != jj)
                force = st_i + kt_i * (r_i - y_rest)
                new = max(0.0, -force / (1.0 - kt_i * row[jj]))
                change = max(change, abs(new - lam[jj]) / (1.0 + abs(new)))
                lam[jj] = new
            if change <= _PGS_TOL:
                break
        else:
            ok = False
        st = pred + hmat @ np.array(lam)
        xs[:, kk + 1] = st[:na]
        tire[0, kk + 1] = s1 + k1 * (r1 - st[na]) + lam[2]
        tire[1, kk + 1] = s2 + k2 * (r2 - st[na + 1]) + lam[3]
        oleo[0, kk + 1], oleo[1, kk + 1] = lam[0], lam[1]
    return ok


# -- the taxi case of a structural model -------------------------------------------------------


@dataclass(frozen=True)
class TaxiCase:
    """A taxi analysis of a structural model: the result and derived histories.

    Attributes
    ----------
    result : TaxiResult
        The time histories.
    tip_deflection : ndarray (B, k) or None
        Elastic tip deflection increment [m] (``None`` without the histories).
    profile : RunwayProfile
        The runway that was rolled over.

    """

    result: TaxiResult
    tip_deflection: np.ndarray | None
    profile: Any


def taxi_of_model(model: StructuralModel, params: Mapping[str, Any],
                  options: Mapping[str, Any],
                  modes: Any = None, method: str = "auto", keep_stress: bool = True) -> TaxiCase:
    """Run the taxi case of ``[taxi]`` on a structural model (B samples).

    Half-airplane model: the sprung mass is half of ``taxi.airplane_weight`` (Table 3's
    ``M_3g``) when the problem states it, else half the trim's gross weight, less the unsprung
    masses; the pitch inertia is half of ``taxi.pitch_inertia`` when stated (Table 3's ``M_4``),
    else the airplane only heaves. The main gear is on the wing at ``landing.gear_station``; the
    nose gear enters with half its mass, stiffness, static force and friction. The wing keeps
    ``options["taxi_modes"]`` modes (Table 1: 5) with damping ratio ``taxi.damping``.

    Parameters
    ----------
    model : StructuralModel
        The wing (B samples).
    params : Mapping[str, ndarray]
        Parameters by dotted key [SI].
    options : Mapping[str, Any]
        The problem's options (``runway_profile`` and ``runway.*``).
    modes : ModalResult, optional
        Precomputed modes.
    method : str
        See :func:`taxi_response`.
    keep_stress : bool
        Keep the stress history (see :func:`taxi_response`).

    Returns
    -------
    TaxiCase

    """
    b = model.batch

    def get(key: str, **kw: bool) -> np.ndarray:
        return batch_param(key, params[key], b, **kw)

    n = options["taxi_modes"]
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise DomainError(f"taxi_modes must be a whole number >= 1, found {n!r}",
                          quantity="taxi_modes")
    basis = modal_basis(model, n, modes)
    m1 = get("taxi.main_gear_weight", positive=True) / G0
    m2 = 0.5 * get("taxi.nose_gear_weight", positive=True) / G0
    if "taxi.airplane_weight" in params:
        half = 0.5 * get("taxi.airplane_weight", positive=True) / G0
    else:
        half = half_airplane_mass(model, params, options)
    sprung = half - m1 - m2
    if np.any(sprung <= 0):
        raise DomainError("the gear masses exceed half the airplane's mass",
                          quantity="taxi.main_gear_weight")
    pitch = 0.5 * get("taxi.pitch_inertia", positive=True) if "taxi.pitch_inertia" in params \
        else None
    profile = runway_from_problem(params, options)
    duration = None
    if "taxi.duration" in params:
        duration = float(get("taxi.duration", positive=True).max())
    main = GearData(m1, params["taxi.main_tire_stiffness"], params["taxi.main_static_force"],
                    params["taxi.main_friction"])
    nose = GearData(m2, 0.5 * np.asarray(params["taxi.nose_tire_stiffness"], float),
                    0.5 * np.asarray(params["taxi.nose_static_force"], float),
                    0.5 * np.asarray(params["taxi.nose_friction"], float))
    res = taxi_response(
        airframe_mass=sprung, main=main, nose=nose, speed=params["taxi.speed"],
        gear_distance=params["taxi.gear_distance"], profile=profile,
        time_step=params["taxi.time_step"], duration=duration, omega=basis.omega,
        coupling=basis.coupling, gear_shape=basis.at_station(params["landing.gear_station"]),
        damping=params["taxi.damping"], pitch_inertia=pitch, stress=basis.stress, method=method,
        keep_stress=keep_stress)
    tip = None if res.modal is None else np.einsum("bn,bnk->bk", basis.tip, res.modal)
    return TaxiCase(result=res, tip_deflection=tip, profile=profile)


@register_analysis("taxiing", responses={"stress_taxi": "Pa", "taxi_tire_force": "N",
                                         "taxi_locked": "dimensionless"})
def taxi_analysis(ctx: AnalysisContext) -> dict[str, np.ndarray]:
    """Taxiing over the runway of ``[options].runway_profile``: maximum wing stress."""
    n = int(ctx.options["taxi_modes"])
    case = taxi_of_model(ctx.model, ctx.params, ctx.options, modes=ctx.modes(n),
                         keep_stress="taxiing" in ctx.keep)
    ctx.store["taxiing"] = case
    return {"stress_taxi": case.result.max_stress,
            "taxi_tire_force": case.result.max_tire_force[:, 0],
            "taxi_locked": case.result.locked}
