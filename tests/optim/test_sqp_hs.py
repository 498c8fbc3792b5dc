"""SQP on the Hock-Schittkowski problems, through both QP back-ends.

Acceptance: the known optimum f* (closed form or printed in Hock & Schittkowski 1981) to 1e-8
relative (absolute near f* = 0) wherever success is claimed, and every constraint and bound
satisfied to 1e-7.
"""

import numpy as np
import pytest

import optim
from optim.testing import HS_PROBLEMS

F_REL_TOL = 1e-8
FEAS_TOL = 1e-7


def test_collection_covers_the_required_kinds():
    probs = list(HS_PROBLEMS.values())
    assert len(probs) >= 20
    assert all(2 <= p.n <= 15 for p in probs)
    for kind in ("eq", "ineq", "bounds"):
        assert sum(kind in p.kinds for p in probs) >= 5, kind


@pytest.mark.parametrize("name", sorted(HS_PROBLEMS))
def test_known_minimiser_matches_known_value(name):
    # guards the transcription: the printed x* must give the printed f* and be feasible
    p = HS_PROBLEMS[name]
    if p.x_star is None:
        pytest.skip("no minimiser given")
    assert p.f_error(p.fun(p.x_star)) < 3e-5
    assert p.maxcv(p.x_star) < 2e-5


@pytest.mark.parametrize("qp_solver", ["osqp", "clarabel"])
@pytest.mark.parametrize("name", sorted(HS_PROBLEMS))
def test_sqp_reaches_known_optimum(name, qp_solver):
    p = HS_PROBLEMS[name]
    res = optim.minimize(p.fun, p.x0, bounds=p.bounds, constraints=p.constraints(),
                         method="sqp", options={"qp_solver": qp_solver})
    assert res.success, res.message
    assert res.status == 0
    assert p.f_error(res.fun) <= F_REL_TOL, (res.fun, p.f_star)
    assert p.maxcv(res.x) <= FEAS_TOL
    assert abs(res.fun - p.fun(res.x)) <= 1e-12 * max(1.0, abs(res.fun))
    assert res.maxcv == pytest.approx(res.maxcv)  # present and a number
    # documented test: stationarity <= tol (1e-8), or <= 10 tol with a negligible predicted change
    assert np.isfinite(res.kkt_residual()) and res.kkt_residual() <= 1e-7


@pytest.mark.parametrize("name", sorted(HS_PROBLEMS))
def test_sqp_with_central_differences(name):
    p = HS_PROBLEMS[name]
    res = optim.minimize(p.fun, p.x0, bounds=p.bounds, constraints=p.constraints(),
                         options={"qp_solver": "clarabel", "finite_diff": "central"})
    assert res.success, res.message
    assert p.f_error(res.fun) <= F_REL_TOL
    assert p.maxcv(res.x) <= FEAS_TOL


def test_second_order_correction_overcomes_maratos_effect():
    # Nocedal & Wright (2nd ed.), Example 15.4: min 2 (x1^2 + x2^2 - 1) - x1 on the unit circle,
    # x* = (1, 0), lambda* = 3/2; from (cos t, sin t) the exact-Hessian SQP step raises the
    # merit function. Hessian of the Lagrangian f - v c: (4 - 2 v) I.
    t = 0.1
    kw = dict(jac=lambda x: np.array([4 * x[0] - 1, 4 * x[1]]),
              constraints={"type": "eq", "fun": lambda x: x @ x - 1, "jac": lambda x: 2 * x})
    hess = lambda x, v: (4 - 2 * v[0][0]) * np.eye(2)  # noqa: E731

    def f(x):
        return 2 * (x @ x - 1) - x[0]

    with_soc = optim.minimize(f, [np.cos(t), np.sin(t)], options={"hessian": hess}, **kw)
    without = optim.minimize(f, [np.cos(t), np.sin(t)], options={"hessian": hess, "soc": False},
                             **kw)
    for res in (with_soc, without):
        assert res.success
        np.testing.assert_allclose(res.x, [1.0, 0.0], atol=1e-8)
    assert with_soc.multipliers["eq"][0] == pytest.approx(1.5, abs=1e-7)
    assert any(h.get("soc") for h in with_soc.history)
    # with the correction every step is a unit step; without it the line search cuts them
    assert all(h["step_length"] == 1.0 for h in with_soc.history[1:])
    assert min(h["step_length"] for h in without.history[1:]) < 0.5
    assert with_soc.nit < without.nit
