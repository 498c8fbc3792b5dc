"""The discrete 1-cosine gust of the production path against the per-sample oracle.

The production integrates the whole batch in the eigen-coordinates of the stacked state
matrices (``phi`` functions of the eigenvalues); the oracle (``reference_gust``) discretizes one
sample by the matrix exponential of the augmented matrix and runs ``lfilter`` on the
eigen-coordinates of the step matrix. They agree to the oracle's own error: for these models
(eigenvector condition numbers up to 2e5) the oracle's histories are off by up to 5e-11 of
their peak against an extended-precision recursion from scipy's ``expm``, which the production
meets to 3e-14. Hence 1e-10 of each history's peak, far below any modelling effect (the time
step's is 1e-4).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from reference_gust import discrete_gust, random_gust_model, scalar, spy_on_gust_inputs

from fuzzywing.analysis._dynamics import modal_basis, stress_history
from fuzzywing.analysis.gust import discrete_gust_response, gust_of_model

RTOL = 1e-10  # of each history's peak; see the module docstring


def _compare(result, gm, kwargs, stress=None):
    """Assert that each sample's histories equal the oracle's on its own time grid.

    Returns the number of output times of each sample's own grid.
    """
    b = gm.a.shape[0]
    oracle_q = np.zeros_like(result.modal)
    counts = []
    for s in range(b):
        t, x = discrete_gust(gm, s, speed=scalar(kwargs, "speed", s),
                             u_max=scalar(kwargs, "u_max", s),
                             gust_length=scalar(kwargs, "gust_length", s))
        k = t.size
        np.testing.assert_allclose(result.t[s, :k], t, rtol=1e-14, atol=0)
        iq = int(gm.rigid_body)
        q = result.modal[s, :, :k]
        peak = np.abs(x[iq:]).max()
        assert peak > 0
        assert np.abs(q - x[iq:]).max() <= RTOL * peak
        if gm.rigid_body:
            assert np.abs(result.plunge[s, :k] - x[0]).max() <= RTOL * np.abs(x[0]).max()
        # beyond its own duration a sample of a longer batch holds zeros
        assert not np.any(result.modal[s, :, k:]) and not np.any(result.plunge[s, k:])
        oracle_q[s, :, :k] = x[iq:]
        counts.append(k)
    if stress is not None:
        ref = stress_history(stress, oracle_q)
        assert result.stress is not None
        np.testing.assert_allclose(result.stress, ref, rtol=0,
                                   atol=RTOL * np.abs(ref).max())
        np.testing.assert_allclose(result.max_stress, ref.max(axis=1), rtol=RTOL)
    return counts


def test_example1_discrete_gust_matches_the_oracle(nominal_params):
    # Example 1 at its initial design (a batch of one): states and stress history
    from fuzzywing import load_problem
    from fuzzywing.structure import build_model

    prob = load_problem("example1")
    params = nominal_params(prob)
    model = build_model(prob, prob.design.x0[None, :], params)
    modes = model.modes(int(prob.options["gust_modes"]))
    with spy_on_gust_inputs() as seen:
        case = gust_of_model(model, params, prob.options, modes)
    gm, kwargs = seen["discrete"]
    _compare(case.discrete, gm, kwargs, stress=modal_basis(model, gm.n_x - 1, modes).stress)


@pytest.mark.parametrize("options", [{}, {"gust_aero": "quasi_steady", "gust_modes": 2}])
def test_varied_designs_match_the_oracle(options, varied_example1):
    # varied Example 1 designs and data in one batch (each sample its own step and duration,
    # the batch padded to the longest): every sample's histories and peak against the oracle
    b = 5
    prob, model, params = varied_example1(b, 6, ("material.youngs_modulus", "geometry.semispan"))
    opts = {**prob.options, **options}
    modes = model.modes(3)
    with spy_on_gust_inputs() as seen:
        case = gust_of_model(model, params, opts, modes)
    gm, kwargs = seen["discrete"]
    assert np.ptp(case.discrete.max_stress) > 0.01 * case.discrete.max_stress.mean()
    counts = _compare(case.discrete, gm, kwargs,
                      stress=modal_basis(model, gm.n_x - 1, modes).stress)
    assert min(counts) < max(counts) == case.discrete.t.shape[1]


def test_delayed_gust_groups_match_the_oracle():
    # made-up arrival delays (a swept wing's penetration), a different number of delay groups
    # per sample: the gust force summed group by group against the oracle's np.unique groups
    gm = random_gust_model(4, 21)
    rng = np.random.default_rng(22)
    delay = np.round(rng.uniform(0, 0.02, gm.delay.shape), 3)
    delay[1] = 0.0  # one group
    delay[2, :3] = delay[2, 3:]  # three groups
    gm = dataclasses.replace(gm, delay=delay)
    kwargs = {"speed": 150.0, "u_max": np.array([3.0, 2.0, 3.5, 1.0]), "gust_length": 25.0}
    coef = np.ones((4, 1, 2)) * 1e5  # stresses of the two modes at one point [Pa]
    res = discrete_gust_response(gm, stress=coef, **kwargs)
    _compare(res, gm, kwargs, stress=coef)
