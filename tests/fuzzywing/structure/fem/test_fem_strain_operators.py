"""Strain operators of the FE wing: element operators of a batch are those of each element
alone, and the assembled operators give the closed-form strains of a uniform stretch."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.structure.fem import Layout, Planform, assemble, generate_mesh
from fuzzywing.structure.fem.elements import bar_operator, cst_operator, shear_panel_operator
from fuzzywing.structure.fem.mesh import DOF_U


def test_element_operators_of_a_batch_are_those_of_each_element():
    rng = np.random.default_rng(12)
    x = np.array([[0.0, 3.0, 1.0], [1.0, 2.0, 1.2], [0.0, 4.0, 4.5]])
    y = np.array([[0.0, 0.5, 2.0], [0.0, 0.1, 1.0], [0.0, -1.0, 3.0]])
    z = rng.random((3, 3))  # inclined facets, each its own slope
    B, area = cst_operator(x, y, z)
    for e in range(3):
        Be, ae = cst_operator(x[e:e + 1], y[e:e + 1], z[e:e + 1])
        np.testing.assert_allclose(B[e], Be[0], rtol=1e-14, atol=1e-15)
        assert area[e] == pytest.approx(ae[0], rel=1e-15)
        # a small rigid rotation of each inclined facet is strain-free
        om = rng.normal(size=3) * 1e-3
        r = np.stack([x[e], y[e], z[e]], axis=1)
        np.testing.assert_allclose(B[e] @ np.cross(om, r).ravel(), 0.0, atol=1e-15)
    pts = rng.random((6, 4)) + np.array([0.0, 0.0, 2.0, 3.0])
    b = rng.random((2, 4)) + 0.2
    g, a = shear_panel_operator(pts[0], pts[1], b[0], pts[2], pts[3], b[1])
    gb, lb = bar_operator(pts[0], pts[1], b[0], pts[2], pts[3], b[1])
    for e in range(4):
        ge, ae = shear_panel_operator(*(v[e:e + 1] for v in (pts[0], pts[1], b[0], pts[2],
                                                              pts[3], b[1])))
        np.testing.assert_allclose(g[e], ge[0], rtol=1e-14)
        assert a[e] == pytest.approx(ae[0], rel=1e-15)
        gbe, lbe = bar_operator(*(v[e:e + 1] for v in (pts[0], pts[1], b[0], pts[2], pts[3],
                                                       b[1])))
        np.testing.assert_allclose(gb[e], gbe[0], rtol=1e-14)
        assert lb[e] == pytest.approx(lbe[0], rel=1e-15)


def test_assembled_strains_of_a_uniform_stretch():
    # u = eps x on every free node of a tapered box; the clamped root row is not stretched,
    # so the check is on the elements off the root
    pf = Planform([0.0, 12.0], [0.0, 5.0], [0.0, 12.0], [9.0, 8.0])
    A = assemble(generate_mesh(Layout(pf, [0.0, 0.4, 1.0], [0.0, 0.5, 1.0], [0.0, 1.0], 0.06),
                               0, subdivisions=(2, 2)))
    m = A.mesh
    eps = 1e-3
    u = np.where(m.dof_kind == DOF_U, eps * m.x[m.dof_node], 0.0)
    n_tri, n_web = len(m.triangles), len(m.webs)
    assert A.strain_cst.shape == (3 * n_tri, m.n_dof)
    assert A.strain_web.shape == (n_web, m.n_dof)
    assert A.strain_bar.shape == (n_web + m.n_mid, m.n_dof)
    off_root = np.all(m.y[m.triangles] > 0, axis=1)
    cover = (A.strain_cst @ u).reshape(n_tri, 3)[off_root]
    np.testing.assert_allclose(cover, np.tile([eps, 0.0, 0.0], (off_root.sum(), 1)),
                               atol=1e-15)
    # a cap strains by eps e_x^2 (e its unit direction); posts do not
    i, j = m.webs[:, 0], m.webs[:, 1]
    d = np.stack([m.x[j] - m.x[i], m.y[j] - m.y[i], m.z[j] - m.z[i]])
    ex = d[0] / np.linalg.norm(d, axis=0)
    caps = (A.strain_bar @ u)[:n_web]
    free = (m.y[i] > 0) & (m.y[j] > 0)
    np.testing.assert_allclose(caps[free], eps * ex[free] ** 2, rtol=1e-12, atol=1e-18)
    np.testing.assert_array_equal((A.strain_bar @ u)[n_web:], 0.0)
    # the strain-energy form stacks the same operators
    R = A.strain_energy.strain
    np.testing.assert_allclose(R @ u, np.r_[A.strain_cst @ u, A.strain_web @ u,
                                            A.strain_bar @ u], rtol=1e-15, atol=1e-18)
