"""The wing-analysis kernel: ``analyze(problem, x, params) -> Response``.

A pure function of the problem, the design and the parameter values: it builds the structural
model of the problem (:data:`fuzzywing.structure.MODELS`), runs the registered response
analyses (:mod:`fuzzywing.analysis.registry`) and forms the constraints ``g_i <= 0`` of the
paper's Eqs. (1)-(7) for every limit of ``[limits]`` whose response exists:

* ``frequency_<i>_lower``: ``omega_i^l / omega_i - 1``; ``frequency_<i>_upper``:
  ``omega_i / omega_i^u - 1`` (Eq. 1);
* ``flutter_mach_lower``: ``M_F^l / M_F - 1`` (Example 2's lower bound on the flutter Mach);
* any other limit ``r`` (``tip_deflection``, ``stress_steady``, ``root_aoa``, ``stress_gust``,
  ``stress_landing``, ``stress_taxi``): ``r / r^u - 1`` (Eqs. 2-7).

Everything is vectorized over a leading batch axis: ``x`` may be (n_x,) or (B, n_x) and each
parameter a float or an array (B,). Large batches are processed in chunks of
``chunk_size`` samples to bound memory (a loop over chunks, not over samples).
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fuzzywing.analysis.registry import ANALYSES, AnalysisContext, analysis_order, load_builtin
from fuzzywing.exceptions import DomainError, UnknownNameError
from fuzzywing.problem import Problem
from fuzzywing.schema import model_schema
from fuzzywing.structure import build_model
from fuzzywing.units import from_si

__all__ = ["DEFAULT_CHUNK", "Response", "analyze"]

#: Samples per chunk of a large batch (about 100 MB of work arrays for the beam).
DEFAULT_CHUNK = 2048

_FREQ_LIMIT = re.compile(r"^frequency_(\d+)_(lower|upper)$")


@dataclass(frozen=True)
class Response:
    """Responses and constraints of a batch of analyses.

    Attributes
    ----------
    problem : str
        Name of the problem.
    design_names : tuple of str
        Names of the design variables.
    x : numpy.ndarray, shape (B, n_x)
        Designs analysed [SI].
    values : dict[str, numpy.ndarray]
        Responses by name, batch axis first [SI].
    units : dict[str, str]
        SI unit of each response (pint syntax).
    display_units : dict[str, str]
        The paper's unit of each response for this problem (pint syntax).
    constraints : dict[str, numpy.ndarray]
        ``g_i`` (B,) by limit name; feasible where ``<= 0``.
    design_units : tuple of str
        The paper's unit of each design variable.

    """

    problem: str
    design_names: tuple[str, ...]
    x: np.ndarray
    values: dict[str, np.ndarray]
    units: dict[str, str]
    display_units: dict[str, str]
    constraints: dict[str, np.ndarray]
    design_units: tuple[str, ...] = field(default=())

    @property
    def batch(self) -> int:
        """Number of samples ``B``."""
        return int(self.x.shape[0])

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.values:
            raise UnknownNameError("response", name, list(self.values))
        return self.values[name]

    def __contains__(self, name: object) -> bool:
        return name in self.values

    @property
    def objective(self) -> np.ndarray:
        """The paper's objective ``f_1``: the flutter Mach number (B,)."""
        return self["flutter_mach"]

    @property
    def maxcv(self) -> np.ndarray:
        """Largest constraint value, clipped at 0 (scipy's ``maxcv``), shape (B,)."""
        if not self.constraints:
            return np.zeros(self.batch)
        g = np.stack(list(self.constraints.values()), axis=1)
        return np.clip(np.nanmax(g, axis=1), 0.0, None)

    def in_paper_units(self, name: str) -> np.ndarray:
        """Response ``name`` converted to the paper's unit of the problem."""
        value = self[name]
        if value.dtype == bool or self.display_units.get(name) in (None, "dimensionless"):
            return value
        return np.asarray(from_si(value.astype(float), self.display_units[name]))

    def to_dict(self, index: int = 0) -> dict[str, Any]:
        """Sample ``index`` as the JSON object of ``fuzzywing analyze --json``."""
        x = {n: _num(from_si(float(v), u) if u else float(v))
             for n, v, u in zip(self.design_names, self.x[index], self.design_units or
                                ("",) * len(self.design_names), strict=True)}
        responses = {}
        for name in self.values:
            v = self.in_paper_units(name)[index]
            responses[name] = {"value": _num(v), "unit": self.display_units.get(name,
                                                                                "dimensionless")}
        return {"problem": self.problem, "x": x, "responses": responses,
                "constraints": {k: _num(v[index]) for k, v in self.constraints.items()}}


def _num(v: Any) -> Any:
    """Return a JSON-friendly number or list (NaN and inf become None)."""
    arr = np.asarray(v)
    if arr.ndim:
        return [_num(e) for e in arr]
    if arr.dtype == bool:
        return bool(arr)
    if np.issubdtype(arr.dtype, np.integer):
        return int(arr)
    f = float(arr)
    return f if math.isfinite(f) else None


# -- inputs ------------------------------------------------------------------------------------


def _design(problem: Problem, x: Any) -> np.ndarray:
    names = problem.design.names
    if x is None:
        return problem.design.x0[None, :]
    if isinstance(x, Mapping):
        unknown = [k for k in x if k not in names]
        if unknown:
            raise UnknownNameError("design variable", unknown[0], names)
        cols = [np.atleast_1d(np.asarray(x.get(n, v), float))
                for n, v in zip(names, problem.design.x0, strict=True)]
        b = np.broadcast_shapes(*(c.shape for c in cols))
        arr = np.stack([np.broadcast_to(c, b) for c in cols], axis=-1)
    else:
        arr = np.asarray(x, float)
    arr = np.atleast_2d(arr)
    if arr.ndim != 2 or arr.shape[1] != len(names):
        raise DomainError(f"x must have shape (n_x,) or (B, n_x) with n_x = {len(names)} "
                          f"({', '.join(names)}), found {np.shape(x)}", quantity="x")
    for i, n in enumerate(names):
        if not np.all(np.isfinite(arr[:, i])):
            raise DomainError(f"design variable {n} must be finite", quantity=n)
    return arr


def _params(problem: Problem, params: Mapping[str, Any] | None, b: int) -> tuple[
        _BatchParams, int]:
    given = dict(params or {})
    unknown = [k for k in given if k not in problem.params]
    if unknown:
        raise UnknownNameError("parameter", unknown[0], list(problem.params))
    quantities = model_schema(problem.model)[0] if given else {}
    out: dict[str, Any] = {}
    for key, p in problem.params.items():
        if key in given:
            value = np.asarray(given[key], float)
            if value.ndim > 1:
                raise DomainError(f"parameter {key} must be a float or an array (B,), found "
                                  f"shape {value.shape}", quantity=key)
            section, _, name = key.rpartition(".")
            spec = quantities.get(section, {}).get(name)
            if not np.all(np.isfinite(value)):
                raise DomainError(f"parameter {key} must be finite", quantity=key)
            if spec is not None and spec.positive and np.any(value <= 0):
                raise DomainError(f"parameter {key} must be positive", quantity=key)
            if spec is not None and spec.nonnegative and np.any(value < 0):
                raise DomainError(f"parameter {key} must be non-negative", quantity=key)
            if spec is not None and spec.upper is not None and np.any(value > spec.upper):
                raise DomainError(f"parameter {key} must not exceed {spec.upper:g}",
                                  quantity=key)
            out[key] = value
        else:
            out[key] = p.value  # nominal: a float, or list-valued data (not batched)
    try:
        bb = np.broadcast_shapes((b,), *(np.shape(out[k]) for k in given))
    except ValueError as exc:
        raise DomainError(f"batch sizes of x and params do not agree: {exc}",
                          quantity="params") from exc
    batch = int(bb[0])
    arrays = {k: np.broadcast_to(out[k], (batch,)) for k in given}
    return _BatchParams(arrays, {k: v for k, v in out.items() if k not in given}, batch), batch


class _BatchParams(Mapping[str, np.ndarray]):
    """Every parameter as an array (B,): given ones as passed, nominal ones made on access.

    List-valued data (polylines of the FE wing) are returned as stored, without a batch axis.
    """

    def __init__(self, arrays: dict[str, np.ndarray], nominal: dict[str, Any], batch: int
                 ) -> None:
        self._arrays = arrays
        self._nominal = nominal
        self._batch = batch
        self._made: dict[str, np.ndarray] = {}
        self._keys = (*arrays, *nominal)

    def __getitem__(self, key: str) -> np.ndarray:
        if key in self._arrays:
            return self._arrays[key]
        if key in self._made:
            return self._made[key]
        value = self._nominal[key]  # KeyError for an unknown key, as a dict
        arr = value if isinstance(value, np.ndarray) else np.full(self._batch, float(value))
        self._made[key] = arr
        return arr

    def __iter__(self) -> Any:
        return iter(self._keys)

    def __len__(self) -> int:
        return len(self._keys)

    def __contains__(self, key: object) -> bool:
        return key in self._arrays or key in self._nominal

    def chunk(self, sl: slice, size: int) -> _BatchParams:
        """Return the samples ``sl`` (``size`` of them)."""
        return _BatchParams({k: v[sl] for k, v in self._arrays.items()}, self._nominal, size)


# -- constraints and units ----------------------------------------------------------------------


def _constraints(values: Mapping[str, np.ndarray], params: Mapping[str, np.ndarray]
                 ) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for key in params:
        if not key.startswith("limits."):
            continue
        name = key.removeprefix("limits.")
        bound = np.asarray(params[key], float)
        m = _FREQ_LIMIT.match(name)
        if m:
            if "frequencies" not in values:
                continue
            i = int(m.group(1)) - 1
            freq = values["frequencies"]
            if i >= freq.shape[1]:
                continue
            w = freq[:, i]
            out[name] = bound / w - 1.0 if m.group(2) == "lower" else w / bound - 1.0
        elif name == "flutter_mach_lower":
            if "flutter_mach" in values:
                out[name] = bound / values["flutter_mach"] - 1.0
        elif name in values:
            out[name] = np.asarray(values[name], float) / bound - 1.0
    return out


def _display_units(problem: Problem, units: Mapping[str, str]) -> dict[str, str]:
    """Return the paper's unit of each response: that of its limit (or the limit it extends)."""
    limits = {k.removeprefix("limits."): p.unit for k, p in problem.params.items()
              if k.startswith("limits.") and p.unit}
    out = {}
    for name, si in units.items():
        if name in ("frequencies", "flutter_frequency") and "frequency_1_lower" in limits:
            out[name] = limits["frequency_1_lower"]
            continue
        unit = next((limits[k] for k in (name, f"{name}_upper", f"{name}_lower")
                     if k in limits), None)
        if unit is None:
            best = max((k for k in limits if name.startswith(k + "_")), key=len, default=None)
            unit = limits[best] if best is not None else si
        out[name] = unit
    return out


# -- the kernel ------------------------------------------------------------------------------------


def analyze(problem: Problem, x: Any = None, params: Mapping[str, Any] | None = None, *,
            options: Mapping[str, Any] | None = None, analyses: Iterable[str] | None = None,
            chunk_size: int = DEFAULT_CHUNK) -> Response:
    """Analyse designs ``x`` of ``problem`` with parameter values ``params``.

    Parameters
    ----------
    problem : Problem
        A loaded problem (:func:`fuzzywing.load_problem`).
    x : array_like or Mapping[str, array_like], optional
        Designs [SI]: (n_x,), (B, n_x), or a mapping name -> float or array (B,); missing
        names take their initial values. Default: the initial design.
    params : Mapping[str, float or array_like], optional
        Parameter values by dotted key [SI], floats or arrays (B,); missing keys take their
        nominal values.
    options : Mapping[str, Any], optional
        Overrides of ``[options]`` (e.g. ``{"flutter_modes": 6}``).
    analyses : iterable of str, optional
        Analyses to run (with their requirements); default every registered analysis that
        applies to the problem's model.
    chunk_size : int
        Samples per chunk of a large batch.

    Returns
    -------
    Response
        Values in SI with a batch axis, the paper's units and the constraints.

    Raises
    ------
    DomainError
        If a design variable or parameter is out of its domain (the message names it).
    UnknownNameError
        If a design variable, parameter or analysis name is unknown.

    """
    if not isinstance(problem, Problem):
        raise TypeError(f"analyze expects a loaded Problem, found {type(problem).__name__}; "
                        f"use fuzzywing.load_problem(...) first")
    load_builtin()
    if options:
        problem = dataclasses.replace(problem, options={**problem.options, **options})
    xs = _design(problem, x)
    pvals, batch = _params(problem, params, xs.shape[0])
    if xs.shape[0] not in (1, batch):
        raise DomainError(f"x has {xs.shape[0]} samples but params have {batch}", quantity="x")
    xs = np.broadcast_to(xs, (batch, xs.shape[1]))
    names = analysis_order(analyses, problem.model)
    for n in names:
        if not ANALYSES[n].applies_to(problem.model):
            raise UnknownNameError(f"analysis for model {problem.model!r}", n,
                                   [a for a, e in ANALYSES.items()
                                    if e.applies_to(problem.model)])
    pieces: list[dict[str, np.ndarray]] = []
    for start in range(0, batch, max(int(chunk_size), 1)):
        sl = slice(start, min(start + int(chunk_size), batch))
        sub = pvals if (sl.start == 0 and sl.stop == batch) else \
            pvals.chunk(sl, sl.stop - sl.start)
        model = build_model(problem, xs[sl], sub)
        ctx = AnalysisContext(problem, model, xs[sl], sub, problem.options)
        for n in names:
            out = ANALYSES[n].func(ctx)
            ctx.results.update(out)
        pieces.append(ctx.results)
    values = pieces[0] if len(pieces) == 1 else \
        {k: np.concatenate([p[k] for p in pieces], axis=0) for k in pieces[0]}
    units: dict[str, str] = {}
    for n in names:
        units.update(ANALYSES[n].responses)
    units = {k: units.get(k, "dimensionless") for k in values}
    display = _display_units(problem, units)
    return Response(problem.name, problem.design.names, np.array(xs), values, units, display,
                    _constraints(values, pvals), problem.design.units)
