"""The penalty (SUMT) method on the Hock-Schittkowski problems and its options."""

import numpy as np
import pytest

import optim
from optim.testing import HS_PROBLEMS

F_REL_TOL = 1e-4  # the acceptance tolerance of the penalty method
FEAS_TOL = 1e-6

#: Problems where the penalty method ends at another stationary point, with the reason found.
KNOWN_FAILURES = {
    # the first penalty (r0 scaled by |f(x0)|) is strong enough to pull the iterates into the
    # basin of HS15's other local minimum, (-0.7921, -1.2624) with f = 360.3798
    "hs015": "converges to the other local minimum (f = 360.38)",
    # the iterates leave the basin of the global optimum and settle in another local minimum
    # (f = 2.1897) of the quartic objective on the constraint surface
    "hs060": "converges to a different local minimum (f = 2.1897)",
}


def _cases():
    for name in sorted(HS_PROBLEMS):
        p = HS_PROBLEMS[name]
        if not p.smooth:
            continue
        marks = []
        if name in KNOWN_FAILURES:
            marks.append(pytest.mark.xfail(reason=KNOWN_FAILURES[name], strict=True))
        yield pytest.param(name, marks=marks)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("name", list(_cases()))
def test_penalty_reaches_known_optimum(name):
    p = HS_PROBLEMS[name]
    res = optim.minimize(p.fun, p.x0, bounds=p.bounds, constraints=p.constraints(),
                         method="penalty")
    assert res.success, res.message
    assert p.f_error(res.fun) <= F_REL_TOL, (res.fun, p.f_star)
    assert p.maxcv(res.x) <= FEAS_TOL


def test_extended_interior_penalty_reaches_optimum():
    # HS43 (Rosen-Suzuki), inequalities only, f* = -44 at (0, 1, 2, -1)
    p = HS_PROBLEMS["hs043"]
    res = optim.minimize(p.fun, p.x0, constraints=p.constraints(), method="penalty",
                         options={"penalty_type": "interior"})
    assert res.success, res.message
    assert p.f_error(res.fun) <= F_REL_TOL
    assert p.maxcv(res.x) <= FEAS_TOL
    # r decreases from one subproblem to the next
    r = res.history_frame()["penalty"].to_numpy()
    assert np.all(np.diff(r) < 0)


def test_extended_penalty_is_twice_differentiable_at_the_transition():
    from optim.penalty import _ext_phi

    eps = 0.3
    c = np.array([eps - 1e-7, eps + 1e-7])
    val, der = _ext_phi(c, eps)
    assert val[0] == pytest.approx(val[1], rel=1e-6)
    assert der[0] == pytest.approx(der[1], rel=1e-5)
    # second derivative by differences of the derivative on each side: 2 / eps^3 on both
    h = 1e-5
    for side in (-1, 1):
        cc = np.array([eps + side * 2 * h, eps + side * 3 * h])
        _, d = _ext_phi(cc, eps)
        assert (d[1] - d[0]) / (side * h) == pytest.approx(2 / eps**3, rel=1e-3)


def test_penalty_options_are_checked():
    with pytest.raises(ValueError, match="unknown penalty_type 'inside'.*exterior, interior"):
        optim.minimize(lambda x: x @ x, [1.0, 1.0], method="penalty",
                       options={"penalty_type": "inside"})
    with pytest.raises(ValueError, match="unknown option.*'qp_solver'.*valid options"):
        optim.minimize(lambda x: x @ x, [1.0, 1.0], method="penalty",
                       options={"qp_solver": "osqp"})


def test_penalty_reports_infeasible_problem():
    cons = [{"type": "ineq", "fun": lambda x: 1.0 - x[0] ** 2 - x[1] ** 2},
            {"type": "ineq", "fun": lambda x: x[0] + x[1] - 3.0}]
    res = optim.minimize(lambda x: x[0] ** 2 + x[1], [0.5, 0.5], constraints=cons,
                         method="penalty")
    assert not res.success
    assert res.maxcv > 0.1
