"""The deterministic study: maximize the flutter Mach number at the nominal data.

``max M_F(x)`` subject to ``g_i(x) <= 0`` (the paper's Eqs. 1-7) and the bounds of the design
variables, all data at their nominal values. The variables are scaled by the initial design and
the objective by the initial flutter Mach number, so the optimizer sees quantities of order one.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from fuzzywing.problem import Problem
from fuzzywing.study._driver import run_optimizer
from fuzzywing.study.model import fuzzy_number, uncertain_parameters
from fuzzywing.study.nlp import BatchedNLP
from fuzzywing.study.options import StudyOptions
from fuzzywing.study.parallel import CallMemo, Workers, kernel_outputs
from fuzzywing.study.record import EvaluationRecord, open_record, stage
from fuzzywing.study.result import StudyResult
from uncertainty import Deterministic

__all__ = ["constraint_names", "is_feasible", "optimize_deterministic"]

log = logging.getLogger(__name__)

#: A constraint counts as satisfied to this relative tolerance (g_i are ratios - 1).
FEAS_TOL = 1e-6


def is_feasible(constraints: Mapping[str, float]) -> bool:
    """Every constraint value is a number and at most :data:`FEAS_TOL`.

    A NaN constraint (an analysis that failed, a quantity out of a model's range) is not
    satisfied: ``max`` and ``<=`` would pass it over.
    """
    return all(float(v) <= FEAS_TOL for v in constraints.values())


def constraint_names(problem: Problem, params: Mapping[str, Any] | None = None) -> list[str]:
    """The constraints of ``problem`` in the kernel's order (one analysis of the start design).

    Through :func:`~fuzzywing.study.parallel.kernel_outputs`, so that a study's record holds
    this analysis too.
    """
    out = kernel_outputs(problem, problem.design.x0[None, :], params)
    return [k.removeprefix("g.") for k in out if k.startswith("g.")]


def optimize_deterministic(problem: Problem, options: StudyOptions | None = None, *,
                           x0: np.ndarray | None = None,
                           params: Mapping[str, Any] | None = None,
                           workers: Workers | None = None,
                           record: str | Path | EvaluationRecord | None = None) -> StudyResult:
    """Maximize the nominal flutter Mach number of ``problem``.

    Parameters
    ----------
    problem : Problem
        The problem.
    options : StudyOptions, optional
        Optimizer settings.
    x0 : numpy.ndarray, optional
        Start design [SI]; default the problem's initial design.
    params : Mapping, optional
        Parameter values [SI] overriding the nominal ones (e.g. one alpha = 1 cut).
    workers : Workers, optional
        Runs the finite-difference batches (:mod:`fuzzywing.study.parallel`); they are
        small, so only a ``min_piece`` of 1 splits them (worth it for the FE wing).
    record : path or EvaluationRecord, optional
        CSV file receiving one row per kernel evaluation (:mod:`fuzzywing.study.record`);
        a path starts a new file, with a column for each parameter in ``params``.
    """
    opts = options or StudyOptions()
    t0 = time.perf_counter()
    if params is None:  # the uncertain parameters at their nominal values (the mode's point)
        params = Deterministic().values(
            {k: fuzzy_number(problem.params[k].fuzzy)  # type: ignore[arg-type]
             for k in uncertain_parameters(problem, opts.uncertain)})
    with open_record(record, problem, tuple(params)):
        return _optimize(problem, opts, x0, params, workers, t0)


def _optimize(problem: Problem, opts: StudyOptions, x0: np.ndarray | None,
              params: Mapping[str, Any], workers: Workers | None, t0: float) -> StudyResult:
    log.info("deterministic study of %s: %s optimizer, %d design variables", problem.name,
             opts.method, len(problem.design))
    scale = problem.design.x0
    start = scale if x0 is None else np.asarray(x0, float)
    # the optimizer asks first for the start design, evaluated here for the constraint names
    # and the objective scale: the memo answers it (the kernel and the record see it once)
    memo = CallMemo()
    with stage("start"):
        first = kernel_outputs(problem, start[None, :], params, workers=workers, memo=memo)
    names = [k.removeprefix("g.") for k in first if k.startswith("g.")]
    m_ref = float(first["flutter_mach"][0]) or 1.0

    def h(Z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        out = kernel_outputs(problem, Z * scale, params, workers=workers, memo=memo)
        g = np.stack([out[f"g.{n}"] for n in names], axis=1)
        return -out["flutter_mach"] / m_ref, g

    nlp = BatchedNLP(h, problem.design.lower / scale, problem.design.upper / scale)
    res, history = run_optimizer(nlp, start / scale, opts, lambda f: -f * m_ref, log=log,
                                 evaluations=lambda: memo.analyses,
                                 desc="deterministic optimizer")
    nfev = memo.analyses  # the start design and the optimizer's points
    x = np.clip(res.x * scale, problem.design.lower, problem.design.upper)
    with stage("optimum"):
        outputs = kernel_outputs(problem, x[None, :], params)
    constraints = {n: float(outputs[f"g.{n}"][0]) for n in names}
    responses = {k: float(v[0]) for k, v in outputs.items() if not k.startswith("g.")}
    feasible = is_feasible(constraints)
    log.info("deterministic optimum: flutter Mach %.8g, %s, %d analyses, %.2f s",
             responses["flutter_mach"], "feasible" if feasible else "infeasible",
             nfev, time.perf_counter() - t0)
    return StudyResult(
        mode="deterministic", problem=problem, x=x, objective=responses["flutter_mach"],
        responses=responses, constraints=constraints, feasible=feasible,
        success=bool(res.success), status=int(res.status), message=str(res.message),
        nit=int(res.nit), nfev=nfev, njev=int(res.get("njev", 0)), history=history,
        seconds=time.perf_counter() - t0, options=opts.to_dict())
