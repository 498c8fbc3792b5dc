"""``fuzzywing optimize PROBLEM --mode ...``: one study (deterministic, interval, probabilistic)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from fuzzywing.io import atomic_write_json, atomic_write_text, prepare_output_dir, to_jsonable
from fuzzywing.problem import load_problem
from fuzzywing.study.options import StudyOptions

MODES = ("deterministic", "interval", "probabilistic")


def add_study_arguments(p: argparse.ArgumentParser) -> None:
    """Options shared by ``optimize`` and ``sweep``."""
    p.add_argument("--method", default="sqp", choices=("sqp", "penalty", "slsqp"),
                   help="optimizer (default sqp)")
    p.add_argument("--qp-solver", default="osqp",
                   help="QP back-end of the SQP method: osqp (default), clarabel, ...")
    p.add_argument("--propagation", default="vertex",
                   help="interval propagation method of the interval study (default vertex, "
                        "the paper's combinatorial approach; also sensitivity, auto, ...)")
    p.add_argument("--uncertain", default="listed",
                   help="uncertain parameters: listed (default: [uncertainty.quantities] of the "
                        "file), all, none, or comma-separated dotted keys")
    p.add_argument("--maxiter", type=int, default=60, help="optimizer iteration limit")
    p.add_argument("--seed", type=int, default=StudyOptions().seed, help="random seed")
    p.add_argument("--recheck-samples", type=int, default=StudyOptions().recheck_samples,
                   help="size of the independent sample that checks the optimum "
                        "(default 10000)")
    p.add_argument("--workers", type=int, default=1,
                   help="worker processes for the large kernel batches: Monte Carlo samples, "
                        "interval vertices, re-checks (default 1)")


def study_options(args: argparse.Namespace, **more: Any) -> StudyOptions:
    """StudyOptions from parsed arguments."""
    uncertain: str | tuple[str, ...] = args.uncertain
    if uncertain not in ("listed", "all", "none"):
        uncertain = tuple(k.strip() for k in str(uncertain).split(",") if k.strip())
    return StudyOptions(method=args.method, qp_solver=args.qp_solver,
                        propagation=args.propagation, uncertain=uncertain,
                        maxiter=args.maxiter, seed=args.seed,
                        recheck_samples=args.recheck_samples, workers=args.workers, **more)


def register(sub: Any) -> None:
    """Add the ``optimize`` subcommand."""
    p = sub.add_parser(
        "optimize", help="maximize the flutter Mach number (deterministic, interval or "
                         "probabilistic treatment of the data)",
        description="Maximize the flutter Mach number subject to the constraints of Eqs. "
                    "(1)-(7). deterministic: nominal data; interval: the worst case over the "
                    "alpha-cut box of the fuzzy data; probabilistic: the mean flutter Mach "
                    "number with chance constraints P(g <= 0) >= R by Monte Carlo.")
    p.add_argument("problem", help="built-in problem name or problem-file path")
    p.add_argument("--mode", default="deterministic", choices=MODES)
    p.add_argument("--alpha", type=float, default=0.0,
                   help="alpha level of the interval study (0 = widest, 1 = crisp)")
    p.add_argument("--samples", type=int, default=128,
                   help="Monte Carlo samples inside the probabilistic optimizer")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.add_argument("--out", type=Path, help="folder for result.json and history.csv")
    add_study_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the study and report it."""
    from fuzzywing.study import optimize_deterministic
    from fuzzywing.study.interval import optimize_interval
    from fuzzywing.study.probabilistic import optimize_probabilistic

    problem = load_problem(args.problem)
    opts = study_options(args, alpha=args.alpha, n_samples=args.samples)
    if args.out is not None:
        prepare_output_dir(args.out)
    fn = {"deterministic": optimize_deterministic, "interval": optimize_interval,
          "probabilistic": optimize_probabilistic}[args.mode]
    result = fn(problem, opts)
    summary = result.summary()
    if args.out is not None:
        atomic_write_json(args.out / "result.json", summary)
        atomic_write_text(args.out / "history.csv", result.history.to_csv(index=False))
    if args.json:
        print(json.dumps(to_jsonable(summary), indent=2))
        return 0 if result.feasible else 1
    print(f"{problem.name}: {args.mode} optimum ({opts.method}"
          f"{'/' + opts.qp_solver if opts.method == 'sqp' else ''}): {result.message}")
    print(f"  flutter Mach number: {summary['flutter_mach']}")
    for name, v in summary["x"].items():
        unit = problem.design.variables[problem.design.index(name)].unit
        print(f"  {name:<6} = {v} {unit}")
    for name, g in summary["constraints"].items():
        print(f"  g[{name}] = {g:+.4f}{'  (active)' if name in summary['active'] else ''}")
    print(f"  feasible: {summary['feasible']}  iterations: {summary['nit']}  analyses: "
          f"{summary['nfev']}  time: {summary['seconds']:.2f} s")
    return 0 if result.feasible else 1
