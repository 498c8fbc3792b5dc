"""Tables and plots of study results beside the paper's Tables 2 and 4 and Figure 3."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from fuzzywing.io import atomic_write_bytes
from fuzzywing.kernel import analyze
from fuzzywing.problem import Problem
from fuzzywing.study.model import response_outputs
from fuzzywing.study.result import StudyResult, _paper

__all__ = ["ROWS", "comparison_table", "plot_convergence", "plot_membership", "to_markdown"]

#: Rows of Tables 2 and 4 after the design variables: (response, label, limit keys)
ROWS: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("tip_deflection", "Wing tip deflection", ("limits.tip_deflection",)),
    ("root_aoa", "Root angle of attack", ("limits.root_aoa",)),
    ("frequency_1", "First natural frequency", ("limits.frequency_1_lower",
                                                "limits.frequency_1_upper")),
    ("frequency_2", "Second natural frequency", ("limits.frequency_2_lower",
                                                 "limits.frequency_2_upper")),
    ("stress_steady", "Steady state stress", ("limits.stress_steady",)),
    ("stress_taxi", "Taxiing stress", ("limits.stress_taxi",)),
    ("stress_landing", "Landing stress", ("limits.stress_landing",)),
    ("stress_gust", "Gust stress", ("limits.stress_gust",)),
    ("flutter_mach", "Flutter Mach number", ("limits.flutter_mach_lower",)),
)

_CONSTRAINTS_OF = {
    "frequency_1": ("frequency_1_lower", "frequency_1_upper"),
    "frequency_2": ("frequency_2_lower", "frequency_2_upper"),
    "flutter_mach": ("flutter_mach_lower",),
}


def _fmt(v: Any) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return ""
    if isinstance(v, (list, tuple)):
        return "[" + " ".join(_fmt(e) for e in v) + "]"
    return f"{v:.5g}"


def _unit(problem: Problem, name: str) -> str:
    if name in problem.design.names:
        return problem.design.variables[problem.design.index(name)].unit
    return problem.paper.units.get(name, "")


def _value_of(result: StudyResult, name: str) -> Any:
    if name in result.problem.design.names:
        return result.design_paper_units()[name]
    return result.responses_paper_units().get(name)


def _deviation(ours: Any, paper: tuple[float, float] | None) -> str:
    if paper is None or ours is None:
        return ""
    mid_paper = 0.5 * (paper[0] + paper[1])
    mid_ours = 0.5 * (ours[0] + ours[1]) if isinstance(ours, (list, tuple)) else ours
    if mid_paper == 0:
        return ""
    return f"{100.0 * (mid_ours - mid_paper) / abs(mid_paper):+.1f} %"


def comparison_table(problem: Problem, results: Mapping[str, StudyResult]) -> pd.DataFrame:
    """Rows as in Tables 2 and 4; columns: initial, bounds, each study's optimum, the paper's.

    Values are in the paper's units; a ``*`` marks a constraint active at that optimum (within
    1e-3 of its bound). The deviation column compares the first study with the paper's optimum
    (midpoints for intervals).
    """
    init = response_outputs(analyze(problem))
    rows: list[dict[str, str]] = []
    first = next(iter(results)) if results else None
    for v in problem.design.variables:
        row = {"quantity": f"{v.symbol} ({v.name})", "unit": v.unit,
               "initial": _fmt(float(_paper(problem, v.name, v.initial))),
               "lower": _fmt(float(_paper(problem, v.name, v.lower))),
               "upper": _fmt(float(_paper(problem, v.name, v.upper)))}
        for label, res in results.items():
            row[label] = _fmt(_value_of(res, v.name))
        pap = problem.paper.optimum.get(v.name)
        row["paper optimum"] = _fmt(list(pap)) if pap else ""
        row["deviation"] = _deviation(_value_of(results[first], v.name), pap) if first else ""
        rows.append(row)
    for name, label, limits in ROWS:
        if name not in init and name != "flutter_mach":
            continue
        unit = _unit(problem, name)
        row = {"quantity": label, "unit": unit,
               "initial": _fmt(float(_paper(problem, name, init[name][0])))
               if name in init else ""}
        bounds = [problem.params[k] for k in limits if k in problem.params]
        lower = [b for b in bounds if b.key.endswith("_lower")]
        upper = [b for b in bounds if not b.key.endswith("_lower")]
        row["lower"] = _fmt(float(_paper(problem, name, lower[0].value))) if lower else ""
        row["upper"] = _fmt(float(_paper(problem, name, upper[0].value))) if upper else ""
        for lab, res in results.items():
            cons = _CONSTRAINTS_OF.get(name, (name,))
            star = "*" if any(c in res.active for c in cons) else ""
            row[lab] = _fmt(_value_of(res, name)) + star
        pap = problem.paper.optimum.get(name)
        if pap is not None and name == "flutter_mach":
            pap = (min(pap), max(pap))  # printed with lo > hi; see docs/theory.md
        row["paper optimum"] = (_fmt(list(pap)) + ("*" if name in problem.paper.active else "")
                                if pap else "")
        row["deviation"] = _deviation(_value_of(results[first], name), pap) if first else ""
        rows.append(row)
    return pd.DataFrame(rows)


def to_markdown(df: pd.DataFrame) -> str:
    """A GitHub-flavoured Markdown table of ``df`` (no extra dependency)."""
    cols = list(df.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "|".join("---" for _ in cols) + "|"]
    for _, r in df.iterrows():
        lines.append("| " + " | ".join(str(r[c]) for c in cols) + " |")
    return "\n".join(lines) + "\n"


def _save(fig: Any, path: str | Path) -> Path:
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120, bbox_inches="tight")
    return atomic_write_bytes(path, buf.getvalue())


def plot_convergence(results: Mapping[str, StudyResult], path: str | Path,
                     title: str = "") -> Path:
    """Flutter Mach number against iteration for each study (the paper's Figure 3)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    markers = ["o", "s", "^", "D", "v"]
    for (label, res), mk in zip(results.items(), markers * 3, strict=False):
        h = res.history
        ax.plot(h["iteration"], h["flutter_mach"], marker=mk, label=label)
    ax.set_xlabel("iteration")
    ax.set_ylabel("flutter Mach number (objective statistic)")
    ax.set_title(title or "Convergence of the flutter Mach number")
    ax.grid(True, alpha=0.3)
    ax.legend()
    out = _save(fig, path)
    plt.close(fig)
    return out


def plot_membership(alphas: Sequence[float], intervals: Mapping[str, Sequence[Sequence[float]]],
                    path: str | Path, units: Mapping[str, str] | None = None) -> Path:
    """Membership functions from nested cuts: one panel per quantity (alpha on the y axis).

    ``intervals[name][k] = (lo, hi)`` at ``alphas[k]``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(intervals)
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.2), squeeze=False)
    a = np.asarray(alphas, float)
    for ax, name in zip(axes[0], names, strict=True):
        iv = np.asarray(intervals[name], float)
        xs = np.concatenate([iv[:, 0], iv[::-1, 1]])
        ys = np.concatenate([a, a[::-1]])
        ax.plot(xs, ys, "-o", ms=3)
        ax.fill_betweenx(a, iv[:, 0], iv[:, 1], alpha=0.15)
        unit = (units or {}).get(name, "")
        ax.set_xlabel(f"{name} [{unit}]" if unit else name)
        ax.set_ylim(-0.02, 1.05)
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("membership (alpha)")
    fig.tight_layout()
    out = _save(fig, path)
    plt.close(fig)
    return out
