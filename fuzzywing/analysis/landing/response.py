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

The samples are integrated by classical RK4 on fixed steps, each sample on its own grid
(:mod:`fuzzywing.analysis.landing.integrator`); contact and lift-off are located inside the
steps, so the integrator never steps across the kink of the tire law, and the maximum
compression is located by the cubic interpolant of the step in which the compression turns.
The stress is the wing's stress of the elastic increment ``Phi dq`` (the 1 g flight stress
before touchdown is not included; see docs/loads.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fuzzywing.analysis._dynamics import (
    StressRecovery,
    batch_param,
    batch_size,
    gear_modal_data,
    rigid_modal_mass,
    stress_history,
)
from fuzzywing.analysis._numerics import max_stress as _max_stress
from fuzzywing.analysis.landing.integrator import integrate, steps_per_output
from fuzzywing.exceptions import DomainError
from fuzzywing.units import G0

__all__ = ["LandingResult", "landing_response", "tire_deflection_energy"]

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
        Maximum tire compression [m], located inside the integration steps.
    max_tire_force : ndarray, shape (B,)
        ``alpha * max_tire_deflection**beta * cos(theta)`` [N].
    ground_distance : ndarray, shape (B, k)
        Distance rolled since touchdown at the horizontal velocity [m].
    nfev : int
        Right-hand-side evaluations over all samples.
    success : bool
        Every history is finite.
    message : str
        What failed, or ``"ok"``.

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


def tire_deflection_energy(mass: float | np.ndarray, sink_velocity: float | np.ndarray,
                           alpha: float | np.ndarray, beta: float | np.ndarray
                           ) -> float | np.ndarray:
    r"""Maximum tire compression of a rigid mass with lift = weight, by the energy balance.

    The kinetic energy of the descent is stored in the tire:
    ``m V^2 / 2 = alpha delta^(beta+1) / (beta+1)``, so

    .. math:: \delta_{max} = \left(\frac{(\beta+1) m V_v^2}{2\alpha}\right)^{1/(\beta+1)}.

    Parameters
    ----------
    mass : float or ndarray
        Mass [kg].
    sink_velocity : float or ndarray
        Sink velocity [m/s].
    alpha : float or ndarray
        Tire coefficient [N / m^beta].
    beta : float or ndarray
        Tire exponent [-].

    Returns
    -------
    float or ndarray
        Maximum compression [m] (an array for array input).

    """
    return ((beta + 1.0) * mass * sink_velocity**2 / (2.0 * alpha)) ** (1.0 / (beta + 1.0))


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
    keep_stress : bool
        Form the stress history. Without it, ``stress`` is empty (B, 0) and the maximum stress of
        a callable recovery is found by the exact bounded search of
        :func:`~fuzzywing.analysis._numerics.max_stress` (the same value from few evaluations).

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
    om, cp, phi = gear_modal_data(omega, coupling, gear_shape, b)
    mg = rigid_modal_mass(m, cp)
    bvec = np.concatenate([np.ones((b, 1)), phi], axis=1)
    mg = mg + mu[:, None, None] * np.einsum("bi,bj->bij", bvec, bvec)
    if n_out < 2:
        raise DomainError("n_out must be at least 2", quantity="n_out")

    cos_t = np.cos(theta)
    rigid = np.asarray(tire_deflection_energy(mg[:, 0, 0], vv, alpha, beta))
    m_sub = steps_per_output(mg, om, bvec, alpha, beta, cos_t, dur, rigid, n_out)
    run = integrate(mg, om, zeta, bvec, alpha, beta, vv, (lf - 1.0) * gravity, cos_t, dur,
                    m_sub, n_out)
    t_all, x_all, d_all, dmax = run.t, run.x, run.compression, run.max_compression
    ok = bool(np.all(np.isfinite(x_all)) and np.all(np.isfinite(dmax)))
    message = "ok" if ok else "the integration produced non-finite values"
    k_out = n_out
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
        nfev=run.nfev, success=ok, message=message)
