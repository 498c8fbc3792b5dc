"""The result of a study: the optimum, its responses and constraints, the optimizer's record."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from fuzzywing.problem import Problem
from fuzzywing.study.model import output_unit_pairs
from fuzzywing.units import compact_unit, from_si, si_unit_of

__all__ = ["QUANTITY_COLUMNS", "StudyResult"]

#: The columns of :meth:`StudyResult.in_paper_units` and :meth:`StudyResult.in_si_units`.
QUANTITY_COLUMNS = ("kind", "name", "value", "lo", "hi", "unit")


def _paper(problem: Problem, name: str, value: Any) -> Any:
    """Convert an SI design or response value (or [lo, hi]) to the paper's unit of the problem.

    A design variable's unit is that of its problem file, a response's that of
    :func:`~fuzzywing.study.model.output_unit_pairs` (the problem's ``unit_system``).
    """
    unit = _units(problem, [name])[1][name]
    return from_si(np.asarray(value, dtype=float), unit) if unit else value


def _units(problem: Problem, names: Iterable[str]) -> tuple[dict[str, str], dict[str, str]]:
    """SI and paper's units of design variables and outputs ``names``."""
    names = list(names)
    design = {v.name: v.unit for v in problem.design.variables}
    si, paper = output_unit_pairs(problem, [n for n in names if n not in design])
    for n in names:
        if n in design:
            si[n] = compact_unit(si_unit_of(design[n])) if design[n] else ""
            paper[n] = compact_unit(design[n])
    return si, paper


def _entry(value: Any) -> tuple[float, float, float]:
    """(value, lo, hi) of a point (lo, hi NaN) or of an interval (value its midpoint)."""
    if np.ndim(value):
        lo, hi = (float(v) for v in value)
        return 0.5 * (lo + hi), lo, hi
    return float(value), math.nan, math.nan


def _entries(table: pd.DataFrame, kind: str) -> dict[str, dict[str, Any]]:
    """``{name: {"value", "unit"}}`` of the rows of one ``kind`` of a quantity table.

    A point's value as a float, an interval's as ``[lo, hi]``.
    """
    out = {}
    for row in table[table["kind"] == kind].itertuples(index=False):
        interval = not math.isnan(row.lo)
        out[str(row.name)] = {"value": [float(row.lo), float(row.hi)] if interval
                              else float(row.value), "unit": str(row.unit)}
    return out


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
        Nominal optimum design [SI] (:meth:`in_paper_units` gives it in the paper's units).
    x_bounds : numpy.ndarray or None, shape (2, n_x)
        Interval study: the design box (optimum -+ tolerance at the alpha level) [SI].
    objective : float
        The flutter-Mach statistic maximized (nominal value, interval lower bound or ordering,
        mean or mean - k std).
    responses : dict
        Response name -> SI value (deterministic), ``(lo, hi)`` (interval) or the sample mean
        (probabilistic) [SI].
    constraints : dict
        Constraint name -> the value the optimizer held ``<= 0`` (nominal, upper bound, or the
        chance-constraint surrogate) [-].
    feasible : bool
        Every constraint satisfied (to ``1e-6``) by the final check.
    success, status, message, nit, nfev, njev
        From the optimizer. ``nfev`` counts the kernel analyses of the start design and of
        the optimizer's points, one per design or sample (the optimizer's first point is the
        start design, analysed once); the interval study's final box is included, the
        re-check samples are not.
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

    def _quantities(self, paper: bool) -> pd.DataFrame:
        x: list[Any] = (list(self.x) if self.x_bounds is None else
                        [(lo, hi) for lo, hi in zip(*self.x_bounds, strict=True)])
        rows = [("design", n, v) for n, v in zip(self.problem.design.names, x, strict=True)]
        rows += [("response", n, v) for n, v in self.responses.items()]
        si, shown = _units(self.problem, [n for kind, n, _ in rows])
        out = []
        for kind, name, value in rows:
            unit = shown[name] if paper else si[name]
            if paper and unit:
                value = from_si(np.asarray(value, dtype=float), unit)
            v, lo, hi = _entry(value)
            if kind == "design" and self.x_bounds is not None:
                # the box's centre is the nominal optimum: exactly x, not a rounded midpoint
                i = self.problem.design.index(name)
                v = float(from_si(self.x[i], unit)) if paper and unit else float(self.x[i])
            out.append((kind, name, v, lo, hi, unit))
        out += [("constraint", n, float(g), math.nan, math.nan, "")
                for n, g in self.constraints.items()]
        return pd.DataFrame(out, columns=list(QUANTITY_COLUMNS))

    def in_paper_units(self) -> pd.DataFrame:
        """The optimum in the paper's units: design variables, responses and constraints.

        Returns
        -------
        pandas.DataFrame
            One row per quantity, columns :data:`QUANTITY_COLUMNS`: ``kind`` (``"design"``,
            ``"response"`` or ``"constraint"``), ``name``, ``value`` (a point value, or the
            centre of an interval: the interval study's design is its box's centre, the
            optimum :attr:`x`), ``lo`` and ``hi`` (the interval study's design box and
            propagated bounds; NaN for a point) and ``unit``: a design variable's unit is that
            of its problem file, a response's that of the problem's ``unit_system``
            (:data:`fuzzywing.units.DISPLAY_UNITS`), in pint's syntax without spaces
            (``"in**2"``), ``""`` for a pure number (the Mach number, every constraint
            ``g_i``). :meth:`in_si_units` is the same in SI.
        """
        return self._quantities(paper=True)

    def in_si_units(self) -> pd.DataFrame:
        """:meth:`in_paper_units` in SI.

        The values of :attr:`x`, :attr:`x_bounds`, :attr:`responses` and :attr:`constraints`
        as held, ``unit`` their SI unit.
        """
        return self._quantities(paper=False)

    def design_paper_units(self) -> dict[str, Any]:
        """Design variables in the paper's units: value, or [lo, hi] for the interval study."""
        return {k: e["value"] for k, e in _entries(self.in_paper_units(), "design").items()}

    def responses_paper_units(self) -> dict[str, Any]:
        """Responses in the paper's units (value or [lo, hi])."""
        return {k: e["value"] for k, e in _entries(self.in_paper_units(), "response").items()}

    def summary(self) -> dict[str, Any]:
        """The JSON summary of the study (design, flutter Mach, constraints, counts).

        ``x``, ``responses`` and ``constraints`` map each name to ``{"value", "unit"}`` in the
        paper's units, as :meth:`in_paper_units` (an interval's value as ``[lo, hi]``);
        ``flutter_mach`` and ``objective`` are pure numbers, ``seconds`` the wall time [s],
        the rest flags and counts.
        """
        fm = self.responses.get("flutter_mach", self.objective)
        table = self.in_paper_units()
        return {
            "mode": self.mode,
            "problem": self.problem.name,
            "x": _entries(table, "design"),
            "flutter_mach": ([float(v) for v in fm] if np.ndim(fm) else float(fm)),
            "objective": float(self.objective),
            "responses": _entries(table, "response"),
            "constraints": _entries(table, "constraint"),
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
