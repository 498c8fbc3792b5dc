"""Deterministic Example 1: every optimizer reaches the same optimum, every constraint met."""

import numpy as np
import pytest

from fuzzywing.study import StudyOptions, optimize_deterministic

# The SQP with OSQP is the reference; the others must agree with it. Stated tolerance: 1e-4
# relative in the design and the flutter Mach number (the optimizers stop on their own KKT or
# step tests at 1e-6; the penalty method approaches the boundary from outside).
AGREE = 1e-4


@pytest.fixture(scope="module")
def reference(example1):
    return optimize_deterministic(example1, StudyOptions(method="sqp", qp_solver="osqp"))


def test_reference_is_a_feasible_improvement(example1, reference):
    assert reference.success, reference.message
    assert reference.feasible
    assert max(reference.constraints.values()) <= 1e-6
    # the optimum must improve on the initial design's flutter Mach number
    assert reference.objective > reference.history["flutter_mach"].iloc[0] * 1.05
    # optimum inside the bounds
    assert np.all(reference.x >= example1.design.lower)
    assert np.all(reference.x <= example1.design.upper)
    # at least one constraint or bound is active (otherwise the flutter Mach would keep rising)
    at_bound = np.isclose(reference.x, example1.design.lower) | np.isclose(
        reference.x, example1.design.upper)
    assert reference.active or at_bound.any()


@pytest.mark.parametrize("method,qp", [("sqp", "clarabel"), ("slsqp", None), ("penalty", None)])
def test_optimizers_agree(example1, reference, method, qp):
    opts = StudyOptions(method=method, qp_solver=qp or "osqp")
    res = optimize_deterministic(example1, opts)
    assert res.feasible, res.constraints
    np.testing.assert_allclose(res.x, reference.x, rtol=AGREE)
    assert res.objective == pytest.approx(reference.objective, rel=AGREE)
    assert set(res.active) == set(reference.active)


def test_summary_is_in_paper_units(example1, reference):
    s = reference.summary()
    ft = 0.3048
    assert s["x"]["T"] == {"value": pytest.approx(reference.x[0] / ft), "unit": "ft"}
    assert s["nfev"] > 0 and s["nit"] >= 1
    assert list(reference.history.columns) == ["iteration", "flutter_mach", "maxcv"]


def test_nan_constraints_are_not_feasible():
    from fuzzywing.study.deterministic import FEAS_TOL, is_feasible

    assert is_feasible({"a": -1.0, "b": FEAS_TOL})
    assert not is_feasible({"a": -1.0, "b": float("nan")})
    assert not is_feasible({"a": 2 * FEAS_TOL})


def test_divergent_wing_is_not_reported_feasible(tmp_path):
    # fifty times the air density of Table 1 makes the wing statically divergent: the trim has no
    # equilibrium and its constraints are NaN, which must not pass for satisfied
    import warnings
    from importlib.resources import files

    import fuzzywing as fw

    text = (files("fuzzywing") / "problems" / "example1.toml").read_text()
    path = tmp_path / "divergent.toml"
    path.write_text(text.replace('density = "7.36e-4 lbf*s**2/ft**4"',
                                 'density = "3.68e-2 lbf*s**2/ft**4"', 1))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = optimize_deterministic(fw.load_problem(path),
                                     StudyOptions(method="slsqp", maxiter=5))
    assert any(np.isnan(v) for v in res.constraints.values())
    assert not res.feasible


def test_the_nominal_parameters_come_from_the_deterministic_mode(example1, monkeypatch):
    # a spy on uncertainty's Deterministic.values: the deterministic study evaluates the kernel
    # at the nominal point of the study's uncertain parameters, as the mode gives it
    import fuzzywing.study.deterministic as det
    from uncertainty import Deterministic

    seen, calls = [], []
    values, kernel = Deterministic.values, det.kernel_outputs

    def spy_values(self, inputs):
        out = values(self, inputs)
        seen.append(out)
        return out

    def spy_kernel(problem, xs, params=None, **kwargs):
        calls.append(params)
        return kernel(problem, xs, params, **kwargs)

    monkeypatch.setattr(Deterministic, "values", spy_values)
    monkeypatch.setattr(det, "kernel_outputs", spy_kernel)
    optimize_deterministic(example1, StudyOptions(maxiter=2))
    assert len(seen) == 1 and set(seen[0]) == {"material.youngs_modulus", "material.shear_modulus",
                                               "material.density", "flight.density"}
    nominal = example1.nominal()
    assert all(seen[0][k] == nominal[k] for k in seen[0])  # the file's nominal values, exactly
    assert calls and all(p is seen[0] for p in calls)


def test_penalty_maxiter_bounds_the_whole_run(example1):
    # maxiter bounds the penalty method's inner iterations too: two subproblems of at most two
    # inner iterations each cannot reach the optimum, and say so
    res = optimize_deterministic(example1, StudyOptions(method="penalty", maxiter=2))
    assert not res.success
    assert res.nit <= 2
    # each inner L-BFGS-B iteration takes a few evaluations of the (value, gradient) pair;
    # without the inner bound the first subproblem alone took hundreds
    assert res.nfev <= 2 * 2 * 20
