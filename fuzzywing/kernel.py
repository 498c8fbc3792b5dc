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
import weakref
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fuzzywing.analysis.flutter import STABLE_TO_LIMIT, UNSTABLE_AT_START
from fuzzywing.analysis.registry import ANALYSES, AnalysisContext, analysis_order, load_builtin
from fuzzywing.exceptions import DomainError, UnknownNameError
from fuzzywing.problem import Problem
from fuzzywing.schema import RUNWAY_OPTIONS, model_schema, option_error
from fuzzywing.structure import build_model
from fuzzywing.units import compact_unit, display_unit, from_si

__all__ = ["DEFAULT_CHUNK", "Response", "analysis_context", "analyze", "registered_responses",
           "response_units"]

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
        SI unit of each response (pint syntax; ``""`` for a pure number: a Mach number, a
        flag, a count, a status code, a mode index).
    display_units : dict[str, str]
        The paper's unit of each response for this problem (pint syntax, ``""`` for a pure
        number): :func:`fuzzywing.units.display_unit` of its SI unit in the problem's
        ``unit_system``, the units every output of the package shows it in.
    constraints : dict[str, numpy.ndarray]
        ``g_i`` (B,) by limit name; feasible where ``<= 0`` [-].
    design_units : tuple of str
        The paper's unit of each design variable (that of its problem file).
    objects : dict[str, Any]
        The analysis objects asked for with ``analyze(..., keep=...)``, by analysis name: the
        :class:`~fuzzywing.analysis.flutter.FlutterResult`, the trim result, and the landing,
        taxiing and gust cases with their time histories.

    """

    problem: str
    design_names: tuple[str, ...]
    x: np.ndarray
    values: dict[str, np.ndarray]
    units: dict[str, str]
    display_units: dict[str, str]
    constraints: dict[str, np.ndarray]
    design_units: tuple[str, ...] = field(default=())
    objects: dict[str, Any] = field(default_factory=dict, repr=False)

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
        """Response ``name`` in its paper's unit, :attr:`display_units` (a pure number as is)."""
        value = self[name]
        unit = self.display_units.get(name, "")
        if not unit or not np.issubdtype(value.dtype, np.floating):
            return value  # a flag, a count, a status code, a mode index or a Mach number
        return np.asarray(from_si(value, unit))

    def to_dict(self, index: int = 0) -> dict[str, Any]:
        """Sample ``index`` as the JSON object of ``fuzzywing analyze --json``.

        ``{"problem", "x", "responses", "constraints"}``, each entry of the last three
        ``{"value": number or list, "unit": str}`` in the paper's units (pint syntax without
        spaces, :func:`~fuzzywing.units.compact_unit`; ``""`` for a pure number; NaN as
        ``null``): a design variable in the unit of its problem file, a response in
        :attr:`display_units`, a constraint ``g_i`` a pure number.
        """
        units = self.design_units or ("",) * len(self.design_names)
        x = {n: {"value": _num(from_si(float(v), u) if u else float(v)), "unit": compact_unit(u)}
             for n, v, u in zip(self.design_names, self.x[index], units, strict=True)}
        responses = {name: {"value": _num(self.in_paper_units(name)[index]),
                            "unit": self.display_units.get(name, "")} for name in self.values}
        return {"problem": self.problem, "x": x, "responses": responses,
                "constraints": {k: {"value": _num(v[index]), "unit": ""}
                                for k, v in self.constraints.items()}}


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


def _params(problem: Problem, params: Mapping[str, Any] | None, b: int,
            prepared: _Prepared | None = None) -> tuple[_BatchParams, int]:
    prepared = prepared or _prepared(problem)
    given = dict(params or {})
    unknown = [k for k in given if k not in problem.params]
    if unknown:
        raise UnknownNameError("parameter", unknown[0], list(problem.params))
    quantities = model_schema(problem.model)[0] if given else {}
    out: dict[str, Any] = {}
    for key in (k for k in prepared.keys if k in given) if given else ():  # problem's order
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
    try:
        bb = np.broadcast_shapes((b,), *(np.shape(v) for v in out.values())) if out else (b,)
    except ValueError as exc:
        raise DomainError(f"batch sizes of x and params do not agree: {exc}",
                          quantity="params") from exc
    batch = int(bb[0])
    # given ones in the order given, then the nominal ones in the problem's order
    arrays = {k: np.broadcast_to(out[k], (batch,)) for k in given}
    keys = (*arrays, *(k for k in prepared.keys if k not in arrays)) if arrays else \
        prepared.keys
    return _BatchParams(arrays, prepared, batch, keys), batch


class _Prepared:
    """What the kernel derives from a problem's parameters alone, made once per problem.

    A :class:`~fuzzywing.problem.Problem` is immutable, so its parameter keys, nominal values,
    limits and their units can be read once and reused by every call of :func:`analyze`.

    Attributes
    ----------
    keys : tuple of str
        Parameter keys in the problem's order.
    rows : dict[str, int]
        Row of each scalar parameter in :attr:`values`.
    values : numpy.ndarray, shape (n_scalar,)
        Nominal values of the scalar parameters [SI].
    data : dict[str, numpy.ndarray]
        List-valued parameters (not batched), as stored.
    limits : tuple of (str, str, str, int)
        ``(name, key, form, index)`` of every ``limits.*`` key in the problem's order:
        form ``"lower"``/``"upper"`` for ``frequency_<index+1>_*``, ``"flutter"`` for
        ``flutter_mach_lower``, else ``"ratio"`` (``r / r^u - 1``).

    """

    def __init__(self, problem: Problem) -> None:
        self.keys: tuple[str, ...] = tuple(problem.params)
        values = {k: p.value for k, p in problem.params.items()}
        self.data = {k: v for k, v in values.items() if isinstance(v, np.ndarray)}
        scalar = [k for k in self.keys if k not in self.data]
        self.rows = {k: i for i, k in enumerate(scalar)}
        self.values = np.array([float(values[k]) for k in scalar])
        limits = []
        for key in self.keys:
            if not key.startswith("limits."):
                continue
            name = key.removeprefix("limits.")
            m = _FREQ_LIMIT.match(name)
            if m:
                limits.append((name, key, m.group(2), int(m.group(1)) - 1))
            elif name == "flutter_mach_lower":
                limits.append((name, key, "flutter", -1))
            else:
                limits.append((name, key, "ratio", -1))
        self.limits: tuple[tuple[str, str, str, int], ...] = tuple(limits)


#: Prepared data by ``id`` of a live problem (with a weak reference that drops the entry).
_PREPARED: dict[int, tuple[weakref.ref[Problem], _Prepared]] = {}


def _prepared(problem: Problem) -> _Prepared:
    """The :class:`_Prepared` data of ``problem``, made on first use."""
    key = id(problem)
    entry = _PREPARED.get(key)
    if entry is not None and entry[0]() is problem:
        return entry[1]
    out = _Prepared(problem)
    def forget(_ref: weakref.ref[Problem], key: int = key) -> None:
        _PREPARED.pop(key, None)

    _PREPARED[key] = (weakref.ref(problem, forget), out)
    return out


class _BatchParams(Mapping[str, np.ndarray]):
    """Every parameter as an array (B,): given ones as passed, nominal ones made on access.

    List-valued data (polylines of the FE wing) are returned as stored, without a batch axis.
    The nominal scalars of a batch are rows of one (n_scalar, B) array, made on first access;
    each row is handed out as the same array every time (the analyses read the parameters
    many times over).
    """

    def __init__(self, arrays: dict[str, np.ndarray], prepared: _Prepared, batch: int,
                 keys: tuple[str, ...]) -> None:
        self._arrays = arrays
        self._prepared = prepared
        self._batch = batch
        self._block: np.ndarray | None = None
        self._keys = keys
        self._out = dict(arrays)  # every array handed out so far, by key

    def __getitem__(self, key: str) -> np.ndarray:
        out = self._out.get(key)
        if out is not None:
            return out
        prep = self._prepared
        row = prep.rows.get(key)
        if row is None:
            return prep.data[key]  # KeyError for an unknown key, as a dict
        if self._block is None:
            self._block = np.empty((prep.values.size, self._batch))
            self._block[...] = prep.values[:, None]
        out = self._out[key] = self._block[row]
        return out

    def __iter__(self) -> Any:
        return iter(self._keys)

    def __len__(self) -> int:
        return len(self._keys)

    def __contains__(self, key: object) -> bool:
        return key in self._arrays or key in self._prepared.rows or key in self._prepared.data

    def chunk(self, sl: slice, size: int) -> _BatchParams:
        """Return the samples ``sl`` (``size`` of them)."""
        return _BatchParams({k: v[sl] for k, v in self._arrays.items()}, self._prepared, size,
                            self._keys)


# -- constraints and units ----------------------------------------------------------------------


def _constraints(values: Mapping[str, np.ndarray], params: _BatchParams,
                 options: Mapping[str, Any]) -> dict[str, np.ndarray]:
    limits = params._prepared.limits
    given = params._arrays
    if given:  # the limits passed as parameters come first, in the order of the parameters
        first = [lim for k in given for lim in limits if lim[1] == k]
        limits = (*first, *(lim for lim in limits if lim[1] not in given))
    one = params._batch == 1  # a batch of one: the same formulas on Python floats
    out: dict[str, Any] = {}
    for name, key, form, i in limits:
        if form in ("lower", "upper"):
            freq = values.get("frequencies")
            if freq is None or i >= freq.shape[1]:
                continue
            r = freq[:, i]
        elif form == "flutter":
            if "flutter_mach" not in values:
                continue
            r = _flutter_mach_bound(values, options)
        else:
            value = values.get(name)
            if value is None:
                continue
            r = np.asarray(value, float)
        bound = np.asarray(params[key], float)
        if one and r.size == 1 and bound.size == 1:
            bf, rf = bound.item(), r.item()
            # zero, infinite or NaN: numpy's result and warning, as for a batch
            if bf != 0.0 and rf != 0.0 and math.isfinite(bf) and math.isfinite(rf):
                out[name] = np.array([_ratio_constraint(form, bf, rf)])
                continue
        out[name] = _ratio_constraint(form, bound, r)
    return out


def _ratio_constraint(form: str, bound: Any, r: Any) -> Any:
    """``g`` of a limit of form ``form`` (:class:`_Prepared`) with bound ``bound`` on ``r``.

    ``bound / r - 1`` for a lower bound (a frequency's, the flutter Mach number's), else
    ``r / bound - 1``; arrays or floats.
    """
    return bound / r - 1.0 if form in ("lower", "flutter") else r / bound - 1.0


def _flutter_mach_bound(values: Mapping[str, np.ndarray], options: Mapping[str, Any]
                        ) -> np.ndarray:
    """The flutter Mach number, or the end of the search range beyond which it lies.

    Where the search found no crossing inside its range the reported ``flutter_mach`` is NaN;
    a lower-bound constraint on it is then evaluated at the end of the range that bounds it:
    ``flutter_mach_min`` for a system already unstable there (``M_F`` is below it, so the
    constraint is violated whenever its bound exceeds ``flutter_mach_min``, as in both
    examples), ``flutter_mach_max`` for one stable up to there (satisfied unless the bound
    exceeds the range). A NaN constraint would pass for satisfied.
    """
    mach = np.asarray(values["flutter_mach"], float)
    status = values.get("flutter_status")
    if status is None:
        return mach
    return np.where(status == UNSTABLE_AT_START, float(options["flutter_mach_min"]),
                    np.where(status == STABLE_TO_LIMIT, float(options["flutter_mach_max"]),
                             mach))


def registered_responses() -> dict[str, str]:
    """Every response of the registered analyses and its SI unit.

    As :func:`fuzzywing.units.compact_unit` spells it: ``""`` for a pure number (a Mach
    number, a flag, a count, a status code, a mode index), which an analysis may register as
    ``"dimensionless"`` too.
    """
    return dict(_registered_units())


#: :func:`registered_responses` of the registry's entries, and the units by unit system of
#: the responses of a set of names (:func:`response_units`), remembered while the registry
#: holds the same entries (registering an analysis replaces its entry).
_UNITS_CACHE: dict[Any, Any] = {}


def _registered_units() -> dict[str, str]:
    """:func:`registered_responses`, shared between calls (the caller does not change it)."""
    _load_analyses()
    entries = tuple(ANALYSES.values())
    cached = _UNITS_CACHE.get(None)
    if cached is None or cached[0] != entries:
        _UNITS_CACHE.clear()
        units = {name: compact_unit(unit) for analysis in entries
                 for name, unit in analysis.responses.items()}
        cached = _UNITS_CACHE[None] = (entries, units)
    units_out: dict[str, str] = cached[1]
    return units_out


def response_units(names: Iterable[str], system: str) -> tuple[dict[str, str], dict[str, str]]:
    """SI and paper's units of the responses ``names`` of the registered analyses.

    Parameters
    ----------
    names : iterable of str
        Response names as the analyses return them (``"stress_taxi"``, ``"frequencies"``).
    system : str
        The unit system of the paper's units (:data:`fuzzywing.units.UNIT_SYSTEMS`).

    Returns
    -------
    si, paper : dict[str, str]
        Each response's SI unit (:func:`registered_responses`) and its unit in ``system``
        (:func:`fuzzywing.units.display_unit`), pint syntax; ``""`` for a pure number and for
        a name no analysis registers.
    """
    registered = _registered_units()  # clears the remembered units when the registry changed
    key = (tuple(names), system)
    cached = _UNITS_CACHE.get(key)
    if cached is None:
        si = {name: registered.get(name, "") for name in key[0]}
        cached = _UNITS_CACHE[key] = (si, {name: display_unit(unit, system)
                                           for name, unit in si.items()})
    return dict(cached[0]), dict(cached[1])


# -- the kernel ------------------------------------------------------------------------------------

_ANALYSES_LOADED = False


def _load_analyses() -> None:
    """:func:`load_builtin` on the first call (the imports do not change afterwards)."""
    global _ANALYSES_LOADED
    if not _ANALYSES_LOADED:
        load_builtin()
        _ANALYSES_LOADED = True



def _with_options(problem: Problem, options: Mapping[str, Any]) -> Problem:
    """``problem`` with ``options`` overriding its ``[options]``, checked as a file's are.

    Raises
    ------
    UnknownNameError
        For a key that is no option of the problem's model (with the close match, if any).
    DomainError
        For a value of the wrong type or outside the option's choices.

    """
    _, schema = model_schema(problem.model)
    for key, value in options.items():
        if key not in problem.options:
            raise UnknownNameError("option", key, sorted(problem.options))
        spec = schema.get(key) or RUNWAY_OPTIONS.get(key.removeprefix("runway."))
        message = option_error(value, spec) if spec is not None else None
        if message is not None:
            raise DomainError(f"option {key}: {message}", quantity=key)
    return dataclasses.replace(problem, options={**problem.options, **options})


def _inputs(problem: Problem, x: Any, params: Mapping[str, Any] | None,
            options: Mapping[str, Any] | None
            ) -> tuple[Problem, np.ndarray, _BatchParams, _Prepared]:
    """The problem with ``options`` applied, designs (B, n_x) and parameters of a batch."""
    if not isinstance(problem, Problem):
        raise TypeError(f"analyze expects a loaded Problem, found {type(problem).__name__}; "
                        f"use fuzzywing.load_problem(...) first")
    _load_analyses()
    prepared = _prepared(problem)  # of the parameters, which options do not change
    if options:
        problem = _with_options(problem, options)
    xs = _design(problem, x)
    pvals, batch = _params(problem, params, xs.shape[0], prepared)
    if xs.shape[0] not in (1, batch):
        raise DomainError(f"x has {xs.shape[0]} samples but params have {batch}", quantity="x")
    if xs.shape[0] != batch:  # one design for a batch of parameter samples
        xs = np.broadcast_to(xs, (batch, xs.shape[1]))
    else:  # read-only, as the broadcast view is: the analyses do not write into the designs
        xs = xs.view()
        xs.flags.writeable = False
    return problem, xs, pvals, prepared


def _located(problem: Problem, where: str, exc: DomainError) -> DomainError:
    """``exc`` with the problem (name and file) and the model or analysis that raised it.

    An input that only an analysis can find wrong (a quantity derived from the design, a
    combination of parameters) is still reported against the input the user gave.
    """
    return DomainError(f"{problem.name} ({problem.source}), {where}: {exc}",
                       quantity=exc.quantity)


def analysis_context(problem: Problem, x: Any = None, params: Mapping[str, Any] | None = None,
                     *, options: Mapping[str, Any] | None = None) -> AnalysisContext:
    """The structural model and analysis context of designs ``x``, as :func:`analyze` makes them.

    For work on the analysis objects themselves (the aeroelastic system of
    :func:`fuzzywing.analysis.flutter.flutter_system`, a load case's histories) rather than
    the responses. Arguments as for :func:`analyze`; the whole batch in one context.
    """
    problem, xs, pvals, _ = _inputs(problem, x, params, options)
    return AnalysisContext(problem, build_model(problem, xs, pvals), xs, pvals, problem.options)


def _analyses_to_run(analyses: Iterable[str] | None, model: str) -> list[str]:
    """:func:`analysis_order` of ``analyses`` for ``model``, each checked to apply to it.

    Remembered by the names asked for while the registry holds the same entries.

    Raises
    ------
    UnknownNameError
        For an analysis that is not registered or does not apply to ``model``.

    """
    _load_analyses()
    wanted = None if analyses is None else tuple(analyses)
    entries = tuple(ANALYSES.values())
    key = ("order", wanted, model)
    cached = _ORDER_CACHE.get(key)
    if cached is not None and cached[0] == entries:
        return list(cached[1])
    names = analysis_order(wanted, model)
    for n in names:
        if not ANALYSES[n].applies_to(model):
            raise UnknownNameError(f"analysis for model {model!r}", n,
                                   [a for a, e in ANALYSES.items() if e.applies_to(model)])
    _ORDER_CACHE[key] = (entries, tuple(names))
    return names


#: :func:`_analyses_to_run` by its arguments, with the registry's entries it was made from.
_ORDER_CACHE: dict[Any, tuple[tuple[Any, ...], tuple[str, ...]]] = {}


def analyze(problem: Problem, x: Any = None, params: Mapping[str, Any] | None = None, *,
            options: Mapping[str, Any] | None = None, analyses: Iterable[str] | None = None,
            chunk_size: int = DEFAULT_CHUNK, keep: Iterable[str] = ()) -> Response:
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
    keep : iterable of str, optional
        Analyses whose objects to return in :attr:`Response.objects` (``"trim"``,
        ``"flutter"``, ``"landing"``, ``"taxiing"``, ``"gust"``); the load cases then keep
        their stress histories. For a batch of one chunk.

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
    problem, xs, pvals, prepared = _inputs(problem, x, params, options)
    batch = xs.shape[0]
    names = _analyses_to_run(analyses, problem.model)
    kept = frozenset(keep)
    for n in sorted(kept - set(names)) if kept else ():
        raise UnknownNameError("analysis to keep (not among those run)", n, names)
    if kept and batch > chunk_size:
        raise DomainError(f"keep= returns the analysis objects of one chunk; the batch has "
                          f"{batch} samples, more than chunk_size = {chunk_size}",
                          quantity="keep")
    pieces: list[dict[str, np.ndarray]] = []
    for start in range(0, batch, max(int(chunk_size), 1)):
        sl = slice(start, min(start + int(chunk_size), batch))
        sub = pvals if (sl.start == 0 and sl.stop == batch) else \
            pvals.chunk(sl, sl.stop - sl.start)
        try:
            model = build_model(problem, xs[sl], sub)
        except DomainError as exc:
            raise _located(problem, "the structural model", exc) from exc
        ctx = AnalysisContext(problem, model, xs[sl], sub, problem.options, keep=kept)
        for n in names:
            try:
                out = ANALYSES[n].func(ctx)
            except DomainError as exc:
                raise _located(problem, f"the {n} analysis", exc) from exc
            ctx.results.update(out)
        pieces.append(ctx.results)
    values = pieces[0] if len(pieces) == 1 else \
        {k: np.concatenate([p[k] for p in pieces], axis=0) for k in pieces[0]}
    units, display = response_units(values, problem.unit_system)
    objects = {n: ctx.store[n] for n in kept}  # one chunk: the last context is the only one
    return Response(problem.name, problem.design.names, np.array(xs), values, units, display,
                    _constraints(values, pvals, problem.options), problem.design.units,
                    objects)
