"""The penalty driver's stopping rule and its end on a failed objective.

The exterior method with multipliers stops at the first subproblem whose point is feasible to
``ctol``, whose objective or point has settled (relative change at most ``tol``, against
``max(1, |f|)`` and ``max(1, max |x_i|)``) and whose multiplier estimates have settled
(relative change at most ``LAMBDA_TOL = 1e-5``, against ``max(1, max |lambda_i|)``)
(PenaltyOptions, docs/optim.md "Penalty method (SUMT)", status 0). The rule is recomputed here
from the points handed to the callback and the multiplier estimates each subproblem carries
(the defaults of the penalty function handed to the inner solver), so no verdict of the method
itself is used. A run whose objective turns non-finite at an inner solve's end point ends with
status 6 (docs/optim.md, status table).
"""

import numpy as np
import pytest

import optim
import optim.penalty as pmod
from optim.result import STATUS_MESSAGES


def _record(monkeypatch, fun, x0, constraints, **options):
    lams = []
    orig = pmod._inner_solve

    def spy(pen, x, bounds, nlp, opts):
        _r, _eps, lam_e, lam_i = pen.__defaults__
        lams.append(np.concatenate([lam_e, lam_i]))
        return orig(pen, x, bounds, nlp, opts)

    monkeypatch.setattr(pmod, "_inner_solve", spy)
    points = []

    def cb(intermediate_result):
        points.append((intermediate_result.x.copy(), intermediate_result.fun,
                       intermediate_result.last_iteration["maxcv"]))

    res = optim.minimize(fun, x0, method="penalty", constraints=constraints, callback=cb,
                         options=options)
    return res, points, lams


def _first_settled(res, points, lams, x0, tol, ctol):
    """Index (1-based) of the first subproblem that meets the stopping rule, recomputed."""
    # the callback is not called at the subproblem that ends the run: its point is res.x,
    # and the multipliers it leaves are the result's
    xs = [np.asarray(x0, float)] + [p[0] for p in points] + [res.x]
    fs = [np.inf] + [p[1] for p in points] + [res.fun]
    viols = [p[2] for p in points] + [res.maxcv]
    lams = [*lams, np.concatenate([res.multipliers["eq"], res.multipliers["ineq"]])]
    assert len(lams) == len(xs)
    for k in range(1, len(xs)):
        x_change = np.max(np.abs(xs[k] - xs[k - 1])) / max(1.0, np.max(np.abs(xs[k])))
        f_change = abs(fs[k] - fs[k - 1]) / max(1.0, abs(fs[k]))
        lam_change = np.max(np.abs(lams[k] - lams[k - 1])) / max(1.0, np.max(np.abs(lams[k])))
        if viols[k - 1] <= ctol and (f_change <= tol or x_change <= tol) and lam_change <= 1e-5:
            return k
    return None


def test_stop_on_a_settled_point_far_from_the_origin(monkeypatch):
    # min (x0 - 1003)^2 + (x1 - 998)^2 s.t. x0 + x1 = 2000: x* = (1002.5, 997.5), f* = 0.5,
    # lambda* = -1 (by hand: 2 (x - a) = lambda (1, 1)). The point is near 1000 in size, so
    # its relative change is a thousandth of its absolute one: the run stops where the
    # relative change of x falls below tol, before that of f does
    res, points, lams = _record(monkeypatch, lambda x: (x[0] - 1003.0) ** 2 + (x[1] - 998.0) ** 2,
                                [1000.0, 1000.5],
                                {"type": "eq", "fun": lambda x: x[0] + x[1] - 2000.0})
    assert res.success and res.status == 0
    np.testing.assert_allclose(res.x, [1002.5, 997.5], rtol=0, atol=1e-6)
    assert res.fun == pytest.approx(0.5, abs=1e-6)
    np.testing.assert_allclose(res.multipliers["eq"], [-1.0], atol=1e-4)
    assert res.nit == _first_settled(res, points, lams, [1000.0, 1000.5], 1e-8, 1e-8)
    # at the subproblem that stops, f has not settled by itself: the relative change of x did it
    assert abs(res.fun - points[-1][1]) / max(1.0, abs(res.fun)) > 1e-8


def test_stop_waits_for_the_multipliers_to_settle(monkeypatch):
    # min x0^2 + 2 x1^2 s.t. x0 + x1 = 1, x0 >= 0.8: x* = (0.8, 0.2), lambda_E = 0.8,
    # lambda_I = 0.8 (by hand: grad f = (1.6, 0.8) = lambda_E (1, 1) + lambda_I (1, 0)).
    # With tol = ctol = 1e-6 and a small first penalty (r = 12.5, f(x0) = 0.17 < 1) the
    # multiplier estimates are the last to settle, their relative change (against
    # max(1, |lambda|) = 1) falling by about a factor 10 per subproblem: the run stops at the
    # first subproblem where it is at most 1e-5
    cons = [{"type": "eq", "fun": lambda x: x[0] + x[1] - 1.0},
            {"type": "ineq", "fun": lambda x: x[0] - 0.8}]
    res, points, lams = _record(monkeypatch, lambda x: x[0] ** 2 + 2.0 * x[1] ** 2, [0.3, 0.2],
                                cons, r0=12.5, tol=1e-6, ctol=1e-6)
    assert res.success and res.status == 0
    np.testing.assert_allclose(res.x, [0.8, 0.2], rtol=0, atol=1e-5)
    np.testing.assert_allclose(res.multipliers["eq"], [0.8], atol=1e-4)
    np.testing.assert_allclose(res.multipliers["ineq"], [0.8], atol=1e-4)
    assert res.history[0]["penalty"] == 12.5
    assert res.nit == _first_settled(res, points, lams, [0.3, 0.2], 1e-6, 1e-6)


def test_objective_failing_at_an_inner_end_point_ends_with_status_6(monkeypatch):
    # an objective that breaks down (NaN, as an analysis code that fails) as soon as the
    # first inner solve has returned: the value at the point it returned is NaN, and the
    # method cannot go on from there; it reports the failure of the inner minimisation
    broken = []
    orig = pmod._inner_solve

    def spy(pen, x, bounds, nlp, opts):
        res = orig(pen, x, bounds, nlp, opts)
        broken.append(True)
        return res

    monkeypatch.setattr(pmod, "_inner_solve", spy)

    def fun(x):
        return np.nan if broken else (x[0] - 2.0) ** 2

    res = optim.minimize(fun, [0.0], jac=lambda x: np.array([2.0 * (x[0] - 2.0)]),
                         method="penalty", constraints={"type": "ineq", "fun": lambda x: x[0]})
    assert res.status == 6 and not res.success
    assert res.message.startswith(STATUS_MESSAGES[6] + " Last inner solve: ")
    assert np.isnan(res.fun)
    assert res.nit == 1 and len(res.history) == 1 and len(broken) == 1


def test_an_abnormal_end_after_an_iteration_keeps_lbfgsb_result():
    # f = |x + 0.5| + 0.05 x^2, minimiser -0.5 at the kink (the slopes beside it are
    # -1.05 and 0.95). From 0.5 L-BFGS-B's first iteration reaches the kink's neighbourhood
    # and its next line search, against the kink, ends abnormally. The fall-back to the box
    # SQP is only for a line search that ends abnormally at once (docs/optim.md, "Penalty
    # method (SUMT)"), so the first subproblem keeps L-BFGS-B's answer and message. The kink
    # is no smooth KKT point: the gradient given there, sign(0) + 0.1 (-0.5) = -0.05, is far
    # above kkt_tol = 1e-4, and the run ends with status 6 (docs/optim.md, status table)
    res = optim.minimize(lambda x: abs(x[0] + 0.5) + 0.05 * x[0] ** 2, [0.5],
                         jac=lambda x: np.array([np.sign(x[0] + 0.5) + 0.1 * x[0]]),
                         method="penalty")
    first = res.history[0]
    assert first["inner_nit"] == 1
    assert "ABNORMAL" in first["inner_message"] and first["inner_success"] is False
    np.testing.assert_allclose(res.x, [-0.5], rtol=0, atol=1e-6)
    assert res.status == 6 and not res.success
