"""Taxiing: single-DOF closed form over a 1-cosine bump, time-step convergence, the nonlinear
integration, inputs (the production path against its oracles: test_taxiing_paths.py)."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.analysis.runway import OneMinusCosineBump
from fuzzywing.analysis.taxiing import GearData, taxi_response
from fuzzywing.exceptions import DomainError

HEIGHT, LENGTH, SPEED = 0.03, 6.0, 0.6096  # bump 0.1 ft x 20 ft at 2 ft/s (docs/loads.md)
FAR = 1e4  # a main gear this far behind never reaches the bump within the run
M_AIR, M1, M2, K1, K2 = 8000.0, 300.0, 100.0, 1.0e5, 2.0e4


def _sdof(h: float, duration: float = 14.0, **extra):
    """Heave on both tires, only the nose gear crossing the bump: one DOF."""
    big = 1e9  # friction so large that the oleos stay locked
    kw = dict(airframe_mass=M_AIR, main=GearData(M1, K1, 3e4, big), nose=GearData(M2, K2, 3e3, big),
              speed=SPEED, gear_distance=FAR, profile=OneMinusCosineBump(HEIGHT, LENGTH),
              time_step=h, duration=duration)
    kw.update(extra)
    return taxi_response(**kw)


def _sdof_exact(t: np.ndarray) -> np.ndarray:
    """Closed form: M z'' + (k1 + k2) z = k2 r(v t), r the 1-cosine bump, from rest."""
    m = M_AIR + M1 + M2
    w2 = (K1 + K2) / m
    kap = K2 / m
    big_w = 2 * np.pi * SPEED / LENGTH
    tb = LENGTH / SPEED

    def during(tt):
        return 0.5 * kap * HEIGHT * (1 / w2 - np.cos(big_w * tt) / (w2 - big_w**2)
                                     + (1 / (w2 - big_w**2) - 1 / w2) * np.cos(np.sqrt(w2) * tt))

    def rate(tt):
        w = np.sqrt(w2)
        return 0.5 * kap * HEIGHT * (big_w * np.sin(big_w * tt) / (w2 - big_w**2)
                                     - w * (1 / (w2 - big_w**2) - 1 / w2) * np.sin(w * tt))

    z = np.where(t <= tb, during(np.minimum(t, tb)), 0.0)
    z0, v0 = during(tb), rate(tb)
    w = np.sqrt(w2)
    after = z0 * np.cos(w * (t - tb)) + v0 / w * np.sin(w * (t - tb))
    return np.where(t <= tb, z, after)


def test_single_dof_over_bump_matches_closed_form():
    res = _sdof(0.002)
    exact = _sdof_exact(res.t)
    assert res.locked[0]
    err = np.abs(res.heave[0] - exact).max() / np.abs(exact).max()
    assert err < 2e-4  # trapezoidal rule at dt = 0.002 s, omega ~ 3.5 rad/s: O((w dt)^2)


def test_time_step_convergence_rate_is_two():
    errs = []
    for h in (0.02, 0.01, 0.005):
        res = _sdof(h)
        errs.append(np.abs(res.heave[0] - _sdof_exact(res.t)).max())
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    np.testing.assert_allclose(rates, 2.0, atol=0.1)  # second-order trapezoidal rule


def _airplane(h: float, friction: float, method: str = "auto", **extra):
    kw = dict(airframe_mass=8800.0, main=GearData(326.0, 1.25e6, 29000.0, friction),
              nose=GearData(80.0, 8.75e4, 1750.0, 0.3 * friction), speed=SPEED,
              gear_distance=6.096, profile=OneMinusCosineBump(HEIGHT, LENGTH), time_step=h,
              omega=[30.0, 80.0, 180.0], coupling=[20.0, 0.0, 8.0], gear_shape=[0.005, 0.0, 0.01],
              damping=0.025, stress=np.array([[1e6, 0.0, 5e6]]), method=method, duration=14.0)
    kw.update(extra)
    return taxi_response(**kw)


def test_linear_and_stepwise_paths_agree_while_locked():
    lin = _airplane(0.002, 1e9, method="linear")
    step = _airplane(0.002, 1e9, method="stepwise")
    assert lin.locked[0] and step.locked[0]
    np.testing.assert_allclose(step.modal, lin.modal, rtol=0, atol=1e-9 * np.abs(lin.modal).max())
    assert step.max_stress[0] == pytest.approx(lin.max_stress[0], rel=1e-8)


def test_friction_limit_is_respected_when_exceeded():
    friction = 500.0
    lin = _airplane(0.002, friction, method="linear")
    assert np.abs(lin.oleo_force[0, 0]).max() > friction  # the locked solution is not admissible
    auto = _airplane(0.002, friction)
    assert not auto.locked[0]
    assert np.abs(auto.oleo_force[0, 0]).max() <= friction * (1 + 1e-9)
    assert np.abs(auto.oleo_force[0, 1]).max() <= 0.3 * friction * (1 + 1e-9)
    # the sliding oleo limits the force the gear passes to the wing
    assert auto.max_stress[0] < lin.max_stress[0]


def test_stepwise_converges_with_time_step():
    ref = _airplane(0.0005, 500.0)
    errs = []
    for h in (0.004, 0.002, 0.001):
        res = _airplane(h, 500.0)
        errs.append(abs(res.max_stress[0] - ref.max_stress[0]))
    assert errs[2] < errs[1] < errs[0]
    assert np.log2(errs[0] / errs[2]) / 2 > 0.8  # at least first order through the stick-slip


def test_tire_leaves_the_ground_over_a_tall_bump():
    res = _sdof(0.002, duration=12.0, profile=OneMinusCosineBump(2.0, 3.0), speed=3.0,
                nose=GearData(M2, K2, 500.0, 1e9))
    assert not res.locked[0]
    assert res.tire_force[0, 1].min() == pytest.approx(0.0, abs=1e-6)
    assert np.all(res.tire_force >= -1e-6)


@pytest.mark.parametrize("bad,quantity", [
    ({"airframe_mass": -1.0}, "airframe_mass"),
    ({"main": GearData(M1, 0.0, 3e4, 1e3)}, "main tire stiffness"),
    ({"nose": GearData(-5.0, K2, 3e3, 1e3)}, "nose gear mass"),
    ({"duration": 0.0}, "duration"),
    ({"duration": np.array([14.0, 0.0])}, "duration"),  # each sample its own, each checked
    ({"time_step": np.array([0.002, 0.004])}, "time_step"),  # one time grid
    ({"time_step": -0.002}, "time_step"),
    ({"profile": lambda x: np.full_like(x, np.nan)}, "runway profile"),
    ({"omega": [0.0], "coupling": [1.0], "gear_shape": [0.0]}, "omega"),
    ({"method": "euler"}, "method"),
])
def test_bad_input_names_the_quantity(bad, quantity):
    with pytest.raises(DomainError) as err:
        _sdof(0.002, **bad)
    assert err.value.quantity == quantity


# -- wired to the structural model (Example 1 beam) -----------------------------------------------


def test_example1_taxi_is_linear_in_the_bump_height():
    from fuzzywing import load_problem
    from fuzzywing.kernel import analyze

    prob = load_problem("example1")
    h = prob.value("options.runway.bump_height")
    one = analyze(prob, analyses=["taxiing"])
    two = analyze(prob, analyses=["taxiing"], params={"options.runway.bump_height": 2 * h})
    assert one["taxi_locked"][0] and two["taxi_locked"][0]  # stays linear: oleos locked
    assert two["stress_taxi"][0] == pytest.approx(2 * one["stress_taxi"][0], rel=1e-9)
    assert one.constraints["stress_taxi"][0] == pytest.approx(
        one["stress_taxi"][0] / prob.value("limits.stress_taxi") - 1.0)


def test_example1_taxi_over_the_stochastic_runway():
    from fuzzywing import load_problem
    from fuzzywing.kernel import analyze

    prob = load_problem("example1")
    res = analyze(prob, analyses=["taxiing"], options={"runway_profile": "psd"})
    assert np.isfinite(res["stress_taxi"][0]) and res["stress_taxi"][0] > 0


# -- the building blocks ---------------------------------------------------------------------


def test_linear_recursion_matches_the_plain_loop():
    from fuzzywing.analysis._numerics import linear_recursion

    rng = np.random.default_rng(2)
    a = rng.normal(size=(6, 6))
    ad = 0.9 * a / np.abs(np.linalg.eigvals(a)).max()  # a stable step matrix, complex pairs
    b0, b1 = rng.normal(size=(6, 2)), rng.normal(size=(6, 2))
    u = rng.normal(size=(2, 300))
    ref = np.zeros((6, 300))
    for k in range(299):
        ref[:, k + 1] = ad @ ref[:, k] + b0 @ u[:, k] + b1 @ u[:, k + 1]
    np.testing.assert_allclose(linear_recursion(ad, b0, b1, u), ref, rtol=0, atol=1e-10)
    # a defective (Jordan) step matrix is refused rather than solved badly
    jordan = np.array([[1.0, 1.0], [0.0, 1.0]])
    assert linear_recursion(jordan, np.ones((2, 1)), np.ones((2, 1)), np.ones((1, 5))) is None


def test_bounded_max_stress_search_is_exact():
    # the Example 1 beam's stress of a 5-mode taxi history: the bounded search returns exactly
    # the maximum of the full history while evaluating few of its times
    from fuzzywing import load_problem
    from fuzzywing.analysis._dynamics import modal_basis, stress_history
    from fuzzywing.analysis._numerics import max_stress
    from fuzzywing.kernel import _params
    from fuzzywing.structure import build_model

    prob = load_problem("example1")
    params, _ = _params(prob, None, 1)
    model = build_model(prob, prob.design.x0[None, :], params)
    basis = modal_basis(model, 5)
    rng = np.random.default_rng(5)
    t = np.linspace(0, 3, 3000)
    q = np.stack([np.sin(w * t + ph) * amp for w, ph, amp in
                  zip(rng.uniform(1, 40, 5), rng.uniform(0, 6, 5), [1, 0.5, 0.2, 0.1, 0.05],
                      strict=True)])[None]
    calls = []

    def counted(qq):
        calls.append(qq.shape[2])
        return basis.stress(qq)

    full = stress_history(basis.stress, q).max(axis=1)
    assert max_stress(counted, q)[0] == full[0]
    assert sum(calls) < q.shape[2]


def test_pitch_geometry_from_the_static_forces():
    # heave and pitch on two tire springs: the centre of gravity sits where the static oleo
    # forces balance (a_main = d F_nose / (F_main + F_nose)); the locked system's frequencies
    # are those of the 2-DOF closed form
    import scipy.linalg

    from fuzzywing.analysis import taxiing

    m_air, inertia, d, f1, f2 = 8.0e4, 6.0e6, 20.0, 3.0e5, 6.0e4
    m1, m2, k1, k2 = 2000.0, 150.0, 1.7e7, 2.4e6
    a_m = d * f2 / (f1 + f2)
    a_n = d - a_m
    mass = np.diag([m_air + m1 + m2, inertia + m1 * a_m**2 + m2 * a_n**2])
    mass[0, 1] = mass[1, 0] = -m1 * a_m + m2 * a_n
    stiff = np.array([[k1 + k2, -k1 * a_m + k2 * a_n], [-k1 * a_m + k2 * a_n,
                                                         k1 * a_m**2 + k2 * a_n**2]])
    exact = np.sqrt(scipy.linalg.eigh(stiff, mass, eigvals_only=True).min())
    res = taxi_response(airframe_mass=m_air, main=GearData(m1, k1, f1, 1e12),
                        nose=GearData(m2, k2, f2, 1e12), speed=1.0, gear_distance=d,
                        profile=OneMinusCosineBump(0.02, 3.0), time_step=0.002,
                        pitch_inertia=inertia)
    settle = res.t[-1] - (d + 3.0) / 1.0
    assert settle == pytest.approx(2 * np.pi / exact, abs=0.002)  # one period of the slowest mode
    # the nose gear meets the bump first and pitches the airplane nose up
    first = np.argmax(np.abs(res.pitch[0]) > 0)
    assert res.pitch[0, first + 10] > 0
    assert taxiing.MAX_SETTLE >= settle
