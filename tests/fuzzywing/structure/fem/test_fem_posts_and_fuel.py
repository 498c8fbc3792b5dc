"""The FE assembly's posts, webs and fuel against the element geometry worked out here.

A unit upward displacement of one mid-plane node moves only the elements hanging from it: its
post (strain 1/h over the post length h: energy per unit E A of ``post_share / h``), the web's
direct stiffness carried by the same post (``post_web_length / h`` per unit E t) and the shear
panels of its webs (gamma = 1/(2a) on a panel of area a (b_i + b_j)/2: energy ``area / (4 a^2)``
per unit G t); each doubled for the two halves. Fuel by tank volume is shared in proportion to
area times depth, a third of each triangle's share to each corner.
"""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.structure.fem import Layout, Planform, assemble, generate_mesh
from fuzzywing.structure.fem.mesh import DOF_WMID


def _layout(fuel="area"):
    pf = Planform([0.0, 12.0], [0.0, 5.0], [0.0, 12.0], [9.0, 8.0])  # tapered: depth varies
    return Layout(pf, [0.0, 0.4, 1.0], [0.0, 0.5, 1.0], [0.0, 1.0], 0.06,
                  fuel_distribution=fuel)


def test_energy_of_a_unit_mid_plane_displacement():
    A = assemble(generate_mesh(_layout(), 0, subdivisions=(2, 2)))
    m = A.mesh
    nr = A.n_regions
    shear, direct, bars = (A.stiffness.group(g) for g in (2 * nr, 2 * nr + 1, 2 * nr + 2))
    checked = 0
    for q in np.flatnonzero(m.dof_kind == DOF_WMID)[::3]:
        k = m.dof_node[q]
        top = m.top_of_mid[k]
        h = m.z[top]
        u = np.zeros(m.n_dof)
        u[q] = 1.0
        assert u @ (bars @ u) == pytest.approx(2 * m.post_share[k] / h, rel=1e-12)
        assert u @ (direct @ u) == pytest.approx(2 * m.post_web_length[k] / h, rel=1e-12)
        ref = 0.0
        for i, j in m.webs:
            if top in (i, j):
                a = np.hypot(m.x[j] - m.x[i], m.y[j] - m.y[i])
                ref += a * (m.z[i] + m.z[j]) / 2 / (4 * a**2)
        assert u @ (shear @ u) == pytest.approx(2 * ref, rel=1e-12)
        for g in range(2 * nr):  # the cover does not see the mid-plane
            assert u @ (A.stiffness.group(g) @ u) == 0.0
        checked += 1
    assert checked > 5


def test_fuel_by_tank_volume():
    A = assemble(generate_mesh(_layout("volume"), 0, subdivisions=(2, 2)))
    m = A.mesh
    tri = m.triangles
    x, y = m.x[tri], m.y[tri]
    area = 0.5 * ((x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0])
                  - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0]))
    depth = 0.06 * (9.0 - 6.0 * y.mean(axis=1) / 12.0)  # depth ratio times the local chord
    share = area * depth / (area * depth).sum()
    ref = np.zeros(m.n_top)
    np.add.at(ref, tri.ravel(), np.repeat(share / 3, 3))
    fuel = A.node_mass[A.n_regions + 2]
    np.testing.assert_allclose(fuel[:m.n_top], ref, rtol=1e-12)
    np.testing.assert_array_equal(fuel[m.n_top:], 0.0)
    # by area, the same triangles share it in proportion to their areas alone
    B = assemble(generate_mesh(_layout("area"), 0, subdivisions=(2, 2)))
    ref = np.zeros(m.n_top)
    np.add.at(ref, tri.ravel(), np.repeat(area / area.sum() / 3, 3))
    np.testing.assert_allclose(B.node_mass[B.n_regions + 2][:m.n_top], ref, rtol=1e-12)
    assert np.abs(fuel[:m.n_top] - ref).max() > 1e-3 * ref.max()
