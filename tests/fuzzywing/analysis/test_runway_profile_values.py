"""Runway profiles point by point: the roughness profile against its stated recipe, the bump's
slope against its derivative, and the batch data a profile is built from."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.analysis.runway import (
    MIN_WAVELENGTH,
    OneMinusCosineBump,
    RoughnessProfile,
    RunwayProfile,
    runway_from_problem,
)
from fuzzywing.exceptions import DomainError, UnknownNameError


def _houbolt_profile(c: float, length: float, seed: int, x: np.ndarray) -> np.ndarray:
    """The roughness profile written out from its definition (the runway module's docstring).

    Harmonics at the spatial frequencies 2 pi / L, 2 pi / L + pi / L, ... up to
    2 pi / MIN_WAVELENGTH (two per fundamental spacing), each of mean square
    a^2 / 2 = Phi(Omega) dOmega with Houbolt's Phi = C / Omega^2, phases uniform on [0, 2 pi)
    from default_rng(seed); a cosine taper 0.5 (1 - cos(pi d / w)) over w = MIN_WAVELENGTH
    from each end (d the distance to the nearer end), zero outside [0, L].
    """
    d_om = np.pi / length
    n = int(np.floor((2.0 * np.pi / MIN_WAVELENGTH - 2.0 * np.pi / length) / d_om + 1e-9)) + 1
    om = 2.0 * np.pi / length + d_om * np.arange(n)
    ph = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, n)
    amp = np.sqrt(2.0 * c * d_om) / om
    out = np.zeros_like(x)
    for i, xi in enumerate(x):
        if 0.0 <= xi <= length:
            d = min(xi, length - xi)
            taper = 0.5 * (1.0 - np.cos(np.pi * min(d / MIN_WAVELENGTH, 1.0)))
            out[i] = taper * float(np.sum(amp * np.cos(om * xi + ph)))
    return out


@pytest.mark.parametrize("length,seed", [(3.0, 1), (12.5, 7)])
def test_roughness_profile_is_its_harmonic_sum_with_tapered_ends(length, seed):
    c = 2e-6
    prof = RoughnessProfile(coefficient=c, length=length, seed=seed)
    # more points than one evaluation block (4,096), the ends, the tapers and outside
    x = np.concatenate([np.linspace(-0.5, length + 0.5, 5000), [0.0, 0.1, 0.25, length - 0.25,
                                                               length]])
    ref = _houbolt_profile(c, length, seed, x)
    np.testing.assert_allclose(prof(x), ref, rtol=1e-10, atol=1e-13 * np.abs(ref).max())
    np.testing.assert_array_equal(prof(np.array([0.0, length])), 0.0)
    # the mean square of the harmonics: sum a^2 / 2
    d_om = np.pi / length
    om = np.arange(2 * np.pi / length, 2 * np.pi / MIN_WAVELENGTH + 0.5 * d_om, d_om)
    assert prof.rms() ** 2 == pytest.approx(np.sum(c / om**2) * d_om, rel=1e-12)
    # any input shape comes back in that shape
    grid = x[:12].reshape(3, 4)
    np.testing.assert_allclose(prof(grid), ref[:12].reshape(3, 4), rtol=1e-10, atol=1e-16)


def test_a_smooth_roughness_is_zero_and_the_stretch_must_exceed_the_shortest_wave():
    np.testing.assert_array_equal(RoughnessProfile(0.0, 5.0)(np.linspace(0, 5, 11)), 0.0)
    for length in (MIN_WAVELENGTH, 0.2, np.nan):
        with pytest.raises(DomainError) as err:
            RoughnessProfile(1e-6, length)
        assert err.value.quantity == "bump_length"
    RoughnessProfile(1e-6, MIN_WAVELENGTH * (1 + 1e-9))  # just longer: accepted
    with pytest.raises(DomainError) as err:
        RoughnessProfile(np.nan, 5.0)
    assert err.value.quantity == "roughness_coefficient"


def test_bump_slope_is_the_derivative_of_the_bump():
    # r = h/2 (1 - cos(2 pi x / L)): r' = (pi h / L) sin(2 pi x / L); the central difference of
    # step 1e-4 m is exact to (dx * 2 pi / L)^2 / 6 ~ 1e-9 relative on a 6 m bump
    bump = OneMinusCosineBump(height=0.03, length=6.0)
    x = np.array([0.5, 1.5, 2.0, 4.0, 5.9])
    exact = np.pi * 0.03 / 6.0 * np.sin(2 * np.pi * x / 6.0)
    np.testing.assert_allclose(bump.slope(x), exact, rtol=1e-8)
    np.testing.assert_allclose(bump.slope(list(x)), exact, rtol=1e-8)
    # a dip (negative height) is a bump too; a bump of infinite height or length is not
    np.testing.assert_allclose(OneMinusCosineBump(-0.02, 4.0)(np.array([2.0])), [-0.02])
    for h, length, name, text in ((np.inf, 4.0, "bump_height", "must be finite"),
                                  (0.02, np.inf, "bump_length", "must be > 0"),
                                  (0.02, -1.0, "bump_length", "must be > 0")):
        with pytest.raises(DomainError) as err:
            OneMinusCosineBump(h, length)
        assert err.value.quantity == name
        assert str(err.value) == f"runway {name} {text}"
    assert RunwayProfile().shortest_wavelength is None
    # the bump's elevation keeps the input's shape
    assert bump(np.zeros((2, 3))).shape == (2, 3)


def _params(**over):
    base = {"options.runway.bump_height": np.array([0.03, 0.03]),
            "options.runway.bump_length": np.array([6.0, 6.0]),
            "options.runway.roughness_coefficient": np.array([2e-6, 2e-6])}
    return {**base, **over}


def test_a_profile_is_built_from_one_value_shared_by_the_batch():
    bump = runway_from_problem(_params(), {"runway_profile": "one_minus_cosine"})
    assert (bump.height, bump.length) == (0.03, 6.0)
    # equal to 1e-12 relative counts as shared
    near = _params(**{"options.runway.bump_length": np.array([6.0, 6.0 * (1 + 1e-13)])})
    assert runway_from_problem(near, {"runway_profile": "one_minus_cosine"}).length == 6.0
    for key, value, text in (
            ("options.runway.bump_length", np.array([6.0, 6.1]), "the same for every sample"),
            ("options.runway.bump_height", np.array([0.03, np.nan]), "must be finite"),
            ("options.runway.bump_height", np.array([]), "must be finite")):
        with pytest.raises(DomainError) as err:
            runway_from_problem(_params(**{key: value}), {"runway_profile": "one_minus_cosine"})
        assert err.value.quantity == key.rpartition(".")[2]
        assert key in str(err.value) and text in str(err.value)
    with pytest.raises(UnknownNameError) as err:
        runway_from_problem(_params(), {"runway_profile": "gravel"})
    assert "runway profile" in str(err.value) and "gravel" in str(err.value)
    # the roughness profile takes its seed from the options
    opts = {"runway_profile": "psd", "runway.seed": 5}
    rough = runway_from_problem(_params(), opts)
    assert (rough.coefficient, rough.length, rough.seed) == (2e-6, 6.0, 5)
