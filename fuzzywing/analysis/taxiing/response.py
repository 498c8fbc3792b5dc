"""The taxi run of a batch: the locked solution, and the nonlinear integration where it fails.

One path for every batch size, a batch of one included: the locked linear solution of the
whole batch (:func:`~fuzzywing.analysis.taxiing.locked_path.locked_run`, batch axis inside,
time loop outside), and for each sample where it is not admissible (an oleo would have to
pass more than its friction limit, or a tire would pull) the step-by-step nonlinear
integration (:func:`~fuzzywing.analysis.taxiing.stepwise.stepwise_run`), decided per sample.
Every sample runs over its own duration; nothing a sample returns depends on the other
samples of its batch.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fuzzywing.analysis._dynamics import StressRecovery, stress_history
from fuzzywing.analysis.taxiing.locked_path import LockedRun, locked_run
from fuzzywing.analysis.taxiing.peaks import Candidates, mode_stress, seminorm_bound
from fuzzywing.analysis.taxiing.road import runway_at
from fuzzywing.analysis.taxiing.stepwise import StepwiseRun, stepwise_run
from fuzzywing.analysis.taxiing.system import (
    MIN_WAVELENGTH_STEPS,
    GearData,
    TaxiSystem,
    assemble,
)
from fuzzywing.exceptions import DomainError
from fuzzywing.units import G0

__all__ = ["TaxiResult", "taxi_response"]

#: Time samples per stress evaluation of a history (bounds the structural model's work array).
_STRESS_CHUNK = 2000


@dataclass(frozen=True)
class TaxiResult:
    """Time histories of a taxi run (batch axis first, SI units).

    Attributes
    ----------
    t : ndarray, shape (k,)
        Times [s], ``k * time_step``, up to the batch's longest run.
    steps : ndarray of int, shape (B,)
        Steps of each sample's own run (its duration over the time step, rounded up); its
        histories hold NaN after ``t[steps]``.
    runway : ndarray, shape (B, 2, k)
        Runway elevation under the main and nose gear [m].
    tire_force : ndarray, shape (B, 2, k)
        Total tire force of the main and nose gear [N] (static value included, >= 0).
    oleo_force : ndarray, shape (B, 2, k)
        Oleo force increment over ``F_s`` on the unsprung mass (upward positive) [N]: the
        friction force, less the air spring's increment ``g(s)`` where the struts have one.
    heave, pitch : ndarray, shape (B, k)
        Rigid heave [m] and pitch [rad] increments (pitch 0 without a pitch inertia).
    modal : ndarray, shape (B, N, k)
        Wing modal coordinates [kg^(1/2) m].
    stress : ndarray, shape (B, k), or None
        Stress magnitude of the wing's elastic increment [Pa]. Without ``keep_stress`` every
        history field (``runway`` to ``stress``) is ``None``.
    max_stress : ndarray, shape (B,)
        Maximum over the sample's run [Pa] (the taxi stress of Eq. (7)).
    max_tire_force : ndarray, shape (B, 2)
        Largest tire force of the main and nose gear [N] (of a sample integrated in
        sub-steps, over every sub-step: above the largest of its history, which is kept at
        the time step).
    locked : ndarray of bool, shape (B,)
        The oleos stayed locked and both tires on the ground (the linear solution was exact).
    nit : int
        Most steps integrated by the nonlinear path in one sample, sub-steps counted (0 when
        every sample stayed linear).
    success : bool
        Always true unless the nonlinear step solve failed to converge.
    message : str
        Description of the path taken.

    """

    t: np.ndarray
    steps: np.ndarray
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


def taxi_response(
    *,
    airframe_mass: float | np.ndarray,
    main: GearData,
    nose: GearData,
    speed: float | np.ndarray,
    gear_distance: float | np.ndarray,
    profile: Callable[[np.ndarray], np.ndarray],
    time_step: float,
    duration: float | np.ndarray | None = None,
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
) -> TaxiResult:
    """Integrate a taxi run over a runway profile.

    Parameters
    ----------
    airframe_mass : float or ndarray (B,)
        Sprung mass in rigid heave (airframe share + wing, without the unsprung gear masses) [kg].
    main, nose : GearData
        Main gear (on the wing) and nose gear (on the airframe) data; with ``gas_length`` and
        ``exponent`` the oleo has an air spring (:mod:`~fuzzywing.analysis.taxiing.oleo`).
    speed : float or ndarray (B,)
        Taxi speed [m/s], > 0.
    gear_distance : float or ndarray (B,)
        Distance of the nose gear ahead of the main gear [m], > 0.
    profile : callable
        Runway elevation ``r(x)`` [m] of the ground position ``x`` [m] (vectorized).
    time_step : float
        Fixed step ``Delta t`` [s], > 0 (Table 1: 0.002 s), the same for every sample.
    duration : float or ndarray (B,), optional
        Simulated time of each sample [s], > 0; default :func:`default_taxi_duration` of the
        sample's own speed, gear distance and slowest locked frequency.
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
        A sample whose locked step matrix is not safely diagonalizable is integrated step by
        step whatever the method.
    keep_stress : bool
        Return the time histories: the locked samples are then stepped through every chunk
        from the same checkpoints as without them (:mod:`~fuzzywing.analysis.taxiing.
        locked_path`), so the maxima agree to rounding. If false, only the steps an exact
        bounded search needs are visited, the histories are ``None`` and the memory does not
        grow with the batch times the number of steps.

    Returns
    -------
    TaxiResult

    Raises
    ------
    DomainError
        On a non-positive mass, stiffness, speed, distance, time step or duration, a zero natural
        frequency, a runway profile that is not finite, a time step that does not resolve the
        profile's shortest wavelength (:data:`~fuzzywing.analysis.taxiing.system.
        MIN_WAVELENGTH_STEPS`), an air spring given without its exponent, an unknown
        ``method``, or a step-by-step run that breaks its energy balance or whose states are
        not finite (:mod:`~fuzzywing.analysis.taxiing.guard`) or whose sub-steps would exceed
        the step limit (:func:`~fuzzywing.analysis.taxiing.stepwise.stepwise_run`).

    """
    if method not in ("auto", "linear", "stepwise"):
        raise DomainError(f"unknown taxi method {method!r}; available: auto, linear, stepwise",
                          quantity="method")
    length = profile_length if profile_length is not None else getattr(profile, "length", None)
    system = assemble(airframe_mass=airframe_mass, main=main, nose=nose, speed=speed,
                      gear_distance=gear_distance, time_step=time_step, duration=duration,
                      profile_length=length, omega=omega, coupling=coupling,
                      gear_shape=gear_shape, damping=damping, pitch_inertia=pitch_inertia,
                      gravity=gravity)
    _check_resolution(profile, system)
    b, na, n, iq = system.b, system.na, system.n, system.iq
    steps = system.steps
    t = system.h * np.arange(int(steps.max()) + 1)

    # -- the locked solution of the batch, then the samples it does not fit -----------------
    locked = np.zeros(b, dtype=bool)
    run: LockedRun | None = None
    fallback = np.ones(b, dtype=bool)
    peak_tire = np.zeros((b, 2))
    if method != "stepwise":
        run = locked_run(system, profile, stress, keep_stress)
        locked = run.admissible.copy()
        peak_tire = run.max_tire_force.copy()
        fallback = ~run.good | (~run.admissible if method == "auto" else False)
    stepped: dict[int, StepwiseRun] = {}
    for i in np.flatnonzero(fallback).tolist():
        r_i = runway_at(profile, system.v[i:i + 1], system.dist[i:i + 1], t[:steps[i] + 1])[0]
        stepped[i] = res = stepwise_run(system, i, r_i, profile)
        locked[i] = res.locked
        peak_tire[i] = res.max_tire
    success = all(res.converged for res in stepped.values())
    nit = max((int(steps[i]) * res.sub for i, res in stepped.items()), default=0)
    path = "stepwise" if method == "stepwise" else (
        f"linear; stepwise for {len(stepped)} of {b}" if stepped else "linear")
    fine = [res.sub for res in stepped.values() if res.sub > 1]
    if fine:  # tires off the ground with an unresolved wheel hop (stepwise.substeps)
        path += f"; {len(fine)} in up to {max(fine)} sub-steps per step"
    message = path if success else path + "; step solve did not converge"

    if not keep_stress:
        peak = np.zeros(b)
        if stress is not None and n > 0:
            peak = _peak_without_histories(stress, b, n, iq, run, stepped, fallback)
        return TaxiResult(t=t, steps=steps, runway=None, tire_force=None, oleo_force=None,
                          heave=None, pitch=None, modal=None, stress=None, max_stress=peak,
                          max_tire_force=peak_tire, locked=locked, nit=nit, success=success,
                          message=message)

    # -- the histories: NaN after each sample's own end --------------------------------------
    k = t.size
    inside = np.arange(k)[None, :] <= steps[:, None]  # (B, k)
    xa = np.full((b, na, k), np.nan)
    tire = np.full((b, 2, k), np.nan)
    oleo = np.full((b, 2, k), np.nan)
    if run is not None and run.outputs is not None:
        out = run.outputs
        xa[:] = out[:, :na]
        tire[:] = system.t0[:, :, None] + out[:, na:na + 2]
        oleo[:] = out[:, na + 2:na + 4]
    for i, res in stepped.items():
        xa[i], tire[i], oleo[i] = np.nan, np.nan, np.nan
        xa[i, :, :res.x.shape[1]] = res.x
        tire[i, :, :res.x.shape[1]] = res.tire
        oleo[i, :, :res.x.shape[1]] = res.oleo
    r_all = np.where(inside[:, None, :], runway_at(profile, system.v, system.dist, t), np.nan)
    sig = np.zeros((b, k))
    if stress is not None and n > 0:
        q0 = np.where(inside[:, None, :], xa[:, iq:], 0.0)  # zero states after the end
        sig = np.concatenate([stress_history(stress, q0[:, :, i:i + _STRESS_CHUNK])
                              for i in range(0, k, _STRESS_CHUNK)], axis=1)
    peak = np.where(inside, sig, -np.inf).max(axis=1)
    sig = np.where(inside, sig, np.nan)
    return TaxiResult(t=t, steps=steps, runway=r_all, tire_force=tire, oleo_force=oleo,
                      heave=xa[:, 0], pitch=xa[:, 1] if system.pitched else np.where(
                          inside, 0.0, np.nan), modal=xa[:, iq:], stress=sig,
                      max_stress=peak, max_tire_force=peak_tire, locked=locked, nit=nit,
                      success=success, message=message)


def _check_resolution(profile: Callable[[np.ndarray], np.ndarray], system: TaxiSystem) -> None:
    """Refuse a time step too long for the runway's shortest wavelength at a sample's speed.

    A profile that states its ``shortest_wavelength`` (:mod:`fuzzywing.analysis.runway`: a
    1-cosine bump's length, the stochastic profile's shortest harmonic) must be crossed in at
    least :data:`MIN_WAVELENGTH_STEPS` steps.
    """
    wave = getattr(profile, "shortest_wavelength", None)
    if wave is None:
        return
    per = float(wave) / (system.v * system.h)
    if np.any(per < MIN_WAVELENGTH_STEPS * (1.0 - 1e-9)):  # the slack: rounding of the ratio
        k = int(np.argmin(per))
        raise DomainError(f"the runway's shortest wavelength ({float(wave):.4g} m) is crossed "
                          f"in {per[k]:.3g} time steps of {system.h:g} s at {system.v[k]:.4g} "
                          f"m/s (sample {k}), fewer than the {MIN_WAVELENGTH_STEPS} that "
                          f"resolve it (MIN_WAVELENGTH_STEPS); expected a time step of at most "
                          f"{float(wave) / (MIN_WAVELENGTH_STEPS * system.v[k]):.3g} s",
                          quantity="time_step")


def _peak_without_histories(stress: StressRecovery, b: int, n: int, iq: int,
                            run: LockedRun | None, stepped: dict[int, StepwiseRun],
                            fallback: np.ndarray) -> np.ndarray:
    """Exact maximum stress (B,) [Pa] of the locked run's candidates and the stepped samples.

    A stepped sample's history gives its own lower bound (the exact stress at its time of
    largest seminorm bound) and candidates (the times whose tight bound about that state
    exceeds it); its locked candidates are dropped.
    """
    if run is not None:
        cands, lower = run.candidates, run.lower.copy()
        cands.drop(fallback)
    else:
        cands, lower = Candidates(b, n), np.zeros(b)
    if stepped:
        per_mode = mode_stress(stress, b, n)
        probe = np.zeros((b, n, 1))
        hist = {i: res.x[iq:] for i, res in stepped.items()}
        for i, q_i in hist.items():
            probe[i, :, 0] = q_i[:, np.argmax(per_mode[i] @ np.abs(q_i))]
        s_probe = stress_history(stress, probe)[:, 0]
        for i, q_i in hist.items():
            lower[i] = s_probe[i]
            bound = seminorm_bound(q_i[None], per_mode[i:i + 1], probe[i:i + 1, :, 0],
                                   s_probe[i:i + 1])[0]
            sel = bound > s_probe[i] * (1.0 + 1e-12)
            cands.add(np.full(int(sel.sum()), i), q_i[:, sel].T, bound[sel])
    return cands.peak(stress, lower)
