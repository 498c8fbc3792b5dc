"""Landing impact: energy balance, lift-off, modal limits, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.analysis.landing import landing_response, tire_deflection_energy
from fuzzywing.exceptions import DomainError
from fuzzywing.units import ureg

# Table 1 (alpha, beta) = (1.25e6 lbf/ft^1.22, 1.22), Table 3 (560,360 lbf/in^1.21, 1.21), in SI
TIRE_EX1 = (ureg.Quantity(1.25e6, "lbf/ft**1.22").to_base_units().magnitude, 1.22)
TIRE_EX2 = (ureg.Quantity(560360, "lbf/in**1.21").to_base_units().magnitude, 1.21)
SINK_EX1 = 3.0  # 118.1103 in/s (Table 1)
SINK_EX2 = ureg.Quantity(45, "in/s").to_base_units().magnitude  # Table 3


@pytest.mark.parametrize("tire,sink,mass", [(TIRE_EX1, SINK_EX1, 8822.0),
                                            (TIRE_EX2, SINK_EX2, 4.0e4)])
def test_rigid_mass_energy_balance(tire, sink, mass):
    # Closed form (issue 4): delta_max = ((beta+1) m V^2 / (2 alpha))^(1/(beta+1)), lift = weight
    alpha, beta = tire
    res = landing_response(mass=mass, sink_velocity=sink, tire_alpha=alpha, tire_beta=beta,
                           duration=0.3, lift_factor=1.0)
    exact = tire_deflection_energy(mass, sink, alpha, beta)
    assert res.success
    assert res.max_tire_deflection[0] == pytest.approx(exact, rel=5e-3)
    # the event-located peak is far better than the 0.5 % the issue asks for
    assert res.max_tire_deflection[0] == pytest.approx(exact, rel=1e-6)
    assert res.max_tire_force[0] == pytest.approx(alpha * exact**beta, rel=1e-5)


def test_unsprung_mass_adds_to_the_rigid_mass():
    alpha, beta = TIRE_EX1
    res = landing_response(mass=8000.0, unsprung_mass=822.0, sink_velocity=SINK_EX1,
                           tire_alpha=alpha, tire_beta=beta, duration=0.3)
    assert res.max_tire_deflection[0] == pytest.approx(
        tire_deflection_energy(8822.0, SINK_EX1, alpha, beta), rel=1e-6)


def test_elastic_rebound_and_lift_off():
    # lift = weight and a lossless tire: the mass leaves the tire at the sink velocity upward,
    # so the heave increment relative to the steady descent grows at 2 V after lift-off
    alpha, beta = TIRE_EX1
    res = landing_response(mass=2000.0, sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta,
                           duration=0.3, n_out=3001)
    off = res.tire_force[0] == 0.0
    assert off[-1] and not off[10]
    t, z = res.t[0], res.heave[0]
    rate = np.gradient(z, t)[-100:]
    np.testing.assert_allclose(rate, 2 * SINK_EX1, rtol=1e-5)


def test_lift_factor_above_one_softens_the_impact():
    alpha, beta = TIRE_EX1
    kw = dict(mass=8822.0, sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta, duration=0.3)
    base = landing_response(lift_factor=1.0, **kw).max_tire_deflection[0]
    more = landing_response(lift_factor=1.5, **kw).max_tire_deflection[0]
    assert more < base


def test_stiff_mode_approaches_the_rigid_airplane():
    # a wing mode far above the impact frequency barely deflects: the gear point moves with
    # the heave and the energy balance of the whole mass holds again
    alpha, beta = TIRE_EX1
    kw = dict(mass=8822.0, sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta, duration=0.3)
    exact = tire_deflection_energy(8822.0, SINK_EX1, alpha, beta)
    res = landing_response(omega=[1000.0], coupling=[40.0], gear_shape=[0.01],
                           stress=np.array([[1e7]]), **kw)
    assert res.max_tire_deflection[0] == pytest.approx(exact, rel=2e-3)
    soft = landing_response(omega=[20.0], coupling=[40.0], gear_shape=[0.01],
                            stress=np.array([[1e7]]), **kw)
    # a flexible wing lets the gear point give way: more travel, less tire compression
    assert soft.max_tire_deflection[0] < exact
    assert soft.max_stress[0] > res.max_stress[0]


def test_batch_matches_single_samples():
    alpha, beta = TIRE_EX1
    masses = np.array([5000.0, 8822.0])
    kw = dict(sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta, duration=0.3,
              omega=np.array([[30.0], [35.0]]), coupling=np.array([[40.0], [45.0]]),
              gear_shape=np.array([[0.01], [0.012]]), stress=np.array([[1e7], [2e7]]))
    both = landing_response(mass=masses, **kw)
    for i in range(2):
        one = landing_response(mass=masses[i], **{**kw, "omega": kw["omega"][i],
                                                  "coupling": kw["coupling"][i],
                                                  "gear_shape": kw["gear_shape"][i],
                                                  "stress": kw["stress"][i:i + 1]})
        assert both.max_stress[i] == pytest.approx(one.max_stress[0], rel=1e-12)


@pytest.mark.parametrize("bad,quantity", [
    ({"mass": -1.0}, "mass"),
    ({"duration": 0.0}, "duration"),
    ({"duration": -0.3}, "duration"),
    ({"tire_alpha": 0.0}, "tire_alpha"),
    ({"sink_velocity": np.nan}, "sink_velocity"),
    ({"omega": [0.0], "coupling": [1.0], "gear_shape": [0.01]}, "omega"),
    ({"strut_inclination": 2.0}, "strut_inclination"),
])
def test_bad_input_names_the_quantity(bad, quantity):
    alpha, beta = TIRE_EX1
    kw = dict(mass=8822.0, sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta,
              duration=0.3)
    kw.update(bad)
    with pytest.raises(DomainError) as err:
        landing_response(**kw)
    assert err.value.quantity == quantity
    assert quantity in str(err.value)


# -- wired to the structural model (Example 1 beam) -----------------------------------------------


@pytest.fixture(scope="module")
def example1():
    from fuzzywing import load_problem

    return load_problem("example1")


def test_modal_coupling_is_complete(example1):
    # sum over all modes of L_i^2 = F^T M^-1 F with F = M r (Phi Phi^T = M^-1): the wing's
    # mass in rigid translation, less the share of the clamped root node (one element: < 5 %)
    from fuzzywing.analysis._dynamics import modal_basis
    from fuzzywing.kernel import _params
    from fuzzywing.structure import build_model

    params, _ = _params(example1, None, 1)
    model = build_model(example1, example1.design.x0[None, :], params)
    basis = modal_basis(model, model.n_dof)
    total = np.sum(basis.coupling**2, axis=1)
    f = model.inertia_loads(np.ones(1))  # -M r
    exact = np.einsum("bd,bd->b", f, np.linalg.solve(model.mass_matrix(), f[:, :, None])[:, :, 0])
    np.testing.assert_allclose(total, exact, rtol=1e-9)
    wing = model.structural_mass + model.attached_mass
    assert np.all((total < wing) & (total > 0.95 * wing))


def test_analyze_reports_landing_stress_and_constraint(example1):
    from fuzzywing.kernel import analyze

    res = analyze(example1, analyses=["landing"])
    sigma = res["stress_landing"]
    assert sigma.shape == (1,) and sigma[0] > 0
    limit = example1.value("limits.stress_landing")
    assert res.constraints["stress_landing"][0] == pytest.approx(sigma[0] / limit - 1.0)


def test_stiff_wing_lands_like_the_rigid_half_airplane(example1):
    # E x 1e6: the wing no longer gives way, so the half airplane obeys the energy balance
    from fuzzywing.analysis._dynamics import half_airplane_mass
    from fuzzywing.analysis.landing import landing_of_model
    from fuzzywing.kernel import _params
    from fuzzywing.structure import build_model

    e = example1.value("material.youngs_modulus") * 1e6
    params, _ = _params(example1, {"material.youngs_modulus": e, "landing.lift_factor": 1.0}, 1)
    model = build_model(example1, example1.design.x0[None, :], params)
    case = landing_of_model(model, params, example1.options)
    mass = float(half_airplane_mass(model, params, example1.options)[0])
    exact = tire_deflection_energy(mass, example1.value("landing.sink_velocity"),
                                   example1.value("landing.tire_alpha"),
                                   example1.value("landing.tire_beta"))
    assert case.result.max_tire_deflection[0] == pytest.approx(exact, rel=5e-3)


def test_example2_load_cases_run_on_the_finite_element_wing():
    # the load cases are written against the interface only: the FE wing of Example 2 gets them
    from fuzzywing import load_problem
    from fuzzywing.kernel import analyze

    prob = load_problem("example2")
    res = analyze(prob, analyses=["landing", "taxiing", "gust"])
    for name in ("stress_landing", "stress_taxi", "stress_gust", "stress_gust_discrete",
                 "stress_gust_psd"):
        assert np.isfinite(res[name][0]) and res[name][0] > 0, name
    for name in ("stress_landing", "stress_taxi", "stress_gust"):
        assert name in res.constraints



# -- the batched path (fixed-step RK4 over the whole batch) against the solve_ivp reference -------


def _errors(res, tight):
    """Relative deviations from the tight solution of the peaks and of the histories."""
    out = {name: np.max(np.abs(getattr(res, name) / getattr(tight, name) - 1.0))
           for name in ("max_tire_deflection", "max_tire_force")}
    if np.any(tight.stress):  # a rigid airplane has no wing stress
        out["max_stress"] = np.max(np.abs(res.max_stress / tight.max_stress - 1.0))
        out["stress"] = np.max(np.abs(res.stress - tight.stress)) / np.max(tight.stress)
    out["heave"] = np.max(np.abs(res.heave - tight.heave)) / np.max(np.abs(tight.heave))
    return out


def _check_against_tight(run):
    # the reference's own error: the default (rtol 1e-6) against rtol 1e-10; the batched path
    # must be at least as close to the tight solution as the reference, or within 1e-5
    # relative of it
    ref, tight, bat = run(batched=False), run(batched=False, rtol=1e-10), run(batched=True)
    assert ref.success and tight.success and bat.success
    err_ref, err_bat = _errors(ref, tight), _errors(bat, tight)
    for name, err in err_bat.items():
        assert err <= max(err_ref[name], 1e-5), (name, err, err_ref[name])
    return ref, tight, bat


#: The data varied in the landing samples (with the designs).
LANDING_KEYS = ("material.youngs_modulus", "geometry.semispan", "landing.gear_station",
                "landing.sink_velocity", "landing.tire_alpha", "landing.tire_beta",
                "landing.unsprung_weight", "landing.lift_factor")


def test_batched_path_matches_the_reference_on_varied_example1_samples(example1,
                                                                       varied_example1):
    from fuzzywing.analysis.landing import landing_of_model

    _, model, params = varied_example1(16, 11, LANDING_KEYS)
    _, _, bat = _check_against_tight(
        lambda **kw: landing_of_model(model, params, example1.options, **kw).result)
    # sixteen samples take the batched path by default
    auto = landing_of_model(model, params, example1.options).result
    np.testing.assert_array_equal(auto.max_stress, bat.max_stress)
    # the registered analysis' bounded search gives the maximum of the history
    lean = landing_of_model(model, params, example1.options, keep_stress=False).result
    assert lean.stress.shape == (16, 0)
    np.testing.assert_allclose(lean.max_stress, bat.max_stress, rtol=1e-12)


def test_batched_path_matches_the_reference_on_example2():
    from fuzzywing import load_problem
    from fuzzywing.analysis.landing import landing_of_model
    from fuzzywing.kernel import _params
    from fuzzywing.structure import build_model

    prob = load_problem("example2")
    params, _ = _params(prob, None, 1)
    model = build_model(prob, prob.design.x0[None, :], params)
    _check_against_tight(lambda **kw: landing_of_model(model, params, prob.options, **kw).result)


def test_batched_path_on_rigid_masses_bounces_and_meets_the_energy_balance():
    # eight rigid masses, lift = weight: the closed form of the peak; lift below weight: the
    # mass bounces off and lands again (lift-off and re-contact inside steps)
    alpha, beta = TIRE_EX1
    mass = np.linspace(2000.0, 9000.0, 8)
    kw = dict(mass=mass, sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta,
              duration=0.3, n_out=301)
    bat = landing_response(lift_factor=1.0, batched=True, **kw)
    exact = [tire_deflection_energy(m, SINK_EX1, alpha, beta) for m in mass]
    np.testing.assert_allclose(bat.max_tire_deflection, exact, rtol=1e-6)
    lf = np.linspace(0.0, 0.7, 8)
    _, tight, bat = _check_against_tight(
        lambda **k: landing_response(lift_factor=lf, stress=None, **{**kw, **k}))
    contacts = np.diff((tight.tire_force > 0).astype(int), axis=1)
    assert np.all((contacts > 0).sum(axis=1) >= 1)  # a second touchdown on every sample


@pytest.mark.parametrize("n_modes", [1, 3])
def test_precomputed_rk4_step_equals_the_stagewise_step(n_modes):
    # the batched path's step operator (stage states as linear maps of the step's start and of
    # the earlier stage forces) against the stage-by-stage RK4 of the same equations, for
    # samples on the tire, in the air, and on the tire with a stage leaving it
    from fuzzywing.analysis._dynamics import rigid_modal_mass
    from fuzzywing.analysis.landing import _Batch, _StepOperator

    rng = np.random.default_rng(21)
    b, n1 = 6, n_modes + 1
    cp = rng.uniform(0.5, 2.0, (b, n_modes))
    mg = rigid_modal_mass(rng.uniform(3000.0, 5000.0, b), cp)
    minv = np.linalg.inv(mg)
    om = rng.uniform(10.0, 60.0, (b, n_modes))
    amat = np.zeros((b, 2 * n1, 2 * n1))
    amat[:, :n1, n1:] = np.eye(n1)
    amat[:, n1:, 1:n1] = -minv[:, :, 1:] * om[:, None, :] ** 2
    amat[:, n1:, n1 + 1:] = -minv[:, :, 1:] * (0.04 * om)[:, None, :]  # 2 % damping
    bvec = np.concatenate([np.ones((b, 1)), rng.normal(size=(b, n_modes)) * 0.01], axis=1)
    cos_t = np.cos(rng.uniform(0.0, 0.2, b))
    gvec = np.zeros((b, 2 * n1))
    gvec[:, n1:] = np.einsum("bij,bj->bi", minv, bvec) * cos_t[:, None]
    alpha, beta = TIRE_EX1
    eq = _Batch(amat, gvec, bvec, np.full(b, alpha), np.full(b, beta), np.full(b, SINK_EX1),
                np.full(b, -2.0), cos_t)
    h = np.full(b, 2e-4) * rng.uniform(0.5, 1.5, b)
    contact = np.array([True, True, False, False, True, True])
    k = 40  # the step's index: it begins at t = k h
    t = k * h
    y = np.zeros((b, 2 * n1))
    y[:, 0] = rng.uniform(0.0, 0.8, b) * (SINK_EX1 * t)  # heave short of the free descent
    y[:, n1] = -rng.uniform(0.5, 1.5, b) * SINK_EX1      # heave rate about the sink rate
    y[:, 1:n1] = rng.normal(size=(b, n_modes)) * 1e-3
    y[5, 0] = SINK_EX1 * t[5] + 1e-6                      # on the tire, lifting off in-step
    y[5, n1] = 2.0 * SINK_EX1
    ref = eq.rk4(t, y, h, contact)
    op = _StepOperator(eq, h, contact)
    z = op.project(np.ascontiguousarray(y.T))
    ns = 2 * n1
    off = op.offsets(k, 1)[0] - z[ns:]
    new = op.step(z, off, eq.beta, np.empty((4, b))).T
    scale = np.abs(y).max(axis=1, keepdims=True)
    assert np.abs(new - ref).max() <= 1e-12 * scale.max()
    assert np.all(np.abs(new - ref) <= 1e-12 * scale)
    # the offsets' last row and the projection's last row give the compression rate
    np.testing.assert_allclose(off[4], eq.compression_rate(t, y), rtol=1e-12,
                               atol=1e-12 * SINK_EX1)
    # switching contact states through the operator: the air step is the linear one
    op.set_contact(np.array([0, 2]), ~contact)
    flipped = contact.copy()
    flipped[[0, 2]] = ~contact[[0, 2]]
    ref2 = eq.rk4(t, y, h, flipped)
    new2 = op.step(z, off, eq.beta, np.empty((4, b))).T
    assert np.all(np.abs(new2 - ref2) <= 1e-12 * scale)
    assert not np.allclose(ref2[0], ref[0], rtol=1e-6)  # the force did act on sample 0
