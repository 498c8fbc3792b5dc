"""Landing impact: energy balance, lift-off, modal limits, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from reference_landing import reference_landing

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



# -- the production integrator (fixed-step RK4) against the solve_ivp reference ---------------------


def _against_reference(kw, sample_kw, rtol=1e-10):
    """Production landing of a batch against the reference, one sample at a time.

    ``kw`` are landing_response's arguments with batch arrays; ``sample_kw(i)`` gives sample
    ``i``'s arguments of :func:`reference_landing`. Returns the largest relative deviations of
    the peak compression and of the heave history.
    """
    res = landing_response(**kw)
    assert res.success
    worst = {"peak": 0.0, "heave": 0.0, "modal": 0.0}
    for i in range(res.max_tire_deflection.size):
        ref = reference_landing(n_out=res.t.shape[1], rtol=rtol, **sample_kw(i))
        np.testing.assert_allclose(res.t[i], ref["t"], rtol=1e-12)
        worst["peak"] = max(worst["peak"], abs(res.max_tire_deflection[i]
                                               / ref["max_compression"] - 1.0))
        worst["heave"] = max(worst["heave"], np.max(np.abs(res.heave[i] - ref["heave"]))
                             / np.max(np.abs(ref["heave"])))
        if ref["modal"].size:
            worst["modal"] = max(worst["modal"], np.max(np.abs(res.modal[i] - ref["modal"]))
                                 / np.max(np.abs(ref["modal"])))
    return res, worst


#: The data varied in the landing samples (with the designs).
LANDING_KEYS = ("material.youngs_modulus", "geometry.semispan", "landing.gear_station",
                "landing.sink_velocity", "landing.tire_alpha", "landing.tire_beta",
                "landing.unsprung_weight", "landing.lift_factor")


def _model_inputs(model, params, options, n_modes):
    """landing_response's arguments for a structural model, as landing_of_model forms them."""
    from fuzzywing.analysis._dynamics import half_airplane_mass, modal_basis

    basis = modal_basis(model, n_modes)
    unsprung = np.asarray(params["landing.unsprung_weight"], float) / 9.80665
    b = model.batch
    kw = dict(mass=half_airplane_mass(model, params, options) - unsprung,
              unsprung_mass=np.broadcast_to(unsprung, (b,)),
              sink_velocity=np.broadcast_to(params["landing.sink_velocity"], (b,)),
              tire_alpha=np.broadcast_to(params["landing.tire_alpha"], (b,)),
              tire_beta=np.broadcast_to(params["landing.tire_beta"], (b,)),
              duration=np.broadcast_to(params["landing.duration"], (b,)),
              lift_factor=np.broadcast_to(params["landing.lift_factor"], (b,)),
              strut_inclination=np.broadcast_to(params["landing.strut_inclination"], (b,)),
              damping=float(options["structural_damping"]), omega=basis.omega,
              coupling=basis.coupling, gear_shape=basis.at_station(params["landing.gear_station"]))

    def sample(i):
        return {k: (v if np.ndim(v) == 0 else np.asarray(v)[i]) for k, v in kw.items()}

    return kw, sample


def test_production_matches_the_reference_on_varied_example1_samples(example1,
                                                                      varied_example1):
    # 16 varied Example 1 landings, the paper's single bending mode and three modes: the RK4
    # path (h omega <= 0.03) against solve_ivp at rtol 1e-10, a separately written integrator
    _, model, params = varied_example1(16, 11, LANDING_KEYS)
    for n_modes in (1, 3):
        kw, sample = _model_inputs(model, params, example1.options, n_modes)
        _, worst = _against_reference(kw, sample)
        # RK4's error is O((h omega)^4) ~ 1e-8 relative (module docstring); the bound leaves a
        # factor 10 above what the two agree to on these samples
        assert worst["peak"] < 1e-7 and worst["heave"] < 1e-7 and worst["modal"] < 1e-6, worst


def test_production_matches_the_reference_on_example2():
    from fuzzywing import load_problem
    from fuzzywing.kernel import _params
    from fuzzywing.structure import build_model

    prob = load_problem("example2")
    params, _ = _params(prob, None, 1)
    model = build_model(prob, prob.design.x0[None, :], params)
    kw, sample = _model_inputs(model, params, prob.options, int(prob.options["landing_modes"]))
    _, worst = _against_reference(kw, sample)
    assert worst["peak"] < 1e-7 and worst["heave"] < 1e-7 and worst["modal"] < 1e-6, worst


def test_rigid_masses_bounce_and_meet_the_energy_balance():
    # eight rigid masses, lift = weight: the closed form of the peak; lift below weight: the
    # mass bounces off and lands again (lift-off and re-contact inside steps)
    alpha, beta = TIRE_EX1
    mass = np.linspace(2000.0, 9000.0, 8)
    kw = dict(mass=mass, sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta,
              duration=0.3, n_out=301)
    res = landing_response(lift_factor=1.0, **kw)
    exact = [tire_deflection_energy(m, SINK_EX1, alpha, beta) for m in mass]
    np.testing.assert_allclose(res.max_tire_deflection, exact, rtol=1e-7)
    lf = np.linspace(0.0, 0.7, 8)
    res, worst = _against_reference(
        {**kw, "lift_factor": lf},
        lambda i: dict(mass=mass[i], sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta,
                       duration=0.3, lift_factor=lf[i]))
    # each bounce's lift-off and re-contact is located on the step's cubic interpolant, an
    # O(h^4) error in the crossing time (h = 1 ms here) that the heave then carries: 1e-7
    assert worst["peak"] < 1e-7 and worst["heave"] < 1e-6, worst
    contacts = np.diff((res.tire_force > 0).astype(int), axis=1)
    assert np.all((contacts > 0).sum(axis=1) >= 1)  # a second touchdown on every sample


@pytest.mark.parametrize("others", [1, 7, 999])
def test_a_landing_does_not_depend_on_its_batch(example1, others):
    # the same Example 1 design alone and among 1, 7 or 999 others of varied data (their own
    # step counts differ): equal to 1e-12
    from fuzzywing.kernel import analyze

    rng = np.random.default_rng(others)
    x0 = example1.design.x0
    x = x0 * (1.0 + 0.3 * rng.uniform(-1.0, 1.0, (others + 1, x0.size)))
    params = {k: example1.value(k) * (1.0 + 0.2 * rng.uniform(-1.0, 1.0, others + 1))
              for k in ("landing.sink_velocity", "landing.tire_alpha", "landing.lift_factor",
                        "material.youngs_modulus")}
    # a companion with a stiff wing and tire: more RK4 steps per output than the design's
    params["material.youngs_modulus"][0] *= 6.0
    params["landing.tire_alpha"][0] *= 6.0
    x[3 % (others + 1)] = x0
    for v in params.values():
        v[3 % (others + 1)] = v.mean()
    one = analyze(example1, x=x[3 % (others + 1)],
                  params={k: v[3 % (others + 1)] for k, v in params.items()},
                  analyses=["landing"])
    many = analyze(example1, x=x, params=params, analyses=["landing"])
    for name in ("stress_landing", "landing_tire_force", "landing_tire_deflection"):
        np.testing.assert_allclose(many[name][3 % (others + 1)], one[name][0], rtol=1e-12,
                                   err_msg=name)


@pytest.mark.parametrize("n_modes", [1, 3])
def test_precomputed_rk4_step_equals_the_stagewise_step(n_modes):
    # the batched path's step operator (stage states as linear maps of the step's start and of
    # the earlier stage forces) against the stage-by-stage RK4 of the same equations, for
    # samples on the tire, in the air, and on the tire with a stage leaving it
    from fuzzywing.analysis._dynamics import rigid_modal_mass
    from fuzzywing.analysis.landing.stepping import LandingEquations, StepOperator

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
    eq = LandingEquations(amat, gvec, bvec, np.full(b, alpha), np.full(b, beta), np.full(b, SINK_EX1),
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
    op = StepOperator(eq, h, contact)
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


@pytest.mark.parametrize("contact", [True, False])
def test_float_step_of_one_sample_equals_the_array_step(contact):
    # a batch of one steps on Python floats (FloatStep): the operator's arithmetic in its own
    # order, so equal to the array step to rounding, on the tire and in the air
    from fuzzywing.analysis._dynamics import rigid_modal_mass
    from fuzzywing.analysis.landing.stepping import FloatStep, LandingEquations, StepOperator

    rng = np.random.default_rng(5)
    n1 = 3
    cp = rng.uniform(0.5, 2.0, (1, n1 - 1))
    mg = rigid_modal_mass(np.array([4000.0]), cp)
    minv = np.linalg.inv(mg)
    amat = np.zeros((1, 2 * n1, 2 * n1))
    amat[:, :n1, n1:] = np.eye(n1)
    amat[:, n1:, 1:n1] = -minv[:, :, 1:] * np.array([30.0, 80.0]) ** 2
    bvec = np.array([[1.0, 0.01, -0.02]])
    gvec = np.zeros((1, 2 * n1))
    gvec[:, n1:] = np.einsum("bij,bj->bi", minv, bvec)
    alpha, beta = TIRE_EX1
    eq = LandingEquations(amat, gvec, bvec, np.array([alpha]), np.array([beta]),
                          np.array([SINK_EX1]), np.array([0.0]), np.array([1.0]))
    op = StepOperator(eq, np.array([3e-4]), np.array([contact]))
    fast = FloatStep(op)
    y = rng.normal(size=(2 * n1, 1)) * 1e-3
    z = op.project(y)
    off = op.offsets(7, 1)[0] - z[2 * n1:]
    np.testing.assert_allclose(fast.project(y[:, 0].tolist()), z[:, 0], rtol=1e-14, atol=0)
    new = op.step(z, off, eq.beta, np.empty((4, 1)))[:, 0]
    np.testing.assert_allclose(fast.step(z[:, 0].tolist(), off[:, 0].tolist()), new,
                               rtol=1e-14, atol=1e-14 * np.abs(new).max())
    # refresh follows the contact state: with the stages compressed, the tire's force makes
    # the other state's step differ
    assert np.all(off[:4, 0] > 0.0)
    op.set_contact(np.array([0]), np.array([not contact]))
    fast.refresh()
    other = np.array(fast.step(z[:, 0].tolist(), off[:, 0].tolist()))
    assert np.abs(other - new).max() > 1e-9 * np.abs(new).max()
