"""The beam wing against fields it must reproduce exactly, and its input checks.

Cubic Hermite bending and linear torsion elements interpolate a cubic deflection and a linear
twist exactly, and their end curvatures and twist rates are those of the interpolant: so the
point maps, the station selector and the stresses are checked against closed forms of such
fields, and the stresses of arbitrary states against the Hermite basis differentiated here.
Each test builds its unit beam afresh (the matrices are cached per element count).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import scipy.linalg

from fuzzywing.exceptions import DomainError
from fuzzywing.schema import LENGTH
from fuzzywing.structure import beam as beam_module
from fuzzywing.structure.beam import BeamWing, build, design_dimensions, design_names_error
from fuzzywing.structure.sections import thin_wall

C, T, L, E, G, RHO, S = 2.0, 0.3, 10.0, 70e9, 27e9, 2700.0, 0.1


@pytest.fixture(autouse=True)
def fresh_unit_beam():
    beam_module._unit_beam.cache_clear()
    beam_module._mode_names.cache_clear()


def _beam(n=4, **over):
    args = dict(chord=C, thickness=T, semispan=L, youngs_modulus=E, shear_modulus=G,
                density=RHO, solidity=S)
    args.update(over)
    return BeamWing(**args, n_elements=n)


def _bredt_tau_per_rate(c, t):
    # tau = G J theta' / (2 A_e t_w) with J = 4 A_e^2 t_w / p (Bredt-Batho): tau = G theta' 2 A_e/p
    return 2 * (c * t / 2) / (2 * np.sqrt(c**2 + t**2))


def _hermite_curvature(n, u_unit):
    """w'' of the unit beam at every element start, then every end, from the textbook basis
    N1 = 1 - 3 xi^2 + 2 xi^3, N2 = h (xi - 2 xi^2 + xi^3), N3 = 3 xi^2 - 2 xi^3,
    N4 = h (xi^3 - xi^2), differentiated twice (d/dy = d/dxi / h)."""
    P = np.polynomial.Polynomial
    h = 1.0 / n
    basis = [P([1, 0, -3, 2]), h * P([0, 1, -2, 1]), P([0, 0, 3, -2]), h * P([0, 0, -1, 1])]
    d2 = [f.deriv(2) for f in basis]
    full = np.concatenate([np.zeros((2,) + u_unit.shape[1:]), u_unit])
    start = np.stack([sum(d2[a](0.0) * full[2 * e + a] for a in range(4)) for e in range(n)])
    end = np.stack([sum(d2[a](1.0) * full[2 * e + a] for a in range(4)) for e in range(n)])
    return np.concatenate([start, end]) / h**2


@pytest.mark.parametrize("n", [1, 3, 7])
def test_cubic_deflection_and_linear_twist_are_reproduced_exactly(n):
    m = _beam(n)
    a, b, c = 2e-3, -1.5e-4, 4e-4  # w = a y^2 + b y^3 (clamped: w(0) = w'(0) = 0), theta = c y
    y = np.arange(1, n + 1) * L / n
    u = np.zeros((1, m.n_dof, 1))
    u[0, 0:2 * n:2, 0] = a * y**2 + b * y**3
    u[0, 1:2 * n:2, 0] = 2 * a * y + 3 * b * y**2
    u[0, 2 * n:, 0] = c * y
    w, wx = m.point_displacement(u)
    yp, xp = m.surface.y[0], m.surface.x[0]
    np.testing.assert_allclose(w[0, :, 0], a * yp**2 + b * yp**3 + (C / 2 - xp) * c * yp,
                               rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(wx[0, :, 0], -c * yp, rtol=1e-12)
    np.testing.assert_allclose(m.point_slope(u)[0, :, 0], -c * yp, rtol=1e-12)
    for ys in (0.0, 0.37 * L, 0.5 * L, L):
        assert (m.station_vector(ys) @ u[0])[0, 0] == pytest.approx(a * ys**2 + b * ys**3,
                                                                    rel=1e-12, abs=1e-15)
    # w'' = 2 a + 6 b y is largest at the root here; the twist rate c is uniform
    sigma = E * T / 2 * np.abs(2 * a + 6 * b * np.r_[0.0, y])
    tau = G * c * _bredt_tau_per_rate(C, T)
    ref = (0.5 * sigma + np.sqrt(0.25 * sigma**2 + tau**2)).max()
    assert m.stress(u)[0, 0] == pytest.approx(ref, rel=1e-10)


@pytest.mark.parametrize("k", [5, 16, 20])  # the unit beam's rows (<= 16 cases), then elementwise
def test_stress_of_arbitrary_states_from_the_hermite_basis(k):
    n = 6
    m = _beam(n, chord=np.array([C, 1.6]), thickness=np.array([T, 0.5]),
              semispan=np.array([L, 7.0]))
    u = np.random.default_rng(11).normal(size=(2, m.n_dof, k)) * 1e-3
    got = m.stress(u)
    for b in range(2):
        span = m.semispan[b]
        unit = u[b, :2 * n].copy()
        unit[1::2] *= span  # physical slopes -> unit-beam slopes
        curv = _hermite_curvature(n, unit) / span**2
        theta = np.concatenate([np.zeros((1, k)), u[b, 2 * n:]])
        rate = np.tile(np.diff(theta, axis=0) / (span / n), (2, 1))
        sigma = E * m.thickness[b] / 2 * curv
        tau = G * rate * _bredt_tau_per_rate(m.chord[b], m.thickness[b])
        ref = (0.5 * np.abs(sigma) + np.sqrt(0.25 * sigma**2 + tau**2)).max(axis=0)
        np.testing.assert_allclose(got[b], ref, rtol=1e-10)


def test_tip_loads_give_the_closed_form_deflection_slope_and_twist_at_every_node():
    n = 5
    m = _beam(n)
    ei, gj = m.bending_stiffness[0], m.torsion_stiffness[0]
    y = np.arange(1, n + 1) * L / n
    F = np.zeros((1, m.n_dof, 2))
    F[0, 2 * n - 2, 0] = 800.0  # tip force P
    F[0, -1, 1] = 500.0  # tip torque
    u = m.static_solve(F)
    # cantilever under a tip force (Timoshenko & Gere, Mechanics of Materials, App. G):
    # w = P y^2 (3 L - y) / (6 EI), w' = P y (2 L - y) / (2 EI); nodally exact for Hermite
    np.testing.assert_allclose(u[0, 0:2 * n:2, 0], 800.0 * y**2 * (3 * L - y) / (6 * ei),
                               rtol=1e-11)
    np.testing.assert_allclose(u[0, 1:2 * n:2, 0], 800.0 * y * (2 * L - y) / (2 * ei),
                               rtol=1e-11)
    np.testing.assert_allclose(u[0, 2 * n:, 0], 0.0, atol=0.0)
    np.testing.assert_allclose(u[0, 2 * n:, 1], 500.0 * y / gj, rtol=1e-11)  # theta = T y / GJ
    np.testing.assert_allclose(u[0, :2 * n, 1], 0.0, atol=0.0)
    # the pure torque stresses the wall by Bredt's shear flow, T / (2 A_e t)
    area = S * C * T / 2
    t_wall = area / (2 * np.sqrt(C**2 + T**2))
    assert m.stress(u)[0, 1] == pytest.approx(500.0 / (2 * (C * T / 2) * t_wall), rel=1e-10)
    # integer loads are solved as the same loads in floating point
    ints = np.zeros((1, m.n_dof, 1), dtype=int)
    ints[0, 2 * n - 2, 0] = 800
    np.testing.assert_array_equal(m.static_solve(ints), m.static_solve(F[:, :, :1]))


def test_one_element_frequencies_are_those_of_the_element_matrices():
    # one cubic element (Przemieniecki, Ch. 5 and 11): K = EI/L^3 [[12, -6L], [-6L, 4L^2]],
    # M = m L / 420 [[156, -22L], [-22L, 4L^2]] on (w_tip, w'_tip); omega_1 = 3.533 sqrt(EI/(m L^4))
    # (Petyt, Introduction to Finite Element Vibration Analysis, Sec. 3.6: 0.5 % above 3.516)
    m = _beam(1)
    lam = scipy.linalg.eigh(np.array([[12.0, -6.0], [-6.0, 4.0]]),
                            np.array([[156.0, -22.0], [-22.0, 4.0]]) / 420, eigvals_only=True)
    scale = np.sqrt(m.bending_stiffness[0] / (m.mass_per_length[0] * L**4))
    assert np.sqrt(lam[0]) == pytest.approx(3.533, abs=5e-4)
    # one linear torsion element: K = GJ/L, M = I_p L / 3, omega = sqrt(3 GJ / I_p) / L
    omega_t = np.sqrt(3 * m.torsion_stiffness[0] / m.polar_mass_per_length[0]) / L
    r = m.modes(3)
    np.testing.assert_allclose(np.sort(r.omega[0]),
                               np.sort(np.r_[np.sqrt(lam) * scale, omega_t]), rtol=1e-12)
    assert m.n_dof == 3 and r.n_modes == 3


def test_surface_masses_and_broadcast_scalars_are_per_sample():
    span = np.array([8.0, 10.0, 12.0])
    m = _beam(4, semispan=span)  # the other inputs are scalars
    assert m.batch == 3 and m.chord.shape == (3,) and m.solidity.shape == (3,)
    sf = m.surface
    for field in ("x", "y", "area", "thickness_slope", "chord"):
        assert getattr(sf, field).shape == (3, sf.n_points)
    np.testing.assert_array_equal(sf.chord, C)
    np.testing.assert_array_equal(sf.pitch_axis_x, np.full(3, C / 2))
    front = sf.x < C / 2
    np.testing.assert_allclose(sf.thickness_slope[front], T / C, rtol=1e-15)
    np.testing.assert_allclose(sf.thickness_slope[~front], -T / C, rtol=1e-15)
    # the structure's mass is rho A L with A = s C T / 2; nothing attached (masses at the root)
    np.testing.assert_allclose(m.structural_mass, RHO * S * C * T / 2 * span, rtol=1e-15)
    np.testing.assert_array_equal(m.attached_mass, np.zeros(3))
    for b in range(3):
        one = _beam(4, semispan=span[b])
        for field in ("x", "y", "area", "thickness_slope", "chord", "pitch_axis_x"):
            np.testing.assert_array_equal(getattr(sf, field)[b], getattr(one.surface, field)[0])
        np.testing.assert_array_equal(m.modes(5).omega[b], one.modes(5).omega[0])


@pytest.mark.parametrize("b", [2, 3])
def test_modes_of_samples_in_different_orders(b):
    # a low shear modulus puts torsion below the first bending mode in the first sample
    g = np.full(b, G)
    g[0] = G / 400
    m = _beam(6, shear_modulus=g, semispan=np.full(b, L))
    r = m.modes(4)
    assert r.labels == ()  # the order differs between samples
    assert r.kinds[0][0] == "torsion 1" and r.kinds[1][0] == "bending 1"
    for i in range(b):
        one = _beam(6, shear_modulus=g[i]).modes(4)
        np.testing.assert_array_equal(r.kinds[i], one.kinds[0])
        np.testing.assert_allclose(r.omega[i], one.omega[0], rtol=1e-15)
        np.testing.assert_allclose(r.shapes[i], one.shapes[0], rtol=1e-15)
    same = _beam(6, semispan=np.full(b, L)).modes(4)
    assert same.labels == _beam(6).modes(4).labels and same.labels[0] == "bending 1"
    assert same.kinds.shape == (b, 4)


def test_mode_count_limits():
    m = _beam(3)
    assert m.modes(1).n_modes == 1 and m.modes(9).n_modes == 9
    for n in (0, 10):
        with pytest.raises(DomainError) as info:
            m.modes(n)
        assert str(info.value) == f"number of modes must lie in [1, 9], found {n}"
        assert info.value.quantity == "modes"


@pytest.mark.parametrize("key,value,quantity,found", [
    ("semispan", 0.0, "geometry.semispan", "0"),
    ("shear_modulus", -1.0, "material.shear_modulus", "-1"),
    ("solidity", 0.0, "geometry.solidity", "0")])
def test_each_input_is_named_in_its_error(key, value, quantity, found):
    with pytest.raises(DomainError) as info:
        _beam(**{key: value})
    assert info.value.quantity == quantity
    assert str(info.value) == f"{quantity} must be positive and finite, found {found} (SI)"


def test_structural_limits_and_their_messages():
    assert _beam(solidity=1.0).solidity[0] == 1.0  # a solid diamond is allowed
    with pytest.raises(DomainError) as info:
        _beam(solidity=1.5)
    assert str(info.value) == "geometry.solidity must not exceed 1"
    assert _beam(1).n_elements == 1
    with pytest.raises(DomainError) as info:
        _beam(0)
    assert str(info.value) == "beam_elements must be >= 1"
    assert info.value.quantity == "beam_elements"
    with pytest.raises(DomainError) as info:
        _beam(chord=np.full((2, 2), C))
    assert str(info.value) == "beam inputs must be scalars or arrays (B,), found shape (2, 2)"
    assert info.value.quantity == "batch"


def test_station_limits():
    m = _beam(4, semispan=1.0)
    # a station within the rounding allowance of the tip is the tip
    np.testing.assert_array_equal(m.station_vector(1.0 + 5e-13), m.tip_vector)
    np.testing.assert_array_equal(m.station_vector(1.0 + 1e-12), m.tip_vector)
    for y in (-1e-3, 1.0 + 1e-9):
        with pytest.raises(DomainError) as info:
            m.station_vector(y)
        assert str(info.value) == "span station must lie in [0, semispan]"
        assert info.value.quantity == "station"


def _fake_problem(names, **options):
    opts = {"section_model": "cavity", "beam_elements": 20}
    opts.update(options)
    return SimpleNamespace(design=SimpleNamespace(names=tuple(names)), options=opts)


def _params(b=1):
    return {"geometry.semispan": np.full(b, L), "material.youngs_modulus": np.full(b, E),
            "material.shear_modulus": np.full(b, G), "material.density": np.full(b, RHO),
            "geometry.solidity": np.full(b, S)}


def test_build_reads_the_design_and_the_options():
    m = build(_fake_problem(["C", "T"], section_model="thin_wall", beam_elements=7),
              np.array([[C, T], [1.5, 0.2]]), _params(2))
    assert m.section_model == "thin_wall" and m.n_elements == 7 and m.n_dof == 21
    np.testing.assert_array_equal(m.chord, [C, 1.5])
    np.testing.assert_array_equal(m.thickness, [T, 0.2])
    ref = thin_wall(np.array([C, 1.5]), np.array([T, 0.2]), np.full(2, S))
    np.testing.assert_allclose(m.section.inertia, ref.inertia, rtol=1e-15)
    with pytest.raises(DomainError) as info:
        build(_fake_problem(["T", "span"]), np.array([[T, C]]), _params())
    assert str(info.value) == "the beam needs design variables 'T' and 'C', found ('T', 'span')"
    assert info.value.quantity == "design"


def test_declarations():
    assert design_dimensions(["T", "C", "x3"], {}) == {"T": LENGTH, "C": LENGTH}
    assert design_names_error(["C", "T"], {}) is None
    assert design_names_error(["T", "x"], {}).endswith("; found T, x")
    assert design_names_error([], {}).endswith("; found none")
    assert beam_module.free_dofs({"beam_elements": 7}, {}) == 21
