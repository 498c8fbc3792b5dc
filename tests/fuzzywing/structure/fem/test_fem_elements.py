"""Patch tests of the element kinematics (closed forms of linear elasticity)."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.structure.fem.elements import (
    D_A,
    D_B,
    bar_operator,
    cst_operator,
    post_operator,
    principal_max,
    shear_panel_operator,
)


def _cst_patch_stiffness(x, y, tri, nu):
    """Assemble a membrane patch of CSTs (2 DOFs per node), thickness 1, E = 1."""
    B, area = cst_operator(x[tri], y[tri])
    B = B[:, :, [0, 1, 3, 4, 6, 7]]  # plane patch: the u, v columns
    C = (D_A + nu * D_B) / (1 - nu**2)
    K = np.zeros((2 * x.size, 2 * x.size))
    for e in range(len(tri)):
        dofs = np.ravel([[2 * n, 2 * n + 1] for n in tri[e]])
        K[np.ix_(dofs, dofs)] += area[e] * B[e].T @ C @ B[e]
    return K, B


def test_cst_patch_reproduces_constant_strain_exactly():
    # the classic patch: a distorted square with interior nodes (MacNeal & Harder 1985 style)
    x = np.array([0.0, 2.0, 2.0, 0.0, 0.4, 1.4, 1.5, 0.3])
    y = np.array([0.0, 0.0, 3.0, 3.0, 0.5, 0.7, 2.1, 2.4])
    tri = np.array([[0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6],
                    [3, 0, 4], [3, 4, 7], [4, 5, 6], [4, 6, 7]])
    K, B = _cst_patch_stiffness(x, y, tri, 0.3)
    ex, ey, gxy = 1e-3, -4e-4, 7e-4
    u_exact = np.column_stack([ex * x + 0.5 * gxy * y + 0.01,
                               ey * y + 0.5 * gxy * x - 0.02]).ravel()
    boundary = np.ravel([[2 * n, 2 * n + 1] for n in range(4)])
    inner = np.setdiff1d(np.arange(2 * x.size), boundary)
    u = u_exact.copy()
    u[inner] = np.linalg.solve(K[np.ix_(inner, inner)], -K[np.ix_(inner, boundary)] @ u[boundary])
    np.testing.assert_allclose(u[inner], u_exact[inner], rtol=0, atol=1e-14)
    for e in range(len(tri)):
        d = np.ravel([[u[2 * n], u[2 * n + 1]] for n in tri[e]])
        np.testing.assert_allclose(B[e] @ d, [ex, ey, gxy], rtol=1e-12)


def test_cst_rigid_body_and_area():
    x = np.array([[0.0, 3.0, 1.0]])
    y = np.array([[0.0, 0.5, 2.0]])
    B, area = cst_operator(x, y)
    assert area[0] == pytest.approx(0.5 * (3.0 * 2.0 - 1.0 * 0.5))
    theta = 0.01  # small rotation: u = -theta y, v = theta x
    d = np.ravel(np.column_stack([-theta * y[0], theta * x[0], np.zeros(3)]))
    np.testing.assert_allclose(B[0] @ d, 0.0, atol=1e-15)


def test_inclined_cst_is_strain_free_in_rigid_rotations():
    x = np.array([[0.0, 3.0, 1.0]])
    y = np.array([[0.0, 0.5, 2.0]])
    z = np.array([[0.2, 0.1, 0.35]])
    B, _ = cst_operator(x, y, z)
    om = np.array([0.003, -0.002, 0.001])  # small rotation vector: d = om x r
    r = np.stack([x[0], y[0], z[0]], axis=1)
    d = np.cross(om, r).ravel()
    np.testing.assert_allclose(B[0] @ d, 0.0, atol=1e-16)
    # a stretch of the facet in its own plane is seen: uniform eps_x along x
    d = np.stack([1e-3 * x[0], 0 * x[0], 0 * x[0]], axis=1).ravel()
    assert B[0, 0] @ d == pytest.approx(1e-3)


@pytest.mark.parametrize("bi,bj", [(0.5, 0.5), (0.6, 0.3)])
def test_shear_panel_pure_shear(bi, bj):
    # panel along e = (0.6, 0.8), length 2; pure shear gamma0 from the along-edge motion
    # s = gamma0 * z of the top edge (mid-plane fixed in-plane by symmetry)
    e = np.array([0.6, 0.8])
    a = 2.0
    g, area = shear_panel_operator(np.array([1.0]), np.array([1.0]), np.array([bi]),
                                   np.array([1.0 + a * e[0]]), np.array([1.0 + a * e[1]]),
                                   np.array([bj]))
    assert area[0] == pytest.approx(a * (bi + bj) / 2)
    gamma0 = 2e-3
    d = np.r_[gamma0 * bi * e, 0.0, gamma0 * bj * e, 0.0, 0.0, 0.0]
    assert g[0] @ d == pytest.approx(gamma0, rel=1e-13)
    # the same shear from w = gamma0 * s along the panel (top and mid-plane nodes together)
    d = np.r_[0, 0, 0, 0, 0, gamma0 * a, 0, gamma0 * a]
    assert g[0] @ d == pytest.approx(gamma0, rel=1e-13)
    # rigid rotation about the horizontal axis normal to the panel (s = th z, w = -th s):
    th = 0.01
    d = np.r_[th * bi * e, 0.0, th * bj * e, -th * a, 0.0, -th * a]
    assert abs(g[0] @ d) < 1e-16
    # nodal forces of the pure shear state are the shear-flow resultants, q = G t gamma0
    G, t = 27e9, 3e-3
    q = G * t * gamma0
    if bi == bj:
        f = G * t * area[0] * g[0] * gamma0
        np.testing.assert_allclose(f[[0, 1]] + f[[3, 4]], q * a * e, rtol=1e-12)
        np.testing.assert_allclose(f[[5, 7]].sum(), q * bi, rtol=1e-12)  # far vertical edge
        np.testing.assert_allclose(f[[2, 6]].sum(), -q * bi, rtol=1e-12)


def test_bar_axial_load():
    # bar from (0, 0) to (3, 4): P along it gives delta = P L / (E A) and sigma = P / A
    E, A, P = 70e9, 2e-4, 5e3
    z0 = np.array([0.0])
    g, L = bar_operator(z0, z0, z0, np.array([3.0]), np.array([4.0]), np.array([12.0]))
    assert L[0] == pytest.approx(13.0)
    e = np.array([3.0, 4.0, 12.0]) / 13.0
    delta = P * L[0] / (E * A)
    d = np.r_[0.0, 0.0, 0.0, delta * e]
    K = E * A * L[0] * np.outer(g[0], g[0])
    np.testing.assert_allclose(K @ d, np.r_[-P * e, P * e], rtol=1e-12)
    assert E * (g[0] @ d) == pytest.approx(P / A, rel=1e-12)
    # a transverse motion of the free end strains the bar only to second order: zero here
    assert abs(g[0] @ np.r_[0.0, 0.0, 0.0, -0.8, 0.6, 0.0]) < 1e-16


def test_post_axial():
    g, L = post_operator(np.array([0.25]))
    assert L[0] == 0.25
    assert g[0] @ np.array([1e-3, 0.0]) == pytest.approx(4e-3)


def test_principal_max_against_eigenvalues():
    rng = np.random.default_rng(3)
    s = rng.normal(size=(3, 50))
    ref = np.array([np.abs(np.linalg.eigvalsh([[a, c], [c, b]])).max() for a, b, c in s.T])
    np.testing.assert_allclose(principal_max(*s), ref, rtol=1e-12)
