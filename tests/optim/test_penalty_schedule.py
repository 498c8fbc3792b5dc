"""The penalty method's options, schedule of ``r``, status codes, messages and history.

The schedule is the one docs/optim.md ("Penalty method (SUMT)") states: the first ``r`` is
``r0 max(1, |f(x0)|)``; the exterior ``r`` grows by ``growth`` when the violation did not fall
by 4x (always without multipliers) up to ``r_limit``; the interior ``r`` falls by ``growth``
down to ``1 / r_limit``. Statuses and messages are those of ``optim.result.STATUS_MESSAGES``
with the documented additions.
"""

import numpy as np
import pytest

import optim
from optim.penalty import PenaltyOptions, _Stop, disp_header
from optim.result import STATUS_MESSAGES

SUCCESS = ("Optimization terminated successfully (constraints satisfied, objective and "
           "multiplier estimates settled, scaled KKT conditions satisfied).")

# x >= 2 and x <= 1: infeasible; the least squared violation is at x = 1.5
INFEASIBLE = [{"type": "ineq", "fun": lambda x: x[0] - 2.0},
              {"type": "ineq", "fun": lambda x: 1.0 - x[0]}]


# -- options ------------------------------------------------------------------------------------


def test_default_and_limit_options_are_valid():
    PenaltyOptions().check()
    PenaltyOptions(maxiter=1, inner_maxiter=1, maxfev=1, growth=1.0000001, tol=1e-300,
                   ctol=1e-300, r0=1e-300, r_limit=1e-300, eps0=1e-300, inner_gtol=1e-300,
                   kkt_tol=1e-300, inner="bfgs-box", penalty_type="interior").check()
    PenaltyOptions(maxfev=None).check()


def test_unknown_inner_solver_lists_the_available_ones():
    with pytest.raises(ValueError, match=r"^unknown inner solver 'newton'; available: "
                                         r"L-BFGS-B, bfgs-box$"):
        PenaltyOptions(inner="newton").check()


def test_unknown_penalty_type_lists_the_available_ones():
    with pytest.raises(ValueError, match=r"^unknown penalty_type 'barrier'; available: "
                                         r"exterior, interior$"):
        PenaltyOptions(penalty_type="barrier").check()


@pytest.mark.parametrize("kw", [{"maxiter": 0}, {"inner_maxiter": 0}])
def test_iteration_limits_below_one_are_refused(kw):
    with pytest.raises(ValueError, match=r"^maxiter and inner_maxiter must be >= 1$"):
        PenaltyOptions(**kw).check()


def test_maxfev_below_one_is_refused():
    with pytest.raises(ValueError, match=r"^maxfev must be >= 1 or None, got 0$"):
        PenaltyOptions(maxfev=0).check()


@pytest.mark.parametrize("name", ["tol", "ctol", "r0", "r_limit", "eps0", "inner_gtol",
                                  "kkt_tol"])
@pytest.mark.parametrize("value", [0.0, -2.0])
def test_positive_options(name, value):
    with pytest.raises(ValueError, match=rf"^{name} must be > 0, got {value}$"):
        PenaltyOptions(**{name: value}).check()


@pytest.mark.parametrize("value", [1.0, 0.5])
def test_growth_must_exceed_one(value):
    with pytest.raises(ValueError, match=rf"^growth must be > 1, got {value}$"):
        PenaltyOptions(growth=value).check()


def test_disp_header_columns():
    # widths 4, 7, 17, 9, 9, 9, right-aligned
    assert disp_header("exterior") == (" nit    nfev           fun [f] maxcv [c] r [f/c^2] "
                                       "inner_nit")
    assert disp_header("interior") == (" nit    nfev           fun [f] maxcv [c]         r "
                                       "inner_nit")


def test_stop_carries_status_and_detail():
    stop = _Stop(8, "maxfev = 3 objective evaluations")
    assert stop.status == 8 and stop.detail == "maxfev = 3 objective evaluations"
    assert str(stop) == "maxfev = 3 objective evaluations"


def test_disp_rows_show_each_subproblem(capsys):
    cons = {"type": "eq", "fun": lambda x: x[0] + x[1] - 1.0}
    res = optim.minimize(lambda x: x[0] ** 2 + x[1] ** 2, [0.0, 0.0], constraints=cons,
                         method="penalty", options={"disp": True})
    out = capsys.readouterr().out.splitlines()
    assert out[0] == disp_header("exterior")
    rows = out[1:]
    assert len(rows) == len(res.history)
    for line, h in zip(rows, res.history, strict=True):
        cols = line.split()
        assert int(cols[0]) == h["nit"] and int(cols[1]) == h["nfev"]
        assert float(cols[2]) == pytest.approx(h["fun"], rel=1e-9)
        assert float(cols[4]) == pytest.approx(h["penalty"], rel=1e-2)
        assert int(cols[5]) == h["inner_nit"]
    assert rows[0].startswith("   1 ")


# -- schedule -----------------------------------------------------------------------------------


def test_first_penalty_scales_with_the_start_objective():
    # f(x0) = (0 - 3)^2 = 9: r = 10 * 9; with |f(x0)| < 1 it is r0 itself
    cons = {"type": "ineq", "fun": lambda x: 1.0 - x[0]}
    res = optim.minimize(lambda x: (x[0] - 3.0) ** 2, [0.0], constraints=cons, method="penalty")
    assert res.history[0]["penalty"] == 90.0
    res = optim.minimize(lambda x: (x[0] - 0.5) ** 2, [0.0], constraints=cons, method="penalty",
                         options={"r0": 3.0})
    assert res.history[0]["penalty"] == 3.0


def test_exterior_penalty_grows_to_its_limit_and_reports_infeasibility():
    # f = x^2 from 0, f(x0) = 0: r = 10, 100, 1000 = r_limit, then status 2 (violated)
    res = optim.minimize(lambda x: x[0] ** 2, [0.0], constraints=INFEASIBLE, method="penalty",
                         options={"r_limit": 1e3})
    assert [h["penalty"] for h in res.history] == [10.0, 100.0, 1000.0]
    assert res.status == 2 and not res.success
    assert res.message == STATUS_MESSAGES[2]
    assert res.x[0] == pytest.approx(1.5, abs=0.01)
    # the cap: 10 * 30 = 300 > r_limit = 200 is cut to 200
    res = optim.minimize(lambda x: x[0] ** 2, [0.0], constraints=INFEASIBLE, method="penalty",
                         options={"r_limit": 200.0, "growth": 30.0})
    assert [h["penalty"] for h in res.history] == [10.0, 200.0]
    assert res.status == 2


@pytest.mark.parametrize("fun,cons,x0,viol0,x_star", [
    # min x0^2 + x1^2 s.t. x0 + x1 = 1 from (0, 0) (violated by 1): with r = 10 the multiplier
    # iteration cuts the violation 11x per subproblem, r is never raised; x* = (1/2, 1/2)
    (lambda x: x[0] ** 2 + x[1] ** 2, {"type": "eq", "fun": lambda x: x[0] + x[1] - 1.0},
     [0.0, 0.0], 1.0, [0.5, 0.5]),
    # 10 (x0^2 + x1^2), same constraint: the first subproblem's minimiser is (1/4, 1/4), the
    # violation only halves (0.5 > 0.25 * 1), so r is raised to 100
    (lambda x: 10.0 * (x[0] ** 2 + x[1] ** 2), {"type": "eq", "fun": lambda x: x[0] + x[1] - 1.0},
     [0.0, 0.0], 1.0, [0.5, 0.5]),
    # (x0 - 2)^2 + (x1 - 1)^2 s.t. x0 + x1 <= 1 from the feasible (0, 0): the first
    # subproblem's point violates the constraint, more than 0.25 * 0, so r is raised;
    # x* = (1, 0)
    (lambda x: (x[0] - 2) ** 2 + (x[1] - 1) ** 2,
     {"type": "ineq", "fun": lambda x: 1.0 - x[0] - x[1]}, [0.0, 0.0], 0.0, [1.0, 0.0]),
])
def test_exterior_penalty_raised_only_when_the_violation_falls_slowly(fun, cons, x0, viol0,
                                                                      x_star):
    res = optim.minimize(fun, x0, constraints=cons, method="penalty")
    assert res.success, res.message
    np.testing.assert_allclose(res.x, x_star, atol=1e-6)
    viol = [viol0] + [h["maxcv"] for h in res.history]
    rs = [h["penalty"] for h in res.history]
    for k in range(1, len(rs)):
        raise_ = viol[k] > 0.25 * viol[k - 1] and viol[k] > 1e-8
        assert rs[k] == (10.0 * rs[k - 1] if raise_ else rs[k - 1]), (k, viol, rs)


def test_exterior_penalty_raise_seen():
    # the second case above: r = 10, then 100
    res = optim.minimize(lambda x: 10.0 * (x[0] ** 2 + x[1] ** 2), [0.0, 0.0],
                         constraints={"type": "eq", "fun": lambda x: x[0] + x[1] - 1.0},
                         method="penalty")
    assert [h["penalty"] for h in res.history][:2] == [10.0, 100.0]
    assert res.history[0]["maxcv"] == pytest.approx(0.5, rel=1e-6)
    # grad f = 20 x* = lambda (1, 1): lambda* = 10
    assert res.multipliers["eq"][0] == pytest.approx(10.0, rel=1e-6)


def test_exterior_limit_reached_feasible_is_an_iteration_limit():
    # min (x - 3)^2 s.t. x <= 5 from 0: the first subproblem ends at x = 3, feasible but not
    # yet settled (x moved by 3); r_limit = r0 max(1, f(x0)) = 90 is reached at once: status 1
    cons = {"type": "ineq", "fun": lambda x: 5.0 - x[0]}
    res = optim.minimize(lambda x: (x[0] - 3.0) ** 2, [0.0], constraints=cons, method="penalty",
                         options={"r_limit": 90.0, "multipliers": False})
    assert res.history[0]["penalty"] == 90.0
    assert res.status == 1 and len(res.history) == 1
    assert res.maxcv == 0.0
    assert res.message.startswith(STATUS_MESSAGES[1] + " Last inner solve: ")
    assert "violates" not in res.message


def test_interior_penalty_falls_to_its_limit():
    # f(x0) = 9: r = 90, 9, 0.9, 0.09 <= 1 / r_limit = 0.1: iteration limit
    cons = {"type": "ineq", "fun": lambda x: 1.0 - x[0]}
    res = optim.minimize(lambda x: (x[0] - 3.0) ** 2, [0.0], constraints=cons, method="penalty",
                         options={"penalty_type": "interior", "r_limit": 10.0})
    assert [h["penalty"] for h in res.history] == pytest.approx([90.0, 9.0, 0.9, 0.09],
                                                                rel=1e-15)
    assert res.status == 1
    assert res.penalty_type == "interior"


def test_interior_penalty_stops_at_its_limit_exactly():
    # min (x - 1)^2 s.t. x <= 0.5 from 0, f(x0) = 1: r = 10, 1, 0.1, 0.01 = 1 / r_limit (exact
    # in binary arithmetic as computed), the last subproblem allowed
    cons = {"type": "ineq", "fun": lambda x: 0.5 - x[0]}
    res = optim.minimize(lambda x: (x[0] - 1.0) ** 2, [0.0], constraints=cons, method="penalty",
                         options={"penalty_type": "interior", "r_limit": 100.0})
    assert [h["penalty"] for h in res.history] == [10.0, 1.0, 0.1, 0.01]
    assert res.status == 1


def test_interior_penalty_converges_on_the_relative_change_of_f():
    # min (x - 3)^2 + x s.t. x <= 1: x* = 1, f* = 5; the interior bias shrinks like sqrt(r)
    cons = {"type": "ineq", "fun": lambda x: 1.0 - x[0]}
    res = optim.minimize(lambda x: (x[0] - 3.0) ** 2 + x[0], [0.0], constraints=cons,
                         method="penalty", options={"penalty_type": "interior"})
    assert res.success, res.message
    assert res.message == SUCCESS
    fs = [h["fun"] for h in res.history]
    # stopped at the first relative change <= INTERIOR_FTOL = 1e-6, not before
    changes = [abs(b - a) / max(1.0, abs(b)) for a, b in zip(fs, fs[1:], strict=False)]
    assert changes[-1] <= 1e-6 and all(c > 1e-6 for c in changes[:-1])
    assert res.fun == pytest.approx(5.0, rel=1e-5)


# -- statuses and messages --------------------------------------------------------------------


def test_success_fields():
    cons = {"type": "ineq", "fun": lambda x: 1.0 - x[0] - x[1]}
    res = optim.minimize(lambda x: (x[0] - 2) ** 2 + (x[1] - 1) ** 2, [0.0, 0.0],
                         constraints=cons, method="penalty")
    # x* = (1, 0), grad f = (-2, -2) = -lambda (1, 1): lambda* = 2
    assert res.success and res.status == 0 and res.message == SUCCESS
    np.testing.assert_allclose(res.x, [1.0, 0.0], atol=1e-6)
    assert res.multipliers["ineq"][0] == pytest.approx(2.0, abs=1e-5)
    assert res.kkt["stationarity"] <= 1e-4 and res.kkt["complementarity"] <= 1e-4
    assert res.method == "penalty" and res.penalty_type == "exterior"
    assert res.nit == len(res.history)
    assert res.fun == res.history[-1]["fun"]
    assert res.maxcv == res.history[-1]["maxcv"] <= 1e-8
    h = res.history[0]
    assert h["nit"] == 1 and h["inner_success"] is True and h["inner_nit"] >= 1
    assert isinstance(h["inner_message"], str) and h["nfev"] > 1


def test_iteration_limit_message_names_the_inner_solve_and_the_violation():
    cons = {"type": "ineq", "fun": lambda x: 1.0 - x[0]}
    res = optim.minimize(lambda x: (x[0] - 3.0) ** 2, [0.0], constraints=cons, method="penalty",
                         options={"maxiter": 2})
    assert res.status == 1 and res.nit == 2
    inner = res.history[-1]["inner_message"]
    assert res.maxcv > 1e-8
    assert res.message == (f"{STATUS_MESSAGES[1]} Last inner solve: {inner} The last iterate "
                           f"violates the constraints by {res.maxcv:.3g}.")
    assert np.isnan(res.kkt["stationarity"]) and np.isnan(res.kkt["complementarity"])


def test_unbounded_message_names_the_point():
    res = optim.minimize(lambda x: -x[0], [0.0], method="penalty")
    assert res.status == 7
    assert res.message.startswith(STATUS_MESSAGES[7] + " f = ")
    assert " at max |x_i| = " in res.message and res.message.endswith(".")


def test_maxfev_message():
    res = optim.minimize(lambda x: (x[0] - 1) ** 2 + (x[1] - x[0] ** 2) ** 2, [-1.2, 1.0],
                         method="penalty", options={"maxfev": 7})
    assert res.status == 8
    assert res.message == STATUS_MESSAGES[8] + " maxfev = 7 objective evaluations."
    assert res.nfev == 7
    # stopped inside the first subproblem: the result is the start, f(x0) = 2.2^2 + 0.44^2
    assert res.nit == 0 and res.history == []
    np.testing.assert_array_equal(res.x, [-1.2, 1.0])
    assert res.fun == pytest.approx(2.2**2 + 0.44**2, rel=1e-14)


def test_callback_stops_after_a_subproblem():
    seen = []

    def cb(intermediate_result):
        seen.append(dict(intermediate_result.last_iteration))
        raise StopIteration

    cons = {"type": "eq", "fun": lambda x: x[0] + x[1] - 1.0}
    res = optim.minimize(lambda x: x[0] ** 2 + x[1] ** 2, [0.0, 0.0], constraints=cons,
                         method="penalty", callback=cb)
    assert res.status == 5 and res.message == STATUS_MESSAGES[5]
    assert res.nit == 1 and len(seen) == 1
    assert seen[0]["nit"] == 1 and seen[0]["penalty"] == 10.0


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("inner", ["L-BFGS-B", "bfgs-box"])
def test_non_finite_objective_at_the_result_is_status_6(inner, monkeypatch):
    # finite below x = 1, NaN from there on: the inner solve keeps stepping back from the NaN
    # region, the result stays finite and the run is no success; the message counts the
    # penalty evaluations at a point where the objective was NaN (each answered with HUGE;
    # the box SQP, handed NaN gradients from the differences there, also tries x = NaN)
    import optim.penalty as pmod

    nan_points = []
    orig = pmod._inner_solve

    def spy(pen, x, bounds, nlp, opts):
        def recorded(z):
            out = pen(z)
            if out[0] == pmod.HUGE:
                assert not z[0] < 1.0  # only where the objective is NaN
                nan_points.append(float(z[0]))
            return out

        return orig(recorded, x, bounds, nlp, opts)

    monkeypatch.setattr(pmod, "_inner_solve", spy)
    res = optim.minimize(lambda x: (x[0] - 2.0) ** 2 if x[0] < 1.0 else np.nan, [0.5],
                         method="penalty", options={"inner": inner})
    assert not res.success and res.status == 6
    assert np.isfinite(res.fun)
    assert nan_points
    assert res.message.endswith(f"The objective or constraints were not finite at "
                                f"{len(nan_points)} of the points tried.")


def test_fallback_inner_solve_when_lbfgsb_fails_at_once():
    # a gradient of the wrong sign: L-BFGS-B's first line search fails at once, the box SQP
    # takes over (and fails too, with its own message); the start point is not a KKT point
    res = optim.minimize(lambda x: x[0] ** 2, [1.0], jac=lambda x: np.array([-2.0 * x[0]]),
                         method="penalty")
    assert res.status == 6 and not res.success
    assert res.history[0]["inner_message"] == STATUS_MESSAGES[3]
    assert res.history[0]["inner_success"] is False
    assert "not a KKT point" in res.message
    assert res.kkt["stationarity"] == pytest.approx(1.0)


def test_bfgs_box_inner_solver():
    # HS21: min 0.01 x0^2 + x1^2 - 100 s.t. 10 x0 - x1 >= 10, 2 <= x0 <= 50, -50 <= x1 <= 50;
    # f* = -99.96 at (2, 0) (Hock & Schittkowski 1981, problem 21)
    cons = {"type": "ineq", "fun": lambda x: 10 * x[0] - x[1] - 10}
    res = optim.minimize(lambda x: 0.01 * x[0] ** 2 + x[1] ** 2 - 100, [-1.0, -1.0],
                         bounds=[(2, 50), (-50, 50)], constraints=cons, method="penalty",
                         options={"inner": "bfgs-box"})
    assert res.success, res.message
    assert res.fun == pytest.approx(-99.96, rel=1e-6)
    assert all(h["inner_nit"] <= 200 for h in res.history)
    # the box SQP converged in every subproblem, with its own success message
    assert all(h["inner_success"] for h in res.history)
    assert all(h["inner_message"] == STATUS_MESSAGES[0] for h in res.history)


@pytest.mark.parametrize("inner", ["L-BFGS-B", "bfgs-box"])
def test_inner_iterations_are_bounded(inner):
    res = optim.minimize(lambda x: 100 * (x[1] - x[0] ** 2) ** 2 + (1 - x[0]) ** 2, [-1.2, 1.0],
                         method="penalty", options={"inner": inner, "inner_maxiter": 3,
                                                    "maxiter": 2})
    assert all(h["inner_nit"] <= 3 for h in res.history)
    assert not res.success


def test_lbfgsb_is_the_default_inner_solver_with_the_options_given(monkeypatch):
    import optim.penalty as pmod

    seen = []
    orig = pmod.scipy.optimize.minimize

    def spy(*args, **kw):
        seen.append(kw)
        return orig(*args, **kw)

    monkeypatch.setattr(pmod.scipy.optimize, "minimize", spy)
    cons = {"type": "eq", "fun": lambda x: x[0] + x[1] - 1.0}
    res = optim.minimize(lambda x: x[0] ** 2 + x[1] ** 2, [0.0, 0.0], constraints=cons,
                         method="penalty", options={"inner_maxiter": 77, "inner_gtol": 3e-9})
    assert res.success
    assert len(seen) == res.nit
    for kw in seen:
        assert kw["method"] == "L-BFGS-B" and kw["jac"] is True
        assert kw["options"]["maxiter"] == 77 and kw["options"]["gtol"] == 3e-9
        assert kw["bounds"] == [(-np.inf, np.inf)] * 2


def test_abnormal_end_after_progress_is_kept():
    # the interior run below ends its subproblems with L-BFGS-B's "ABNORMAL" line-search stop
    # after some iterations (the precision limit): that result is kept, not handed to the
    # box SQP, whose messages differ
    cons = {"type": "ineq", "fun": lambda x: 1.0 - x[0]}
    res = optim.minimize(lambda x: (x[0] - 3.0) ** 2, [0.0], constraints=cons, method="penalty",
                         options={"penalty_type": "interior", "r_limit": 10.0})
    abnormal = [h for h in res.history if h["inner_message"].startswith("ABNORMAL")]
    assert abnormal and all(h["inner_nit"] > 0 for h in abnormal)


@pytest.mark.parametrize("inner_maxiter,cap", [(3, 3), (500, 200)])
def test_box_sqp_inner_solver_settings(monkeypatch, inner_maxiter, cap):
    # the box SQP runs at most min(inner_maxiter, 200) iterations to the stationarity
    # 10 inner_gtol (scaled, as the SQP measures it)
    import optim.sqp as sqpmod

    seen = []
    orig = sqpmod.minimize_sqp

    def spy(nlp, opts, callback=None):
        seen.append(opts)
        return orig(nlp, opts, callback)

    monkeypatch.setattr(sqpmod, "minimize_sqp", spy)
    cons = {"type": "eq", "fun": lambda x: x[0] + x[1] - 1.0}
    optim.minimize(lambda x: x[0] ** 2 + x[1] ** 2, [0.0, 0.0], constraints=cons,
                   method="penalty", options={"inner": "bfgs-box", "inner_gtol": 1e-7,
                                              "inner_maxiter": inner_maxiter, "maxiter": 2})
    assert seen
    for opts in seen:
        assert opts.maxiter == cap
        assert opts.tol == pytest.approx(1e-6, rel=1e-15)


def test_constraint_evaluations_are_not_repeated_inside_the_penalty_function(monkeypatch):
    # finite-difference constraint Jacobian: inside one penalty evaluation the constraint value
    # at z serves both the penalty and the differences, so the constraint is called at z once
    # per penalty evaluation there. Beyond those calls only the start (sizing the problem, then
    # the method), each subproblem's solution (once more by the method) and the final point
    # (the KKT check) are evaluated again
    from collections import Counter

    import optim.penalty as pmod

    pen_points = []
    orig = pmod._inner_solve

    def spy(pen, x, bounds, nlp, opts):
        def recorded(z):
            pen_points.append(z.tobytes())
            return pen(z)

        return orig(recorded, x, bounds, nlp, opts)

    monkeypatch.setattr(pmod, "_inner_solve", spy)
    seen = []

    def con(x):
        seen.append(x.tobytes())
        return x[0] + x[1] - 1.0

    res = optim.minimize(lambda x: x[0] ** 2 + x[1] ** 2, [0.0, 0.0],
                         constraints={"type": "eq", "fun": con}, method="penalty")
    assert res.success
    calls, pens = Counter(seen), Counter(pen_points)
    excess = sum(calls[z] - pens[z] for z in pens)
    assert len(pen_points) > 3 * (res.nit + 3)
    assert 0 <= excess <= res.nit + 3
