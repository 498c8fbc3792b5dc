"""Runway profiles: the 1-cosine bump, the seeded roughness profile, the registry."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing import load_problem
from fuzzywing.analysis.runway import (
    MIN_WAVELENGTH,
    RUNWAY_PROFILES,
    OneMinusCosineBump,
    RoughnessProfile,
    runway_from_problem,
)
from fuzzywing.exceptions import DomainError, UnknownNameError


def test_one_minus_cosine_shape():
    bump = OneMinusCosineBump(height=0.03, length=6.0)
    x = np.array([-1.0, 0.0, 1.5, 3.0, 4.5, 6.0, 7.0])
    # h/2 (1 - cos(2 pi x / L)): 0, h/2, h, h/2, 0 at x = 0, L/4, L/2, 3L/4, L
    np.testing.assert_allclose(bump(x), [0, 0, 0.015, 0.03, 0.015, 0, 0], atol=1e-15)
    # smooth entry and exit: zero slope at both ends
    np.testing.assert_allclose(bump.slope(np.array([0.0, 6.0]), dx=1e-6), 0.0, atol=1e-6)


def test_roughness_profile_is_seeded():
    a = RoughnessProfile(coefficient=1.5e-6, length=30.0, seed=3)
    b = RoughnessProfile(coefficient=1.5e-6, length=30.0, seed=3)
    c = RoughnessProfile(coefficient=1.5e-6, length=30.0, seed=4)
    x = np.linspace(0, 30, 500)
    np.testing.assert_array_equal(a(x), b(x))
    assert not np.allclose(a(x), c(x))
    assert np.all(a(np.array([-1.0, 31.0])) == 0.0)


def test_roughness_amplitudes_follow_the_spectrum():
    # Each harmonic carries Phi(Omega) dOmega of mean square (Phi = C / Omega^2, Houbolt):
    # the total equals the spectrum's integral over the band, by the rectangle rule
    c, length = 1.5e-6, 30.0
    prof = RoughnessProfile(coefficient=c, length=length, seed=1)
    lo, hi = 2 * np.pi / length, 2 * np.pi / MIN_WAVELENGTH
    d_om = lo / 2  # two harmonics per fundamental spacing (runway module)
    grid = np.arange(lo, hi + 0.5 * d_om, d_om)
    assert prof.rms() ** 2 == pytest.approx(np.sum(c / grid**2) * d_om, rel=1e-12)
    # 1/Omega^2 falls, so the integral over the band lies between the right and left sums
    integral = c * (1 / lo - 1 / (hi + d_om))
    assert np.sum(c / grid[1:] ** 2) * d_om < integral < prof.rms() ** 2
    # and the ensemble mean square of generated profiles matches the harmonic sum
    x = np.linspace(0.2 * length, 0.8 * length, 3000)
    ms = np.mean([np.mean(RoughnessProfile(c, length, seed=s)(x) ** 2) for s in range(40)])
    assert ms == pytest.approx(prof.rms() ** 2, rel=0.15)
    # scaling C by 4 doubles the elevation
    np.testing.assert_allclose(RoughnessProfile(4 * c, length, seed=1)(x), 2 * prof(x))


def test_registry_and_problem_defaults():
    assert set(RUNWAY_PROFILES) == {"one_minus_cosine", "psd"}
    prob = load_problem("example1")
    params = prob.nominal()
    bump = runway_from_problem(params, prob.options)
    assert isinstance(bump, OneMinusCosineBump)
    assert bump.height == pytest.approx(0.1 * 0.3048)  # [options.runway] bump_height = 0.1 ft
    rough = runway_from_problem(params, {**prob.options, "runway_profile": "psd"})
    assert isinstance(rough, RoughnessProfile)
    with pytest.raises(UnknownNameError) as err:
        runway_from_problem(params, {"runway_profile": "cobblestones"})
    assert "one_minus_cosine" in str(err.value) and "psd" in str(err.value)


@pytest.mark.parametrize("make,quantity", [
    (lambda: OneMinusCosineBump(np.nan, 6.0), "bump_height"),
    (lambda: OneMinusCosineBump(0.03, 0.0), "bump_length"),
    (lambda: RoughnessProfile(-1e-6, 30.0), "roughness_coefficient"),
    (lambda: RoughnessProfile(1e-6, np.inf), "bump_length"),
])
def test_bad_profile_data(make, quantity):
    with pytest.raises(DomainError) as err:
        make()
    assert err.value.quantity == quantity
