"""SQP options, user Hessians, status codes with their messages, and the result's fields.

Each status of the table in docs/optim.md ("Status codes") is provoked on a problem whose
outcome is known by hand, and its message checked against ``optim.result.STATUS_MESSAGES``
plus the documented addition; the result's multipliers of the bounds, the KKT record and the
history rows are checked against the KKT conditions worked out for the problem.
"""

import numpy as np
import pytest
import scipy.sparse as sp

import optim
import optim.qp as qpmod
from optim.qp import QPResult
from optim.result import STATUS_MESSAGES
from optim.sqp import SQPOptions

# -- option checks ------------------------------------------------------------------------------


def test_default_options_are_valid():
    SQPOptions().check()
    SQPOptions(maxiter=1, tol=1e-300, ctol=1e-300, ftol=1e-300, elastic_penalty=1e-300,
               max_elastic_penalty=1e-300, kkt_estimate=True, hessian=lambda x: x).check()
    SQPOptions(kkt_estimate=False).check()


def test_maxiter_below_one_is_refused():
    with pytest.raises(ValueError, match=r"^maxiter must be >= 1, got 0$"):
        SQPOptions(maxiter=0).check()


@pytest.mark.parametrize("name", ["tol", "ctol", "ftol", "elastic_penalty",
                                  "max_elastic_penalty"])
@pytest.mark.parametrize("value", [0.0, -1.0, float("nan")])
def test_tolerances_and_penalties_must_be_positive(name, value):
    with pytest.raises(ValueError, match=rf"^{name} must be > 0, got {value}$"):
        SQPOptions(**{name: value}).check()


def test_hessian_must_be_bfgs_or_callable():
    with pytest.raises(ValueError, match=r"^hessian must be 'bfgs' or a callable, got 'sr1'$"):
        SQPOptions(hessian="sr1").check()


def test_kkt_estimate_values():
    with pytest.raises(ValueError, match=r"^kkt_estimate must be True, False or 'auto', got "
                                         r"'always'$"):
        SQPOptions(kkt_estimate="always").check()


def test_options_errors_reach_the_user_as_input_errors():
    with pytest.raises(optim.InputError, match="maxiter must be >= 1, got -2"):
        optim.minimize(lambda x: x @ x, [1.0], options={"maxiter": -2})


# -- user Hessians ----------------------------------------------------------------------------

# min (x0 - 1)^2 + 10 (x1 + 2)^2: Hessian diag(2, 20), minimiser (1, -2); with the exact
# Hessian SQP is Newton's method on a quadratic: one step from any start


def _quad(x):
    return (x[0] - 1.0) ** 2 + 10.0 * (x[1] + 2.0) ** 2


def _quad_grad(x):
    return np.array([2.0 * (x[0] - 1.0), 20.0 * (x[1] + 2.0)])


@pytest.mark.parametrize("hess", [
    lambda x: np.diag([2.0, 20.0]),
    lambda x: sp.csr_matrix(np.diag([2.0, 20.0])),  # sparse: densified
    lambda x: np.array([2.0, 0.0, 0.0, 20.0]),  # flat: reshaped to (n, n)
    lambda x, v: np.diag([2.0, 20.0]),  # the Lagrangian's form, no constraints
])
def test_exact_hessian_gives_a_newton_step(hess):
    res = optim.minimize(_quad, [5.0, 3.0], jac=_quad_grad, options={"hessian": hess})
    assert res.success
    np.testing.assert_allclose(res.x, [1.0, -2.0], atol=1e-12)
    assert res.nit == 1


@pytest.mark.parametrize("hess", [lambda x: np.diag([np.exp(x[0]), 2.0]),
                                  lambda x, v: np.diag([np.exp(x[0]), 2.0])])
def test_hessian_is_evaluated_at_the_iterate(hess):
    # f = exp(x0) - 2 x0 + (x1 + 2)^2: minimiser (ln 2, -2), Hessian diag(exp(x0), 2) depends
    # on x; Newton's method from x0 = 0 converges quadratically (in a few steps)
    def f(x):
        return np.exp(x[0]) - 2.0 * x[0] + (x[1] + 2.0) ** 2

    def g(x):
        return np.array([np.exp(x[0]) - 2.0, 2.0 * (x[1] + 2.0)])

    res = optim.minimize(f, [0.0, 0.0], jac=g, options={"hessian": hess})
    assert res.success
    np.testing.assert_allclose(res.x, [np.log(2.0), -2.0], atol=1e-9)
    assert res.nit <= 6


class _NoSignature:
    """A callable whose signature cannot be read (as for some compiled callables)."""

    __signature__ = "unreadable"

    def __call__(self, x):
        return np.diag([2.0, 20.0])


def test_hessian_without_a_readable_signature_is_called_with_x_only():
    res = optim.minimize(_quad, [5.0, 3.0], jac=_quad_grad, options={"hessian": _NoSignature()})
    assert res.success and res.nit == 1


def test_lagrangian_hessian_gets_the_multipliers_per_constraint_object():
    # min x0 + x1 s.t. x0^2 + x1^2 = 2: x* = (-1, -1), lambda* = -1/2; the Lagrangian
    # f - v c has the Hessian -2 v I, positive definite near lambda*
    seen = []

    def hess(x, v):
        seen.append([np.array(b, copy=True) for b in v])
        return -2.0 * v[0][0] * np.eye(2) if v[0][0] < 0 else np.eye(2)

    cons = {"type": "eq", "fun": lambda x: x @ x - 2, "jac": lambda x: 2 * x}
    res = optim.minimize(lambda x: x[0] + x[1], [0.3, -1.5], jac=lambda x: np.ones(2),
                         constraints=cons, options={"hessian": hess})
    assert res.success
    np.testing.assert_allclose(res.x, [-1.0, -1.0], atol=1e-8)
    assert all(len(v) == 1 and v[0].shape == (1,) for v in seen)
    assert seen[0][0][0] == 0.0  # no multiplier estimate before the first QP
    assert seen[-1][0][0] == pytest.approx(-0.5, abs=1e-6)


# -- status codes and messages ------------------------------------------------------------------


def test_success_message_and_fields_at_a_bound_optimum():
    # min (x0 + 1)^2 + (x1 - 2)^2 on [0, 1]^2: x* = (0, 1), gradient there (2, -2), so the
    # KKT conditions g = mu give a lower-bound multiplier 2 on x0, an upper-bound one 2 on x1
    res = optim.minimize(lambda x: (x[0] + 1) ** 2 + (x[1] - 2) ** 2, [0.5, 0.5],
                         jac=lambda x: np.array([2 * (x[0] + 1), 2 * (x[1] - 2)]),
                         bounds=[(0, 1), (0, 1)])
    assert res.success and res.status == 0
    assert res.message == STATUS_MESSAGES[0]
    np.testing.assert_allclose(res.x, [0.0, 1.0], atol=1e-9)
    np.testing.assert_allclose(res.jac, [2.0, -2.0], atol=1e-8)
    np.testing.assert_allclose(res.multipliers["lower"], [2.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(res.multipliers["upper"], [0.0, 2.0], atol=1e-6)
    assert res.kkt["stationarity"] <= 1e-8 and res.kkt["complementarity"] <= 1e-8
    assert res.kkt["estimated"] is False
    assert res.method == "sqp" and res.qp_solver == "osqp"
    assert res.maxcv == 0.0


def test_equality_multiplier_and_blocks():
    # HS6: min (1 - x0)^2 s.t. 10 (x1 - x0^2) = 0, x* = (1, 1); grad f = 0 there, so
    # lambda* = 0 (Hock & Schittkowski 1981, problem 6)
    cons = {"type": "eq", "fun": lambda x: 10 * (x[1] - x[0] ** 2)}
    res = optim.minimize(lambda x: (1 - x[0]) ** 2, [-1.2, 1.0], constraints=cons)
    assert res.success
    np.testing.assert_allclose(res.x, [1.0, 1.0], atol=1e-6)
    assert len(res.multipliers["constraints"]) == 1
    assert res.multipliers["constraints"][0] == pytest.approx(res.multipliers["eq"])
    assert abs(res.multipliers["eq"][0]) < 1e-6
    assert res.multipliers["ineq"].shape == (0,)
    # every iterate's constraint value was computed (with finite-difference Jacobians, more)
    assert res.ncev >= res.nit + 1 and res.njev == 0


def test_iteration_limit_with_an_infeasible_iterate_says_so():
    # from (3, 0) one SQP step on x0^2 + x1^2 = 1 cannot reach the circle exactly
    cons = {"type": "eq", "fun": lambda x: x @ x - 1.0}
    res = optim.minimize(lambda x: x[0] + 2 * x[1], [3.0, 0.0], constraints=cons,
                         options={"maxiter": 1})
    assert res.status == 1 and not res.success and res.nit == 1
    viol = abs(res.x @ res.x - 1.0)
    assert viol > 1e-3
    assert res.maxcv == pytest.approx(viol, rel=1e-12)
    assert res.message == (STATUS_MESSAGES[1]
                           + f" The last iterate violates the constraints by {res.maxcv:.3g}.")


def test_iteration_limit_at_a_feasible_iterate_adds_nothing():
    res = optim.minimize(lambda x: 100 * (x[1] - x[0] ** 2) ** 2 + (1 - x[0]) ** 2, [-1.2, 1.0],
                         options={"maxiter": 2})
    assert res.status == 1 and res.nit == 2
    assert res.message == STATUS_MESSAGES[1]
    assert len(res.history) == 3


def test_line_search_failure_on_a_wrong_gradient():
    # f = x^2 with the gradient's sign flipped: the QP step goes uphill, no step length
    # reduces f, and there is no quasi-Newton update yet to reset
    res = optim.minimize(lambda x: x[0] ** 2, [1.0], jac=lambda x: np.array([-2.0 * x[0]]))
    assert res.status == 3 and not res.success
    assert res.message == STATUS_MESSAGES[3]
    assert res.nit == 0
    np.testing.assert_array_equal(res.x, [1.0])


def test_line_search_failure_after_updates_restarts_the_quasi_newton_matrix():
    # a gradient that turns wrong (sign flipped) after three evaluations: the first steps
    # succeed and update the BFGS matrix, then the line search fails; the matrix is reset to
    # the identity and the search retried before the run ends with status 3
    calls = []

    def jac(x):
        calls.append(1)
        g = np.array([2.0 * (x[0] - 1.0), 20.0 * x[1]])
        return g if len(calls) <= 3 else -g

    res = optim.minimize(lambda x: (x[0] - 1.0) ** 2 + 10.0 * x[1] ** 2, [3.0, 1.0], jac=jac)
    assert res.status == 3
    assert res.message == STATUS_MESSAGES[3]
    # one history row per QP solved: the retry after the reset solved the QP once more
    assert len(res.history) == res.nit + 2


def test_qp_failure_message_lists_the_attempts(monkeypatch):
    def broken(qp, retry):
        return QPResult(False, "failed", "broken", detail="always fails")

    monkeypatch.setitem(qpmod._REGISTRY, "clarabel", broken)
    monkeypatch.setitem(qpmod._REGISTRY, "osqp", broken)
    res = optim.minimize(lambda x: x @ x, [1.0, 1.0],
                         constraints={"type": "ineq", "fun": lambda x: x[0] - 0.5})
    assert res.status == 4 and not res.success
    log = res.history[-1]["qp_log"]
    assert log.startswith("broken:failed;broken(retry):failed")
    assert "elastic(rho=" in log
    assert res.message == STATUS_MESSAGES[4] + f" Attempts: {log}."
    assert res.history[-1]["elastic"]
    assert res.nit == 0
    # no QP answer at all: no KKT measure either
    assert res.kkt["stationarity"] == np.inf and res.kkt["complementarity"] == np.inf


def test_callback_stop_records_the_point_stopped_at():
    seen = []

    def cb(intermediate_result):
        seen.append((intermediate_result.x.copy(), intermediate_result.fun,
                     dict(intermediate_result.last_iteration)))
        raise StopIteration

    res = optim.minimize(lambda x: (x[0] - 1.0) ** 2 + 10.0 * x[1] ** 2, [3.0, 1.0],
                         jac=lambda x: np.array([2.0 * (x[0] - 1.0), 20.0 * x[1]]), callback=cb)
    assert res.status == 5 and res.message == STATUS_MESSAGES[5]
    assert len(seen) == 1 and res.nit == 1
    np.testing.assert_array_equal(seen[0][0], res.x)
    assert seen[0][1] == res.fun
    # the last iteration handed over is the one that led to x: it started at x0
    assert seen[0][2]["nit"] == 0 and seen[0][2]["fun"] == 4.0 + 10.0
    last = res.history[-1]
    assert last["nit"] == 1 and last["fun"] == res.fun and last["nfev"] == res.nfev
    assert last["maxcv"] == 0.0


def test_callback_in_scipys_old_style_gets_each_iterate():
    xs = []
    res = optim.minimize(lambda x: (x[0] - 1.0) ** 2 + 10.0 * x[1] ** 2, [3.0, 1.0],
                         jac=lambda x: np.array([2.0 * (x[0] - 1.0), 20.0 * x[1]]),
                         callback=lambda x: xs.append(x.copy()))
    assert res.success
    assert len(xs) == res.nit
    np.testing.assert_array_equal(xs[-1], res.x)


# -- history rows -------------------------------------------------------------------------------


def test_history_rows_by_hand():
    # unconstrained: the merit function is f itself, so each row's merit (of the point the
    # step led to) equals that row's objective; row 0 is the start, with no step before it
    f = lambda x: (x[0] - 1.0) ** 2 + 10.0 * x[1] ** 2  # noqa: E731
    res = optim.minimize(f, [3.0, 1.0], jac=lambda x: np.array([2.0 * (x[0] - 1.0), 20.0 * x[1]]))
    h = res.history
    assert h[0]["nit"] == 0 and h[0]["fun"] == 14.0 and h[0]["maxcv"] == 0.0
    assert h[0]["step_length"] == 0.0 and np.isnan(h[0]["merit"])
    # the first QP step with B = I is -g(x0) = (-4, -20)
    assert h[0]["step_norm"] == pytest.approx(20.0, rel=1e-12)
    assert h[0]["qp_status"] == "solved" and h[0]["elastic"] is False
    assert h[0]["nfev"] == 1
    # no constraints: complementarity 0 at every QP; the last QP's step is negligible
    assert all(row["complementarity"] == 0.0 for row in h)
    assert h[-1]["step_norm"] < 1e-6
    assert h[-1]["stationarity"] == res.kkt["stationarity"] <= 1e-8
    for k, row in enumerate(h):
        assert row["nit"] == k
    for row in h[1:]:
        assert row["merit"] == row["fun"]
        assert 0.0 < row["step_length"] <= 1.0
    assert [row["fun"] for row in h] == sorted((row["fun"] for row in h), reverse=True)
    assert h[-1]["fun"] == res.fun


def test_history_merit_adds_the_weighted_violation():
    # HS6 (equality, infeasible start): where a row's point violates the constraint its merit
    # exceeds f, and where it is feasible to rounding they agree to that rounding
    cons = {"type": "eq", "fun": lambda x: 10 * (x[1] - x[0] ** 2)}
    res = optim.minimize(lambda x: (1 - x[0]) ** 2, [-1.2, 1.0], constraints=cons)
    for row in res.history[1:]:
        assert row["merit"] >= row["fun"]
        if row["maxcv"] > 1e-6:
            assert row["merit"] > row["fun"]


def test_disp_rows_show_each_iteration(capsys):
    res = optim.minimize(lambda x: (x[0] - 1.0) ** 2 + 10.0 * x[1] ** 2, [3.0, 1.0],
                         jac=lambda x: np.array([2.0 * (x[0] - 1.0), 20.0 * x[1]]),
                         options={"disp": True})
    out = capsys.readouterr().out.splitlines()
    rows = out[1:]
    assert len(rows) == len(res.history)
    for line, h in zip(rows, res.history, strict=True):
        cols = line.split()
        assert int(cols[0]) == h["nit"] and int(cols[1]) == h["nfev"]
        assert float(cols[2]) == pytest.approx(h["fun"], rel=1e-9)
        assert float(cols[3]) == pytest.approx(h["maxcv"], rel=1e-2, abs=1e-300)
        assert float(cols[5]) == pytest.approx(h["step_length"], rel=1e-2)
        assert cols[6] == h["qp_status"]
    assert rows[0].startswith("   0      1 ")


def test_each_point_has_its_constraints_evaluated_once():
    # analytic constraint Jacobian: the constraint function is called once per point the run
    # evaluates (the start twice: once to size the problem, once by the method), each counted
    seen = []

    def con(x):
        seen.append(x.tobytes())
        return x @ x - 2.0

    cons = {"type": "eq", "fun": con, "jac": lambda x: 2 * x}
    res = optim.minimize(lambda x: x[0] + x[1], [0.3, -1.5], jac=lambda x: np.ones(2),
                         constraints=cons)
    assert res.success
    assert res.ncev == len(seen)
    x0 = np.array([0.3, -1.5]).tobytes()
    assert seen.count(x0) == 2
    rest = [s for s in seen if s != x0]
    assert len(set(rest)) == len(rest)


def test_constraints_evaluated_once_per_point_with_corrections():
    # Nocedal & Wright, Example 15.4 (the Maratos example) with the exact Hessian: unit steps
    # are rejected and corrected, and still each point's constraint is evaluated once
    seen = []

    def con(x):
        seen.append(x.tobytes())
        return x @ x - 1.0

    t = 0.1
    x0 = np.array([np.cos(t), np.sin(t)])
    res = optim.minimize(lambda x: 2 * (x @ x - 1) - x[0], x0,
                         jac=lambda x: np.array([4 * x[0] - 1, 4 * x[1]]),
                         constraints={"type": "eq", "fun": con, "jac": lambda x: 2 * x},
                         options={"hessian": lambda x, v: (4 - 2 * v[0][0]) * np.eye(2)})
    assert res.success and any(h.get("soc") for h in res.history)
    assert res.ncev == len(seen)
    assert seen.count(x0.tobytes()) == 2
    rest = [s for s in seen if s != x0.tobytes()]
    assert len(set(rest)) == len(rest)


def test_finite_difference_constraint_jacobian_reuses_the_value_at_the_point():
    # no constraint jac: forward differences around each iterate start from the value already
    # computed there, so again every point but the start is evaluated once
    seen = []

    def con(x):
        seen.append(x.tobytes())
        return x @ x - 2.0

    x0 = np.array([0.3, -1.5])
    res = optim.minimize(lambda x: x[0] + x[1], x0, jac=lambda x: np.ones(2),
                         constraints={"type": "eq", "fun": con})
    assert res.success
    np.testing.assert_allclose(res.x, [-1.0, -1.0], atol=1e-6)
    assert res.ncev == len(seen)
    assert seen.count(x0.tobytes()) == 2
    rest = [s for s in seen if s != x0.tobytes()]
    assert len(set(rest)) == len(rest)


def test_lagrangian_hessian_gets_inequality_multipliers():
    # min x0 + x1 s.t. 2 - x0^2 - x1^2 >= 0: x* = (-1, -1), grad f = lambda grad c gives
    # lambda* = 1/2, and the Lagrangian f - lambda c has the Hessian 2 lambda I (= I at x*)
    seen = []

    def hess(x, v):
        seen.append(float(v[0][0]))
        return max(2.0 * v[0][0], 0.5) * np.eye(2)

    cons = {"type": "ineq", "fun": lambda x: 2.0 - x @ x, "jac": lambda x: -2.0 * x}
    res = optim.minimize(lambda x: x[0] + x[1], [0.5, -0.5], jac=lambda x: np.ones(2),
                         constraints=cons, options={"hessian": hess})
    assert res.success
    np.testing.assert_allclose(res.x, [-1.0, -1.0], atol=1e-8)
    assert res.multipliers["ineq"][0] == pytest.approx(0.5, abs=1e-7)
    assert seen[-1] == pytest.approx(0.5, abs=1e-6)
