"""The probabilistic study's samples and its re-check, read back from the study's record.

* The inner Monte Carlo draw uses the study's ``sampler`` (``StudyOptions.sampler``, default
  ``"sobol"``): the first 2^m points of a scrambled Sobol' sequence put exactly one point in
  each of the 2^m equal slices of every coordinate (a (0, m, 1)-net in each dimension; Dick &
  Pillichshammer 2010, Sec. 4.4), which a random sample of 16 does with probability
  16!/16^16 ~ 1e-6.
* The re-check (the module's docstring): ``P(g_i <= 0)`` estimated by the fraction of the
  independent sample's points with ``g_i <= 0``, with the Wilson 95 % score interval (Wilson
  1927, written out below); the mean flutter Mach number with its normal 95 % interval
  ``mean -+ 1.96 s / sqrt(n)`` (the textbook rounding of the 97.5 % quantile). The points are the record's ``check`` rows.
* ``seconds`` is the study's wall time, at most the time measured around the call; the options
  of the result record the reliability the study used (``StudyOptions.reliability`` None takes
  the problem file's ``[uncertainty].reliability``).

The study runs inside each test that needs it (no shared fixture), cheap settings.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from fuzzywing.study import StudyOptions
from fuzzywing.study.deterministic import constraint_names
from fuzzywing.study.model import uncertain_parameters
from fuzzywing.study.probabilistic import optimize_probabilistic, recheck
from fuzzywing.study.record import read_record
from fuzzywing.units import from_si

N = 16  # 2^4: one Sobol' point per sixteenth of each tolerance interval
Z95 = 1.959963984540054  # the standard normal's 97.5 % quantile


def _wilson(k, n, z=Z95):
    """Wilson's score interval, from Wilson (1927), Eq. for the bounds of p."""
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def test_a_short_run_samples_with_sobol_and_reports_its_recheck(example1, tmp_path):
    path = tmp_path / "evaluations.csv"
    opts = StudyOptions(n_samples=N, maxiter=1, recheck_samples=N, progress=False)
    t0 = time.perf_counter()
    res = optimize_probabilistic(example1, opts, record=path)
    elapsed = time.perf_counter() - t0
    df = read_record(path)

    # the inner sample: the start design's N points, Sobol'-stratified in each design offset
    assert StudyOptions().sampler == "sobol"
    start = df[df["stage"] == "start"]
    assert len(start) == N
    for i, v in enumerate(example1.design.variables):
        x0 = float(from_si(example1.design.x0[i], v.unit))
        tol = float(from_si(example1.design.tolerance[i], v.unit))
        # each design variable is uniform over x0 -+ tolerance (the module's docstring)
        u = (start[f"{v.name} [{v.unit}]"].to_numpy() - (x0 - tol)) / (2.0 * tol)
        assert np.all((u > 0.0) & (u < 1.0))
        assert sorted(np.floor(u * N).astype(int).tolist()) == list(range(N)), v.name

    # the re-check: its statistics from its own points
    check = df[df["stage"] == "check"]
    assert len(check) == N == res.check["samples"]
    for name, p in res.check["probability"].items():
        k = int((check[f"g.{name}"] <= 0.0).sum())
        assert p["estimate"] == k / N
        assert p["ci"] == pytest.approx(list(_wilson(k, N)), abs=1e-12)
    m = check["flutter_mach"].to_numpy()
    half = 1.96 * m.std(ddof=1) / math.sqrt(N)  # the textbook 95 % normal interval
    assert res.check["flutter_mach_mean"] == pytest.approx(m.mean(), rel=1e-12)
    assert res.check["flutter_mach_mean_ci"] == pytest.approx(
        [m.mean() - half, m.mean() + half], rel=1e-12)
    assert res.check["flutter_mach_std"] == pytest.approx(m.std(ddof=1), rel=1e-12)

    # the wall time, and the reliability target used
    assert 0.0 < res.seconds <= elapsed
    assert 0.0 < res.summary()["seconds"] <= elapsed + 1e-3
    r = example1.raw["uncertainty"]["reliability"]
    assert StudyOptions().reliability is None and 0.0 < r < 1.0
    assert res.options["reliability"] == r
    assert res.summary()["options"]["reliability"] == r
    assert res.check["reliability"] == r


def test_the_recheck_sample_is_fixed_by_the_seed(example1):
    # every random stream of a study comes from StudyOptions.seed: the same seed gives the same
    # re-check, another seed another sample
    opts = StudyOptions(recheck_samples=N, progress=False)
    names = constraint_names(example1)
    keys = uncertain_parameters(example1, opts.uncertain)
    x = example1.design.x0
    a = recheck(example1, x, opts, names, keys, 0.99)
    b = recheck(example1, x, opts, names, keys, 0.99)
    c = recheck(example1, x, opts.replace(seed=opts.seed + 1), names, keys, 0.99)
    assert a == b
    assert a["flutter_mach_mean"] != c["flutter_mach_mean"]
