"""The penalty (SUMT) method on the Hock-Schittkowski problems and its options."""

import numpy as np
import pytest

import optim
from optim.testing import HS_PROBLEMS

F_REL_TOL = 1e-4  # the acceptance tolerance of the penalty method
FEAS_TOL = 1e-6

#: Problems where the penalty method ends at another stationary point, with the reason found.
KNOWN_FAILURES = {
    # the first penalty (r0 scaled by |f(x0)|) is strong enough to pull the iterates into the
    # basin of HS15's other local minimum, (-0.7921, -1.2624) with f = 360.3798
    "hs015": "converges to the other local minimum (f = 360.38)",
    # the iterates leave the basin of the global optimum and settle in another local minimum
    # (f = 2.1897) of the quartic objective on the constraint surface
    "hs060": "converges to a different local minimum (f = 2.1897)",
}


def _cases():
    for name in sorted(HS_PROBLEMS):
        p = HS_PROBLEMS[name]
        if not p.smooth:
            continue
        marks = []
        if name in KNOWN_FAILURES:
            marks.append(pytest.mark.xfail(reason=KNOWN_FAILURES[name], strict=True))
        yield pytest.param(name, marks=marks)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("name", list(_cases()))
def test_penalty_reaches_known_optimum(name):
    p = HS_PROBLEMS[name]
    res = optim.minimize(p.fun, p.x0, bounds=p.bounds, constraints=p.constraints(),
                         method="penalty")
    assert res.success, res.message
    assert p.f_error(res.fun) <= F_REL_TOL, (res.fun, p.f_star)
    assert p.maxcv(res.x) <= FEAS_TOL


def test_extended_interior_penalty_reaches_optimum():
    # HS43 (Rosen-Suzuki), inequalities only, f* = -44 at (0, 1, 2, -1)
    p = HS_PROBLEMS["hs043"]
    res = optim.minimize(p.fun, p.x0, constraints=p.constraints(), method="penalty",
                         options={"penalty_type": "interior"})
    assert res.success, res.message
    assert p.f_error(res.fun) <= F_REL_TOL
    assert p.maxcv(res.x) <= FEAS_TOL
    # r decreases from one subproblem to the next
    r = res.history_frame()["penalty"].to_numpy()
    assert np.all(np.diff(r) < 0)


def test_extended_penalty_is_twice_differentiable_at_the_transition():
    from optim.penalty import _ext_phi

    eps = 0.3
    c = np.array([eps - 1e-7, eps + 1e-7])
    val, der = _ext_phi(c, eps)
    assert val[0] == pytest.approx(val[1], rel=1e-6)
    assert der[0] == pytest.approx(der[1], rel=1e-5)
    # second derivative by differences of the derivative on each side: 2 / eps^3 on both
    h = 1e-5
    for side in (-1, 1):
        cc = np.array([eps + side * 2 * h, eps + side * 3 * h])
        _, d = _ext_phi(cc, eps)
        assert (d[1] - d[0]) / (side * h) == pytest.approx(2 / eps**3, rel=1e-3)


def test_penalty_options_are_checked():
    with pytest.raises(ValueError, match="unknown penalty_type 'inside'.*exterior, interior"):
        optim.minimize(lambda x: x @ x, [1.0, 1.0], method="penalty",
                       options={"penalty_type": "inside"})
    with pytest.raises(ValueError, match="unknown option.*'qp_solver'.*valid options"):
        optim.minimize(lambda x: x @ x, [1.0, 1.0], method="penalty",
                       options={"qp_solver": "osqp"})


def test_penalty_reports_infeasible_problem():
    cons = [{"type": "ineq", "fun": lambda x: 1.0 - x[0] ** 2 - x[1] ** 2},
            {"type": "ineq", "fun": lambda x: x[0] + x[1] - 3.0}]
    res = optim.minimize(lambda x: x[0] ** 2 + x[1], [0.5, 0.5], constraints=cons,
                         method="penalty")
    assert not res.success
    assert res.maxcv > 0.1


# -- failures are reported as failures (never success) -------------------------------------------


def _nan_below_half(x):
    # finite only for x >= 0.5: the minimum of x^2 there is at the edge of the NaN region
    return np.nan if x[0] < 0.5 else x[0] ** 2


def _nan_beyond_one(x):
    # (x - 3)^2 on [0, 2], NaN beyond x = 1: again no stationary point where it is finite
    return np.nan if x[0] > 1.0 else (x[0] - 3.0) ** 2


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("fun,x0,bounds", [(_nan_below_half, [2.0], None),
                                           (_nan_beyond_one, [0.5], [(0.0, 2.0)])])
def test_penalty_stopped_by_non_finite_values_is_no_success(fun, x0, bounds):
    # both once reported success (at x = 1.0, and at x = 0.5 with f = 6.25): the inner solve
    # stalls against the NaN region, where the objective's slope is 2 and -5, not 0
    res = optim.minimize(fun, x0, bounds=bounds, method="penalty")
    assert not res.success
    assert res.status == 6
    assert res.kkt["stationarity"] > 0.1
    assert "not finite" in res.message and "KKT" in res.message


def test_penalty_on_an_unbounded_problem_ends_with_a_message():
    # f = -x has no minimum: L-BFGS-B once followed it through 15,000 evaluations per
    # subproblem for 50 subproblems
    res = optim.minimize(lambda x: -x[0], [0.0], method="penalty")
    assert not res.success and res.status == 7
    assert res.nfev < 10_000  # seen within the first subproblem (was 50 x 15,000)
    assert "unbounded" in res.message


def test_penalty_maxfev_bounds_the_whole_run():
    # Rosenbrock from (-1.2, 1) needs a few hundred evaluations; 25 stop it early
    def rosen(x):
        return 100.0 * (x[1] - x[0] ** 2) ** 2 + (1.0 - x[0]) ** 2

    res = optim.minimize(rosen, [-1.2, 1.0], method="penalty", options={"maxfev": 25})
    assert not res.success and res.status == 8
    assert res.nfev <= 25 + 1  # the budget is checked before each evaluation of the penalty
    full = optim.minimize(rosen, [-1.2, 1.0], method="penalty")
    assert full.success and full.nfev > 25
    with pytest.raises(ValueError, match="maxfev"):
        optim.minimize(rosen, [-1.2, 1.0], method="penalty", options={"maxfev": 0})


@pytest.mark.parametrize("method", ["penalty", "sqp"])
def test_a_gradient_of_the_wrong_shape_is_an_input_error(method):
    # a 1-element jac on a 2-D problem once gave success (penalty) or a numpy traceback (SQP)
    with pytest.raises(optim.InputError, match=r"jac has shape \(1,\).*expected shape \(2,\)"):
        optim.minimize(lambda x: x @ x, [1.0, 2.0], jac=lambda x: np.array([2.0 * x[0]]),
                       method=method)
