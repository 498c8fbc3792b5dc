"""The nonlinear taxi run, step by step: sliding oleos and tire lift-off.

When the locked solution needs more than the friction limit in an oleo, or a negative tire
force, the sample is integrated step by step with the full system: the airframe DOFs and the
two unsprung masses ``y_i``, the tire springs in the linear part, and per step four force
unknowns ``lam = (f_o1, f_o2, p_1, p_2)``: the oleo forces on the unsprung masses (reaction
``-c_i f_oi`` on the airframe), bounded by the friction ``F_i`` (stick: zero relative
velocity within the limit; slip: the limit), and the tire corrections that cancel a pulling
tire (contact: total force >= 0). They are solved by projected Gauss-Seidel at the end of each
trapezoidal step (:mod:`~fuzzywing.analysis.taxiing.stepwise_loops`); the stick condition is
first order at the stick-slip switches. While the oleos stay locked this gives the locked
solution (tested).

With air springs in the struts (:mod:`~fuzzywing.analysis.taxiing.oleo`) their linearised
stiffness ``k`` joins the linear part on the stroke ``s_i = y_i - c_i . x`` and the nonlinear
remainder ``rho_i = g(s_i) - k s_i`` of each strut is two more unknowns of the step, each
solved exactly for the others' current values (safeguarded Newton) in the same sweeps; the
remainder enters with the trapezoidal weights (half at each end of the step), so that a strut
that never sticks (no friction) is integrated by the trapezoidal rule of the nonlinear system.
The friction force is then the difference between the transmitted force and ``F_s + g(s)``.

The tire corrections: trapezoidal weights
-----------------------------------------
The tire spring ``k_t`` is in the linear part, whose trapezoidal rule takes the mean of its
forces at the step's two ends. Its correction ``p`` enters the same way, half at each end
(:data:`TIRE_WEIGHT`), so that the total tire force ``F = max(0, t0 + k_t (r - y))`` is
integrated by the trapezoidal rule of the nonlinear system. Entered with full weight at the
step's end (the scheme before: ``TIRE_WEIGHT = 1``), the correction cancels the spring at the
end only, and a tire in the air keeps the residual ``(F_lin,k - F_lin,k+1) / 2`` of the
spring's mean force, ``k_t h / 2`` times its rate: a negative damper. For a mass ``m`` on the
tire in the air (``omega^2 = k_t / m``, ``a = omega h``) a weight ``theta`` at the end and
``1 - theta`` at the start give, with ``p_j = k_t y_j`` cancelling the spring at both ends,
``v_{k+1} - v_k = omega^2 h (theta - 1/2) (y_{k+1} - y_k)`` and ``y_{k+1} - y_k = h (v_k +
v_{k+1}) / 2``, so ``v_{k+1} = G v_k`` with

``G = (1 + c / 2) / (1 - c / 2)``, ``c = (theta - 1/2) a^2``.

At ``theta = 1``, ``|G| = (1 + a^2 / 4) / |1 - a^2 / 4| > 1`` at every step size: the former
scheme was unstable in the air whatever the step (2 % growth per step at ``a = 0.2``, a rate
``omega^2 h / 2`` per second for small ``a``), and its contact solve divided by ``1 - k_t w =
(1 - a^2 / 4) / (1 + a^2 / 4)`` (``w`` the tire's deflection per unit correction), which is
negative beyond ``a = 2``: a tire in compression then got a correction, and the run pulled on
its tires (Example 2 with its tires read as N/mm, ``a`` = 5.5 and 7.8: -8.7e6 N after 0.06 s,
NaN after 5.9 s, though no tire leaves the ground). At ``theta = 1/2``, ``G = 1``: the free
flight is exact (the trapezoidal rule of a constant force), on the ground the rule is the
linear one (``|lambda| = 1``), and the contact solve's divisor is ``1 / (1 + tau b) > 0`` for
any step (``tau = h^2 k_t / 4``, ``b`` the diagonal entry of ``(M + h C / 2 + h^2 K'' /
4)^-1`` with ``K''`` the stiffness without that tire, positive; by the Sherman-Morrison
formula; ``1 / (1 + a^2 / 4)`` for the unsprung mass of a friction oleo, tested): no step
size is unstable.

What the trapezoidal rule cannot do is resolve a kink inside a step: the step in which a tire
leaves the ground integrates the kinked law by the trapezoidal quadrature, which for the
convex ``F`` over a compression change ``Delta d`` overshoots by at most ``k_t Delta d^2 / 8``
(the step from ``F_k = k_t |Delta d| / 2`` to zero), at most ``a^2 / 4`` of the unsprung mass's
kinetic energy ``m v^2 / 2`` with ``|Delta d| = |v| h``; landing takes a like amount out.
Unresolved (Example 2's tires read as N/mm have ``a`` = 5.5 and 7.8 at 0.002 s) that is no
approximation at all, so a sample whose tire leaves the ground is integrated in :func:`substeps`
sub-steps per time step, enough to resolve the wheel hop (:func:`hop_frequency`) in
:data:`MIN_HOP_STEPS` steps per period: ``a <= 2 pi / 20``, a switch error of at most 2.5 %
of the unsprung mass's kinetic energy, and the trapezoidal rule's frequency error ``a^2 / 12 =
0.8 %`` (the resolution :data:`~fuzzywing.analysis.taxiing.system.MIN_WAVELENGTH_STEPS` asks
of the runway). The histories are kept at the time step, the largest tire forces of every
sub-step. A sample whose tires stay on the ground keeps the time step: the trapezoidal rule
runs an unresolved wheel hop stably at its warped frequency ``(2 / h) atan(a / 2)`` (a test of
the air spring relies on it), and the airframe follows the struts' forces (Example 2 with its
tires read as N/mm: 481.8 psi at 0.002 s, 485.0 +- 0.2 psi at 0.0005 to 0.000125 s). The
energy balance of every run is checked (:mod:`~fuzzywing.analysis.taxiing.guard`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from fuzzywing.analysis.taxiing.guard import EnergyWatch, refusal
from fuzzywing.analysis.taxiing.road import runway_at
from fuzzywing.analysis.taxiing.stepwise_loops import (
    PGS_SWEEPS,
    PGS_TOL,
    LoopResult,
    StepMatrices,
    step_air,
    step_friction,
)
from fuzzywing.analysis.taxiing.system import (
    TaxiSystem,
    free_strut_matrices,
    trapezoid,
)
from fuzzywing.exceptions import DomainError
from fuzzywing.schema import MAX_TAXI_STEPS

__all__ = ["MIN_HOP_STEPS", "PGS_SWEEPS", "PGS_TOL", "TIRE_WEIGHT", "StepwiseRun",
           "hop_frequency", "step_matrices", "stepwise_run", "substeps"]

#: Weight of a tire correction at its step's end (``1 - TIRE_WEIGHT`` at the start): 1/2, the
#: trapezoidal weights of the tire spring it corrects (see the module notes; 1 is the former
#: scheme, unstable in the air at every step size).
TIRE_WEIGHT = 0.5
#: Fewest steps per period of the wheel hop in a run in which a tire leaves the ground.
MIN_HOP_STEPS = 20


class StepwiseRun:
    """Histories of one sample integrated step by step (its own ``k + 1`` times).

    Attributes
    ----------
    x : ndarray (n_a, k+1)
        Airframe DOFs (heave [m], pitch [rad], modal coordinates [kg^(1/2) m]).
    tire : ndarray (2, k+1)
        Total tire forces of the main and nose gear [N].
    oleo : ndarray (2, k+1)
        Oleo force increments on the unsprung masses [N].
    locked : bool
        The oleos never slid and the tires never left the ground.
    converged : bool
        Every step's force solve converged.
    max_tire : ndarray (2,)
        Largest total tire forces of the main and nose gear over every (sub-)step [N].
    sub : int
        Sub-steps per time step (1 unless a tire left the ground with an unresolved wheel
        hop, :func:`substeps`).
    worst : float
        Largest excess of the run's energy over its start and input, over the most it has had
        [-] (negative or small: :mod:`~fuzzywing.analysis.taxiing.guard`).

    """

    def __init__(self, x: np.ndarray, tire: np.ndarray, oleo: np.ndarray, locked: bool,
                 converged: bool, max_tire: np.ndarray | None = None, sub: int = 1,
                 worst: float = 0.0) -> None:
        self.x, self.tire, self.oleo = x, tire, oleo
        self.locked, self.converged = locked, converged
        self.max_tire = tire.max(axis=1) if max_tire is None else max_tire
        self.sub, self.worst = sub, worst


def hop_frequency(system: TaxiSystem, i: int) -> float:
    """The wheel hop of sample ``i`` [rad/s]: the faster gear's ``sqrt((k_t + k) / m)``.

    The unsprung mass ``m`` between its tire ``k_t`` and its strut's linearised air spring
    ``k`` (0 without one), the airframe held: the fastest a tire's compression moves once its
    strut slides or its tire is off the ground (a locked strut adds the airframe's mass).
    """
    kair = system.kair[i] if system.kair is not None else np.zeros(2)
    return float(np.sqrt((system.kt[i] + kair) / system.mg[i]).max())


def substeps(omega: float, h: float) -> int:
    """Sub-steps per time step ``h`` [s] that resolve ``omega`` [rad/s] in MIN_HOP_STEPS.

    The least ``n`` with ``omega h / n <= 2 pi / MIN_HOP_STEPS`` (the ratio's rounding
    forgiven).
    """
    return max(1, math.ceil(omega * h * MIN_HOP_STEPS / (2.0 * math.pi) * (1.0 - 1e-12)))


def stepwise_run(system: TaxiSystem, i: int, r: np.ndarray,
                 profile: Callable[[np.ndarray], np.ndarray] | None = None) -> StepwiseRun:
    """Integrate sample ``i`` of ``system`` over the runway ``r`` (2, k+1) [m] of its run.

    Parameters
    ----------
    system : TaxiSystem
        The batch.
    i : int
        The sample.
    r : ndarray (2, k+1)
        Runway under the main and nose gear at the sample's time steps [m].
    profile : callable, optional
        The runway profile [m] of the ground position [m], for the runway at the sub-steps
        (:func:`substeps`); without it the runway is interpolated linearly between the steps.

    Returns
    -------
    StepwiseRun

    Raises
    ------
    DomainError
        When the run breaks its energy balance or its states are not finite (the guard,
        :mod:`~fuzzywing.analysis.taxiing.guard`; naming ``time_step``), or when its tires
        leave the ground and the sub-steps would exceed MAX_TAXI_STEPS (naming ``duration``).

    """
    omega = hop_frequency(system, i)
    sub = substeps(omega, system.h)
    run = _integrate(system, i, r, 1, stop_on_lift=sub > 1)
    if run.stopped:
        steps = r.shape[1] - 1
        if sub * steps > MAX_TAXI_STEPS:
            raise DomainError(
                f"the taxi run of sample {i} lifts a tire off the ground, and resolving its "
                f"wheel hop ({omega:.4g} rad/s) in {MIN_HOP_STEPS} steps per period needs "
                f"{sub} sub-steps per time step of {system.h:g} s, {sub * steps:,} steps over "
                f"its {steps * system.h:.4g} s, more than the limit of {MAX_TAXI_STEPS:,}. "
                f"Likely fix: a shorter taxi.duration, or softer tires (taxi_tire_stiffness)",
                quantity="duration")
        run = _integrate(system, i, _fine_runway(system, i, r, sub, profile), sub, False)
    else:
        sub = 1
    if run.failure is not None:
        raise refusal(i, run.failed_at * system.h / sub, run.failure, system.h, sub, omega,
                      MIN_HOP_STEPS)
    # a sample is 'locked' only if its oleos never slid and its tires never left the ground
    slid = run.friction if system.air else run.oleo
    locked = bool(np.all(np.abs(slid) < system.fr[i][:, None] * (1 - 1e-9))
                  and np.all(run.tire > 0.0) and not run.lifted)
    return StepwiseRun(run.x, run.tire, run.oleo, locked, run.converged, run.max_tire, sub,
                       run.worst)


def _fine_runway(system: TaxiSystem, i: int, r: np.ndarray, sub: int,
                 profile: Callable[[np.ndarray], np.ndarray] | None) -> np.ndarray:
    """The runway (2, sub k + 1) [m] at the sub-steps of the run of ``r`` (2, k+1)."""
    fine = np.arange(sub * (r.shape[1] - 1) + 1) / sub  # whole steps exactly at multiples
    if profile is not None:
        return runway_at(profile, system.v[i:i + 1], system.dist[i:i + 1],
                         system.h * fine)[0]
    coarse = np.arange(r.shape[1], dtype=float)
    return np.stack([np.interp(fine, coarse, r[0]), np.interp(fine, coarse, r[1])])


def step_matrices(system: TaxiSystem, i: int, sub: int) -> tuple[StepMatrices, np.ndarray]:
    """The step of sample ``i`` in ``sub`` steps per time step, and its energy's quadratic form.

    Returns the :class:`~fuzzywing.analysis.taxiing.stepwise_loops.StepMatrices` (the air
    springs' ``hr`` and outputs ``s_i`` when the batch has air springs) and ``blockdiag(K',
    M)`` (2 n_f, 2 n_f) of the state, ``K'`` the stiffness without the tire springs
    (:class:`~fuzzywing.analysis.taxiing.guard.EnergyWatch`).
    """
    na, nf = system.na, system.na + 2
    ci = system.c[i]
    m, cm, k, inp = (a[0] for a in free_strut_matrices(system.subset(slice(i, i + 1))))
    g = np.zeros((nf, 4))  # generalized directions of (f_o1, f_o2, p1, p2)
    for j in range(2):
        g[:na, j] = -ci[j]
        g[na + j, j] = 1.0
        g[na + j, 2 + j] = 1.0
    h = system.h / sub
    ad, bh, e = trapezoid(m, cm, k, inp, h)
    bg = np.zeros((2 * nf, 4))
    bg[nf:] = np.linalg.solve(m, g)
    # the oleo forces act with full weight over the step (stick: zero relative velocity at
    # its end); the tire corrections with the tire spring's trapezoidal weights
    weight = np.array([1.0, 1.0, TIRE_WEIGHT, TIRE_WEIGHT])
    hmat = e @ (h * bg * weight)
    hp = e @ (h * (1.0 - TIRE_WEIGHT) * bg[:, 2:])
    k_struct = k.copy()  # the energy's stiffness: without the tire springs
    k_struct[na, na] -= system.kt[i, 0]
    k_struct[na + 1, na + 1] -= system.kt[i, 1]
    quad = np.zeros((2 * nf, 2 * nf))
    quad[:nf, :nf], quad[nf:, nf:] = k_struct, m
    # outputs o = (v_rel1, v_rel2, y1, y2[, s1, s2]) of the state
    obs = np.zeros((6 if system.air else 4, 2 * nf))
    for j in range(2):
        obs[j, nf + na + j] = 1.0
        obs[j, nf:nf + na] = -ci[j]
        obs[2 + j, na + j] = 1.0
    if not system.air:
        return StepMatrices(ad, bh, hmat, hp, obs), quad
    for j in range(2):
        obs[4 + j, na + j] = 1.0
        obs[4 + j, :na] = -ci[j]
    # the remainders rho (compressive: down on the unsprung mass, up on the airframe, the
    # directions -g of the oleo forces) with the trapezoidal weights h/2 at each end
    hr = e @ (-0.5 * h * bg[:, :2])
    return StepMatrices(ad, bh, hmat, hp, obs, hr), quad


def _integrate(system: TaxiSystem, i: int, r: np.ndarray, sub: int,
               stop_on_lift: bool) -> LoopResult:
    """One run of sample ``i`` in ``sub`` steps per time step over ``r`` (2, sub k + 1)."""
    mats, quad = step_matrices(system, i, sub)
    na = system.na
    kt, t0 = [float(v) for v in system.kt[i]], [float(v) for v in system.t0[i]]
    if not system.air:
        return step_friction(mats, system.kt[i], system.fr[i], system.t0[i], r, na, sub,
                             stop_on_lift, EnergyWatch(quad, na, kt, t0))
    assert system.kair is not None and system.gas is not None and system.expo is not None
    gas, expo, fs, kair = system.gas[i], system.expo[i], system.fs[i], system.kair[i]
    gears = [(float(fs[j]), float(kair[j]), float(gas[j]), float(expo[j]))
             if np.isfinite(gas[j]) else None for j in range(2)]
    return step_air(mats, system.kt[i], system.fr[i], system.t0[i], gears, r, na, sub,
                    stop_on_lift, EnergyWatch(quad, na, kt, t0, gears))
