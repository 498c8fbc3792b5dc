"""The main job: the three treatments of one example's data side by side, beside the paper.

:func:`run_comparison` runs the deterministic, probabilistic and interval studies of Example 1
or 2 (``fuzzywing compare``; ``scripts/compare_methods.py`` calls that command) and writes into
one folder:

- ``comparison.csv``: the tidy table of :func:`fuzzywing.report.comparison_table` (one row per
  quantity and column of the paper's Table 2 or 4: the paper's initial design and optimum, our
  initial design and each study's optimum; interval bounds in ``lo``/``hi``, the active flags in
  boolean columns);
- ``comparison.md``: the same in the paper's layout, with a generated section on why our
  numbers differ from the paper's, each reason linked to the page of ``docs/`` that traces it;
- ``convergence.csv`` and ``convergence.png``: the flutter-Mach statistic by iteration (the
  paper's Figure 3);
- ``summary.json``: per study the design, flutter Mach number, constraints, feasibility,
  iterations, analyses and seconds, with a dense-scan re-check of each flutter Mach number;
  the versions, seed and options. The design and the constraints as in
  :meth:`~fuzzywing.study.result.StudyResult.summary`: ``{name: {"value", "unit"}}``.

Every value is in the paper's units of the example (the ``unit`` column of the CSV, the
``unit`` of each JSON entry; an empty unit for a pure number).
"""

from __future__ import annotations

import os
import platform
import re
import time
from collections.abc import Callable, Mapping
from concurrent.futures import Future
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import scipy

import fuzzywing
from fuzzywing.exceptions import FuzzyWingError
from fuzzywing.io import atomic_write_json, atomic_write_text, prepare_output_dir
from fuzzywing.problem import Problem
from fuzzywing.report import (
    ACTIVE_TOL,
    NEAR_ACTIVE_PAPER,
    comparison_markdown,
    comparison_table,
    convergence_table,
    plot_convergence,
)
from fuzzywing.study.deterministic import optimize_deterministic
from fuzzywing.study.interval import optimize_interval
from fuzzywing.study.options import StudyOptions
from fuzzywing.study.parallel import MIN_PIECE, Workers, worker_pool
from fuzzywing.study.probabilistic import optimize_probabilistic
from fuzzywing.study.result import StudyResult

__all__ = ["EXAMPLES", "SETTINGS", "comparison_options", "dense_scan_check", "doc_link",
           "run_comparison", "why_numbers_differ"]

#: The examples of the paper: ``--example`` value -> built-in problem and the paper's table.
EXAMPLES = {"1": ("example1", "Table 2"), "2": ("example2", "Table 4")}

#: Settings per example: full and quick. One Example 2 analysis with its load cases costs about
#: 0.1 s against Example 1's few milliseconds per sample in a batch, so its Monte Carlo and
#: interval settings are leaner (docs/results.md): the sensitivity method's check of the
#: gradient signs (9 evaluations per chosen vertex) is left to the final box. The quick
#: settings keep a run to seconds (Example 1) or about a minute (Example 2) for smoke tests.
SETTINGS: dict[tuple[str, bool], dict[str, Any]] = {
    ("1", False): dict(n_samples=128, recheck_samples=10_000, propagation="vertex", maxiter=60),
    ("1", True): dict(n_samples=16, recheck_samples=500, propagation="vertex", maxiter=8),
    ("2", False): dict(n_samples=16, recheck_samples=500, propagation="sensitivity",
                       propagation_options={"check": False}, maxiter=20),
    ("2", True): dict(n_samples=4, recheck_samples=20, propagation="sensitivity",
                      propagation_options={"check": False}, maxiter=2, uncertain="none"),
}

_ROOT = Path(__file__).resolve().parents[2]  # the source checkout, where docs/ lives


#: The three studies of a comparison, in the order of the paper's columns.
STUDIES = ("deterministic", "probabilistic", "interval")


def comparison_options(example: str, quick: bool = False, *, method: str = "sqp",
                       qp_solver: str = "osqp", seed: int | None = None,
                       workers: int = 1, progress: bool = True) -> StudyOptions:
    """The study options of the comparison of ``example`` (``"1"`` or ``"2"``).

    ``seed`` None keeps :class:`StudyOptions`' default; ``workers`` is the number of worker
    processes for the large kernel batches (1: none); ``progress`` shows progress bars.
    """
    more: dict[str, Any] = {} if seed is None else {"seed": int(seed)}
    return StudyOptions(method=method, qp_solver=qp_solver, workers=workers,
                        progress=progress, **more,
                        **SETTINGS[(example, quick)])


def run_comparison(example: str, out: str | Path, *, quick: bool = False, method: str = "sqp",
                   qp_solver: str = "osqp", seed: int | None = None,
                   workers: int = 1, progress: bool = True) -> dict[str, Any]:
    """Run the three studies of ``example`` and write the comparison into the folder ``out``.

    Parameters
    ----------
    example : {"1", "2"}
        The paper's example.
    out : str or Path
        Output folder, created if needed (checked for writing before anything is computed).
    quick : bool
        Reduced settings (:data:`SETTINGS`) for smoke tests.
    method, qp_solver, seed, workers
        As :func:`comparison_options`.
    progress : bool
        Progress bars of the studies (shown only on a terminal).

    Returns
    -------
    dict
        The contents of ``summary.json``; its ``files`` names every file written in ``out``, the
        per-evaluation records ``evaluations_<study>.csv`` (:mod:`fuzzywing.study.record`)
        included.

    Raises
    ------
    FuzzyWingError
        For an example the paper does not have, or an ``out`` that cannot be written.

    """
    if example not in EXAMPLES:
        raise FuzzyWingError(f"example must be one of {', '.join(EXAMPLES)}, found {example!r}")
    out = prepare_output_dir(out)
    name, table_name = EXAMPLES[example]
    problem = fuzzywing.load_problem(name)
    opts = comparison_options(example, quick, method=method, qp_solver=qp_solver, seed=seed,
                              workers=workers, progress=progress)
    records = {label: out / f"evaluations_{label}.csv" for label in STUDIES}
    t0 = time.perf_counter()
    # one pool for the three studies; an Example 2 analysis (~0.1 s) is worth a worker even for
    # one sample, Example 1's (a few ms) only in pieces of MIN_PIECE samples
    min_piece = 1 if example == "2" else MIN_PIECE
    with worker_pool(opts.workers, min_piece) as pool:
        results = {
            "deterministic": optimize_deterministic(problem, opts, workers=pool,
                                                    record=records["deterministic"]),
            "probabilistic": optimize_probabilistic(problem, opts, workers=pool,
                                                    record=records["probabilistic"]),
            "interval": optimize_interval(problem, opts, workers=pool,
                                          record=records["interval"]),
        }
        # the figure and the dense-scan re-checks on the workers, the tables here, side by
        # side (each is a pure function of the results)
        plot = _run(pool, plot_convergence, results, out / "convergence.png",
                    title=f"Example {example}: flutter Mach number by iteration",
                    paper_table=table_name)
        scans = {label: _run(pool, dense_scan_check, problem, res.x)
                 for label, res in results.items()}
        table = comparison_table(problem, results)
        atomic_write_text(out / "comparison.csv", table.to_csv(index=False))
        md = (_header(problem, table_name, opts) + comparison_markdown(table) + "\n"
              + why_numbers_differ(problem, table, results, out, table_name))
        atomic_write_text(out / "comparison.md", md)
        atomic_write_text(out / "convergence.csv",
                          convergence_table(results).to_csv(index=False))
        plot.result()
        methods = {}
        for label, res in results.items():
            s = res.summary()
            methods[label] = {k: s[k] for k in ("x", "flutter_mach", "constraints", "feasible",
                                                "nit", "nfev", "seconds", "success", "message",
                                                "active", "check")}
            methods[label]["check"] = {**(methods[label]["check"] or {}),
                                       "flutter_dense_scan": scans[label].result()}
    summary = {
        "example": int(example), "problem": problem.name, "quick": quick,
        "methods": methods, "seconds": round(time.perf_counter() - t0, 3),
        "seed": opts.seed, "options": opts.to_dict(),
        "versions": {"fuzzywing": fuzzywing.__version__, "numpy": np.__version__,
                     "scipy": scipy.__version__, "python": platform.python_version()},
    }
    # names inside ``out``: the summary says what the run wrote without where it ran
    summary["files"] = [name for name in (
        "comparison.csv", "comparison.md", "convergence.csv", "convergence.png",
        *(r.name for r in records.values()), "summary.json")]
    atomic_write_json(out / "summary.json", summary)
    return summary


def _run(pool: Workers | None, fn: Callable[..., Any], *args: Any, **kwargs: Any
         ) -> Future[Any]:
    """``fn(*args, **kwargs)`` on a worker of ``pool`` (a future), or here and now."""
    if pool is not None:
        return pool.executor.submit(fn, *args, **kwargs)
    done: Future[Any] = Future()
    done.set_result(fn(*args, **kwargs))
    return done


def _header(problem: Problem, table_name: str, opts: StudyOptions) -> str:
    solver = f" ({opts.qp_solver})" if opts.method == "sqp" else ""
    return (
        f"# {problem.title}: three treatments of the data\n\n"
        f"Optimizer {opts.method}{solver}; interval study at alpha = {opts.alpha:g} by the "
        f"{opts.propagation!r} method; probabilistic study with {opts.n_samples} samples "
        f"(common random numbers), reliability {problem.reliability:g}.\n\n"
        f"Values in the paper's units, beside the paper's {table_name}: its initial design and "
        f"optimum are intervals over the design tolerances; our initial design is analysed at "
        f"nominal data, the interval study gives its design box and propagated bounds, the "
        f"probabilistic study its sample means. `*` marks an active value, within "
        f"{100 * ACTIVE_TOL:g} % of a bound (the normalized constraint value g > "
        f"-{ACTIVE_TOL:g}, as the studies report; in the paper's columns the paper's own star, "
        f"which the problem file records at its optimum only). `†` marks otherwise a "
        f"behaviour constraint within {100 * NEAR_ACTIVE_PAPER:g} % of its bound (g >= "
        f"-{NEAR_ACTIVE_PAPER:g}): the paper's reading of its stars, "
        f"{100 * NEAR_ACTIVE_PAPER:g} % being the smallest margin that holds every constraint "
        f"it stars at its optima. The deviations compare midpoints with the paper's; "
        f"`comparison.csv` holds the same numbers, one per cell, with the constraint values g.\n\n")


# -- why the numbers differ ------------------------------------------------------------------

#: Reasons per built-in problem: (doc page, section heading, one line), the pages of docs/.
_REASONS: dict[str, tuple[tuple[str, str, str], ...]] = {
    "example1": (
        ("loads.md", "Our initial-design stresses beside the paper",
         "**Landing, taxiing and gust stresses** are far below Table 2's: the paper gives "
         "neither the runway profile, which sets the taxiing stress, nor the units of the tire "
         "law, which set the landing stress, and no reading of its gust data reaches its gust "
         "stress. The stress constraints it stars are slack in our studies, so our optima are "
         "limited by other constraints."),
        ("example1.md", "Our values beside Table 2",
         "**Tip deflection**: about 1.9 times below Table 2's at every design although the "
         "steady stress, and so the root moment and bending stiffness, agree; no reading of "
         "the data found explains it."),
        ("example1.md", "Our values beside Table 2",
         "**Frequencies, root angle of attack, steady stress** agree with Table 2 at the "
         "initial design to within a few per cent (the 'initial vs paper' column); at its "
         "optimum the paper's torsion frequency rises while the section thins, which no uniform "
         "thin-walled model reproduces."),
        ("example1.md", "Our values beside Table 2",
         "**Flutter Mach number**: the paper prints no damping for flutter; Table 1's "
         "`lambda_j = 0.025` is read as the modal damping ratio (`flutter_damping`), with which "
         "our model puts the paper's optimum design about 1 % below the printed interval's "
         "midpoint. Our optima are other designs (the first rows), hence other flutter Mach "
         "numbers; the paper prints none at the initial design."),
        ("example1.md", "Readings of Table 1",
         "**The paper's steady stress at its optimum** is printed 2.96e7-3.13e7, ten times its "
         "initial value, which no other row shows: most likely a misprint of e6. It is shown as "
         "printed, so the 13 % reading marks it † although the paper does not star it."),
        ("results.md", "What agrees and what differs, and why",
         "**The probabilistic optimum**: the paper reports it above the deterministic one, "
         "which a treatment of uncertainty that keeps the constraints satisfied cannot give; "
         "the paper does not state its probabilistic formulation."),
    ),
    "example2": (
        ("example2.md", "The calibrated dimension: the structural depth",
         "**The wing is a reconstruction**: the paper's Figure 2 (the idealization) is "
         "missing, so the planform and layout are chosen, with one calibrated dimension (the "
         "structural depth, matched to the geometric mean of Table 4's two initial "
         "frequencies); our torsion-like mode is the third, the paper's the second, so the "
         "designs and flutter sensitivities differ."),
        ("loads.md", "Our initial-design stresses beside the paper",
         "**Landing, taxiing and gust stresses** are far below Table 4's: the paper gives "
         "neither the runway nor the taxi speed, the landing stress is not converged in the "
         "modes (the gear load acts at one point of the FE wing), and Table 3's 5 ft/s gust is "
         "a 0.075 g increment on this wing. The stress constraints the paper stars are slack "
         "in ours."),
        ("example2.md", "Table 4's initial design: our values beside the paper's",
         "**Root angle of attack**: about half Table 4's; reading Table 3's planform area as "
         "that of both wings would reproduce it but not the tip deflection, so the half-wing "
         "reading is kept."),
        ("example2.md", "Mesh convergence of Example 2 (Table 4's initial design)",
         "**Steady stress**: its maximum sits at the clamped root's trailing-edge corner, "
         "where the plane-stress field is singular, so it depends on the mesh."),
        ("example2.md", "Table 4's optimum design in our model",
         "**Flutter Mach number**: the paper prints it only at its optimum; our model gives "
         "the paper's optimum design a far lower one, because its thinned outer skins lower "
         "our first two frequencies and bring them together."),
        ("results.md", "Example 2: the finite-element transport wing (Table 4)",
         "**Lean settings**: one analysis with its load cases costs about 0.1 s, so the "
         "studies run with few Monte Carlo samples, `sensitivity` interval bounds and an "
         "iteration limit, at which a study may stop before it converges."),
    ),
}


def _anchor(heading: str) -> str:
    """The anchor GitHub gives a Markdown heading."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def doc_link(doc: str, section: str, out: str | Path) -> str:
    """A Markdown reference to a section of ``docs/doc`` as seen from the folder ``out``.

    A link relative to ``out`` where ``out`` lies inside the source checkout that holds the
    page (the usual ``results/exampleN``), otherwise the page's path from the repository root
    in code style, so that the reference never names a machine's absolute path.
    """
    page = _ROOT / "docs" / doc
    target = Path(out).resolve()
    where = f"`docs/{doc}`, \"{section}\""
    if page.is_file() and target.is_relative_to(_ROOT):
        rel = Path(os.path.relpath(page, target)).as_posix()
        return f"[docs/{doc}, \"{section}\"]({rel}#{_anchor(section)})"
    return where


def _side(row: pd.Series) -> str:
    name = str(row["constraint"])
    for side in ("lower", "upper"):
        if name.endswith(f"_{side}"):
            return f"{row['label']} ({side} bound)"
    return str(row["label"])


def why_numbers_differ(problem: Problem, table: pd.DataFrame,
                       results: Mapping[str, StudyResult], out: str | Path,
                       table_name: str = "table") -> str:
    """The section "Why the numbers differ" of ``comparison.md``.

    Lines computed from ``table`` (:func:`fuzzywing.report.comparison_table`) and ``results``:
    the active constraints of each optimum and the paper's stars, our dynamic stresses at the
    initial design as a fraction of the paper's, the order of the three optima and any study
    that stopped before converging; then the known reasons of the built-in example, each linked
    to the page of ``docs/`` that traces it (``out``: the folder the links start from).
    """
    lines = ["## Why the numbers differ", ""]
    active = []
    for case in results:
        rows = table[(table["case"] == case) & table["active"]]
        active.append(f"{case}: " + (", ".join(_side(r) for _, r in rows.iterrows())
                                     or "none"))
    starred = table[table["paper_star"]]
    active.append("the paper's stars: " + (", ".join(starred["label"]) or "none"))
    lines.append("- **Active at the optimum**: " + "; ".join(active) + ".")
    init = table[table["case"] == "initial"].set_index("quantity")
    paper = table[table["case"] == "paper_initial"].set_index("quantity")
    ratios = [(str(init.at[q, "label"]).lower(), init.at[q, "value"] / paper.at[q, "value"])
              for q in ("stress_taxi", "stress_landing", "stress_gust")
              if q in init.index and q in paper.index]
    if ratios:
        lines.append("- **Dynamic stresses at the initial design**: ours are "
                     + ", ".join(f"{100 * r:.2g} % ({what})" for what, r in ratios)
                     + f" of {table_name}'s (midpoints).")
    if {"deterministic", "probabilistic", "interval"} <= set(results):
        values = table[table["quantity"] == "flutter_mach"].set_index("case")
        det, prob = values.at["deterministic", "value"], values.at["probabilistic", "value"]
        worst = values.at["interval", "lo"]
        if worst <= prob <= det:
            lines.append(
                f"- **The three optima order as their margins suggest**: the interval study's "
                f"worst case {worst:.4g} <= the probabilistic mean {prob:.4g} <= the "
                f"deterministic optimum {det:.4g}; guarding against uncertainty costs flutter "
                f"margin ({doc_link('results.md', 'What agrees and what differs, and why', out)}"
                f").")
        else:
            lines.append(f"- **The three optima do not order as their margins suggest** "
                         f"(interval worst case {worst:.4g}, probabilistic mean {prob:.4g}, "
                         f"deterministic {det:.4g}): see the convergence below.")
    for case, res in results.items():
        if not res.success:
            lines.append(f"- **The {case} study stopped before converging** after {res.nit} "
                         f"iterations ({res.message.rstrip('.')}).")
        if not res.feasible:
            lines.append(f"- **The {case} optimum is not feasible** by its final check.")
    for doc, section, text in _REASONS.get(problem.name, ()):
        lines.append(f"- {text} ({doc_link(doc, section, out)})")
    return "\n".join(lines) + "\n"


def dense_scan_check(problem: Problem, x: np.ndarray) -> dict[str, Any]:
    """The optimum's flutter Mach number at nominal data by a 900-point eigenvalue scan.

    An independent re-check of the search that the optimizer used (another method: the
    eigenvalues on a dense grid refined by Brent's method, no Routh count or Hurwitz margins);
    ``x`` [SI] is the design (for a box, its midpoint).
    """
    from fuzzywing.analysis.flutter import flutter_mach_by_scan, flutter_system
    from fuzzywing.kernel import analysis_context

    xs = np.asarray(x, float).reshape(1, -1)
    ctx = analysis_context(problem, xs)
    opts = problem.options
    scan = flutter_mach_by_scan(flutter_system(ctx), mach_min=opts["flutter_mach_min"],
                                mach_max=opts["flutter_mach_max"], points=900)[0]
    search = fuzzywing.analyze(problem, xs, analyses=("flutter",))["flutter_mach"][0]
    return {"design": "nominal data at the design (a box's midpoint)", "points": 900,
            "dense_scan": float(scan), "search": float(search),
            "relative_difference": float(abs(search - scan) / scan)}
