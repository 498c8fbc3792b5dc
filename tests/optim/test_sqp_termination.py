"""The SQP stop on contraction estimates (no gradient at the last point) and evaluation counts.

With finite-difference gradients, ``kkt_estimate="auto"`` lets SQP stop at ``x + d`` without
the ``n`` objective calls of a new gradient when two successive full steps contract fast and
the step started close to a KKT point (see ``optim.sqp._estimated_kkt``). These tests check the
points so returned against an independent, more accurate measurement of the KKT conditions.
"""

import numpy as np
import pytest

import optim
from optim.problem import NLP
from optim.sqp import _kkt
from optim.testing import HS_PROBLEMS

#: Bound on the true (central-difference) KKT residual where the run stopped on the estimate
#: at the default tol = 1e-8: the worst of the ten estimated stops is 1.3e-7 (HS23).
KKT_BOUND = 1e-6


def _true_stationarity(p, res):
    # central differences (error O(h^2), about 1e-10 here) at the returned point, with the
    # returned multipliers: an independent measurement of what the estimate claims
    nlp = NLP(p.fun, res.x, bounds=p.bounds, constraints=p.constraints(), finite_diff="central")
    x = res.x
    g = nlp.grad(x, nlp.f(x))
    je, ji = nlp.cons_jac(x)
    _, ci = nlp.cons(x)
    mu = res.multipliers["lower"] - res.multipliers["upper"]
    return _kkt(x, g, je, ji, ci, res.multipliers["eq"], res.multipliers["ineq"], mu, nlp.lb,
                nlp.ub)


def test_estimated_stops_are_kkt_points():
    estimated = 0
    for name, p in HS_PROBLEMS.items():
        res = optim.minimize(p.fun, p.x0, bounds=p.bounds, constraints=p.constraints())
        assert res.success, name
        if not res.kkt["estimated"]:
            continue
        estimated += 1
        assert res.history[-1]["kkt_estimated"]
        stat, comp = _true_stationarity(p, res)
        assert stat <= KKT_BOUND, (name, stat)
        assert comp <= KKT_BOUND, (name, comp)
        assert res.maxcv <= 1e-8
        assert p.f_error(res.fun) <= 1e-8, name
    # the stop is not a dead letter: it ends 10 of the 42 runs (docs/optim.md)
    assert estimated >= 8


@pytest.mark.parametrize("name", ["hs076", "hs100"])
def test_estimate_saves_the_last_gradient(name):
    p = HS_PROBLEMS[name]
    kw = dict(bounds=p.bounds, constraints=p.constraints())
    est = optim.minimize(p.fun, p.x0, **kw)
    strict = optim.minimize(p.fun, p.x0, options={"kkt_estimate": False}, **kw)
    assert est.kkt["estimated"] and not strict.kkt["estimated"]
    assert not any(h.get("kkt_estimated") for h in strict.history)
    # same steps, same last point: the strict run only adds the gradient there (n calls)
    assert est.nit == strict.nit
    np.testing.assert_array_equal(est.x, strict.x)
    assert est.fun == strict.fun
    assert est.nfev == strict.nfev - p.n
    assert "estimated" in est.message and "estimated" not in strict.message


def test_auto_does_not_estimate_with_an_analytic_gradient():
    # Hock & Schittkowski problem 71's objective x1 x4 (x1 + x2 + x3) + x3, gradient by hand
    p = HS_PROBLEMS["hs071"]

    def grad(x):
        s = x[0] + x[1] + x[2]
        return np.array([x[3] * (s + x[0]), x[0] * x[3], x[0] * x[3] + 1.0, x[0] * s])

    res = optim.minimize(p.fun, p.x0, jac=grad, bounds=p.bounds, constraints=p.constraints())
    assert res.success and not res.kkt["estimated"]
    forced = optim.minimize(p.fun, p.x0, jac=grad, bounds=p.bounds,
                            constraints=p.constraints(), options={"kkt_estimate": True})
    assert forced.success and p.f_error(forced.fun) <= 1e-8


def test_bad_kkt_estimate_option():
    with pytest.raises(ValueError, match="kkt_estimate"):
        optim.minimize(lambda x: x @ x, [1.0, 2.0], options={"kkt_estimate": "sometimes"})


@pytest.mark.parametrize("name", ["hs035", "hs043", "hs100", "hs104"])
def test_nfev_counts_every_call_once(name):
    # nfev must equal the calls the objective actually received, and no point is evaluated twice
    p = HS_PROBLEMS[name]
    seen = []

    def fun(x):
        seen.append(x.tobytes())
        return p.fun(x)

    res = optim.minimize(fun, p.x0, bounds=p.bounds, constraints=p.constraints())
    assert res.success
    assert res.nfev == len(seen)
    assert len(set(seen)) == len(seen)


def test_second_order_correction_only_when_small_and_not_nil():
    from optim.sqp import SOC_MAX_RATIO, SOC_MIN_RATIO, _soc_worth_trying

    d = np.array([1.0, -2.0])
    assert not _soc_worth_trying(d, d.copy())  # nil: would evaluate the rejected point again
    # of the order of the QP's tolerance: a polish of the QP answer, not a correction
    assert not _soc_worth_trying(d, d + 0.5 * SOC_MIN_RATIO * np.array([0.0, 2.0]))
    assert _soc_worth_trying(d, d + 0.5 * SOC_MAX_RATIO * np.array([0.0, 2.0]))
    assert not _soc_worth_trying(d, d + 2.0 * SOC_MAX_RATIO * np.array([0.0, 2.0]))
    assert not _soc_worth_trying(np.zeros(2), np.ones(2))


def test_sqp_on_an_unbounded_problem_ends_with_a_message():
    # f = -x: the iterates run away; once they passed 1e139 and ended as an iteration limit
    res = optim.minimize(lambda x: -x[0], [0.0], method="sqp")
    assert not res.success and res.status == 7
    assert "unbounded" in res.message
    assert abs(res.x[0]) < 1e14
