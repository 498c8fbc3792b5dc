r"""Gust encounter: discrete 1-cosine gust and the power-spectral (von Karman) approach.

Model (paper Tables 1 and 3; docs/loads.md)
--------------------------------------------------------------
The gust condition of both examples (508 ft/s at 24,993.6 ft) is subsonic, Mach ~0.50 in the
standard atmosphere, so piston theory does not apply. The wing is the rigid plunge ``h`` of the
airplane (optional) plus ``n`` cantilever modes (the paper: rigid body + first bending mode), with
subsonic strip aerodynamics at the surface points of the structural model:

.. math:: \ell_p = q_\infty a A_p\left[\frac{w_g(t - \tau_p)}{V} - \frac{\dot w_p}{V}
          - w_{x,p}\right], \qquad a = \frac{2\pi}{\sqrt{1 - M^2}},

(``A_p`` the point's planform area, ``w_p`` and ``w_{x,p}`` its upward displacement and slope,
so ``-w_x`` is the local angle of attack of the motion; Prandtl-Glauert lift slope, no
finite-span correction, which is conservative). The lift of a point acts at the point, so the
chordwise centre of pressure is the area centroid of the points rather than the quarter chord;
for the beam's bending modes this does not matter. ``tau_p`` is the time at which the gust front
reaches the leading edge of the point's strip (penetration along the span of a swept wing).

Unsteady lags (default ``aero="unsteady"``): the motion-induced lift follows Wagner's function,
the gust lift Kussner's function, in R. T. Jones's exponential approximations

* Wagner: ``phi(s) = 1 - 0.165 exp(-0.0455 s) - 0.335 exp(-0.3 s)``,
* Kussner: ``psi(s) = 1 - 0.5 exp(-0.13 s) - 0.5 exp(-s)``,

with ``s = 2 V t / c`` the distance travelled in semichords of the mean aerodynamic chord
(Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, Sec. 5-6 and 5-7). They are applied to
the generalized forces as first-order lag states (exact for a constant chord, the beam; the mean
aerodynamic chord for the finite-element wing). Non-circulatory (apparent mass) forces are
neglected. ``aero="quasi_steady"`` drops the lags.

Discrete gust: ``w_g = (U_max/2) (1 - cos(2 pi s / L_g))``, ``0 <= s <= L_g``, with
``L_g = length_chords`` times the mean aerodynamic chord. The linear state-space model is
integrated exactly for a piecewise-linear input (first-order hold).

Power-spectral approach: the von Karman vertical spectrum of scale ``L``, normalized to unit
variance,

.. math:: \Phi(\omega) = \frac{L}{\pi V}\,
          \frac{1 + \tfrac{8}{3}(1.339 L\omega/V)^2}{[1 + (1.339 L\omega/V)^2]^{11/6}}
          \quad\text{(one-sided, } \textstyle\int_0^\infty \Phi\,d\omega = 1),

(MIL-F-8785C; CS-25 AMC 25.341), and ``A_bar = sqrt(int |H_sigma(omega)|^2 Phi(omega) d omega)``
the RMS stress per unit RMS gust velocity from the frequency response of the same model. The
design stress is ``U_sigma * A_bar`` with ``U_sigma = [gust].design_intensity``. As for the other
load cases, stresses are increments over the 1 g flight state (docs/loads.md).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fuzzywing.analysis._dynamics import (
    StressRecovery,
    batch_param,
    batch_size,
    expm_small,
    half_airplane_mass,
    linear_recursion,
    max_stress,
    modal_basis,
    modal_data,
    stress_history,
)
from fuzzywing.analysis.registry import AnalysisContext, register_analysis
from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import StructuralModel

__all__ = [
    "KUSSNER",
    "VON_KARMAN_CONSTANT",
    "WAGNER",
    "GustCase",
    "GustModel",
    "GustPSDResult",
    "GustResult",
    "discrete_gust_response",
    "gust_analysis",
    "gust_of_model",
    "frequency_grid",
    "gust_model",
    "isa",
    "lift_slope",
    "one_minus_cosine_gust",
    "psd_gust_response",
    "quasi_static_gust_load",
    "spectral_rms",
    "von_karman_psd",
]

#: Wagner's function ``1 - sum A_j exp(-b_j s)`` (R. T. Jones 1938; Bisplinghoff et al. 1955,
#: Eq. 5-311): pairs (A_j, b_j).
WAGNER = ((0.165, 0.0455), (0.335, 0.3))
#: Kussner's function ``1 - sum A_j exp(-b_j s)`` (Bisplinghoff et al. 1955, Eq. 5-379): pairs.
KUSSNER = ((0.5, 0.13), (0.5, 1.0))
#: The constant of the von Karman spectrum, ``Gamma(1/3) / (sqrt(pi) Gamma(5/6)) = 1.33904``,
#: which normalizes it to unit variance (MIL-F-8785C and CS-25 AMC 25.341 print it as 1.339).
VON_KARMAN_CONSTANT = float(math.gamma(1.0 / 3.0) / (math.sqrt(math.pi) * math.gamma(5.0 / 6.0)))

# ICAO standard atmosphere (ICAO Doc 7488/3, 1993; U.S. Standard Atmosphere 1976)
_ISA_T0 = 288.15          # sea-level temperature [K]
_ISA_P0 = 101325.0        # sea-level pressure [Pa]
_ISA_LAPSE = 0.0065       # tropospheric lapse rate [K/m]
_ISA_R = 287.05287        # specific gas constant of air [J/(kg K)]
_ISA_G = 9.80665          # gravity of the geopotential altitude [m/s^2]
_ISA_GAMMA = 1.4
_ISA_TROPOPAUSE = 11000.0  # [m]


#: Smallest batch whose PSD responses come from the stacked eigen-decompositions (a single
#: design keeps the direct solve).
BATCHED_MIN = 8
#: Samples per block of the batched frequency response (work arrays of a few MB).
_FREQ_BLOCK = 16
#: Time samples per call of the stress recovery on the discrete gust's history.
_STRESS_CHUNK = 64


def isa(altitude: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """Density [kg/m^3] and speed of sound [m/s] of the ISA at geopotential ``altitude`` [m].

    Troposphere (linear temperature) and the isothermal layer up to 20 km. At 24,993.6 ft
    (7,618 m) this gives 0.549 kg/m^3 = 1.066e-3 slug/ft^3 (Table 3 prints 0.001066 at
    25,000 ft) and 309.7 m/s, so 508 ft/s is Mach 0.500.
    """
    z = np.asarray(altitude, dtype=float)
    if np.any(~np.isfinite(z)) or np.any(z < -1000.0) or np.any(z > 20000.0):
        raise DomainError("gust altitude must lie in [-1, 20] km for the standard atmosphere",
                          quantity="gust.altitude")
    zt = np.minimum(z, _ISA_TROPOPAUSE)
    temp_t = _ISA_T0 - _ISA_LAPSE * zt
    expo = _ISA_G / (_ISA_LAPSE * _ISA_R)
    p = _ISA_P0 * (temp_t / _ISA_T0) ** expo
    p = p * np.exp(-_ISA_G * (z - zt) / (_ISA_R * temp_t))
    rho = p / (_ISA_R * temp_t)
    return rho, np.sqrt(_ISA_GAMMA * _ISA_R * temp_t)


def lift_slope(mach: np.ndarray | float) -> np.ndarray:
    """Prandtl-Glauert 2-D lift slope ``2 pi / sqrt(1 - M^2)`` [1/rad] for ``0 <= M < 1``."""
    m = np.asarray(mach, dtype=float)
    if np.any(~np.isfinite(m)) or np.any(m < 0.0) or np.any(m >= 0.95):
        raise DomainError("gust Mach number must lie in [0, 0.95) for subsonic strip theory",
                          quantity="gust mach")
    return 2.0 * np.pi / np.sqrt(1.0 - m**2)


def quasi_static_gust_load(density: float, speed: float, slope: float, area: float,
                           gust_velocity: float) -> float:
    """Quasi-static lift of a restrained wing in a gust: ``rho V a S U / 2`` [N].

    Parameters
    ----------
    density : float
        Air density [kg/m^3].
    speed : float
        Flight speed [m/s].
    slope : float
        Lift slope [1/rad].
    area : float
        Planform area [m^2].
    gust_velocity : float
        Vertical gust velocity [m/s].

    """
    return 0.5 * density * speed * slope * area * gust_velocity


def von_karman_psd(omega: np.ndarray, scale: float | np.ndarray,
                   speed: float | np.ndarray) -> np.ndarray:
    """One-sided von Karman vertical-gust spectrum of unit variance [(m/s)^2 per (rad/s) / (m/s)^2].

    Parameters
    ----------
    omega : ndarray
        Circular frequency [rad/s], >= 0 (broadcast against ``scale`` and ``speed``).
    scale : float or ndarray
        Scale of turbulence ``L`` [m].
    speed : float or ndarray
        Flight speed ``V`` [m/s].

    """
    om = np.asarray(omega, dtype=float)
    sl = np.asarray(scale, dtype=float)
    v = np.asarray(speed, dtype=float)
    x2 = (VON_KARMAN_CONSTANT * sl * om / v) ** 2
    return sl / (np.pi * v) * (1.0 + 8.0 / 3.0 * x2) / (1.0 + x2) ** (11.0 / 6.0)


def spectral_rms(omega: np.ndarray, transfer: np.ndarray, psd: np.ndarray) -> np.ndarray:
    """RMS of a response ``sqrt(int |H|^2 Phi d omega)`` by the trapezoidal rule.

    Parameters
    ----------
    omega : ndarray (m,)
        Increasing frequency grid [rad/s].
    transfer : ndarray (..., m)
        Frequency response ``H(omega)`` [response per unit input].
    psd : ndarray (..., m)
        One-sided input spectrum [input^2 per rad/s].

    Returns
    -------
    ndarray (...)
        RMS of the response [response units].

    """
    integrand = np.abs(transfer) ** 2 * psd
    return np.sqrt(np.trapezoid(integrand, omega, axis=-1))


@dataclass(frozen=True)
class GustModel:
    """Linear state-space model of the gust response, one sample per leading index.

    ``s' = A s + B f_g(t)``, where ``f_g`` (n_x) is the quasi-steady gust force vector
    ``(q a / V) sum_p A_p b_p w_g(t - tau_p)`` and ``s`` begins with the generalized coordinates
    ``x = (h, q)`` (or ``q`` without plunge) and their rates.

    Attributes
    ----------
    a : ndarray (B, ns, ns)
    b : ndarray (B, ns, n_x)
    gust_weights : ndarray (B, n_x, P)
        ``(q a / V) A_p b_p``: f_g = gust_weights @ w_g(t - tau) [N s/m per DOF].
    delay : ndarray (B, P)
        Gust arrival delays ``tau_p`` [s].
    n_x : int
        Number of generalized coordinates.
    rigid_body : bool
        Whether the first coordinate is the rigid plunge.
    omega : ndarray (B, n)
        Structural natural frequencies of the modes [rad/s].

    """

    a: np.ndarray
    b: np.ndarray
    gust_weights: np.ndarray
    delay: np.ndarray
    n_x: int
    rigid_body: bool
    omega: np.ndarray
    #: Work shared by the two approaches (the stacked eigen-decomposition of ``a``).
    _cache: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False)


def _stacked_eig(model: GustModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues (B, ns), eigenvectors (B, ns, ns) of ``model.a`` and where they are usable.

    ``numpy.linalg.eig`` of the stack, computed once per model (the discrete gust's step
    matrix ``exp(A dt)`` has the same eigenvectors and the eigenvalues ``exp(lambda dt)``, and
    the frequency response is a sum over the same modes). A sample is usable (third array,
    (B,) bool) when its eigenvector matrix has a condition number of at most 1e8.
    """
    if "eig" not in model._cache:
        lam, vec = np.linalg.eig(model.a)
        with np.errstate(all="ignore"):
            cond = np.linalg.cond(vec)
        model._cache["eig"] = (lam, vec, np.isfinite(cond) & (cond <= 1e8))
    return model._cache["eig"]


def _leading_edge_delay(x: np.ndarray, y: np.ndarray, speed: np.ndarray) -> np.ndarray:
    """Gust arrival delay of each point's strip [s]: x of the foremost point of the strip / V.

    A strip is the set of points within a spanwise tolerance of the point (half the mean spacing
    of the points' stations); delays are relative to the first point reached.
    """
    out = np.zeros_like(x)
    # the strips are a property of the geometry, which most samples of a batch share: the
    # (P, P) search runs once per distinct point layout
    lead: dict[bytes, np.ndarray] = {}
    for s in range(x.shape[0]):
        key = x[s].tobytes() + y[s].tobytes()
        dist = lead.get(key)
        if dist is None:
            ys = y[s]
            ptp = float(np.ptp(ys))
            tol = 0.5 * ptp / max(np.sqrt(ys.size), 1.0) if ptp > 0 else np.inf
            near = np.abs(ys[:, None] - ys[None, :]) <= tol
            xle = np.where(near, x[s][None, :], np.inf).min(axis=1)
            dist = lead[key] = xle - xle.min()
        out[s] = dist / speed[s]
    return out


def gust_model(
    *,
    density: float | np.ndarray,
    speed: float | np.ndarray,
    mach: float | np.ndarray,
    area: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    w_shapes: np.ndarray,
    wx_shapes: np.ndarray,
    omega: np.ndarray,
    chord: float | np.ndarray,
    mass: float | np.ndarray | None = None,
    coupling: np.ndarray | None = None,
    damping: float | np.ndarray = 0.0,
    aero: str = "unsteady",
) -> GustModel:
    """Assemble the gust state-space model from modal data at the surface points.

    Parameters
    ----------
    density, speed, mach : float or ndarray (B,)
        Air density [kg/m^3], flight speed [m/s], Mach number [-] of the gust condition.
    area, x, y : ndarray (B, P)
        Planform area [m^2], chordwise position [m] and span station [m] of the points.
    w_shapes, wx_shapes : ndarray (B, P, n)
        Mode values at the points: upward displacement [m] and slope dw/dx [1/m] per unit modal
        coordinate.
    omega : ndarray (B, n) or (n,)
        Natural frequencies [rad/s], > 0 (a restrained "rigid" wing is a mode of its spring).
    chord : float or ndarray (B,)
        Reference (mean aerodynamic) chord [m] of the reduced time.
    mass, coupling : optional
        Total mass in rigid plunge [kg] and modal participation ``Phi^T M r`` (B, n); with
        ``mass`` the rigid plunge is a coordinate, without it the wing is clamped.
    damping : float or ndarray (B,)
        Structural modal damping ratio [-].
    aero : {"unsteady", "quasi_steady"}
        Wagner/Kussner lags or none.

    Raises
    ------
    DomainError
        On non-positive density, speed, chord, area sum, mass or frequencies, or a bad ``aero``.

    """
    if aero not in ("unsteady", "quasi_steady"):
        raise DomainError(f"unknown gust aerodynamics {aero!r}; available: quasi_steady, "
                          "unsteady", quantity="aero")
    area = np.atleast_2d(np.asarray(area, dtype=float))
    n = np.shape(omega)[-1]
    b = batch_size(density, speed, mach, chord, mass, damping, area,
                   None if np.ndim(omega) < 2 else omega)
    rho = batch_param("density", density, b, positive=True)
    v = batch_param("speed", speed, b, positive=True)
    slope = lift_slope(batch_param("mach", mach, b, nonnegative=True))
    cref = batch_param("chord", chord, b, positive=True)
    zeta = batch_param("damping", damping, b, nonnegative=True)
    om = modal_data("omega", omega, b, n, positive=True)
    area = np.broadcast_to(area, (b, area.shape[-1]))
    if np.any(~np.isfinite(area)) or np.any(area < 0) or np.any(area.sum(axis=1) <= 0):
        raise DomainError("point areas must be >= 0 with a positive sum", quantity="area")
    x = np.broadcast_to(np.asarray(x, float), area.shape)
    y = np.broadcast_to(np.asarray(y, float), area.shape)
    w_shapes = np.broadcast_to(np.asarray(w_shapes, float), area.shape + (n,))
    wx_shapes = np.broadcast_to(np.asarray(wx_shapes, float), area.shape + (n,))
    rigid = mass is not None
    nx = n + int(rigid)
    # b_p (downwash of the motion) and s_p (slope) per generalized coordinate
    bp = np.concatenate([np.ones(area.shape + (1,)), w_shapes], axis=2) if rigid else w_shapes
    sp = np.concatenate([np.zeros(area.shape + (1,)), wx_shapes], axis=2) if rigid else wx_shapes
    qa = 0.5 * rho * v**2 * slope  # q a [Pa/rad]
    d_aero = (qa / v)[:, None, None] * np.einsum("bp,bpi,bpj->bij", area, bp, bp)
    k_aero = qa[:, None, None] * np.einsum("bp,bpi,bpj->bij", area, bp, sp)
    gust_w = (qa / v)[:, None, None] * np.einsum("bp,bpi->bip", area, bp)
    # structural matrices in (h, q) or q
    m = np.zeros((b, nx, nx))
    k = np.zeros((b, nx, nx))
    c = np.zeros((b, nx, nx))
    i0 = int(rigid)
    idx = np.arange(i0, nx)
    m[:, idx, idx] = 1.0
    k[:, idx, idx] = om**2
    c[:, idx, idx] = 2.0 * zeta[:, None] * om
    if rigid:
        mt = batch_param("mass", mass, b, positive=True)
        cp = modal_data("coupling", np.zeros(n) if coupling is None else coupling, b, n)
        if np.any(np.einsum("bi,bi->b", cp, cp) >= mt):
            raise DomainError("mass must exceed the wing's modal participation sum(L_i^2)",
                              quantity="mass")
        m[:, 0, 0] = mt
        m[:, 0, 1:] = cp
        m[:, 1:, 0] = cp
    minv = np.linalg.inv(m)
    lags_w = WAGNER if aero == "unsteady" else ()
    lags_k = KUSSNER if aero == "unsteady" else ()
    nl = len(lags_w) + len(lags_k)
    ns = 2 * nx + nl * nx
    a = np.zeros((b, ns, ns))
    bmat = np.zeros((b, ns, nx))
    eye = np.eye(nx)
    a[:, :nx, nx:2 * nx] = eye
    # quasi-steady motion force F_qs = -K_a x - D_a x'  as a row block on the state (x, x')
    fqs = np.concatenate([-k_aero, -d_aero], axis=2)  # (b, nx, 2nx)
    w0 = 1.0 - sum(aj for aj, _ in lags_w)
    k0 = 1.0 - sum(aj for aj, _ in lags_k)
    # accelerations: M x'' = -K x - C x' + F_motion + F_gust
    acc = np.concatenate([-k, -c], axis=2) + w0 * fqs
    a[:, nx:2 * nx, :2 * nx] = minv @ acc
    bmat[:, nx:2 * nx] = k0 * minv
    rate = 2.0 * v / cref  # [1/s] per unit b_j of the reduced time s = 2 V t / c
    col = 2 * nx
    for aj, bj in lags_w:
        blk = slice(col, col + nx)
        a[:, nx:2 * nx, blk] = aj * minv
        a[:, blk, :2 * nx] = (bj * rate)[:, None, None] * fqs
        a[:, blk, blk] = -(bj * rate)[:, None, None] * eye
        col += nx
    for aj, bj in lags_k:
        blk = slice(col, col + nx)
        a[:, nx:2 * nx, blk] = aj * minv
        bmat[:, blk] = (bj * rate)[:, None, None] * eye
        a[:, blk, blk] = -(bj * rate)[:, None, None] * eye
        col += nx
    return GustModel(a=a, b=bmat, gust_weights=gust_w, delay=_leading_edge_delay(x, y, v),
                     n_x=nx, rigid_body=rigid, omega=om)


@dataclass(frozen=True)
class GustResult:
    """Time histories of a discrete-gust encounter (batch axis first, SI units).

    Attributes
    ----------
    t : ndarray (B, k)
        Times [s] (the gust front reaches the first strip at 0). Each sample has its own
        step and duration; a sample's grid shorter than the batch's longest continues
        evenly, with zero states beyond its own duration.
    gust_velocity : ndarray (B, k)
        Gust velocity at the first strip [m/s].
    plunge : ndarray (B, k)
        Rigid plunge [m] (0 for a clamped wing).
    modal : ndarray (B, n, k)
        Modal coordinates [kg^(1/2) m].
    stress : ndarray (B, k)
        Stress magnitude [Pa] (``None`` without ``keep_stress``). max_stress : ndarray (B,)
        its maximum over time [Pa].

    """

    t: np.ndarray
    gust_velocity: np.ndarray
    plunge: np.ndarray
    modal: np.ndarray
    stress: np.ndarray | None
    max_stress: np.ndarray


def one_minus_cosine_gust(s: np.ndarray, u_max: np.ndarray | float, length: np.ndarray | float
                          ) -> np.ndarray:
    """Gust velocity ``(U/2)(1 - cos(2 pi s / L_g))`` for ``0 <= s <= L_g``, else 0 [m/s]."""
    s = np.asarray(s, dtype=float)
    inside = (s >= 0.0) & (s <= length)
    return np.where(inside, 0.5 * u_max * (1.0 - np.cos(2.0 * np.pi * s / length)), 0.0)


def discrete_gust_response(model: GustModel, *, speed: float | np.ndarray,
                           u_max: float | np.ndarray, gust_length: float | np.ndarray,
                           stress: StressRecovery | None = None, duration: float | None = None,
                           n_out: int | None = None, batched: bool | None = None,
                           keep_stress: bool = True) -> GustResult:
    """Response to a discrete 1-cosine gust, exact for the sampled (piecewise-linear) input.

    Parameters
    ----------
    model : GustModel
        From :func:`gust_model`.
    speed : float or ndarray (B,)
        Flight speed [m/s].
    u_max : float or ndarray (B,)
        Maximum gust velocity [m/s] (upward positive).
    gust_length : float or ndarray (B,)
        Gust length ``L_g`` [m], > 0.
    stress : StressRecovery, optional
        Stress recovery of the modal coordinates.
    duration : float, optional
        Simulated time [s]; default: the gust crossing the wing plus three periods of the
        first mode.
    n_out : int, optional
        Output samples (also the hold steps of the input); default: a step of 1/60 of the
        highest mode's period and 1/200 of the gust's passage, whichever is shorter.
    batched : bool, optional
        Discretize and run the recursions of the whole batch together
        (:func:`_batched_foh_response`: stacked matrix exponentials and eigen-decompositions,
        the time loop outside and the samples inside); equal to rounding. Default: from
        :data:`BATCHED_MIN` samples.
    keep_stress : bool
        Return the stress history; if false (and ``stress`` is a callable), only its maximum
        is found, exactly, by the bounded search of
        :func:`~fuzzywing.analysis._dynamics.max_stress`, and ``stress`` is ``None``.

    """
    b = model.a.shape[0]
    v = batch_param("speed", speed, b, positive=True)
    um = batch_param("u_max", u_max, b)
    lg = batch_param("gust_length", gust_length, b, positive=True)
    # each sample's own time grid, from its own data only: a sample's result does not depend on
    # the other samples of its batch (the batch runs to the longest grid; the states of a
    # sample beyond its own grid are set to zero)
    om = np.asarray(model.omega, dtype=float).reshape(b, -1)
    if duration is None:
        # the gust crossing the wing, then three periods of the first mode (the plunge and lag
        # states relax without oscillating)
        dur = lg / v + model.delay.max(axis=1) + 3.0 * 2.0 * np.pi / om.min(axis=1)
    else:
        dur = np.full(b, batch_param("duration", duration, 1, positive=True)[0])
    if n_out is None:
        step = np.minimum(2.0 * np.pi / om.max(axis=1) / 60.0, lg / v / 200.0)
        counts = np.ceil(dur / step).astype(int) + 1
    else:
        counts = np.full(b, int(n_out))
    if np.any(counts < 3):
        raise DomainError("n_out must be at least 3", quantity="n_out")
    dt = dur / (counts - 1)
    n_out = int(counts.max())
    t = dt[:, None] * np.arange(n_out)[None, :]  # (B, k)
    beyond = np.arange(n_out)[None, :] >= counts[:, None]
    nx = model.n_x
    x_out = np.zeros((b, nx, n_out))
    todo = np.arange(b)
    wg_first = None  # the gust at the first strip, when the batched path has formed it
    if b >= BATCHED_MIN if batched is None else batched:
        tau, wts = _batched_delay_groups(model)
        wg = one_minus_cosine_gust(v[:, None, None] * (t[:, None, :] - tau[:, :, None]),
                                   um[:, None, None], lg[:, None, None])  # (B, G, k)
        if np.all(tau[:, 0] == 0.0):  # the first group is the first strip's
            wg_first = wg[:, 0]
        states, good = _batched_foh_response(model.a, model.b, np.matmul(wts, wg), dt,
                                             rows=nx, eig=_stacked_eig(model))
        x_out[good] = states[good, :nx]
        todo = np.flatnonzero(~good)
    for s in todo.tolist():
        delays, weights = _delay_groups(model, s)
        wg = one_minus_cosine_gust(v[s] * (t[s][None, :] - delays[:, None]), um[s], lg[s])
        f = weights @ wg  # (nx, k)
        states = _foh_response(model.a[s], model.b[s], f, float(dt[s]))
        x_out[s] = states[:nx]
    x_out[np.broadcast_to(beyond[:, None, :], x_out.shape)] = 0.0
    rigid = model.rigid_body
    q = x_out[:, int(rigid):, :]
    sig: np.ndarray | None
    if stress is None:
        sig = np.zeros((b, n_out))
        peak = sig.max(axis=1)
    elif not keep_stress and callable(stress):
        sig, peak = None, max_stress(stress, q)
    else:  # in time chunks: the structural model's work arrays stay small for large batches
        sig = np.concatenate([stress_history(stress, q[:, :, i:i + _STRESS_CHUNK])
                              for i in range(0, n_out, _STRESS_CHUNK)], axis=1)
        peak = sig.max(axis=1)
    if wg_first is None:
        wg0 = one_minus_cosine_gust(v[:, None] * t, um[:, None], lg[:, None])
    else:
        wg0 = wg_first
    return GustResult(t=t, gust_velocity=wg0,
                      plunge=x_out[:, 0, :] if rigid else np.zeros((b, n_out)), modal=q,
                      stress=sig, max_stress=peak)


def _delay_groups(model: GustModel, s: int) -> tuple[np.ndarray, np.ndarray]:
    """Distinct gust delays of sample ``s`` and the summed gust weights of each (nx, G)."""
    delays, inverse = np.unique(model.delay[s], return_inverse=True)
    weights = np.zeros((model.n_x, delays.size))
    np.add.at(weights.T, inverse, model.gust_weights[s].T)
    return delays, weights


def _batched_delay_groups(model: GustModel) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_delay_groups` of every sample, padded to the largest group count G.

    Returns the delays (B, G) [s] and summed gust weights (B, nx, G) (padding: delay 0, weight
    0, which adds nothing). The weights of a group are summed in the order of the points, as
    the per-sample routine does, so the two agree to the last bit.
    """
    delay = model.delay
    b, p = delay.shape
    order = np.argsort(delay, axis=1, kind="stable")
    ranked = np.take_along_axis(delay, order, axis=1)
    first = np.ones((b, p), dtype=bool)
    first[:, 1:] = ranked[:, 1:] != ranked[:, :-1]
    group_sorted = np.cumsum(first, axis=1) - 1
    ng = int(group_sorted[:, -1].max()) + 1
    group = np.empty((b, p), dtype=np.intp)
    np.put_along_axis(group, order, group_sorted, axis=1)
    tau = np.zeros((b, ng))
    rows, cols = np.nonzero(first)
    tau[rows, group_sorted[rows, cols]] = ranked[rows, cols]
    flat = (np.arange(b)[:, None] * ng + group).ravel()
    wts = np.stack([np.bincount(flat, weights=model.gust_weights[:, i, :].ravel(),
                                minlength=b * ng).reshape(b, ng)
                    for i in range(model.n_x)], axis=1)
    return tau, wts


def _foh_response(a: np.ndarray, bmat: np.ndarray, u: np.ndarray, dt: float) -> np.ndarray:
    """States of ``s' = A s + B u`` from rest for ``u`` (m, k) linear between samples.

    The first-order-hold discretization comes from one matrix exponential of the augmented
    matrix ``[[A, B, 0], [0, 0, I/dt], [0, 0, 0]] dt`` (exact for piecewise-linear input); the
    recursion runs per eigenvalue with ``lfilter`` when ``A_d`` is well diagonalizable.
    """
    ns, m = a.shape[0], bmat.shape[1]
    big = np.zeros((ns + 2 * m, ns + 2 * m))
    big[:ns, :ns] = a * dt
    big[:ns, ns:ns + m] = bmat * dt
    big[ns:ns + m, ns + m:] = np.eye(m)
    e = expm_small(big)
    ad = e[:ns, :ns]
    g1 = e[:ns, ns:ns + m]
    g2 = e[:ns, ns + m:]
    # s_{k+1} = Ad s_k + (G1 - G2) u_k + G2 u_{k+1}
    out = linear_recursion(ad, g1 - g2, g2, u)
    if out is None:  # pragma: no cover - defective A_d (repeated eigenvalues): plain recursion
        out = np.zeros((ns, u.shape[1]))
        drive = (g1 - g2) @ u[:, :-1] + g2 @ u[:, 1:]
        for i in range(u.shape[1] - 1):
            out[:, i + 1] = ad @ out[:, i] + drive[:, i]
    return out


def _batched_expm(a: np.ndarray) -> np.ndarray:
    """:func:`~fuzzywing.analysis._dynamics.expm_small` of stacked matrices ``a`` (B, n, n).

    Each matrix keeps its own scaling ``2^-s`` (the same as the single-matrix routine); the
    squarings run over the batch with a mask.
    """
    norm = np.abs(a).sum(axis=1).max(axis=1)  # 1-norm of each matrix
    with np.errstate(divide="ignore"):
        sc = np.where(norm > 0.5, np.ceil(np.log2(np.where(norm > 0, norm, 1.0) / 0.5)), 0.0)
    sc = np.maximum(sc, 0.0).astype(int)
    x = a / (2.0 ** sc)[:, None, None]
    n = a.shape[1]
    out = np.broadcast_to(np.eye(n), a.shape).copy()
    for k in range(18, 0, -1):
        out = np.eye(n) + (x @ out) / k
    for i in range(int(sc.max(initial=0))):
        more = sc > i
        out[more] = out[more] @ out[more]
    return out


def _batched_foh_response(a: np.ndarray, bmat: np.ndarray, u: np.ndarray,
                          dt: float | np.ndarray,
                          rows: int | None = None,
                          eig: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                          ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_foh_response` of a batch: states (B, rows, k) and the samples it solved (B,).

    ``dt`` [s] is one step or a step per sample (B,). The first-order-hold matrices of every
    sample come from :func:`_batched_expm`; the step
    matrix is diagonalized by a stacked ``numpy.linalg.eig`` and each eigen-coordinate (one of
    each complex pair) runs ``xi_{k+1} = lambda xi_k + d_k`` in a time loop over the batch.
    Samples whose eigenvector matrix is not safely invertible are marked for the per-sample
    routine. Only the first ``rows`` states (default all) are formed from the eigen-coordinates.
    ``eig`` is :func:`_stacked_eig` of ``a`` when at hand: the step matrix ``exp(A dt)`` then
    takes the eigenvectors of ``A`` and the eigenvalues ``exp(lambda dt)`` (equal to rounding)
    instead of a decomposition of its own.
    """
    b, ns, m = bmat.shape
    rows = ns if rows is None else int(rows)
    big = np.zeros((b, ns + 2 * m, ns + 2 * m))
    dts = np.broadcast_to(np.asarray(dt, dtype=float), (b,))  # a step per sample
    big[:, :ns, :ns] = a * dts[:, None, None]
    big[:, :ns, ns:ns + m] = bmat * dts[:, None, None]
    big[:, ns:ns + m, ns + m:] = np.eye(m)
    e = _batched_expm(big)
    ad = e[:, :ns, :ns]
    g2 = e[:, :ns, ns + m:]
    g1 = e[:, :ns, ns:ns + m] - g2
    if eig is None:
        lam, vec = np.linalg.eig(ad)
        with np.errstate(all="ignore"):
            cond = np.linalg.cond(vec)
        good = np.isfinite(cond) & (cond <= 1e8)
    else:
        lam_a, vec, good = eig
        lam = np.exp(lam_a * dts[:, None])
        # exp keeps a real eigenvalue real and a conjugate pair conjugate; the one kept of a
        # pair is the one of non-negative imaginary part, as for the step matrix's own
        lam.imag[lam_a.imag == 0.0] = 0.0
    vec = np.where(good[:, None, None], vec, np.eye(ns))
    lam = np.where(good[:, None], lam, 0.0)
    keep = lam.imag >= 0.0
    nk = int(keep.sum(axis=1).max())
    order = np.argsort(~keep, axis=1, kind="stable")[:, :nk]
    kmask = np.take_along_axis(keep, order, axis=1)
    lamk = np.where(kmask, np.take_along_axis(lam, order, axis=1), 0.0)
    vin0 = np.take_along_axis(np.linalg.solve(vec, g1.astype(complex)), order[:, :, None], 1)
    vin1 = np.take_along_axis(np.linalg.solve(vec, g2.astype(complex)), order[:, :, None], 1)
    k = u.shape[2]
    weight = np.where(lamk.imag > 0.0, 2.0, 1.0) * kmask
    vw = np.take_along_axis(vec[:, :rows, :], order[:, None, :], axis=2) * weight[:, None, :]
    # Re(vw xi) = [Re vw, -Im vw] . [Re xi, Im xi], the parts interleaved as numpy stores them
    parts = np.empty((b, rows, nk, 2))
    parts[..., 0] = vw.real
    parts[..., 1] = -vw.imag
    wri = parts.reshape(b, rows, 2 * nk)
    # the input of a discrete gust ends with the gust's passage: the drive is formed for the
    # steps up to the last nonzero input only (time-major for the loop; the input is real, so
    # its real and imaginary parts are two real products)
    live = np.flatnonzero(np.any(u != 0.0, axis=(0, 1)))
    n_drive = min(int(live[-1]) + 1, k - 1) if live.size else 0
    vin = np.concatenate([vin0, vin1], axis=2) * kmask[:, :, None]  # (B, nk, 2m)
    u2 = np.concatenate([u[:, :, :n_drive], u[:, :, 1:n_drive + 1]], axis=1)  # (B, 2m, n_drive)
    drive = np.empty((n_drive, b, nk), dtype=complex)
    drive.real = np.matmul(np.ascontiguousarray(vin.real), u2).transpose(2, 0, 1)
    drive.imag = np.matmul(np.ascontiguousarray(vin.imag), u2).transpose(2, 0, 1)
    # the recursion keeps only the current eigen-coordinates; the states are formed step by
    # step, so no (k, B, nk) history is stored
    xi = np.zeros((b, nk), dtype=complex)
    xv = xi.view(float)  # (B, 2 nk), shares memory with xi
    states = np.zeros((k, b, rows))
    for step in range(1, k):  # xi_step = lambda xi_{step-1} + drive_{step-1}
        np.multiply(lamk, xi, out=xi)
        if step <= n_drive:
            xi += drive[step - 1]
        np.einsum("brj,bj->br", wri, xv, out=states[step])
    return np.ascontiguousarray(states.transpose(1, 2, 0)), good


@dataclass(frozen=True)
class GustPSDResult:
    """Power-spectral gust response (batch axis first, SI units).

    Attributes
    ----------
    omega : ndarray (B, m)
        Frequency grid of each sample [rad/s].
    stress_response : ndarray (B, S, m)
        Stress per unit gust velocity at each stress point, ``H_sigma(omega)`` [Pa s/m].
    a_bar : ndarray (B,)
        RMS stress per unit RMS gust velocity, the largest over the stress points [Pa s/m].
    design_stress : ndarray (B,)
        ``U_sigma * a_bar`` [Pa].

    """

    omega: np.ndarray
    stress_response: np.ndarray
    a_bar: np.ndarray
    design_stress: np.ndarray


def frequency_grid(omega_modes: np.ndarray, omega_max: float, n_base: int = 400,
                   n_peak: int = 80, damping: float = 0.02,
                   omega_min: float | None = None) -> np.ndarray:
    """Return a frequency grid [rad/s] > 0: log-spaced, and dense near each mode.

    ``omega_min`` (default ``1e-4`` times the lowest mode) is the first point.
    """
    om = np.asarray(omega_modes, float).ravel()
    om = om[om > 0]
    lo = omega_min if omega_min is not None else 1e-4 * (om.min() if om.size else 1.0)
    base = np.geomspace(lo, omega_max, n_base)  # omega = 0 is singular with a free plunge
    peaks = [w * (1.0 + np.linspace(-8, 8, n_peak) * max(damping, 0.005)) for w in om]
    grid = np.concatenate([base, *peaks]) if peaks else base
    # a fixed length for a fixed number of modes (repeated end points add nothing to the sum)
    return np.sort(np.clip(grid, lo, omega_max))


def _grid_peaks(omega: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """Peak frequencies of each sample's grid (B, w) [rad/s], padded by the largest.

    The distinct values among the natural frequencies ``omega`` (B, n) and the positive
    imaginary parts (> 1e-9) of the state matrix's eigenvalues ``lam`` (B, ns), ascending, each
    row padded with its own largest value to the longest row's length ``w``: per row what
    ``np.pad(np.unique(...), mode="edge")`` gives, for the whole batch at once.
    """
    imag = np.where(lam.imag > 1e-9, lam.imag, np.nan)
    cand = np.sort(np.concatenate([omega, imag], axis=1), axis=1)  # NaN last
    keep = ~np.isnan(cand)
    keep[:, 1:] &= cand[:, 1:] != cand[:, :-1]
    top = np.max(np.where(keep, cand, -np.inf), axis=1)
    width = int(keep.sum(axis=1).max())
    return np.sort(np.where(keep, cand, top[:, None]), axis=1)[:, :width]


def _frequency_grids(peaks: np.ndarray, omega_max: np.ndarray, omega_min: np.ndarray,
                     n_base: int = 400, n_peak: int = 80, damping: float = 0.02) -> np.ndarray:
    """:func:`frequency_grid` of every sample (B, m) [rad/s], the batch in one pass.

    Parameters
    ----------
    peaks : ndarray (B, w)
        Frequencies > 0 to refine around [rad/s], the same number per sample.
    omega_max, omega_min : ndarray (B,)
        Last and first grid point of each sample [rad/s].
    n_base, n_peak, damping
        As in :func:`frequency_grid`.

    """
    lo = np.asarray(omega_min, dtype=float)
    hi = np.asarray(omega_max, dtype=float)
    base = np.geomspace(lo, hi, n_base, axis=1)
    spread = 1.0 + np.linspace(-8, 8, n_peak) * max(damping, 0.005)
    dense = (peaks[:, :, None] * spread).reshape(peaks.shape[0], -1)
    grid = np.concatenate([base, dense], axis=1)
    return np.sort(np.clip(grid, lo[:, None], hi[:, None]), axis=1)


def psd_gust_response(model: GustModel, *, speed: float | np.ndarray, scale: float | np.ndarray,
                      intensity: float | np.ndarray, stress_coeff: np.ndarray,
                      omega: np.ndarray | None = None,
                      batched: bool | None = None) -> GustPSDResult:
    """RMS stress per unit RMS gust velocity (von Karman) and the design stress.

    Parameters
    ----------
    model : GustModel
        From :func:`gust_model`.
    speed : float or ndarray (B,)
        Flight speed [m/s].
    scale : float or ndarray (B,)
        Scale of turbulence ``L`` [m] (Table 1: 2,500 ft).
    intensity : float or ndarray (B,)
        Design RMS gust velocity ``U_sigma`` [m/s].
    stress_coeff : ndarray (B, n) or (B, S, n)
        Signed stress per unit modal coordinate at S stress points [Pa].
    omega : ndarray (m,) or (B, m), optional
        Frequency grid [rad/s]; default per sample :func:`frequency_grid` to 20 times the
        highest mode (the response falls as omega^-2 above it and the spectrum as omega^-5/3).
    batched : bool, optional
        Evaluate the frequency responses of the whole batch from stacked eigen-decompositions
        of the state matrices (:func:`_batched_frequency_response`) instead of one stacked
        linear solve per sample; equal to rounding. Default: from :data:`BATCHED_MIN` samples.

    """
    b = model.a.shape[0]
    v = batch_param("speed", speed, b, positive=True)
    sc = batch_param("scale", scale, b, positive=True)
    us = batch_param("intensity", intensity, b, nonnegative=True)
    c = np.asarray(stress_coeff, dtype=float)
    if c.ndim == 2:
        c = c[:, None, :]
    nx = model.n_x
    nq = nx - int(model.rigid_body)
    c = np.broadcast_to(c, (b, c.shape[1], nq))
    use_batch = b >= BATCHED_MIN if batched is None else batched
    # one stacked eigen-decomposition serves the grids' peaks and the modal superposition
    # (numpy's stacked eig gives each matrix the eigenvalues of its own call)
    eig = _stacked_eig(model) if use_batch else None
    if omega is None:
        # per sample: from well below the spectrum's corner V / (1.339 L), where it is flat,
        # to 20 times the highest mode, dense around each natural and aeroelastic frequency
        # (the same number of peaks for every sample, so the grids stack)
        lam = eig[0] if eig is not None else np.linalg.eigvals(model.a)
        peaks = _grid_peaks(model.omega, lam)
        grids = _frequency_grids(peaks, np.maximum(20.0 * peaks.max(axis=1), 1.0),
                                 1e-3 * v / sc)
    else:
        grids = np.broadcast_to(np.asarray(omega, dtype=float), (b, np.shape(omega)[-1]))
        if np.any(np.diff(grids, axis=1) < 0) or np.any(grids[:, 0] < 0):
            raise DomainError("omega must be an increasing grid of frequencies >= 0",
                              quantity="omega")
    ns = model.a.shape[1]
    hresp = np.zeros((b, c.shape[1], grids.shape[1]), dtype=complex)
    eye = np.eye(ns)
    todo = np.arange(b)
    if use_batch:
        todo = _batched_frequency_response(model, grids, c, hresp, eig=eig)
    for s in todo.tolist():
        om = grids[s]
        # unit gust at the first strip: w_g,p = exp(-i omega tau_p)
        delays, weights = _delay_groups(model, s)
        phase = np.exp(-1j * np.outer(om, delays))  # (m, G)
        fg = phase @ weights.T  # (m, nx)
        rhs = fg @ model.b[s].T  # (m, ns)
        lhs = 1j * om[:, None, None] * eye[None] - model.a[s][None]
        states = np.linalg.solve(lhs, rhs[:, :, None])[:, :, 0]  # (m, ns)
        q = states[:, int(model.rigid_body):nx]  # (m, nq)
        hresp[s] = c[s] @ q.T
    # the band [0, omega_0] with the response and spectrum of omega_0 (both flat there)
    om_ext = np.concatenate([np.zeros((b, 1)), grids], axis=1)
    h_ext = np.concatenate([hresp[:, :, :1], hresp], axis=2)
    psd = von_karman_psd(om_ext, sc[:, None], v[:, None])  # (B, m + 1)
    integrand = np.abs(h_ext) ** 2 * psd[:, None, :]
    rms = np.sqrt(np.trapezoid(integrand, om_ext[:, None, :], axis=-1))  # (B, S)
    a_bar = rms.max(axis=1)
    return GustPSDResult(omega=grids, stress_response=hresp, a_bar=a_bar,
                         design_stress=us * a_bar)


def _batched_frequency_response(model: GustModel, grids: np.ndarray, c: np.ndarray,
                                hresp: np.ndarray,
                                eig: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                                ) -> np.ndarray:
    """Stress responses ``H_sigma`` of many samples by modal superposition (fills ``hresp``).

    With ``A = V diag(lambda) V^-1`` (stacked ``numpy.linalg.eig``) the state response to the
    gust groups of delays ``tau_g`` and weights ``W_g`` is
    ``(i omega - A)^-1 B W e = V diag(1 / (i omega - lambda)) V^-1 B W e``, ``e_g =
    exp(-i omega tau_g)``, so ``H_sigma(omega) = sum_j sum_g R_jg e_g / (i omega - lambda_j)``
    with residues ``R = (C V_q)_j (V^-1 B W)_jg``: a few complex operations per frequency
    instead of a linear solve. ``eig`` is :func:`_stacked_eig` of the model (computed if not
    given).
    Returns the samples left to the per-sample solve (eigenvector matrix not safely
    invertible).
    """
    b, ns = model.a.shape[0], model.a.shape[1]
    nx, iq = model.n_x, int(model.rigid_body)
    tau, wts = _batched_delay_groups(model)
    ng = tau.shape[1]
    lam, vec, good = _stacked_eig(model) if eig is None else eig
    vec = np.where(good[:, None, None], vec, np.eye(ns))
    g = np.linalg.solve(vec, (model.b @ wts).astype(complex))        # (B, ns, G)
    cv = c @ vec[:, iq:nx, :]                                         # (B, S, ns)
    nsp = c.shape[1]
    res = (cv[:, :, :, None] * g[:, None, :, :])                      # (B, S, ns, G)
    res = np.transpose(res, (0, 2, 1, 3)).reshape(b, ns, nsp * ng)
    m = grids.shape[1]
    delayed = ng > 1 or bool(np.any(tau))
    h = np.empty((b, m, nsp), dtype=complex)
    # blocks of samples keep the (block, m, ns) work arrays small; einsum rather than a stacked
    # matmul, whose per-matrix BLAS calls of these small shapes are slow and thread-bound
    for lo in range(0, b, _FREQ_BLOCK):
        sl = slice(lo, min(lo + _FREQ_BLOCK, b))
        inv = np.subtract(1j * grids[sl, :, None], lam[sl, None, :])      # (b', m, ns)
        np.reciprocal(inv, out=inv)
        part = np.einsum("bmj,bjr->bmr", inv, res[sl]).reshape(-1, m, nsp, ng)
        if delayed:
            phase = np.exp(-1j * grids[sl, :, None] * tau[sl, None, :])   # (b', m, G)
            h[sl] = np.einsum("bmsg,bmg->bms", part, phase)
        else:
            h[sl] = part[:, :, :, 0]
    hresp[good] = np.transpose(h, (0, 2, 1))[good]
    return np.flatnonzero(~good)


# -- the gust case of a structural model -------------------------------------------------------


@dataclass(frozen=True)
class GustCase:
    """A gust analysis of a structural model: both approaches and the derived histories.

    Attributes
    ----------
    discrete : GustResult
        The 1-cosine gust time histories.
    psd : GustPSDResult
        The power-spectral result.
    tip_deflection : ndarray (B, k)
        Elastic tip deflection in the discrete gust [m].
    mach : ndarray (B,)
        Mach number of the gust condition [-].
    chord : ndarray (B,)
        Mean aerodynamic chord [m] (gust length and reduced time).

    """

    discrete: GustResult
    psd: GustPSDResult
    tip_deflection: np.ndarray
    mach: np.ndarray
    chord: np.ndarray


def gust_of_model(model: StructuralModel, params: Mapping[str, Any],
                  options: Mapping[str, Any],
                  modes: Any = None, n_out: int | None = None,
                  keep_stress: bool = True) -> GustCase:
    """Run both gust approaches of ``[gust]`` on a structural model (B samples).

    The air data are the standard atmosphere's at ``gust.altitude``; the speed is
    ``gust.forward_velocity``. Rigid plunge of half the airplane (half the trim's gross weight)
    plus ``options["gust_modes"]`` modes (default 1, the paper's first bending mode), damping
    ratio ``options["structural_damping"]``, aerodynamics ``options["gust_aero"]``
    (``"unsteady"`` default, or ``"quasi_steady"``).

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
    n_out : int, optional
        Output times of the discrete gust (default: see :func:`discrete_gust_response`).
    keep_stress : bool
        Keep the discrete gust's stress history (see :func:`discrete_gust_response`).

    Returns
    -------
    GustCase

    """
    b = model.batch
    n = int(options["gust_modes"])
    basis = modal_basis(model, n, modes)
    surf = model.surface
    area = np.broadcast_to(np.asarray(surf.area, float), (b, surf.n_points))
    chord = np.broadcast_to(np.asarray(surf.chord, float), area.shape)
    mac = np.einsum("bp,bp->b", area, chord) / area.sum(axis=1)
    rho, sound = isa(batch_param("gust.altitude", params["gust.altitude"], b))
    speed = batch_param("gust.forward_velocity", params["gust.forward_velocity"], b,
                        positive=True)
    mach = speed / sound
    w, wx = model.point_displacement(basis.shapes)
    gm = gust_model(density=rho, speed=speed, mach=mach, area=area, x=surf.x, y=surf.y,
                    w_shapes=w, wx_shapes=wx, omega=basis.omega, chord=mac,
                    mass=half_airplane_mass(model, params, options), coupling=basis.coupling,
                    damping=float(options["structural_damping"]),
                    aero=str(options["gust_aero"]))
    length = batch_param("gust.length_chords", params["gust.length_chords"], b,
                         positive=True) * mac
    disc = discrete_gust_response(gm, speed=speed, u_max=params["gust.max_velocity"],
                                  gust_length=length, stress=basis.stress, n_out=n_out,
                                  keep_stress=keep_stress)
    psd = psd_gust_response(gm, speed=speed, scale=params["gust.turbulence_scale"],
                            intensity=params["gust.design_intensity"],
                            stress_coeff=basis.signed_stress_coefficients())
    tip = np.einsum("bn,bnk->bk", basis.tip, disc.modal)
    return GustCase(discrete=disc, psd=psd, tip_deflection=tip, mach=mach, chord=mac)


@register_analysis("gust", responses={"stress_gust": "Pa", "stress_gust_discrete": "Pa",
                                      "stress_gust_psd": "Pa", "gust_a_bar": "Pa*s/m",
                                      "gust_mach": "dimensionless"})
def gust_analysis(ctx: AnalysisContext) -> dict[str, np.ndarray]:
    """Gust of ``[gust]``: the larger of the discrete-gust and power-spectral stresses."""
    case = gust_of_model(ctx.model, ctx.params, ctx.options,
                         modes=ctx.modes(int(ctx.options["gust_modes"])),
                         keep_stress="gust" in ctx.keep)
    ctx.store["gust"] = case
    return {"stress_gust": np.maximum(case.discrete.max_stress, case.psd.design_stress),
            "stress_gust_discrete": case.discrete.max_stress,
            "stress_gust_psd": case.psd.design_stress, "gust_a_bar": case.psd.a_bar,
            "gust_mach": case.mach}
