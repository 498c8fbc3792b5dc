"""The SQP's termination measures, each checked against values worked out by hand.

The scaled KKT residuals (``_kkt_scale``, ``_kkt``, ``_complementarity``), the first-order stop
with its slack (``_stationary``), the contraction estimate used when no gradient is computed at
the last point (``_estimated_kkt``, ``_stationary_estimate``) and the violation terms of the
merit function (``_viol_terms``). Every expected number below is derived in the comment next to
it from the formulas of the docstrings (Nocedal & Wright, 2nd ed., Eq. 12.34 for the KKT
conditions; the geometric tail ``theta / (1 - theta)`` of a contracting iteration).
"""

import numpy as np
import pytest

from optim.sqp import (
    PREV_STAT_FACTOR,
    SOC_MAX_RATIO,
    SOC_MIN_RATIO,
    STATIONARITY_SLACK,
    THETA_MAX,
    SQPOptions,
    _complementarity,
    _estimated_kkt,
    _kkt,
    _kkt_scale,
    _soc_worth_trying,
    _stationary,
    _stationary_estimate,
    _viol_terms,
)

E0 = np.zeros(0)
J0 = np.zeros((0, 2))


def test_documented_constants():
    # the values the docstrings and docs/optim.md state
    assert STATIONARITY_SLACK == 10.0
    assert THETA_MAX == 0.25
    assert PREV_STAT_FACTOR == 30.0


def test_violation_terms_of_the_merit_function():
    # |c_E| for equalities, max(-c_I, 0) for inequalities c_I >= 0
    ve, vi = _viol_terms(np.array([-2.0, 3.0, 0.0]), np.array([-1.5, 0.5, 0.0]))
    np.testing.assert_array_equal(ve, [2.0, 3.0, 0.0])
    np.testing.assert_array_equal(vi, [1.5, 0.0, 0.0])


# -- scale of the KKT residuals -----------------------------------------------------------------


def test_kkt_scale_is_one_for_small_gradients():
    assert _kkt_scale(np.array([0.25, -0.5]), J0, J0, E0, E0) == 1.0


def test_kkt_scale_takes_the_largest_gradient_entry():
    # max |g| = |-3|
    assert _kkt_scale(np.array([2.0, -3.0]), J0, J0, E0, E0) == 3.0


def test_kkt_scale_takes_the_largest_weighted_equality_gradient():
    # |lambda_E| |grad c_E|: rows (2 * [1, -4]) and (-0.5 * [10, 1]) -> entries 2, 8, 5, 0.5
    JE = np.array([[1.0, -4.0], [10.0, 1.0]])
    assert _kkt_scale(np.array([1.0, 1.0]), JE, J0, np.array([2.0, -0.5]), E0) == 8.0


def test_kkt_scale_takes_the_largest_weighted_inequality_gradient():
    # |lambda_I| |grad c_I|: rows (3 * [1, 2]) and (0 * [100, 100]) -> 6; the equality's 2
    JE = np.array([[2.0, 0.0]])
    JI = np.array([[1.0, 2.0], [100.0, 100.0]])
    assert _kkt_scale(np.array([1.0, 1.0]), JE, JI, np.array([1.0]), np.array([3.0, 0.0])) == 6.0


# -- KKT residuals --------------------------------------------------------------------------------


def test_kkt_stationarity_by_hand():
    # r = g - J_E^T lam_E - J_I^T lam_I - mu = [4, 1] - 2 [1, 1] - 1 [1, -1] - [0.5, 0]:
    #   entry 0: 4 - 2 - 1 - 0.5 = 0.5;  entry 1: 1 - 2 + 1 - 0 = 0
    # scale = max(1, |g| = 4, |2 * [1, 1]| = 2, |1 * [1, -1]| = 1) = 4, so stat = 0.5 / 4
    x = np.array([0.0, 3.0])
    g = np.array([4.0, 1.0])
    JE = np.array([[1.0, 1.0]])
    JI = np.array([[1.0, -1.0]])
    ci = np.array([0.25])
    lam_e, lam_i = np.array([2.0]), np.array([1.0])
    mu = np.array([0.5, 0.0])
    lb, ub = np.array([-1.0, -10.0]), np.array([10.0, 10.0])
    stat, comp = _kkt(x, g, JE, JI, ci, lam_e, lam_i, mu, lb, ub)
    assert stat == pytest.approx(0.125, rel=1e-15)
    # comp = max(|lam_I c_I| = 0.25, |mu_0| (x_0 - lb_0) = 0.5 * 1) = 0.5, scaled by 4
    assert comp == pytest.approx(0.125, rel=1e-15)


def test_kkt_stationarity_sign_of_each_term():
    # a KKT point: g = J_E^T lam_E + J_I^T lam_I + mu exactly, so r = 0 whatever the scale
    JE = np.array([[1.0, 2.0]])
    JI = np.array([[0.0, 1.0]])
    lam_e, lam_i, mu = np.array([3.0]), np.array([0.5]), np.array([-1.0, 0.0])
    g = JE.T @ lam_e + JI.T @ lam_i + mu  # [2, 6.5]
    x = np.array([1.0, 0.0])
    stat, comp = _kkt(x, g, JE, JI, np.array([0.0]), lam_e, lam_i, mu, np.array([-5.0, -5.0]),
                      np.array([1.0, 5.0]))
    assert stat == 0.0
    assert comp == 0.0  # c_I = 0 and x_0 at its upper bound where mu_0 < 0


# -- complementarity ------------------------------------------------------------------------------


def test_complementarity_of_inequalities():
    # max |lam_I c_I| = max(|2 * 0.5|, |-1 * 3|) = 3 (no bound multiplier active)
    comp = _complementarity(np.zeros(2), np.array([0.5, 3.0]), np.array([2.0, -1.0]),
                            np.zeros(2), -np.ones(2), np.ones(2))
    assert comp == 3.0


def test_complementarity_of_bounds_uses_the_side_of_the_multiplier():
    # mu > 0 belongs to the lower bound: distance x - lb; mu < 0 to the upper: ub - x.
    # x = [0.5, 0.25] in [0, 2] x [-1, 1]: mu_0 = 0.5 -> 0.5 * 0.5 = 0.25 (and not
    # 0.5 * (2 - 0.5) = 0.75); mu_1 = -2 -> 2 * (1 - 0.25) = 1.5 (and not 2 * 1.25 = 2.5)
    x = np.array([0.5, 0.25])
    lb, ub = np.array([0.0, -1.0]), np.array([2.0, 1.0])
    assert _complementarity(x, E0, E0, np.array([0.5, 0.0]), lb, ub) == 0.25
    assert _complementarity(x, E0, E0, np.array([0.0, -2.0]), lb, ub) == 1.5
    assert _complementarity(x, E0, E0, np.array([0.5, -2.0]), lb, ub) == 1.5
    # the larger of the two kinds is returned
    assert _complementarity(x, np.array([4.0]), np.array([1.0]), np.array([0.5, -2.0]), lb,
                            ub) == 4.0


def test_complementarity_of_a_unit_bound_multiplier():
    # mu = 1 exactly at the lower bound's side: 1 * (x - lb) = 0.5
    assert _complementarity(np.array([0.5]), E0, E0, np.array([1.0]), np.zeros(1),
                            np.full(1, 4.0)) == 0.5


def test_complementarity_ignores_inactive_bounds():
    # mu = 0 where the distance to either bound is infinite: no inf * 0 = NaN
    x = np.array([1.0, 2.0])
    inf = np.full(2, np.inf)
    assert _complementarity(x, E0, E0, np.zeros(2), -inf, inf) == 0.0


# -- the first-order stop -------------------------------------------------------------------------


def _opts(**kw):
    return SQPOptions(**kw)


def _stat_call(stat, f=0.5, g=(1.0, 0.0), d=(0.0, 0.0), ce=(), ci=(), lam_e=(), lam_i=(),
               ok=True, opts=None):
    return _stationary(stat, f, np.array(g), np.array(d), np.array(ce, dtype=float),
                       np.array(ci, dtype=float), np.array(lam_e, dtype=float),
                       np.array(lam_i, dtype=float), ok, opts or _opts())


def test_stationary_at_tol_exactly():
    o = _opts(tol=1e-6)
    # at tol exactly, even with a large predicted change (|g.d| = 1)
    assert _stat_call(1e-6, d=(1.0, 0.0), opts=o)
    # just above tol and a predicted change far above ftol: not stationary
    assert not _stat_call(1.0000001e-6, d=(1.0, 0.0), opts=o)


def test_stationary_needs_a_solved_qp():
    assert not _stat_call(0.0, ok=False)


def test_stationary_slack_needs_a_negligible_predicted_change():
    o = _opts(tol=1e-6, ftol=1e-9)
    # stat = 10 tol exactly, prediction 0: stationary by the slack
    assert _stat_call(STATIONARITY_SLACK * 1e-6, opts=o)
    # beyond 10 tol: never
    assert not _stat_call(1.01e-5, opts=o)
    # |g.d| = |1 * (-0.5e-9)| = 0.5e-9 <= ftol * max(1, |f| = 0.5) = 1e-9: stationary
    assert _stat_call(5e-6, d=(-0.5e-9, 0.0), opts=o)
    # |g.d| = 1e-9 = ftol * max(1, |f|) exactly: still stationary
    assert _stat_call(5e-6, d=(-1e-9, 0.0), opts=o)
    # |g.d| = 1.5e-9 > 1e-9: not (with max(2, |f|) it would pass)
    assert not _stat_call(5e-6, d=(-1.5e-9, 0.0), opts=o)
    # a large |f| scales the allowance: 1.5e-9 <= 1e-9 * 3
    assert _stat_call(5e-6, f=-3.0, d=(-1.5e-9, 0.0), opts=o)


def test_stationary_prediction_counts_each_constraint_term():
    o = _opts(tol=1e-6, ftol=1e-9)
    # |lam_E| . |c_E| = |-2| * |-0.4e-9| = 0.8e-9 <= 1e-9, but with |g.d| = 0.3e-9 added,
    # 1.1e-9 > 1e-9
    assert _stat_call(5e-6, ce=(-0.4e-9,), lam_e=(-2.0,), opts=o)
    assert not _stat_call(5e-6, d=(0.3e-9, 0.0), ce=(-0.4e-9,), lam_e=(-2.0,), opts=o)
    # the same with the inequality term |lam_I| . |c_I|
    assert _stat_call(5e-6, ci=(-0.4e-9,), lam_i=(2.0,), opts=o)
    assert not _stat_call(5e-6, d=(0.3e-9, 0.0), ci=(-0.4e-9,), lam_i=(2.0,), opts=o)
    # both constraint kinds together: 0.8e-9 + 0.8e-9 > 1e-9
    assert not _stat_call(5e-6, ce=(-0.4e-9,), lam_e=(-2.0,), ci=(-0.4e-9,), lam_i=(2.0,),
                          opts=o)


# -- the contraction estimate ---------------------------------------------------------------------


def _est(theta, stat, tol=1e-6, **kw):
    x = kw.get("x", np.array([1.0, 1.0]))
    return _estimated_kkt(theta, stat, tol, x, kw.get("g", np.array([0.5, 0.0])), J0,
                          kw.get("JI", np.zeros((0, 2))), kw.get("ci", E0), E0,
                          kw.get("lam_i", E0), kw.get("mu", np.zeros(2)),
                          kw.get("lb", np.zeros(2)), kw.get("ub", np.full(2, 4.0)))


def test_estimate_is_the_geometric_tail():
    # theta / (1 - theta) * stat: 0.2 / 0.8 * 8e-6 = 2e-6
    est = _est(0.2, 8e-6)
    assert est is not None
    assert est[0] == pytest.approx(2e-6, rel=1e-14)
    assert est[1] == 0.0


def test_estimate_only_for_a_fast_contraction():
    assert _est(0.0, 1e-6) is None  # no contraction measured
    assert _est(-0.1, 1e-6) is None
    assert _est(THETA_MAX, 1e-6) is not None  # 0.25 is allowed: 1/3 * stat
    assert _est(THETA_MAX, 1e-6)[0] == pytest.approx(1e-6 / 3, rel=1e-14)
    assert _est(0.2500001, 1e-6) is None
    assert _est(0.5, 1e-6) is None


def test_estimate_only_close_to_a_kkt_point():
    # stat at x at most 30 tol
    assert _est(0.1, PREV_STAT_FACTOR * 1e-6) is not None
    assert _est(0.1, 3.0001e-5) is None
    assert _est(0.1, np.inf) is None


def test_estimate_complementarity_at_the_new_point():
    # |lam_I c_I(x_new)| = 2 * 0.25 = 0.5; |mu_1| (ub - x_new) = 1 * (4 - 1) = 3; scale
    # max(1, |g| = 0.5, |lam_I grad c_I| = 2 * 3 = 6) = 6 -> 3 / 6
    est = _est(0.1, 1e-6, JI=np.array([[3.0, 0.0]]), ci=np.array([0.25]), lam_i=np.array([2.0]),
               mu=np.array([0.0, -1.0]))
    assert est[1] == pytest.approx(0.5, rel=1e-15)


def _est_stop(stat_est, theta=0.2, f=0.5, f_new=0.5, d=(0.0, 0.0), ce=(), lam_e=(), ci=(),
              lam_i=(), opts=None):
    return _stationary_estimate(stat_est, theta, f, f_new, np.array([1.0, 0.0]), np.array(d),
                                np.array(ce, dtype=float), np.array(ci, dtype=float),
                                np.array(lam_e, dtype=float), np.array(lam_i, dtype=float),
                                opts or _opts(tol=1e-6, ftol=1e-9))


def test_estimated_stop_at_tol():
    assert _est_stop(1e-6, d=(1.0, 0.0))
    assert not _est_stop(1.0000001e-6, d=(1.0, 0.0))


def test_estimated_stop_with_slack_needs_a_small_tail():
    # theta = 0.2: tail = 0.25 * max(pred, |f_new - f|)
    assert _est_stop(STATIONARITY_SLACK * 1e-6)  # pred = 0, no change: tail 0
    assert not _est_stop(1.01e-5)
    # pred = |g.d| = 4e-9 -> tail 1e-9 <= ftol * max(1, 0.5): stops; 4.4e-9 -> 1.1e-9: not
    assert _est_stop(5e-6, d=(4e-9, 0.0))
    assert not _est_stop(5e-6, d=(-4.4e-9, 0.0))
    # the actual change counts when larger: |f_new - f| = 4.4e-9
    assert not _est_stop(5e-6, f=0.5, f_new=0.5 - 4.4e-9)
    assert _est_stop(5e-6, f=0.5, f_new=0.5 + 3.6e-9)
    # theta = 0.5: tail = 1 * 1.5e-9 > 1e-9 (0.5 / 1.5 would pass)
    assert not _est_stop(5e-6, theta=0.5, d=(1.5e-9, 0.0))
    # the allowance scales with |f_new| = 3 (not |f|): 4.4e-9 * 0.25 = 1.1e-9 <= 3e-9
    assert _est_stop(5e-6, f=-3.0, f_new=-3.0, d=(4.4e-9, 0.0))
    assert not _est_stop(5e-6, f=-3.0, f_new=0.5, d=(4.4e-9, 0.0))


def test_estimated_stop_prediction_counts_each_constraint_term():
    # |lam_E| |c_E| = 2 * 2e-9 = 4e-9 -> tail 1e-9: stops; plus |g.d| = 0.4e-9: not
    assert _est_stop(5e-6, ce=(-2e-9,), lam_e=(-2.0,))
    assert not _est_stop(5e-6, d=(0.4e-9, 0.0), ce=(-2e-9,), lam_e=(-2.0,))
    assert _est_stop(5e-6, ci=(-2e-9,), lam_i=(2.0,))
    assert not _est_stop(5e-6, d=(0.4e-9, 0.0), ci=(-2e-9,), lam_i=(2.0,))


# -- when the second-order correction is tried ----------------------------------------------------


def test_second_order_correction_limits_are_inclusive_above_only():
    d = np.array([10.0, 0.0])
    # |d| = 10: a correction of exactly 0.1 * 10 = 1 is tried, one of exactly 1e-7 * 10 is not
    assert _soc_worth_trying(d, d + np.array([0.0, SOC_MAX_RATIO * 10.0]))
    assert not _soc_worth_trying(d, d + np.array([0.0, SOC_MIN_RATIO * 10.0]))
    assert _soc_worth_trying(d, d + np.array([0.0, 2 * SOC_MIN_RATIO * 10.0]))
    # the correction is measured in the infinity norm of the difference, the step by |d|
    assert not _soc_worth_trying(d, d + np.array([0.0, 1.5]))
    assert _soc_worth_trying(d, d + np.array([0.0, -0.75]))
    assert _soc_worth_trying(-d, -d + np.array([0.0, 0.75]))


def test_second_order_correction_measured_against_a_short_step():
    # |d| = 0.01: a correction of 0.005 is half the step, too large (measured against 1 it
    # would look small)
    d = np.array([0.01, 0.0])
    assert not _soc_worth_trying(d, d + np.array([0.0, 0.005]))
    assert _soc_worth_trying(d, d + np.array([0.0, 0.0005]))
