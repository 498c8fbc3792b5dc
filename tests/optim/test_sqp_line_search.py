"""The SQP's backtracking line search on the l1 merit function, step by step by hand.

``_line_search`` accepts the first trial step ``alpha`` with the Armijo condition
``phi(x + alpha d) <= phi0 + ARMIJO alpha D`` on the merit function
``phi = f + nu_E . |c_E| + nu_I . max(-c_I, 0)`` (Nocedal & Wright, 2nd ed., Eq. 15.24 and
18.28); a rejected step is replaced by the minimiser of the quadratic through ``phi0``, the
slope ``D`` and ``phi(alpha)``, kept within ``[0.1 alpha, 0.5 alpha]`` (N&W Eq. 3.57), and a
non-finite trial by ``alpha / 4``. Each expected trial point below follows from these rules by
hand.
"""

import numpy as np
import pytest

from optim.problem import NLP
from optim.qp import QP
from optim.sqp import ARMIJO, MIN_STEP, SQPOptions, _line_search

E0 = np.zeros(0)


def _qp(n, b_eq=E0, b_in=E0):
    z = np.zeros((0, n))
    return QP(np.eye(n), np.zeros(n), z, b_eq, z, b_in, np.full(n, -np.inf), np.full(n, np.inf))


def _search(fun, x, d, D, constraints=(), nu_e=E0, nu_i=E0, bounds=None, phi0=None, maxls=30,
            qp=None):
    trials = []

    def f(z):
        trials.append(z.copy())
        return fun(z)

    nlp = NLP(f, np.asarray(x, float), constraints=constraints, bounds=bounds)
    x = nlp.x0
    f0 = fun(x)
    ce, ci = nlp.cons(x)
    if phi0 is None:
        phi0 = f0 + float(nu_e @ np.abs(ce) + nu_i @ np.maximum(-ci, 0.0))
    je, ji = nlp.cons_jac(x)
    out = _line_search(nlp, x, np.asarray(d, float), f0, phi0, D, nu_e, nu_i,
                       qp if qp is not None else _qp(x.size), je, ji,
                       SQPOptions(maxls=maxls), False)
    return out, trials


def test_armijo_constant_is_slsqps():
    assert ARMIJO == 0.1  # Kraft 1988, as the module documents
    assert MIN_STEP == 1e-10


def test_unit_step_accepted_on_the_armijo_line_itself():
    # f = x^2 from x = 1 along d = -1: phi(1) = f(0) = 0; with a claimed slope D = -10 the
    # Armijo bound is phi0 + 0.1 * 1 * (-10) = 1 - 1 = 0: accepted with equality
    out, trials = _search(lambda z: z[0] ** 2, [1.0], [-1.0], -10.0)
    alpha, x_new, f_new, raw, soc = out
    assert alpha == 1.0 and not soc
    np.testing.assert_array_equal(x_new, [0.0])
    assert f_new == 0.0 and raw == []
    assert len(trials) == 1


def test_unit_step_rejected_just_above_the_armijo_line():
    # D = -10.5: the bound is 1 - 1.05 = -0.05 < phi(1) = 0, so the step is cut
    out, trials = _search(lambda z: z[0] ** 2, [1.0], [-1.0], -10.5)
    assert out[0] < 1.0 and len(trials) >= 2


def test_quadratic_interpolation_finds_the_minimiser_of_a_quadratic():
    # f = x^2 from x = 1 along d = -4, slope D = f'(1) d = -8: phi(1) = f(-3) = 9 > 1 - 0.8.
    # The quadratic through phi0 = 1, D = -8, phi(1) = 9 is f itself: its minimiser
    # alpha = -D / (2 (phi(1) - phi0 - D)) = 8 / 32 = 0.25 lands on x = 0, phi = 0 <= 1 - 0.2
    out, trials = _search(lambda z: z[0] ** 2, [1.0], [-4.0], -8.0)
    alpha, x_new, f_new, _, soc = out
    assert alpha == 0.25 and not soc
    np.testing.assert_array_equal(x_new, [0.0])
    assert f_new == 0.0
    np.testing.assert_array_equal(np.array(trials)[:, 0], [-3.0, 0.0])


def test_interpolated_step_is_kept_above_a_tenth():
    # f = x^2 from x = 1 along d = -100, D = -200: phi(1) = 99^2 = 9801; the interpolated
    # 200 / (2 (9801 - 1 + 200)) = 0.01 is raised to 0.1 alpha = 0.1: x = -9, phi = 81 >
    # 1 - 2 = -1; next 200 * 0.01 / (2 (81 - 1 + 20)) = 0.01 = 0.1 alpha: x = 0, accepted
    out, trials = _search(lambda z: z[0] ** 2, [1.0], [-100.0], -200.0)
    alpha = out[0]
    assert alpha == pytest.approx(0.01, rel=1e-12)
    np.testing.assert_allclose(np.array(trials)[:, 0], [-99.0, -9.0, 0.0], atol=1e-12)


def test_interpolated_step_is_kept_below_a_half():
    # f = 0.95 x^2 - x from 0 along d = 1, D = f'(0) = -1: phi(1) = -0.05 > 0 - 0.1. The
    # interpolated 1 / (2 * 0.95) = 0.526 is cut to 0.5 alpha = 0.5: phi = -0.2625 <= -0.05
    out, trials = _search(lambda z: 0.95 * z[0] ** 2 - z[0], [0.0], [1.0], -1.0)
    assert out[0] == 0.5
    np.testing.assert_array_equal(np.array(trials)[:, 0], [1.0, 0.5])
    assert out[2] == pytest.approx(0.95 * 0.25 - 0.5, rel=1e-15)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_non_finite_objective_steps_back_by_a_quarter():
    # f = x^2 for x >= 0, NaN below: from 1 along -2 the unit step lands on -1 (NaN), the
    # next trial is alpha = 0.25: x = 0.5, phi = 0.25 <= 1 + 0.1 * 0.25 * (-4) = 0.9
    out, trials = _search(lambda z: z[0] ** 2 if z[0] >= 0 else np.nan, [1.0], [-2.0], -4.0)
    assert out[0] == 0.25
    np.testing.assert_array_equal(np.array(trials)[:, 0], [-1.0, 0.5])


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_non_finite_constraint_steps_back_by_a_quarter():
    # the objective is finite everywhere, the constraint sqrt(x + 0.5) >= 0 is NaN below -0.5
    con = {"type": "ineq", "fun": lambda z: np.sqrt(z[0] + 0.5)}
    out, trials = _search(lambda z: z[0] ** 2, [1.0], [-2.0], -4.0, constraints=con,
                          nu_i=np.array([1.0]))
    assert out[0] == 0.25
    np.testing.assert_array_equal(np.array(trials)[:, 0], [-1.0, 0.5])
    assert out[3][0][0] == pytest.approx(1.0)  # the raw constraint value at x = 0.5


def test_merit_weighs_the_equality_violation_by_its_absolute_value():
    # f = 0, c_E = x (one equality), nu_E = 2, from x = 1 (phi0 = 2) along d = -3, D = -1:
    # x = -2 gives phi = 2 |-2| = 4 > 2 - 0.1 (a signed c_E would give -4 and accept it);
    # interpolation: 1 / (2 (4 - 2 + 1)) = 1/6 within [0.1, 0.5]: x = 0.5, phi = 1, accepted
    con = {"type": "eq", "fun": lambda z: z[0]}
    out, trials = _search(lambda z: 0.0, [1.0], [-3.0], -1.0, constraints=con,
                          nu_e=np.array([2.0]))
    assert out[0] == pytest.approx(1.0 / 6.0, rel=1e-14)
    np.testing.assert_allclose(np.array(trials)[:, 0], [-2.0, 0.5], rtol=1e-14)


def test_merit_counts_only_the_violated_side_of_an_inequality():
    # f = 0, c_I = -x >= 0, nu_I = 2, from x = 1 (phi0 = 2 * 1) along d = -3: at x = -2 the
    # inequality holds (c_I = 2), phi = 0 <= 2 - 0.1: accepted at once
    con = {"type": "ineq", "fun": lambda z: -z[0]}
    out, trials = _search(lambda z: 0.0, [1.0], [-3.0], -1.0, constraints=con,
                          nu_i=np.array([2.0]))
    assert out[0] == 1.0 and len(trials) == 1
    # f = -x / 2 from x = -1 (feasible, phi0 = 0.5) along d = 3, D = -1.5: x = 2 violates by 2,
    # phi = -1 + 2 * 2 = 3 > 0.5 - 0.15; interpolation 1.5 / (2 (3 - 0.5 + 1.5)) = 0.1875:
    # x = -0.4375, feasible, phi = 0.21875 <= 0.5 - 0.028125
    out, trials = _search(lambda z: -0.5 * z[0], [-1.0], [3.0], -1.5, constraints=con,
                          nu_i=np.array([2.0]))
    assert out[0] == 0.1875
    np.testing.assert_array_equal(np.array(trials)[:, 0], [2.0, -0.4375])


def test_merit_uses_each_weight_for_its_own_constraint_kind():
    # f = 0, c_E = x0 (nu_E = 3), c_I = -x1 >= 0 (nu_I = 0.5), from (1, 2): violations 1 and 2,
    # phi0 = 3 * 1 + 0.5 * 2 = 4
    cons = [{"type": "eq", "fun": lambda z: z[0]}, {"type": "ineq", "fun": lambda z: -z[1]}]
    kw = dict(constraints=cons, nu_e=np.array([3.0]), nu_i=np.array([0.5]))
    # d = (-1, 0), D = -3: at (0, 2) phi = 0.5 * 2 = 1 <= 4 - 0.3 (swapped weights: 3 * 2 = 6)
    out, _ = _search(lambda z: 0.0, [1.0, 2.0], [-1.0, 0.0], -3.0, **kw)
    assert out[0] == 1.0


def test_line_search_gives_up_after_maxls_trials():
    # f = x^2 at its minimiser x = 0 with a claimed descent D = -1 along d = 1: every trial
    # raises phi above 0 > phi0 + 0.1 alpha D, so no step is accepted
    out, trials = _search(lambda z: z[0] ** 2, [0.0], [1.0], -1.0, maxls=3)
    assert out is None
    assert len(trials) == 3


def test_line_search_gives_up_below_the_smallest_step():
    # as above with room for 100 trials: they stop once alpha < MIN_STEP. By the rule,
    # alpha_{k+1} = min(alpha / 2, max(alpha / 10, alpha^2 / (2 (alpha^2 + alpha))))
    alphas, a = [], 1.0
    while a >= MIN_STEP:
        alphas.append(a)
        a = min(0.5 * a, max(0.1 * a, a * a / (2.0 * (a * a + a))))
    out, trials = _search(lambda z: z[0] ** 2, [0.0], [1.0], -1.0, maxls=100)
    assert out is None
    np.testing.assert_allclose(np.array(trials)[:, 0], alphas, rtol=1e-12)
    assert 20 < len(alphas) < 40


def test_interpolation_is_capped_at_half_the_current_step():
    # f = -z + 2.97 z^2 - 2.02 z^3 from 0 along 1 (D = f'(0) = -1): f(1) = -0.05 > -0.1 and
    # f(0.5) = -0.01 > -0.05 are both rejected although below phi0 = 0, so both interpolated
    # steps exceed half the current one (1 / 1.9 and 0.25 / 0.98) and are capped: 0.5, then
    # 0.25, where f = -0.0959 <= -0.025
    out, trials = _search(lambda z: -z[0] + 2.97 * z[0] ** 2 - 2.02 * z[0] ** 3, [0.0], [1.0],
                          -1.0)
    assert out[0] == 0.25
    np.testing.assert_array_equal(np.array(trials)[:, 0], [1.0, 0.5, 0.25])


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_two_non_finite_trials_in_a_row_step_back_twice():
    # f = x^2 for x >= 0.6, NaN below: from 1 along -2, x = -1 and x = 0.5 are NaN, the
    # third trial is alpha = 1/16: x = 0.875
    out, trials = _search(lambda z: z[0] ** 2 if z[0] >= 0.6 else np.nan, [1.0], [-2.0], -4.0)
    assert out[0] == 0.0625
    np.testing.assert_array_equal(np.array(trials)[:, 0], [-1.0, 0.5, 0.875])


@pytest.mark.parametrize("x,d,box", [(0.5, 0.5 + 1e-9, (0.0, 1.0)),
                                     (0.5, -0.5 - 1e-9, (0.0, 1.0))])
def test_a_step_beyond_the_box_by_the_qp_tolerance_is_clipped(x, d, box):
    target = 2.0 if d > 0 else -2.0  # the minimiser of f lies beyond the bound stepped to

    # a QP answer may overshoot a bound by its tolerance; the trial point is clipped to the box,
    # so f (undefined outside [0, 1]) is never evaluated there
    def f(z):
        assert box[0] <= z[0] <= box[1]
        return (z[0] - target) ** 2

    out, trials = _search(f, [x], [d], -10.0, bounds=[box])
    assert out is not None
    assert all(box[0] <= t[0] <= box[1] for t in trials)
