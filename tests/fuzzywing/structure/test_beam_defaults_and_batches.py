"""The beam wing's documented defaults, and batches of one-element beams sample by sample."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.structure.beam import CHORD_POINTS, BeamWing
from fuzzywing.structure.sections import cavity


def test_defaults():
    # 20 elements, 3 spanwise Gauss points each, the cavity section (BeamWing's docstring)
    m = BeamWing(2.0, 0.3, 10.0, 70e9, 27e9, 2700.0, 0.1)
    assert m.n_elements == 20 and m.n_dof == 60 and m.section_model == "cavity"
    assert m.surface.n_points == 20 * 3 * CHORD_POINTS.size
    np.testing.assert_array_equal(m.section.inertia,
                                  cavity(np.array([2.0]), np.array([0.3]), np.array([0.1])).inertia)
    # the spanwise points are the 3-point Gauss-Legendre points of every element
    g = 0.5 * (1 + np.polynomial.legendre.leggauss(3)[0])
    eta = np.unique(m.surface.y[0]) / 10.0
    np.testing.assert_allclose(eta, ((np.arange(20)[:, None] + g[None, :]) / 20).ravel(),
                               rtol=1e-14)


@pytest.mark.parametrize("k", [1, 3])
def test_one_element_batch_is_its_samples(k):
    spans = np.array([8.0, 12.0, 15.0])
    m = BeamWing(2.0, 0.3, spans, 70e9, 27e9, 2700.0, 0.1, n_elements=1)
    u = np.random.default_rng(3).normal(size=(3, m.n_dof, k)) * 1e-3
    f = np.random.default_rng(4).normal(size=(3, m.surface.n_points, k))
    w, wx = m.point_displacement(u)
    stress, loads = m.stress(u), m.point_loads(f)
    solved = m.static_solve(loads)
    for b in range(3):
        one = BeamWing(2.0, 0.3, spans[b], 70e9, 27e9, 2700.0, 0.1, n_elements=1)
        wb, wxb = one.point_displacement(u[b:b + 1])
        np.testing.assert_allclose(w[b], wb[0], rtol=1e-14)
        np.testing.assert_allclose(wx[b], wxb[0], rtol=1e-14)
        np.testing.assert_allclose(m.point_slope(u)[b], wxb[0], rtol=1e-14)
        np.testing.assert_allclose(stress[b], one.stress(u[b:b + 1])[0], rtol=1e-14)
        np.testing.assert_allclose(loads[b], one.point_loads(f[b:b + 1])[0], rtol=1e-14)
        np.testing.assert_allclose(solved[b], one.static_solve(loads[b:b + 1])[0], rtol=1e-13)
