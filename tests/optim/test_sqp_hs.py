"""SQP on the Hock-Schittkowski problems, through both QP back-ends.

Acceptance: the known optimum f* (closed form or printed in Hock & Schittkowski 1981) to 1e-6
relative (absolute near f* = 0), and every constraint and bound satisfied to 1e-7.
"""

import numpy as np
import pytest

import optim
from optim.testing import HS_PROBLEMS

F_REL_TOL = 1e-6
FEAS_TOL = 1e-7


def test_collection_covers_the_required_kinds():
    probs = list(HS_PROBLEMS.values())
    assert len(probs) >= 20
    assert all(2 <= p.n <= 15 for p in probs)
    for kind in ("eq", "ineq", "bounds"):
        assert sum(kind in p.kinds for p in probs) >= 5, kind


@pytest.mark.parametrize("name", sorted(HS_PROBLEMS))
def test_known_minimiser_matches_known_value(name):
    # guards the transcription: the printed x* must give the printed f* and be feasible
    p = HS_PROBLEMS[name]
    if p.x_star is None:
        pytest.skip("no minimiser given")
    assert p.f_error(p.fun(p.x_star)) < 3e-5
    assert p.maxcv(p.x_star) < 2e-5


@pytest.mark.parametrize("qp_solver", ["osqp", "clarabel"])
@pytest.mark.parametrize("name", sorted(HS_PROBLEMS))
def test_sqp_reaches_known_optimum(name, qp_solver):
    p = HS_PROBLEMS[name]
    res = optim.minimize(p.fun, p.x0, bounds=p.bounds, constraints=p.constraints(),
                         method="sqp", options={"qp_solver": qp_solver})
    assert res.success, res.message
    assert res.status == 0
    assert p.f_error(res.fun) <= F_REL_TOL, (res.fun, p.f_star)
    assert p.maxcv(res.x) <= FEAS_TOL
    assert abs(res.fun - p.fun(res.x)) <= 1e-12 * max(1.0, abs(res.fun))
    assert res.maxcv == pytest.approx(res.maxcv)  # present and a number
    # documented test: stationarity <= tol (1e-6), or <= 10 tol with a negligible predicted change
    assert np.isfinite(res.kkt_residual()) and res.kkt_residual() <= 1e-5
