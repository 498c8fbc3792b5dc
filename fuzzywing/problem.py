"""Problem files: loading, validation and the typed :class:`Problem` the kernel reads.

A problem file is TOML. Numeric data are strings ``"<number> <unit>"`` (pint syntax) in sections
``[material]``, ``[masses]``, ``[flight]``, ``[geometry]``, ``[landing]``, ``[gust]``,
``[taxi]``, ``[limits]``; design variables in ``[design.<name>]``; settings in ``[options]``;
uncertainty in ``[uncertainty]``; the paper's printed results in ``[paper]``. The loader checks
every key against :mod:`fuzzywing.schema`, converts every quantity once to SI and returns frozen
dataclasses. Every problem is reported as :class:`~fuzzywing.exceptions.ProblemFileError` naming
the file, the key path, what was expected and what was found.
"""

from __future__ import annotations

import dataclasses
import difflib
import hashlib
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
import pint

from fuzzywing.exceptions import ProblemFileError
from fuzzywing.schema import (
    DISTRIBUTION_KINDS,
    FUZZY_KINDS,
    RUNWAY_OPTIONS,
    TIRE,
    UNCERTAINTY_KEYS,
    OptionSpec,
    QuantitySpec,
    known_models,
    model_schema,
    option_error,
)
from fuzzywing.units import parse_quantity, to_si, ureg

__all__ = [
    "DesignSpace",
    "DesignVariable",
    "DistributionSpec",
    "FuzzySpec",
    "PaperReference",
    "Parameter",
    "Problem",
    "builtin_problems",
    "load_problem",
    "problem_from_text",
]

_TOP_SECTIONS = ("problem", "material", "masses", "flight", "geometry", "landing", "gust", "taxi",
                 "limits", "design", "options", "uncertainty", "paper")
_DESIGN_KEYS = ("symbol", "description", "initial", "lower", "upper", "tolerance")
_PAPER_KEYS = ("initial", "optimum", "active", "units")


@dataclass(frozen=True)
class FuzzySpec:
    """A fuzzy number in SI: interval (alpha-independent), triangular or trapezoidal.

    ``lower <= core_lower <= core_upper <= upper``; a triangle has ``core_lower == core_upper``
    (the mode), an interval has ``core == support``.
    """

    kind: str
    lower: float
    core_lower: float
    core_upper: float
    upper: float

    def cut(self, alpha: float) -> tuple[float, float]:
        """The alpha-cut ``[lo, hi]`` (SI) of this fuzzy number."""
        if not 0.0 <= alpha <= 1.0:
            raise ValueError(f"alpha must lie in [0, 1], got {alpha}")
        return (self.lower + alpha * (self.core_lower - self.lower),
                self.upper - alpha * (self.upper - self.core_upper))


@dataclass(frozen=True)
class DistributionSpec:
    """A probability distribution in SI given by kind, mean and coefficient of variation."""

    kind: str
    mean: float
    cov: float

    @property
    def std(self) -> float:
        """Standard deviation [SI unit of the quantity]."""
        return abs(self.mean) * self.cov

    def frozen(self) -> Any:
        """The equivalent ``scipy.stats`` frozen distribution (same mean and std)."""
        from scipy import stats

        if self.kind == "normal":
            return stats.norm(loc=self.mean, scale=self.std)
        if self.kind == "uniform":
            half = math.sqrt(3.0) * self.std  # a uniform of half-width h has std h/sqrt(3)
            return stats.uniform(loc=self.mean - half, scale=2 * half)
        # lognormal with the given mean and cov: sigma^2 = ln(1 + cov^2), mu = ln(mean) - sigma^2/2
        s2 = math.log1p(self.cov**2)
        return stats.lognorm(s=math.sqrt(s2), scale=self.mean * math.exp(-0.5 * s2))


@dataclass(frozen=True)
class Parameter:
    """One numeric datum of the problem.

    Attributes
    ----------
    key : str
        Dotted key path, e.g. ``"material.youngs_modulus"``.
    value : float or numpy.ndarray
        Value in SI base units.
    unit : str
        The unit as written in the problem file (the paper's), used for reports.
    text : str
        The original text, e.g. ``"15.95e6 psi"``.
    fuzzy, distribution
        Its uncertainty (``None`` for list-valued data).
    """

    key: str
    value: float | np.ndarray
    unit: str
    text: str | list[str]
    fuzzy: FuzzySpec | None = None
    distribution: DistributionSpec | None = None


@dataclass(frozen=True)
class DesignVariable:
    """One design variable: SI values, the paper's unit for display and its tolerance."""

    name: str
    symbol: str
    description: str
    initial: float
    lower: float
    upper: float
    tolerance: float
    unit: str


@dataclass(frozen=True)
class DesignSpace:
    """The design variables in order, with vector views of their data (SI)."""

    variables: tuple[DesignVariable, ...]

    @property
    def names(self) -> tuple[str, ...]:
        """Names of the design variables, in order."""
        return tuple(v.name for v in self.variables)

    @property
    def x0(self) -> np.ndarray:
        """Initial design [SI]."""
        return np.array([v.initial for v in self.variables])

    @property
    def lower(self) -> np.ndarray:
        """Lower bounds [SI]."""
        return np.array([v.lower for v in self.variables])

    @property
    def upper(self) -> np.ndarray:
        """Upper bounds [SI]."""
        return np.array([v.upper for v in self.variables])

    @property
    def tolerance(self) -> np.ndarray:
        """Manufacturing tolerance, the half-width of each variable's interval [SI]."""
        return np.array([v.tolerance for v in self.variables])

    @property
    def units(self) -> tuple[str, ...]:
        """The paper's unit of each variable."""
        return tuple(v.unit for v in self.variables)

    def __len__(self) -> int:
        return len(self.variables)

    def index(self, name: str) -> int:
        """Position of the variable ``name``."""
        return self.names.index(name)


@dataclass(frozen=True)
class PaperReference:
    """The paper's printed results, in the paper's units, for side-by-side tables."""

    initial: Mapping[str, tuple[float, float]]
    optimum: Mapping[str, tuple[float, float]]
    active: tuple[str, ...]
    units: Mapping[str, str]


@dataclass(frozen=True)
class Problem:
    """A validated problem: data in SI, design space, options, uncertainty and references.

    The kernel reads parameters by key through :meth:`nominal` (a plain dict of SI values),
    which is also what uncertainty modes perturb.
    """

    name: str
    title: str
    model: str
    source: str
    params: Mapping[str, Parameter]
    design: DesignSpace
    options: Mapping[str, Any]
    reliability: float
    paper: PaperReference
    raw: Mapping[str, Any] = field(repr=False, default_factory=dict)
    #: The problem file's text, as read: what a pickled problem carries.
    text: str = field(repr=False, default="")

    @property
    def fingerprint(self) -> str:
        """SHA-256 of :attr:`text` (hex): the identity of the problem's data."""
        return _fingerprint(self.text)

    def __reduce__(self) -> tuple[Any, tuple[str, str, str, dict[str, Any]]]:
        # Pickled by content: the file's text, its fingerprint and the options (which
        # dataclasses.replace may have changed), so that a worker, on this host or another,
        # rebuilds this very problem whatever became of the file; the mapping proxies cannot
        # be pickled themselves.
        return (_unpickle_problem, (self.text, self.fingerprint, self.source,
                                    dict(self.options)))

    def nominal(self) -> dict[str, float | np.ndarray]:
        """Nominal values of every parameter, by dotted key, in SI."""
        return {k: p.value for k, p in self.params.items()}

    def value(self, key: str) -> float:
        """Nominal SI value of the scalar parameter ``key``."""
        return float(self.params[key].value)

    def uncertain_keys(self) -> tuple[str, ...]:
        """Scalar parameters that carry an uncertainty declaration."""
        return tuple(k for k, p in self.params.items() if p.fuzzy is not None)

    def design_fuzzy(self) -> tuple[FuzzySpec, ...]:
        """Tolerance of each design variable about its initial value, as an interval."""
        return tuple(FuzzySpec("interval", v.initial - v.tolerance, v.initial, v.initial,
                               v.initial + v.tolerance) for v in self.design.variables)


# --------------------------------------------------------------------------------------------


def builtin_problems() -> dict[str, Path]:
    """Names and paths of the problem files shipped with the package."""
    folder = resources.files("fuzzywing") / "problems"
    return {Path(str(p)).stem: Path(str(p)) for p in folder.iterdir() if str(p).endswith(".toml")}


def _fingerprint(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _unpickle_problem(text: str, fingerprint: str, source: str,
                      options: dict[str, Any]) -> Problem:
    """Rebuild a pickled problem from its text, checked against its fingerprint."""
    if _fingerprint(text) != fingerprint:
        raise ProblemFileError("pickled problem: its text does not match its fingerprint",
                               path=source)
    problem = problem_from_text(text, source)
    if dict(problem.options) != options:
        problem = dataclasses.replace(problem, options=MappingProxyType(options))
    return problem


def problem_from_text(text: str, source: str = "<text>") -> Problem:
    """Load a problem from the text of a problem file; ``source`` names it in messages.

    Raises
    ------
    ProblemFileError
        If the text is not valid TOML or does not validate.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ProblemFileError(f"malformed TOML: {exc}", path=source) from exc
    return dataclasses.replace(_Loader(data, source).problem(), text=text)


def load_problem(name_or_path: str | Path) -> Problem:
    """Load a built-in problem by name (``"example1"``) or any problem file by path.

    Raises
    ------
    ProblemFileError
        If the file does not exist, is not valid TOML, or does not validate.
    """
    builtin = builtin_problems()
    text_name = str(name_or_path)
    if text_name in builtin:
        path = builtin[text_name]
    else:
        path = Path(name_or_path)
        if not path.is_file():
            hint = _suggest(text_name, builtin)
            raise ProblemFileError(
                f"no such problem file or built-in problem (built-in: {', '.join(sorted(builtin))})"
                + hint, path=text_name)
    try:
        text = Path(path).read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ProblemFileError(f"not a UTF-8 text file: {exc}", path=str(path)) from exc
    return problem_from_text(text, str(path))


def _suggest(name: str, choices: Any) -> str:
    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


class _Loader:
    """Walks one parsed TOML document against the schema, collecting SI values."""

    def __init__(self, data: dict[str, Any], path: str) -> None:
        self.data = data
        self.path = path

    def error(self, key: str | None, message: str) -> ProblemFileError:
        return ProblemFileError(message, path=self.path, key=key)

    def _check_keys(self, table: Mapping[str, Any], allowed: Any, where: str) -> None:
        for k in table:
            if k not in allowed:
                hint = _suggest(k, allowed)
                raise self.error(f"{where}.{k}" if where else k,
                                 f"unknown key{hint}; allowed here: {', '.join(sorted(allowed))}")

    def _table(self, table: Any, key: str) -> dict[str, Any]:
        if not isinstance(table, dict):
            raise self.error(key, f"expected a table, found {type(table).__name__} {table!r}")
        return table

    # -- quantities --------------------------------------------------------------------------

    def quantity(self, key: str, text: Any, spec: QuantitySpec,
                 context: Mapping[str, Any] | None = None) -> tuple[float, str]:
        """Parse, check dimension and range, and return (SI value, unit as written)."""
        if isinstance(text, bool) or not isinstance(text, (str, int, float)):
            raise self.error(key, f"expected a quantity such as {spec.example!r}, found {text!r}")
        try:
            q = parse_quantity(str(text))
        except ValueError as exc:
            raise self.error(key, f"expected a quantity such as {spec.example!r}: {exc}") from exc
        dim = spec.dimension
        if dim == TIRE:
            beta_text = (context or {}).get("tire_beta", "1")
            try:
                beta = float(parse_quantity(str(beta_text)).magnitude)
            except ValueError:
                beta = 1.0
            want = (ureg.newton / ureg.meter**beta).dimensionality
            dim_text = f"[force] / [length] ** {beta:g}"
        else:
            want = ureg.Quantity(1.0, "").dimensionality if dim == "dimensionless" else \
                ureg.get_dimensionality(dim)
            dim_text = dim
        if q.dimensionality != want:
            found = str(q.dimensionality) if q.dimensionality else "dimensionless"
            raise self.error(key, f"expected a quantity of dimension {dim_text} (e.g. "
                                  f"{spec.example!r}), found {text!r} of dimension {found}")
        try:
            value = to_si(q)
        except pint.errors.PintError as exc:  # pragma: no cover - offset units
            raise self.error(key, f"cannot convert {text!r} to SI: {exc}") from exc
        if not math.isfinite(value):
            raise self.error(key, f"expected a finite value, found {text!r}")
        if spec.positive and value <= 0:
            raise self.error(key, f"expected a positive value, found {text!r}")
        if spec.nonnegative and value < 0:
            raise self.error(key, f"expected a non-negative value, found {text!r}")
        if spec.upper is not None and value > spec.upper:
            raise self.error(key, f"expected a value <= {spec.upper:g}, found {text!r}")
        unit = f"{q.units:~}" if str(q.units) != "dimensionless" else ""
        return value, unit

    def section_quantities(self, section: str, specs: Mapping[str, QuantitySpec],
                           table: Mapping[str, Any]) -> dict[str, tuple[Any, str, Any]]:
        out: dict[str, tuple[Any, str, Any]] = {}
        for name, spec in specs.items():
            key = f"{section}.{name}"
            if name not in table:
                if spec.required:
                    raise self.error(key, f"missing required key (expected a quantity such as "
                                          f"{spec.example!r})")
                continue
            text = table[name]
            if spec.array:
                if not isinstance(text, list) or not text:
                    raise self.error(key, f"expected a non-empty list of quantities such as "
                                          f"{spec.example}, found {text!r}")
                vals, unit = [], ""
                for i, item in enumerate(text):
                    v, unit = self.quantity(f"{key}[{i}]", item, spec)
                    vals.append(v)
                out[key] = (np.array(vals), unit, text)
            else:
                v, unit = self.quantity(key, text, spec, table)
                out[key] = (v, unit, text)
        return out

    # -- the whole document ------------------------------------------------------------------

    def problem(self) -> Problem:
        d = self.data
        self._check_keys(d, _TOP_SECTIONS, "")
        head = self._table(d.get("problem", None) if "problem" in d else
                           self._missing("problem"), "problem")
        self._check_keys(head, ("name", "title", "model"), "problem")
        for k in ("name", "model"):
            if k not in head:
                raise self.error(f"problem.{k}", "missing required key")
        model = head["model"]
        if model not in known_models():
            raise self.error("problem.model", f"unknown structural model {model!r}"
                             f"{_suggest(str(model), known_models())}; "
                             f"available: {', '.join(known_models())}")
        qschema, oschema = model_schema(model)

        raw_values: dict[str, tuple[Any, str, Any]] = {}
        for section, specs in qschema.items():
            if section == "options.runway":
                continue
            table = self._table(d.get(section, {}), section)
            self._check_keys(table, specs, section)
            raw_values.update(self.section_quantities(section, specs, table))

        options = self.options(d.get("options", {}), oschema, qschema["options.runway"],
                               raw_values)
        design = self.design(d.get("design", None))
        reliability, params = self.uncertainty(d.get("uncertainty", {}), raw_values)
        paper = self.paper(d.get("paper", {}))
        return Problem(
            name=str(head["name"]), title=str(head.get("title", head["name"])), model=model,
            source=self.path, params=MappingProxyType(params), design=design,
            options=MappingProxyType(options), reliability=reliability, paper=paper,
            raw=MappingProxyType(d))

    def _missing(self, key: str) -> Any:
        raise self.error(key, "missing required section")

    def options(self, table: Any, oschema: Mapping[str, OptionSpec],
                runway_q: Mapping[str, QuantitySpec],
                raw_values: dict[str, tuple[Any, str, Any]]) -> dict[str, Any]:
        table = self._table(table, "options")
        allowed = {*oschema, "runway"}
        self._check_keys(table, allowed, "options")
        out: dict[str, Any] = {}
        for name, spec in oschema.items():
            value = table.get(name, spec.default)
            self._check_option(f"options.{name}", value, spec)
            out[name] = value
        self._check_flutter_range(out)
        runway = self._table(table.get("runway", {}), "options.runway")
        self._check_keys(runway, {*runway_q, *RUNWAY_OPTIONS}, "options.runway")
        for name, spec in RUNWAY_OPTIONS.items():
            value = runway.get(name, spec.default)
            self._check_option(f"options.runway.{name}", value, spec)
            out[f"runway.{name}"] = value
        raw_values.update(self.section_quantities(
            "options.runway", {k: s for k, s in runway_q.items()},
            {k: v for k, v in runway.items() if k in runway_q}))
        return out

    def _check_flutter_range(self, options: Mapping[str, Any]) -> None:
        """Refuse a flutter search range that is no search, naming the option."""
        from fuzzywing.analysis.flutter import check_search_range
        from fuzzywing.exceptions import DomainError

        try:
            check_search_range(float(options["flutter_mach_min"]),
                               float(options["flutter_mach_max"]),
                               float(options["flutter_mach_step"]))
        except DomainError as exc:
            raise self.error(f"options.{exc.quantity}", str(exc)) from exc

    def _check_option(self, key: str, value: Any, spec: OptionSpec) -> None:
        message = option_error(value, spec)
        if message is not None:
            raise self.error(key, message)

    def design(self, table: Any) -> DesignSpace:
        if table is None:
            raise self.error("design", "missing required section (one [design.<name>] table per "
                                       "design variable)")
        table = self._table(table, "design")
        if not table:
            raise self.error("design", "expected at least one design variable")
        variables = []
        for name, entry in table.items():
            where = f"design.{name}"
            entry = self._table(entry, where)
            self._check_keys(entry, _DESIGN_KEYS, where)
            for k in ("initial", "lower", "upper"):
                if k not in entry:
                    raise self.error(f"{where}.{k}", "missing required key")
            q0 = self._design_q(f"{where}.initial", entry["initial"])
            dim = q0.dimensionality
            vals = {}
            for k in ("initial", "lower", "upper", "tolerance"):
                if k not in entry:
                    continue
                q = self._design_q(f"{where}.{k}", entry[k])
                if q.dimensionality != dim:
                    raise self.error(f"{where}.{k}", f"expected the dimension of 'initial' "
                                     f"({dim}), found {entry[k]!r} ({q.dimensionality})")
                vals[k] = to_si(q)
                if not math.isfinite(vals[k]):
                    raise self.error(f"{where}.{k}", f"expected a finite value, found {entry[k]!r}")
            if vals["lower"] <= 0:
                raise self.error(f"{where}.lower", f"expected a positive bound (a size), found "
                                                    f"{entry['lower']!r}")
            if vals["lower"] > vals["upper"]:
                raise self.error(where, f"lower bound {entry['lower']!r} is greater than upper "
                                        f"bound {entry['upper']!r}")
            if not vals["lower"] <= vals["initial"] <= vals["upper"]:
                raise self.error(f"{where}.initial", f"initial design {entry['initial']!r} lies "
                                 f"outside the bounds [{entry['lower']}, {entry['upper']}]")
            tol = vals.get("tolerance", 0.0)
            if tol < 0:
                raise self.error(f"{where}.tolerance", f"expected a non-negative tolerance, "
                                                        f"found {entry['tolerance']!r}")
            variables.append(DesignVariable(
                name=name, symbol=str(entry.get("symbol", name)),
                description=str(entry.get("description", "")), initial=vals["initial"],
                lower=vals["lower"], upper=vals["upper"], tolerance=tol, unit=f"{q0.units:~}"))
        return DesignSpace(tuple(variables))

    def _design_q(self, key: str, text: Any) -> pint.Quantity:
        if not isinstance(text, str):
            raise self.error(key, f"expected a quantity such as '1.6 ft', found {text!r}")
        try:
            return parse_quantity(text)
        except ValueError as exc:
            raise self.error(key, str(exc)) from exc

    def uncertainty(self, table: Any, raw_values: dict[str, tuple[Any, str, Any]]
                    ) -> tuple[float, dict[str, Parameter]]:
        table = self._table(table, "uncertainty")
        self._check_keys(table, UNCERTAINTY_KEYS, "uncertainty")
        default_f = self._table(table.get("default_fuzzy", {"kind": "triangular",
                                                            "relative": 0.01}),
                                "uncertainty.default_fuzzy")
        default_d = self._table(table.get("default_distribution", {"kind": "normal",
                                                                   "cov": 0.01}),
                                "uncertainty.default_distribution")
        reliability = table.get("reliability", 0.99)
        if isinstance(reliability, bool) or not isinstance(reliability, (int, float)) or \
                not 0.0 < float(reliability) < 1.0:
            raise self.error("uncertainty.reliability",
                             f"expected a probability in (0, 1), found {reliability!r}")
        per = self._table(table.get("quantities", {}), "uncertainty.quantities")
        for k in per:
            if k not in raw_values:
                hint = _suggest(k, raw_values)
                raise self.error(f"uncertainty.quantities.{k}",
                                 f"not a quantity of this problem{hint}")
        params: dict[str, Parameter] = {}
        for key, (value, unit, text) in raw_values.items():
            if isinstance(value, np.ndarray):
                params[key] = Parameter(key, value, unit, text)
                continue
            entry = self._table(per.get(key, {}), f"uncertainty.quantities.{key}")
            self._check_keys(entry, ("fuzzy", "distribution"), f"uncertainty.quantities.{key}")
            fz = self.fuzzy(f"uncertainty.quantities.{key}.fuzzy",
                            entry.get("fuzzy", default_f), value)
            ds = self.distribution(f"uncertainty.quantities.{key}.distribution",
                                   entry.get("distribution", default_d), value)
            params[key] = Parameter(key, value, unit, text, fz, ds)
        return float(reliability), params

    def fuzzy(self, key: str, spec: Any, nominal: float) -> FuzzySpec:
        spec = self._table(spec, key)
        self._check_keys(spec, ("kind", "relative", "absolute", "core_relative"), key)
        kind = spec.get("kind", "triangular")
        if kind not in FUZZY_KINDS:
            raise self.error(f"{key}.kind", f"expected one of {', '.join(FUZZY_KINDS)}, "
                                            f"found {kind!r}{_suggest(str(kind), FUZZY_KINDS)}")
        if "absolute" in spec:
            try:
                half = to_si(parse_quantity(str(spec["absolute"])))
            except ValueError as exc:
                raise self.error(f"{key}.absolute", str(exc)) from exc
        else:
            rel = spec.get("relative", 0.0)
            if isinstance(rel, bool) or not isinstance(rel, (int, float)):
                raise self.error(f"{key}.relative", f"expected a number, found {rel!r}")
            half = abs(nominal) * float(rel)
        if not math.isfinite(half) or half < 0:
            raise self.error(key, f"expected a finite non-negative spread, found {half!r}")
        core = 0.0
        if kind == "trapezoidal":
            core = abs(nominal) * float(spec.get("core_relative", 0.0))
            if core > half:
                raise self.error(f"{key}.core_relative", "core wider than support")
        elif kind == "interval":
            core = half
        return FuzzySpec(kind, nominal - half, nominal - core, nominal + core, nominal + half)

    def distribution(self, key: str, spec: Any, nominal: float) -> DistributionSpec:
        spec = self._table(spec, key)
        self._check_keys(spec, ("kind", "cov"), key)
        kind = spec.get("kind", "normal")
        if kind not in DISTRIBUTION_KINDS:
            raise self.error(f"{key}.kind", f"expected one of {', '.join(DISTRIBUTION_KINDS)}, "
                             f"found {kind!r}{_suggest(str(kind), DISTRIBUTION_KINDS)}")
        cov = spec.get("cov", 0.0)
        if isinstance(cov, bool) or not isinstance(cov, (int, float)) or not math.isfinite(cov) \
                or cov < 0:
            raise self.error(f"{key}.cov", f"expected a non-negative coefficient of variation, "
                                           f"found {cov!r}")
        if kind == "lognormal" and nominal <= 0:
            raise self.error(key, "a lognormal distribution needs a positive nominal value")
        return DistributionSpec(kind, nominal, float(cov))

    def paper(self, table: Any) -> PaperReference:
        table = self._table(table, "paper")
        self._check_keys(table, _PAPER_KEYS, "paper")

        def pairs(name: str) -> dict[str, tuple[float, float]]:
            sub = self._table(table.get(name, {}), f"paper.{name}")
            out = {}
            for k, v in sub.items():
                if not (isinstance(v, list) and len(v) == 2 and
                        all(isinstance(e, (int, float)) and not isinstance(e, bool) for e in v)):
                    raise self.error(f"paper.{name}.{k}", f"expected [lo, hi], found {v!r}")
                out[k] = (float(v[0]), float(v[1]))
            return out

        active = self._table(table.get("active", {}), "paper.active").get("names", [])
        units = self._table(table.get("units", {}), "paper.units")
        return PaperReference(MappingProxyType(pairs("initial")),
                              MappingProxyType(pairs("optimum")), tuple(active),
                              MappingProxyType(dict(units)))
