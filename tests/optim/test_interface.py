"""The scipy-compatible interface: input checks, result fields, negative cases."""

import numpy as np
import pytest
from scipy.optimize import Bounds, LinearConstraint, NonlinearConstraint

import optim


def rosen(x):
    return 100.0 * (x[1] - x[0] ** 2) ** 2 + (1.0 - x[0]) ** 2


def test_inverted_bounds_raise_value_error():
    with pytest.raises(ValueError, match="inverted bounds.*variable 1"):
        optim.minimize(rosen, [0.0, 0.0], bounds=[(0, 1), (2, 1)])


def test_misshaped_x0_raises_value_error():
    with pytest.raises(ValueError, match="1-D"):
        optim.minimize(rosen, [[0.0, 0.0]])
    with pytest.raises(ValueError, match="2 pairs but x0 has 3"):
        optim.minimize(rosen, [0.0, 0.0, 0.0], bounds=[(0, 1), (0, 1)])


def test_unknown_option_lists_valid_ones():
    with pytest.raises(ValueError, match="unknown option.*'maxiters'.*valid options:.*maxiter"):
        optim.minimize(rosen, [0.0, 0.0], options={"maxiters": 3})


def test_unknown_method_and_qp_solver_list_available():
    with pytest.raises(ValueError, match="unknown method 'newton'.*penalty.*slsqp.*sqp"):
        optim.minimize(rosen, [0.0, 0.0], method="newton")
    with pytest.raises(ValueError, match="unknown qp_solver 'nope'.*clarabel.*osqp"):
        optim.minimize(rosen, [0.0, 0.0], options={"qp_solver": "nope"})


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_nonfinite_start_is_a_clear_error():
    with pytest.raises(ValueError, match="objective is not finite at x0"):
        optim.minimize(lambda x: np.log(x[0]), [-1.0, 0.0])
    with pytest.raises(ValueError, match="inequality constraint value 0 is not finite"):
        optim.minimize(rosen, [-1.0, 0.0],
                       constraints={"type": "ineq", "fun": lambda x: np.sqrt(x[0])})


def test_infeasible_problem_reports_failure():
    # a disc of radius 1 and the half plane x + y >= 3 do not meet
    cons = [{"type": "ineq", "fun": lambda x: 1.0 - x[0] ** 2 - x[1] ** 2},
            {"type": "ineq", "fun": lambda x: x[0] + x[1] - 3.0}]
    res = optim.minimize(lambda x: x[0] ** 2 + x[1], [0.5, 0.5], constraints=cons)
    assert not res.success
    assert res.status == 2
    assert "infeasible" in res.message
    assert res.maxcv > 0.1


def test_inconsistent_linearisation_at_start_still_converges():
    # at x0 = (0, 0) the linearisations d0 >= 1 (of x0 >= 1) and d0 <= 0.5 (of
    # 0.5 - x0 + x1^2 >= 0, whose x1-derivative vanishes there) contradict each other, yet the
    # problem is feasible: its optimum is (1, 2) with f* = 0 (unconstrained minimiser, feasible)
    cons = [{"type": "ineq", "fun": lambda x: x[0] - 1.0},
            {"type": "ineq", "fun": lambda x: 0.5 - x[0] + x[1] ** 2}]
    res = optim.minimize(lambda x: (x[0] - 1) ** 2 + (x[1] - 2) ** 2, [0.0, 0.0],
                         constraints=cons)
    assert res.history[0]["elastic"]
    assert res.success, res.message
    np.testing.assert_allclose(res.x, [1.0, 2.0], atol=1e-6)
    assert res.maxcv <= 1e-8


def test_result_is_scipy_optimize_result_with_history():
    from scipy.optimize import OptimizeResult

    res = optim.minimize(rosen, [-1.2, 1.0], constraints={"type": "ineq",
                                                          "fun": lambda x: 1 - x @ x})
    assert isinstance(res, OptimizeResult)
    for key in ("x", "fun", "success", "status", "message", "nit", "nfev", "njev", "maxcv",
                "multipliers", "history"):
        assert key in res
    df = res.history_frame()
    assert len(df) == res.nit + 1
    for col in ("fun", "maxcv", "stationarity", "step_length", "merit", "qp_status"):
        assert col in df.columns
    assert df["nfev"].is_monotonic_increasing


def test_scipy_constraint_objects_and_bounds_object():
    # min (x0-2)^2 + (x1-1)^2 s.t. x0 + x1 <= 2 (linear), x0^2 <= 1.44 (nonlinear)
    # KKT by hand: x0 = 1.2 (nonlinear active), x1 = 0.8 (linear active), f = 0.68
    lin = LinearConstraint([[1.0, 1.0]], -np.inf, 2.0)
    non = NonlinearConstraint(lambda x: x[0] ** 2, -np.inf, 1.44)
    res = optim.minimize(lambda x: (x[0] - 2) ** 2 + (x[1] - 1) ** 2, [0.0, 0.0],
                         constraints=[lin, non], bounds=Bounds([-5, -5], [5, 5]))
    assert res.success
    np.testing.assert_allclose(res.x, [1.2, 0.8], atol=1e-7)
    assert res.fun == pytest.approx(0.68, rel=1e-9)


def test_bounds_never_violated_where_fun_is_evaluated():
    lo, hi = np.array([0.5, -1.0]), np.array([2.0, 0.25])
    seen = []

    def f(x):
        seen.append(x.copy())
        return rosen(x)

    for scheme in ("forward", "central"):
        seen.clear()
        res = optim.minimize(f, [1.9, 0.2], bounds=list(zip(lo, hi, strict=True)),
                             options={"finite_diff": scheme})
        assert res.success, res.message
        pts = np.array(seen)
        assert np.all(pts >= lo) and np.all(pts <= hi)
        # optimum on the bound x1 = 0.25: minimise 100 (0.25 - x0^2)^2 + (1 - x0)^2 over x0
        assert res.x[1] == pytest.approx(0.25)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_nan_during_line_search_backtracks():
    # log barrier of the objective is NaN for x0 < 0; a full unit step from x0 = 0.1 with the
    # first identity Hessian lands there
    def f(x):
        return float(np.where(x[0] > 0, x[0] - 5.0 * np.log(x[0]), np.nan)) + (x[1] - 1) ** 2

    res = optim.minimize(f, [0.1, 0.0], jac=lambda x: np.array([1 - 5 / x[0], 2 * (x[1] - 1)]))
    assert res.success, res.message
    np.testing.assert_allclose(res.x, [5.0, 1.0], atol=1e-6)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_nan_constraint_during_line_search_backtracks():
    # the constraint sqrt(x0) - 0.5 >= 0 is NaN for x0 < 0; the first steps from x0 = 2 head
    # for the unconstrained minimiser (-3, 0) and land there. Optimum: x0 = 0.25 (active).
    cons = {"type": "ineq", "fun": lambda x: np.sqrt(x[0]) - 0.5}
    res = optim.minimize(lambda x: (x[0] + 3) ** 2 + x[1] ** 2, [2.0, 1.0], constraints=cons)
    assert res.success, res.message
    assert min(h["step_length"] for h in res.history[1:]) < 1.0  # it did step back
    # f* = 3.25^2; x to the accuracy the stationarity tolerance (1e-5 scaled) implies
    assert res.fun == pytest.approx(3.25**2, rel=1e-9)
    np.testing.assert_allclose(res.x, [0.25, 0.0], atol=2e-5)


def test_analytic_jacobians_and_multipliers():
    # min x0 + x1 s.t. x0^2 + x1^2 = 2: x* = (-1, -1), lambda = -1/2 (grad f = lambda grad c)
    cons = {"type": "eq", "fun": lambda x: x @ x - 2, "jac": lambda x: 2 * x}
    res = optim.minimize(lambda x: x[0] + x[1], [0.3, -1.5], jac=lambda x: np.ones(2),
                         constraints=cons)
    assert res.success
    np.testing.assert_allclose(res.x, [-1, -1], atol=1e-8)
    assert res.multipliers["eq"][0] == pytest.approx(-0.5, abs=1e-7)
    assert res.nfev < 40 and res.njev == res.nit + 1


def test_iteration_limit_status():
    res = optim.minimize(rosen, [-1.2, 1.0], options={"maxiter": 3})
    assert res.status == 1 and not res.success and "Iteration limit" in res.message


def test_callback_can_stop():
    calls = []

    def cb(intermediate_result):
        calls.append(intermediate_result.fun)
        if len(calls) == 2:
            raise StopIteration

    res = optim.minimize(rosen, [-1.2, 1.0], callback=cb)
    assert res.status == 5 and len(calls) == 2 and not res.success


def test_optim_imports_neither_other_package():
    import subprocess
    import sys

    code = ("import sys, optim, optim.testing, optim.penalty; "
            "bad = [m for m in sys.modules if m.split('.')[0] in ('fuzzywing', 'uncertainty')]; "
            "print(','.join(bad))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == ""
