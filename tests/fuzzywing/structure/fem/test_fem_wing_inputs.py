"""The FE wing's constructor on a small box: the scales of its matrices, its surface and tip,
and every input check with its message."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import box_layout

from fuzzywing.exceptions import DomainError
from fuzzywing.structure.fem import FEWing, Layout, Planform
from fuzzywing.structure.fem.mesh import DOF_W, DOF_WMID

X = [2e-3, 3e-3, 1e-4]


def _wing(x=X, E=70e9, rho=2700.0, nu=0.3, eng=150.0, fuel=400.0, **kw):
    return FEWing(box_layout(), x, E, rho, nu, eng, fuel, subdivisions=(1, 1), **kw)


def test_scales_masses_surface_and_tip():
    E, nu, rho = 70e9, 0.3, 2700.0
    w = _wing(x=[[2e-3, 3e-3, 1e-4], [4e-3, 1e-3, 3e-4]], E=np.array([E, 2 * E]),
              rho=rho, nu=nu, eng=np.array([150.0, 0.0]), fuel=400.0)
    A = w.assembly
    assert w.batch == 2
    for b, (ts, tw, ab) in enumerate(w.x):
        e = (E, 2 * E)[b]
        c = e * ts / (1 - nu**2)
        np.testing.assert_allclose(w._ks[b], [c, c * nu, e / (2 * (1 + nu)) * tw, e * tw, e * ab],
                                   rtol=1e-15)
        np.testing.assert_allclose(w._ms[b], [rho * ts, rho * tw, rho * ab, 400.0,
                                              (150.0, 0.0)[b]], rtol=1e-15)
        assert w.structural_mass[b] == pytest.approx(rho * (A.volume @ [ts, tw, ab]), rel=1e-15)
    np.testing.assert_array_equal(w.attached_mass, [550.0, 400.0])
    # an explicit shear modulus is the web's
    G = 20e9
    w2 = _wing(shear_modulus=G)
    assert w2._ks[0, 2] == pytest.approx(G * X[1], rel=1e-15)
    np.testing.assert_array_equal(w2.G, [G])
    # parabolic arc: dg/dx = 2 tau (1 - 2 xi) at the centroids; pitch axis at half the root chord
    s = w.surface
    xi = s.x / 2.0  # the box: leading edge at x = 0, chord 2 m
    np.testing.assert_allclose(s.thickness_slope, 2 * 0.1 * (1 - 2 * xi), rtol=1e-12,
                               atol=1e-15)
    np.testing.assert_array_equal(s.pitch_axis_x, [1.0, 1.0])
    np.testing.assert_array_equal(s.chord, 2.0)
    assert s.x.shape == (2, s.n_points) and s.area.shape == (2, s.n_points)
    # tip: the trailing-edge corner of the tip rib
    m = w.mesh
    tip = m.grid_index(m.eta.size - 1, m.xi.size - 1)
    assert m.x[tip] == 2.0 and m.y[tip] == 20.0
    np.testing.assert_array_equal(w.tip_vector[1], m.w_rows()[tip].toarray().ravel())
    r = w.rigid_vector
    np.testing.assert_array_equal(r, np.isin(m.dof_kind, [DOF_W, DOF_WMID]).astype(float))
    r[:] = 0.0
    assert w.rigid_vector.sum() > 0  # a copy
    # a thickness ratio of the section other than the depth ratio
    pf = Planform([0.0, 20.0], [0.0, 0.0], [0.0, 20.0], [2.0, 2.0])
    lay = Layout(pf, [0.0, 0.5, 1.0], [0.0, 1.0], [0.0, 1.0], 0.1, thickness_ratio=0.04)
    w3 = FEWing(lay, X, E, rho, nu, 0.0, 0.0, subdivisions=(1, 1))
    np.testing.assert_allclose(w3.surface.thickness_slope, 2 * 0.04 * (1 - w3.surface.x),
                               rtol=1e-12, atol=1e-15)


def _error(**kw):
    with pytest.raises(DomainError) as info:
        _wing(**kw)
    return str(info.value), info.value.quantity


def test_input_checks():
    assert _error(x=[1e-3, 1e-3]) == (
        "expected 3 design variables (1 skin regions, web thickness, bar area), found shape "
        "(1, 2)", "design")
    assert _error(x=[0.0, 1e-3, 1e-4]) == (
        "design variable x1 (skin thickness) must be positive and finite, found 0", "x1")
    assert _error(x=[1e-3, np.nan, 1e-4]) == (
        "design variable x2 (web thickness) must be positive and finite, found nan", "x2")
    assert _error(x=[1e-3, 1e-3, -1e-4], names=("skin", "web", "bar")) == (
        "design variable bar (bar area) must be positive and finite, found -0.0001", "bar")
    assert _error(E=np.ones(3)) == (
        "material.youngs_modulus: expected a scalar or an array of 1 samples, found shape (3,)",
        "material.youngs_modulus")
    assert _error(rho=np.ones((1, 1))) == (
        "material.density: expected a scalar or an array of 1 samples, found shape (1, 1)",
        "material.density")
    assert _error(rho=np.nan) == ("material.density must be finite, found [nan]",
                                  "material.density")
    assert _error(E=-1.0) == ("material.youngs_modulus must be positive, found -1",
                              "material.youngs_modulus")
    assert _error(rho=0.0) == ("material.density must be positive, found 0", "material.density")
    for nu in (0.5, -1.0):
        assert _error(nu=nu) == (f"material.poissons_ratio must lie in (-1, 0.5), found "
                                 f"{np.array([nu])}", "material.poissons_ratio")
    assert _wing(nu=0.49).nu[0] == 0.49 and _wing(nu=-0.99).nu[0] == -0.99
    assert _error(shear_modulus=0.0) == ("material.shear_modulus must be positive",
                                         "material.shear_modulus")
    for kw in ({"eng": -1.0}, {"fuel": -1.0}):
        assert _error(**kw) == ("non-structural masses must be non-negative", "masses")
    assert _wing(eng=0.0, fuel=0.0).attached_mass[0] == 0.0
