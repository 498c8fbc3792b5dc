"""The FE wing through the structural-model interface: the identities the analyses rely on."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp

import fuzzywing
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


# -- the shared trim on the FE wing (fuzzywing.analysis.trim) --------------------------------

IN = 0.0254
#: Table 4's optimum design (interval midpoints rounded as in the issue): x1..x5 [in], x6 [in^2].
TABLE4_OPTIMUM = np.array([0.21, 0.10, 0.09, 0.068, 0.24, 0.25 * IN]) * IN


def _trim_setup(example2, x, scale=None):
    from fuzzywing.analysis import trim as tr
    from fuzzywing.atmosphere import air_data

    params = {k: np.atleast_1d(v) if np.ndim(v) == 0 else v for k, v in example2.nominal().items()}
    params.update(scale or {})
    x = np.atleast_2d(x)
    model = build_model(example2, x, params)
    b = x.shape[0]
    params = {k: np.broadcast_to(v, (b,)) if np.size(v) == 1 else v for k, v in params.items()}
    air = air_data(params)
    return model, air, tr.required_lift(model, params, example2.options)


def _trim_residuals(model, air, lift, res):
    """Relative residuals of the lift equation and of ``K u = F_aero(alpha_0, u)``, (B,) each."""
    from fuzzywing.aero.piston import steady_force_coefficients

    c = steady_force_coefficients(model.surface, air.mach, air.density, air.speed_of_sound, 2,
                                  air.gamma)
    wx = model.point_slope(res.u[:, :, None])[:, :, 0]
    f = c * (wx - res.root_aoa[:, None])  # dw/dx of the pitched, deformed wing
    lift_error = np.abs(f.sum(axis=1) - lift) / lift
    F = model.point_loads(f[:, :, None])[:, :, 0]
    k_error = np.array([np.abs(model.stiffness_sparse(b) @ res.u[b] - F[b]).max()
                        / np.abs(F[b]).max() for b in range(model.batch)])
    return lift_error, k_error


def test_trim_at_the_initial_design_is_unchanged_by_the_direct_solve(example2):
    from fuzzywing.analysis import trim as tr

    model, air, lift = _trim_setup(example2, example2.design.x0)
    res = tr.trim(model, lift, air.density, air.speed_of_sound, air.mach, gamma=air.gamma)
    assert res.method == "model" and res.status[0] == tr.TRIMMED
    # the fixed-point iteration, the trim's method before the direct solve, converges here
    # (spectral radius of K^-1 A_s 0.59) and gives the same state
    it = tr.trim(model, lift, air.density, air.speed_of_sound, air.mach, gamma=air.gamma,
                 method="iterate")
    assert it.converged[0]
    assert res.root_aoa[0] == pytest.approx(it.root_aoa[0], rel=1e-8)
    assert res.tip_deflection[0] == pytest.approx(it.tip_deflection[0], rel=1e-8)
    assert res.stress[0] == pytest.approx(it.stress[0], rel=1e-8)
    # docs/example2.md, mesh-convergence table, level 0: alpha_0 4.9961 deg, tip 64.61 in
    assert np.degrees(res.root_aoa[0]) == pytest.approx(4.9961, abs=5e-5)
    assert res.tip_deflection[0] / IN == pytest.approx(64.61, abs=5e-3)
    le, ke = _trim_residuals(model, air, lift, res)
    assert le[0] < 1e-8 and ke[0] < 1e-8


def test_trim_at_table4_optimum_where_the_iteration_fails(example2):
    from fuzzywing.analysis import trim as tr

    model, air, lift = _trim_setup(example2, TABLE4_OPTIMUM)
    res = tr.trim(model, lift, air.density, air.speed_of_sound, air.mach, gamma=air.gamma)
    assert res.converged[0] and np.isfinite(res.root_aoa[0])
    le, ke = _trim_residuals(model, air, lift, res)
    assert le[0] < 1e-8 and ke[0] < 1e-8
    # the dense direct solve of the same system (LAPACK) agrees
    dense = tr.trim(model, lift, air.density, air.speed_of_sound, air.mach, gamma=air.gamma,
                    method="direct")
    assert dense.converged[0]
    assert res.root_aoa[0] == pytest.approx(dense.root_aoa[0], rel=1e-8)
    np.testing.assert_allclose(res.u, dense.u, rtol=0, atol=1e-8 * np.abs(dense.u).max())
    # the fixed-point iteration does not converge here (a complex pair of K^-1 A_s of modulus
    # 0.94), and says so
    it = tr.trim(model, lift, air.density, air.speed_of_sound, air.mach, gamma=air.gamma,
                 method="iterate", maxiter=60)
    assert it.status[0] == tr.NOT_CONVERGED and np.isnan(it.root_aoa[0])


def test_trim_over_random_designs_in_the_bounds(example2):
    from fuzzywing.analysis import trim as tr

    rng = np.random.default_rng(11)
    lo, hi = example2.design.lower, example2.design.upper
    x = lo + (hi - lo) * rng.random((20, lo.size))
    x[0] = lo  # the thinnest corner: spectral radius of K^-1 A_s 2.3, no real eigenvalue above 1
    model, air, lift = _trim_setup(example2, x)
    res = tr.trim(model, lift, air.density, air.speed_of_sound, air.mach, gamma=air.gamma)
    assert res.converged.all() and (res.status == tr.TRIMMED).all()
    assert np.all(res.root_aoa > 0) and np.all(res.tip_deflection > 0)
    le, ke = _trim_residuals(model, air, lift, res)
    assert le.max() < 1e-8 and ke.max() < 1e-8
    # batch = one sample at a time
    one, air1, lift1 = _trim_setup(example2, x[7])
    r1 = tr.trim(one, lift1, air1.density, air1.speed_of_sound, air1.mach, gamma=air1.gamma)
    assert r1.root_aoa[0] == pytest.approx(res.root_aoa[7], rel=1e-12)


def test_trim_beyond_divergence_is_reported(example2):
    from fuzzywing.analysis import trim as tr

    # reference: the generalized eigenproblem A_s u = lambda K u at the initial design (dense
    # scipy.linalg.eigvals, test_fem_wing.py::test_divergence_pressure_of_the_initial_design)
    # has one real eigenvalue of any size, 3.25e-5: static divergence at q_D = 30,768 q, so a
    # stiffness 2e-5 of the nominal one (q_D = 0.62 q) is beyond it and 1e-4 (3.1 q) below
    E = example2.nominal()["material.youngs_modulus"]
    for factor, diverged in ((2e-5, True), (1e-4, False)):
        scale = {"material.youngs_modulus": np.atleast_1d(factor * E)}
        model, air, lift = _trim_setup(example2, example2.design.x0, scale)
        res = tr.trim(model, lift, air.density, air.speed_of_sound, air.mach, gamma=air.gamma)
        dense = tr.trim(model, lift, air.density, air.speed_of_sound, air.mach,
                        gamma=air.gamma, method="direct")
        # the sparse LU's determinant sign and LAPACK's slogdet agree
        assert res.status[0] == dense.status[0] == (tr.DIVERGED if diverged else tr.TRIMMED)
        assert np.isnan(res.root_aoa[0]) == diverged
    assert "divergence" in res.messages[0] or not diverged
    with pytest.warns(tr.TrimWarning, match="1 of 1 samples beyond static divergence"):
        r = fuzzywing.analyze(example2, params={"material.youngs_modulus": 2e-5 * E},
                              analyses=("trim",))
    assert not r["trim_converged"][0] and np.isnan(r["root_aoa"][0])


@pytest.mark.slow
def test_divergence_pressure_of_the_initial_design(example2):
    import scipy.linalg as sl

    from fuzzywing.aero.piston import steady_force_coefficients

    model, air, _ = _trim_setup(example2, example2.design.x0)
    c = steady_force_coefficients(model.surface, air.mach, air.density, air.speed_of_sound, 2,
                                  air.gamma)
    A = model.assembly
    a_s = (A.w_points_t @ sp.diags(c[0]) @ A.wx_points).toarray()
    lam = sl.eigvals(a_s, model.stiffness_sparse().toarray())
    lam = lam[np.isfinite(lam)]
    real = lam[(np.abs(lam.imag) <= 1e-9 * np.abs(lam)) & (lam.real > 1e-6 * np.abs(lam).max())].real
    assert real.size == 1 and 1.0 / real[0] == pytest.approx(30_768, rel=1e-3)
    # the iteration matrix's spectral radius (docs/example2.md): 0.59, a complex pair
    assert np.sort(np.abs(lam))[-1] == pytest.approx(0.591, abs=1e-3)


def test_example2_file_sets_the_common_flutter_and_trim_options(tmp_path):
    from importlib.resources import files

    from fuzzywing.exceptions import ProblemFileError

    text = (files("fuzzywing") / "problems" / "example2.toml").read_text()
    assert "\n[options]\n" in text
    extra = 'flutter_method = "eig"\nflutter_mach_min = 1.2\ntrim_inertia_relief = true\n'
    path = tmp_path / "ex2.toml"
    path.write_text(text.replace("\n[options]\n", "\n[options]\n" + extra, 1))
    p = fuzzywing.load_problem(path)
    assert (p.options["flutter_method"], p.options["flutter_mach_min"],
            p.options["trim_inertia_relief"]) == ("eig", 1.2, True)
    # a beam-only option stays rejected in an FE problem
    path.write_text(text.replace("\n[options]\n", "\n[options]\nbeam_elements = 8\n", 1))
    with pytest.raises(ProblemFileError, match="beam_elements"):
        fuzzywing.load_problem(path)


def test_stress_components_reproduce_the_element_stresses_from_the_strains(example2):
    # reference: the plane-stress law on the strain operators written out here (CST strains
    # -> sigma_x, sigma_y, tau_xy -> largest principal magnitude; web shear G gamma; bar E eps)
    from fuzzywing.structure.fem.elements import principal_max

    x0 = example2.design.x0
    p = example2.nominal()
    E = p["material.youngs_modulus"] * np.array([1.0, 1.04])
    wing = build_model(example2, np.stack([x0, 1.1 * x0]), {**p, "material.youngs_modulus": E})
    rng = np.random.default_rng(31)
    u = wing.static_solve(rng.normal(size=(2, wing.n_dof, 3)))
    A = wing.assembly
    comp = wing.stress_components(u)
    nt, nw, nb = A.strain_cst.shape[0] // 3, A.strain_web.shape[0], A.strain_bar.shape[0]
    assert comp.shape == (2, 3 * nt + nw + nb, 3)
    for b in range(2):
        eps = (A.strain_cst @ u[b]).reshape(nt, 3, 3)
        nu = wing.nu[b]
        f = wing.E[b] / (1 - nu**2)
        sx = f * (eps[:, 0] + nu * eps[:, 1])
        sy = f * (nu * eps[:, 0] + eps[:, 1])
        txy = f * 0.5 * (1 - nu) * eps[:, 2]
        tri = principal_max(sx, sy, txy)
        web = np.abs(wing.G[b] * (A.strain_web @ u[b]))
        bar = np.abs(wing.E[b] * (A.strain_bar @ u[b]))
        scale = max(tri.max(), web.max(), bar.max())
        got = wing.element_stresses(u)
        for name, ref in (("triangles", tri), ("webs", web), ("bars", bar)):
            np.testing.assert_allclose(got[name][b], ref, rtol=0, atol=1e-13 * scale)
        np.testing.assert_allclose(wing.stress(u)[b], np.max(np.concatenate([tri, web, bar]),
                                                             axis=0), rtol=1e-13)
    # the magnitude is a function of the components alone
    np.testing.assert_array_equal(wing.stress_of_components(comp), wing.stress(u))


def test_modal_stress_from_precomputed_components_equals_the_stress_of_the_displacement(
        example2):
    # the load cases' modal stress recovery: the modes' stress components formed once, then
    # C q per time, against the wing's stress of the superposed displacement Phi q
    from fuzzywing.analysis._dynamics import modal_basis, stress_history

    p = example2.nominal()
    E = p["material.youngs_modulus"] * np.array([1.0, 0.97])
    wing = build_model(example2, np.stack([example2.design.x0] * 2),
                       {**p, "material.youngs_modulus": E})
    basis = modal_basis(wing, 3)
    assert basis.stress_components is not None
    assert basis.stress_components.shape[::2] == (2, 3)
    q = np.random.default_rng(32).normal(size=(2, 3, 40)) * 1e-2
    ref = wing.stress(np.einsum("bdn,bnk->bdk", basis.shapes, q))
    new = basis.stress(q)
    np.testing.assert_allclose(new, ref, rtol=1e-12)
    np.testing.assert_allclose(stress_history(basis.stress, q), ref, rtol=1e-12)
    # a model without stress components (the beam) keeps the displacement path
    beam_prob = fuzzywing.load_problem("example1")
    beam = build_model(beam_prob, beam_prob.design.x0[None], beam_prob.nominal())
    bb = modal_basis(beam, 2)
    assert bb.stress_components is None
    qb = np.random.default_rng(33).normal(size=(1, 2, 5))
    np.testing.assert_array_equal(bb.stress(qb),
                                  beam.stress(np.einsum("bdn,bnk->bdk", bb.shapes, qb)))
