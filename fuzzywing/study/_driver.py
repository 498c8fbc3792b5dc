"""Runs :func:`optim.minimize` on a :class:`~fuzzywing.study.nlp.BatchedNLP` and keeps a record."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd

import optim
from fuzzywing.study.nlp import BatchedNLP
from fuzzywing.study.options import StudyOptions

__all__ = ["optimizer_options", "run_optimizer"]


def optimizer_options(opts: StudyOptions) -> dict[str, Any]:
    """The ``options`` dict of :func:`optim.minimize` for the study's method."""
    if opts.method == "sqp":
        return {"qp_solver": opts.qp_solver, "maxiter": opts.maxiter, "tol": opts.tol}
    if opts.method == "penalty":
        # maxiter bounds the work of the whole run, not only the number of subproblems
        return {"maxiter": opts.maxiter, "inner_maxiter": opts.maxiter, "tol": opts.tol}
    return {"maxiter": opts.maxiter, "ftol": opts.tol}  # scipy SLSQP's names


def run_optimizer(nlp: BatchedNLP, z0: np.ndarray, opts: StudyOptions,
                  statistic: Callable[[float], float]) -> tuple[Any, pd.DataFrame]:
    """Minimize ``nlp`` from ``z0``; returns the optimizer result and the iteration history.

    ``statistic(f)`` turns the scaled objective back into the flutter-Mach statistic for the
    history (the paper's Figure 3 plots it against the iteration).
    """
    rows: list[dict[str, float]] = []
    last: list[np.ndarray] = []

    def record(z: np.ndarray) -> None:
        last[:] = [np.array(z, dtype=float)]
        f, g = nlp.values(z)
        rows.append({"iteration": len(rows), "flutter_mach": statistic(f),
                     "maxcv": float(max(0.0, np.max(g))) if g.size else 0.0})

    record(np.asarray(z0, float))
    res = optim.minimize(nlp.fun, z0, jac=nlp.jac, bounds=list(zip(nlp.lower, nlp.upper,
                                                                      strict=True)),
                         constraints=nlp.constraints(), method=opts.method,
                         options=optimizer_options(opts), callback=record)
    # the final point, unless the last callback already recorded it
    if not np.array_equal(last[0], np.asarray(res.x, dtype=float)):
        record(np.asarray(res.x, float))
    return res, pd.DataFrame(rows)
