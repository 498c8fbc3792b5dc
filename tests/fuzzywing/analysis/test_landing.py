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
