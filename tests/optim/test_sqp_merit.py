"""The SQP's l1 merit function along a run, recomputed by hand from each QP.

Powell's weights (Powell 1978; docs/optim.md, "Globalisation") start at 0 and are updated
after each QP as ``nu = max(|lam|, (nu + |lam|) / 2)``; the merit of the point a step leads to
is ``f + nu_E . |c_E| + nu_I . max(-c_I, 0)`` and every accepted step satisfies the Armijo
condition ``phi(x + alpha d) <= phi(x) + 0.1 alpha D`` with the model's directional derivative
``D = g.d + nu_E . (|c_E + J_E d| - |c_E|) + nu_I . (max(-(c_I + J_I d), 0) - max(-c_I, 0))``
(Nocedal & Wright, 2nd ed., Eq. 18.29). The QPs (their data and answers) are recorded as the
run makes them; the objective and constraint values come from the QP data, so no part of the
check is taken from the merit the run reports.
"""

import numpy as np
import pytest

import optim
import optim.sqp as sqpmod


def _f(x):
    return (x[0] - 2.0) ** 2 + (x[1] - 1.0) ** 2 + x[2] ** 2


def _g(x):
    return np.array([2.0 * (x[0] - 2.0), 2.0 * (x[1] - 1.0), 2.0 * x[2]])


CONS = [{"type": "eq", "fun": lambda x: x[2] - x[0] * x[1],
         "jac": lambda x: np.array([[-x[1], -x[0], 1.0]])},
        {"type": "ineq", "fun": lambda x: 1.0 - x[0] ** 2 - x[1] ** 2,
         "jac": lambda x: np.array([[-2.0 * x[0], -2.0 * x[1], 0.0]])}]


@pytest.mark.parametrize("x0", [[-1.0, 2.0, 0.5], [3.0, 3.0, 1.0]])
def test_merit_and_armijo_along_a_run(monkeypatch, x0):
    qps = []
    orig = sqpmod.solve_qp

    def spy(qp, solver):
        res, log = orig(qp, solver)
        qps.append((qp, res))
        return res, log

    monkeypatch.setattr(sqpmod, "solve_qp", spy)
    res = optim.minimize(_f, x0, jac=_g, constraints=CONS, options={"soc": False})
    assert res.success, res.message
    hist = res.history
    assert len(qps) == len(hist) == res.nit + 1
    assert not any(h["elastic"] for h in hist)
    nu_e, nu_i = np.zeros(1), np.zeros(1)
    relaxed = 0
    for k in range(res.nit):
        qp, ans = qps[k]
        ce, ci, d = -qp.b_eq, -qp.b_in, ans.d
        ae, ai = np.abs(ans.lam_eq), np.abs(ans.lam_in)
        new_e, new_i = np.maximum(ae, 0.5 * (nu_e + ae)), np.maximum(ai, 0.5 * (nu_i + ai))
        relaxed += int(np.any(new_e > ae) or np.any(new_i > ai))
        nu_e, nu_i = new_e, new_i
        ve, vi = np.abs(ce), np.maximum(-ci, 0.0)
        le = np.abs(ce + qp.A_eq @ d)
        li = np.maximum(-(ci + qp.A_in @ d), 0.0)
        D = qp.g @ d + nu_e @ (le - ve) + nu_i @ (li - vi)
        # an exactly solved QP gives D <= -d.B.d (its optimality conditions and nu >= |lam|)
        assert D <= -0.5e-3 * (d @ qp.H @ d)
        phi0 = hist[k]["fun"] + nu_e @ ve + nu_i @ vi
        # the point reached: its constraint values are the next QP's data
        nxt = qps[k + 1][0]
        f1 = hist[k + 1]["fun"]
        phi1 = f1 + nu_e @ np.abs(nxt.b_eq) + nu_i @ np.maximum(nxt.b_in, 0.0)
        assert hist[k + 1]["merit"] == pytest.approx(phi1, rel=1e-13, abs=1e-13)
        alpha = hist[k + 1]["step_length"]
        assert phi1 <= phi0 + 0.1 * alpha * D + 1e-14 * abs(phi0)
        assert hist[k]["step_norm"] == pytest.approx(np.max(np.abs(d)), rel=1e-15)
        # the row's violation is that of the constraint values the next QP starts from
        assert hist[k + 1]["maxcv"] == pytest.approx(
            max(np.max(np.abs(nxt.b_eq)), np.max(nxt.b_in, initial=0.0), 0.0), rel=1e-13)
    assert relaxed >= 1  # the (nu + |lam|) / 2 branch was taken at least once
