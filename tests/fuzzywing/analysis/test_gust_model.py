"""The gust state-space model's shared pieces: arrival delays, delay groups, decomposition."""

from __future__ import annotations

import dataclasses

import numpy as np
from reference_gust import delay_groups, random_gust_model

from fuzzywing.analysis.gust.model import (
    EIG_COND_MAX,
    _delay_groups,
    _leading_edge_delay,
    _stacked_eig,
)


def test_leading_edge_delay_of_a_swept_strip_layout():
    # two strips of two points each, the outer strip 0.3 m further aft: its delay is 0.3 / V
    x = np.array([[0.0, 1.0, 0.3, 1.3]])
    y = np.array([[1.0, 1.0, 2.0, 2.0]])
    np.testing.assert_allclose(_leading_edge_delay(x, y, np.array([150.0])),
                               [[0.0, 0.0, 0.002, 0.002]], rtol=1e-12)


def test_leading_edge_delay_of_a_batch_with_two_layouts():
    # samples of one batch may have different point layouts: each sample's delays are those of
    # its own layout and speed
    rng = np.random.default_rng(13)
    x1, y1 = rng.uniform(0, 2, 12), np.repeat(np.arange(4.0), 3)
    x2, y2 = rng.uniform(0, 3, 12), np.repeat(np.arange(3.0), 4)
    x = np.stack([x1, x2, x1, x2])
    y = np.stack([y1, y2, y1, y2])
    v = np.array([150.0, 160.0, 170.0, 150.0])
    out = _leading_edge_delay(x, y, v)
    for s in range(4):
        np.testing.assert_array_equal(out[s], _leading_edge_delay(x[s:s + 1], y[s:s + 1],
                                                                  v[s:s + 1])[0])
    assert np.ptp(out[0]) > 0 and np.ptp(out[1]) > 0
    np.testing.assert_allclose(out[1] * 160.0, out[3] * 150.0, rtol=1e-15)  # same layout


def test_delay_groups_of_the_batch_equal_the_per_sample_groups():
    # repeated delays (points of one strip) and a different number of groups per sample: the
    # padded batch arrays hold each sample's distinct delays and summed weights, in the same
    # summation order as the oracle's np.unique + np.add.at (bit for bit), then zeros
    gm = random_gust_model(4, 11)
    delay = np.array([[0.0, 0.0, 0.01, 0.01, 0.01, 0.03],
                      [0.02, 0.0, 0.02, 0.0, 0.02, 0.0],
                      [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                      [0.05, 0.04, 0.03, 0.02, 0.01, 0.0]])
    gm = dataclasses.replace(gm, delay=delay)
    tau, wts = _delay_groups(gm)
    assert tau.shape == (4, 6) and wts.shape == (4, gm.n_x, 6)
    for s in range(4):
        d, w = delay_groups(gm, s)
        np.testing.assert_array_equal(tau[s, :d.size], d)
        np.testing.assert_array_equal(wts[s, :, :d.size], w)
        assert not np.any(tau[s, d.size:]) and not np.any(wts[s, :, d.size:])


def test_stacked_eigen_decomposition_marks_a_defective_sample():
    # a Jordan block (one eigenvalue, one eigenvector) cannot be diagonalized: its sample is
    # marked for the direct routines, the others diagonalize A = V diag(lambda) V^-1
    gm = random_gust_model(3, 3)
    ns = gm.a.shape[1]
    a = gm.a.copy()
    a[1] = -5.0 * np.eye(ns) + np.eye(ns, k=1)
    gm = dataclasses.replace(gm, a=a)
    lam, vec, good = _stacked_eig(gm)
    np.testing.assert_array_equal(good, [True, False, True])
    for s in (0, 2):
        assert np.linalg.cond(vec[s]) <= EIG_COND_MAX
        recon = vec[s] @ np.diag(lam[s]) @ np.linalg.inv(vec[s])
        np.testing.assert_allclose(recon.real, a[s], rtol=0, atol=1e-10 * np.abs(a[s]).max())
    assert _stacked_eig(gm)[0] is lam  # computed once per model
