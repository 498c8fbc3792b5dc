"""Air data from a problem's parameters: the values handed on, the ideal-gas speed of sound,
and the refusal of a value that is not positive and finite, naming its parameter.

The speed of sound without a stated value is ``sqrt(gamma p / rho)`` (ideal gas; e.g.
Anderson, *Modern Compressible Flow*, Eq. 3.18); 1.4 is the ratio of specific heats when none
is given. Both routes of the check are covered: one sample (tested on its floats) and a batch.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzywing.atmosphere import air_data
from fuzzywing.exceptions import DomainError

# Table 1 of the paper at 35,000 ft in SI: density [kg/m^3], pressure [Pa], Mach number
RHO, P, MACH = 0.3796, 23842.0, 2.0


def _params(b: int, **values: float | np.ndarray) -> dict[str, np.ndarray]:
    return {f"flight.{k}": np.broadcast_to(np.asarray(v, float), (b,)).copy()
            for k, v in values.items()}


@pytest.mark.parametrize("b", [1, 3])
def test_the_speed_of_sound_of_an_ideal_gas_and_the_default_gamma(b):
    air = air_data(_params(b, density=RHO, pressure=P, mach=MACH))
    assert air.speed_of_sound.shape == (b,)
    np.testing.assert_allclose(air.speed_of_sound, math.sqrt(1.4 * P / RHO), rtol=1e-15)
    np.testing.assert_array_equal(air.gamma, np.full(b, 1.4))
    air = air_data(_params(b, density=RHO, pressure=P, mach=MACH, ratio_of_specific_heats=1.3))
    np.testing.assert_allclose(air.speed_of_sound, math.sqrt(1.3 * P / RHO), rtol=1e-15)
    # a stated speed of sound is taken as it is, and q = rho (M a)^2 / 2
    air = air_data(_params(b, density=RHO, speed_of_sound=295.0, mach=MACH))
    np.testing.assert_array_equal(air.speed_of_sound, np.full(b, 295.0))
    np.testing.assert_allclose(air.dynamic_pressure, 0.5 * RHO * (MACH * 295.0) ** 2,
                               rtol=1e-15)


def test_the_fields_are_new_arrays_of_the_batch():
    params = _params(2, density=RHO, speed_of_sound=295.0, mach=[1.5, 2.5])
    params["flight.density"] = np.array(RHO)  # a scalar beside arrays (2,): broadcast
    air = air_data(params)
    for field in (air.density, air.speed_of_sound, air.gamma, air.mach):
        assert field.shape == (2,) and field.dtype == np.float64
    np.testing.assert_array_equal(air.mach, [1.5, 2.5])
    assert not np.shares_memory(air.mach, params["flight.mach"])


@pytest.mark.parametrize("b", [1, 3])
@pytest.mark.parametrize("key", ["density", "speed_of_sound", "mach"])
@pytest.mark.parametrize("bad", [0.0, -1.0, np.nan, np.inf])
def test_a_value_that_is_not_positive_and_finite_is_refused_by_name(b, key, bad):
    values = dict(density=RHO, speed_of_sound=295.0, mach=MACH)
    column = np.full(b, values[key])
    column[-1] = bad  # one bad sample is enough
    values[key] = column
    with pytest.raises(DomainError) as info:
        air_data(_params(b, **values))
    assert str(info.value) == f"flight.{key} must be positive and finite"
    assert info.value.quantity == f"flight.{key}"


def test_the_section_names_the_parameters():
    params = {"landing.density": np.array([1.225]), "landing.pressure": np.array([101325.0]),
              "landing.mach": np.array([0.2])}
    air = air_data(params, "landing")
    np.testing.assert_allclose(air.speed_of_sound, math.sqrt(1.4 * 101325.0 / 1.225),
                               rtol=1e-15)
    params["landing.pressure"] = np.array([-1.0])
    with pytest.raises(DomainError, match="landing.pressure must be positive and finite"):
        air_data(params, "landing")
