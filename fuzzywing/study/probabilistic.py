"""The probabilistic study: maximize a flutter-Mach statistic under chance constraints.

The uncertain parameters are random with the distributions of the problem file; each design
variable is uniform over its tolerance about the design. Inside the optimizer one fixed
Monte Carlo draw of ``n_samples`` (:meth:`uncertainty.MonteCarlo.draw`: common random
numbers) is evaluated at every design, so the estimates are smooth functions of the design.
The study maximizes the mean (or mean - k std) of the flutter Mach number subject to
``P(g_i <= 0) >= R`` for every
constraint, entered as ``mean(g_i) + z_R std(g_i) <= 0`` (``chance="normal"``, the usual
second-moment surrogate; exact for a normal ``g_i``) or as the sample ``R``-quantile of
``g_i`` (``chance="empirical"``). The optimum is re-checked with an independent random sample of
``recheck_samples`` points: every ``P(g_i <= 0)`` with its Wilson 95 % interval.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from fuzzywing.problem import Problem
from fuzzywing.study._driver import run_optimizer
from fuzzywing.study._progress import chunks, progress_bar
from fuzzywing.study.deterministic import is_feasible
from fuzzywing.study.model import DESIGN_PREFIX, uncertain_parameters
from fuzzywing.study.nlp import BatchedNLP
from fuzzywing.study.options import StudyOptions
from fuzzywing.study.parallel import (
    CallMemo,
    Workers,
    kernel_batches,
    kernel_outputs,
    study_workers,
)
from fuzzywing.study.record import EvaluationRecord, open_record, stage
from fuzzywing.study.result import StudyResult
from uncertainty import MonteCarlo, wilson_interval

__all__ = ["optimize_probabilistic"]

log = logging.getLogger(__name__)


class _Samples:
    """Common random numbers: one Monte Carlo draw of the design offsets and the parameters.

    The inputs are distributions: each design variable's offset uniform over its tolerance,
    each uncertain parameter as its ``[uncertainty]`` entry says. ``MonteCarlo.draw`` gives
    the samples that a Monte Carlo run with these settings would evaluate; the study then
    evaluates the same samples at every design the optimizer asks for.
    """

    def __init__(self, problem: Problem, keys: tuple[str, ...], n: int, sampler: str,
                 seed: Any) -> None:
        offsets = {DESIGN_PREFIX + v.name: stats.uniform(loc=-t, scale=2.0 * t)
                   for v, t in zip(problem.design.variables, problem.design.tolerance,
                                   strict=True)}
        params = {}
        for key in keys:
            dist = problem.params[key].distribution
            assert dist is not None
            params[key] = dist.frozen()
        drawn = MonteCarlo(n=n, sampler=sampler, seed=seed).draw({**offsets, **params})
        self.offsets = np.stack([drawn[k] for k in offsets], axis=1)
        self.params = {k: drawn[k] for k in params}
        self.n = n

    def outputs(self, problem: Problem, X: np.ndarray, workers: Workers | None = None,
                progress: bool = False, desc: str = "Monte Carlo",
                memo: CallMemo | None = None) -> dict[str, np.ndarray]:
        """Kernel outputs (D * n,) of the samples about the designs ``X`` (D, n_x), by design.

        The ``D * n`` points go to the kernel in batches of at most
        :data:`~fuzzywing.study._progress.CHUNK` (a progress bar ticks per batch when
        ``progress``), sent ahead to the workers; the points are independent, so the
        outputs are those of one call (to rounding, as on workers). ``memo`` answers a batch
        evaluated before (:class:`~fuzzywing.study.parallel.CallMemo`).
        """
        d = X.shape[0]
        xs = (X[:, None, :] + self.offsets[None, :, :]).reshape(d * self.n, -1)
        xs = np.clip(xs, problem.design.lower, problem.design.upper)
        params = {k: np.tile(v, d) for k, v in self.params.items()}
        pieces = chunks(xs.shape[0])
        parts = []
        with progress_bar(progress, len(pieces), desc, leave=False, unit="batch",
                          at_least=2) as bar:
            for out in kernel_batches(problem, [(xs[sl], {k: v[sl] for k, v in params.items()})
                                                for sl in pieces], workers=workers, memo=memo):
                parts.append(out)
                bar.update()
        return parts[0] if len(parts) == 1 else \
            {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}

    def evaluate(self, problem: Problem, X: np.ndarray, names: list[str],
                 workers: Workers | None = None, progress: bool = False,
                 desc: str = "Monte Carlo", memo: CallMemo | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
        """Flutter Mach (D, n) and constraints (D, n, m) at designs ``X`` (D, n_x).

        The samples of :meth:`outputs`.
        """
        out = self.outputs(problem, X, workers, progress, desc, memo)
        return self.split(out, X.shape[0], names)

    def split(self, out: dict[str, np.ndarray], d: int, names: list[str]
              ) -> tuple[np.ndarray, np.ndarray]:
        """Flutter Mach (D, n) and constraints (D, n, m) of the :meth:`outputs` of D designs."""
        m = out["flutter_mach"].reshape(d, self.n)
        g = np.stack([out[f"g.{nm}"] for nm in names], axis=1).reshape(d, self.n, -1)
        return m, g


def _statistic(m: np.ndarray, opts: StudyOptions) -> np.ndarray:
    mean = m.mean(axis=-1)
    if opts.statistic == "mean":
        return mean
    return mean - opts.k * m.std(axis=-1, ddof=1)


def _chance(g: np.ndarray, opts: StudyOptions, reliability: float) -> np.ndarray:
    """Surrogate of ``P(g <= 0) >= R`` as a value that must be <= 0; ``g`` is (D, n, m)."""
    if opts.chance == "normal":
        z = stats.norm.ppf(reliability)
        return g.mean(axis=1) + z * g.std(axis=1, ddof=1)
    return np.quantile(g, reliability, axis=1)


def optimize_probabilistic(problem: Problem, options: StudyOptions | None = None, *,
                           x0: np.ndarray | None = None, workers: Workers | None = None,
                           record: str | Path | EvaluationRecord | None = None
                           ) -> StudyResult:
    """Maximize the mean (or mean - k std) flutter Mach number with chance constraints.

    ``workers`` (:mod:`fuzzywing.study.parallel`) runs the sample batches; without it a pool
    of ``options.workers`` processes is started for the study when that is above one.
    ``record`` (a path or an :class:`~fuzzywing.study.record.EvaluationRecord`) receives one
    CSV row per kernel evaluation, every Monte Carlo sample included; a path starts a new
    file.
    """
    opts = options or StudyOptions()
    keys = uncertain_parameters(problem, opts.uncertain)
    with open_record(record, problem, keys), study_workers(workers, opts.workers) as pool:
        return _optimize(problem, opts, x0, pool)


def _optimize(problem: Problem, opts: StudyOptions, x0: np.ndarray | None,
              workers: Workers | None) -> StudyResult:
    t0 = time.perf_counter()
    reliability = problem.reliability if opts.reliability is None else opts.reliability
    keys = uncertain_parameters(problem, opts.uncertain)
    log.info("probabilistic study of %s: %d samples (%s), reliability %g, %s optimizer",
             problem.name, opts.n_samples, opts.sampler, reliability, opts.method)
    crn = _Samples(problem, keys, opts.n_samples, opts.sampler, opts.seed)
    scale = problem.design.x0
    start = scale if x0 is None else np.asarray(x0, float)
    # the optimizer asks first for the start design, evaluated here to scale the objective:
    # the memo answers it (the kernel and the record see the start's samples once)
    memo = CallMemo()
    with stage("start"):
        first = crn.outputs(problem, start[None, :], workers, opts.progress, memo=memo)
    names = [k.removeprefix("g.") for k in first if k.startswith("g.")]  # the kernel's order
    m0, _ = crn.split(first, 1, names)
    m_ref = abs(float(_statistic(m0, opts)[0])) or 1.0

    def h(Z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        m, g = crn.evaluate(problem, Z * scale, names, workers, memo=memo)
        return -_statistic(m, opts) / m_ref, _chance(g, opts, reliability)

    tol = problem.design.tolerance
    lower = (problem.design.lower + tol) / scale
    upper = (problem.design.upper - tol) / scale
    nlp = BatchedNLP(h, lower, upper)
    res, history = run_optimizer(
        nlp, np.clip(start / scale, lower, upper), opts, lambda f: -f * m_ref, log=log,
        evaluations=lambda: memo.analyses, desc="probabilistic optimizer")
    nfev = memo.analyses  # the samples of the start and of the optimizer's points
    x = np.clip(res.x * scale, lower * scale, upper * scale)
    # the optimum's samples, evaluated once: their statistics and, below, their means
    at_optimum = CallMemo()
    with stage("optimum"):
        m, g = crn.evaluate(problem, x[None, :], names, workers, opts.progress,
                            memo=at_optimum)
    surrogate = _chance(g, opts, reliability)[0]
    constraints = {nm: float(v) for nm, v in zip(names, surrogate, strict=True)}
    with stage("check"):
        check = recheck(problem, x, opts, names, keys, reliability, workers)
    with stage("optimum"):
        responses = sample_means(problem, x, crn, workers, memo=at_optimum)
    responses["flutter_mach_std"] = float(m.std(ddof=1))
    feasible = is_feasible(constraints) and all(p["ci"][1] >= reliability
                                                for p in check["probability"].values())
    log.info("probabilistic optimum: flutter Mach %s %.8g, %s; re-check of %d samples: "
             "lowest P(g <= 0) %.4f; %.2f s", opts.statistic, float(_statistic(m, opts)[0]),
             "feasible" if feasible else "infeasible", check["samples"],
             min((p["estimate"] for p in check["probability"].values()), default=1.0),
             time.perf_counter() - t0)
    return StudyResult(
        mode="probabilistic", problem=problem, x=x, objective=float(_statistic(m, opts)[0]),
        responses=responses, constraints=constraints, feasible=feasible,
        success=bool(res.success), status=int(res.status), message=str(res.message),
        nit=int(res.nit), nfev=nfev,
        njev=int(res.get("njev", 0)), history=history, seconds=time.perf_counter() - t0,
        options={**opts.to_dict(), "reliability": reliability}, check=check)


def sample_means(problem: Problem, x: np.ndarray, crn: _Samples,
                 workers: Workers | None = None, memo: CallMemo | None = None
                 ) -> dict[str, Any]:
    """Sample mean of every response at design ``x`` over the inner sample [SI].

    One kernel call on the whole sample; ``memo`` answers it when the study has just made the
    same call (a sample of at most :data:`~fuzzywing.study._progress.CHUNK` points evaluated
    by :meth:`_Samples.evaluate`).
    """
    xs = np.clip(x[None, :] + crn.offsets, problem.design.lower, problem.design.upper)
    out = kernel_outputs(problem, xs, crn.params, workers=workers, memo=memo)
    return {k: float(v.mean()) for k, v in out.items() if not k.startswith("g.")}


def recheck(problem: Problem, x: np.ndarray, opts: StudyOptions, names: list[str],
            keys: tuple[str, ...], reliability: float, workers: Workers | None = None
            ) -> dict[str, Any]:
    """Independent random sample at the optimum: ``P(g_i <= 0)`` with Wilson 95 % intervals."""
    seed = np.random.SeedSequence(opts.seed).spawn(3)[2]  # independent of the inner sample
    sample = _Samples(problem, keys, opts.recheck_samples, "random", seed)
    m, g = sample.evaluate(problem, x[None, :], names, workers, opts.progress, "re-check")
    n = sample.n
    prob = {}
    for j, nm in enumerate(names):
        k = int(np.count_nonzero(g[0, :, j] <= 0.0))
        lo, hi = wilson_interval(k, n, 0.95)
        prob[nm] = {"estimate": k / n, "ci": [float(lo), float(hi)]}
    mean = float(m.mean())
    se = float(m.std(ddof=1) / np.sqrt(n))
    return {"samples": n, "reliability": reliability, "probability": prob,
            "flutter_mach_mean": mean, "flutter_mach_mean_ci": [mean - 1.96 * se,
                                                                mean + 1.96 * se],
            "flutter_mach_std": float(m.std(ddof=1))}
