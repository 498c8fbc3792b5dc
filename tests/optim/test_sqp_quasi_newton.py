"""What the SQP hands its quasi-Newton update, and the gradient it reports without one.

The damped BFGS matrix approximates the Hessian of the Lagrangian, so each update gets the step
``s = x_new - x`` and the change of the Lagrangian's gradient at fixed multipliers,
``y = grad L(x_new, lam) - grad L(x, lam)`` with ``grad L = g - J_E^T lam_E - J_I^T lam_I`` and
``lam`` the QP's multipliers of the step (Nocedal & Wright, 2nd ed., Eq. 18.13). Both are
recomputed here from analytic derivatives. When the run stops on the contraction estimate
(no gradient at the last point), ``jac`` is the quadratic model's gradient ``g + B d``, which by
the QP's optimality equals ``J^T lam + mu`` (docs/optim.md).
"""

import numpy as np
import pytest

import optim
import optim.sqp as sqpmod
from optim.hessian import DampedBFGS
from optim.testing import HS_PROBLEMS

# min (x0 - 2)^2 + (x1 - 1)^2 + x2^2 s.t. x2 - x0 x1 = 0 (eq), 1 - x0^2 - x1^2 >= 0 (ineq):
# both constraints nonlinear and active at the optimum, so both multipliers enter y


def _f(x):
    return (x[0] - 2.0) ** 2 + (x[1] - 1.0) ** 2 + x[2] ** 2


def _g(x):
    return np.array([2.0 * (x[0] - 2.0), 2.0 * (x[1] - 1.0), 2.0 * x[2]])


def _je(x):
    return np.array([[-x[1], -x[0], 1.0]])


def _ji(x):
    return np.array([[-2.0 * x[0], -2.0 * x[1], 0.0]])


CONS = [{"type": "eq", "fun": lambda x: x[2] - x[0] * x[1], "jac": _je},
        {"type": "ineq", "fun": lambda x: 1.0 - x[0] ** 2 - x[1] ** 2, "jac": _ji}]


def test_update_gets_the_step_and_the_lagrangian_gradient_change(monkeypatch):
    events = []
    orig_solve = sqpmod.solve_qp
    orig_update = DampedBFGS.update

    def solve(qp, solver):
        res, log = orig_solve(qp, solver)
        events.append(("qp", res))
        return res, log

    def update(self, s, y):
        events.append(("update", s.copy(), y.copy()))
        return orig_update(self, s, y)

    monkeypatch.setattr(sqpmod, "solve_qp", solve)
    monkeypatch.setattr(DampedBFGS, "update", update)
    res = optim.minimize(_f, [0.5, 0.5, 0.0], jac=_g, constraints=CONS,
                         options={"soc": False})
    assert res.success, res.message
    updates = [e for e in events if e[0] == "update"]
    assert len(updates) == res.nit >= 3
    # the iterates: x0, then x0 + s_1, x0 + s_1 + s_2, ... ending at the result
    x = np.array([0.5, 0.5, 0.0])
    lam = None
    for e in events:
        if e[0] == "qp":
            lam = (e[1].lam_eq, e[1].lam_in)
            continue
        _, s, y = e
        x_new = x + s
        le, li = lam

        def grad_l(z, le=le, li=li):
            return _g(z) - _je(z).T @ le - _ji(z).T @ li

        np.testing.assert_allclose(y, grad_l(x_new) - grad_l(x), rtol=1e-12, atol=1e-14)
        x = x_new
    np.testing.assert_allclose(x, res.x, rtol=0, atol=1e-15)
    # at least one update saw nonzero multipliers of each kind
    assert any(abs(e[1].lam_eq[0]) > 0.1 for e in events if e[0] == "qp")
    assert any(e[1].lam_in[0] > 0.1 for e in events if e[0] == "qp")


def test_reported_gradient_after_an_estimated_stop_is_the_models():
    # HS76 (Hock & Schittkowski 1981, problem 76), linear constraints: the optimum
    # x* = (3/11, 23/11, 0, 6/11) has c_1 = 5 - x0 - 2 x1 - x2 - x3 and the bound x2 >= 0 active.
    # grad f(x*) = (-5, -10, 14, -5) / 11 = lam_1 grad c_1 + mu_2 e_2 with
    # grad c_1 = (-1, -2, -1, -1): lam_1 = 5/11, mu_2 = 19/11 (by hand)
    p = HS_PROBLEMS["hs076"]
    res = optim.minimize(p.fun, p.x0, bounds=p.bounds, constraints=p.constraints())
    assert res.success and res.kkt["estimated"]
    np.testing.assert_allclose(res.multipliers["ineq"], [5 / 11, 0.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(res.multipliers["lower"], [0.0, 0.0, 19 / 11, 0.0], atol=1e-6)
    np.testing.assert_allclose(res.multipliers["upper"], 0.0, atol=0)
    np.testing.assert_allclose(res.jac, np.array([-5.0, -10.0, 14.0, -5.0]) / 11, atol=1e-6)
    # g + B d = J^T lam + mu exactly (to the QP's residual), the constraints being linear
    J = np.array([[-1.0, -2.0, -1.0, -1.0], [-3.0, -1.0, -2.0, 1.0], [0.0, 1.0, 4.0, 0.0]])
    model = J.T @ res.multipliers["ineq"] + res.multipliers["lower"] - res.multipliers["upper"]
    np.testing.assert_allclose(res.jac, model, rtol=0, atol=1e-10)
    # the last row is the returned point, with the estimate
    last = res.history[-1]
    assert last["kkt_estimated"] is True and np.isnan(last["step_norm"])
    assert last["fun"] == res.fun and last["nit"] == res.nit
    assert last["stationarity"] == res.kkt["stationarity"] <= 1e-8
    assert last["maxcv"] == res.maxcv and last["complementarity"] == res.kkt["complementarity"]
    assert last["step_length"] == 1.0 and last["nfev"] == res.nfev
    assert last["merit"] == pytest.approx(res.fun, rel=1e-12)  # feasible: merit is f
    # the step that led there was a full one, without correction
    assert res.history[-2]["step_length"] == 1.0 and res.history[-2]["soc"] is False
    assert p.f_error(res.fun) <= 1e-8


def test_estimated_stop_is_reported_to_the_callback_and_the_table(capsys):
    p = HS_PROBLEMS["hs076"]
    seen = []
    res = optim.minimize(p.fun, p.x0, bounds=p.bounds, constraints=p.constraints(),
                         callback=lambda x: seen.append(x.copy()), options={"disp": True})
    assert res.success and res.kkt["estimated"]
    # one call per step, the last with the returned point
    assert len(seen) == res.nit
    np.testing.assert_array_equal(seen[-1], res.x)
    rows = capsys.readouterr().out.splitlines()[1:]
    assert len(rows) == len(res.history)
    last = rows[-1].split()
    assert last[-1] == "estimated"
    assert int(last[0]) == res.nit and int(last[1]) == res.nfev
    assert float(last[3]) == pytest.approx(res.maxcv, rel=1e-2, abs=1e-300)
    assert float(last[4]) == pytest.approx(res.kkt["stationarity"], rel=1e-2)


def test_elastic_penalty_limit_scales_with_the_start_gradient():
    # x0 >= 2 and x0 <= 1 - x1^2 are inconsistent; f = (x0 - 3)^2 + x1^2 has grad f(0) = (-6, 0),
    # so rho starts at 100 * 6 and is capped at max_elastic_penalty * 6 = 6e4, where the
    # violation cannot fall any more: status 2
    cons = [{"type": "ineq", "fun": lambda x: x[0] - 2.0},
            {"type": "ineq", "fun": lambda x: 1.0 - x[0] - x[1] ** 2}]
    res = optim.minimize(lambda x: (x[0] - 3) ** 2 + x[1] ** 2, [0.0, 0.0], constraints=cons,
                         options={"max_elastic_penalty": 1e4})
    assert res.status == 2
    assert "elastic(rho=6.0e+02):" in res.history[0]["qp_log"]
    assert res.history[-1]["qp_log"].endswith("elastic(rho=6.0e+04):osqp:solved")
    assert all("e+05" not in h["qp_log"] for h in res.history)


@pytest.mark.parametrize("solver", ["osqp", "clarabel"])
def test_result_names_the_qp_solver(solver):
    res = optim.minimize(_f, [0.5, 0.5, 0.0], jac=_g, constraints=CONS,
                         options={"qp_solver": solver})
    assert res.success and res.qp_solver == solver
    assert res.history[0]["qp_solver"] == solver
