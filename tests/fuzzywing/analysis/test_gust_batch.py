"""A design's gust responses do not depend on the batch it is analysed in.

Every sample takes the same steps whatever its batch: its own time step, duration and frequency
grid, its own eigen-decomposition, and sums in which the batch's padding (to the longest time
grid, the most delay groups, the widest set of grid peaks) adds exact zeros after the sample's
own terms. So the results can differ by rounding at most (measured: not at all, bit for bit);
the tests ask 1e-12 relative.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from reference_gust import random_gust_model, sample_of

import fuzzywing as fw
from fuzzywing.analysis.gust import discrete_gust_response, psd_gust_response

KEYS = ("stress_gust_discrete", "stress_gust_psd", "gust_a_bar")


@pytest.fixture(scope="module")
def example1_alone():
    """Example 1's problem and its gust responses at the initial design, a batch of one."""
    prob = fw.load_problem("example1")
    return prob, fw.analyze(prob, analyses=("gust",))


@pytest.mark.parametrize("b", [2, 8, 1000])
def test_example1_alone_and_among_random_designs(b, example1_alone):
    # the initial design with nominal data placed among b - 1 designs within +-5 % and
    # Young's modulus and semispan within +-2 % (seeded): only the gust analysis and the modes
    # it needs run
    prob, alone = example1_alone
    rng = np.random.default_rng(b)
    x0 = prob.design.x0
    x = x0[None, :] * (1 + 0.05 * rng.uniform(-1, 1, (b, x0.size)))
    keys = ("material.youngs_modulus", "geometry.semispan")
    params = {k: prob.value(k) * (1 + 0.02 * rng.uniform(-1, 1, b)) for k in keys}
    at = b // 2
    x[at] = x0
    for k in keys:
        params[k][at] = prob.value(k)
    batch = fw.analyze(prob, x, params, analyses=("gust",))
    for key in KEYS:
        assert np.ptp(batch[key]) > 0  # the others differ from it
        np.testing.assert_allclose(batch[key][at], alone[key][0], rtol=1e-12, atol=0)


def test_samples_of_a_gust_model_alone_and_together():
    # samples that pad each other: arrival delays with 1 to 6 groups, an overdamped sample
    # whose modes are no frequency-grid peaks (fewer peaks than the others), different time
    # steps and durations. Each sample's discrete and PSD results alone and in the batch.
    gm = random_gust_model(4, 41, damping=np.array([0.02, 2.5, 0.0, 0.05]))
    rng = np.random.default_rng(42)
    delay = np.round(rng.uniform(0, 0.02, gm.delay.shape), 3)
    delay[1] = 0.0
    gm = dataclasses.replace(gm, delay=delay)
    disc = {"speed": 150.0, "u_max": 3.0, "gust_length": np.array([10.0, 25.0, 40.0, 5.0]),
            "stress": np.array([[[1e5, -3e4]]] * 4)}
    psd = {"speed": 150.0, "scale": 700.0, "intensity": 3.0,
           "stress_coeff": np.array([[[1e5, -3e4]]] * 4)}
    together_d = discrete_gust_response(gm, **disc)
    together_p = psd_gust_response(gm, **psd)
    widths = []
    for s in range(4):
        one = sample_of(gm, s)
        d = discrete_gust_response(one, **{**disc, "gust_length": disc["gust_length"][s],
                                           "stress": disc["stress"][s:s + 1]})
        p = psd_gust_response(one, **{**psd, "stress_coeff": psd["stress_coeff"][s:s + 1]})
        k = d.t.shape[1]
        widths.append((k, p.omega.shape[1]))
        np.testing.assert_allclose(together_d.modal[s, :, :k], d.modal[0], rtol=0,
                                   atol=1e-12 * np.abs(d.modal).max())
        np.testing.assert_allclose(together_d.max_stress[s], d.max_stress[0], rtol=1e-12)
        np.testing.assert_allclose(together_p.a_bar[s], p.a_bar[0], rtol=1e-12)
    # the batch was padded in both time and frequency
    assert min(w[0] for w in widths) < together_d.t.shape[1]
    assert min(w[1] for w in widths) < together_p.omega.shape[1]
