"""The FE wing through the structural-model interface: the identities the analyses rely on."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fuzzywing.exceptions import DomainError
from fuzzywing.structure import MODELS, build_model
from fuzzywing.structure.fem import FEWing
from fuzzywing.units import G0


@pytest.fixture(scope="module")
def wing(example2):
    return build_model(example2, example2.design.x0[None], example2.nominal())


def test_registered_under_fem(example2, wing):
    assert isinstance(wing, FEWing)
    assert MODELS["fem"].__module__ == "fuzzywing.structure.fem.wing"
    assert wing.batch == 1 and wing.n_dof == wing.mesh.n_dof


def test_virtual_work_of_point_loads(wing):
    rng = np.random.default_rng(1)
    u = rng.normal(size=(1, wing.n_dof, 3))
    f = rng.normal(size=(1, wing.surface.n_points, 3))
    w, _ = wing.point_displacement(u)
    assert np.sum(f * w) == pytest.approx(np.sum(u * wing.point_loads(f)), rel=1e-12)


def test_rigid_motions_at_the_aero_points(wing):
    # points of triangles clear of the clamped root row (whose nodes do not move)
    m = wing.mesh
    free = np.all(m.y[m.triangles] > 0.0, axis=1)
    w, wx = wing.point_displacement(wing.rigid_vector[None, :, None])
    np.testing.assert_allclose(w[0, free], 1.0, rtol=1e-12)
    np.testing.assert_allclose(wx[0, free], 0.0, atol=1e-12)
    # pitch nose-up by theta about x0: w = -theta (x - x0) on every free w DOF
    theta, x0 = 1e-3, 3.0
    q = np.zeros(wing.n_dof)
    for kind, xs in ((2, m.x), (3, m.x[m.top_of_mid])):
        sel = m.dof_kind == kind
        q[sel] = -theta * (xs[m.dof_node[sel]] - x0)
    w, wx = wing.point_displacement(q[None, :, None])
    np.testing.assert_allclose(w[0, free, 0], -theta * (wing.surface.x[0, free] - x0),
                               atol=1e-14)
    np.testing.assert_allclose(wx[0, free], -theta, rtol=1e-10)


def test_surface_covers_the_planform(example2, wing):
    s = wing.surface
    assert s.planform_area[0] == pytest.approx(example2.value("geometry.planform_area"), rel=1e-4)
    # parabolic-arc section: slope +2 tau at the leading edge, -2 tau at the trailing edge
    tau = example2.value("geometry.thickness_ratio")
    assert np.all(np.abs(s.thickness_slope) < 2 * tau)
    assert s.thickness_slope.max() > 1.5 * tau and s.thickness_slope.min() < -1.5 * tau


def test_inertia_loads_and_masses(example2, wing):
    F = wing.inertia_loads(np.array([G0]))
    moving = -(F[0] @ wing.rigid_vector) / G0
    total = wing.structural_mass[0] + wing.attached_mass[0]
    # Table 3: half the engines and fuel on each wing
    assert wing.attached_mass[0] * G0 == pytest.approx(
        0.5 * (example2.value("masses.engines") + example2.value("masses.fuel")))
    # the mass lumped on the clamped root nodes does not move
    assert 0.9 * total < moving < total


def test_static_solve_and_stress(wing):
    rng = np.random.default_rng(2)
    F = rng.normal(size=(1, wing.n_dof, 2))
    u = wing.static_solve(F)
    K = wing.stiffness_sparse()
    np.testing.assert_allclose(K @ u[0], F[0], atol=1e-9 * np.abs(F).max())
    s = wing.stress(u)
    np.testing.assert_allclose(wing.stress(3.0 * u), 3.0 * s, rtol=1e-12)
    np.testing.assert_allclose(wing.stress(np.zeros_like(u)), 0.0)
    assert np.all(s > 0)


def test_tip_and_station_selectors(wing):
    q = wing.rigid_vector[None, :, None]
    assert (wing.tip_vector @ q[0])[0, 0] == pytest.approx(1.0)
    assert (wing.station_vector(3.0) @ q[0])[0, 0] == pytest.approx(1.0)
    with pytest.raises(DomainError, match="span station"):
        wing.station_vector(-1.0)
    with pytest.raises(DomainError, match="outside the planform"):
        wing.point_vector(-5.0, 1.0)


def test_batch_equals_single_samples(example2):
    x0 = example2.design.x0
    x = np.stack([x0, x0 * np.array([1.2, 1.0, 0.9, 1.0, 1.1, 0.8])])
    p = example2.nominal()
    E = np.array([p["material.youngs_modulus"], 1.05 * p["material.youngs_modulus"]])
    both = build_model(example2, x, {**p, "material.youngs_modulus": E})
    om = both.modes(3).omega
    for b in range(2):
        one = build_model(example2, x[b:b + 1], {**p, "material.youngs_modulus": E[b:b + 1]})
        np.testing.assert_allclose(one.modes(3).omega[0], om[b], rtol=1e-10)
    # stiffer skins and E raise the frequencies; the structural mass is linear in x
    assert both.structural_mass[1] != both.structural_mass[0]


def test_frequency_scales_with_sqrt_of_youngs_modulus_without_attached_mass(example2):
    p = {**example2.nominal(), "masses.engines": 0.0, "masses.fuel": 0.0}
    a = build_model(example2, example2.design.x0[None], p).modes(2).omega
    p["material.youngs_modulus"] = 4.0 * p["material.youngs_modulus"]
    p["material.shear_modulus"] = 4.0 * example2.value("material.youngs_modulus") / 2.666
    b = build_model(example2, example2.design.x0[None], p).modes(2).omega
    np.testing.assert_allclose(b, 2.0 * a, rtol=1e-9)


@pytest.mark.parametrize("j", [2, 4, 5])
def test_zero_or_negative_thickness_is_named(example2, j):
    x = example2.design.x0.copy()
    x[j] = 0.0 if j != 4 else -1e-3
    with pytest.raises(DomainError, match=example2.design.names[j]) as exc:
        build_model(example2, x[None], example2.nominal())
    assert exc.value.quantity == example2.design.names[j]


def test_geometry_cannot_vary_within_a_batch(example2):
    p = {**example2.nominal(), "geometry.depth_ratio": np.array([0.02, 0.03])}
    with pytest.raises(DomainError, match="same for every sample"):
        build_model(example2, np.stack([example2.design.x0] * 2), p)


def test_volume_fuel_distribution_option(example2):
    pv = dataclasses.replace(example2, options={**example2.options, "fuel_distribution": "volume"})
    a = build_model(example2, example2.design.x0[None], example2.nominal())
    b = build_model(pv, example2.design.x0[None], example2.nominal())
    # the same fuel mass, moved inboard (where the box is deep): the frequencies rise
    assert b.attached_mass[0] == pytest.approx(a.attached_mass[0])
    assert b.modes(1).omega[0, 0] > a.modes(1).omega[0, 0]


def test_direct_aeroelastic_solve_satisfies_the_coupled_equations(wing):
    rng = np.random.default_rng(5)
    coef = 1e5 * rng.normal(size=(1, wing.surface.n_points))
    F = rng.normal(size=(1, wing.n_dof, 2))
    u = wing.solve_with_aero(coef, F)
    _, wx = wing.point_displacement(u)
    residual = wing.stiffness_sparse() @ u[0] - wing.point_loads(coef[:, :, None] * wx)[0] - F[0]
    assert np.abs(residual).max() < 1e-8 * np.abs(F).max()
    # and with no aerodynamics it is the static solve (two different LU factorizations of a
    # stiffness matrix of condition ~1e8: agreement to ~1e-8 of the largest displacement)
    u0, u1 = wing.solve_with_aero(0 * coef, F), wing.static_solve(F)
    assert np.abs(u0 - u1).max() < 1e-6 * np.abs(u1).max()


def test_trim_by_the_direct_solve_matches_the_shared_trim(example2, wing):
    # the shared trim (fixed-point iteration at the initial design) against the same trim built
    # on solve_with_aero: root angle from the lift balance of the unit-angle state
    from fuzzywing.aero.piston import steady_force_coefficients
    from fuzzywing.analysis import trim as tr
    from fuzzywing.atmosphere import air_data

    params = {k: np.atleast_1d(v) if np.ndim(v) == 0 else v for k, v in example2.nominal().items()}
    air = air_data(params)
    lift = tr.required_lift(wing, params, example2.options)
    ref = tr.trim(wing, lift, air.density, air.speed_of_sound, air.mach, order=2,
                  gamma=air.gamma, method="iterate")
    assert ref.converged[0]
    c = steady_force_coefficients(wing.surface, air.mach, air.density, air.speed_of_sound, 2,
                                  air.gamma)
    f_alpha = -c[:, :, None]  # unit nose-up root angle: dw/dx = -1
    u = wing.solve_with_aero(c, wing.point_loads(f_alpha))
    _, wx = wing.point_displacement(u)
    alpha = lift / (f_alpha.sum() + (c[:, :, None] * wx).sum())
    assert alpha[0] == pytest.approx(ref.root_aoa[0], rel=1e-8)
    assert (wing.tip_vector @ (alpha[0] * u[0]))[0, 0] == pytest.approx(ref.tip_deflection[0],
                                                                       rel=1e-7)
