"""Run the deterministic, probabilistic and interval studies of one example side by side.

    python scripts/compare_methods.py --example 1 --out results/example1 [--quick]

Writes ``DIR/comparison.md`` and ``DIR/comparison.csv`` (rows as in the paper's Tables 2 and 4:
design variables, behaviour constraints, flutter Mach number; columns: initial design, bounds,
each study's optimum, the paper's printed optimum and the deviation from it; active constraints
starred), ``DIR/convergence.png`` (flutter Mach number against iteration, the paper's Figure 3)
and ``DIR/summary.json`` (per study: design, flutter Mach number, constraints, feasibility,
iterations, analyses, seconds; plus versions, seeds and options). ``--quick`` runs reduced
settings for smoke tests.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
import scipy

import fuzzywing
from fuzzywing.io import atomic_write_json, atomic_write_text
from fuzzywing.report import comparison_table, plot_convergence, to_markdown
from fuzzywing.study import StudyOptions, optimize_deterministic
from fuzzywing.study.interval import optimize_interval
from fuzzywing.study.parallel import MIN_PIECE, worker_pool
from fuzzywing.study.probabilistic import optimize_probabilistic

#: Settings per example: full and quick. One Example 2 analysis with its load cases costs about
#: 0.1 s against Example 1's few milliseconds per sample in a batch, so its Monte Carlo and
#: interval settings are leaner (docs/results.md): the sensitivity method's check of the
#: gradient signs (9 evaluations per chosen vertex) is left to the final box.
SETTINGS = {
    ("1", False): dict(n_samples=128, recheck_samples=10_000, propagation="vertex", maxiter=60),
    ("1", True): dict(n_samples=16, recheck_samples=500, propagation="vertex", maxiter=8),
    ("2", False): dict(n_samples=16, recheck_samples=500, propagation="sensitivity",
                       propagation_options={"check": False}, maxiter=20),
    ("2", True): dict(n_samples=4, recheck_samples=20, propagation="sensitivity",
                      propagation_options={"check": False}, maxiter=2, uncertain="none"),
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--example", choices=("1", "2"), required=True)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--quick", action="store_true", help="reduced settings (smoke test)")
    parser.add_argument("--method", default="sqp", choices=("sqp", "penalty", "slsqp"))
    parser.add_argument("--qp-solver", default="osqp")
    parser.add_argument("--seed", type=int, default=StudyOptions().seed)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="worker processes for the large kernel batches (default: one per "
                             "core; results agree to rounding whatever the count)")
    args = parser.parse_args(argv)

    problem = fuzzywing.load_problem(f"example{args.example}")
    opts = StudyOptions(method=args.method, qp_solver=args.qp_solver, seed=args.seed,
                        workers=args.workers, **SETTINGS[(args.example, args.quick)])
    t0 = time.perf_counter()
    # one pool for the three studies; an Example 2 analysis (~0.1 s) is worth a worker even for
    # one sample, Example 1's (a few ms) only in pieces of MIN_PIECE samples
    min_piece = 1 if args.example == "2" else MIN_PIECE
    with worker_pool(opts.workers, min_piece) as workers:
        results = {
            "deterministic": optimize_deterministic(problem, opts, workers=workers),
            "probabilistic": optimize_probabilistic(problem, opts, workers=workers),
            "interval": optimize_interval(problem, opts, workers=workers),
        }
    table = comparison_table(problem, results)
    args.out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(args.out / "comparison.csv", table.to_csv(index=False))
    header = (f"# {problem.title}: three treatments of the data\n\n"
              f"Optimizer {opts.method}"
              f"{' (' + opts.qp_solver + ')' if opts.method == 'sqp' else ''}; interval study "
              f"at alpha = {opts.alpha:g} by the {opts.propagation!r} method; probabilistic "
              f"study with {opts.n_samples} samples (common random numbers), reliability "
              f"{problem.reliability:g}. Values in the paper's units; * marks an active "
              f"constraint; the deviation compares the deterministic optimum with the paper's "
              f"(midpoints).\n\n")
    atomic_write_text(args.out / "comparison.md", header + to_markdown(table))
    plot_convergence(results, args.out / "convergence.png",
                     title=f"Example {args.example}: flutter Mach number by iteration")
    methods = {}
    for name, res in results.items():
        s = res.summary()
        methods[name] = {k: s[k] for k in ("x", "flutter_mach", "constraints", "feasible",
                                           "nit", "nfev", "seconds", "success", "message",
                                           "active", "check")}
    for name, res in results.items():
        methods[name]["check"] = {**(methods[name]["check"] or {}),
                                  "flutter_dense_scan": dense_scan_check(problem, res.x)}
    summary = {
        "example": int(args.example), "problem": problem.name, "quick": args.quick,
        "methods": methods, "seconds": round(time.perf_counter() - t0, 3),
        "seed": opts.seed, "options": opts.to_dict(),
        "versions": {"fuzzywing": fuzzywing.__version__, "numpy": np.__version__,
                     "scipy": scipy.__version__, "python": platform.python_version()},
    }
    atomic_write_json(args.out / "summary.json", summary)
    print(json.dumps({k: {"flutter_mach": v["flutter_mach"], "feasible": v["feasible"],
                          "seconds": v["seconds"]} for k, v in methods.items()}, indent=2))
    return 0


def dense_scan_check(problem: fuzzywing.Problem, x: np.ndarray) -> dict[str, float]:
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


if __name__ == "__main__":
    sys.exit(main())
