"""QP back-ends: sign conventions of the multipliers, recovery, the optional cvxpy route."""

import numpy as np
import pytest

import optim
from optim.qp import QP, _accuracy, available_qp_solvers, elastic_qp, get_qp_solver, solve_qp


def _box_qp():
    # min 1/2 |d|^2 - (1, -5).d  s.t.  d0 + d1 >= 1 (inactive), d0 = 2, d1 >= 0 (bound)
    # closed form: d = (2, 0); stationarity d - g' = A_E' lam_E + A_I' lam_I + mu gives
    # lam_E = 2 - 1 = 1 and mu_1 = 0 - (-5)... i.e. mu = (0, 5) at the lower bound d1 = 0
    return QP(np.eye(2), np.array([-1.0, 5.0]), np.array([[1.0, 0.0]]), np.array([2.0]),
              np.array([[1.0, 1.0]]), np.array([1.0]), np.array([-np.inf, 0.0]),
              np.array([np.inf, np.inf]))


@pytest.mark.parametrize("solver", ["osqp", "clarabel"])
def test_multiplier_signs_match_the_documented_lagrangian(solver):
    res = get_qp_solver(solver)(_box_qp(), False)
    assert res.ok and res.status == "solved"
    np.testing.assert_allclose(res.d, [2.0, 0.0], atol=1e-8)
    np.testing.assert_allclose(res.lam_eq, [1.0], atol=1e-7)
    np.testing.assert_allclose(res.lam_in, [0.0], atol=1e-7)
    np.testing.assert_allclose(res.mu, [0.0, 5.0], atol=1e-7)


def test_accuracy_check_rejects_a_wrong_answer():
    qp = _box_qp()
    p, d = _accuracy(qp, np.array([2.0, -0.1]), np.array([1.0]), np.zeros(1), np.zeros(2))
    assert p > 1e-3 and d > 1e-3


@pytest.mark.parametrize("solver", ["osqp", "clarabel"])
def test_inconsistent_qp_is_reported_infeasible_and_elastic_form_solves(solver):
    # d0 >= 1 and -d0 >= 0 cannot both hold
    qp = QP(np.eye(1), np.zeros(1), np.zeros((0, 1)), np.zeros(0), np.array([[1.0], [-1.0]]),
            np.array([1.0, 0.0]), np.array([-np.inf]), np.array([np.inf]))
    res, log = solve_qp(qp, solver)
    assert not res.ok and res.status == "infeasible", log
    eqp, me, mi = elastic_qp(qp, rho=10.0)
    eres, _ = solve_qp(eqp, solver)
    assert eres.ok
    # elastic optimum: for d0 in [0, 1] the slacks add up to (1 - d0) + d0 = 1, outside that
    # interval to more, so the cost 1/2 d0^2 + 10 * 1 is least at d0 = 0
    # (the minimiser is weakly determined: cost grows only like d0^2 / 2, so an interior-point
    # answer is off by about sqrt(its tolerance) in d0 while exact in cost)
    cost = 0.5 * eres.d[0] ** 2 + 10.0 * eres.d[1:].sum()
    assert cost == pytest.approx(10.0, rel=1e-9)
    assert eres.d[0] == pytest.approx(0.0, abs=1e-4)
    assert eres.d[1:].sum() == pytest.approx(1.0, abs=1e-6)


def test_available_solvers_include_both_back_ends():
    names = available_qp_solvers()
    assert "osqp" in names and "clarabel" in names


def test_cvxpy_route_when_installed():
    cp = pytest.importorskip("cvxpy")
    solvers = [s for s in ("CLARABEL", "OSQP") if s in cp.installed_solvers()]
    if not solvers:
        pytest.skip("cvxpy has neither CLARABEL nor OSQP")
    name = f"cvxpy:{solvers[0]}"
    res = get_qp_solver(name)(_box_qp(), False)
    assert res.ok, res.detail
    np.testing.assert_allclose(res.mu, [0.0, 5.0], atol=1e-6)
    np.testing.assert_allclose(res.lam_eq, [1.0], atol=1e-6)
    out = optim.minimize(lambda x: (x[0] - 2) ** 2 + (x[1] - 1) ** 2, [0.0, 0.0],
                         constraints={"type": "ineq", "fun": lambda x: 2 - x[0] - x[1]},
                         options={"qp_solver": name})
    assert out.success
    np.testing.assert_allclose(out.x, [1.5, 0.5], atol=1e-6)
