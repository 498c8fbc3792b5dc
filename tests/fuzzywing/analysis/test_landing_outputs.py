"""Landing outputs beside the peak: ground roll, stress without its history, the step count and
its guard, and the derived quantities of the structural case."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzywing.analysis.landing import landing_of_model, landing_response, tire_deflection_energy
from fuzzywing.analysis.landing.integrator import H_OMEGA, MAX_STEPS
from fuzzywing.analysis.landing.stepping import KINK_SUBSTEPS
from fuzzywing.exceptions import DomainError
from fuzzywing.units import G0, ureg

# Table 1: (alpha, beta) = (1.25e6 lbf/ft^1.22, 1.22) in SI, sink velocity 3 m/s
ALPHA, BETA = ureg.Quantity(1.25e6, "lbf/ft**1.22").to_base_units().magnitude, 1.22
SINK = 3.0
KW = dict(sink_velocity=SINK, tire_alpha=ALPHA, tire_beta=BETA)


def test_ground_roll_is_the_horizontal_velocity_times_the_time():
    res = landing_response(mass=5000.0, duration=0.2, horizontal_velocity=70.0, n_out=21, **KW)
    np.testing.assert_allclose(res.t[0], np.linspace(0.0, 0.2, 21), rtol=1e-14)
    np.testing.assert_allclose(res.ground_distance[0], 70.0 * res.t[0], rtol=1e-14)
    assert res.success and res.message == "ok"


def _steps(mass, duration, n_out):
    """RK4 steps per output interval of a rigid mass, by the integrator's documented rule.

    The highest frequency on the tire linearized at twice the rigid compression delta_r:
    k = alpha beta (2 delta_r)^(beta - 1), omega = sqrt(k / m); the smallest m with
    h omega <= H_OMEGA for h = duration / ((n_out - 1) m).
    """
    d_r = tire_deflection_energy(mass, SINK, ALPHA, BETA)
    omega = math.sqrt(ALPHA * BETA * (2.0 * d_r) ** (BETA - 1.0) / mass)
    return max(math.ceil(duration * omega / ((n_out - 1) * H_OMEGA)), 1)


def test_evaluations_of_a_landing_without_lift_off():
    # 10 ms after touchdown the tire is still compressing (no lift-off, no switch): the first
    # step is KINK_SUBSTEPS RK4 steps of four evaluations, every other one four evaluations
    for masses in ([5000.0], [5000.0, 7000.0]):
        masses = np.array(masses)
        res = landing_response(mass=masses, duration=0.01, n_out=11, **KW)
        assert np.all(np.diff(res.tire_deflection, axis=1) > 0.0)
        expected = sum(4 * KINK_SUBSTEPS + 4 * (10 * _steps(m, 0.01, 11) - 1) for m in masses)
        assert res.nfev == expected


def test_a_stiff_wing_mode_sets_the_step():
    # heave + one wing mode of 400 rad/s: the system linearized on the tire,
    # M = [[m, L], [L, 1]], K = diag(0, omega^2) + k b b^T with b = (1, phi_g), has its highest
    # frequency near the mode's, well above the rigid mass's on the tire, and sets the step
    m, cp, phi, om = 5000.0, 30.0, 0.01, 400.0
    d_r = tire_deflection_energy(m, SINK, ALPHA, BETA)
    k_t = ALPHA * BETA * (2.0 * d_r) ** (BETA - 1.0)
    mass = np.array([[m, cp], [cp, 1.0]])
    bvec = np.array([1.0, phi])
    stiff = np.diag([0.0, om**2]) + k_t * np.outer(bvec, bvec)
    w_max = float(np.sqrt(np.max(np.linalg.eigvals(np.linalg.solve(mass, stiff)).real)))
    assert w_max > 1.5 * math.sqrt(k_t / m)
    m_sub = math.ceil(0.01 * w_max / (10 * H_OMEGA))
    res = landing_response(mass=m, duration=0.01, n_out=11, omega=[om], coupling=[cp],
                           gear_shape=[phi], **KW)
    assert res.nfev == 4 * KINK_SUBSTEPS + 4 * (10 * m_sub - 1)


def test_the_step_guard_admits_exactly_the_limit(monkeypatch):
    from fuzzywing.analysis.landing import integrator

    steps = 10 * _steps(5000.0, 0.01, 11)
    monkeypatch.setattr(integrator, "MAX_STEPS", steps)
    res = landing_response(mass=5000.0, duration=0.01, n_out=11, **KW)
    assert res.nfev == 4 * KINK_SUBSTEPS + 4 * (steps - 1)
    monkeypatch.setattr(integrator, "MAX_STEPS", steps - 1)
    with pytest.raises(DomainError) as err:
        landing_response(mass=5000.0, duration=0.01, n_out=11, **KW)
    assert err.value.quantity == "landing" and f"{steps:,} RK4" in str(err.value)


def test_evaluations_add_up_over_the_samples_of_a_batch():
    # alone or together, with a lift-off and a bounce, each sample costs the same evaluations
    masses, lifts = np.array([3000.0, 8000.0]), np.array([0.2, 1.0])
    both = landing_response(mass=masses, lift_factor=lifts, duration=0.3, n_out=31, **KW)
    alone = [landing_response(mass=m, lift_factor=f, duration=0.3, n_out=31, **KW).nfev
             for m, f in zip(masses, lifts, strict=True)]
    assert both.nfev == sum(alone)
    # a switch step costs two fine halves: more than the steps alone
    plain = [4 * KINK_SUBSTEPS + 4 * (30 * _steps(m, 0.3, 31) - 1) for m in masses]
    assert all(a > p for a, p in zip(alone, plain, strict=True))


def test_a_landing_needing_too_many_steps_is_refused():
    # omega ~ 1e3 rad/s over 1e5 s: ~3e9 steps, beyond MAX_STEPS
    with pytest.raises(DomainError) as err:
        landing_response(mass=5000.0, duration=1e5, **KW)
    assert err.value.quantity == "landing"
    assert "RK4 steps" in str(err.value) and f"{MAX_STEPS:,}" in str(err.value)
    with pytest.raises(DomainError) as err:
        landing_response(mass=5000.0, duration=0.3, n_out=1, **KW)
    assert err.value.quantity == "n_out"


def test_stress_without_its_history_has_the_same_maximum():
    # one wing mode, stress c q: the maximum over the outputs with and without the history,
    # for coefficients and for a callable recovery (found by the bounded search there)
    modal = dict(omega=[25.0], coupling=[40.0], gear_shape=[0.02], damping=0.02)
    kw = dict(mass=6000.0, duration=0.3, n_out=301, **KW, **modal)
    full = landing_response(stress=np.array([[3e7]]), **kw)
    assert full.stress.shape == (1, 301) and full.max_stress[0] > 0.0
    np.testing.assert_allclose(full.stress[0], 3e7 * np.abs(full.modal[0, 0]), rtol=1e-12)
    assert full.max_stress[0] == full.stress[0].max()
    short = landing_response(stress=np.array([[3e7]]), keep_stress=False, **kw)
    assert short.stress.shape == (1, 0)
    assert short.max_stress[0] == pytest.approx(full.max_stress[0], rel=1e-12)
    call = landing_response(stress=lambda q: 3e7 * np.abs(q[:, 0, :]), keep_stress=False, **kw)
    assert call.stress.shape == (1, 0)
    assert call.max_stress[0] == pytest.approx(full.max_stress[0], rel=1e-12)
    none = landing_response(keep_stress=False, **kw)
    assert none.max_stress[0] == 0.0 and none.stress.shape == (1, 0)


def test_structural_case_derives_tip_and_masses(nominal_params):
    from fuzzywing import load_problem
    from fuzzywing.analysis._dynamics import half_airplane_mass, modal_basis
    from fuzzywing.structure import build_model

    prob = load_problem("example1")
    params = nominal_params(prob)
    model = build_model(prob, prob.design.x0[None, :], params)
    case = landing_of_model(model, params, prob.options, n_out=51, keep_stress=False)
    unsprung = float(params["landing.unsprung_weight"][0]) / G0
    half = float(half_airplane_mass(model, params, prob.options)[0])
    assert case.gear_mass[0] == pytest.approx(unsprung, rel=1e-14)
    assert case.sprung_mass[0] == pytest.approx(half - unsprung, rel=1e-14)
    basis = modal_basis(model, int(prob.options["landing_modes"]))
    np.testing.assert_allclose(case.tip_deflection,
                               np.einsum("bn,bnk->bk", basis.tip, case.result.modal),
                               rtol=1e-12)
    assert case.result.t.shape == (1, 51) and case.result.stress.shape == (1, 0)
    # an unsprung mass of more than half the airplane leaves no sprung mass
    heavy = {**params, "landing.unsprung_weight": np.array([1.01 * half * G0])}
    with pytest.raises(DomainError) as err:
        landing_of_model(model, heavy, prob.options)
    assert err.value.quantity == "landing.unsprung_weight"


def test_a_rigid_airplane_has_no_wing_stress_whatever_the_recovery():
    # the stress is the wing's of its elastic increment Phi dq (landing.response): with no
    # wing modes there is none, and a recovery is not even asked (here one that would say 5 Pa)
    for keep in (True, False):
        res = landing_response(mass=5000.0, duration=0.1, n_out=11, keep_stress=keep,
                               stress=lambda q: np.full((q.shape[0], q.shape[2]), 5.0), **KW)
        assert res.max_stress[0] == 0.0
        assert res.stress.shape == ((1, 11) if keep else (1, 0)) and not res.stress.any()
