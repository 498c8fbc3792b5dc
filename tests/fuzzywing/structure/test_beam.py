"""Beam wing of Example 1: closed-form cantilever checks, convergence, Table 2, bad input."""

from __future__ import annotations

import numpy as np
import pytest

import fuzzywing as fw
from fuzzywing.exceptions import DomainError, UnknownNameError
from fuzzywing.structure import MODELS, build_model
from fuzzywing.structure.beam import BeamWing
from fuzzywing.structure.sections import cavity, section_properties, thin_wall

FT = 0.3048
# Clamped-free Euler-Bernoulli beam: (beta_n L)^2 with beta_n L = 1.875104, 4.694091, 7.854757
# (roots of cos x cosh x = -1; Blevins, Formulas for Natural Frequency and Mode Shape, Table 8-1)
BETA_L_SQ = np.array([1.8751040687, 4.6940911330, 7.8547574382]) ** 2


@pytest.fixture(scope="module")
def problem():
    return fw.load_problem("example1")


def nominal(problem, b=1):
    return {k: np.full(b, float(v.value)) for k, v in problem.params.items()}


def beam(problem, section="cavity", n=20, **over):
    p = nominal(problem)
    args = dict(chord=18.75 * FT, thickness=1.6 * FT, semispan=p["geometry.semispan"],
                youngs_modulus=p["material.youngs_modulus"],
                shear_modulus=p["material.shear_modulus"], density=p["material.density"],
                solidity=p["geometry.solidity"])
    args.update(over)
    return BeamWing(**args, section_model=section, n_elements=n)


def test_bending_frequencies_match_closed_form(problem):
    m = beam(problem)
    ei, mu, span = m.bending_stiffness[0], m.mass_per_length[0], m.semispan[0]
    exact = BETA_L_SQ * np.sqrt(ei / (mu * span**4))
    modal = m.modes(8)
    bend = modal.omega[0][[k.startswith("bending") for k in modal.kinds[0]]][:3]
    np.testing.assert_allclose(bend, exact, rtol=1e-3)
    assert abs(bend[0] / exact[0] - 1) < 1e-6  # Hermite elements converge as h^4


def test_torsion_frequency_closed_form_and_rate(problem):
    # omega_n = (2n-1) pi/(2L) sqrt(GJ/I_p) (uniform clamped-free shaft)
    errors = []
    for n in (5, 10, 20, 40):
        m = beam(problem, n=n)
        exact = np.pi / (2 * m.semispan[0]) * np.sqrt(m.torsion_stiffness[0] /
                                                     m.polar_mass_per_length[0])
        modal = m.modes(4)
        tors = modal.omega[0][list(modal.kinds[0]).index("torsion 1")]
        errors.append(tors / exact - 1)
    assert errors[2] < 1e-3  # the default 20 elements: 0.1 %
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(rates, 2.0, atol=0.05)  # linear elements, consistent mass: h^2


def test_modes_mass_normalized_and_stiffness_diagonal(problem):
    m = beam(problem)
    r = m.modes(6)
    mm = np.einsum("bdi,bde,bej->bij", r.shapes, m.mass_matrix(), r.shapes)
    kk = np.einsum("bdi,bde,bej->bij", r.shapes, m.stiffness_matrix(), r.shapes)
    np.testing.assert_allclose(mm[0], np.eye(6), atol=1e-10)
    np.testing.assert_allclose(kk[0], np.diag(r.omega[0] ** 2), rtol=1e-9,
                               atol=1e-9 * r.omega[0, -1] ** 2)
    assert np.all(np.diff(r.omega[0]) > 0)


@pytest.mark.parametrize("section", ["cavity", "thin_wall"])
def test_table2_initial_first_bending(problem, section):
    # Table 2, initial design: omega_1 = [29.9205 29.9307] rad/s
    r = beam(problem, section).modes(2)
    assert r.labels == ("bending 1", "torsion 1")
    assert r.omega[0, 0] == pytest.approx(29.9256, rel=0.02)


def test_table2_initial_first_torsion(problem):
    # Table 2, initial design: omega_2 = [82.0919 82.1309] rad/s. The cavity section (default)
    # is within 2 %; the thin wall gives 80.1 rad/s (2.4 % low, docs/example1.md), checked
    # here against its own closed form instead.
    cav = beam(problem, "cavity").modes(2).omega[0, 1]
    assert cav == pytest.approx(82.1114, rel=0.02)
    thin = beam(problem, "thin_wall")
    exact = np.pi / (2 * thin.semispan[0]) * np.sqrt(thin.torsion_stiffness[0] /
                                                    thin.polar_mass_per_length[0])
    assert thin.modes(2).omega[0, 1] == pytest.approx(exact, rel=1e-3)
    assert 0.97 < thin.modes(2).omega[0, 1] / 82.1114 < 0.98


def test_section_formulas():
    c, t, s = np.array([2.0]), np.array([0.2]), np.array([0.1])
    thin = thin_wall(c, t, s)
    cav = cavity(c, t, s)
    area = s * c * t / 2
    np.testing.assert_allclose(thin.area, area)
    np.testing.assert_allclose(cav.area, area)
    np.testing.assert_allclose(thin.inertia, area * t**2 / 12)
    k4 = (1 - s) ** 2
    np.testing.assert_allclose(cav.inertia, (1 - k4) * c * t**3 / 48)
    # a solid diamond (s = 1) is two triangles: I = C T^3 / 48 (Roark, Table A.1)
    solid = cavity(c, t, np.array([1.0]))
    np.testing.assert_allclose(solid.inertia, c * t**3 / 48)
    np.testing.assert_allclose(solid.inertia_inplane, t * c**3 / 48)
    # thin walls: the cavity model tends to the thin-wall model as s -> 0
    tiny = np.array([1e-6])
    np.testing.assert_allclose(cavity(c, t, tiny).inertia, thin_wall(c, t, tiny).inertia,
                               rtol=1e-5)
    with pytest.raises(UnknownNameError, match="cavity"):
        section_properties("solid", c, t, s)


def test_point_maps_are_transposes(problem):
    m = beam(problem)
    rng = np.random.default_rng(0)
    u = rng.normal(size=(1, m.n_dof, 3))
    f = rng.normal(size=(1, m.surface.n_points, 3))
    w, wx = m.point_displacement(u)
    assert w.shape == wx.shape == (1, m.surface.n_points, 3)
    np.testing.assert_allclose(np.sum(f * w, axis=1), np.sum(u * m.point_loads(f), axis=1))
    # uniform twist theta about mid-chord (outside the root element, where theta_0 = 0):
    # w = (C/2 - x) theta, dw/dx = -theta
    u = np.zeros((1, m.n_dof, 1))
    u[0, 2 * m.n_elements:, 0] = 0.01
    w, wx = m.point_displacement(u)
    out = m.surface.y[0] > m.semispan[0] / m.n_elements
    np.testing.assert_allclose(w[0, out, 0], (m.chord[0] / 2 - m.surface.x[0, out]) * 0.01)
    np.testing.assert_allclose(wx[0, out], -0.01)
    np.testing.assert_allclose(m.surface.planform_area, m.chord * m.semispan)


def test_static_solutions_closed_form(problem):
    m = beam(problem)
    span, ei, gj = m.semispan[0], m.bending_stiffness[0], m.torsion_stiffness[0]
    # uniform lift q [N/m]: tip deflection q L^4 / (8 EI) (nodally exact for Hermite elements)
    q = 1000.0
    f = (q * span * m.surface.area / m.surface.planform_area[:, None])[:, :, None]
    u = m.static_solve(m.point_loads(f))
    assert (m.tip_vector @ u[0])[0] == pytest.approx(q * span**4 / (8 * ei), rel=1e-10)
    np.testing.assert_allclose(m.stiffness_matrix()[0] @ u[0], m.point_loads(f)[0], atol=1e-6)
    # tip torque T: tip twist T L / GJ
    load = np.zeros((1, m.n_dof, 1))
    load[0, -1, 0] = 500.0
    assert m.static_solve(load)[0, -1, 0] == pytest.approx(500.0 * span / gj, rel=1e-12)
    # tip force P: tip deflection P L^3 / (3 EI); root stress P L (T/2) / I
    load = np.zeros((1, m.n_dof, 1))
    load[0, 2 * m.n_elements - 2, 0] = 800.0
    u = m.static_solve(load)
    assert (m.tip_vector @ u[0])[0] == pytest.approx(800.0 * span**3 / (3 * ei), rel=1e-10)
    sig = 800.0 * span * m.section.extreme_fibre[0] / m.section.inertia[0]
    assert m.stress(u)[0, 0] == pytest.approx(sig, rel=1e-9)  # linear moment: exact


def test_root_stress_of_uniform_load_converges_as_h2(problem):
    # uniform load: root moment q L^2 / 2; the cubic element's end curvature errs by O(h^2)
    errs = []
    for n in (5, 10, 20, 40):
        m = beam(problem, n=n)
        span = m.semispan[0]
        f = (1000.0 * span * m.surface.area / m.surface.planform_area[:, None])[:, :, None]
        sig = m.stress(m.static_solve(m.point_loads(f)))[0, 0]
        exact = 1000.0 * span**2 / 2 * m.section.extreme_fibre[0] / m.section.inertia[0]
        errs.append(abs(sig / exact - 1))
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    np.testing.assert_allclose(rates, 2.0, atol=0.05)
    assert errs[2] < 1e-3


def test_station_vector_and_inertia_loads(problem):
    m = beam(problem)
    np.testing.assert_allclose(m.station_vector(m.semispan), m.tip_vector)
    np.testing.assert_allclose(m.station_vector(0.0), 0.0)
    rng = np.random.default_rng(1)
    u = rng.normal(size=(1, m.n_dof, 1))
    w, wx = m.point_displacement(u)
    # the elastic-axis deflection at a spanwise aero point: h = w - (C/2 - x) theta, theta = -wx
    y, x = m.surface.y[0, 0], m.surface.x[0, 0]
    heave = w[0, 0, 0] + (m.chord[0] / 2 - x) * wx[0, 0, 0]
    assert (m.station_vector(y) @ u[0])[0, 0] == pytest.approx(heave, rel=1e-12)
    # the consistent load of the line load -m a equals that of uniform point forces
    f = m.inertia_loads(np.array([9.80665]))
    q = -m.mass_per_length[0] * 9.80665 * m.semispan[0]
    pts = (q * m.surface.area / m.surface.planform_area[:, None])[:, :, None]
    np.testing.assert_allclose(f[0], m.point_loads(pts)[0, :, 0], rtol=1e-10, atol=1e-8)
    # its tip deflection is the closed form q L^4 / (8 EI) with q = -m a
    tip = m.tip_vector[0] @ m.static_solve(f[:, :, None])[0, :, 0]
    assert tip == pytest.approx(q / m.semispan[0] * m.semispan[0] ** 4 /
                                (8 * m.bending_stiffness[0]), rel=1e-10)
    with pytest.raises(DomainError):
        m.station_vector(2 * m.semispan)


@pytest.mark.parametrize("key,value,quantity", [
    ("thickness", 0.0, "T"), ("chord", -1.0, "C"), ("chord", np.nan, "C"),
    ("youngs_modulus", np.array([0.0]), "material.youngs_modulus"),
    ("density", np.array([np.inf]), "material.density"),
    ("solidity", np.array([1.5]), "geometry.solidity")])
def test_bad_input_raises_domain_error(problem, key, value, quantity):
    with pytest.raises(DomainError) as info:
        beam(problem, **{key: value})
    assert info.value.quantity == quantity


def test_registry_builds_batched_beam(problem):
    assert "beam" in MODELS and "fem" in MODELS
    with pytest.raises(UnknownNameError, match="available: beam, fem"):
        MODELS["plate"]
    x = np.array([[1.6, 18.75], [1.5, 18.0], [2.0, 20.0]]) * FT
    m = build_model(problem, x, nominal(problem, 3))
    assert m.batch == 3 and m.n_dof == 60
    r = m.modes(4)
    one = build_model(problem, x[1:2], nominal(problem, 1)).modes(4)
    np.testing.assert_allclose(r.omega[1], one.omega[0])
    np.testing.assert_allclose(r.shapes[1], one.shapes[0])


def test_point_slope_override_matches_point_displacement(problem):
    m = beam(problem)
    u = np.random.default_rng(4).normal(size=(2, m.n_dof, 3))
    m2 = BeamWing(np.full(2, m.chord[0]), m.thickness[0], m.semispan[0], m.youngs_modulus[0],
                  m.shear_modulus[0], m.density[0], m.solidity[0])
    np.testing.assert_array_equal(m2.point_slope(u), m2.point_displacement(u)[1])


def _varied_beams(problem, b=3):
    """Beams of ``b`` different chords, thicknesses and spans (a batch with distinct samples)."""
    p = nominal(problem, b)
    scale = np.linspace(0.8, 1.2, b)
    return BeamWing(18.75 * FT * scale, 1.6 * FT * scale[::-1], p["geometry.semispan"] * scale,
                    p["material.youngs_modulus"], p["material.shear_modulus"],
                    p["material.density"], p["geometry.solidity"])


def test_steady_aero_stiffness_closed_form_matches_the_point_maps(problem):
    from fuzzywing.structure.base import StructuralModel

    m = _varied_beams(problem)
    coef = np.random.default_rng(6).normal(size=(m.batch, m.surface.n_points))
    closed = m.steady_aero_stiffness(coef)
    maps = StructuralModel.steady_aero_stiffness(m, coef)  # the default, through the maps
    np.testing.assert_allclose(closed, maps, rtol=1e-12, atol=1e-12 * np.abs(maps).max())
    # the slope is that of the twist only: the bending columns carry no aerodynamic stiffness
    assert np.all(closed[:, :, :m._nb] == 0.0) and np.abs(closed[:, :, m._nb:]).max() > 0
    u = np.random.default_rng(7).normal(size=(m.batch, m.n_dof, 1))
    np.testing.assert_allclose(closed @ u, -m.point_loads(coef[:, :, None] * m.point_slope(u)),
                               rtol=1e-10, atol=1e-12 * np.abs(closed @ u).max())


def test_stress_of_few_and_many_load_cases_agree(problem):
    # up to _ROW_CASES load cases take the unit beam's rows, longer histories the elementwise
    # differences: the same stresses
    from fuzzywing.structure.beam import _ROW_CASES

    m = _varied_beams(problem)
    u = np.random.default_rng(9).normal(size=(m.batch, m.n_dof, _ROW_CASES + 4))
    many = m.stress(u)
    few = np.concatenate([m.stress(u[:, :, :_ROW_CASES]), m.stress(u[:, :, _ROW_CASES:])],
                         axis=1)
    np.testing.assert_allclose(few, many, rtol=1e-12)
    curv, rate = m._end_derivatives(u)
    np.testing.assert_allclose(np.einsum("ij,bjk->bik", m._ref["curvature"],
                                         u[:, :m._nb] * m._d[:, :, None]), curv,
                               rtol=1e-9, atol=1e-9 * np.abs(curv).max())
    np.testing.assert_allclose(np.einsum("ij,bjk->bik", m._ref["twist_rate"], u[:, m._nb:]),
                               rate, rtol=1e-12, atol=1e-12 * np.abs(rate).max())


@pytest.mark.parametrize("b", [1, 3])  # one sample (one LU) and a stack
def test_block_solve_of_the_steady_equilibrium_matches_the_dense_solve(problem, b):
    from fuzzywing.aero.piston import steady_force_coefficients
    from fuzzywing.structure.base import StructuralModel

    m = _varied_beams(problem, b)
    p = nominal(problem, b)
    rng = np.random.default_rng(10)
    f = rng.normal(size=(b, m.n_dof, 2))
    signs = []
    # Mach 2 lies below static divergence (about 12 for the nominal beam, test_trim), Mach 25
    # beyond it for some of these beams: both signs of det(K + A_s)
    for mach in (2.0, 25.0):
        coef = steady_force_coefficients(m.surface, np.full(b, mach), p["flight.density"],
                                         p["flight.speed_of_sound"], 2, 1.4)
        u, sign = m.steady_aero_solve(coef, f)
        dense_u, dense_sign = StructuralModel.steady_aero_solve(m, coef, f)  # the default
        np.testing.assert_array_equal(sign, dense_sign)
        signs.extend(sign)
        np.testing.assert_allclose(u, dense_u, rtol=1e-9, atol=1e-12 * np.abs(dense_u).max())
        kmat = m.stiffness_matrix() + m.steady_aero_stiffness(coef)
        np.testing.assert_allclose(kmat @ u, f, atol=1e-9 * np.abs(f).max())
    assert signs[:b] == [1.0] * b and -1.0 in signs[b:]
