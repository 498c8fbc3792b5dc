"""A slender rectangular box wing from the same mesh generator against beam theory.

Reference: a clamped uniform box beam, bending stiffness from the covers and spar caps at half
the depth from the neutral plane (the webs, as shear panels, carry no bending), shear
flexibility of the three spar webs (Timoshenko): ``delta = P L^3/(3 EI) + P L/(G A_w)``;
first bending frequency ``omega_1 = 3.5160 sqrt(EI / (m L^4))`` (Euler-Bernoulli cantilever,
``(beta L)^2 = 3.5160``; e.g. Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-1).
"""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.structure.fem import FEWing, Layout, Planform

L, C, HR = 20.0, 2.0, 0.1  # semispan, chord [m], depth ratio
E, RHO = 70e9, 2700.0
T_SKIN, T_WEB, A_BAR = 0.004, 0.003, 2e-4
P = 1000.0  # tip load [N]


def box_layout(semispan: float, chord: float, depth_ratio: float, n_ribs: int = 11) -> Layout:
    """A slender rectangular box: three spars, equally spaced ribs, one skin region."""
    return Layout(Planform([0.0, semispan], [0.0, 0.0], [0.0, semispan], [chord, chord]),
                  [0.0, 0.5, 1.0], np.linspace(0.0, 1.0, n_ribs), [0.0, 1.0], depth_ratio)


def _fe(level: int, nu: float):
    # level-0 mesh: one part per rib bay, two per spar bay; each level doubles both
    m = FEWing(box_layout(L, C, HR), [T_SKIN, T_WEB, A_BAR], E, RHO, nu, 0.0, 0.0,
               subdivisions=(2**level, 2 ** (level + 1)))
    mesh = m.mesh
    tip = [mesh.grid_index(mesh.eta.size - 1, j) for j in range(mesh.xi.size)]
    rows = mesh.w_rows()[tip]
    F = (rows.T @ np.full(len(tip), P / len(tip)))[None, :, None]
    u = m.static_solve(F)
    return float((rows @ u[0, :, 0]).mean()), float(m.modes(1).omega[0, 0]), m


def _beam(nu: float, mass: float):
    h = HR * C
    EI = E * (2 * T_SKIN * C * (h / 2) ** 2 + 6 * A_BAR * (h / 2) ** 2)
    G = E / (2 * (1 + nu))
    delta = P * L**3 / (3 * EI) + P * L / (G * 3 * T_WEB * h)
    omega = 3.5160 * np.sqrt(EI / (mass / L * L**4))
    return delta, omega


@pytest.mark.parametrize("nu", [0.0, 0.3])
def test_box_wing_agrees_with_beam_theory(nu):
    delta, omega, model = _fe(2, nu)
    d_ref, w_ref = _beam(nu, float(model.structural_mass[0]))
    assert delta == pytest.approx(d_ref, rel=0.05)
    assert omega == pytest.approx(w_ref, rel=0.05)
    if nu == 0.0:  # no lateral-contraction constraint at the root: beam theory is near exact
        assert delta == pytest.approx(d_ref, rel=0.005)
        assert omega == pytest.approx(w_ref, rel=0.01)


def test_box_wing_structural_mass_is_the_element_volumes():
    _, _, m = _fe(1, 0.3)
    h = HR * C
    n_ribs, n_spars = 11, 3
    n_segments = n_spars * (n_ribs - 1) + n_ribs * (n_spars - 1)  # one post per segment
    volume = (2 * T_SKIN * C * L  # both covers
              + T_WEB * h * (n_spars * L + n_ribs * C)  # webs, full depth
              + 2 * A_BAR * (n_spars * L + n_ribs * C)  # caps, top and bottom
              + 2 * A_BAR * n_segments * h / 2)  # posts, top and bottom halves
    assert m.structural_mass[0] == pytest.approx(RHO * volume, rel=1e-12)


def test_box_wing_converges_at_second_order():
    # CST membranes with a linear stress gradient: energy error O(h^2), hence the tip deflection
    # and the frequency (observed order from three meshes, refinement ratio 2)
    res = [_fe(level, 0.0)[:2] for level in (0, 1, 2)]
    for k in range(2):
        f = [r[k] for r in res]
        order = np.log2(abs(f[0] - f[1]) / abs(f[1] - f[2]))
        assert 1.7 < order < 2.3, (k, order)
