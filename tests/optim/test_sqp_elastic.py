"""The SQP's elastic mode on inconsistent linearisations, with QPs solved by hand.

``_elastic_step`` adds slacks with cost ``rho`` per unit and raises ``rho`` tenfold (up to
``rho_max``) until the linearised violation ``sum |A_E d - b_E| + sum max(b_I - A_I d, 0)``
falls by at least 10 % (docs/optim.md, "Elastic mode"). For one variable with ``H = 1``,
``g = 0`` and one violated row the elastic QP ``min d^2 / 2 + rho * slack`` has the solution
``d = rho`` clipped to the box (the slack takes up the rest), which gives every expected
number below.
"""

import numpy as np
import pytest

import optim
import optim.qp as qpmod
from optim.qp import QP, QPResult
from optim.sqp import _elastic_step

E0 = np.zeros(0)
Z = np.zeros((0, 1))


def _qp_in(b, box):
    # d >= b with d in [-box, box], b > box: inconsistent
    return QP(np.eye(1), np.zeros(1), Z, E0, np.ones((1, 1)), np.array([b]), np.array([-box]),
              np.array([box]))


def _qp_eq(A, b, box):
    A = np.asarray(A, float).reshape(-1, 1)
    return QP(np.eye(1), np.zeros(1), A, np.asarray(b, float), Z, E0, np.array([-box]),
              np.array([box]))


@pytest.mark.parametrize("solver", ["osqp", "clarabel"])
def test_penalty_raised_until_the_violation_falls_by_a_tenth(solver):
    # d >= 4 in [-1, 1]: violation v0 = 4. rho = 0.05 gives d = 0.05, a fall of 0.05 < 0.4;
    # rho = 0.5 gives d = 0.5, a fall of 0.5 >= 0.4: accepted there
    res, rho, stuck, log = _elastic_step(_qp_in(4.0, 1.0), solver, 0.05, 1e3)
    assert rho == 0.5
    assert not stuck
    assert res.ok and res.status == "elastic" and res.solver == solver
    assert res.primal_residual <= 1e-7 and res.dual_residual <= 1e-7
    np.testing.assert_allclose(res.d, [0.5], atol=1e-7)
    assert res.mu.shape == (1,) and res.lam_in.shape == (1,)
    # the row's multiplier is the slack's price rho (the slack is basic)
    assert res.lam_in[0] == pytest.approx(0.5, abs=1e-6)
    # every penalty tried is in the log, in order
    assert log[0].startswith("elastic(rho=5.0e-02):")
    assert log[-1].startswith("elastic(rho=5.0e-01):")
    assert all(s.startswith("elastic(rho=") for s in log)


def test_penalty_raise_stops_at_its_limit():
    # as above with rho_max = 0.3: the second try uses min(10 * 0.05, 0.3) = 0.3, d = 0.3, a
    # fall of 0.3 < 0.4, but rho = rho_max ends the raise
    res, rho, stuck, log = _elastic_step(_qp_in(4.0, 1.0), "clarabel", 0.05, 0.3)
    assert rho == 0.3
    np.testing.assert_allclose(res.d, [0.3], atol=1e-7)
    # not reduced by 10 %, but it did fall (by 0.3 > 1e-6 * 4): not a stationary point
    assert not stuck
    assert len([s for s in log if s.startswith("elastic(rho=3.0e-01)")]) >= 1


def test_equality_rows_measured_as_residuals():
    # d = 4 in [-1, 1]: v0 = |0 - 4| = 4; rho = 0.05: d = 0.05, |0.05 - 4| = 3.95, not enough;
    # rho = 0.5: d = 0.5, violation 3.5, a fall of 0.5 >= 0.4
    res, rho, stuck, _ = _elastic_step(_qp_eq([1.0], [4.0], 1.0), "clarabel", 0.05, 1e3)
    assert rho == 0.5 and not stuck
    np.testing.assert_allclose(res.d, [0.5], atol=1e-7)
    assert res.lam_eq.shape == (1,)


def test_contradicting_equalities_are_a_stationary_point_of_the_violation():
    # d = 1 and d = -1: |d - 1| + |d + 1| >= 2 = v0 for every d, so no rho reduces it; rho goes
    # 1 -> 10 -> 100 = rho_max and the point is reported as stuck
    res, rho, stuck, log = _elastic_step(_qp_eq([1.0, 1.0], [1.0, -1.0], 5.0), "clarabel", 1.0,
                                         100.0)
    assert rho == 100.0
    assert stuck
    assert res.ok
    np.testing.assert_allclose(res.d, [0.0], atol=1e-7)
    tried = [s.split(":")[0] for s in log]
    assert "elastic(rho=1.0e+00)" in tried and "elastic(rho=1.0e+01)" in tried
    assert tried[-1] == "elastic(rho=1.0e+02)"


def test_stuck_means_no_first_order_fall_of_the_violation():
    # at rho = rho_max = 1 the elastic step of "d >= b, |d| <= box" is d = box (box < 1), so
    # the violation falls from v0 = b by box; "stuck" is a fall of at most 1e-6 max(v0, 1).
    # b = 2, box = 1e-6: a fall of 1e-6 <= 2e-6
    res, rho, stuck, _ = _elastic_step(_qp_in(2.0, 1e-6), "clarabel", 1.0, 1.0)
    assert rho == 1.0 and res.ok
    np.testing.assert_allclose(res.d, [1e-6], rtol=1e-3)
    assert stuck is True
    # b = 1, box = 1.5e-6: a fall of 1.5e-6 > 1e-6
    res, rho, stuck, _ = _elastic_step(_qp_in(1.0, 1.5e-6), "clarabel", 1.0, 1.0)
    np.testing.assert_allclose(res.d, [1.5e-6], rtol=1e-3)
    assert stuck is False


def _exact_elastic(qp, retry):
    # the elastic form of "d >= b, l <= d <= u" (variables d, t) solved by hand: with b > u the
    # slack t = b - d is positive, so its multiplier is rho and d minimises d^2/2 - rho d
    rho = qp.g[1]
    d = float(np.clip(rho, qp.lb[0], qp.ub[0]))
    return QPResult(True, "solved", "exact", np.array([d, qp.b_in[0] - d]), np.zeros(0),
                    np.array([rho]), np.array([d - rho, 0.0]), 0.0, 0.0)


def test_a_fall_of_exactly_a_tenth_is_enough(monkeypatch):
    # d >= 10 in [-1, 1], rho = 2: d = 1 exactly, the violation falls from 10 to 9, by
    # exactly 0.1 v0: accepted at the first rho
    monkeypatch.setitem(qpmod._REGISTRY, "exact", _exact_elastic)
    res, rho, stuck, log = _elastic_step(_qp_in(10.0, 1.0), "exact", 2.0, 100.0)
    assert rho == 2.0 and not stuck
    np.testing.assert_array_equal(res.d, [1.0])
    assert log == ["elastic(rho=2.0e+00):exact:solved"]


def _broken(qp, retry):
    return QPResult(False, "failed", "broken", detail="always fails")


def test_a_failed_elastic_qp_is_returned_as_failed_not_stuck(monkeypatch):
    monkeypatch.setitem(qpmod._REGISTRY, "clarabel", _broken)
    monkeypatch.setitem(qpmod._REGISTRY, "osqp", _broken)
    res, rho, stuck, log = _elastic_step(_qp_in(4.0, 1.0), "osqp", 0.05, 1e3)
    assert not res.ok
    assert rho == 0.05  # not raised: nothing was solved
    assert not stuck
    assert log and all(s.startswith("elastic(rho=5.0e-02):") for s in log)


def test_first_elastic_penalty_scales_with_the_gradient():
    # the inconsistent start of tests/optim/test_interface.py: at x0 = (0, 0) the gradient of
    # (x0 - 1)^2 + (x1 - 2)^2 is (-2, -4), so rho = elastic_penalty * max(1, 4) = 400
    cons = [{"type": "ineq", "fun": lambda x: x[0] - 1.0},
            {"type": "ineq", "fun": lambda x: 0.5 - x[0] + x[1] ** 2}]
    res = optim.minimize(lambda x: (x[0] - 1) ** 2 + (x[1] - 2) ** 2, [0.0, 0.0],
                         jac=lambda x: np.array([2 * (x[0] - 1), 2 * (x[1] - 2)]),
                         constraints=cons, options={"elastic_penalty": 100.0})
    assert res.success
    assert res.history[0]["elastic"]
    assert res.history[0]["qp_log"].split(";")[1].startswith("elastic(rho=4.0e+02):")


def test_infeasible_problem_ends_in_elastic_mode_with_status_2():
    # x >= 2 and x <= 1 - y^2 cannot both hold; the summed violation
    # max(2 - x, 0) + max(x + y^2 - 1, 0) >= 1 + y^2 is least (= 1) on y = 0, 1 <= x <= 2
    cons = [{"type": "ineq", "fun": lambda x: x[0] - 2.0},
            {"type": "ineq", "fun": lambda x: 1.0 - x[0] - x[1] ** 2}]
    # grad f(0) = 0: the elastic penalty starts at elastic_penalty * max(1, 0) = 100 and is
    # capped at max_elastic_penalty * 1
    res = optim.minimize(lambda x: x[0] ** 2 + x[1] ** 2, [0.0, 0.0], constraints=cons,
                         options={"max_elastic_penalty": 1e4})
    assert res.history[0]["qp_log"].split(";")[1].startswith("elastic(rho=1.0e+02):")
    assert res.history[-1]["qp_log"].split(";")[-1].startswith("elastic(rho=1.0e+04):")
    assert res.status == 2 and not res.success
    assert res.message.startswith("Problem appears infeasible")
    x, y = res.x
    assert max(2.0 - x, 0.0) + max(x + y**2 - 1.0, 0.0) == pytest.approx(1.0, abs=1e-6)
    assert 0.5 - 1e-6 <= res.maxcv <= 1.0 + 1e-6
    assert res.history[-1]["elastic"]
