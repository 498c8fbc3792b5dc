"""The interval study at one alpha level: maximize the worst-case flutter Mach number.

At alpha level ``a`` every uncertain quantity is replaced by its alpha-cut: the design variables
by ``x -+ (1 - a) * tolerance`` (the tolerances of Tables 2 and 4, as triangles so that the
alpha = 1 cut is crisp) and the uncertain parameters by the cuts of their fuzzy numbers. For a
design ``x`` the chosen :mod:`uncertainty` propagation method bounds the flutter Mach number and
every constraint over that box; the study maximizes the lower bound of the flutter Mach interval
(or its midpoint, or midpoint - k radius) subject to the upper bound of every ``g_i <= 0``.
The optimum is reported as intervals, like the paper's Tables 2 and 4, and checked by sampling
the final box at random (:attr:`StudyResult.check`).
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any

import numpy as np

from fuzzywing.exceptions import FuzzyWingError
from fuzzywing.problem import Problem
from fuzzywing.study import record as _record
from fuzzywing.study._driver import run_optimizer
from fuzzywing.study._progress import chunks, progress_bar
from fuzzywing.study.deterministic import FEAS_TOL, is_feasible
from fuzzywing.study.model import (
    KernelModel,
    design_fuzzy,
    fuzzy_number,
    uncertain_parameters,
)
from fuzzywing.study.nlp import BatchedNLP
from fuzzywing.study.options import StudyOptions
from fuzzywing.study.parallel import (
    CallMemo,
    Workers,
    problem_blob,
    problem_from_blob,
    study_workers,
)
from fuzzywing.study.record import EvaluationRecord, open_record, stage
from fuzzywing.study.result import StudyResult
from uncertainty import FuzzyAlphaCut, FuzzyNumber, Interval

__all__ = ["fuzzy_inputs", "interval_responses", "optimize_interval"]

log = logging.getLogger(__name__)


def fuzzy_inputs(problem: Problem, x: np.ndarray, keys: tuple[str, ...]
                 ) -> dict[str, FuzzyNumber]:
    """The study's uncertain inputs as :mod:`uncertainty` fuzzy numbers [SI].

    Each design variable a triangle ``x -+ tolerance`` about the design (:func:`design_fuzzy`),
    each uncertain parameter ``keys`` its ``[uncertainty]`` fuzzy number; all as the
    trapezoids ``(lower, core_lower, core_upper, upper)`` of the problem file (a triangle has
    a one-point core, an interval a core equal to its support).
    """
    specs = {**design_fuzzy(problem, x), **{k: problem.params[k].fuzzy for k in keys}}
    out: dict[str, FuzzyNumber] = {}
    for name, fz in specs.items():
        assert fz is not None
        out[name] = fuzzy_number(fz)
    return out


def _box(problem: Problem, x: np.ndarray, alpha: float, keys: tuple[str, ...]
         ) -> dict[str, Interval | float]:
    """The alpha-cut box of :func:`fuzzy_inputs` (a crisp cut as a float)."""
    inputs: dict[str, Interval | float] = {}
    for name, fz in fuzzy_inputs(problem, x, keys).items():
        cut = fz.cut(alpha)
        lo, hi = float(cut.lo.item()), float(cut.hi.item())
        inputs[name] = cut if hi > lo else lo
    return inputs


def interval_responses(problem: Problem, x: np.ndarray, opts: StudyOptions,
                       workers: Workers | None = None, *, final: bool = True,
                       memo: CallMemo | None = None
                       ) -> tuple[dict[str, tuple[float, float]], int, Any]:
    """Bounds of every output over the alpha-cut box about design ``x`` [SI].

    ``final=False`` marks a box the optimizer visits on its way: it is propagated with
    ``opts.propagation_options``; a final box with the method's defaults. Returns the bounds by
    output name, the model evaluations the propagation asked for and the propagation result
    (``None`` where the box is a point). ``memo`` answers the kernel calls made before with
    the same inputs (:class:`~fuzzywing.study.parallel.CallMemo`).
    """
    keys = uncertain_parameters(problem, opts.uncertain)
    inputs = _box(problem, x, opts.alpha, keys)
    model = KernelModel(problem, x, workers=workers, memo=memo)
    if not any(isinstance(v, Interval) for v in inputs.values()):
        out = model({k: np.array([v]) for k, v in inputs.items()})
        return {k: (float(v[0]), float(v[0])) for k, v in out.items()}, 1, None
    extra = {} if final else dict(opts.propagation_options)
    mode = FuzzyAlphaCut(levels=[opts.alpha], method=opts.propagation, options=extra,
                         progress=False)
    res = mode.run(model, fuzzy_inputs(problem, x, keys)).results[0]
    bounds = {k: (float(np.min(iv.lo)), float(np.max(iv.hi))) for k, iv in res.bounds.items()}
    return bounds, int(res.nfev), res


def _box_task(blob: bytes, x: np.ndarray, opts: StudyOptions, collect: bool = False
              ) -> tuple[dict[str, tuple[float, float]], int, list[_record.Batch]]:
    """One box the optimizer visits, propagated in a worker.

    ``blob`` is the problem as :func:`~fuzzywing.study.parallel.problem_blob` pickles it.
    Returns its bounds, its kernel samples and, with ``collect``, its kernel calls, which the
    parent writes to its record (the parent is the record's only writer).
    """
    problem = problem_from_blob(blob)
    if not collect:
        bounds, n, _ = interval_responses(problem, x, opts, final=False)
        return bounds, n, []
    with _record.collecting() as calls:
        bounds, n, _ = interval_responses(problem, x, opts, final=False)
    return bounds, n, calls.batches


def _ordering(lo: float, hi: float, opts: StudyOptions) -> float:
    if opts.ordering == "lower":
        return lo
    mid, rad = 0.5 * (lo + hi), 0.5 * (hi - lo)
    return mid if opts.ordering == "midpoint" else mid - opts.k * rad


def optimize_interval(problem: Problem, options: StudyOptions | None = None, *,
                      x0: np.ndarray | None = None, workers: Workers | None = None,
                      record: str | Path | EvaluationRecord | None = None) -> StudyResult:
    """Maximize the worst case of the flutter Mach number over the alpha-cut box.

    Parameters
    ----------
    problem : Problem
        The problem.
    options : StudyOptions, optional
        ``alpha``, ``propagation``, ``ordering``, ``uncertain`` and the optimizer settings.
    x0 : numpy.ndarray, optional
        Start design [SI]; default the initial design. A sweep warm-starts each level here.
    workers : Workers, optional
        Runs the kernel batches (:mod:`fuzzywing.study.parallel`); without it a pool of
        ``options.workers`` processes is started for the study when that is above one.
    record : path or EvaluationRecord, optional
        CSV file receiving one row per kernel evaluation (:mod:`fuzzywing.study.record`),
        every vertex of every box included; a path starts a new file.
    """
    opts = options or StudyOptions()
    keys = uncertain_parameters(problem, opts.uncertain)
    with open_record(record, problem, keys), study_workers(workers, opts.workers) as pool:
        return _optimize(problem, opts, x0, pool)


def _optimize(problem: Problem, opts: StudyOptions, x0: np.ndarray | None,
              workers: Workers | None) -> StudyResult:
    t0 = time.perf_counter()
    log.info("interval study of %s: alpha %g, %s propagation, %s optimizer", problem.name,
             opts.alpha, opts.propagation, opts.method)
    scale = problem.design.x0
    start = scale if x0 is None else np.asarray(x0, float)
    evaluations = 0  # kernel samples of the start box and the optimizer's boxes
    per_box = 0  # kernel samples of one box propagation
    # the kernel calls of the boxes propagated one at a time, here: the optimizer asks first
    # for the start box, propagated here to scale the objective, and the memo answers it (a
    # box of a finite-difference batch may run whole on a worker instead, another call)
    memo = CallMemo()

    def bounds_at(x: np.ndarray, final: bool = False, alone: bool = False
                  ) -> dict[str, tuple[float, float]]:
        nonlocal evaluations, per_box
        before = memo.analyses
        b, n, _ = interval_responses(problem, x, opts, workers, final=final,
                                     memo=memo if alone else None)
        evaluations += memo.analyses - before if alone else n
        per_box = n
        return b

    def boxes(xs: np.ndarray) -> list[dict[str, tuple[float, float]]]:
        nonlocal evaluations
        # boxes too small to split over the workers (the sensitivity method's few points)
        # run whole, one per worker; large ones (vertices) are split inside
        bar = progress_bar(opts.progress, len(xs), "interval boxes", leave=False, unit="box",
                           at_least=2)
        try:
            if workers is None or len(xs) < 2 or per_box >= workers.count * workers.min_piece:
                found = []
                for x in xs:
                    found.append(bounds_at(x, alone=len(xs) == 1))
                    bar.update()
                return found
            collect = _record.active()
            blob = problem_blob(problem)
            futures = [workers.executor.submit(_box_task, blob, x, opts, collect)
                       for x in xs]
            out = []
            for f in futures:  # in order: the record's rows do not depend on the timing
                b, n, calls = f.result()
                _record.replay(calls)
                evaluations += n
                out.append(b)
                bar.update()
            return out
        finally:
            bar.close()

    with stage("start"):
        b0 = bounds_at(start, alone=True)
    names = [k.removeprefix("g.") for k in b0 if k.startswith("g.")]  # the kernel's order
    m_ref = abs(_ordering(*b0["flutter_mach"], opts)) or 1.0

    seen: dict[bytes, tuple[float, float]] = {}  # scaled point -> its flutter-Mach bounds

    def h(Z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        f = np.empty(Z.shape[0])
        g = np.empty((Z.shape[0], len(names)))
        for i, b in enumerate(boxes(Z * scale)):
            f[i] = -_ordering(*b["flutter_mach"], opts) / m_ref
            g[i] = [b[f"g.{n}"][1] for n in names]
            seen[np.asarray(Z[i], float).tobytes()] = b["flutter_mach"]
        return f, g

    def band(z: np.ndarray) -> dict[str, float]:
        # the history's flutter-Mach interval of each iterate (the paper's Figure 3 as a band)
        lo, hi = seen.get(np.asarray(z, float).tobytes(), (np.nan, np.nan))
        return {"flutter_mach_lo": lo, "flutter_mach_hi": hi}

    tol = problem.design.tolerance * (1.0 - opts.alpha)
    # the box must stay inside the bounds: the design moves within the shrunk bounds
    lower = (problem.design.lower + tol) / scale
    upper = (problem.design.upper - tol) / scale
    if np.any(lower > upper):
        raise FuzzyWingError("the design tolerance is wider than the bounds of a variable")
    nlp = BatchedNLP(h, lower, upper)
    res, history = run_optimizer(nlp, np.clip(start / scale, lower, upper), opts,
                                 lambda f: -f * m_ref, log=log, evaluations=lambda: evaluations,
                                 desc=f"interval optimizer (alpha {opts.alpha:g})",
                                 columns=band)
    x = np.clip(res.x * scale, lower * scale, upper * scale)
    with stage("optimum"):
        bounds = bounds_at(x, final=True)
    constraints = {n: bounds[f"g.{n}"][1] for n in names}
    responses = {k: v for k, v in bounds.items() if not k.startswith("g.")}
    x_bounds = np.stack([x - tol, x + tol])
    with stage("check"):
        check = check_box(problem, x, opts, names, workers)
    feasible = is_feasible(constraints) and check["violations"] == 0
    log.info("interval optimum: flutter Mach [%.8g, %.8g], %s; re-check: %d of %d points "
             "violate a constraint; %d analyses, %.2f s", *bounds["flutter_mach"],
             "feasible" if feasible else "infeasible", check["violations"], check["samples"],
             evaluations, time.perf_counter() - t0)
    return StudyResult(
        mode="interval", problem=problem, x=x,
        objective=_ordering(*bounds["flutter_mach"], opts), responses=responses,
        constraints=constraints, feasible=feasible,
        success=bool(res.success), status=int(res.status), message=str(res.message),
        nit=int(res.nit), nfev=evaluations, njev=int(res.get("njev", 0)), history=history,
        seconds=time.perf_counter() - t0, options=opts.to_dict(), x_bounds=x_bounds, check=check)


def check_box(problem: Problem, x: np.ndarray, opts: StudyOptions, names: list[str],
              workers: Workers | None = None) -> dict[str, Any]:
    """Independent check: ``recheck_samples`` uniform random points of the final box.

    Counts the points that violate any constraint and compares the sampled flutter-Mach range
    with the propagated bounds. The seed is derived from, but independent of, the study's.
    """
    keys = uncertain_parameters(problem, opts.uncertain)
    inputs = _box(problem, x, opts.alpha, keys)
    rng = np.random.default_rng(np.random.SeedSequence(opts.seed).spawn(2)[1])
    # a crisp box (alpha = 1 with crisp data) is one point: it is checked once
    n = int(opts.recheck_samples) if any(isinstance(v, Interval) for v in inputs.values()) else 1
    samples = {k: (rng.uniform(v.lo.item(), v.hi.item(), n) if isinstance(v, Interval)
                   else np.full(n, v)) for k, v in inputs.items()}
    model = KernelModel(problem, x, workers=workers)  # the propagations' input split
    # in batches, for the progress bar, sent ahead to the workers: the points are
    # independent, so the outputs are those of one call (to rounding, as on workers)
    parts = []
    pieces = chunks(n)
    with progress_bar(opts.progress, len(pieces), "box check", leave=False, unit="batch",
                      at_least=2) as bar:
        for out in model.batches([{k: v[sl] for k, v in samples.items()} for sl in pieces]):
            parts.append(out)
            bar.update()
    out = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    g = np.stack([out[f"g.{nm}"] for nm in names], axis=1)
    worst = g.max(axis=0)
    return {"samples": n, "violations": int(np.count_nonzero(np.any(~(g <= FEAS_TOL), axis=1))),
            "max_g": {nm: float(w) for nm, w in zip(names, worst, strict=True)},
            "flutter_mach_sampled": [float(out["flutter_mach"].min()),
                                     float(out["flutter_mach"].max())]}
