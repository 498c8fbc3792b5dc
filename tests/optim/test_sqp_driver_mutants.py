"""The SQP driver's control flow: weight raise, BFGS restarts and the estimated stop.

What the Hock-Schittkowski runs converge through whatever it does, checked on problems whose
course is worked out by hand:

* the raise of Powell's weights when the QP's answer is not a clear descent direction for the
  l1 merit function (Nocedal & Wright, 2nd ed., Eq. 18.36 with sigma = 1, rho = 0.5, as
  docs/optim.md "Globalisation" states), on a scripted QP answer whose multipliers are 0;
* the limit of three BFGS restarts after failed line searches (docs/optim.md, status table:
  "line search failed (after up to three BFGS restarts)");
* the estimated stop (docs/optim.md, "Stopping without the last gradient"): only after a
  full step that followed another full step, said so in the message, reported to the
  callback with the returned point and objective.
"""

import numpy as np
import pytest

import optim
import optim.sqp as sqpmod
from optim.hessian import DampedBFGS
from optim.qp import QPResult
from optim.result import STATUS_MESSAGES
from optim.testing import HS_PROBLEMS

# -- the raise of the merit weights (N&W Eq. 18.36) -----------------------------------------


def test_weights_are_raised_for_a_step_that_is_not_a_descent_direction(monkeypatch):
    # min 2 x0^2 s.t. x0 - 1 = 0, x1 - 1 >= 0 from (0, 0): g = (0, 0), B = I. The first QP's
    # answer is scripted as d = (0.5, 0.5) with zero multipliers, so Powell's weights stay 0
    # and the model's directional derivative D = g.d = 0 > -0.5e-3 d.B.d: the weights are
    # raised to (g.d + d.B.d / 2) / (red / 2), red the predicted fall of the l1 violation,
    # (|c_E| - |c_E + J_E d|) + (max(-c_I, 0) - max(-(c_I + J_I d), 0)) = 0.5 + 0.5 = 1,
    # so nu_E = nu_I = (0 + 0.25) / 0.5 = 0.5 (by hand), and D becomes
    # 0.5 (0.5 - 1) + 0.5 (0.5 - 1) = -0.5. phi(x0) = 0 + 0.5 + 0.5 = 1.
    # Unit step: x = (0.5, 0.5), phi = 2 (0.25) + 0.5 (0.5) + 0.5 (0.5) = 1 > 1 + 0.1 D = 0.95,
    # rejected; the quadratic interpolation gives -D / (2 (phi - phi0 - D)) = 0.5 / 1 = 0.5,
    # inside [0.1, 0.5]: x = (0.25, 0.25), phi = 0.125 + 0.375 + 0.375 = 0.875
    # <= 1 + 0.1 (0.5) (-0.5) = 0.975, accepted with merit 0.875.
    orig = sqpmod.solve_qp
    calls = []

    def scripted(qp, solver):
        calls.append(qp)
        if len(calls) == 1:
            np.testing.assert_array_equal(qp.g, [0.0, 0.0])
            np.testing.assert_array_equal(qp.H, np.eye(2))
            return QPResult(True, "solved", "scripted", np.array([0.5, 0.5]), np.zeros(1),
                            np.zeros(1), np.zeros(2), 0.0, 0.0), ["scripted:solved"]
        return orig(qp, solver)

    monkeypatch.setattr(sqpmod, "solve_qp", scripted)
    cons = [{"type": "eq", "fun": lambda x: x[0] - 1.0, "jac": lambda x: np.array([[1.0, 0.0]])},
            {"type": "ineq", "fun": lambda x: x[1] - 1.0,
             "jac": lambda x: np.array([[0.0, 1.0]])}]
    res = optim.minimize(lambda x: 2.0 * x[0] ** 2, [0.0, 0.0],
                         jac=lambda x: np.array([4.0 * x[0], 0.0]), constraints=cons,
                         options={"maxiter": 1})
    row = res.history[1]
    assert row["step_length"] == 0.5
    assert row["merit"] == pytest.approx(0.875, rel=1e-14)
    assert row["fun"] == pytest.approx(0.125, rel=1e-14)
    # the point reached: the second QP's constraint data are -c(0.25, 0.25)
    np.testing.assert_allclose(calls[1].b_eq, [0.75], rtol=1e-15)
    np.testing.assert_allclose(calls[1].b_in, [0.75], rtol=1e-15)


# -- the limit of three BFGS restarts -------------------------------------------------------


def test_line_search_failures_restart_bfgs_three_times_at_most(monkeypatch):
    # f = sqrt(1 + x^2), minimiser 0, curvature (1 + x^2)^(-3/2): from x = 1000 the secant
    # pairs see a curvature near 1e-9, so each quasi-Newton step overshoots far past 0 and,
    # with a single trial step (maxls = 1), is rejected, while the step -g of the restarted
    # matrix (|g| < 1) is accepted. Each failure after updates restarts the matrix, at most
    # three times; the fourth failure ends the run with status 3 (docs/optim.md, status table)
    resets = []
    orig = DampedBFGS.reset

    def counting(self):
        resets.append(self.updates)
        orig(self)

    monkeypatch.setattr(DampedBFGS, "reset", counting)
    res = optim.minimize(lambda x: np.sqrt(1.0 + x[0] ** 2), [1000.0],
                         jac=lambda x: x / np.sqrt(1.0 + x ** 2), options={"maxls": 1})
    assert res.status == 3 and not res.success
    assert res.message == STATUS_MESSAGES[3]
    assert len(resets) == 3
    assert all(u > 0 for u in resets)  # only a matrix that has been updated is restarted
    # one history row per QP solved: the start, one per step, one per retry after a restart
    assert len(res.history) == res.nit + 1 + 3
    # every accepted step was a unit step (maxls = 1) and lowered f
    assert all(h["step_length"] == 1.0 for h in res.history[1:])
    funs = [h["fun"] for h in res.history]
    assert all(b <= a for a, b in zip(funs, funs[1:], strict=False))


def test_the_same_problem_converges_with_the_default_line_search():
    res = optim.minimize(lambda x: np.sqrt(1.0 + x[0] ** 2), [1000.0],
                         jac=lambda x: x / np.sqrt(1.0 + x ** 2))
    assert res.success
    assert abs(res.x[0]) <= 1e-7  # the minimiser is 0, where f = 1
    assert res.fun == pytest.approx(1.0, abs=1e-14)


# -- the estimated stop ----------------------------------------------------------------------


def test_no_estimated_stop_after_the_first_step():
    # f = |x - a|^2 / 2 with B = I at the start: the first QP step d = a - x0 lands on a. From
    # x0 = a + (2e-7, -1e-7) the stationarity at x0 is 2e-7, above 10 tol = 1e-7 (so the
    # slack test cannot stop the run at x0) and below 30 tol, and the step is small: were the first step taken for the second of two full
    # steps, the contraction |d_1| / |d_0| would look tiny and the run would stop at a on an
    # estimate. The estimate needs a previous full step (docs/optim.md), so the run measures
    # the gradient at a instead and stops there, exactly (g = 0).
    a = np.array([1.0, -2.0])
    x0 = a + np.array([2e-7, -1e-7])
    res = optim.minimize(lambda x: 0.5 * (x - a) @ (x - a), x0, jac=lambda x: x - a,
                         options={"kkt_estimate": True})
    assert res.success and res.status == 0
    assert res.message == STATUS_MESSAGES[0]
    assert res.kkt["estimated"] is False
    assert not any(h.get("kkt_estimated") for h in res.history)
    assert res.nit == 1
    np.testing.assert_allclose(res.x, a, rtol=0, atol=1e-15)
    assert res.history[0]["stationarity"] == pytest.approx(2e-7, rel=1e-6)


def test_estimated_stop_message_and_callback(monkeypatch):
    # HS76 (Hock & Schittkowski 1981, problem 76; f* = -4.681818...), finite-difference
    # gradient: the run stops on the estimate (as in test_sqp_quasi_newton.py). The message is
    # the success message and says the stationarity was estimated (docs/optim.md); the
    # callback's last call has the returned point and its objective.
    p = HS_PROBLEMS["hs076"]
    seen = []

    def cb(intermediate_result):
        seen.append((intermediate_result.x.copy(), intermediate_result.fun))

    res = optim.minimize(p.fun, p.x0, bounds=p.bounds, constraints=p.constraints(),
                         callback=cb)
    assert res.success and res.kkt["estimated"]
    assert res.message == (STATUS_MESSAGES[0] + " Stationarity estimated from the contraction "
                           "of the last two steps (no gradient at the last point).")
    assert len(seen) == res.nit
    np.testing.assert_array_equal(seen[-1][0], res.x)
    assert seen[-1][1] == res.fun == p.fun(res.x)
    assert p.f_error(res.fun) <= 1e-8
    # the two steps the estimate rests on were full steps without correction (a row holds
    # the length of the step that led to it and whether the step from it was corrected)
    assert res.history[-1]["step_length"] == 1.0 and res.history[-2]["soc"] is False
    assert res.history[-2]["step_length"] == 1.0 and res.history[-3]["soc"] is False


@pytest.mark.parametrize("name", sorted(HS_PROBLEMS))
def test_estimated_stops_follow_two_full_steps(name):
    # wherever a run stops on the estimate, the step to the returned point and the one before
    # it were full QP steps: unit length, no second-order correction, not elastic
    p = HS_PROBLEMS[name]
    kw = {"bounds": p.bounds, "constraints": p.constraints()}
    res = optim.minimize(p.fun, p.x0, **kw)
    if not res.kkt["estimated"]:
        return
    h = res.history
    assert len(h) >= 3
    # a row holds the length of the step that led to it, and whether the QP at it was
    # elastic and the step from it corrected
    assert h[-1]["step_length"] == 1.0 and h[-2]["step_length"] == 1.0
    assert h[-2]["soc"] is False and h[-3]["soc"] is False
    assert not h[-2]["elastic"] and not h[-3]["elastic"]


def test_no_estimated_stop_after_a_damped_step():
    # f = 2 x^2 + x^4, minimiser 0, from x0 = 0.0028 with B = I: the QP step -g(x0) is about
    # -4 x0, four times too long for the curvature 4, so the unit step is rejected and the
    # line search takes about a quarter of it. The point reached has a stationarity of about
    # 2e-7 (left by the quartic term), between 10 tol and 30 tol, and the next step, a unit
    # one, is tiny against the damped one: the contraction would look excellent, but the step
    # before was not a full step (docs/optim.md), so no estimate is made; the gradient at the
    # next point is measured and the run stops there
    res = optim.minimize(lambda x: 2.0 * x[0] ** 2 + x[0] ** 4, [0.0028],
                         jac=lambda x: np.array([4.0 * x[0] + 4.0 * x[0] ** 3]),
                         options={"kkt_estimate": True})
    assert res.success and res.message == STATUS_MESSAGES[0]
    assert res.kkt["estimated"] is False
    h = res.history
    assert h[1]["step_length"] < 1.0  # the damped first step
    assert 1e-7 < h[1]["stationarity"] <= 3e-7
    assert res.nit == 2 and h[2]["step_length"] == 1.0
    assert abs(res.x[0]) <= 1e-9
