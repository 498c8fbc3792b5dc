"""The power-spectral gust response of the production path against the per-sample oracle.

The production forms every sample's frequency response by modal superposition over the
stacked eigen-decompositions of the state matrices; the oracle (``reference_gust``) solves
``(i omega I - A) s = B f_g`` at each frequency. For these models (eigenvector condition
numbers up to 2e5) they agree to 7e-13 of each transfer function's peak and 4e-14 in
``a_bar`` (measured); the tolerance 1e-11 leaves a margin of ten.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from reference_gust import a_bar, frequency_response, random_gust_model, scalar, spy_on_gust_inputs

from fuzzywing.analysis.gust import frequency_grid, gust_of_model, psd_gust_response
from fuzzywing.analysis.gust.model import _stacked_eig
from fuzzywing.analysis.gust.psd import _frequency_grids, _grid_peaks

RTOL = 1e-11  # see the module docstring


def _compare(result, gm, kwargs):
    """Assert that each sample's transfer function and ``a_bar`` equal the oracle's."""
    c = np.asarray(kwargs["stress_coeff"], dtype=float)
    for s in range(gm.a.shape[0]):
        om = result.omega[s]
        h = frequency_response(gm, s, om, c[s] if c.ndim == 3 else c[s][None])
        scale = np.abs(h).max(axis=1, keepdims=True)
        assert np.all(np.abs(result.stress_response[s] - h) <= RTOL * scale), s
        ref = a_bar(om, h, scale=scalar(kwargs, "scale", s), speed=scalar(kwargs, "speed", s))
        assert result.a_bar[s] == pytest.approx(ref, rel=RTOL)
        assert result.design_stress[s] == pytest.approx(
            scalar(kwargs, "intensity", s) * ref, rel=RTOL)


def test_example1_psd_matches_the_oracle(nominal_params):
    # Example 1 at its initial design (a batch of one): H_sigma on its grid and a_bar
    from fuzzywing import load_problem
    from fuzzywing.structure import build_model

    prob = load_problem("example1")
    params = nominal_params(prob)
    model = build_model(prob, prob.design.x0[None, :], params)
    with spy_on_gust_inputs() as seen:
        case = gust_of_model(model, params, prob.options,
                             model.modes(int(prob.options["gust_modes"])))
    gm, kwargs = seen["psd"]
    _compare(case.psd, gm, kwargs)


@pytest.mark.parametrize("delayed", [False, True])
def test_varied_designs_match_the_oracle(delayed, varied_example1):
    # varied Example 1 designs and data, three modes; with made-up gust delays (a swept wing's
    # penetration, a few groups per sample) the phase factors of the delay groups are exercised
    b = 4
    prob, model, params = varied_example1(b, 5, ("material.youngs_modulus", "geometry.semispan"))
    with spy_on_gust_inputs() as seen:
        case = gust_of_model(model, params, {**prob.options, "gust_modes": 3}, model.modes(3))
    gm, kwargs = seen["psd"]
    res = case.psd
    if delayed:
        rng = np.random.default_rng(5)
        gm = dataclasses.replace(gm, delay=np.round(rng.uniform(0, 0.02, gm.delay.shape), 3))
        res = psd_gust_response(gm, **kwargs)
    assert np.ptp(res.a_bar) > 0.01 * res.a_bar.mean()
    _compare(res, gm, kwargs)


def test_defective_sample_is_solved_directly():
    # one sample's state matrix a Jordan block: it takes the direct solve, the others the modal
    # superposition; all against the oracle
    gm = random_gust_model(3, 31)
    ns = gm.a.shape[1]
    a = gm.a.copy()
    a[0] = -5.0 * np.eye(ns) + np.eye(ns, k=1)
    gm = dataclasses.replace(gm, a=a)
    np.testing.assert_array_equal(_stacked_eig(gm)[2], [False, True, True])
    kwargs = {"speed": 150.0, "scale": 700.0, "intensity": 3.0,
              "stress_coeff": np.array([[[1e5, -3e4]]] * 3)}
    _compare(psd_gust_response(gm, **kwargs), gm, kwargs)


def test_batched_frequency_grids_equal_the_per_sample_grid():
    # the vectorized peaks (distinct natural and aeroelastic frequencies, padded by the largest)
    # and grids against np.unique + np.pad + frequency_grid per sample
    rng = np.random.default_rng(12)
    b = 5
    omega = rng.uniform(5, 50, (b, 2))
    omega[1, 1] = omega[1, 0]  # a repeated natural frequency
    pair = rng.uniform(-2, -0.1, (b, 2)) + 1j * rng.uniform(1, 80, (b, 2))
    lam = np.concatenate([pair, pair.conj(), rng.uniform(-30, -1, (b, 3)) + 0j], axis=1)
    lam[2, 0] = lam[2, 2] = -1.0 + 1j * omega[2, 0]  # an imaginary part equal to a mode
    lam[2, 2] = lam[2, 0].conjugate()
    lam[3, 1] = lam[3, 3] = -0.5 + 0j  # a pair turned real: fewer peaks in this sample
    peaks = _grid_peaks(omega, lam)
    lo = rng.uniform(1e-3, 1e-2, b)
    hi = np.maximum(20.0 * peaks.max(axis=1), 1.0)
    grids = _frequency_grids(peaks, hi, lo)
    rows = [np.unique(np.concatenate([omega[s], lam[s].imag[lam[s].imag > 1e-9]]))
            for s in range(b)]
    width = max(r.size for r in rows)
    assert peaks.shape == (b, width) and rows[3].size < width
    for s, r in enumerate(rows):
        np.testing.assert_array_equal(peaks[s], np.pad(r, (0, width - r.size), mode="edge"))
        np.testing.assert_array_equal(grids[s], frequency_grid(peaks[s], hi[s], omega_min=lo[s]))


def test_default_frequency_grid_is_converged_for_example1(nominal_params):
    # the per-sample grid (log-spaced + dense near the natural and aeroelastic frequencies)
    # against 400,000 log-spaced points
    from fuzzywing import load_problem
    from fuzzywing.structure import build_model

    prob = load_problem("example1")
    params = nominal_params(prob)
    model = build_model(prob, prob.design.x0[None, :], params)
    with spy_on_gust_inputs() as seen:
        gust_of_model(model, params, prob.options, model.modes(1))
    gm, kwargs = seen["psd"]
    default = psd_gust_response(gm, **kwargs)
    fine = psd_gust_response(gm, **{**kwargs, "omega": np.geomspace(1e-5, 1e4, 400_000)})
    assert default.a_bar[0] == pytest.approx(fine.a_bar[0], rel=1e-3)
