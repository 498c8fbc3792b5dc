"""The documented numbers: one producer and one renderer per table of computed results.

Each *group* is one table of ``docs/*.md``. Its producer computes, from the code, the numbers
that table shows, as a flat ``{name: value}`` dict in the units the table shows (floats;
integers for counts and mode indices; booleans for flags). Its renderer turns such a dict back
into the table's Markdown, with today's columns, rounding and fixed text (the paper's columns,
labels, option names). ``tests/pins/values.json`` holds the pinned values,
``tests/pins/test_pins.py`` recomputes and compares them, and ``scripts/regenerate_pins.py``
rewrites ``values.json`` and the doc tables between the markers ``<!-- pins:GROUP -->`` and
``<!-- /pins:GROUP -->`` (docs/pins.md).

The kernel groups go through the public API (:func:`fuzzywing.load_problem`, and for a
changed ``[geometry]`` :func:`fuzzywing.problem.problem_from_text` on a problem file's text,
:func:`fuzzywing.analyze`, and for the model-level quantities
:func:`fuzzywing.kernel.analysis_context` and the :class:`StructuralModel` interface); the
study groups read the stored study outputs in ``docs/results/`` (written by
``scripts/compare_methods.py`` and the alpha-cut sweep), because rerunning the studies takes
minutes.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import brentq

import fuzzywing
from fuzzywing.analysis.taxiing import taxi_of_model
from fuzzywing.kernel import analysis_context
from fuzzywing.problem import problem_from_text
from fuzzywing.report import ROWS, TIDY_COLUMNS
from fuzzywing.units import G0, from_si, parse_quantity, to_si

__all__ = ["GROUPS", "ROOT", "RTOL", "Group", "differences", "doc_table", "replace_table"]

#: The repository's root folder (this file is ``tests/pins/documented.py``).
ROOT = Path(__file__).resolve().parents[2]
#: Relative tolerance of the comparison of recomputed values with the pins.
RTOL = 1e-6

Value = float | int | bool
Values = dict[str, Value]


@dataclass(frozen=True)
class Group:
    """One documented table: where it is, how its numbers are made and how it is printed.

    Attributes
    ----------
    name : str
        Group name, also the name in the doc markers and the key in ``values.json``.
    doc : str
        The Markdown file holding the table, relative to the repository root.
    table : str
        The table's heading or caption in that file, for people.
    produce : callable
        ``() -> {name: value}``: the numbers of the table, computed.
    render : callable
        ``({name: value}) -> str``: the table's Markdown (no trailing newline).
    slow : bool
        True when the producer takes more than a few seconds (the test is marked slow).

    """

    name: str
    doc: str
    table: str
    produce: Callable[[], Values]
    render: Callable[[Mapping[str, Value]], str]
    slow: bool = False


#: Every group by name, in the order of the docs.
GROUPS: dict[str, Group] = {}


def _group(name: str, doc: str, table: str, render: Callable[[Mapping[str, Value]], str],
           slow: bool = False) -> Callable[[Callable[[], Values]], Callable[[], Values]]:
    """Register the decorated producer as group ``name`` with its renderer."""

    def register(produce: Callable[[], Values]) -> Callable[[], Values]:
        if name in GROUPS:
            raise ValueError(f"group {name!r} registered twice")
        GROUPS[name] = Group(name, doc, table, produce, render, slow)
        return produce

    return register


# -- comparison -----------------------------------------------------------------------------------


def _same(pinned: Value, value: Value, rtol: float) -> bool:
    """Whether ``value`` reproduces ``pinned``: booleans and integers exactly, floats to rtol."""
    if isinstance(pinned, bool) or isinstance(value, bool):
        return type(pinned) is type(value) and pinned == value
    if isinstance(pinned, int) or isinstance(value, int):
        # a count or a mode index: exact, and of the same kind (3 and 3.0 are different pins)
        return type(pinned) is type(value) and pinned == value
    if math.isnan(pinned) or math.isnan(value):
        return math.isnan(pinned) and math.isnan(value)
    return math.isclose(value, pinned, rel_tol=rtol, abs_tol=0.0)


def differences(pinned: Mapping[str, Value], values: Mapping[str, Value],
                rtol: float = RTOL) -> list[str]:
    """Describe every name whose value differs from its pin (empty when all reproduce).

    Parameters
    ----------
    pinned, values : Mapping[str, float | int | bool]
        The pins of one group and the values computed now.
    rtol : float
        Relative tolerance for floats; NaN equals NaN; integers and booleans compare exactly.

    Returns
    -------
    list of str
        One line per missing, extra or different name.

    """
    out = [f"{k}: pinned but not computed" for k in pinned if k not in values]
    out += [f"{k}: computed but not pinned" for k in values if k not in pinned]
    out += [f"{k}: pinned {pinned[k]!r}, computed {values[k]!r}" for k in pinned
            if k in values and not _same(pinned[k], values[k], rtol)]
    return out


# -- the markers in the docs ----------------------------------------------------------------------


def _marker_span(text: str, name: str) -> tuple[list[str], int, int, str]:
    """Lines of ``text``, the indices of the two marker lines of ``name`` and their indentation."""
    lines = text.split("\n")
    start = [i for i, s in enumerate(lines) if s.strip() == f"<!-- pins:{name} -->"]
    end = [i for i, s in enumerate(lines) if s.strip() == f"<!-- /pins:{name} -->"]
    if len(start) != 1 or len(end) != 1 or end[0] <= start[0]:
        raise ValueError(f"expected one pair of markers <!-- pins:{name} --> ... "
                         f"<!-- /pins:{name} -->, found {len(start)} start and {len(end)} end")
    indent = lines[start[0]][: len(lines[start[0]]) - len(lines[start[0]].lstrip())]
    return lines, start[0], end[0], indent


def doc_table(text: str, name: str) -> str:
    """The text between the markers of group ``name``, without the markers' indentation.

    A table inside a list item is indented like the item's text; the renderers print it
    unindented and the indentation is the markers'.
    """
    lines, i, j, indent = _marker_span(text, name)
    body = lines[i + 1:j]
    for s in body:
        if s.strip() and not s.startswith(indent):
            raise ValueError(f"a line between the markers of {name} is indented less than "
                             f"the markers: {s!r}")
    return "\n".join(s[len(indent):] for s in body)


def replace_table(text: str, name: str, table: str) -> str:
    """``text`` with the lines between the markers of ``name`` replaced by ``table``."""
    lines, i, j, indent = _marker_span(text, name)
    body = [indent + s if s else s for s in table.split("\n")]
    return "\n".join([*lines[: i + 1], *body, *lines[j:]])


# -- formatting ----------------------------------------------------------------------------------


def _row(cells: Sequence[str], empty: str) -> str:
    return "|" + "|".join(f" {c} " if c else empty for c in cells) + "|"


def _table(header: Sequence[str], rows: Sequence[Sequence[str]], empty: str = " ") -> str:
    """A Markdown table; ``empty`` is the inside of an empty cell.

    The hand-written tables of the docs print an empty cell as ``| |``; the study tables,
    written by :func:`fuzzywing.report.to_markdown`, as ``|  |``.
    """
    return "\n".join([_row(header, empty), "|" + "|".join("---" for _ in header) + "|",
                      *(_row(r, empty) for r in rows)])


def _fixed(v: Value, digits: int) -> str:
    """``v`` with ``digits`` decimals."""
    return "NaN" if math.isnan(v) else f"{v:.{digits}f}"


def _sig(v: Value, digits: int) -> str:
    """``v`` with ``digits`` significant digits, trailing zeros kept (``39.020``)."""
    if math.isnan(v) or v == 0:
        return _fixed(v, digits - 1)
    decimals = max(digits - 1 - math.floor(math.log10(abs(v))), 0)
    text = f"{v:.{decimals}f}"
    if len(text.lstrip("-").replace(".", "").lstrip("0")) > digits:  # rounded up a decade
        text = f"{v:.{max(decimals - 1, 0)}f}"
    return text


def _sci(v: Value, digits: int) -> str:
    """``v`` as ``4.59e6``: a mantissa with ``digits`` decimals, a plain exponent."""
    if math.isnan(v):
        return "NaN"
    mantissa, exponent = f"{v:.{digits}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def _e6(v: Value) -> str:
    """``v`` in millions with three decimals, as ``0.991e6``."""
    return "NaN" if math.isnan(v) else f"{v / 1e6:.3f}e6"


def _thousands(v: Value) -> str:
    """``v`` rounded to a whole number with thousands separators (``47,859``)."""
    return "NaN" if math.isnan(v) else f"{v:,.0f}"


def _g5(v: Value) -> str:
    """Five significant digits as ``%.5g`` (the study tables' format, fuzzywing.report)."""
    return f"{v:.5g}"


def _percent(v: Value, lo: float, hi: float) -> str:
    """Deviation of ``v`` from the midpoint of ``[lo, hi]`` in percent, one decimal."""
    return f"{100.0 * (v / (0.5 * (lo + hi)) - 1.0):+.1f} %"


def _bold(text: str, on: bool) -> str:
    return f"**{text}**" if on else text


# -- helpers of the producers --------------------------------------------------------------------


@cache
def _problem(name: str) -> fuzzywing.Problem:
    """A built-in problem, loaded once (a Problem is immutable)."""
    return fuzzywing.load_problem(name)


def _si(text: str) -> float:
    """The SI magnitude of a quantity string such as ``"1.556 ft"``."""
    return to_si(parse_quantity(text))


def _paper(r: fuzzywing.Response, name: str, index: int | None = None) -> float:
    """Response ``name`` of sample 0 in the paper's unit (``index``: column of a 2-D one)."""
    value = r.in_paper_units(name)[0]
    return float(value if index is None else value[index])


#: Analyses without the dynamic load cases (they take most of an analysis's time).
_STATIC = ("modal", "trim", "flutter")


def _paper_box(problem: fuzzywing.Problem) -> dict[str, tuple[float, float]]:
    """The paper's optimum intervals of the design variables (``[paper.optimum]``) [SI].

    For Example 1 the midpoint of this box is "the paper's optimum": T = 1.5560 ft and
    C = 18.73195 ft (docs/example1.md prints C rounded, 18.7320 ft; the numbers of its table are
    those of the exact midpoint: omega_2 is 79.530 rad/s there and 79.529 at 18.7320 ft).
    """
    out = {}
    for name in problem.design.names:
        lo, hi = sorted(problem.paper.optimum[name])
        unit = problem.paper.units[name]
        out[name] = (_si(f"{lo!r} {unit}"), _si(f"{hi!r} {unit}"))
    return out


def _midpoint(box: Mapping[str, tuple[float, float]]) -> dict[str, float]:
    return {k: 0.5 * (lo + hi) for k, (lo, hi) in box.items()}


#: Table 4's optimum design, the midpoints of its intervals to four decimals, as docs/example2.md
#: states them (the exact midpoints of x1 and x5 are 0.21015 and 0.24135 in; the table's steady
#: stress, 48,581 psi, is that of the four-decimal design: 48,578 at the exact midpoints).
EXAMPLE2_PAPER_OPTIMUM = {"x1": "0.2102 in", "x2": "0.1006 in", "x3": "0.0902 in",
                          "x4": "0.0677 in", "x5": "0.2414 in", "x6": "0.2537 in**2"}


def _x(problem: fuzzywing.Problem, design: Mapping[str, str]) -> dict[str, float]:
    """A design of quantity strings as the mapping of SI values that analyze takes."""
    unknown = set(design) - set(problem.design.names)
    if unknown:
        raise KeyError(f"not design variables of {problem.name}: {sorted(unknown)}")
    return {k: _si(v) for k, v in design.items()}


# == docs/example1.md ===========================================================================

#: The rows of "Readings of Table 1": key, options, and the option cells as printed.
_READINGS: tuple[tuple[str, dict[str, Any], tuple[str, str, str]], ...] = (
    ("slug_n3", {"additional_masses": "slug", "load_factor_includes_1g": True,
                 "trim_inertia_relief": False},
     ('**`"slug"`**', "**true** (n = 3)", "**false**")),
    ("slug_n3_relief", {"additional_masses": "slug", "load_factor_includes_1g": True,
                        "trim_inertia_relief": True}, ('`"slug"`', "true", "true")),
    ("slug_n2", {"additional_masses": "slug", "load_factor_includes_1g": False,
                 "trim_inertia_relief": False}, ('`"slug"`', "false (n = 2)", "false")),
    ("weight_n3", {"additional_masses": "weight", "load_factor_includes_1g": True,
                   "trim_inertia_relief": False}, ('`"weight"`', "true", "false")),
    ("weight_n2", {"additional_masses": "weight", "load_factor_includes_1g": False,
                   "trim_inertia_relief": False}, ('`"weight"`', "false", "false")),
)


def _render_example1_readings(v: Mapping[str, Value]) -> str:
    rows = []
    for key, _, cells in _READINGS:
        default = key == "slug_n3"
        rows.append([*cells, _bold(_fixed(v[f"{key}.root_aoa"], 5), default),
                     _bold(_fixed(v[f"{key}.tip_deflection"], 3), default),
                     _bold(_e6(v[f"{key}.stress_steady"]), default)])
    rows.append(["Table 2", "", "", "0.03891-0.0392", "0.6579-0.6772", "2.9377e6-2.9596e6"])
    return _table(["`additional_masses`", "`load_factor_includes_1g`", "`trim_inertia_relief`",
                   "`alpha_0` [rad]", "tip deflection [ft]", "`sigma_s` [lb/ft^2]"], rows)


@_group("example1_readings", "docs/example1.md", "Readings of Table 1 (trim options)",
        _render_example1_readings)
def example1_readings() -> Values:
    """Trim of the initial design under each reading of Table 1 (rad, ft, lbf/ft^2)."""
    # feeds docs/example1.md, "Readings of Table 1": the option table at the initial design
    p = _problem("example1")
    out: Values = {}
    for key, options, _ in _READINGS:
        r = fuzzywing.analyze(p, options=options, analyses=("trim",))
        for name in ("root_aoa", "tip_deflection", "stress_steady"):
            out[f"{key}.{name}"] = _paper(r, name)
    return out


#: Table 2's intervals for the percentages of "Our values beside Table 2" (initial design).
_TABLE2_INITIAL = {"omega_1": (29.9205, 29.9307), "omega_2": (82.0919, 82.1309),
                   "root_aoa": (0.03891, 0.0392), "stress_steady": (2.9377e6, 2.9596e6)}
#: Labels of the coalescing mode pairs (0-based mode indices) that the beam's tables name.
_BEAM_MODE_PAIRS = {(0, 1): "bending 1 + torsion 1"}


def _beam_pair(v: Mapping[str, Value], prefix: str) -> str:
    pair = (int(v[f"{prefix}.flutter_mode_a"]), int(v[f"{prefix}.flutter_mode_b"]))
    return _BEAM_MODE_PAIRS.get(pair, f"modes {pair[0] + 1} + {pair[1] + 1}")


def _render_example1_designs(v: Mapping[str, Value]) -> str:
    cols = [f"{s}.{d}" for d in ("initial", "optimum") for s in ("cavity", "thin_wall")]

    def cells(q: str, fmt: Callable[[Value], str], pct: tuple[str, ...] = ()) -> list[str]:
        out = []
        for c in cols:
            text = fmt(v[f"{c}.{q}"])
            if c in pct:
                text += f" ({_percent(v[f'{c}.{q}'], *_TABLE2_INITIAL[q])})"
            out.append(text)
        return out

    both = ("cavity.initial", "thin_wall.initial")
    f3 = lambda x: _fixed(x, 3)  # noqa: E731
    rows = [
        ("`omega_1` [rad/s]", "29.9205-29.9307", "29.1901-29.9984", cells("omega_1", f3, both)),
        ("`omega_2` [rad/s]", "82.0919-82.1309", "83.7824-85.4739", cells("omega_2", f3, both)),
        ("tip deflection [ft]", "0.6579-0.6772", "0.6631-0.7002", cells("tip_deflection", f3)),
        ("`alpha_0` [rad]", "0.03891-0.0392", "0.03747-0.0421",
         cells("root_aoa", lambda x: _fixed(x, 5), ("cavity.initial",))),
        ("`sigma_s` [lb/ft^2]", "2.9377e6-2.9596e6", "2.9647e7-3.1329e7 (read e6)",
         cells("stress_steady", _e6, both)),
        ("flutter Mach `M_F` (`flutter_damping` 0.025)", "(not printed)", "9.5326-9.6284",
         cells("flutter_mach", f3)),
        ("flutter frequency [rad/s]", "", "", cells("flutter_frequency", lambda x: _fixed(x, 2))),
        ("`M_F` undamped (`flutter_damping` 0)", "", "", cells("flutter_mach_undamped", f3)),
    ]
    first = _beam_pair(v, cols[0])
    pairs = [first] + ["same" if _beam_pair(v, c) == first else _beam_pair(v, c)
                       for c in cols[1:]]
    body = [[label, p_init, *ours[:2], p_opt, *ours[2:]] for label, p_init, p_opt, ours in rows]
    body.append(["coalescing modes", "", *pairs[:2], "", *pairs[2:]])
    return _table(["quantity", "Table 2 initial", "ours, cavity", "ours, thin wall",
                   "Table 2 optimum", "ours, cavity", "ours, thin wall"], body)


@_group("example1_designs", "docs/example1.md",
        "Our values beside Table 2 (initial design and the paper's optimum, both sections)",
        _render_example1_designs)
def example1_designs() -> Values:
    """Responses at the initial design and at Table 2's optimum, cavity and thin-wall sections.

    Frequencies in rad/s, tip deflection in ft, root angle of attack in rad, steady stress in
    lbf/ft^2; flutter Mach numbers with the default modal damping and undamped; 0-based indices
    of the coalescing modes.
    """
    # feeds docs/example1.md, "Our values beside Table 2"
    p = _problem("example1")
    designs = {"initial": None, "optimum": _midpoint(_paper_box(p))}
    out: Values = {}
    for section in ("cavity", "thin_wall"):
        for dname, x in designs.items():
            key = f"{section}.{dname}"
            r = fuzzywing.analyze(p, x=x, options={"section_model": section}, analyses=_STATIC)
            r0 = fuzzywing.analyze(p, x=x, options={"section_model": section,
                                                     "flutter_damping": 0},
                                   analyses=("flutter",))
            out[f"{key}.omega_1"] = _paper(r, "frequencies", 0)
            out[f"{key}.omega_2"] = _paper(r, "frequencies", 1)
            for name in ("tip_deflection", "root_aoa", "stress_steady", "flutter_mach",
                         "flutter_frequency"):
                out[f"{key}.{name}"] = _paper(r, name)
            out[f"{key}.flutter_mach_undamped"] = _paper(r0, "flutter_mach")
            modes = r["flutter_modes"][0]
            out[f"{key}.flutter_mode_a"] = int(modes[0])
            out[f"{key}.flutter_mode_b"] = int(modes[1])
    return out


#: Points per side of the grid over Table 2's optimum box ("hull over the optimum's box").
_HULL_POINTS = 5
#: The damping readings of the flutter Mach number table: key, flutter_damping, printed cells.
_DAMPING_READINGS = (("undamped", 0.0, ("undamped flutter", "0")),
                     ("modal", 0.025, ("`lambda_j` as the modal damping ratio of every mode",
                                       "0.025")))


def _render_example1_damping(v: Mapping[str, Value]) -> str:
    rows = []
    for key, _, cells in _DAMPING_READINGS:
        rows.append([*cells, _fixed(v[f"{key}.initial"], 3), _fixed(v[f"{key}.optimum"], 3),
                     f"[{_fixed(v[f'{key}.hull.lo'], 3)}, {_fixed(v[f'{key}.hull.hi'], 3)}]",
                     "[9.5326, 9.6284]"])
    return _table(["reading", "`flutter_damping`", "initial design",
                   "paper's optimum (midpoint)", "hull over the optimum's box", "paper"], rows)


@_group("example1_damping", "docs/example1.md",
        "Flutter Mach number under the two readings of the damping (why they differ)",
        _render_example1_damping)
def example1_damping() -> Values:
    """Flutter Mach number undamped and with ``lambda_j`` as modal damping (dimensionless).

    At the initial design, at Table 2's optimum midpoint, and the lowest and highest over a
    5 x 5 grid of Table 2's optimum box.
    """
    # feeds docs/example1.md, "Why they differ", flutter bullet: the table of the two readings
    p = _problem("example1")
    paper_box = _paper_box(p)
    t, c = np.meshgrid(np.linspace(*paper_box["T"], _HULL_POINTS),
                       np.linspace(*paper_box["C"], _HULL_POINTS), indexing="ij")
    box = {"T": t.ravel(), "C": c.ravel()}
    out: Values = {}
    for key, zeta, _ in _DAMPING_READINGS:
        opts = {"flutter_damping": zeta}
        for dname, x in (("initial", None), ("optimum", _midpoint(paper_box))):
            r = fuzzywing.analyze(p, x=x, options=opts, analyses=("flutter",))
            out[f"{key}.{dname}"] = _paper(r, "flutter_mach")
        mach = fuzzywing.analyze(p, x=box, options=opts, analyses=("flutter",))["flutter_mach"]
        out[f"{key}.hull.lo"] = float(np.min(mach))
        out[f"{key}.hull.hi"] = float(np.max(mach))
    return out


_CONV_ELEMENTS = (5, 10, 20, 40, 80)
_CONV_MODES = (2, 4, 6, 8, 10)


def _render_example1_convergence(v: Mapping[str, Value]) -> str:
    rows = []
    for ne in _CONV_ELEMENTS:
        default = ne == 20
        label = "**20** (default)" if default else str(ne)
        rows.append([label, *(_bold(_fixed(v[f"elements_{ne}.modes_{nm}"], 5),
                                    default and nm == 4) for nm in _CONV_MODES)])
    return _table(["beam elements \\ modes", *map(str, _CONV_MODES)], rows)


@_group("example1_convergence", "docs/example1.md",
        "Flutter convergence (beam elements x modes, undamped)", _render_example1_convergence)
def example1_convergence() -> Values:
    """Undamped flutter Mach number at the initial design by beam elements and modes kept."""
    # feeds docs/example1.md, "Flutter convergence": the elements x modes table
    p = _problem("example1")
    out: Values = {}
    for ne in _CONV_ELEMENTS:
        for nm in _CONV_MODES:
            r = fuzzywing.analyze(p, options={"beam_elements": ne, "flutter_modes": nm,
                                              "flutter_damping": 0}, analyses=("flutter",))
            out[f"elements_{ne}.modes_{nm}"] = _paper(r, "flutter_mach")
    return out


# == docs/example2.md ===========================================================================

#: Rows of the calibration table: key, depth ratio, fuel option, printed cells, bold.
_CALIBRATION = (("depth_0.03.volume", "0.03", "volume", ("0.03", "by box volume"), False),
                ("depth_0.03.area", "0.03", "area", ("0.03", "per planform area"), False),
                ("depth_0.0268.area", "0.0268", "area",
                 ("**0.0268**", "**per planform area**"), True))


def _render_example2_calibration(v: Mapping[str, Value]) -> str:
    rows = []
    for key, _, _, cells, bold in _CALIBRATION:
        w1, w2 = v[f"{key}.omega_1"], v[f"{key}.omega_2"]
        rows.append([*cells, _bold(_fixed(w1, 2), bold), _bold(_fixed(w2, 2), bold),
                     _fixed(w2 / w1, 2)])
    rows.append(["Table 4", "", "7.4455-7.4696", "22.3271-22.3514", "3.0"])
    return _table(["depth ratio", "fuel", "omega_1", "omega_2", "omega_2/omega_1"], rows)


@_group("example2_calibration", "docs/example2.md",
        "The calibrated dimension: what led there (depth ratio x fuel distribution)",
        _render_example2_calibration)
def example2_calibration() -> Values:
    """First two natural frequencies [rad/s] at Table 4's initial design by depth and fuel."""
    # feeds docs/example2.md, "The calibrated dimension": the depth ratio / fuel table
    p = _problem("example2")
    out: Values = {}
    for key, depth, fuel, _, _ in _CALIBRATION:
        r = fuzzywing.analyze(p, params={"geometry.depth_ratio": float(depth)},
                              options={"fuel_distribution": fuel}, analyses=("modal",))
        out[f"{key}.omega_1"] = _paper(r, "frequencies", 0)
        out[f"{key}.omega_2"] = _paper(r, "frequencies", 1)
    return out


_MESH_LEVELS = (0, 1, 2)


def _render_example2_mesh(v: Mapping[str, Value]) -> str:
    rows = []
    for level in _MESH_LEVELS:
        k = f"level_{level}"
        omegas = ", ".join(_sig(v[f"{k}.omega_{i}"], 5) for i in range(1, 5))
        rows.append(["**0 (default)**" if level == 0 else str(level),
                     f"{int(v[f'{k}.dofs']):,}", omegas,
                     f"{_fixed(v[f'{k}.flutter_mach'], 4)}; "
                     f"{_fixed(v[f'{k}.flutter_mach_undamped'], 4)}",
                     _fixed(v[f"{k}.tip_deflection"], 2), _fixed(v[f"{k}.root_aoa"], 4),
                     _thousands(v[f"{k}.stress_steady"])])
    return _table(["level", "DOFs", "omega_1..4 [rad/s]", "M_F (damped 0.025; undamped)",
                   "tip [in]", "alpha_0 [deg]", "sigma_s [psi]"], rows)


@_group("example2_mesh", "docs/example2.md",
        "Mesh convergence of Example 2 (Table 4's initial design)", _render_example2_mesh,
        slow=True)
def example2_mesh() -> Values:
    """Model size and responses at Table 4's initial design on mesh levels 0, 1, 2.

    Free DOFs (count), the first four frequencies [rad/s], the flutter Mach number damped and
    undamped, tip deflection [in], root angle of attack [deg], steady stress [psi]. Level 2
    (14,400 DOFs) takes seconds: the group is slow.
    """
    # feeds docs/example2.md, "Mesh convergence of Example 2 (Table 4's initial design)"
    p = _problem("example2")
    out: Values = {}
    for level in _MESH_LEVELS:
        k = f"level_{level}"
        opts = {"refinement": level}
        model = analysis_context(p, options=opts).model
        r = fuzzywing.analyze(p, options=opts, analyses=_STATIC)
        r0 = fuzzywing.analyze(p, options={**opts, "flutter_damping": 0}, analyses=("flutter",))
        omega = np.asarray(from_si(model.modes(4).omega[0], r.display_units["frequencies"]))
        out[f"{k}.dofs"] = int(model.n_dof)
        for i in range(4):
            out[f"{k}.omega_{i + 1}"] = float(omega[i])
        out[f"{k}.flutter_mach"] = _paper(r, "flutter_mach")
        out[f"{k}.flutter_mach_undamped"] = _paper(r0, "flutter_mach")
        for name in ("tip_deflection", "root_aoa", "stress_steady"):
            out[f"{k}.{name}"] = _paper(r, name)
    return out


#: The fixed "reason" cells of the initial-design table of Example 2, by row.
_EXAMPLE2_REASONS = {
    "omega_1": "one calibrated depth for two frequencies (above)",
    "omega_2": "same",
    "tip": "within 0.6 % of the interval, with no calibration to it",
    "aoa": "see below",
    "steady": "the root-corner singularity (above); 34,900 is the 95th percentile",
    "landing": "shared landing analysis, rigid body + first bending mode; not converged in the "
               "modes (the gear load is concentrated at one point of the FE wing: 2.0e4 psi "
               "with 6 modes); docs/loads.md",
    "gust": "shared gust analysis; a 5 ft/s gust is a 0.075 g increment here, about 760 psi by "
            "the 1 g stress (1.01e4 psi), while the paper's value is about 1.8 g; no reading of "
            "the gust data explains it (docs/loads.md)",
    "taxi": "shared taxiing analysis; the runway (a 1 in, 20 ft bump) and the taxi speed are "
            "not in the paper, and passing the bump slowly barely excites the wing; the paper's "
            "value is of the order of the 1 g ground stress (1.03e4 psi here; docs/loads.md)",
}


def _render_example2_initial(v: Mapping[str, Value]) -> str:
    why = _EXAMPLE2_REASONS
    flutter = (f"{_fixed(v['flutter_mach'], 3)} with the default modal damping 0.025 "
               f"(modes {int(v['flutter_mode_a']) + 1} and {int(v['flutter_mode_b']) + 1} "
               f"coalesce at {_fixed(v['flutter_frequency'], 1)} rad/s); "
               f"{_fixed(v['flutter_mach_undamped'], 3)} undamped "
               f"({_fixed(v['flutter_frequency_undamped'], 1)} rad/s)")
    rows = [
        ["omega_1 [rad/s]", "[7.4455, 7.4696]", _fixed(v["omega_1"], 3), why["omega_1"]],
        ["omega_2 [rad/s]", "[22.3271, 22.3514] *", _fixed(v["omega_2"], 3), why["omega_2"]],
        ["tip deflection [in]", "[63.7075, 64.2415]", _fixed(v["tip_deflection"], 2),
         why["tip"]],
        ["root angle of attack [deg]", "[9.3046, 9.3108]", _fixed(v["root_aoa"], 3), why["aoa"]],
        ["steady stress [psi]", "[2.7089e4, 2.7634e4]", _thousands(v["stress_steady"]),
         why["steady"]],
        ["landing stress [psi]", "[5.1485e4, 5.2134e4]", _thousands(v["stress_landing"]),
         why["landing"]],
        ["gust stress [psi]", "[1.8352e4, 1.9123e4]", _thousands(v["stress_gust"]), why["gust"]],
        ["taxiing stress [psi]", "[2.8109e4, 2.8465e4]", _thousands(v["stress_taxi"]),
         why["taxi"]],
        ["flutter Mach number", "not printed at the initial design (optimum [6.2390, 7.0566])",
         flutter, "see below"],
    ]
    return _table(["response", "paper (Table 4)", "ours", "reason for the difference"], rows)


@_group("example2_initial", "docs/example2.md",
        "Table 4's initial design: our values beside the paper's", _render_example2_initial)
def example2_initial() -> Values:
    """Responses at Table 4's initial design (rad/s, in, deg, psi; flutter damped, undamped)."""
    # feeds docs/example2.md, "Table 4's initial design: our values beside the paper's"
    p = _problem("example2")
    r = fuzzywing.analyze(p)
    r0 = fuzzywing.analyze(p, options={"flutter_damping": 0}, analyses=("flutter",))
    out: Values = {"omega_1": _paper(r, "frequencies", 0), "omega_2": _paper(r, "frequencies", 1)}
    for name in ("tip_deflection", "root_aoa", "stress_steady", "stress_landing", "stress_gust",
                 "stress_taxi", "flutter_mach", "flutter_frequency"):
        out[name] = _paper(r, name)
    modes = r["flutter_modes"][0]
    out["flutter_mode_a"] = int(modes[0])
    out["flutter_mode_b"] = int(modes[1])
    out["flutter_mach_undamped"] = _paper(r0, "flutter_mach")
    out["flutter_frequency_undamped"] = _paper(r0, "flutter_frequency")
    return out


def _render_example2_optimum(v: Mapping[str, Value]) -> str:
    rows = [
        ["omega_1, omega_2 [rad/s]", "[4.2038, 4.9123], [16.9910, 17.3398]",
         f"{_fixed(v['omega_1'], 3)}, {_fixed(v['omega_2'], 3)}"],
        ["tip deflection [in]", "[54.6260, 68.2301]", _fixed(v["tip_deflection"], 2)],
        ["root angle of attack [deg]", "[8.5286, 8.5485]", _fixed(v["root_aoa"], 2)],
        ["steady stress [psi]", "[4.9511e4, 5.0009e4]",
         f"{_thousands(v['stress_steady'])} (root corner)"],
        ["flutter Mach number", "[6.2390, 7.0566] (printed [7.0566 6.2390])",
         f"{_fixed(v['flutter_mach'], 3)} (undamped {_fixed(v['flutter_mach_undamped'], 3)})"],
    ]
    return _table(["response", "paper (optimum)", "ours"], rows)


@_group("example2_optimum", "docs/example2.md", "Table 4's optimum design in our model",
        _render_example2_optimum)
def example2_optimum() -> Values:
    """Responses at Table 4's optimum midpoints (rad/s, in, deg, psi; flutter both readings)."""
    # feeds docs/example2.md, "Table 4's optimum design in our model"
    p = _problem("example2")
    x = _x(p, EXAMPLE2_PAPER_OPTIMUM)
    r = fuzzywing.analyze(p, x=x, analyses=_STATIC)
    r0 = fuzzywing.analyze(p, x=x, options={"flutter_damping": 0}, analyses=("flutter",))
    out: Values = {"omega_1": _paper(r, "frequencies", 0), "omega_2": _paper(r, "frequencies", 1)}
    for name in ("tip_deflection", "root_aoa", "stress_steady", "flutter_mach"):
        out[name] = _paper(r, name)
    out["flutter_mach_undamped"] = _paper(r0, "flutter_mach")
    return out


# -- docs/example2.md, "Which mode is the torsion mode; Concorde's proportions" ------------------

#: The line of example2.toml that gives the wing Concorde's proportions, commented out there.
_SPAN_SCALE_LINE = '# span_scale = "0.781"'
#: Concorde's aspect ratio at Table 3's area: span_scale = sqrt(1.823 / 2.991), as printed.
_CONCORDE = "0.781"
#: The half wing outboard of Concorde's fuselage side: span_scale 0.797, as printed.
_FUSELAGE_SIDE = "0.797"
#: Both identification rules: omega_1 the lowest bending-like mode, omega_2 the lowest
#: torsion-like one (heave or twist share at least ``SHARE_THRESHOLD``).
_BOTH_RULES = {"frequency_1_mode": "bending", "frequency_2_mode": "torsion"}


@cache
def _example2_scaled(span_scale: str | None) -> fuzzywing.Problem:
    """Example 2 (None), or the text of ``example2.toml`` with its ``span_scale`` line set.

    The problem is built from the text (:func:`fuzzywing.problem.problem_from_text`): the
    commented line ``# span_scale = "0.781"`` of ``[geometry]`` replaced by
    ``span_scale = "<span_scale>"``; no file is written.
    """
    p = _problem("example2")
    if span_scale is None:
        return p
    if p.text.count(_SPAN_SCALE_LINE) != 1:
        raise ValueError(f"example2.toml does not hold the line {_SPAN_SCALE_LINE!r} once")
    return problem_from_text(p.text.replace(_SPAN_SCALE_LINE, f'span_scale = "{span_scale}"'),
                             source=f"example2.toml with span_scale = {span_scale}")


def _torsion_selection(problem: fuzzywing.Problem, params: Mapping[str, float] | None = None,
                       ) -> tuple[fuzzywing.Response, Any]:
    """The modal analysis under both rules and its mode selection (``ModeSelection``).

    The tables state that the bending rule picks mode 1 in every case; a case where it does
    not is an error here, not a silently different column.
    """
    r = fuzzywing.analyze(problem, params=params, options=_BOTH_RULES, analyses=("modal",),
                          keep=("modal",))
    selection = r.objects["modal"]
    if int(selection.index[0, 0]) != 0:
        raise ValueError(f"the bending rule picks mode {int(selection.index[0, 0]) + 1}, not "
                         f"mode 1, on {problem.source}")
    return r, selection


#: The planforms of the mode-share table: key, span_scale (None: the file's planform).
_SHARE_PLANFORMS = (("todays", None), ("concorde", _CONCORDE))
#: The modes of the mode-share table (``frequency_mode_search``, the modes the rules search).
_SHARE_MODES = 4


def _render_example2_mode_shares(v: Mapping[str, Value]) -> str:
    rows = []
    for i in range(1, _SHARE_MODES + 1):
        omegas = " / ".join(_fixed(v[f"{k}.mode_{i}.omega"], 3) for k, _ in _SHARE_PLANFORMS)
        shares = []
        for k, _ in _SHARE_PLANFORMS:
            twist = _fixed(v[f"{k}.mode_{i}.twist"], 3)
            torsion = int(v[f"{k}.torsion_mode"]) == i - 1
            shares.append(f"{_fixed(v[f'{k}.mode_{i}.heave'], 3)} / {_bold(twist, torsion)}")
        rows.append([str(i), omegas, *shares])
    return _table(["mode", "omega [rad/s], today's / Concorde's", "today's planform",
                   f"Concorde's proportions (`span_scale = {_CONCORDE}`)"], rows)


@_group("example2_mode_shares", "docs/example2.md",
        "Shares at Table 4's initial design (heave / twist; today's and Concorde's planform)",
        _render_example2_mode_shares)
def example2_mode_shares() -> Values:
    """Frequencies [rad/s] and heave and twist shares of the four lowest modes.

    At Table 4's initial design, level 0, the file's depth ratio, on today's planform and with
    Concorde's proportions; ``*.torsion_mode`` the 0-based mode that the torsion rule picks
    (bold in the table).
    """
    # feeds docs/example2.md, "Which mode is the torsion mode; Concorde's proportions": the
    # table "Shares at Table 4's initial design"
    out: Values = {}
    for key, span_scale in _SHARE_PLANFORMS:
        p = _example2_scaled(span_scale)
        search = int(p.options["frequency_mode_search"])
        if search != _SHARE_MODES:
            raise ValueError(f"frequency_mode_search is {search}, the table has {_SHARE_MODES} "
                             f"modes")
        _, selection = _torsion_selection(p)
        omega = analysis_context(p).model.modes(_SHARE_MODES).omega[0]  # rad/s, SI and paper's
        for i in range(_SHARE_MODES):
            out[f"{key}.mode_{i + 1}.omega"] = float(omega[i])
            out[f"{key}.mode_{i + 1}.heave"] = float(selection.shares.heave[0, i])
            out[f"{key}.mode_{i + 1}.twist"] = float(selection.shares.twist[0, i])
        out[f"{key}.torsion_mode"] = int(selection.index[0, 1])
    return out


#: The rows of the span-scale table: key, span_scale, the printed label.
_SPAN_SCALES = (("concorde", _CONCORDE, f"{_CONCORDE} (Concorde's aspect ratio)"),
                ("fuselage_side", _FUSELAGE_SIDE,
                 f"{_FUSELAGE_SIDE} (outboard of the fuselage side)"))


def _render_example2_span_scales(v: Mapping[str, Value]) -> str:
    rows = [[label, _fixed(v[f"{k}.omega_1"], 2),
             f"{_fixed(v[f'{k}.omega_torsion'], 2)} ({int(v[f'{k}.torsion_mode']) + 1})",
             _fixed(v[f"{k}.tip_deflection"], 2), _fixed(v[f"{k}.root_aoa"], 3)]
            for k, _, label in _SPAN_SCALES]
    return _table(["`span_scale`", "omega_1 [rad/s]", "torsion mode [rad/s] (mode)", "tip [in]",
                   "alpha_0 [deg]"], rows)


@_group("example2_span_scales", "docs/example2.md",
        "Concorde's proportions: span_scale 0.781 beside 0.797 (the fuselage side)",
        _render_example2_span_scales)
def example2_span_scales() -> Values:
    """omega_1 and the torsion mode [rad/s], tip [in], alpha_0 [deg] at two span scales.

    Table 4's initial design, level 0, the file's depth ratio; ``*.torsion_mode`` the 0-based
    mode that the torsion rule picks.
    """
    # feeds docs/example2.md, "Concorde's proportions": the table of the two span scales
    out: Values = {}
    for key, span_scale, _ in _SPAN_SCALES:
        p = _example2_scaled(span_scale)
        r, selection = _torsion_selection(p)
        trim = fuzzywing.analyze(p, analyses=("trim",))
        out[f"{key}.omega_1"] = _paper(r, "frequencies", 0)
        out[f"{key}.omega_torsion"] = _paper(r, "frequencies", 1)
        out[f"{key}.torsion_mode"] = int(selection.index[0, 1])
        out[f"{key}.tip_deflection"] = _paper(trim, "tip_deflection")
        out[f"{key}.root_aoa"] = _paper(trim, "root_aoa")
    return out


#: The rows of the planform table: key, span_scale (None: the file's), the rule whose omega_2
#: the depth ratio is recalibrated for (None: the file's depth ratio), the printed planform.
_PLANFORM_ROWS: tuple[tuple[str, str | None, str | None, str], ...] = (
    ("todays.file", None, None, "today's (AR 2.99)"),
    ("todays.torsion", None, "torsion", "today's"),
    ("concorde.file", _CONCORDE, None, "Concorde's (AR 1.82)"),
    ("concorde.second", _CONCORDE, "second", "Concorde's"),
    ("concorde.torsion", _CONCORDE, "torsion", "Concorde's"),
)
#: The bracket of the recalibrated depth ratios (the frequencies grow with the depth).
_DEPTH_BRACKET = (0.005, 0.05)


def _calibration_target(problem: fuzzywing.Problem) -> float:
    """The geometric mean [rad/s] of Table 4's midpoints of omega_1 and omega_2 (12.907)."""
    mids = [0.5 * sum(problem.paper.initial[f"frequency_{i}"]) for i in (1, 2)]
    return math.sqrt(mids[0] * mids[1])


def _recalibrated_depth(problem: fuzzywing.Problem, rule: str) -> float:
    """The depth ratio at which the geometric mean of omega_1 and omega_2 under ``rule`` (and
    the bending rule for omega_1) is Table 4's, :func:`_calibration_target` (Brent's method)."""
    target = _calibration_target(problem)
    options = {"frequency_1_mode": "bending", "frequency_2_mode": rule}

    def excess(depth: float) -> float:
        r = fuzzywing.analyze(problem, params={"geometry.depth_ratio": depth}, options=options,
                              analyses=("modal",))
        omega = r.in_paper_units("frequencies")[0]
        return math.sqrt(float(omega[0]) * float(omega[1])) - target

    return float(brentq(excess, *_DEPTH_BRACKET, xtol=1e-12))


def _render_example2_planform(v: Mapping[str, Value]) -> str:
    rows = []
    for key, _, rule, label in _PLANFORM_ROWS:
        w1, w2, wt = (v[f"{key}.{n}"] for n in ("omega_1", "omega_2_second", "omega_2_torsion"))
        source = "file" if rule is None else f'for `"{rule}"`'
        rows.append([label, f"{_fixed(v[f'{key}.depth_ratio'], 4)} ({source})",
                     _fixed(w1, 3), _fixed(w2, 3),
                     f"{_fixed(wt, 3)} ({int(v[f'{key}.torsion_mode']) + 1}, "
                     f"{_fixed(v[f'{key}.torsion_twist'], 2)})",
                     f"{_fixed(w2 / w1, 2)} / {_fixed(wt / w1, 2)}",
                     _fixed(v[f"{key}.tip_deflection"], 2), _fixed(v[f"{key}.root_aoa"], 3),
                     _thousands(v[f"{key}.stress_steady"]), _fixed(v[f"{key}.flutter_mach"], 3)])
    rows.append(["Table 4", "", "7.4455-7.4696", "22.3271-22.3514 (torsional)", "", "3.0",
                 "63.7075-64.2415", "9.3046-9.3108", "27,089-27,634", "not printed (bound 1.89)"])
    return _table(["planform", "depth ratio", "omega_1", 'omega_2, `"second"`',
                   'omega_2, `"torsion"` (mode, twist share)',
                   "omega_2/omega_1 (second / torsion)", "tip [in]", "alpha_0 [deg]",
                   "sigma_s [psi]", "M_F"], rows)


@_group("example2_planform", "docs/example2.md",
        "Both rules on both planforms, at the file's and at recalibrated depth ratios",
        _render_example2_planform, slow=True)
def example2_planform() -> Values:
    """Frequencies [rad/s] under both rules, tip [in], alpha_0 [deg], sigma_s [psi], M_F.

    At Table 4's initial design, level 0, on today's planform and with Concorde's proportions,
    at the file's depth ratio or at one recalibrated (Brent's method) so that the geometric
    mean of omega_1 and the rule's omega_2 is Table 4's; ``*.depth_ratio`` the depth used,
    ``*.torsion_mode`` (0-based) and ``*.torsion_twist`` the mode that the torsion rule picks
    and its twist share. The root-finds take seconds: the group is slow.
    """
    # feeds docs/example2.md, "Which mode is the torsion mode; Concorde's proportions": the
    # planform table (both rules, the file's and the recalibrated depth ratios)
    out: Values = {}
    for key, span_scale, rule, _ in _PLANFORM_ROWS:
        p = _example2_scaled(span_scale)
        depth = p.value("geometry.depth_ratio") if rule is None else \
            _recalibrated_depth(p, rule)
        params = {"geometry.depth_ratio": depth}
        r = fuzzywing.analyze(p, params=params, analyses=_STATIC)
        rt, selection = _torsion_selection(p, params)
        torsion = int(selection.index[0, 1])
        out[f"{key}.depth_ratio"] = float(depth)
        out[f"{key}.omega_1"] = _paper(r, "frequencies", 0)
        out[f"{key}.omega_2_second"] = _paper(r, "frequencies", 1)
        out[f"{key}.omega_2_torsion"] = _paper(rt, "frequencies", 1)
        out[f"{key}.torsion_mode"] = torsion
        out[f"{key}.torsion_twist"] = float(selection.shares.twist[0, torsion])
        for name in ("tip_deflection", "root_aoa", "stress_steady", "flutter_mach"):
            out[f"{key}.{name}"] = _paper(r, name)
    return out


# == docs/loads.md ==============================================================================

#: The load cases of the mode-convergence table: label, mode option, response, counts computed.
_MODE_CASES = (("landing", "landing_modes", "stress_landing", (1, 2, 4, 6, 8, 12, 20)),
               ("gust", "gust_modes", "stress_gust", (1, 2, 4, 6, 8, 12, 20)),
               ("taxiing", "taxi_modes", "stress_taxi", (1, 2, 4, 5, 6, 8, 12, 20)))
#: The columns of the table (a count a case does not compute is a blank cell).
_MODE_COLUMNS = (1, 2, 4, 5, 6, 8, 12, 20)
#: The examples of the table, with the unit of their stresses as printed.
_MODE_EXAMPLES = (("example1", "Example 1", "lbf/ft²"), ("example2", "Example 2", "psi"))


def _mode_stress(x: Value) -> str:
    """Four significant digits: ``4.594e6`` from 1e4 up, ``618.7`` below."""
    return _sci(x, 3) if abs(x) >= 1e4 else _sig(x, 4)


def _render_mode_convergence(v: Mapping[str, Value]) -> str:
    rows = []
    for ex, label, unit in _MODE_EXAMPLES:
        for case, _, _, _ in _MODE_CASES:
            k = f"{ex}.{case}"
            default = int(v[f"{k}.default"])
            cells = [_bold(_mode_stress(v[f"{k}.modes_{n}"]), n == default)
                     if f"{k}.modes_{n}" in v else "" for n in _MODE_COLUMNS]
            ratio = v[f"{k}.modes_{default}"] / v[f"{k}.modes_20"]
            rows.append([label, case, unit, *cells, _fixed(ratio, 3)])
    return _table(["example", "load case", "unit", *map(str, _MODE_COLUMNS),
                   "default / 20 modes"], rows)


@_group("mode_convergence", "docs/loads.md", "Convergence in the mode count (load cases)",
        _render_mode_convergence, slow=True)
def mode_convergence() -> Values:
    """Peak root stress at the initial designs by the mode count of each load case.

    Example 1 in lbf/ft^2, Example 2 in psi; one case's mode option set, the others at their
    defaults; ``*.default`` the problem's own count (bold in the table; the ratio's numerator).
    Example 2 with 20 modes in each case takes seconds: the group is slow.
    """
    # feeds docs/loads.md, "What is common to the three", "Convergence in the mode count"
    out: Values = {}
    for ex, _, _ in _MODE_EXAMPLES:
        p = _problem(ex)
        for case, option, response, counts in _MODE_CASES:
            default = int(p.options[option])
            if default not in counts:
                raise ValueError(f"the default {option} = {default} of {ex} is not a column")
            out[f"{ex}.{case}.default"] = default
            for n in counts:
                r = fuzzywing.analyze(p, options={option: n}, analyses=(case,))
                out[f"{ex}.{case}.modes_{n}"] = _paper(r, response)
    return out


def _ratio(v: Value) -> str:
    """A ratio with two significant digits and at least two decimals (``0.0020``, ``1.07``)."""
    text = _sig(v, 2)
    return text if len(text.partition(".")[2]) >= 2 else _fixed(v, 2)


def _interval(text: str) -> tuple[float, float]:
    """The bounds of an interval printed as ``[7.3200e4, 7.4123e4]``."""
    lo, hi = text.strip("[]").split(", ")
    return float(lo), float(hi)


def _mid(text: str) -> float:
    lo, hi = _interval(text)
    return 0.5 * (lo + hi)


#: The designs of the readings tables: key, the table's column or row label.
_READING_DESIGNS = (("initial", "initial"), ("optimum", "paper's optimum"))


def _reading_design(problem: fuzzywing.Problem, design: str) -> dict[str, float] | None:
    """The initial design (None) or the paper's optimum as docs/loads.md states it [SI].

    Example 1: the midpoints of Table 2's optimum intervals; Example 2: Table 4's midpoints to
    four decimals (:data:`EXAMPLE2_PAPER_OPTIMUM`), as docs/example2.md states them.
    """
    if design == "initial":
        return None
    if problem.name == "example2":
        return _x(problem, EXAMPLE2_PAPER_OPTIMUM)
    return _midpoint(_paper_box(problem))


#: The bumps of the taxiing readings: (length, height), as printed.
_BUMP_LONG, _BUMP_SHORT = ("1 ft", "0.04 ft"), ("0.5 ft", "0.03 ft")
_NMM: dict[str, Any] = {"taxi_tire_stiffness": "n_per_mm"}
_AIR: dict[str, Any] = {"taxi_oleo": "air_spring"}
_BOTH = ("example1", "example2")
#: Rows of the taxiing readings: key, label (``{bump}`` the bump as printed), options, bump
#: (None: the problem's own; a height given as a bracket [ft]: calibrated, see
#: :func:`_calibrated_height`), taxi method (``"linear"``: the strut held locked whatever
#: force it carries), examples.
_TAXI_READINGS: tuple[tuple[str, str, dict[str, Any],
                            tuple[str, str | tuple[float, float]] | None, str,
                            tuple[str, ...]], ...] = (
    ("default", "default (as printed; friction oleo; 0.1 ft / 1 in x 20 ft bump)", {}, None,
     "auto", _BOTH),
    ("n_per_mm", '`taxi_tire_stiffness = "n_per_mm"`', _NMM, None, "auto", _BOTH),
    ("air_spring", '`taxi_oleo = "air_spring"` (struts stay locked)', _AIR, None, "auto", _BOTH),
    ("bump_long", "{bump}", {}, _BUMP_LONG, "auto", _BOTH),
    ("bump_short", "{bump}", {}, _BUMP_SHORT, "auto", _BOTH),
    ("n_per_mm.air_spring", "n_per_mm + air_spring", {**_NMM, **_AIR}, None, "auto", _BOTH),
    ("n_per_mm.bump_long", "n_per_mm + {bump}", _NMM, _BUMP_LONG, "auto", _BOTH),
    ("n_per_mm.bump_short", "n_per_mm + {bump}", _NMM, _BUMP_SHORT, "auto", _BOTH),
    ("air_spring.bump_long", "air_spring + {bump}", _AIR, _BUMP_LONG, "auto", _BOTH),
    ("air_spring.bump_short", "air_spring + {bump}", _AIR, _BUMP_SHORT, "auto", _BOTH),
    ("all.bump_long", "all three, {bump}", {**_NMM, **_AIR}, _BUMP_LONG, "auto", _BOTH),
    ("all.bump_short", "all three, {bump}", {**_NMM, **_AIR}, _BUMP_SHORT, "auto", _BOTH),
    ("n_per_mm.bump_long.locked", "for comparison: n_per_mm + {bump}, strut locked (friction "
     'limit ignored: `taxi_of_model(..., method="linear")`)', _NMM, _BUMP_LONG, "linear", _BOTH),
    ("calibration.bump_long", "calibration: all three, {bump}", {**_NMM, **_AIR},
     ("1 ft", (0.2, 0.3)), "auto", ("example1",)),
    ("calibration.bump_short", "calibration: all three, {bump}", {**_NMM, **_AIR},
     ("0.5 ft", (0.1, 0.2)), "auto", ("example1",)),
    ("air_spring.bump_tall", "air_spring + {bump}", _AIR, ("1 ft", "0.3 ft"), "auto",
     ("example2",)),
)
#: The paper's taxiing stress of each column (Tables 2 and 4), as printed.
_TAXI_PAPER = {"example1.initial": "[7.3200e4, 7.4123e4]",
               "example1.optimum": "[6.9830e4, 7.2718e4]",
               "example2.initial": "[2.8109e4, 2.8465e4]",
               "example2.optimum": "[3.3911e4, 3.4804e4]"}


def _taxi_stress(x: Value) -> str:
    """Three significant digits below 1,000 (``38.5``), whole with separators to 1e4
    (``2,261``), four significant digits above (``1.975e4``)."""
    if abs(x) >= 1e4:
        return _sci(x, 3)
    return _thousands(x) if abs(x) >= 1e3 else _sig(x, 3)


def _render_loads_taxi_readings(v: Mapping[str, Value]) -> str:
    def cell(key: str, col: str) -> str:
        if f"{key}.{col}" not in v:
            return ""
        x = v[f"{key}.{col}"]
        if math.isnan(x):  # the step-by-step integration blew up
            return "diverges"
        return f"{_taxi_stress(x)} ({_ratio(x / _mid(_TAXI_PAPER[col]))})"

    rows = [["paper (Tables 2, 4)", *_TAXI_PAPER.values()]]
    for key, label, _, bump, _, _ in _TAXI_READINGS:
        if bump is None:
            text = label
        else:
            height = bump[1] if isinstance(bump[1], str) else \
                f"{_fixed(v[f'{key}.height'], 4)} ft"
            text = label.format(bump=f"bump {bump[0]} x {height}")
        rows.append([text, *(cell(key, col) for col in _TAXI_PAPER)])
    return _table(["reading", "Example 1, initial [lb/ft^2]", "Example 1, paper's optimum",
                   "Example 2, initial [psi]", "Example 2, paper's optimum"], rows)


def _taxi_stress_of(problem: fuzzywing.Problem, x: Mapping[str, float] | None,
                    params: Mapping[str, float], options: Mapping[str, Any],
                    method: str = "auto") -> float:
    """Taxiing stress [paper unit] of one design; ``method="linear"``: the strut locked."""
    if method == "auto":
        r = fuzzywing.analyze(problem, x=x, params=params, options=options,
                              analyses=("taxiing",))
        return _paper(r, "stress_taxi")
    ctx = analysis_context(problem, x=x, params=params, options=options)
    case = taxi_of_model(ctx.model, ctx.params, ctx.options, method=method, keep_stress=False)
    return float(from_si(float(case.result.max_stress[0]), problem.paper.units["stress_taxi"]))


def _calibrated_height(problem: fuzzywing.Problem, params: Mapping[str, float],
                       options: Mapping[str, Any], bracket: tuple[float, float],
                       target: float) -> float:
    """The bump height [ft] within ``bracket`` at which the initial design's taxiing stress
    is ``target`` [paper unit] (Brent's method; the stress grows with the height)."""

    def excess(height: float) -> float:
        trial = {**params, "options.runway.bump_height": _si(f"{height!r} ft")}
        return _taxi_stress_of(problem, None, trial, options) - target

    return float(brentq(excess, *bracket, xtol=1e-9))


@_group("loads_taxi_readings", "docs/loads.md",
        "Taxiing: readings toward the paper's magnitude (stress by reading)",
        _render_loads_taxi_readings, slow=True)
def loads_taxi_readings() -> Values:
    """Taxiing stress under the readings of the tire stiffness, the oleo and the bump.

    At the initial designs and the paper's optima; Example 1 in lbf/ft^2, Example 2 in psi;
    NaN where the step-by-step integration diverges. The calibration rows' bump heights [ft]
    (``*.height``) are solved for (Brent's method) so that Example 1's initial design meets the
    midpoint of Table 2's interval. The sliding runs take seconds each: the group is slow.
    """
    # feeds docs/loads.md, "Taxiing: readings toward the paper's magnitude": the readings table
    out: Values = {}
    for key, _, options, bump, method, examples in _TAXI_READINGS:
        params: dict[str, float] = {}
        if bump is not None:
            length, height = bump
            params["options.runway.bump_length"] = _si(length)
            if not isinstance(height, str):  # calibrated on the first example's initial design
                ex = examples[0]
                h = _calibrated_height(_problem(ex), params, options, height,
                                       _mid(_TAXI_PAPER[f"{ex}.initial"]))
                out[f"{key}.height"] = h
                height = f"{h!r} ft"
            params["options.runway.bump_height"] = _si(height)
        for ex in examples:
            p = _problem(ex)
            for design, _ in _READING_DESIGNS:
                out[f"{key}.{ex}.{design}"] = _taxi_stress_of(p, _reading_design(p, design),
                                                              params, options, method)
    return out


#: The rows of the root and tip readings: quantity, label by example, the paper's intervals
#: by design and example as printed (Tables 2 and 4).
_ROOT_TIP_ROWS = (
    ("tip", {"example1": "tip deflection [ft]", "example2": "tip deflection [in]"},
     {"example1.initial": "[0.6579, 0.6772]", "example1.optimum": "[0.6631, 0.7002]",
      "example2.initial": "[63.7075, 64.2415]", "example2.optimum": "[54.6260, 68.2301]"}),
    ("gust", {"example1": "gust stress [lb/ft^2]", "example2": "gust stress [psi]"},
     {"example1.initial": "[4.302e5, 4.662e5]", "example1.optimum": "[4.0929e5, 4.4484e5]",
      "example2.initial": "[1.8352e4, 1.9123e4]", "example2.optimum": "[4.7430e4, 5.0139e4]"}),
)
#: Formats of the root and tip readings by example: tip deflection, gust stress.
_ROOT_TIP_FORMATS: dict[str, tuple[Callable[[Value], str], Callable[[Value], str]]] = {
    "example1": (lambda x: _fixed(x, 3), lambda x: _sci(x, 2)),
    "example2": (lambda x: _fixed(x, 2), _thousands)}
_EXAMPLE_LABELS = {"example1": "Example 1", "example2": "Example 2"}


def _render_loads_root_tip_readings(v: Mapping[str, Value]) -> str:
    rows = []
    for ex, (tip_fmt, gust_fmt) in _ROOT_TIP_FORMATS.items():
        for design, design_label in _READING_DESIGNS:
            k = f"{ex}.{design}"
            for quantity, labels, paper in _ROOT_TIP_ROWS:
                if quantity == "tip":
                    default, alt = v[f"{k}.tip.elastic"], v[f"{k}.tip.leading_edge"]
                    alt_text = tip_fmt(alt)
                    shown = tip_fmt(default)
                else:
                    default, alt = v[f"{k}.gust.free"], v[f"{k}.gust.fixed"]
                    discrete, psd = (gust_fmt(v[f"{k}.gust.fixed.{s}"])
                                     for s in ("discrete", "psd"))
                    alt_text = f"{gust_fmt(alt)} (discrete {discrete}, PSD {psd})"
                    shown = gust_fmt(default)
                mid = _mid(paper[k])
                rows.append([f"{_EXAMPLE_LABELS[ex]}, {design_label}", labels[ex], paper[k],
                             shown, alt_text, f"{_ratio(default / mid)} / {_ratio(alt / mid)}"])
    return _table(["design", "quantity", "paper", "ours, default", "ours, alternative",
                   "ratio to the paper (default / alternative)"], rows)


@_group("loads_root_tip_readings", "docs/loads.md",
        "Readings of the gust's root and of the tip deflection (default and alternative)",
        _render_loads_root_tip_readings)
def loads_root_tip_readings() -> Values:
    """Tip deflection (elastic, leading edge) and gust stress (root free, fixed).

    At the initial designs and the paper's optima; Example 1 in ft and lbf/ft^2, Example 2 in
    in and psi; with the root fixed also its discrete and power-spectral stresses.
    """
    # feeds docs/loads.md, "Readings of the gust's root and of the tip deflection"
    out: Values = {}
    for ex in _ROOT_TIP_FORMATS:
        p = _problem(ex)
        for design, _ in _READING_DESIGNS:
            x, k = _reading_design(p, design), f"{ex}.{design}"
            for reading in ("elastic", "leading_edge"):
                r = fuzzywing.analyze(p, x=x, options={"tip_deflection": reading},
                                      analyses=("trim",))
                out[f"{k}.tip.{reading}"] = _paper(r, "tip_deflection")
            out[f"{k}.gust.free"] = _paper(fuzzywing.analyze(p, x=x, analyses=("gust",)),
                                           "stress_gust")
            r = fuzzywing.analyze(p, x=x, options={"gust_root": "fixed"}, analyses=("gust",))
            out[f"{k}.gust.fixed"] = _paper(r, "stress_gust")
            out[f"{k}.gust.fixed.discrete"] = _paper(r, "stress_gust_discrete")
            out[f"{k}.gust.fixed.psd"] = _paper(r, "stress_gust_psd")
    return out

#: The readings of the tire law's alpha: key, label, the alpha of each example as printed.
_TIRE_READINGS = (("lbf_ft", "lbf, ft", "1.25e6 lbf/ft**1.22", "560360 lbf/ft**1.21"),
                  ("lbf_in", "lbf, in", "1.25e6 lbf/in**1.22", "560360 lbf/in**1.21"),
                  ("n_m", "N, m", "1.25e6 N/m**1.22", "560360 N/m**1.21"))
#: The default reading of each example (bold in the table).
_TIRE_DEFAULT = {"example1": "lbf_ft", "example2": "lbf_in"}


def _render_loads_tire_units(v: Mapping[str, Value]) -> str:
    rows = []
    for key, label, _, _ in _TIRE_READINGS:
        cells = [label]
        for ex in ("example1", "example2"):
            text = _sci(v[f"{ex}.{key}"], 2)
            cells.append(f"**{text}** (default)" if _TIRE_DEFAULT[ex] == key else text)
        rows.append(cells)
    rows.append(["paper (Tables 2, 4)", "[9.890e6, 1.547e7]", "[5.1485e4, 5.2134e4]"])
    return _table(["reading of alpha", "Example 1 [lb/ft^2]", "Example 2 [psi]"], rows)


@_group("loads_tire_units", "docs/loads.md", "The tire law's units (landing stress by reading)",
        _render_loads_tire_units)
def loads_tire_units() -> Values:
    """Landing stress at the initial designs under each reading of the tire law's alpha.

    Example 1 in lbf/ft^2, Example 2 in psi; the exponents beta are the files' (1.22, 1.21).
    """
    # feeds docs/loads.md, "The tire law's units"
    out: Values = {}
    for key, _, alpha1, alpha2 in _TIRE_READINGS:
        for ex, alpha in (("example1", alpha1), ("example2", alpha2)):
            r = fuzzywing.analyze(_problem(ex), params={"landing.tire_alpha": _si(alpha)},
                                  analyses=("landing",))
            out[f"{ex}.{key}"] = _paper(r, "stress_landing")
    return out


#: Rows of the initial-design stress table: key, label, Example 1 and Example 2 formats.
_LOADS_ROWS: tuple[tuple[str, str, Callable[[Value], str], Callable[[Value], str]], ...] = (
    ("stress_landing", "landing", lambda x: _sci(x, 2), lambda x: _sci(x, 2)),
    ("stress_taxi", "taxiing", _thousands, _thousands),
    ("stress_gust", "gust (larger)", lambda x: _sci(x, 2), _thousands),
    ("stress_gust_discrete", "gust, discrete", lambda x: _sci(x, 2), _thousands),
    ("stress_gust_psd", "gust, PSD", lambda x: _sci(x, 2), _thousands),
    ("stress_1g_flight", "for scale: 1 g flight stress", lambda x: _sci(x, 2),
     lambda x: _sci(x, 2)),
    ("stress_1g_ground", "for scale: 1 g ground stress (weight + gear)", lambda x: _sci(x, 2),
     lambda x: _sci(x, 2)),
)
#: The paper's intervals of the stress rows that Tables 2 and 4 print.
_LOADS_PAPER = {"stress_landing": ("[9.890e6, 1.547e7]", "[5.1485e4, 5.2134e4]"),
                "stress_taxi": ("[7.3200e4, 7.4123e4]", "[2.8109e4, 2.8465e4]"),
                "stress_gust": ("[4.302e5, 4.662e5]", "[1.8352e4, 1.9123e4]")}


def _render_loads_initial(v: Mapping[str, Value]) -> str:
    rows = []
    for key, label, fmt1, fmt2 in _LOADS_ROWS:
        paper1, paper2 = _LOADS_PAPER.get(key, ("", ""))
        rows.append([label, fmt1(v[f"example1.{key}"]), paper1, fmt2(v[f"example2.{key}"]),
                     paper2])
    return _table(["stress", "Example 1 ours [lb/ft^2]", "Table 2", "Example 2 ours [psi]",
                   "Table 4"], rows)


def _one_g_ground_stress(problem: fuzzywing.Problem) -> tuple[float, str]:
    """Stress [paper unit] of the wing under its weight at 1 g with the main gear's reaction.

    The static airplane on its gear: the wing's own weight (and the masses it carries) loads
    it downward, the main gear's static oleo force ``F_s1`` pushes it up at the gear station;
    the root clamp carries the rest (the fuselage side of the half airplane).
    """
    ctx = analysis_context(problem)
    model = ctx.model
    weight = model.inertia_loads(np.array([G0]))  # d'Alembert: +g loads the wing downward
    gear = problem.value("taxi.main_static_force") * model.station_vector(
        problem.value("landing.gear_station"))
    u = model.static_solve((weight + gear)[:, :, None])
    unit = fuzzywing.analyze(problem, analyses=("trim",)).display_units["stress_steady"]
    return float(from_si(float(model.stress(u)[0, 0]), unit)), unit


@_group("loads_initial", "docs/loads.md", "Our initial-design stresses beside the paper",
        _render_loads_initial)
def loads_initial() -> Values:
    """Dynamic stresses at the initial designs, with the 1 g flight and ground stresses.

    Example 1 in lbf/ft^2, Example 2 in psi.
    """
    # feeds docs/loads.md, "Our initial-design stresses beside the paper"
    out: Values = {}
    for ex in ("example1", "example2"):
        p = _problem(ex)
        r = fuzzywing.analyze(p, analyses=("landing", "taxiing", "gust"))
        for name in ("stress_landing", "stress_taxi", "stress_gust", "stress_gust_discrete",
                     "stress_gust_psd"):
            out[f"{ex}.{name}"] = _paper(r, name)
        # level flight at n = 1: the trim's steady stress with the pull-up read as the whole
        # load factor and set to 1 (flight.pullup must be positive, so n = 1 + 0 is refused)
        one_g = fuzzywing.analyze(p, params={"flight.pullup": 1.0},
                                  options={"load_factor_includes_1g": False}, analyses=("trim",))
        out[f"{ex}.stress_1g_flight"] = _paper(one_g, "stress_steady")
        out[f"{ex}.stress_1g_ground"] = _one_g_ground_stress(p)[0]
    return out


# == docs/results.md ============================================================================

RESULTS = ROOT / "docs" / "results"
#: The study columns of the comparison tables (compare_methods.py's order).
_STUDIES = ("deterministic", "probabilistic", "interval")
_LABEL_TO_RESPONSE = {label: name for name, label, _ in ROWS}


def _stored(v: float) -> float:
    """``v`` to five significant digits, the precision of the comparison tables (``%.5g``).

    The pins keep the tables' precision (as the string layout of ``comparison.csv`` stored
    them), so that they move only where a table can.
    """
    return float(f"{v:.5g}")


def _flag(text: str) -> bool:
    if text not in ("True", "False"):
        raise ValueError(f"a flag of comparison.csv must be True or False, found {text!r}")
    return text == "True"


def _tidy_comparison_values(rows: Sequence[Mapping[str, str]]) -> Values:
    """The pins of the tidy ``comparison.csv`` (:data:`fuzzywing.report.TIDY_COLUMNS`).

    A row per quantity and case; our cases only (the paper's are fixed text of the tables).
    Per quantity, in the order of the table's columns: ``initial`` (our initial design),
    ``lower`` and ``upper`` (the limits), each study's value (``.lo`` and ``.hi`` for an
    interval) and, for a response, whether it is active, and ``deviation``, the deterministic
    optimum's from the paper's [%] to one decimal, as printed; values to five significant digits.
    """
    by_quantity: dict[str, dict[str, Mapping[str, str]]] = {}
    for row in rows:
        if row["source"] == "ours":
            by_quantity.setdefault(row["quantity"], {})[row["case"]] = row
    out: Values = {}
    for key, cases in by_quantity.items():
        first = next(iter(cases.values()))
        is_design = first["kind"] == "design"
        if "initial" in cases:
            out[f"{key}.initial"] = _stored(float(cases["initial"]["value"]))
        for col in ("lower", "upper"):
            if first[f"limit_{col}"]:
                out[f"{key}.{col}"] = _stored(float(first[f"limit_{col}"]))
        for col in _STUDIES:
            study = cases.get(col)
            if study is None or not study["value"]:
                continue
            if study["lo"]:
                out[f"{key}.{col}.lo"] = _stored(float(study["lo"]))
                out[f"{key}.{col}.hi"] = _stored(float(study["hi"]))
            else:
                out[f"{key}.{col}"] = _stored(float(study["value"]))
            if not is_design:
                out[f"{key}.{col}.active"] = _flag(study["active"])
        dev = cases.get("deterministic", {}).get("deviation_pct", "")
        if dev:
            out[f"{key}.deviation"] = float(f"{float(dev):.1f}")
    return out


def _row_key(quantity: str) -> str:
    """The pin name of a comparison row: the design name, or the response name."""
    if quantity in _LABEL_TO_RESPONSE:
        return _LABEL_TO_RESPONSE[quantity]
    symbol, _, name = quantity.partition(" (")  # a design row: "x1 (T)"
    if not name.endswith(")"):
        raise ValueError(f"unknown row of the comparison table: {quantity!r}")
    return name[:-1]


def _comparison_values(path: Path) -> Values:
    """The numbers and stars of a stored comparison (``comparison.csv``).

    The tidy layout of ``fuzzywing compare`` (:data:`fuzzywing.report.TIDY_COLUMNS`).
    """
    with path.open(newline="") as fh:
        reader = csv.DictReader(fh)
        rows = list(reader)
        header = reader.fieldnames or []
    missing = set(TIDY_COLUMNS) - set(header)
    if missing:
        raise ValueError(f"{path}: columns {sorted(missing)} of the tidy layout missing "
                         f"(a comparison.csv of fuzzywing compare)")
    return _tidy_comparison_values(rows)


def _render_comparison(layout: Sequence[tuple[str, str, str, str]],
                       v: Mapping[str, Value]) -> str:
    """A comparison table from its fixed layout (key, label, unit, paper cell) and the pins."""

    def cell(key: str, col: str) -> str:
        if f"{key}.{col}" in v:
            text = _g5(v[f"{key}.{col}"])
        elif f"{key}.{col}.lo" in v:
            text = f"[{_g5(v[f'{key}.{col}.lo'])} {_g5(v[f'{key}.{col}.hi'])}]"
        else:
            text = ""
        return text + ("*" if v.get(f"{key}.{col}.active") is True else "")

    rows = []
    for key, label, unit, paper in layout:
        dev = v.get(f"{key}.deviation")
        rows.append([label, unit, *(cell(key, c) for c in ("initial", "lower", "upper",
                                                           *_STUDIES)),
                     paper, "" if dev is None else f"{dev:+.1f} %"])
    return _table(["quantity", "unit", "initial", "lower", "upper", *_STUDIES, "paper optimum",
                   "deviation"], rows, empty="  ")


#: Fixed columns of the Example 1 comparison: key, quantity, unit, the paper's optimum.
_RESULTS1_LAYOUT = (
    ("T", "x1 (T)", "ft", "[1.5271 1.5849]"),
    ("C", "x2 (C)", "ft", "[18.684 18.78]"),
    ("tip_deflection", "Wing tip deflection", "ft", "[0.6631 0.7002]"),
    ("root_aoa", "Root angle of attack", "rad", "[0.03747 0.0421]"),
    ("frequency_1", "First natural frequency", "rad/s", "[29.19 29.998]"),
    ("frequency_2", "Second natural frequency", "rad/s", "[83.782 85.474]"),
    ("stress_steady", "Steady state stress", "lbf/ft**2", "[2.9647e+07 3.1329e+07]"),
    ("stress_taxi", "Taxiing stress", "lbf/ft**2", "[69830 72718]*"),
    ("stress_landing", "Landing stress", "lbf/ft**2", "[1.4792e+07 1.5979e+07]*"),
    ("stress_gust", "Gust stress", "lbf/ft**2", "[4.0929e+05 4.4484e+05]*"),
    ("flutter_mach", "Flutter Mach number", "", "[9.5326 9.6284]"),
)


@_group("results_example1", "docs/results.md",
        "Example 1: the double-wedge beam wing (Table 2), the comparison of the three studies",
        lambda v: _render_comparison(_RESULTS1_LAYOUT, v))
def results_example1() -> Values:
    """The stored comparison of Example 1's three studies (docs/results/, the paper's units).

    Values as stored (five significant digits), ``*.active`` the starred constraints, the
    deviation of the deterministic optimum from the paper's in percent.
    """
    # feeds docs/results.md, "Example 1": the table of docs/results/example1_comparison.csv
    return _comparison_values(RESULTS / "example1_comparison.csv")


_RESULTS2_LAYOUT = (
    ("x1", "x1 (x1)", "in", "[0.1999 0.2204]"),
    ("x2", "x2 (x2)", "in", "[0.0926 0.1086]"),
    ("x3", "x3 (x3)", "in", "[0.0835 0.0969]"),
    ("x4", "x4 (x4)", "in", "[0.06 0.0754]"),
    ("x5", "x5 (x5)", "in", "[0.2384 0.2443]"),
    ("x6", "x6 (x6)", "in ** 2", "[0.2509 0.2565]"),
    ("tip_deflection", "Wing tip deflection", "in", "[54.626 68.23]"),
    ("root_aoa", "Root angle of attack", "deg", "[8.5286 8.5485]"),
    ("frequency_1", "First natural frequency", "rad/s", "[4.2038 4.9123]"),
    ("frequency_2", "Second natural frequency", "rad/s", "[16.991 17.34]"),
    ("stress_steady", "Steady state stress", "psi", "[49511 50009]"),
    ("stress_taxi", "Taxiing stress", "psi", "[33911 34804]*"),
    ("stress_landing", "Landing stress", "psi", "[57851 59898]*"),
    ("stress_gust", "Gust stress", "psi", "[47430 50139]*"),
    ("flutter_mach", "Flutter Mach number", "", "[6.239 7.0566]"),
)


@_group("results_example2", "docs/results.md",
        "Example 2: the finite-element transport wing (Table 4), the comparison of the studies",
        lambda v: _render_comparison(_RESULTS2_LAYOUT, v))
def results_example2() -> Values:
    """The stored comparison of Example 2's three studies (docs/results/, the paper's units)."""
    # feeds docs/results.md, "Example 2": the table of docs/results/example2_comparison.csv
    return _comparison_values(RESULTS / "example2_comparison.csv")


_SWEEP_ALPHAS = (0.0, 0.25, 0.5, 0.75, 1.0)


def _render_sweep(v: Mapping[str, Value]) -> str:
    def span(key: str, fmt: Callable[[Value], str]) -> str:
        lo, hi = v[f"{key}.lo"], v[f"{key}.hi"]
        return fmt(lo) if lo == hi else f"[{fmt(lo)} {fmt(hi)}]"

    rows = []
    for a in _SWEEP_ALPHAS:
        k = f"alpha_{a:g}"
        mach = span(f"{k}.flutter_mach", lambda x: _fixed(x, 3))
        rows.append([f"{a:g}", span(f"{k}.T", lambda x: _sig(x, 5)),
                     span(f"{k}.C", lambda x: _sig(x, 5)),
                     mach + (" (the deterministic optimum)" if a == 1.0 else ""),
                     "yes" if v[f"{k}.feasible"] else "no"])
    return _table(["alpha", "T [ft]", "C [ft]", "flutter Mach number", "feasible"], rows)


@_group("results_example1_sweep", "docs/results.md",
        "The alpha-cut sweep (fuzzy optimum) of Example 1", _render_sweep)
def results_example1_sweep() -> Values:
    """The stored alpha-cut sweep of Example 1: design boxes [ft], flutter Mach, feasibility."""
    # feeds docs/results.md, "The alpha-cut sweep (fuzzy optimum)": docs/results/example1_sweep.csv
    out: Values = {}
    with (RESULTS / "example1_sweep.csv").open(newline="") as fh:
        for row in csv.DictReader(fh):
            k = f"alpha_{float(row['alpha']):g}"
            for name in ("T", "C", "flutter_mach"):
                out[f"{k}.{name}.lo"] = float(row[f"{name}_lo"])
                out[f"{k}.{name}.hi"] = float(row[f"{name}_hi"])
            if row["feasible"] not in ("True", "False"):
                raise ValueError(f"feasible must be True or False, found {row['feasible']!r}")
            out[f"{k}.feasible"] = row["feasible"] == "True"
    return out


# -- fidelity to the paper ------------------------------------------------------------------------

def _fidelity_producer(example: str) -> Callable[[], Values]:
    def produce() -> Values:
        from fuzzywing.study.fidelity import fidelity_table

        table = fidelity_table(_problem(example))
        return {f"{r.design}|{r.quantity}|{r.reading}": float(r.value)
                for r in table.itertuples()}

    return produce


def _fidelity_renderer(example: str) -> Callable[[Mapping[str, Value]], str]:
    def render(v: Mapping[str, Value]) -> str:
        import pandas as pd

        from fuzzywing.study.fidelity import fidelity_markdown
        from fuzzywing.units import pretty_unit

        p = _problem(example)
        rows = []
        for key, value in v.items():
            design, quantity, reading = key.split("|")
            paper = p.paper.optimum if design.startswith("optimum") else p.paper.initial
            lo, hi = sorted(paper[quantity]) if quantity in paper else (math.nan, math.nan)
            mid = 0.5 * (lo + hi)
            rows.append({"design": design, "quantity": quantity,
                         "unit": pretty_unit(p.paper.units.get(quantity, "")),
                         "paper_lo": lo, "paper_hi": hi, "reading": reading,
                         "value": float(value),
                         "ratio": float(value) / mid if math.isfinite(mid) and mid else math.nan})
        return fidelity_markdown(pd.DataFrame(rows)).rstrip("\n")

    return render


for _ex, _title in (("example1", "Table 2"), ("example2", "Table 4")):
    # feeds docs/results.md, "Fidelity to Tables 2 and 4" (fuzzywing.study.fidelity)
    _group(f"fidelity_{_ex}", "docs/results.md", f"Every quantity of {_title} under each reading",
           _fidelity_renderer(_ex), slow=True)(_fidelity_producer(_ex))
