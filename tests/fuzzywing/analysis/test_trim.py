"""Static aeroelastic trim: rigid closed forms, a direct solve of the coupled system, readings."""

from __future__ import annotations

import numpy as np
import pytest

import fuzzywing as fw
from fuzzywing.analysis.trim import (
    LBF,
    SLUG,
    additional_mass,
    gross_weight,
    load_factor,
    required_lift,
    trim,
)
from fuzzywing.atmosphere import air_data
from fuzzywing.exceptions import UnknownNameError
from fuzzywing.structure import build_model
from fuzzywing.units import G0

FT = 0.3048
PSF = LBF / FT**2


@pytest.fixture(scope="module")
def setup():
    problem = fw.load_problem("example1")
    params = {k: np.atleast_1d(float(v.value)) for k, v in problem.params.items()}
    model = build_model(problem, problem.design.x0[None], params)
    return problem, params, model, air_data(params)


def test_readings_of_table1(setup):
    problem, params, model, _ = setup
    # slug reading: 279.25466 + 139.62733 + 210.75 slug = 20,258 lb of weight
    assert additional_mass(params, "slug")[0] * G0 / LBF == pytest.approx(
        629.63199 * SLUG * G0 / LBF, rel=1e-12)
    assert SLUG == pytest.approx(14.5939029372, rel=1e-10)  # NIST SP 811
    assert additional_mass(params, "weight")[0] * G0 / LBF == pytest.approx(629.63199, rel=1e-9)
    with pytest.raises(UnknownNameError):
        additional_mass(params, "stone")
    # PHYSICS: gross weight 2 x 9,321 + 20,258 = 38,900 lb; n = 3; semispan lift 58,350 lb
    w = gross_weight(model, params, problem.options)[0] / LBF
    assert w == pytest.approx(2 * model.structural_mass[0] * G0 / LBF + 20258.0, rel=1e-4)
    assert w == pytest.approx(38900.0, rel=2e-3)
    assert load_factor(params, {"load_factor_includes_1g": True})[0] == 3.0
    assert load_factor(params, {"load_factor_includes_1g": False})[0] == 2.0
    assert required_lift(model, params, problem.options)[0] / LBF == pytest.approx(58350.0,
                                                                                   rel=2e-3)


def test_rigid_trim_closed_form(setup):
    problem, params, model, air = setup
    lift = required_lift(model, params, problem.options)
    res = trim(model, lift, air.density, air.speed_of_sound, air.mach, rigid=True)
    q = air.dynamic_pressure[0]
    area = model.chord[0] * model.semispan[0]
    # C_L = 4 alpha / M (strip piston theory): alpha = L M / (4 q S)
    assert res.root_aoa[0] == pytest.approx(lift[0] * air.mach[0] / (4 * q * area), rel=1e-12)
    # uniform lift w = L / span: tip w L^4 / (8 EI), root stress (L span / 2) (T/2) / I
    wl = lift[0] / model.semispan[0]
    assert res.tip_deflection[0] == pytest.approx(
        wl * model.semispan[0] ** 4 / (8 * model.bending_stiffness[0]), rel=1e-9)
    sig = lift[0] * model.semispan[0] / 2 * model.section.extreme_fibre[0] / \
        model.section.inertia[0]
    assert res.stress[0] == pytest.approx(sig, rel=1e-3)  # 20 elements: O(h^2) at the root
    # PHYSICS's measurement of the same reading: alpha_0 = 0.0378 rad
    assert res.root_aoa[0] == pytest.approx(0.0378, abs=1e-4)


def test_elastic_trim_equals_direct_solve(setup):
    problem, params, model, air = setup
    lift = required_lift(model, params, problem.options)
    res = trim(model, lift, air.density, air.speed_of_sound, air.mach, order=2,
               method="iterate")
    assert res.converged[0] and res.nit < 20
    direct = trim(model, lift, air.density, air.speed_of_sound, air.mach, order=2,
                  method="direct")
    assert direct.converged[0]
    assert direct.root_aoa[0] == pytest.approx(res.root_aoa[0], rel=1e-9)
    np.testing.assert_allclose(direct.u, res.u, rtol=1e-8, atol=1e-13)
    # the coupled system assembled densely: (K + A_s) u = alpha F_a, lift(u, alpha) = L
    n = model.n_dof
    eye = np.eye(n)[None]
    _, wx = model.point_displacement(eye)  # (1, P, n)
    from fuzzywing.aero.piston import steady_force_coefficients

    c = steady_force_coefficients(model.surface, air.mach, air.density, air.speed_of_sound, 2,
                                  air.gamma)  # f = c * wx
    a_s = -model.point_loads(c[:, :, None] * wx)[0]
    f_a = model.point_loads(-c[:, :, None])[0, :, 0]
    mat = np.zeros((n + 1, n + 1))
    mat[:n, :n] = model.stiffness_matrix()[0] + a_s
    mat[:n, n] = -f_a
    mat[n, :n] = (c[:, :, None] * wx).sum(axis=1)[0]
    mat[n, n] = -c.sum()
    rhs = np.zeros(n + 1)
    rhs[n] = lift[0]
    sol = np.linalg.solve(mat, rhs)
    assert res.root_aoa[0] == pytest.approx(sol[n], rel=1e-9)
    np.testing.assert_allclose(res.u[0], sol[:n], rtol=1e-8, atol=1e-12)
    # nose-up elastic twist (aerodynamic centre ahead of the elastic axis) lowers alpha_0
    rigid = trim(model, lift, air.density, air.speed_of_sound, air.mach, rigid=True)
    assert res.root_aoa[0] < rigid.root_aoa[0]
    assert 0.95 < res.rigid_lift_fraction[0] < 1.0


def test_inertia_relief_lowers_stress(setup):
    problem, params, model, air = setup
    lift = required_lift(model, params, problem.options)
    base = trim(model, lift, air.density, air.speed_of_sound, air.mach)
    relief = trim(model, lift, air.density, air.speed_of_sound, air.mach,
                  inertia_accel=np.array([3 * G0]))
    assert relief.stress[0] < base.stress[0]
    assert relief.tip_deflection[0] < base.tip_deflection[0]


def test_trim_beyond_divergence_is_flagged(setup):
    problem, params, model, air = setup
    # far above the divergence Mach number (about 12 at this altitude) the iteration diverges
    for method in ("iterate", "direct"):
        res = trim(model, np.array([1e5]), air.density, air.speed_of_sound, np.array([25.0]),
                   maxiter=30, method=method)
        assert not res.converged[0] and np.isnan(res.root_aoa[0])
        assert res.status[0] == (3 if method == "iterate" else 1)  # NOT_CONVERGED, DIVERGED
    # just below divergence both still trim
    ok = trim(model, np.array([1e5]), air.density, air.speed_of_sound, np.array([11.0]),
              method="direct")
    assert ok.converged[0]
    with pytest.raises(UnknownNameError):
        trim(model, np.array([1e5]), air.density, air.speed_of_sound, air.mach, method="lu")


def test_table2_steady_state_readings(setup):
    # Table 2 initial: alpha_0 = [0.03891 0.0392] rad, sigma_s = [2.9377e6 2.9596e6] lb/ft^2;
    # docs/example1.md explains the 5 % (alpha) and 2 % (stress) differences
    problem, params, model, air = setup
    lift = required_lift(model, params, problem.options)
    res = trim(model, lift, air.density, air.speed_of_sound, air.mach)
    assert res.root_aoa[0] == pytest.approx(0.03906, rel=0.06)
    assert res.stress[0] / PSF == pytest.approx(2.9487e6, rel=0.03)


def test_iterative_batch_equals_direct_over_the_design_box(setup):
    # regression: in a batch, samples that converge early must stay converged while the
    # others iterate (the large-batch path of the kernel)
    problem, params, _, _ = setup
    rng = np.random.default_rng(3)
    lo, hi = problem.design.lower, problem.design.upper
    x = lo + (hi - lo) * rng.random((25, 2))
    p25 = {k: np.full(25, v[0]) for k, v in params.items()}
    model = build_model(problem, x, p25)
    air = air_data(p25)
    lift = required_lift(model, p25, problem.options)
    it = trim(model, lift, air.density, air.speed_of_sound, air.mach, method="iterate")
    di = trim(model, lift, air.density, air.speed_of_sound, air.mach, method="direct")
    assert it.converged.all() and di.converged.all()
    np.testing.assert_allclose(it.root_aoa, di.root_aoa, rtol=1e-8)
    np.testing.assert_allclose(it.stress, di.stress, rtol=1e-8)
    np.testing.assert_allclose(it.tip_deflection, di.tip_deflection, rtol=1e-8)


def test_auto_trim_of_a_large_batch_solves_failed_iterations_directly(setup):
    # B n_dof^2 above DIRECT_LIMIT: "auto" iterates; samples on which the iteration fails are
    # solved by the dense system, which tells a slow iteration (Mach 11.5, just below the
    # divergence Mach number of about 12) from a state beyond divergence (Mach 25)
    from fuzzywing.analysis import trim as tr

    problem, params, _, _ = setup
    b = 160
    pb = {k: np.full(b, v[0]) for k, v in params.items()}
    model = build_model(problem, np.tile(problem.design.x0, (b, 1)), pb)
    assert b * model.n_dof**2 > tr.DIRECT_LIMIT
    air = air_data(pb)
    mach = air.mach.copy()
    mach[:3] = (11.5, 25.0, 11.5)
    lift = np.full(b, 1e5)
    kw = dict(maxiter=25)
    auto = trim(model, lift, air.density, air.speed_of_sound, mach, **kw)
    it = trim(model, lift, air.density, air.speed_of_sound, mach, method="iterate", **kw)
    di = trim(model, lift, air.density, air.speed_of_sound, mach, method="direct")
    assert auto.method == it.method == "iterate"
    assert list(it.status[:3]) == [tr.NOT_CONVERGED] * 3 and it.converged[3:].all()
    assert list(auto.status[:3]) == [tr.TRIMMED, tr.DIVERGED, tr.TRIMMED]
    np.testing.assert_array_equal(auto.status, di.status)
    ok = auto.converged
    np.testing.assert_allclose(auto.root_aoa[ok], di.root_aoa[ok], rtol=1e-8)
    np.testing.assert_allclose(auto.tip_deflection[ok], di.tip_deflection[ok], rtol=1e-8)
    # converged iterations are kept as they are
    np.testing.assert_array_equal(auto.u[3:], it.u[3:])
    assert np.isnan(auto.root_aoa[1]) and "divergence" in auto.messages[1]
    assert auto.summary() == ("159 of 160 samples trimmed; 1 of 160 samples "
                              + tr.STATUS_MESSAGES[tr.DIVERGED])


def test_model_solver_is_required_for_the_model_method(setup):
    problem, params, model, air = setup
    with pytest.raises(UnknownNameError):
        trim(model, np.array([1e5]), air.density, air.speed_of_sound, air.mach, method="model")


def test_trim_analysis_warns_about_samples_it_cannot_trim():
    from fuzzywing.analysis.trim import TrimWarning

    problem = fw.load_problem("example1")
    with pytest.warns(TrimWarning, match="1 of 2 samples beyond static divergence"):
        r = fw.analyze(problem, params={"flight.mach": np.array([2.0, 25.0])},
                       analyses=("trim",))
    assert r["trim_converged"].tolist() == [True, False]
    assert np.isfinite(r["root_aoa"][0]) and np.isnan(r["root_aoa"][1])


def test_one_sample_lu_solve_and_sign_equal_numpy():
    # one sample: one LU for the solution and the sign of det; more: numpy's stacked routines
    from fuzzywing.structure.base import solve_with_det_sign as _solve_with_sign

    rng = np.random.default_rng(12)
    for shift in (8.0, -8.0, 0.0):  # positive, negative and either sign of det
        k = rng.normal(size=(3, 30, 30)) + shift * np.eye(30)
        f = rng.normal(size=(3, 30, 2))
        sign, _ = np.linalg.slogdet(k)
        for i in range(3):
            u, s = _solve_with_sign(k[i:i + 1], f[i:i + 1])
            assert u.shape == (1, 30, 2) and s.shape == (1,) and s[0] == sign[i]
            np.testing.assert_allclose(k[i] @ u[0], f[i], atol=1e-10)
        u, s = _solve_with_sign(k, f)
        np.testing.assert_array_equal(s, sign)
        np.testing.assert_allclose(np.matmul(k, u), f, atol=1e-10)
    with pytest.raises(np.linalg.LinAlgError):
        _solve_with_sign(np.zeros((1, 3, 3)), np.ones((1, 3, 1)))


def test_direct_trim_of_one_sample_equals_the_batched_solve(setup):
    # a batch of one goes through the one-sample LU, a batch of two through numpy's routines
    problem, params, _, _ = setup
    x = np.array([problem.design.x0, problem.design.x0 * [0.9, 1.1]])
    p2 = {k: np.full(2, v[0]) for k, v in params.items()}
    model = build_model(problem, x, p2)
    air = air_data(p2)
    mach = np.array([2.0, 25.0])  # below and beyond divergence
    both = trim(model, np.full(2, 1e5), air.density, air.speed_of_sound, mach, method="direct")
    assert list(both.status) == [0, 1]
    for i in range(2):
        pi = {k: v[i:i + 1] for k, v in p2.items()}
        one = trim(build_model(problem, x[i:i + 1], pi), np.array([1e5]), air.density[i:i + 1],
                   air.speed_of_sound[i:i + 1], mach[i:i + 1], method="direct")
        assert one.status[0] == both.status[i]
        np.testing.assert_allclose(one.u[0], both.u[i], rtol=1e-10, atol=1e-14)
        np.testing.assert_allclose(one.stress[0], both.stress[i], rtol=1e-10)
