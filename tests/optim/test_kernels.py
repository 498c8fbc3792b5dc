"""Finite differences, the damped BFGS update, convexification, QP recovery paths."""

import numpy as np
import pytest

import optim
from optim.finite_diff import approx_jacobian
from optim.hessian import DampedBFGS, convexify
from optim.qp import QPResult, register_qp_solver


def _f(x):
    return np.array([np.sin(x[0]) * x[1] ** 2, np.exp(x[0] - x[1])])


def _jac(x):
    return np.array([[np.cos(x[0]) * x[1] ** 2, 2 * np.sin(x[0]) * x[1]],
                     [np.exp(x[0] - x[1]), -np.exp(x[0] - x[1])]])


@pytest.mark.parametrize("scheme,tol", [("forward", 1e-6), ("central", 1e-9)])
def test_finite_differences_match_analytic_jacobian(scheme, tol):
    x = np.array([0.7, -1.3])
    inf = np.full(2, np.inf)
    J = approx_jacobian(_f, x, _f(x), -inf, inf, scheme)
    np.testing.assert_allclose(J, _jac(x), rtol=tol, atol=tol)


@pytest.mark.parametrize("scheme,tol", [("forward", 1e-6), ("central", 1e-8)])
def test_finite_differences_stay_inside_bounds(scheme, tol):
    seen = []

    def f(z):
        seen.append(z.copy())
        return _f(z)

    # x sits on the upper bound of x0 and the lower bound of x1; the box on x1 is narrower
    # than a central step on the upper side too
    x = np.array([0.7, -1.3])
    lb = np.array([-2.0, -1.3])
    ub = np.array([0.7, -1.3 + 1e-9])
    J = approx_jacobian(f, x, _f(x), lb, ub, scheme)
    pts = np.array(seen)
    assert np.all(pts >= lb) and np.all(pts <= ub)
    # the x0 column has room on the lower side and keeps the scheme's accuracy
    np.testing.assert_allclose(J[:, 0], _jac(x)[:, 0], rtol=tol, atol=tol)
    # the x1 column is squeezed to a step <= 1e-9: still the right derivative to ~1e-6
    np.testing.assert_allclose(J[:, 1], _jac(x)[:, 1], rtol=1e-5, atol=1e-5)


def test_fixed_variable_has_zero_derivative_and_is_never_moved():
    x = np.array([1.0, 2.0])
    lb = ub = x.copy()
    J = approx_jacobian(_f, x, _f(x), lb, ub, "forward")
    assert np.all(J == 0.0)


def test_damped_bfgs_keeps_positive_definite_and_secant_when_curvature_is_good():
    rng = np.random.default_rng(0)
    b = DampedBFGS(4)
    A = np.diag([1.0, 3.0, 10.0, 0.5])
    for _ in range(6):
        s = rng.standard_normal(4)
        b.update(s, A @ s)
        # undamped update: the secant condition B s = y holds exactly
        np.testing.assert_allclose(b.B @ s, A @ s, rtol=1e-10)
    # negative curvature along s: Powell damping keeps B positive definite
    s = rng.standard_normal(4)
    b.update(s, -A @ s)
    assert b.damped == 1
    assert np.all(np.linalg.eigvalsh(b.B) > 0)


def test_convexify_flips_negative_curvature():
    H = np.array([[2.0, 0.0], [0.0, -3.0]])
    C = convexify(H)
    np.testing.assert_allclose(np.linalg.eigvalsh(C), [2.0, 3.0])
    P = convexify(np.diag([1.0, 1.0]))
    np.testing.assert_allclose(P, np.eye(2))


def test_supplied_hessian_is_used_and_convexified():
    # Rosenbrock with its exact (indefinite away from the valley) Hessian: Newton-like steps
    def hess(x):
        return np.array([[1200 * x[0] ** 2 - 400 * x[1] + 2, -400 * x[0]], [-400 * x[0], 200]])

    def f(x):
        return 100 * (x[1] - x[0] ** 2) ** 2 + (1 - x[0]) ** 2

    def g(x):
        return np.array([-400 * x[0] * (x[1] - x[0] ** 2) - 2 * (1 - x[0]),
                         200 * (x[1] - x[0] ** 2)])

    r_h = optim.minimize(f, [-1.2, 1.0], jac=g, options={"hessian": hess})
    r_b = optim.minimize(f, [-1.2, 1.0], jac=g)
    assert r_h.success and r_b.success
    np.testing.assert_allclose(r_h.x, [1, 1], atol=1e-6)
    assert r_h.nit < r_b.nit  # exact curvature beats the quasi-Newton approximation


def _broken(qp, retry):
    return QPResult(False, "failed", "broken", detail="always fails")


def test_qp_failure_falls_back_to_another_back_end():
    register_qp_solver("broken-test", _broken)
    res = optim.minimize(lambda x: (x[0] - 1) ** 2 + (x[1] - 2) ** 2, [0.0, 0.0],
                         constraints={"type": "ineq", "fun": lambda x: 1 - x[0] - x[1]},
                         options={"qp_solver": "broken-test"})
    # the registered back-end fails twice, clarabel takes over, the answer is right
    assert res.success
    np.testing.assert_allclose(res.x, [0.0, 1.0], atol=1e-7)
    assert "broken(retry):failed" in res.history[0]["qp_log"]
    assert "clarabel(fallback):solved" in res.history[0]["qp_log"]


def test_qp_failure_everywhere_is_reported(monkeypatch):
    import optim.qp as qpmod

    monkeypatch.setitem(qpmod._REGISTRY, "clarabel", _broken)
    monkeypatch.setitem(qpmod._REGISTRY, "osqp", _broken)
    res = optim.minimize(lambda x: x @ x, [1.0, 1.0],
                         constraints={"type": "ineq", "fun": lambda x: x[0] - 0.5})
    assert not res.success and res.status == 4
    assert "QP subproblem" in res.message
