"""Probabilistic study: the optimum meets its reliability target by an independent re-check."""

import pytest

from fuzzywing.study import StudyOptions, optimize_deterministic
from fuzzywing.study.probabilistic import optimize_probabilistic


@pytest.fixture(scope="module")
def reliable(example1):
    return optimize_probabilistic(example1, StudyOptions(n_samples=64, recheck_samples=2000))


def test_reliability_target_met_by_independent_sample(example1, reliable):
    assert reliable.success, reliable.message
    r = example1.reliability
    for name, p in reliable.check["probability"].items():
        # the target lies inside or below the 95 % interval of the independent estimate
        assert p["ci"][1] >= r, (name, p)
    assert reliable.feasible


def test_mean_is_inside_its_interval_and_below_nominal_optimum(example1, reliable):
    lo, hi = reliable.check["flutter_mach_mean_ci"]
    assert lo <= reliable.check["flutter_mach_mean"] <= hi
    det = optimize_deterministic(example1)
    # chance constraints keep a margin from the active limits: no higher mean than the
    # nominal optimum's value (plus the sampling error of the mean)
    assert reliable.objective <= det.objective + 3 * (hi - lo)


def test_common_random_numbers_make_it_repeatable(example1):
    opts = StudyOptions(n_samples=16, recheck_samples=50, maxiter=3)
    a = optimize_probabilistic(example1, opts)
    b = optimize_probabilistic(example1, opts)
    assert a.objective == b.objective
    assert (a.x == b.x).all()


def test_the_samples_reach_the_kernel_through_the_monte_carlo_mode(example1, monkeypatch):
    # a spy on uncertainty's MonteCarlo.draw and on the kernel calls: every parameter sample
    # the study evaluates is one that the Monte Carlo mode drew (the inner sample at every
    # design, then the independent re-check)
    import numpy as np

    import fuzzywing.study.parallel as parallel
    from uncertainty import MonteCarlo

    draws, calls = [], []
    draw, kernel = MonteCarlo.draw, parallel.analyze

    def spy_draw(self, inputs):
        out = draw(self, inputs)
        draws.append(out)
        return out

    def spy_kernel(problem, x=None, params=None, **kwargs):  # the study layer's kernel calls
        calls.append(params)
        return kernel(problem, x=x, params=params, **kwargs)

    monkeypatch.setattr(MonteCarlo, "draw", spy_draw)
    monkeypatch.setattr(parallel, "analyze", spy_kernel)
    opts = StudyOptions(n_samples=16, recheck_samples=40, maxiter=2)
    optimize_probabilistic(example1, opts)
    assert [len(next(iter(d.values()))) for d in draws] == [16, 40]
    assert calls
    def tiles(v, drawn):  # v is the drawn sample repeated for each design of the call
        n = drawn.size
        return v.size % n == 0 and np.array_equal(v.reshape(-1, n),
                                                  np.broadcast_to(drawn, (v.size // n, n)))

    for params in calls:
        assert params and any(all(tiles(v, d[key]) for key, v in params.items()) for d in draws)
