"""The first-order-hold integrator of the discrete gust against the per-sample oracle."""

from __future__ import annotations

import dataclasses

import mpmath
import numpy as np
import pytest
from reference_gust import SPEED, delay_groups, foh_response, random_gust_model

from fuzzywing.analysis._numerics import expm_small
from fuzzywing.analysis.gust import one_minus_cosine_gust
from fuzzywing.analysis.gust.hold import _hold_response, _phi, _stacked_expm
from fuzzywing.analysis.gust.model import _delay_groups, _stacked_eig


def test_small_matrix_exponential_matches_scipy():
    # the oracle's matrix exponential (and the landing case's)
    import scipy.linalg

    rng = np.random.default_rng(7)
    for n, scale in ((2, 0.1), (6, 3.0), (16, 40.0)):
        a = rng.normal(size=(n, n)) * scale
        ref = scipy.linalg.expm(a)
        np.testing.assert_allclose(expm_small(a), ref, rtol=0, atol=1e-11 * np.abs(ref).max())
    # a nilpotent (defective) matrix: exp([[0, t], [0, 0]]) = [[1, t], [0, 1]]
    np.testing.assert_allclose(expm_small(np.array([[0.0, 2.5], [0.0, 0.0]])),
                               [[1.0, 2.5], [0.0, 1.0]], atol=1e-15)


def test_stacked_matrix_exponential_matches_the_single_matrix_routine():
    # matrices of very different norms (different scalings 2^-s) in one stack
    rng = np.random.default_rng(7)
    a = rng.normal(size=(4, 5, 5)) * np.array([0.01, 1.0, 30.0, 0.0])[:, None, None]
    out = _stacked_expm(a)
    for i in range(4):
        np.testing.assert_allclose(out[i], expm_small(a[i]), rtol=1e-12, atol=1e-14)


def test_phi_functions_match_high_precision_values():
    # phi_1 = (e^z - 1)/z and phi_2 = (e^z - 1 - z)/z^2 in 50-digit arithmetic, on both sides
    # of |z| = 1 (series inside, closed forms outside), at 0 (1 and 1/2) and tiny |z|, where
    # the closed forms would cancel
    z = np.array([0.0, 1e-12, -1e-6 + 2e-6j, -0.1, 0.05j, -0.3 + 0.9j, 0.999, -1.001,
                  1.0 + 1.0j, -3.0 + 40.0j, -60.0, 5.0])
    phi1, phi2 = _phi(z)
    with mpmath.workdps(50):
        for zi, p1, p2 in zip(z, phi1, phi2, strict=True):
            w = mpmath.mpc(zi.real, zi.imag)
            if w == 0:
                r1, r2 = mpmath.mpf(1), mpmath.mpf(1) / 2
            else:
                r1, r2 = mpmath.expm1(w) / w, (mpmath.expm1(w) - w) / w**2
            assert abs(complex(p1) - complex(r1)) <= 4e-16 * abs(complex(r1))
            assert abs(complex(p2) - complex(r2)) <= 4e-16 * abs(complex(r2))


@pytest.mark.parametrize("aero", ["unsteady", "quasi_steady"])
def test_hold_response_matches_the_per_sample_oracle(aero):
    # random models, one sample's state matrix replaced by a Jordan block (defective: the
    # state recursion from the stacked matrix exponential), the others in eigen-coordinates
    # with the phi functions; against the oracle's augmented matrix exponential and lfilter
    # (its plain loop for the defective sample). The oracle is the less accurate of the two:
    # its exponential of the augmented matrix, scaled by 2^-5 and squared back, carries up to
    # 1.5e-11 of the peak into the plunge's history (measured against an extended-precision
    # recursion from scipy's expm, which the production meets to 1.3e-13), so 5e-11
    gm = random_gust_model(5, 14, aero=aero)
    ns = gm.a.shape[1]
    a = gm.a.copy()
    a[3] = -5.0 * np.eye(ns) + np.eye(ns, k=1)
    gm = dataclasses.replace(gm, a=a)
    eig = _stacked_eig(gm)
    np.testing.assert_array_equal(eig[2], [True, True, True, False, True])
    tau, wts = _delay_groups(gm)
    t = np.linspace(0.0, 0.5, 301)
    wg = one_minus_cosine_gust(SPEED * (t[None, None, :] - tau[:, :, None]), 3.0, 20.0)
    u = np.matmul(wts, wg)
    dt = np.full(5, t[1] - t[0])
    full = _hold_response(gm.a, gm.b, u, dt, eig=eig)
    lead = _hold_response(gm.a, gm.b, u, dt, rows=gm.n_x)  # its own decomposition
    assert full.shape == (5, ns, t.size) and lead.shape == (5, gm.n_x, t.size)
    np.testing.assert_allclose(lead, full[:, :gm.n_x], rtol=1e-15, atol=0)
    for s in range(5):
        d, w = delay_groups(gm, s)
        wg_s = one_minus_cosine_gust(SPEED * (t[None, :] - d[:, None]), 3.0, 20.0)
        ref = foh_response(gm.a[s], gm.b[s], w @ wg_s, float(dt[s]))
        scale = np.abs(ref).max(axis=1, keepdims=True)
        assert np.all(scale > 0)
        assert np.all(np.abs(full[s] - ref) <= 5e-11 * scale), s
