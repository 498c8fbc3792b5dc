"""The result of a study: the optimum, its responses and constraints, the optimizer's record."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from fuzzywing.problem import Problem
from fuzzywing.units import from_si

__all__ = ["StudyResult"]


def _paper(problem: Problem, name: str, value: Any) -> Any:
    """Convert an SI response or design value (or [lo, hi]) to the paper's unit."""
    unit = problem.paper.units.get(name)
    if name in problem.design.names:
        unit = problem.design.variables[problem.design.index(name)].unit
    if unit is None or unit == "":
        return value
    if name == "root_aoa" and unit == "deg":
        return np.degrees(value)
    return from_si(np.asarray(value, dtype=float), unit)


@dataclass
class StudyResult:
    """An optimum found by a study.

    Attributes
    ----------
    mode : {"deterministic", "interval", "probabilistic"}
        The treatment of the data.
    problem : Problem
        The problem optimized.
    x : numpy.ndarray, shape (n_x,)
        Nominal optimum design [SI].
    x_bounds : numpy.ndarray or None, shape (2, n_x)
        Interval study: the design box (optimum -+ tolerance at the alpha level) [SI].
    objective : float
        The flutter-Mach statistic maximized (nominal value, interval lower bound or ordering,
        mean or mean - k std).
    responses : dict
        Response name -> SI value (deterministic), ``(lo, hi)`` (interval) or the sample mean
        (probabilistic).
    constraints : dict
        Constraint name -> the value the optimizer held ``<= 0`` (nominal, upper bound, or the
        chance-constraint surrogate).
    feasible : bool
        Every constraint satisfied (to ``1e-6``) by the final check.
    success, status, message, nit, nfev, njev
        From the optimizer (``nfev`` counts kernel analyses, one per design or sample).
    history : pandas.DataFrame
        One row per iteration: ``iteration``, ``flutter_mach`` (the statistic), ``maxcv``.
    seconds : float
        Wall time.
    check : dict
        The independent check of the optimum (samples, probabilities with confidence
        intervals, violations found).
    options : dict
        The study options.
    """

    mode: str
    problem: Problem
    x: np.ndarray
    objective: float
    responses: dict[str, Any]
    constraints: dict[str, float]
    feasible: bool
    success: bool
    status: int
    message: str
    nit: int
    nfev: int
    njev: int
    history: pd.DataFrame
    seconds: float
    options: dict[str, Any]
    x_bounds: np.ndarray | None = None
    check: dict[str, Any] = field(default_factory=dict)

    @property
    def active(self) -> tuple[str, ...]:
        """Constraints within 1e-3 of their bound at the optimum (starred in tables)."""
        return tuple(k for k, v in self.constraints.items() if v > -1e-3)

    def design_paper_units(self) -> dict[str, Any]:
        """Design variables in the paper's units: value, or [lo, hi] for the interval study."""
        out: dict[str, Any] = {}
        for i, name in enumerate(self.problem.design.names):
            if self.x_bounds is not None:
                out[name] = [float(_paper(self.problem, name, self.x_bounds[0, i])),
                             float(_paper(self.problem, name, self.x_bounds[1, i]))]
            else:
                out[name] = float(_paper(self.problem, name, self.x[i]))
        return out

    def responses_paper_units(self) -> dict[str, Any]:
        """Responses in the paper's units (value or [lo, hi])."""
        out: dict[str, Any] = {}
        for name, value in self.responses.items():
            conv = _paper(self.problem, name, value)
            out[name] = ([float(v) for v in conv] if np.ndim(conv) else float(conv))
        return out

    def summary(self) -> dict[str, Any]:
        """The JSON summary of the study (design, flutter Mach, constraints, counts)."""
        fm = self.responses.get("flutter_mach", self.objective)
        return {
            "mode": self.mode,
            "problem": self.problem.name,
            "x": self.design_paper_units(),
            "flutter_mach": ([float(v) for v in fm] if np.ndim(fm) else float(fm)),
            "objective": float(self.objective),
            "responses": self.responses_paper_units(),
            "constraints": {k: float(v) for k, v in self.constraints.items()},
            "active": list(self.active),
            "feasible": bool(self.feasible),
            "success": bool(self.success),
            "status": int(self.status),
            "message": self.message,
            "nit": int(self.nit),
            "nfev": int(self.nfev),
            "njev": int(self.njev),
            "seconds": round(float(self.seconds), 3),
            "check": self.check,
            "options": self.options,
        }
