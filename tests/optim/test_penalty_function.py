"""The penalty functions the SUMT subproblems minimise, and the final KKT check, by hand.

The subproblem's function is taken from the inner solver's call and compared with the formulas
of ``optim.penalty``'s docstring: the augmented Lagrangian
``f - lam_E c_E + r/2 c_E^2 + (max(lam_I - r c_I, 0)^2 - lam_I^2) / (2 r)`` (Hestenes 1969,
Powell 1969, Rockafellar 1973; with ``lam = 0`` the quadratic penalty
``f + r/2 (c_E^2 + min(0, c_I)^2)``), the multiplier update ``lam <- lam - r c`` (inequalities
clipped at 0), and the extended interior penalty ``f + r sum phi(c_I) + (1/r) sum c_E^2`` with
Haftka & Starnes' ``phi``. Gradients are checked against central differences of the value.
"""

import warnings

import numpy as np
import pytest

import optim
import optim.penalty as pmod
from optim.penalty import HUGE, _ext_phi, _final_kkt
from optim.problem import NLP

# min x0^2 + 2 x1^2 s.t. x0 + x1 = 1 (eq), x0 - 0.8 >= 0 (ineq); start (0, 0) with f = 0
# KKT by hand: the inequality is active at the optimum (the equality alone gives
# x = (2/3, 1/3)), so x* = (0.8, 0.2): 2 x0 = lam_E + lam_I and 4 x1 = lam_E give
# lam_E = 0.8 and lam_I = 0.8; f* = 0.64 + 0.08 = 0.72
CONS = [{"type": "eq", "fun": lambda x: x[0] + x[1] - 1.0},
        {"type": "ineq", "fun": lambda x: x[0] - 0.8}]


def _f(x):
    return x[0] ** 2 + 2.0 * x[1] ** 2


def _cons(z):
    return z[0] + z[1] - 1.0, z[0] - 0.8


def _spy(monkeypatch):
    calls = []
    orig = pmod._inner_solve

    def spy(pen, x, bounds, nlp, opts):
        res = orig(pen, x, bounds, nlp, opts)
        calls.append((pen, np.clip(res.x, nlp.lb, nlp.ub)))
        return res

    monkeypatch.setattr(pmod, "_inner_solve", spy)
    return calls


def _central_grad(pen, z, h=1e-6):
    g = np.zeros(z.size)
    for i in range(z.size):
        e = np.zeros(z.size)
        e[i] = h
        g[i] = (pen(z + e)[0] - pen(z - e)[0]) / (2 * h)
    return g


POINTS = [np.array([0.3, 0.2]), np.array([1.1, -0.4]), np.array([0.9, 0.5])]


def test_exterior_subproblems_are_the_augmented_lagrangian(monkeypatch):
    calls = _spy(monkeypatch)
    res = optim.minimize(_f, [0.0, 0.0], jac=lambda x: np.array([2 * x[0], 4 * x[1]]),
                         constraints=CONS, method="penalty")
    assert res.success, res.message
    np.testing.assert_allclose(res.x, [0.8, 0.2], atol=1e-6)
    assert len(calls) == len(res.history) >= 2
    rs = [h["penalty"] for h in res.history]
    # first penalty: r0 max(1, |f(x0)|) = 10 * max(1, 0)
    assert rs[0] == 10.0
    lam_e, lam_i = 0.0, 0.0
    x_prev, f_prev = np.zeros(2), np.inf
    settled = []
    for (pen, x_k), r in zip(calls, rs, strict=True):
        for z in POINTS:
            ce, ci = _cons(z)
            shifted = max(lam_i - r * ci, 0.0)
            want = _f(z) - lam_e * ce + 0.5 * r * ce**2 + (shifted**2 - lam_i**2) / (2 * r)
            val, grad = pen(z)
            assert val == pytest.approx(want, rel=1e-12, abs=1e-12)
            np.testing.assert_allclose(grad, _central_grad(pen, z), rtol=1e-6, atol=1e-6)
        # Hestenes-Powell / Rockafellar update at the subproblem's solution
        ce, ci = _cons(x_k)
        new_e, new_i = lam_e - r * ce, max(lam_i - r * ci, 0.0)
        # the stop: feasible, f or x settled, multiplier step below LAMBDA_TOL (relative)
        f_k = _f(x_k)
        f_change = abs(f_k - f_prev) / max(1.0, abs(f_k))
        x_change = np.max(np.abs(x_k - x_prev)) / max(1.0, np.max(np.abs(x_k)))
        lam_change = max(abs(new_e - lam_e), abs(new_i - lam_i)) / max(1.0, abs(new_e),
                                                                       abs(new_i))
        viol = max(abs(ce), max(-ci, 0.0))
        settled.append(bool(viol <= 1e-8 and (f_change <= 1e-8 or x_change <= 1e-8)
                            and lam_change <= 1e-5))
        lam_e, lam_i, x_prev, f_prev = new_e, new_i, x_k, f_k
    # the run ends at the first subproblem that settles, not before
    assert settled[-1] and not any(settled[:-1])
    np.testing.assert_allclose(res.multipliers["eq"], [lam_e], rtol=1e-12)
    np.testing.assert_allclose(res.multipliers["ineq"], [lam_i], rtol=1e-12)
    # and they are the KKT multipliers worked out above
    np.testing.assert_allclose([lam_e, lam_i], [0.8, 0.8], atol=1e-5)
    assert res.multipliers["constraints"][0] == pytest.approx([lam_e])
    assert res.multipliers["constraints"][1] == pytest.approx([lam_i])


def test_plain_quadratic_penalty_without_multipliers(monkeypatch):
    # multipliers=False: every subproblem is f + r/2 (c_E^2 + min(0, c_I)^2) and r grows by
    # `growth` after each one
    calls = _spy(monkeypatch)
    res = optim.minimize(_f, [0.0, 0.0], constraints=CONS, method="penalty",
                         options={"multipliers": False, "growth": 5.0, "maxiter": 4})
    rs = [h["penalty"] for h in res.history]
    assert rs == pytest.approx([10.0 * 5.0**k for k in range(len(rs))], rel=1e-15)
    for (pen, _), r in zip(calls, rs, strict=True):
        for z in POINTS:
            ce, ci = _cons(z)
            want = _f(z) + 0.5 * r * (ce**2 + min(0.0, ci) ** 2)
            assert pen(z)[0] == pytest.approx(want, rel=1e-12, abs=1e-12)
    # no multiplier estimates are kept
    assert res.multipliers["eq"] == pytest.approx([0.0])
    assert res.multipliers["ineq"] == pytest.approx([0.0])


def test_interior_subproblems_are_the_extended_penalty(monkeypatch):
    calls = _spy(monkeypatch)
    res = optim.minimize(_f, [1.0, 0.0], constraints=CONS, method="penalty",
                         options={"penalty_type": "interior", "maxiter": 3, "growth": 4.0})
    hist = res.history
    assert len(calls) == len(hist) == 3
    # f(x0) = 1: r0 max(1, 1) = 10, then divided by `growth` each time; the transition
    # eps = eps0 sqrt(r / r_first)
    rs = [h["penalty"] for h in hist]
    assert rs == pytest.approx([10.0, 2.5, 0.625], rel=1e-15)
    for h, r in zip(hist, rs, strict=True):
        assert h["eps"] == pytest.approx(0.1 * np.sqrt(r / 10.0), rel=1e-14)
    for (pen, _), h in zip(calls, hist, strict=True):
        r, eps = h["penalty"], h["eps"]
        for z in POINTS:
            ce, ci = _cons(z)
            phi = 1.0 / ci if ci >= eps else (3 - 3 * ci / eps + (ci / eps) ** 2) / eps
            want = _f(z) + r * phi + ce**2 / r
            val, grad = pen(z)
            assert val == pytest.approx(want, rel=1e-12)
            np.testing.assert_allclose(grad, _central_grad(pen, z, 1e-7), rtol=1e-5, atol=1e-5)


def test_exterior_history_has_no_transition_width():
    res = optim.minimize(_f, [0.0, 0.0], constraints=CONS, method="penalty")
    assert all(np.isnan(h["eps"]) for h in res.history)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_non_finite_points_get_a_huge_value_and_no_gradient(monkeypatch):
    calls = _spy(monkeypatch)
    # log is NaN below 0: the penalty function returns HUGE with a zero gradient there
    optim.minimize(lambda x: -np.log(x[0]) + x[0], [0.5], method="penalty",
                   options={"maxiter": 1})
    val, grad = calls[0][0](np.array([-1.0]))
    assert val == HUGE == 1e30
    np.testing.assert_array_equal(grad, [0.0])
    # a non-finite constraint does the same
    calls.clear()
    optim.minimize(lambda x: x[0] ** 2, [0.5], method="penalty", options={"maxiter": 1},
                   constraints={"type": "ineq", "fun": lambda x: np.sqrt(x[0]) - 0.1})
    val, grad = calls[0][0](np.array([-1.0]))
    assert val == HUGE
    np.testing.assert_array_equal(grad, [0.0])
    calls.clear()
    optim.minimize(lambda x: x[0] ** 2, [0.5], method="penalty", options={"maxiter": 1},
                   constraints={"type": "eq", "fun": lambda x: np.sqrt(x[0]) - 0.1})
    assert calls[0][0](np.array([-1.0]))[0] == HUGE


# -- the extended interior penalty's phi -----------------------------------------------------


def test_extended_phi_values_by_hand():
    # phi(c) = 1/c for c >= eps; (3 - 3t + t^2)/eps with t = c/eps below; derivatives
    # -1/c^2 and (-3 + 2t)/eps^2
    eps = 0.5
    c = np.array([1.0, 0.5, 0.25, 0.0, -0.5])
    val, der = _ext_phi(c, eps)
    np.testing.assert_allclose(val, [1.0, 2.0, 1.75 / 0.5, 6.0, 7.0 / 0.5], rtol=1e-15)
    np.testing.assert_allclose(der, [-1.0, -4.0, -2.0 / 0.25, -12.0, -5.0 / 0.25], rtol=1e-15)


def test_extended_phi_emits_no_warnings_at_or_below_zero():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        val, der = _ext_phi(np.array([0.0, -2.0]), 0.1)
    assert np.all(np.isfinite(val)) and np.all(np.isfinite(der))


# -- the final KKT check ---------------------------------------------------------------------


def _nlp(fun, jac, x, constraints=(), bounds=None):
    return NLP(fun, np.asarray(x, float), jac=jac, constraints=constraints, bounds=bounds)


def _fk(nlp, x, r, eps, lam_e, lam_i, exterior):
    x = np.asarray(x, float)
    ce, ci = nlp.cons(x)
    return _final_kkt(nlp, x, ce, ci, r, eps, np.array(lam_e, float), np.array(lam_i, float),
                      exterior)


# f = x0^2 + 3 x1 (gradient (2 x0, 3)), c_E = x0 + x1 - 1, c_I = x0 >= 0
FK_CONS = [{"type": "eq", "fun": lambda x: x[0] + x[1] - 1.0, "jac": lambda x: [1.0, 1.0]},
           {"type": "ineq", "fun": lambda x: x[0], "jac": lambda x: [1.0, 0.0]}]


def _fk_nlp(x):
    return _nlp(lambda x: x[0] ** 2 + 3 * x[1], lambda x: np.array([2 * x[0], 3.0]), x,
                FK_CONS)


def test_final_kkt_exterior_by_hand():
    # at x = (0.5, 0.5): c_E = 0, c_I = 0.5, g = (1, 3). r = 4, lam_E = 2, lam_I = 3:
    # estimates lam_E - r c_E = 2 and max(lam_I - r c_I, 0) = 1;
    # residual g - J_E^T 2 - J_I^T 1 = (1 - 2 - 1, 3 - 2) = (-2, 1);
    # scale max(1, |g| = 3, 2 * 1, 1 * 1) = 3: stationarity 2/3, complementarity |1 * 0.5| / 3
    nlp = _fk_nlp([0.5, 0.5])
    kkt = _fk(nlp, [0.5, 0.5], 4.0, 0.1, [2.0], [3.0], True)
    assert kkt["stationarity"] == pytest.approx(2.0 / 3.0, rel=1e-15)
    assert kkt["complementarity"] == pytest.approx(0.5 / 3.0, rel=1e-15)
    # lam_I = 1: max(1 - 2, 0) = 0, residual (1 - 2, 3 - 2) = (-1, 1): stationarity 1/3, comp 0
    kkt = _fk(nlp, [0.5, 0.5], 4.0, 0.1, [2.0], [1.0], True)
    assert kkt["stationarity"] == pytest.approx(1.0 / 3.0, rel=1e-15)
    assert kkt["complementarity"] == 0.0


def test_final_kkt_exterior_uses_the_current_violation():
    # at x = (0.5, 1): c_E = 0.5, c_I = 0.5, g = (1, 3); r = 2, lam_E = 4, lam_I = 0:
    # lam_E - r c_E = 3, max(0 - 1, 0) = 0; residual (1 - 3, 3 - 3) = (-2, 0); scale
    # max(1, 3, 3 * 1) = 3
    nlp = _fk_nlp([0.5, 1.0])
    kkt = _fk(nlp, [0.5, 1.0], 2.0, 0.1, [4.0], [0.0], True)
    assert kkt["stationarity"] == pytest.approx(2.0 / 3.0, rel=1e-15)


def test_final_kkt_interior_by_hand():
    # interior estimates: -2 c_E / r and -r phi'(c_I). At x = (2, -0.5): c_E = 0.5, c_I = 2,
    # g = (4, 3); r = 0.5, eps = 0.1: lam_E = -2, lam_I = -0.5 * (-1 / 4) = 0.125;
    # residual (4 + 2 - 0.125, 3 + 2) = (5.875, 5); scale max(1, 4, 2, 0.125) = 4
    nlp = _fk_nlp([2.0, -0.5])
    kkt = _fk(nlp, [2.0, -0.5], 0.5, 0.1, [0.0], [0.0], False)
    assert kkt["stationarity"] == pytest.approx(5.875 / 4.0, rel=1e-15)
    # complementarity |0.125 * 2| / 4
    assert kkt["complementarity"] == pytest.approx(0.25 / 4.0, rel=1e-15)
    # below the transition the quadratic extension's slope counts: c_I = 0.05 < eps = 0.1 at
    # x = (0.05, 0.95) (c_E = 0): phi' = (-3 + 2 * 0.5) / 0.01 = -200, lam_I = 0.5 * 200 = 100;
    # g = (0.1, 3): residual (0.1 - 100, 3) ; scale max(1, 3, 100 * 1) = 100
    nlp = _fk_nlp([0.05, 0.95])
    kkt = _fk(nlp, [0.05, 0.95], 0.5, 0.1, [0.0], [0.0], False)
    assert kkt["stationarity"] == pytest.approx(99.9 / 100.0, rel=1e-12)
    assert kkt["complementarity"] == pytest.approx(100 * 0.05 / 100.0, rel=1e-12)


def test_final_kkt_projects_the_residual_on_the_box():
    # f = x0 on [0, 1] at x = 0: the gradient 1 points into the box, a minimum: residual 0
    up = _nlp(lambda x: x[0], lambda x: np.array([1.0]), [0.0], bounds=[(0.0, 1.0)])
    assert _fk(up, [0.0], 1.0, 0.1, [], [], True)["stationarity"] == 0.0
    # f = -x0 at x = 1 (upper bound): likewise
    down = _nlp(lambda x: -x[0], lambda x: np.array([-1.0]), [1.0], bounds=[(0.0, 1.0)])
    assert _fk(down, [1.0], 1.0, 0.1, [], [], True)["stationarity"] == 0.0
    # f = -x0 at the lower bound, f = x0 at the upper one: the whole gradient counts
    assert _fk(down, [0.0], 1.0, 0.1, [], [], True)["stationarity"] == 1.0
    assert _fk(up, [1.0], 1.0, 0.1, [], [], True)["stationarity"] == 1.0
    # inside the box nothing is projected: f = 2 x0 at 0.5, |g| = 2 is also the scale
    mid = _nlp(lambda x: 2 * x[0], lambda x: np.array([2.0]), [0.5], bounds=[(0.0, 1.0)])
    assert _fk(mid, [0.5], 1.0, 0.1, [], [], True)["stationarity"] == 1.0


def test_final_kkt_is_infinite_where_derivatives_are_not_finite():
    nlp = _nlp(lambda x: x[0], lambda x: np.array([np.nan]), [0.5])
    kkt = _fk(nlp, [0.5], 1.0, 0.1, [], [], True)
    assert kkt == {"stationarity": np.inf, "complementarity": np.inf}
    cons = {"type": "ineq", "fun": lambda x: x[0], "jac": lambda x: [np.inf]}
    nlp = _nlp(lambda x: x[0], lambda x: np.array([1.0]), [0.5], cons)
    assert _fk(nlp, [0.5], 1.0, 0.1, [], [0.0], True)["stationarity"] == np.inf
    cons = {"type": "eq", "fun": lambda x: x[0], "jac": lambda x: [np.inf]}
    nlp = _nlp(lambda x: x[0], lambda x: np.array([1.0]), [0.5], cons)
    assert _fk(nlp, [0.5], 1.0, 0.1, [0.0], [], True)["stationarity"] == np.inf
