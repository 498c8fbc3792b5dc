"""Equations of motion of the taxi model: input checks, assembly, time grid and runway input.

The half-airplane model of :mod:`fuzzywing.analysis.taxiing` in increments about the static
equilibrium on the ground. The airframe DOFs are the heave ``z``, the pitch ``theta`` (when a
pitch inertia is given) and ``N`` mass-normalized wing modes ``q``; the unsprung masses of the
two gears come in through the attachment vectors ``c_i`` (the vertical displacement of gear
``i``'s attachment point per airframe DOF). With the oleos locked the unsprung mass ``m_i``
moves with its attachment, so the locked system is ``M_l x'' + C x' + K_l x = sum_i c_i k_i
r_i`` with ``M_l = M + sum_i m_i c_i c_i^T`` and ``K_l = K + sum_i k_i c_i c_i^T``.

Every sample has its own simulated time: its duration (given, or :func:`default_taxi_duration`
of its own speed, gear distance and slowest locked frequency) over the shared time step,
rounded up to whole steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from fuzzywing.analysis._dynamics import batch_param, batch_size, gear_modal_data
from fuzzywing.analysis.taxiing.oleo import air_spring_stiffness
from fuzzywing.exceptions import DomainError
from fuzzywing.schema import MAX_TAXI_STEPS
from fuzzywing.units import G0

__all__ = [
    "CHECK_TOL",
    "MAX_SETTLE",
    "MIN_WAVELENGTH_STEPS",
    "GearData",
    "TaxiSystem",
    "assemble",
    "default_taxi_duration",
    "free_strut_matrices",
    "slowest_free_frequency",
    "slowest_locked_frequency",
    "trapezoid",
]

#: Longest settling time added after the gears have crossed the profile [s]: one period of the
#: slowest mode on the tires, but not more than this.
MAX_SETTLE = 30.0
#: Fewest time steps in which a sample may cross the runway profile's shortest wavelength (a
#: 1-cosine bump's length). The trapezoidal rule sees an input of frequency Omega at
#: (2 / h) tan(Omega h / 2), (Omega h)^2 / 12 too high: 0.8 % at 20 steps per wavelength
#: (Omega h = 2 pi / 20); the peak of an oscillator of up to 2 Omega over the bump is then
#: within 1 % (test_taxi_readings.py). The paper's 0.002 s at 2 ft/s crosses a 0.5 ft bump
#: in 125 steps.
MIN_WAVELENGTH_STEPS = 20
#: Relative slack of the friction and contact checks of the locked solution (rounding of the
#: solution, not a physical tolerance).
CHECK_TOL = 1e-9


@dataclass(frozen=True)
class GearData:
    """One landing gear of the taxi model (arrays (B,) or scalars, SI).

    Attributes
    ----------
    mass : unsprung mass [kg], > 0.
    tire_stiffness : tire spring ``k_t`` [N/m], > 0.
    static_force : static oleo force ``F_s`` [N], >= 0.
    friction : limiting Coulomb friction ``F`` of the oleo [N], >= 0.
    gas_length : gas column length ``L0 = V0 / A`` of the oleo's air spring at the static
        position [m], > 0; ``None`` (default): no air spring, the spring force stays at
        ``F_s`` (:mod:`~fuzzywing.analysis.taxiing.oleo`).
    exponent : polytropic exponent ``n`` of the air spring [-], > 0; given with
        ``gas_length`` only.

    """

    mass: float | np.ndarray
    tire_stiffness: float | np.ndarray
    static_force: float | np.ndarray
    friction: float | np.ndarray
    gas_length: float | np.ndarray | None = None
    exponent: float | np.ndarray | None = None


@dataclass(frozen=True)
class TaxiSystem:
    """The assembled taxi model of a batch (batch axis first, SI).

    Attributes
    ----------
    ma, ca, ka : ndarray (B, n_a, n_a)
        Airframe mass [kg, kg m, kg m^2], damping and stiffness matrices of the DOFs (heave,
        pitch if any, modes).
    mg, kt, fs, fr, t0 : ndarray (B, 2)
        Unsprung masses [kg], tire stiffnesses [N/m], static oleo forces [N], oleo friction
        limits [N] and static tire forces ``F_s + m g`` [N] of the main and nose gear.
    c : ndarray (B, 2, n_a)
        Attachment vectors of the main and nose gear [m per unit DOF].
    v, dist : ndarray (B,)
        Taxi speed [m/s] and nose-to-main gear distance [m].
    h : float
        Time step [s] (shared: the histories have one time grid).
    steps : ndarray of int (B,)
        Steps of each sample's own run.
    iq : int
        Index of the first modal DOF (1 without pitch, 2 with).
    pitched : bool
        The pitch DOF is present.
    kair, gas, expo : ndarray (B, 2)
        Air springs of the main and nose oleo: linearised stiffness ``n F_s / L0`` [N/m], gas
        column length ``L0`` [m] and polytropic exponent ``n`` [-] (0, inf and 0 for a gear
        without one: its spring force stays at ``F_s``).
    air : bool
        Some gear of the batch has an air spring (the nonlinear integration then includes it;
        the locked solution is the same either way, since a locked strut keeps its static
        stroke).

    """

    ma: np.ndarray
    ca: np.ndarray
    ka: np.ndarray
    mg: np.ndarray
    kt: np.ndarray
    fs: np.ndarray
    fr: np.ndarray
    t0: np.ndarray
    c: np.ndarray
    v: np.ndarray
    dist: np.ndarray
    h: float
    steps: np.ndarray
    iq: int
    pitched: bool
    kair: np.ndarray | None = None
    gas: np.ndarray | None = None
    expo: np.ndarray | None = None
    air: bool = False

    @property
    def b(self) -> int:
        """Batch size B."""
        return int(self.ma.shape[0])

    @property
    def na(self) -> int:
        """Airframe DOFs ``n_a``."""
        return int(self.ma.shape[1])

    @property
    def n(self) -> int:
        """Wing modes N."""
        return self.na - self.iq

    def locked(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Locked mass and stiffness matrices and the input matrix of the runway elevations.

        Returns ``M_l``, ``K_l`` (B, n_a, n_a) and the input (B, n_a, 2) of the tire forces
        ``k_i r_i`` at the gears per unit elevation [N/m].
        """
        m_l = self.ma + np.einsum("bi,bin,bim->bnm", self.mg, self.c, self.c)
        k_l = self.ka + np.einsum("bi,bin,bim->bnm", self.kt, self.c, self.c)
        inp = np.transpose(self.c * self.kt[:, :, None], (0, 2, 1))
        return m_l, k_l, inp

    def subset(self, idx: np.ndarray | slice) -> TaxiSystem:
        """The samples ``idx`` of the batch (an index array or a slice)."""
        def part(a: np.ndarray | None) -> np.ndarray | None:
            return None if a is None else a[idx]

        return TaxiSystem(self.ma[idx], self.ca[idx], self.ka[idx], self.mg[idx], self.kt[idx],
                          self.fs[idx], self.fr[idx], self.t0[idx], self.c[idx], self.v[idx],
                          self.dist[idx], self.h, self.steps[idx], self.iq, self.pitched,
                          part(self.kair), part(self.gas), part(self.expo), self.air)


def default_taxi_duration(speed: float | np.ndarray, gear_distance: float | np.ndarray,
                          profile_length: float, slowest_omega: float | np.ndarray
                          ) -> float | np.ndarray:
    """Time for both gears to cross the profile plus one period of the slowest mode [s].

    The settling period is capped at :data:`MAX_SETTLE`. Elementwise over arrays (a sample's
    duration from its own data).

    Parameters
    ----------
    speed : float or ndarray (B,)
        Taxi speed [m/s].
    gear_distance : float or ndarray (B,)
        Nose-to-main gear distance [m].
    profile_length : float
        Length of the runway feature [m].
    slowest_omega : float or ndarray (B,)
        Lowest natural frequency of the airplane on its tires [rad/s] (<= 0: no settling
        period known, :data:`MAX_SETTLE`).

    Returns
    -------
    float or ndarray (B,)
        The duration [s], a float when every argument is one.

    """
    w = np.asarray(slowest_omega, dtype=float)
    with np.errstate(divide="ignore"):
        settle = np.where(w > 0, np.minimum(2.0 * math.pi / np.where(w > 0, w, 1.0), MAX_SETTLE),
                          MAX_SETTLE)
    out = (np.asarray(gear_distance, float) + profile_length) / np.asarray(speed, float) + settle
    return float(out) if out.ndim == 0 else out


def slowest_locked_frequency(system: TaxiSystem) -> np.ndarray:
    """Lowest natural frequency (B,) of each sample's locked airplane on its tires [rad/s]."""
    m_l, k_l, _ = system.locked()
    lam = np.linalg.eigvals(np.linalg.solve(m_l, k_l)).real
    return np.sqrt(np.clip(lam.min(axis=1), 0.0, None))


def free_strut_matrices(system: TaxiSystem) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                      np.ndarray]:
    """Mass, damping, stiffness and runway input of the batch with free struts (B, n_f, ...).

    The DOFs ``n_f = n_a + 2``: the airframe DOFs and the vertical displacements ``y_1, y_2``
    of the unsprung masses. The tires are springs ``k_t`` from the runway to ``y_i``; each
    strut with an air spring adds its linearised stiffness ``k`` on the stroke
    ``s_i = y_i - c_i . x`` (compression positive), ``k d_i d_i^T`` with ``d_i = e_yi - c_i``;
    friction and the air spring's nonlinear remainder are not in these matrices. Returns
    ``M``, ``C``, ``K`` (B, n_f, n_f) and the input (B, n_f, 2) of the runway elevations
    [N/m].
    """
    b, na = system.b, system.na
    nf = na + 2
    m = np.zeros((b, nf, nf))
    m[:, :na, :na] = system.ma
    k = np.zeros((b, nf, nf))
    k[:, :na, :na] = system.ka
    cm = np.zeros((b, nf, nf))
    cm[:, :na, :na] = system.ca
    inp = np.zeros((b, nf, 2))
    for j in range(2):
        m[:, na + j, na + j] = system.mg[:, j]
        k[:, na + j, na + j] = system.kt[:, j]
        inp[:, na + j, j] = system.kt[:, j]
    if system.air and system.kair is not None:
        d = np.zeros((b, 2, nf))
        d[:, :, :na] = -system.c
        d[:, 0, na], d[:, 1, na + 1] = 1.0, 1.0
        k += np.einsum("bi,bin,bim->bnm", system.kair, d, d)
    return m, cm, k, inp


def slowest_free_frequency(system: TaxiSystem) -> np.ndarray:
    """Lowest natural frequency (B,) [rad/s] with free struts on their air springs.

    The airplane on tire and linearised air spring in series (:func:`free_strut_matrices`).
    A free strut without an air spring restrains nothing, so a gear without one can leave a
    zero frequency (the default duration then takes its cap, :data:`MAX_SETTLE`).
    """
    m, _, k, _ = free_strut_matrices(system)
    lam = np.linalg.eigvals(np.linalg.solve(m, k)).real
    return np.sqrt(np.clip(lam.min(axis=1), 0.0, None))


def _air_springs(main: GearData, nose: GearData, fs: np.ndarray, b: int
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The air springs' ``(k, L0, n)`` (B, 2) of the two gears (0, inf, 0 without one)."""
    kair = np.zeros((b, 2))
    gas = np.full((b, 2), np.inf)
    expo = np.zeros((b, 2))
    for j, (label, g) in enumerate((("main", main), ("nose", nose))):
        if (g.gas_length is None) != (g.exponent is None):
            raise DomainError(f"the {label} gear's air spring needs both gas_length and "
                              f"exponent", quantity=f"{label} gas length")
        if g.gas_length is None:
            continue
        gas[:, j] = batch_param(f"{label} gas length", g.gas_length, b, positive=True)
        expo[:, j] = batch_param(f"{label} polytropic exponent", g.exponent, b, positive=True)
        kair[:, j] = air_spring_stiffness(fs[:, j], gas[:, j], expo[:, j])
    return kair, gas, expo


def trapezoid(m: np.ndarray, cmat: np.ndarray, k: np.ndarray, inp: np.ndarray, h: float
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Trapezoidal-rule matrices of ``m x'' + c x' + k x = inp u`` (stacked over leading axes).

    Returns ``(Ad, Bh, E)`` with ``s_{k+1} = Ad s_k + Bh (u_k + u_{k+1})`` for the state
    ``s = (x, x')`` and ``E = (I - h A / 2)^-1`` (used for extra step forces); ``m``, ``cmat``,
    ``k`` are (..., n, n), ``inp`` (..., n, m), ``h`` the step [s].
    """
    n = m.shape[-1]
    lead = m.shape[:-2]
    minv = np.linalg.inv(m)
    a = np.zeros(lead + (2 * n, 2 * n))
    a[..., :n, n:] = np.eye(n)
    a[..., n:, :n] = -minv @ k
    a[..., n:, n:] = -minv @ cmat
    bu = np.zeros(lead + (2 * n, inp.shape[-1]))
    bu[..., n:, :] = minv @ inp
    e = np.linalg.inv(np.eye(2 * n) - 0.5 * h * a)
    return e @ (np.eye(2 * n) + 0.5 * h * a), e @ (0.5 * h * bu), e


def _shared_scalar(name: str, value: float | np.ndarray) -> float:
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.size == 0 or not np.all(np.isfinite(arr)):
        raise DomainError(f"{name} must be finite", quantity=name)
    if np.ptp(arr) > 1e-12 * max(1.0, float(np.abs(arr).max())):
        raise DomainError(f"{name} must be the same for every sample (one time grid)",
                          quantity=name)
    return float(arr[0])


def assemble(*, airframe_mass: Any, main: GearData, nose: GearData, speed: Any,
             gear_distance: Any, time_step: Any, duration: Any = None,
             profile_length: float | None = None, omega: Any = None, coupling: Any = None,
             gear_shape: Any = None, damping: Any = 0.0, pitch_inertia: Any = None,
             gravity: float = G0) -> TaxiSystem:
    """Check the inputs and assemble the taxi model of a batch.

    The arguments are those of :func:`~fuzzywing.analysis.taxiing.taxi_response`, which
    documents them (SI units). ``duration`` may be a float or an array (B,) [s]; omitted, each
    sample's duration is :func:`default_taxi_duration` of its own data, which needs
    ``profile_length`` [m].

    Raises
    ------
    DomainError
        On a non-positive mass, stiffness, speed, distance, time step or duration, a zero
        natural frequency, or a heave mass not above the wing's modal participation.

    """
    n = 0 if omega is None else np.shape(omega)[-1]
    b = batch_size(airframe_mass, speed, gear_distance, damping, pitch_inertia, duration,
                   main.mass, main.tire_stiffness, main.static_force, main.friction,
                   main.gas_length, main.exponent,
                   nose.mass, nose.tire_stiffness, nose.static_force, nose.friction,
                   nose.gas_length, nose.exponent,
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
    mg, kt, fs, fr = (np.stack([gears[0][j], gears[1][j]], axis=1) for j in range(4))  # (B, 2)
    kair, gas, expo = _air_springs(main, nose, fs, b)
    h = _shared_scalar("time_step", time_step)
    if h <= 0.0:
        raise DomainError(f"time_step must be > 0, got {h:g}", quantity="time_step")
    om, cp, phi = gear_modal_data(omega, coupling, gear_shape, b)
    if np.any(np.einsum("bi,bi->b", cp, cp) >= mass):
        raise DomainError("airframe_mass must exceed the wing's modal participation sum(L_i^2)",
                          quantity="airframe_mass")
    pitched = pitch_inertia is not None

    # -- the airframe DOFs: heave, (pitch), modes ---------------------------------------------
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
        ma[:, 1, 1] = batch_param("pitch_inertia", pitch_inertia, b, positive=True)
        tot = fs[:, 0] + fs[:, 1]
        # moment balance of the static oleo forces about the centre of gravity
        with np.errstate(invalid="ignore", divide="ignore"):
            arm_main = np.where(tot > 0, dist * fs[:, 1] / tot, 0.5 * dist)
        c[:, 0, 1] = -arm_main            # main gear aft of the c.g.: moves down when nose up
        c[:, 1, 1] = dist - arm_main      # nose gear ahead of the c.g.
    system = TaxiSystem(ma=ma, ca=ca, ka=ka, mg=mg, kt=kt, fs=fs, fr=fr,
                        t0=fs + mg * gravity, c=c, v=v, dist=dist, h=h,
                        steps=np.zeros(b, dtype=int), iq=iq, pitched=pitched, kair=kair,
                        gas=gas, expo=expo, air=bool(np.any(np.isfinite(gas))))

    # -- each sample's own run ---------------------------------------------------------------
    if duration is None:
        if profile_length is None:
            raise DomainError("duration or profile_length is needed", quantity="duration")
        slowest = slowest_locked_frequency(system)
        if system.air:
            # a sliding strut puts its air spring in series with the tire: that bounce is slower
            # than the locked one, and the run must see its period
            slowest = np.minimum(slowest, slowest_free_frequency(system))
        duration = default_taxi_duration(v, dist, float(profile_length), slowest)
    dur = batch_param("duration", duration, b, positive=True)
    steps = np.ceil(dur / h - 1e-9).astype(int)
    if np.any(steps > MAX_TAXI_STEPS):
        k = int(np.argmax(steps))
        raise DomainError(f"the taxi run of sample {k} needs {int(steps[k]):,} time steps of "
                          f"{h:g} s ({float(dur[k]):.4g} s), more than the limit of "
                          f"{MAX_TAXI_STEPS:,}: its slowest mode on the tires sets the settling "
                          f"time, so the design or data lie far outside the model's range",
                          quantity="duration")
    return replace(system, steps=np.maximum(steps, 1))
