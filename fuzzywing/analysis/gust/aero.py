"""Air data, strip-theory lift and the indicial and turbulence functions of the gust analysis.

The standard atmosphere at the gust altitude, the Prandtl-Glauert lift slope, R. T. Jones's
exponential forms of Wagner's and Kussner's functions, the quasi-static gust load of a
restrained wing, and the von Karman vertical-gust spectrum with the RMS of a response to it.
"""

from __future__ import annotations

import math

import numpy as np

from fuzzywing.exceptions import DomainError

__all__ = [
    "KUSSNER",
    "VON_KARMAN_CONSTANT",
    "WAGNER",
    "isa",
    "lift_slope",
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
    """Prandtl-Glauert 2-D lift slope ``2 pi / sqrt(1 - M^2)`` [1/rad] for ``0 <= M < 0.95``."""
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
