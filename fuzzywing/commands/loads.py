"""``fuzzywing loads PROBLEM [--plot DIR]``: the landing, taxiing and gust stresses of a design.

Prints the three dynamic stresses of Eqs. (5)-(7) (with the gust's discrete and power-spectral
components) in the paper's units, beside their limits and the paper's printed values; with
``--plot DIR`` it writes PNG time histories (tire force, wing stress, tip deflection) of each
load case for a person to look at.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from fuzzywing.analysis.gust import GustCase
from fuzzywing.analysis.landing import LandingCase
from fuzzywing.analysis.taxiing import TaxiCase
from fuzzywing.commands.analyze import add_design_arguments, parse_design
from fuzzywing.exceptions import DomainError
from fuzzywing.io import prepare_output_dir
from fuzzywing.kernel import analyze
from fuzzywing.problem import Problem, load_problem
from fuzzywing.units import from_si, parse_quantity, to_si

__all__ = ["LoadCases", "compute_load_cases", "format_loads", "register", "run", "write_plots"]


def register(sub: Any) -> None:
    """Add the ``loads`` subcommand."""
    p = sub.add_parser("loads", help="landing, taxiing and gust stresses of a design",
                       description="Run the three dynamic load cases (landing impact, taxiing "
                                   "over the runway profile, discrete and power-spectral gust) "
                                   "for one design and print the stresses in the paper's units.")
    p.add_argument("problem", help="built-in problem name or path of a problem file")
    add_design_arguments(p)
    p.add_argument("--plot", metavar="DIR", default=None,
                   help="write PNG time histories (landing.png, taxiing.png, gust.png) to DIR")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=run)


class LoadCases:
    """The three load cases of one design, with the problem's display units."""

    def __init__(self, problem: Problem, landing: LandingCase, taxi: TaxiCase,
                 gust: GustCase) -> None:
        self.problem = problem
        self.landing = landing
        self.taxi = taxi
        self.gust = gust

    def stresses(self) -> dict[str, float]:
        """Stresses [Pa] by response name (sample 0)."""
        g = self.gust
        return {
            "stress_landing": float(self.landing.result.max_stress[0]),
            "stress_taxi": float(self.taxi.result.max_stress[0]),
            "stress_gust": float(max(g.discrete.max_stress[0], g.psd.design_stress[0])),
            "stress_gust_discrete": float(g.discrete.max_stress[0]),
            "stress_gust_psd": float(g.psd.design_stress[0]),
        }

    def unit(self, kind: str) -> str:
        """Return the paper's unit of ``kind`` ("stress", "force", "length")."""
        key = {"stress": "limits.stress_landing", "force": "landing.unsprung_weight",
               "length": "landing.gear_station"}[kind]
        return self.problem.params[key].unit or {"stress": "Pa", "force": "N", "length": "m"}[kind]


def _design(problem: Problem, text: str | None, outside_bounds: bool = False) -> np.ndarray:
    x = problem.design.x0.copy()
    for name, value in parse_design(problem, text, outside_bounds).items():
        x[problem.design.index(name)] = value
    return x


def _velocity_unit(length_unit: str) -> str:
    return f"{length_unit}/s" if length_unit in ("ft", "in", "m") else "m/s"


def compute_load_cases(problem: Problem, x: np.ndarray | None = None) -> LoadCases:
    """Run landing, taxiing and gust for one design ``x`` [SI] (default: the initial design).

    The kernel's own analyses (:func:`fuzzywing.analyze` with ``keep``), their cases with the
    time histories.
    """
    xs = problem.design.x0 if x is None else np.asarray(x, float)
    if xs.shape != (len(problem.design),) or not np.all(np.isfinite(xs)):
        raise DomainError(f"x must be {len(problem.design)} finite numbers", quantity="x")
    cases = ("landing", "taxiing", "gust")
    objects = analyze(problem, xs, analyses=cases, keep=cases).objects
    return LoadCases(problem, objects["landing"], objects["taxiing"], objects["gust"])


def format_loads(cases: LoadCases) -> str:
    """Return the table printed by ``fuzzywing loads``."""
    prob = cases.problem
    su = cases.unit("stress")
    lines = [f"{prob.name}: dynamic load cases ({prob.title})",
             f"{'response':<22} {'value':>12} {'limit':>12} {'paper initial':>26}  unit",
             "-" * 82]
    for name, value in cases.stresses().items():
        base = name if name in ("stress_landing", "stress_taxi", "stress_gust") else None
        limit = f"{float(from_si(prob.value(f'limits.{base}'), su)):.4g}" \
            if base and f"limits.{base}" in prob.params else ""
        ref = prob.paper.initial.get(name)
        paper = f"[{ref[0]:.4g}, {ref[1]:.4g}]" if ref else ""
        lines.append(f"{name:<22} {float(from_si(value, su)):>12.4g} {limit:>12} {paper:>26}  {su}")
    land, taxi, gust = cases.landing.result, cases.taxi.result, cases.gust
    fu, lu = cases.unit("force"), cases.unit("length")
    vu = _velocity_unit(lu)
    a_bar = float(from_si(gust.psd.a_bar[0] * to_si(parse_quantity(f"1 {vu}")), su))
    lines += ["",
              f"landing: max tire force {float(from_si(land.max_tire_force[0], fu)):.4g} {fu}, "
              f"max tire deflection {float(from_si(land.max_tire_deflection[0], lu)):.4g} {lu}",
              f"taxiing: {taxi.message}; oleos locked and tires on the ground: "
              f"{bool(taxi.locked[0])}; {taxi.t.size - 1} steps of "
              f"{taxi.t[1] - taxi.t[0]:g} s",
              f"gust: Mach {gust.mach[0]:.3f}, mean aerodynamic chord "
              f"{float(from_si(gust.chord[0], lu)):.4g} {lu}, "
              f"A_bar {a_bar:.4g} {su} per {vu} of RMS gust velocity"]
    return "\n".join(lines)


def write_plots(cases: LoadCases, folder: str | Path) -> list[Path]:
    """Write ``landing.png``, ``taxiing.png`` and ``gust.png`` to ``folder``; return the paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    su, fu, lu = cases.unit("stress"), cases.unit("force"), cases.unit("length")
    name = cases.problem.name
    paths = []

    def figure(title: str, t: np.ndarray, top: list[tuple[Any, str]], top_label: str,
               stress: np.ndarray, tip: np.ndarray, file: str,
               extra: tuple[Any, Any, str] | None = None) -> None:
        fig, axes = plt.subplots(3, 1, figsize=(8.0, 8.5), sharex=True, constrained_layout=True)
        for series, label in top:
            axes[0].plot(t, series, label=label)
        axes[0].set_ylabel(top_label)
        if extra is not None:  # a second quantity on the right axis (the runway)
            twin = axes[0].twinx()
            twin.plot(t, extra[0], color="0.5", linestyle="--", label=extra[2])
            twin.plot(t, extra[1], color="0.7", linestyle=":", label="runway under nose gear")
            twin.set_ylabel(f"runway elevation [{lu}]")
            twin.legend(loc="lower right", fontsize="small")
        if len(top) > 1:
            axes[0].legend(loc="upper left", fontsize="small")
        axes[1].plot(t, from_si(stress, su), color="tab:red")
        axes[1].set_ylabel(f"max principal stress\nmagnitude, wing [{su}]")
        axes[2].plot(t, from_si(tip, lu), color="tab:green")
        axes[2].set_ylabel(f"elastic tip deflection [{lu}]")
        axes[2].set_xlabel("time [s]")
        for ax in axes:
            ax.grid(True, alpha=0.3)
        fig.suptitle(f"{name}: {title}")
        path = out / file
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)

    land = cases.landing.result
    figure("landing impact", land.t[0], [(from_si(land.tire_force[0], fu), "tire")],
           f"tire force [{fu}]", land.stress[0], cases.landing.tip_deflection[0], "landing.png")
    taxi = cases.taxi.result
    # compute_load_cases keeps the histories
    assert taxi.stress is not None and taxi.tire_force is not None and taxi.runway is not None
    assert cases.taxi.tip_deflection is not None
    static = taxi.tire_force[0, :, 0]
    figure(f"taxiing ({cases.problem.options['runway_profile']} runway)",
           taxi.t, [(from_si(taxi.tire_force[0, 0] - static[0], fu),
                     f"main gear (static {float(from_si(static[0], fu)):.5g} {fu})"),
                    (from_si(taxi.tire_force[0, 1] - static[1], fu),
                     f"nose gear, half (static {float(from_si(static[1], fu)):.5g} {fu})")],
           f"tire force change [{fu}]", taxi.stress[0], cases.taxi.tip_deflection[0],
           "taxiing.png", extra=(from_si(taxi.runway[0, 0], lu), from_si(taxi.runway[0, 1], lu),
                                 "runway under main gear"))
    disc = cases.gust.discrete
    # compute_load_cases keeps the histories
    assert disc.stress is not None and cases.gust.tip_deflection is not None
    vu = _velocity_unit(lu)
    figure("discrete 1-cosine gust", disc.t[0], [(from_si(disc.gust_velocity[0], vu), "gust")],
           f"gust velocity [{vu}]", disc.stress[0], cases.gust.tip_deflection[0], "gust.png")
    return paths


def run(args: argparse.Namespace) -> int:
    """Load the problem, run the load cases, print them and write the plots."""
    prob = load_problem(args.problem)
    x = _design(prob, args.x, args.outside_bounds)
    if args.plot:
        prepare_output_dir(args.plot, "--plot")
    cases = compute_load_cases(prob, x)
    if args.json:
        su = cases.unit("stress")
        print(json.dumps({"problem": prob.name, "unit": su,
                          "stresses": {k: float(from_si(v, su))
                                       for k, v in cases.stresses().items()}}, indent=2))
    else:
        print(format_loads(cases))
    if args.plot:
        for path in write_plots(cases, args.plot):
            if not args.json:
                print(f"wrote {path}")
    return 0
