"""The mesh generator against the layout it meshes: stations, coordinates, elements, smeared
posts and DOFs counted from the grid, and the checks of its arguments with their messages."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.exceptions import DomainError
from fuzzywing.structure.fem import Layout, Planform, generate_mesh
from fuzzywing.structure.fem.mesh import DOF_U, DOF_V, DOF_W, DOF_WMID

SPARS = [0.0, 0.3, 1.0]
RIBS = [0.0, 0.5, 1.0]
SKINS = [0.0, 0.25, 1.0]  # a region boundary between ribs


def _layout(tip_chord=4.0):
    pf = Planform([0.0, 10.0], [0.0, 6.0], [0.0, 10.0], [9.0, 6.0 + tip_chord])
    return Layout(pf, SPARS, RIBS, SKINS, 0.08)


@pytest.mark.parametrize("subdivisions", [(1, 1), (2, 3)])
def test_grid_coordinates_and_elements(subdivisions):
    n_span, n_chord = subdivisions
    lay = _layout()
    m = generate_mesh(lay, 0, subdivisions=subdivisions)
    span_st = [0.0, 0.25, 0.5, 1.0]
    eta = np.concatenate([np.linspace(a, b, n_span + 1)[:-1]
                          for a, b in zip(span_st[:-1], span_st[1:], strict=True)] + [[1.0]])
    xi = np.concatenate([np.linspace(a, b, n_chord + 1)[:-1]
                         for a, b in zip(SPARS[:-1], SPARS[1:], strict=True)] + [[1.0]])
    np.testing.assert_allclose(m.eta, eta, rtol=1e-15)
    np.testing.assert_allclose(m.xi, xi, rtol=1e-15)
    nk, nl = eta.size, xi.size
    assert m.n_top == nk * nl
    y = 10.0 * eta
    chord = 9.0 + (4.0 - 9.0) * eta
    x_le = 6.0 * eta
    k, l_ = 2, nl - 1  # any grid point
    node = m.grid_index(k, l_)
    assert node == k * nl + l_
    assert m.y[node] == pytest.approx(y[k], rel=1e-15)
    assert m.x[node] == pytest.approx(x_le[k] + xi[l_] * chord[k], rel=1e-15)
    np.testing.assert_allclose(m.z.reshape(nk, nl), 0.5 * 0.08 * chord[:, None] *
                               np.ones((1, nl)), rtol=1e-14)
    # two counter-clockwise triangles per cell, covering the planform
    tri = m.triangles
    assert len(tri) == 2 * (nk - 1) * (nl - 1)
    px, py = m.x[tri], m.y[tri]
    area2 = (px[:, 1] - px[:, 0]) * (py[:, 2] - py[:, 0]) - (px[:, 2] - px[:, 0]) * (
        py[:, 1] - py[:, 0])
    assert np.all(area2 > 0)
    assert 0.5 * area2.sum() == pytest.approx(lay.planform.area, rel=1e-12)
    # each triangle's region is that of its centroid's span station
    eta_c = m.y[tri].mean(axis=1) / 10.0
    np.testing.assert_array_equal(m.tri_region, np.where(eta_c < 0.25, 0, 1))
    # webs: every spar line over every span segment, every rib line over every chord segment
    n_spar_webs = len(SPARS) * (nk - 1)
    n_rib_webs = len(RIBS) * (nl - 1)
    assert len(m.webs) == n_spar_webs + n_rib_webs
    np.testing.assert_array_equal(m.web_is_spar, np.r_[np.ones(n_spar_webs, bool),
                                                      np.zeros(n_rib_webs, bool)])
    assert m.n_elements == {"triangles": len(tri), "shear_panels": len(m.webs),
                            "caps": len(m.webs), "posts": m.n_mid}
    on_web = np.zeros((nk, nl), bool)
    on_web[:, np.isin(np.round(xi, 12), SPARS)] = True
    on_web[np.isin(np.round(eta, 12), RIBS), :] = True
    np.testing.assert_array_equal(m.top_of_mid, np.flatnonzero(on_web))
    np.testing.assert_array_equal(m.mid_of_top[m.top_of_mid], np.arange(m.n_mid))
    assert np.all(m.mid_of_top[~on_web.ravel()] == -1)
    # smeared posts: each level-0 web segment (between adjacent stations) carries one post
    # area, whatever the subdivision; each post also carries half of each adjacent web
    level0 = len(SPARS) * (len(span_st) - 1) + len(RIBS) * (len(SPARS) - 1)
    assert m.post_share.sum() == pytest.approx(level0, rel=1e-13)
    length = np.hypot(*(np.stack([m.x, m.y])[:, m.webs[:, 1]] -
                        np.stack([m.x, m.y])[:, m.webs[:, 0]]))
    assert m.post_web_length.sum() == pytest.approx(length.sum(), rel=1e-13)
    assert np.all(m.post_share > 0) and np.all(m.post_web_length > 0)


def test_degrees_of_freedom_and_constraints():
    m = generate_mesh(_layout(), 0, subdivisions=(2, 2))
    root = m.y == 0.0
    web_top = m.mid_of_top >= 0
    counts = {DOF_U: (~root).sum(), DOF_V: (~root).sum(), DOF_W: (~root & web_top).sum(),
              DOF_WMID: (~root[m.top_of_mid]).sum()}
    for kind, count in counts.items():
        assert np.count_nonzero(m.dof_kind == kind) == count
    assert m.n_dof == sum(counts.values())
    assert m.n_full == 3 * m.n_top + m.n_mid
    np.testing.assert_array_equal(m.transverse_dofs,
                                  np.flatnonzero(np.isin(m.dof_kind, [DOF_W, DOF_WMID])))
    # free DOFs in full-vector order, each the identity column of its own full DOF
    full = np.where(m.dof_kind == DOF_WMID, 3 * m.n_top + m.dof_node,
                    3 * m.dof_node + m.dof_kind)
    assert np.all(np.diff(full) > 0)
    np.testing.assert_array_equal(m.full_index(DOF_WMID, np.array([0, 2])),
                                  3 * m.n_top + np.array([0, 2]))
    np.testing.assert_array_equal(m.full_index(DOF_V, np.array([1, 5])), [4, 16])
    T = m.T.toarray()
    np.testing.assert_array_equal(T[full, np.arange(m.n_dof)], 1.0)
    # the w of an interior bay node is linear in the chord fraction between its spars
    k, nl = 3, m.xi.size
    node = m.grid_index(k, 1)  # between spars at xi = 0 and 0.3
    assert not web_top[node]
    s = m.xi[1] / 0.3
    row = T[3 * node + DOF_W]
    left, right = m.grid_index(k, 0), m.grid_index(k, 2)
    q_left = np.flatnonzero(full == 3 * left + DOF_W)[0]
    q_right = np.flatnonzero(full == 3 * right + DOF_W)[0]
    assert row[q_left] == pytest.approx(1 - s, rel=1e-14)
    assert row[q_right] == pytest.approx(s, rel=1e-14)
    assert np.count_nonzero(row) == 2
    # the rows giving the w of every top node
    W = m.w_rows().toarray()
    np.testing.assert_array_equal(W, T[3 * np.arange(m.n_top) + DOF_W])
    assert nl == 5


def test_mesh_arguments_are_checked():
    lay = _layout()
    # the highest level is accepted (here with few parts), numpy integers too
    assert generate_mesh(lay, 4, subdivisions=(1, 1)).level == 4
    assert generate_mesh(lay, np.int64(0), subdivisions=(1, 1)).level == 0
    for bad in (5, -1, 1.0, True):
        with pytest.raises(DomainError) as info:
            generate_mesh(lay, bad)
        assert str(info.value) == f"refinement level must be an integer in [0, 4], found {bad!r}"
        assert info.value.quantity == "refinement"
    for subs in ((0, 2), (2, 0)):
        with pytest.raises(DomainError) as info:
            generate_mesh(lay, 0, subdivisions=subs)
        assert str(info.value) == f"subdivisions must be positive, found {subs}"
        assert info.value.quantity == "refinement"
    # a tip chord that rounds to nothing against the root's leaves a degenerate triangle
    with pytest.raises(DomainError) as info:
        generate_mesh(_layout(tip_chord=1e-13), 0, subdivisions=(1, 1))
    assert str(info.value).startswith("degenerate mesh: a triangle has zero area")
    assert info.value.quantity == "planform"
