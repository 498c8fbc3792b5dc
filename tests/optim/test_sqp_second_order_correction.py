"""The second-order correction inside the SQP line search, on the Maratos example by hand.

Nocedal & Wright (2nd ed.), Example 15.4: ``min 2 (x1^2 + x2^2 - 1) - x1`` on the unit circle,
``x* = (1, 0)``, ``lambda* = 3/2``, where the Lagrangian's Hessian ``(4 - 2 lambda) I`` is the
identity. For one equality ``a.d = b`` the QP ``min d.d/2 + g.d`` has the closed-form solution
``d = -g + lambda a`` with ``lambda = (b + a.g) / (a.a)``. The correction solves the same QP
with ``b`` replaced by ``a.d - c(x + d)`` (the constraint's value at the trial point, shifted
by the linear part already taken; N&W Eq. 15.36), and is tried only when the unit step was
rejected and the violation grew (docs/optim.md, "Globalisation").
"""

import numpy as np
import pytest

import optim.sqp as sqpmod
from optim.problem import NLP
from optim.qp import QP
from optim.sqp import SQPOptions, _line_search


def _f(x):
    return 2.0 * (x @ x - 1.0) - x[0]


def _grad(x):
    return np.array([4.0 * x[0] - 1.0, 4.0 * x[1]])


def _eq_qp_step(g, a, b):
    lam = (b + a @ g) / (a @ a)
    return -g + lam * a


def _circle_search(x, use_soc, monkeypatch=None):
    nlp = NLP(_f, x, jac=_grad, constraints={"type": "eq", "fun": lambda z: z @ z - 1.0,
                                             "jac": lambda z: 2.0 * z})
    g, a, c = _grad(x), 2.0 * x, x @ x - 1.0
    d = _eq_qp_step(g, a, -c)
    nu = np.array([1.5])
    phi0 = _f(x) + 1.5 * abs(c)
    D = g @ d + 1.5 * (abs(c + a @ d) - abs(c))
    inf = np.full(2, np.inf)
    qp = QP(np.eye(2), g, a[None, :], np.array([-c]), np.zeros((0, 2)), np.zeros(0), -inf, inf)
    out = _line_search(nlp, x, d, _f(x), phi0, D, nu, np.zeros(0), qp, a[None, :],
                       np.zeros((0, 2)), SQPOptions(), use_soc)
    return out, d, g, a, c


@pytest.mark.parametrize("r", [1.0, 1.0 + 1e-4])
def test_correction_accepted_where_the_unit_step_is_not(r):
    t = 0.1
    x = r * np.array([np.cos(t), np.sin(t)])
    out, d, g, a, c = _circle_search(x, True)
    alpha, x_new, f_new, raw, soc = out
    assert soc is True and alpha == 1.0
    # the corrected step: the same QP with the constraint a.d_s = a.d - c(x + d)
    z = x + d
    d_soc = _eq_qp_step(g, a, a @ d - (z @ z - 1.0))
    np.testing.assert_allclose(x_new, x + d_soc, rtol=0, atol=1e-8)
    assert f_new == pytest.approx(_f(x + d_soc), rel=1e-8)
    assert raw[0][0] == pytest.approx((x + d_soc) @ (x + d_soc) - 1.0, rel=1e-6)
    # on the circle itself: d_s = d - (sin(t)^2 / 2) x, which leaves c(x + d_s) = sin(t)^4 / 4
    if r == 1.0:
        np.testing.assert_allclose(x_new, x + d - 0.5 * np.sin(t) ** 2 * x, atol=1e-8)


def test_without_correction_the_unit_step_is_cut():
    out, *_ = _circle_search(np.array([np.cos(0.1), np.sin(0.1)]), False)
    assert out[0] < 1.0 and out[4] is False


def _count_qps(monkeypatch):
    calls = []
    orig = sqpmod.solve_qp

    def spy(qp, solver):
        calls.append(qp)
        return orig(qp, solver)

    monkeypatch.setattr(sqpmod, "solve_qp", spy)
    return calls


def _one_row_search(kind, d, monkeypatch, b=1.0):
    # f = 10 x^2, one constraint x - b (= 0 or >= 0), from x = 0 where it is violated by b;
    # nu = 1, a claimed slope D = -1: the unit step is rejected for every d below
    calls = _count_qps(monkeypatch)
    nlp = NLP(lambda z: 10.0 * z[0] ** 2, [0.0],
              constraints={"type": kind, "fun": lambda z: z[0] - b})
    one, none = np.ones((1, 1)), np.zeros((0, 1))
    e1, e0 = np.array([b]), np.zeros(0)
    eq = kind == "eq"
    qp = QP(np.eye(1), np.zeros(1), one if eq else none, e1 if eq else e0, none if eq else one,
            e0 if eq else e1, np.array([-np.inf]), np.array([np.inf]))
    x = np.array([0.0])
    je, ji = (one, none) if eq else (none, one)
    nu = np.ones(1)
    _line_search(nlp, x, np.array([d]), 0.0, b, -1.0, nu if eq else e0, e0 if eq else nu,
                 qp, je, ji, SQPOptions(), True)
    return calls


def test_correction_only_when_an_equality_violation_grew(monkeypatch):
    # x = 0.5: violation 0.5 < 1, it fell: no correction QP
    assert _one_row_search("eq", 0.5, monkeypatch) == []
    # x = 3: violation 2 > 1, it grew: one correction QP, with the shifted right-hand side
    # -(c(x + d) - a.d) = -(2 - 3) = 1
    calls = _one_row_search("eq", 3.0, monkeypatch)
    assert len(calls) == 1
    np.testing.assert_allclose(calls[0].b_eq, [1.0])


def test_no_correction_when_an_inequality_violation_fell(monkeypatch):
    # x = 0.5: violation 0.5 < 1, it fell: no correction QP
    assert _one_row_search("ineq", 0.5, monkeypatch) == []


def test_correction_tried_when_an_inequality_violation_grew(monkeypatch):
    # x = -1: violation 2 > 1: one correction QP with -(c(x + d) - a.d) = -(-2 + 1) = 1
    calls = _one_row_search("ineq", -1.0, monkeypatch)
    assert len(calls) == 1
    np.testing.assert_allclose(calls[0].b_in, [1.0])


@pytest.mark.parametrize("kind", ["eq", "ineq"])
def test_correction_when_a_small_violation_grew(kind, monkeypatch):
    # violated by 0.25 at x = 0; the trial x = -0.25 violates by 0.5: it grew, a correction QP
    # is solved, with the right-hand side -(c(x + d) - a.d) = -(-0.5 + 0.25) = 0.25
    calls = _one_row_search(kind, -0.25, monkeypatch, b=0.25)
    assert len(calls) == 1
    np.testing.assert_allclose(calls[0].b_eq if kind == "eq" else calls[0].b_in, [0.25])


# -- the correction's acceptance, with the correction QP's answer scripted -------------------
#
# f = s * 2 z and the equality z - s * 0.25 = 0 (s = +1 or -1, the mirror image), from z = 0
# (phi0 = 0.25 with nu = 1) along d = -s * 0.25: the trial z = -s * 0.25 doubles the violation
# to 0.5 and has phi = 0 > phi0 + 0.1 D for D = -2.65625 (= -0.015625). A correction
# d_s = -s * 0.265625 (2^-6 beyond d, well within 0.1 |d|) gives
# phi = -0.53125 + 0.515625 = -0.015625: on the Armijo line exactly; d_s = -s * 0.234375 gives
# phi = +0.015625, above it. All these numbers are exact in binary. The claimed slope D is
# steeper than the merit's actual one (-0.25), so no shortened step passes the Armijo test:
# the search either takes the correction or gives up (None).

D_EXACT = -2.65625


def _scripted(monkeypatch, answer):
    calls = []

    def solve(qp, solver):
        calls.append(qp)
        return answer, ["scripted"]

    monkeypatch.setattr(sqpmod, "solve_qp", solve)
    return calls


def _answer(d_s, ok=True):
    from optim.qp import QPResult

    d = None if d_s is None else np.array([d_s])
    return QPResult(ok, "solved" if ok else "failed", "scripted", d, np.zeros(1), np.zeros(0),
                    np.zeros(1), 0.0, 0.0)


def _scripted_search(monkeypatch, d_s, s=1.0, ok=True, bounds=None, f=None, kind="eq"):
    calls = _scripted(monkeypatch, _answer(d_s, ok))
    trials = []

    def fun(z):
        trials.append(float(z[0]))
        return f(z) if f is not None else s * 2.0 * z[0]

    b = s * 0.25
    nlp = NLP(fun, [0.0], constraints={"type": kind, "fun": lambda z: z[0] - b}, bounds=bounds)
    trials.clear()
    one, none = np.ones((1, 1)), np.zeros((0, 1))
    qp = QP(np.eye(1), np.array([s * 2.0]), one, np.array([b]), none, np.zeros(0),
            np.array([-np.inf]), np.array([np.inf]))
    out = _line_search(nlp, np.array([0.0]), np.array([-s * 0.25]), 0.0, 0.25, D_EXACT,
                       np.ones(1), np.zeros(0), qp, one, none, SQPOptions(), True)
    return out, trials, calls


@pytest.mark.parametrize("s", [1.0, -1.0])
def test_correction_accepted_on_the_armijo_line(monkeypatch, s):
    out, trials, calls = _scripted_search(monkeypatch, -s * 0.265625, s)
    assert len(calls) == 1
    alpha, x_new, _, _, soc = out
    assert soc is True and alpha == 1.0
    np.testing.assert_array_equal(x_new, [-s * 0.265625])
    assert trials == [-s * 0.25, -s * 0.265625]


def test_correction_above_the_armijo_line_is_not_taken(monkeypatch):
    out, trials, _ = _scripted_search(monkeypatch, -0.234375)
    assert out is None
    assert trials[:2] == [-0.25, -0.234375]  # evaluated once, then the step is cut


def test_correction_too_large_against_the_step_is_not_evaluated(monkeypatch):
    # |d_s - d| = 0.25 = |d|: beyond 0.1 |d|, so x + d_s is not evaluated
    out, trials, calls = _scripted_search(monkeypatch, -0.5)
    assert len(calls) == 1 and out is None
    assert -0.5 not in trials


@pytest.mark.parametrize("d_s", [-0.265625, None])
def test_failed_correction_qp_is_ignored(monkeypatch, d_s):
    out, trials, calls = _scripted_search(monkeypatch, d_s, ok=False)
    assert len(calls) == 1 and out is None
    assert -0.265625 not in trials


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_no_correction_from_a_non_finite_trial(monkeypatch):
    # the objective is NaN at the unit trial z = -0.25 (the constraint is finite there and its
    # violation grew): no merit to compare, so no correction, just the step back by 4
    out, trials, calls = _scripted_search(monkeypatch, -0.265625,
                                          f=lambda z: 2.0 * z[0] if z[0] > -0.2 else np.nan)
    assert calls == []
    assert trials[:2] == [-0.25, -0.0625]


def test_no_correction_when_the_violation_stays_zero(monkeypatch):
    # f = 10 z^2 with z + 1 >= 0, which holds at 0 and at the trial z = 0.5: the violation did
    # not grow (0 to 0), so no correction QP, although the unit step is rejected
    calls = _scripted(monkeypatch, _answer(0.4))
    nlp = NLP(lambda z: 10.0 * z[0] ** 2, [0.0], constraints={"type": "ineq",
                                                               "fun": lambda z: z[0] + 1.0})
    one, none = np.ones((1, 1)), np.zeros((0, 1))
    qp = QP(np.eye(1), np.zeros(1), none, np.zeros(0), one, np.array([-1.0]),
            np.array([-np.inf]), np.array([np.inf]))
    out = _line_search(nlp, np.array([0.0]), np.array([0.5]), 0.0, 0.0, -1.0, np.zeros(0),
                       np.ones(1), qp, none, one, SQPOptions(), True)
    assert calls == [] and out is None  # (the claimed slope D = -1 is never met)


@pytest.mark.parametrize("s", [1.0, -1.0])
def test_corrected_point_is_clipped_to_the_box(monkeypatch, s):
    # the scripted correction overshoots the bound at -s * 0.265625 by 1e-9 (a QP answer at
    # its tolerance): the corrected point is clipped onto the bound
    lo, hi = (-0.265625, 1.0) if s > 0 else (-1.0, 0.265625)
    out, trials, _ = _scripted_search(monkeypatch, -s * (0.265625 + 1e-9), s, bounds=[(lo, hi)])
    assert out[4] is True
    np.testing.assert_array_equal(out[1], [-s * 0.265625])
    assert all(lo <= t <= hi for t in trials)
