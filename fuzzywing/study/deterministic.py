"""The deterministic study: maximize the flutter Mach number at the nominal data.

``max M_F(x)`` subject to ``g_i(x) <= 0`` (the paper's Eqs. 1-7) and the bounds of the design
variables, all data at their nominal values. The variables are scaled by the initial design and
the objective by the initial flutter Mach number, so the optimizer sees quantities of order one.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

import numpy as np

from fuzzywing.kernel import analyze
from fuzzywing.problem import Problem
from fuzzywing.study._driver import run_optimizer
from fuzzywing.study.model import fuzzy_number, response_outputs, uncertain_parameters
from fuzzywing.study.nlp import BatchedNLP
from fuzzywing.study.options import StudyOptions
from fuzzywing.study.parallel import Workers, kernel_outputs
from fuzzywing.study.result import StudyResult
from uncertainty import Deterministic

__all__ = ["constraint_names", "is_feasible", "optimize_deterministic"]

#: A constraint counts as satisfied to this relative tolerance (g_i are ratios - 1).
FEAS_TOL = 1e-6


def is_feasible(constraints: Mapping[str, float]) -> bool:
    """Every constraint value is a number and at most :data:`FEAS_TOL`.

    A NaN constraint (an analysis that failed, a quantity out of a model's range) is not
    satisfied: ``max`` and ``<=`` would pass it over.
    """
    return all(float(v) <= FEAS_TOL for v in constraints.values())


def constraint_names(problem: Problem, params: Mapping[str, Any] | None = None) -> list[str]:
    """The constraints of ``problem`` in the kernel's order."""
    return list(analyze(problem, params=params).constraints)


def optimize_deterministic(problem: Problem, options: StudyOptions | None = None, *,
                           x0: np.ndarray | None = None,
                           params: Mapping[str, Any] | None = None,
                           workers: Workers | None = None) -> StudyResult:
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
    """
    opts = options or StudyOptions()
    t0 = time.perf_counter()
    if params is None:  # the uncertain parameters at their nominal values (the mode's point)
        params = Deterministic().values(
            {k: fuzzy_number(problem.params[k].fuzzy)  # type: ignore[arg-type]
             for k in uncertain_parameters(problem, opts.uncertain)})
    scale = problem.design.x0
    start = scale if x0 is None else np.asarray(x0, float)
    first = analyze(problem, x=start, params=params)  # constraint names and objective scale
    names = list(first.constraints)
    m_ref = float(first["flutter_mach"][0]) or 1.0

    def h(Z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        out = kernel_outputs(problem, Z * scale, params, workers=workers)
        g = np.stack([out[f"g.{n}"] for n in names], axis=1)
        return -out["flutter_mach"] / m_ref, g

    nlp = BatchedNLP(h, problem.design.lower / scale, problem.design.upper / scale)
    res, history = run_optimizer(nlp, start / scale, opts, lambda f: -f * m_ref)
    x = np.clip(res.x * scale, problem.design.lower, problem.design.upper)
    resp = analyze(problem, x=x, params=params)
    outputs = response_outputs(resp)
    constraints = {n: float(outputs[f"g.{n}"][0]) for n in names}
    responses = {k: float(v[0]) for k, v in outputs.items() if not k.startswith("g.")}
    return StudyResult(
        mode="deterministic", problem=problem, x=x, objective=responses["flutter_mach"],
        responses=responses, constraints=constraints,
        feasible=is_feasible(constraints),
        success=bool(res.success), status=int(res.status), message=str(res.message),
        nit=int(res.nit), nfev=nlp.n_points, njev=int(res.get("njev", 0)), history=history,
        seconds=time.perf_counter() - t0, options=opts.to_dict())
