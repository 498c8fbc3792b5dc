"""The FE assembly's matrices against the lumping rule and the element geometry worked out here.

The module's rule (fuzzywing/structure/fem/assembly.py): each element's mass is shared equally
between its nodes (a triangle: a third of its area to each corner; a web panel: a quarter of its
area to each of its two top and two mid-plane nodes; a cap: half its length to each end; a post:
half to its top and half to its mid-plane node), a top node's share moves with its u, v and w,
a mid-plane node's with w only, and the idealized top half stands for both halves (factor 2).
So the kinetic energy of a unit rigid translation, ``r^T M_g r`` with ``r`` the unit u, v or w
of every free node, is twice the shares of the nodes off the clamped root, summed here from the
mesh's coordinates. Each test assembles its own mesh. The stiffness groups are strain energies: symmetric and positive
semi-definite, each in its own group of the design scales.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from fuzzywing.structure.fem import Layout, Planform, assemble, generate_mesh
from fuzzywing.structure.fem.assembly import _grouped
from fuzzywing.structure.fem.mesh import DOF_U, DOF_V, DOF_W, DOF_WMID


def _two_regions(subdivisions=None):
    # a swept, tapered planform with two skin regions whose boundary is not a rib
    pf = Planform([0.0, 12.0], [0.0, 5.0], [0.0, 12.0], [9.0, 8.0])
    lay = Layout(pf, [0.0, 0.4, 1.0], [0.0, 0.5, 1.0], [0.0, 0.3, 1.0], 0.06,
                 engine_span_fraction=0.4, engine_chord_fraction=0.6)
    return assemble(generate_mesh(lay, 0, subdivisions=subdivisions))


def _node_shares(A):
    """Per mass group: the share of every top node (moving in u, v, w) and of every mid-plane
    node (moving in w), from the element geometry."""
    m = A.mesh
    nr = A.n_regions
    top = np.zeros((nr + 2, m.n_top))
    mid = np.zeros((nr + 2, m.n_mid))
    tri = m.triangles
    x, y = m.x[tri], m.y[tri]
    area = 0.5 * np.abs((x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0])
                        - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0]))
    for e in range(len(tri)):
        top[m.tri_region[e], tri[e]] += area[e] / 3
    for i, j in m.webs:
        a = np.hypot(m.x[j] - m.x[i], m.y[j] - m.y[i])
        panel = a * (m.z[i] + m.z[j]) / 2  # from the top edge down to the mid-plane
        cap = np.sqrt(a**2 + (m.z[j] - m.z[i]) ** 2)
        for n in (i, j):
            top[nr, n] += panel / 4
            mid[nr, m.mid_of_top[n]] += panel / 4
            top[nr + 1, n] += cap / 2
    for k, n in enumerate(m.top_of_mid):
        post = m.post_share[k] * m.z[n]
        top[nr + 1, n] += post / 2
        mid[nr + 1, k] += post / 2
    return top, mid


def _rigid(m, kind):
    r = np.zeros(m.n_dof)
    kinds = (DOF_W, DOF_WMID) if kind == DOF_W else (kind,)
    r[np.isin(m.dof_kind, kinds)] = 1.0
    return r


@pytest.mark.parametrize("which", ["box", "two_regions"])
def test_structural_mass_groups_follow_the_lumping_rule(which, box):
    A = assemble(generate_mesh(box, 0)) if which == "box" else _two_regions()
    m = A.mesh
    top, mid = _node_shares(A)
    free_top = m.y > 0.0
    free_mid = m.y[m.top_of_mid] > 0.0
    for g in range(A.n_regions + 2):
        Mg = A.mass.group(g)
        assert abs(Mg - Mg.T).max() <= 1e-15 * abs(Mg).max() and Mg.diagonal().min() >= 0.0
        for kind in (DOF_U, DOF_V):
            r = _rigid(m, kind)
            assert r @ (Mg @ r) == pytest.approx(2 * top[g, free_top].sum(), rel=1e-12)
        r = _rigid(m, DOF_W)
        ref = 2 * (top[g, free_top].sum() + mid[g, free_mid].sum())
        assert r @ (Mg @ r) == pytest.approx(ref, rel=1e-12)
        # the material volume per unit design variable (both halves) and the w node masses
        assert A.volume[g] == pytest.approx(2 * (top[g].sum() + mid[g].sum()), rel=1e-12)
        np.testing.assert_allclose(A.node_mass[g], 2 * np.r_[top[g], mid[g]], rtol=1e-12,
                                   atol=1e-15)


def test_fuel_and_engine_groups_are_unit_masses_in_w():
    A = _two_regions()
    m = A.mesh
    nr = A.n_regions
    fuel, engine = A.mass.group(nr + 2), A.mass.group(nr + 3)
    for kind in (DOF_U, DOF_V):  # non-structural masses move with w only
        r = _rigid(m, kind)
        assert r @ (fuel @ r) == 0.0 and r @ (engine @ r) == 0.0
    # per unit mass: the node masses sum to one; the engine's are its barycentric weights in
    # the triangle that holds the engine point (inboard of the root row: all of it moves)
    np.testing.assert_allclose(A.node_mass[nr + 2].sum(), 1.0, rtol=1e-12)
    np.testing.assert_allclose(A.node_mass[nr + 3].sum(), 1.0, rtol=1e-12)
    assert np.count_nonzero(A.node_mass[nr + 3]) <= 3
    r = _rigid(m, DOF_W)
    assert r @ (engine @ r) == pytest.approx(1.0, rel=1e-12)
    # fuel uniform per planform area: a third of each triangle's share to each corner
    tri = m.triangles
    share = A.tri_area / A.tri_area.sum() / 3
    moving = (m.y[tri] > 0).sum(axis=1)
    assert r @ (fuel @ r) == pytest.approx((share * moving).sum(), rel=1e-12)


def _psd(K):
    lam = np.linalg.eigvalsh(K)
    return lam.min() >= -1e-9 * lam.max() and lam.max() > 0.0


def test_stiffness_groups_are_strain_energies():
    A = _two_regions(subdivisions=(1, 1))  # few DOFs: dense eigenvalues
    assert A.full_stiffness is None  # kept only on request
    nr = A.n_regions
    groups = [A.stiffness.group(g).toarray() for g in range(2 * nr + 3)]
    for Kg in groups:
        np.testing.assert_allclose(Kg, Kg.T, atol=1e-12 * np.abs(Kg).max())
    # a region's cover is B^T (D_A + nu D_B) B: positive semi-definite for nu in (-1, 1/2);
    # the webs in shear, the webs' direct stiffness on the posts and the bars each alone
    for r in range(nr):
        for nu in (-0.5, 0.0, 0.3, 0.49):
            assert _psd(groups[2 * r] + nu * groups[2 * r + 1])
    for Kg in groups[2 * nr:]:
        assert _psd(Kg)
    full = assemble(A.mesh, keep_full=True).full_stiffness
    assert len(full) == 2 * nr + 3 and full[0].shape == (A.mesh.n_full, A.mesh.n_full)


def test_grouped_matrices_share_one_pattern_and_keep_each_group():
    rng = np.random.default_rng(3)
    mats = [sp.random(5, 7, density=d, random_state=rng, format="csr") for d in (0.3, 0.5, 0.2)]
    mats.append(sp.csr_matrix((5, 7)))  # an empty group
    g = _grouped(mats)
    assert g.shape == (5, 7) and g.data.shape[0] == 4
    for i, mat in enumerate(mats):
        np.testing.assert_array_equal(g.group(i).toarray(), mat.toarray())
        unit = np.zeros(4)
        unit[i] = 1.0
        np.testing.assert_array_equal(g.combine(unit).toarray(), mat.toarray())
    s = np.array([0.5, -2.0, 3.0, 7.0])
    np.testing.assert_allclose(g.combine(s).toarray(), sum(c * m.toarray() for c, m in
                                                           zip(s, mats, strict=True)),
                               rtol=1e-14)
    # duplicated entries of a COO matrix are summed, as scipy does
    dup = sp.coo_matrix(([1.0, 2.0], ([1, 1], [3, 3])), shape=(5, 7))
    assert _grouped([dup]).group(0)[1, 3] == 3.0
