"""Monte Carlo against closed forms; samplers; confidence intervals; bad input."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from uncertainty import InputError, Interval, MonteCarlo, UnknownNameError, propagate
from uncertainty.montecarlo import clopper_pearson_interval, draw_uniforms, wilson_interval

# Y = 2 X1 - 3 X2 + 1 with X1 ~ N(1, 0.5), X2 ~ N(2, 0.2) independent:
# E[Y] = 2 - 6 + 1 = -3, Var[Y] = 4 (0.25) + 9 (0.04) = 1.36, P(Y > -2) = 1 - Phi(1 / sqrt(1.36))
MEAN, VAR = -3.0, 1.36
P_EXCEED = 1 - stats.norm.cdf(1 / math.sqrt(VAR))
INPUTS = {"x1": stats.norm(1.0, 0.5), "x2": stats.norm(2.0, 0.2)}


def linear(d):
    return {"y": 2 * d["x1"] - 3 * d["x2"] + 1}


@pytest.mark.parametrize("sampler", ["random", "lhs", "sobol"])
def test_linear_gaussian_against_exact(sampler):
    r = propagate(linear, INPUTS, MonteCarlo(n=20_000, sampler=sampler, seed=11))
    m = r.mean("y", confidence=0.99)
    assert m.ci.contains(MEAN) and m.ci.contains(m.estimate)
    s = r.std("y", confidence=0.99)
    assert s.ci.contains(math.sqrt(VAR)) and s.ci.contains(s.estimate)
    # the standard error formula itself: sd / sqrt(n)
    assert float(m.stderr) == pytest.approx(float(s.estimate) / math.sqrt(20_000))
    for method in ("wilson", "clopper-pearson"):
        p = r.probability(lambda smp: smp["y"] > -2.0, method=method, confidence=0.99)
        assert p.ci.contains(P_EXCEED) and p.ci.contains(p.estimate)
        assert p.n == 20_000 and 0 < p.k < p.n
    q = r.quantile(0.9, "y", confidence=0.99)
    assert q.ci.contains(MEAN + math.sqrt(VAR) * stats.norm.ppf(0.9))
    df = r.samples
    assert isinstance(df, pd.DataFrame) and list(df.columns) == ["x1", "x2", "y"]
    assert len(df) == 20_000


def test_gaussian_copula_correlation():
    # Var[X1 + X2] = s1^2 + s2^2 + 2 rho s1 s2 = 0.25 + 0.04 + 2 (0.6)(0.5)(0.2) = 0.41
    r = propagate(lambda d: {"s": d["x1"] + d["x2"]}, INPUTS,
                  MonteCarlo(n=40_000, seed=3, correlation={("x1", "x2"): 0.6}))
    v = float(r.std("s").estimate) ** 2
    assert v == pytest.approx(0.41, rel=0.03)  # se of a variance ~ sqrt(2/n) = 0.7 %
    rho = np.corrcoef(r.inputs["x1"], r.inputs["x2"])[0, 1]
    assert rho == pytest.approx(0.6, abs=0.02)
    with pytest.raises(InputError, match="positive definite"):
        propagate(linear, {**INPUTS, "x3": stats.norm()},
                  MonteCarlo(n=10, correlation=[[1, .9, -.9], [.9, 1, .9], [-.9, .9, 1]]))
    with pytest.raises(InputError, match="2x2"):
        propagate(linear, INPUTS, MonteCarlo(n=10, correlation=np.eye(3)))


def test_lhs_and_sobol_beat_random_on_a_smooth_function():
    # E[exp(0.3 X1 + 0.2 X2)] with X ~ N(0, 1) iid = exp((0.09 + 0.04) / 2) (lognormal mean)
    exact = math.exp(0.065)
    inputs = {"x1": stats.norm(), "x2": stats.norm()}

    def f(d):
        return {"y": np.exp(0.3 * d["x1"] + 0.2 * d["x2"])}

    rmse = {}
    for sampler in ("random", "lhs", "sobol"):
        errs = [float(propagate(f, inputs, MonteCarlo(n=512, sampler=sampler, seed=s))
                      .mean("y").estimate) - exact for s in range(20)]
        rmse[sampler] = math.sqrt(np.mean(np.square(errs)))
    assert rmse["lhs"] < 0.5 * rmse["random"]
    assert rmse["sobol"] < 0.5 * rmse["random"]


def test_binomial_intervals_agree_with_scipy():
    for k, n in ((0, 50), (3, 50), (25, 50), (50, 50), (123, 1000)):
        ref = stats.binomtest(k, n).proportion_ci(0.95, method="wilson")
        assert wilson_interval(k, n, 0.95) == pytest.approx((ref.low, ref.high), abs=1e-12)
        ref = stats.binomtest(k, n).proportion_ci(0.95, method="exact")
        assert clopper_pearson_interval(k, n, 0.95) == pytest.approx((ref.low, ref.high), abs=1e-10)


def test_common_random_numbers_remove_noise_from_differences():
    inputs = {"x": stats.norm(0, 1)}

    def shifted(theta):
        return lambda d: {"y": np.sin(d["x"]) + theta}

    crn = MonteCarlo(n=1000, seed=7)
    d_crn = (float(propagate(shifted(1.1), inputs, crn).mean().estimate)
             - float(propagate(shifted(1.0), inputs, crn).mean().estimate))
    assert d_crn == pytest.approx(0.1, abs=1e-12)  # same uniforms: only theta differs
    d_indep = (float(propagate(shifted(1.1), inputs, MonteCarlo(n=1000, seed=8)).mean().estimate)
               - float(propagate(shifted(1.0), inputs, MonteCarlo(n=1000, seed=9)).mean().estimate))
    assert abs(d_indep - 0.1) > 1e-4  # sampling noise of order sd/sqrt(n) = 0.02


@pytest.mark.parametrize("sampler", ["random", "lhs", "sobol"])
def test_samples_depend_on_seed_not_on_chunking(sampler):
    r1 = propagate(linear, INPUTS, MonteCarlo(n=23_000, sampler=sampler, seed=2, chunk_size=300))
    r2 = propagate(linear, INPUTS, MonteCarlo(n=23_000, sampler=sampler, seed=2))
    np.testing.assert_array_equal(r1.outputs["y"], r2.outputs["y"])
    r3 = propagate(linear, INPUTS, MonteCarlo(n=23_000, sampler=sampler, seed=3))
    assert not np.array_equal(r1.outputs["y"], r3.outputs["y"])
    # the first n samples of a longer random run are those of a shorter one (streams per block)
    if sampler == "random":
        short = draw_uniforms(12_345, 2, "random", seed=5)
        long = draw_uniforms(30_000, 2, "random", seed=5)
        np.testing.assert_array_equal(long[:10_000], short[:10_000])


def test_lhs_stratification():
    a = draw_uniforms(1000, 3, "lhs", seed=1)
    # LHS strata: each of n equal bins of each margin holds exactly one point
    counts = np.array([np.bincount((a[:, j] * 1000).astype(int), minlength=1000) for j in range(3)])
    assert np.all(counts == 1)


def test_bad_monte_carlo_input():
    with pytest.raises(InputError, match="FuzzyAlphaCut"):
        propagate(linear, {"x1": Interval(0, 1), "x2": 1.0}, MonteCarlo(n=10))
    with pytest.raises(UnknownNameError, match="sampler"):
        propagate(linear, INPUTS, MonteCarlo(n=10, sampler="halton"))
    with pytest.raises(InputError, match="n >= 2"):
        propagate(linear, INPUTS, MonteCarlo(n=1))
    r = propagate(linear, INPUTS, MonteCarlo(n=100, seed=0))
    with pytest.raises(InputError, match="100 booleans"):
        r.probability(lambda s: s["y"][:10] > 0)
    with pytest.raises(UnknownNameError):
        r.probability(lambda s: s["y"] > 0, method="agresti")


def test_convergence_rates_of_the_samplers():
    # RMS error of the mean of exp(0.3 X1 + 0.2 X2) over 16 seeds at n = 256 ... 4096: random
    # sampling converges as n^-1/2 (central limit theorem); scrambled Sobol on a smooth
    # integrand much faster (Owen 1997: n^-3/2 (log n)^((d-1)/2) for smooth f, here
    # observed near n^-1 at these n, where the Gaussian tails still dominate).
    exact = math.exp(0.065)
    inputs = {"x1": stats.norm(), "x2": stats.norm()}

    def f(d):
        return {"y": np.exp(0.3 * d["x1"] + 0.2 * d["x2"])}

    ns = np.array([256, 1024, 4096])
    slopes = {}
    for sampler in ("random", "sobol"):
        rmse = []
        for n in ns:
            errs = [float(propagate(f, inputs, MonteCarlo(n=int(n), sampler=sampler, seed=s))
                          .mean().estimate) - exact for s in range(16)]
            rmse.append(math.sqrt(np.mean(np.square(errs))))
        slopes[sampler] = np.polyfit(np.log(ns), np.log(rmse), 1)[0]
    assert -0.7 < slopes["random"] < -0.3
    assert slopes["sobol"] < -0.8


def test_binomial_interval_coverage_exact():
    # Coverage of a 95 % interval at true p: sum over k of Binomial(n, p) pmf where p is inside
    # the interval of k. Clopper-Pearson never covers less than 95 % (it inverts exact tests);
    # Wilson stays close to 95 % on average (Brown, Cai & DasGupta, Statist. Sci. 16 (2001)).
    n = 60
    ks = np.arange(n + 1)
    cov_w = []
    for p in np.linspace(0.05, 0.95, 19):
        pmf = stats.binom.pmf(ks, n, p)
        cp = [clopper_pearson_interval(int(k), n) for k in ks]
        wi = [wilson_interval(int(k), n) for k in ks]
        cov_cp = sum(w for w, (lo, hi) in zip(pmf, cp, strict=True) if lo <= p <= hi)
        cov_w.append(sum(w for w, (lo, hi) in zip(pmf, wi, strict=True) if lo <= p <= hi))
        assert cov_cp >= 0.95 - 1e-12
    assert 0.93 < np.mean(cov_w) < 0.97


def test_draw_samples_are_the_inputs_a_run_evaluates():
    # MonteCarlo.draw gives the samples that MonteCarlo.run evaluates (same sampler, seed and
    # correlation), so a caller can evaluate them itself at several points
    from scipy import stats

    inputs = {"a": stats.norm(1.0, 0.1), "b": stats.uniform(-2.0, 4.0), "c": 3.0}
    for sampler in ("random", "lhs", "sobol"):
        mc = MonteCarlo(n=64, sampler=sampler, seed=7, correlation={("a", "b"): 0.5})
        run = mc.run(lambda x: {"y": x["a"] + x["b"] * x["c"]}, inputs)
        drawn = mc.draw(inputs)
        assert set(drawn) == {"a", "b", "c"}
        for k in drawn:
            np.testing.assert_array_equal(drawn[k], run.inputs[k])
        np.testing.assert_array_equal(run.outputs["y"], drawn["a"] + drawn["b"] * drawn["c"])
        assert np.all((drawn["b"] > -2.0) & (drawn["b"] < 2.0)) and np.all(drawn["c"] == 3.0)


def test_non_finite_outputs_are_reported_with_their_count():
    # a model that fails (NaN) on 10 % of the samples: the estimates refuse to average them
    # away, and say how many there are (the mean once said "interval bounds must not be NaN")
    from uncertainty import ModelOutputError

    def model(x):
        y = x["a"].copy()
        y[y > 0.9] = np.nan
        return {"y": y}

    res = MonteCarlo(n=200, seed=1).run(model, {"a": stats.uniform(0, 1)})
    count = int(np.count_nonzero(np.isnan(res.outputs["y"])))
    assert count > 0
    for estimate in (res.mean, res.std, lambda o: res.quantile(0.5, o)):
        with pytest.raises(ModelOutputError, match=f"not finite in {count} of its 200"):
            estimate("y")
    # a comparison with NaN is False: the event would be undercounted without the check
    with pytest.raises(ModelOutputError, match="allow_nonfinite"):
        res.probability(lambda s: s["y"] > 0.5)
    p = res.probability(lambda s: np.isnan(s["y"]) | (s["y"] > 0.5), allow_nonfinite=True)
    assert p.k == int(np.count_nonzero(res.inputs["a"] > 0.5))


# -- the estimators' intervals: width by hand, coverage over many seeds ------------------------

#: The standard normal's 97.5 % point (tables, e.g. Abramowitz & Stegun 26.2.23's inverse).
Z975 = 1.959963984540054


def _run(n, seed, dist):
    return MonteCarlo(n=n, seed=seed).run(lambda x: {"y": x["a"]}, {"a": dist})


def test_mean_interval_is_z_times_the_standard_error():
    res = _run(37, 3, stats.norm(2.0, 0.5))
    y = [float(v) for v in res.outputs["y"]]
    n = len(y)
    xbar = sum(y) / n
    s = math.sqrt(sum((v - xbar) ** 2 for v in y) / (n - 1))  # the unbiased variance's root
    est = res.mean("y")
    assert float(est.estimate) == pytest.approx(xbar, rel=1e-13)
    assert float(est.stderr) == pytest.approx(s / math.sqrt(n), rel=1e-12)
    assert float(est.ci.lo) == pytest.approx(xbar - Z975 * s / math.sqrt(n), rel=1e-12)
    assert float(est.ci.hi) == pytest.approx(xbar + Z975 * s / math.sqrt(n), rel=1e-12)


def test_std_error_is_the_delta_method_of_the_fourth_moment():
    # normal data: m4 = 3 sigma^4, so se(s) = sqrt((3 - 1) sigma^4 / (4 n sigma^2)) =
    # sigma / sqrt(2 n) (e.g. Kendall & Stuart, Vol. 1, 10.8); n = 20000 leaves the fourth
    # moment's sampling error at about 2 %
    n = 20000
    res = _run(n, 11, stats.norm(0.0, 3.0))
    est = res.std("y")
    assert float(est.stderr) == pytest.approx(float(est.estimate) / math.sqrt(2 * n), rel=0.08)
    assert float(est.ci.hi - est.ci.lo) == pytest.approx(2 * Z975 * float(est.stderr), rel=1e-12)


def test_median_interval_is_between_the_40th_and_61st_order_statistics():
    # distribution-free 95 % interval of the median for n = 100: order statistics 40 and 61,
    # the ranks n/2 -+ 0.98 sqrt(n) rounded outward (Conover, Practical Nonparametric
    # Statistics, 3rd ed., Sec. 3.2)
    res = _run(100, 5, stats.uniform(0.0, 1.0))
    y = np.sort(res.outputs["y"])
    est = res.quantile(0.5, "y")
    assert float(est.ci.lo) == y[39] and float(est.ci.hi) == y[60]


def _coverage(estimate, truth, n, reps, dist, seed0=1000):
    """Fraction of ``reps`` seeded runs whose 95 % interval of ``estimate`` holds ``truth``."""
    hits = 0
    for r in range(reps):
        ci = estimate(_run(n, seed0 + r, dist)).ci
        hits += float(ci.lo) <= truth <= float(ci.hi)
    return hits / reps


#: (name, estimator, truth, distribution): the mean and standard deviation of N(1, 2^2) and
#: the median of U(0, 1).
ESTIMATORS = [
    ("mean", lambda r: r.mean("y"), 1.0, stats.norm(1.0, 2.0)),
    ("std", lambda r: r.std("y"), 2.0, stats.norm(1.0, 2.0)),
    ("median", lambda r: r.quantile(0.5, "y"), 0.5, stats.uniform(0.0, 1.0)),
]


@pytest.mark.parametrize("name,estimate,truth,dist", ESTIMATORS, ids=[e[0] for e in ESTIMATORS])
def test_intervals_cover_about_95_percent(name, estimate, truth, dist):
    # 300 seeds of n = 200: the binomial standard deviation of the coverage is 1.3 %, so
    # [0.90, 0.99] is about -4 to +3 of them around 95 %. An interval half as wide covers
    # about 68 %, one twice as wide nearly 100 %: both fail
    cov = _coverage(estimate, truth, 200, 300, dist)
    assert 0.90 <= cov <= 0.99, (name, cov)


@pytest.mark.slow
@pytest.mark.parametrize("name,estimate,truth,dist", ESTIMATORS, ids=[e[0] for e in ESTIMATORS])
def test_intervals_cover_95_percent_over_many_seeds(name, estimate, truth, dist):
    # 4000 seeds of n = 400: coverage standard deviation 0.34 %; the normal-theory mean and the
    # delta-method std are asymptotic (about 94.5-95 % at this n), the order-statistic median
    # interval is conservative (>= 95 % by construction)
    cov = _coverage(estimate, truth, 400, 4000, dist, seed0=50_000)
    assert 0.935 <= cov <= 0.965, (name, cov)


def _two_outputs(n=400, seed=9):
    """A run whose model returns a (n, 3) output and a scalar one, from two inputs."""
    def model(x):
        cols = np.stack([x["a"], 2.0 * x["a"] + x["b"], x["b"] ** 2], axis=1)
        return {"y": cols, "z": x["a"] - x["b"]}

    return MonteCarlo(n=n, seed=seed).run(model, {"a": stats.norm(1.0, 0.5),
                                                  "b": stats.uniform(0.0, 2.0)})


def test_estimates_of_a_vector_output_are_per_column_and_name_their_confidence():
    # the estimators reduce over the samples only (axis 0), column by column; compared with
    # numpy applied to each column alone, at a confidence other than the default
    res = _two_outputs()
    y = res.outputs["y"]
    n = y.shape[0]
    z90 = 1.6448536269514722  # the standard normal's 95 % point (tables)
    mean = res.mean("y", confidence=0.9)
    std = res.std("y", confidence=0.9)
    med = res.quantile(0.5, "y", confidence=0.9)
    assert mean.confidence == std.confidence == med.confidence == 0.9
    for j in range(3):
        col = y[:, j]
        s = col.std(ddof=1)
        assert mean.estimate[j] == pytest.approx(col.mean(), rel=1e-13)
        assert mean.stderr[j] == pytest.approx(s / math.sqrt(n), rel=1e-12)
        assert mean.ci.hi[j] - mean.ci.lo[j] == pytest.approx(2 * z90 * s / math.sqrt(n),
                                                              rel=1e-10)
        m4 = np.mean((col - col.mean()) ** 4)
        assert std.estimate[j] == pytest.approx(s, rel=1e-13)
        assert std.stderr[j] == pytest.approx(math.sqrt((m4 - s**4) / (4 * n * s**2)),
                                              rel=1e-12)
        assert med.estimate[j] == pytest.approx(np.quantile(col, 0.5), rel=1e-13)
        # the order-statistic interval's ranks at 90 %: Binomial(n, 0.5) quantiles
        srt = np.sort(col)
        lo = int(stats.binom.ppf(0.05, n, 0.5))
        hi = int(stats.binom.ppf(0.95, n, 0.5)) + 1
        assert med.ci.lo[j] == srt[lo - 1] and med.ci.hi[j] == srt[hi - 1]
        assert med.stderr[j] == pytest.approx((srt[hi - 1] - srt[lo - 1]) / (2 * z90),
                                              rel=1e-12)
    # with two outputs the name is needed, and each name gives its own output
    with pytest.raises(InputError, match="name the output"):
        res.mean()
    assert float(res.mean("z").estimate) == pytest.approx(res.outputs["z"].mean(), rel=1e-13)


def test_quantile_levels_at_the_ends_and_beyond():
    res = _two_outputs(n=50)
    z = res.outputs["z"]
    assert float(res.quantile(0.0, "z").estimate) == z.min()
    assert float(res.quantile(1.0, "z").estimate) == z.max()
    # at the ends the interval reaches the extreme order statistic
    assert float(res.quantile(1.0, "z").ci.hi) == z.max()
    assert float(res.quantile(0.0, "z").ci.lo) == z.min()
    for q in (-0.01, 1.01, 2.0):
        with pytest.raises(InputError, match=r"quantile level must lie in \[0, 1\]"):
            res.quantile(q, "z")


def test_std_of_a_constant_output_has_zero_error():
    res = MonteCarlo(n=30, seed=2).run(lambda x: {"c": 0.0 * x["a"] + 3.0},
                                       {"a": stats.uniform(0.0, 1.0)})
    est = res.std("c")
    assert float(est.estimate) == 0.0 and float(est.stderr) == 0.0
    assert float(est.ci.lo) == 0.0 and float(est.ci.hi) == 0.0


def test_probability_estimate_and_interval_at_a_stated_confidence():
    res = _two_outputs(n=300, seed=4)
    k = int(np.count_nonzero(res.outputs["z"] > 0.0))
    for method, reference in (("wilson", wilson_interval),
                              ("clopper-pearson", clopper_pearson_interval)):
        p = res.probability(lambda s: s["z"] > 0.0, method=method, confidence=0.9)
        assert (p.k, p.n, p.confidence, p.method) == (k, 300, 0.9, method)
        assert p.estimate == k / 300
        assert (float(p.ci.lo), float(p.ci.hi)) == pytest.approx(reference(k, 300, 0.9),
                                                                 abs=1e-15)
    with pytest.raises(UnknownNameError, match="unknown probability interval method 'exact'"):
        res.probability(lambda s: s["z"] > 0.0, method="exact")


def test_inputs_and_outputs_by_name_and_the_errors_that_name_them():
    res = _two_outputs(n=100, seed=6)
    # an input is an output of the sampling too: its mean is the sample's
    assert float(res.mean("a").estimate) == pytest.approx(res.inputs["a"].mean(), rel=1e-13)
    with pytest.raises(UnknownNameError, match=r"unknown output 'w'; available: a, b, y, z"):
        res.mean("w")
    with pytest.raises(InputError, match=r"name the output: there are several \(y, z\)"):
        res.std()
    for c in (0.0, 1.0, 1.5, -0.2):
        with pytest.raises(InputError, match=r"confidence must lie in \(0, 1\)"):
            res.mean("z", confidence=c)


def test_the_non_finite_error_names_the_output_and_the_way_out():
    from uncertainty import ModelOutputError

    def model(x):
        y = x["a"].copy()
        y[:3] = np.inf
        return {"stress": y}

    res = MonteCarlo(n=20, seed=1).run(model, {"a": stats.uniform(0, 1)})
    with pytest.raises(ModelOutputError, match=r"output 'stress' is not finite in 3 of its 20 "
                                               r"samples \(first: 0, 1, 2\).*asked for$"):
        res.mean("stress")
    with pytest.raises(ModelOutputError, match="output 'stress'.*pass allow_nonfinite=True if "
                                               "the predicate decides for them$"):
        res.probability(lambda s: s["stress"] > 0.5)


def test_non_finite_samples_of_a_vector_output_are_counted_by_sample():
    # a (n, 3) output with NaN in some entries of 7 samples: 7 samples, the first five listed
    from uncertainty import ModelOutputError

    def model(x):
        y = np.stack([x["a"], x["a"] ** 2, -x["a"]], axis=1)
        y[[2, 4, 5, 8, 9, 11, 13], [0, 1, 2, 0, 1, 2, 1]] = np.nan
        return {"y": y}

    res = MonteCarlo(n=20, seed=3).run(model, {"a": stats.uniform(0, 1)})
    with pytest.raises(ModelOutputError, match=r"not finite in 7 of its 20 samples \(first: 2, "
                                               r"4, 5, 8, 9\);"):
        res.std("y")
