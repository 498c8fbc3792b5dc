"""``fuzzywing show PROBLEM``: print a problem's data as a table with units."""

from __future__ import annotations

import argparse
from typing import Any

from fuzzywing.problem import Problem, load_problem
from fuzzywing.units import from_si


def register(sub: Any) -> None:
    """Add the ``show`` subcommand."""
    p = sub.add_parser("show", help="print a problem's data as a table with units",
                       description="Print every quantity of a problem (as written in its file "
                                   "and in SI), its uncertainty, the design variables and the "
                                   "options.")
    p.add_argument("problem", help="built-in problem name (see 'fuzzywing problems') or path "
                                   "of a problem file")
    p.set_defaults(func=run)


def _fmt(value: float) -> str:
    return f"{value:.6g}"


def format_problem(prob: Problem) -> str:
    """The text table printed by ``fuzzywing show``."""
    lines = [f"{prob.name}: {prob.title}", f"model: {prob.model}   file: {prob.source}", ""]
    lines.append(f"{'quantity':<34} {'value':>14} {'unit':<22} {'SI value':>14}  "
                 f"{'fuzzy (alpha=0 cut)':<28} distribution")
    lines.append("-" * 132)
    section = None
    for key, par in prob.params.items():
        sec = key.rsplit(".", 1)[0]
        if sec != section:
            lines.append(f"[{sec}]")
            section = sec
        name = key.rsplit(".", 1)[1]
        if par.fuzzy is None:  # list-valued data
            vals = ", ".join(_fmt(float(from_si(v, par.unit))) for v in par.value)  # type: ignore[union-attr]
            lines.append(f"  {name:<32} [{vals}] {par.unit}")
            continue
        shown = float(from_si(float(par.value), par.unit))
        lo, hi = par.fuzzy.cut(0.0)
        fz = f"{par.fuzzy.kind} [{_fmt(float(from_si(lo, par.unit)))}, " \
             f"{_fmt(float(from_si(hi, par.unit)))}]"
        ds = par.distribution
        dist = f"{ds.kind} cov={ds.cov:g}" if ds is not None else ""
        lines.append(f"  {name:<32} {_fmt(shown):>14} {par.unit or '-':<22} "
                     f"{_fmt(float(par.value)):>14}  {fz:<28} {dist}")
    lines += ["", "design variables", "-" * 80,
              f"  {'name':<6} {'symbol':<7} {'initial':>10} {'lower':>10} {'upper':>10} "
              f"{'tolerance':>10} unit   description"]
    for v in prob.design.variables:
        c = [float(from_si(val, v.unit)) for val in (v.initial, v.lower, v.upper, v.tolerance)]
        lines.append(f"  {v.name:<6} {v.symbol:<7} {_fmt(c[0]):>10} {_fmt(c[1]):>10} "
                     f"{_fmt(c[2]):>10} {_fmt(c[3]):>10} {v.unit:<6} {v.description}")
    lines += ["", "options", "-" * 80]
    lines += [f"  {k} = {v!r}" for k, v in prob.options.items()]
    lines += ["", f"reliability target of the probabilistic study: {prob.reliability:g}"]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Load the problem and print it."""
    print(format_problem(load_problem(args.problem)))
    return 0
