"""Air data of a flight condition from the problem's parameters.

The paper states density, pressure and speed of sound at each condition (Table 1); no standard
atmosphere model is needed. The speed of sound defaults to ``sqrt(gamma p / rho)`` (ideal gas)
when the problem does not state it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from fuzzywing.exceptions import DomainError

__all__ = ["AirData", "air_data"]


@dataclass(frozen=True)
class AirData:
    """Air data of one flight condition; every field an array (B,) in SI.

    Attributes
    ----------
    density : numpy.ndarray
        Air density [kg/m^3].
    speed_of_sound : numpy.ndarray
        Speed of sound [m/s].
    gamma : numpy.ndarray
        Ratio of specific heats [-].
    mach : numpy.ndarray
        Flight Mach number of the condition [-].

    """

    density: np.ndarray
    speed_of_sound: np.ndarray
    gamma: np.ndarray
    mach: np.ndarray

    @property
    def dynamic_pressure(self) -> np.ndarray:
        """``rho U^2 / 2`` at the condition's Mach number [Pa]."""
        return 0.5 * self.density * (self.mach * self.speed_of_sound) ** 2


def _positive(params: Mapping[str, np.ndarray], key: str) -> np.ndarray:
    value = np.asarray(params[key], float)
    if np.any(~np.isfinite(value) | (value <= 0)):
        raise DomainError(f"{key} must be positive and finite", quantity=key)
    return value


def _positive_all(params: Mapping[str, np.ndarray], keys: list[str]) -> list[np.ndarray]:
    """:func:`_positive` of every key, with one test of them all when they pass."""
    values = [np.asarray(params[k], float) for k in keys]
    if all(v.shape == (1,) for v in values):  # one sample: its floats tested directly
        ok = all(math.isfinite(x) and x > 0 for x in (v.item() for v in values))
    else:
        flat = np.concatenate([v.ravel() for v in values])
        ok = bool(np.all(np.isfinite(flat) & (flat > 0)))
    if not ok:
        for k in keys:
            _positive(params, k)  # raises for the first bad key, naming it
    return values


def air_data(params: Mapping[str, np.ndarray], section: str = "flight") -> AirData:
    """Air data of ``[section]`` (``flight.density``, ``flight.speed_of_sound``, ...)."""
    pre = f"{section}."
    has_gamma = pre + "ratio_of_specific_heats" in params
    has_a = pre + "speed_of_sound" in params
    read = [pre + "density"]  # in the order of the checks
    if has_gamma:
        read.append(pre + "ratio_of_specific_heats")
    read.append(pre + ("speed_of_sound" if has_a else "pressure"))
    read.append(pre + "mach")
    values = _positive_all(params, read)
    rho, mach = values[0], values[-1]
    gamma = values[1] if has_gamma else np.full_like(rho, 1.4)
    a = values[-2] if has_a else np.sqrt(gamma * values[-2] / rho)
    fields = (rho, a, gamma, mach)
    b = rho.shape if a.shape == gamma.shape == mach.shape == rho.shape else \
        np.broadcast_shapes(*(v.shape for v in fields))
    return AirData(*((v if v.shape == b else np.broadcast_to(v, b)).astype(float)
                     for v in fields))
