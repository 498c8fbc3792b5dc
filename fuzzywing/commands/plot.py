"""``fuzzywing plot PROBLEM DIR``: PNGs of the planform (and mesh) and of the first mode shapes.

For the finite-element wing the planform picture shows the mesh, the spar and rib webs and the
skin regions; each mode picture shows the vertical displacement of the top cover (normalized to
a largest magnitude of 1) as filled contours. For other models the aerodynamic points stand in
for the mesh.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from fuzzywing.exceptions import DomainError, FuzzyWingError
from fuzzywing.io import prepare_output_dir
from fuzzywing.problem import Problem, load_problem
from fuzzywing.structure import StructuralModel, build_model

__all__ = ["plot_modes", "plot_planform", "register"]

IN = 0.0254  # [m], the paper's unit of length for Example 2 (and the axes of the pictures)


def register(sub: Any) -> None:
    """Add the ``plot`` subcommand."""
    p = sub.add_parser("plot", help="write PNGs of the planform/mesh and the first mode shapes",
                       description="Write planform.png (mesh, spars, ribs, skin regions) and "
                                   "mode_1.png ... mode_N.png (vertical displacement of the "
                                   "first N natural modes at the initial design) into DIR.")
    p.add_argument("problem", help="built-in problem name or path of a problem file")
    p.add_argument("directory", help="output directory (created if missing)")
    p.add_argument("--modes", type=int, default=4, help="number of mode shapes (default 4)")
    p.add_argument("--refinement", type=int, default=None,
                   help="mesh refinement level (finite-element model; default: the problem's)")
    p.set_defaults(func=run)


def _model(problem: Problem, refinement: int | None) -> StructuralModel:
    if refinement is not None:
        problem = dataclasses.replace(problem, options={**problem.options,
                                                        "refinement": int(refinement)})
    return build_model(problem, problem.design.x0[None], _params(problem))


def _params(problem: Problem) -> dict[str, np.ndarray]:
    return {k: np.asarray(v) for k, v in problem.nominal().items()}


def _unit(problem: Problem) -> tuple[float, str]:
    return (IN, "in") if problem.model == "fem" else (0.3048, "ft")


def plot_planform(problem: Problem, model: StructuralModel, path: Path) -> Path:
    """Draw the planform of ``model`` (mesh, webs and skin regions when it has a mesh)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    scale, unit = _unit(problem)
    fig, ax = plt.subplots(figsize=(7.5, 7.0))
    mesh = getattr(model, "mesh", None)
    if mesh is not None:
        x, y = mesh.x / scale, mesh.y / scale
        cmap = plt.get_cmap("Pastel1")
        ax.tripcolor(y, x, mesh.triangles, facecolors=mesh.tri_region.astype(float),
                     cmap=cmap, vmin=0, vmax=8, edgecolors="0.6", linewidth=0.3)
        for kind, colour, label in ((True, "tab:blue", "spar webs"),
                                    (False, "tab:red", "rib webs")):
            segs = mesh.webs[mesh.web_is_spar == kind]
            lines = np.stack([np.stack([y[segs[:, 0]], x[segs[:, 0]]], 1),
                              np.stack([y[segs[:, 1]], x[segs[:, 1]]], 1)], axis=1)
            ax.add_collection(LineCollection(list(lines), colors=colour, linewidths=1.6,
                                             label=label))
        for r in range(mesh.layout.n_regions):
            sel = mesh.tri_region == r
            cy = (mesh.y[mesh.triangles[sel]].mean() / scale)
            cx = (mesh.x[mesh.triangles[sel]].mean() / scale)
            ax.text(cy, cx, f"skin x{r + 1}", ha="center", va="center", fontsize=9)
        lay = mesh.layout
        ye = lay.engine_span_fraction * lay.planform.semispan
        xe = lay.planform.x_le(ye) + lay.engine_chord_fraction * lay.planform.chord(ye)
        ax.plot([ye / scale], [xe / scale], "k^", ms=8, label="engines")
        n = mesh.n_elements
        ax.set_title(f"{problem.name}: {n['triangles']} triangles, {n['shear_panels']} shear "
                     f"panels, {n['caps'] + n['posts']} bars, {model.n_dof} DOFs")
        ax.legend(loc="lower left", fontsize=8)
    else:
        s = model.surface
        ax.scatter(s.y[0] / scale, s.x[0] / scale, s=6)
        ax.set_title(f"{problem.name}: {s.n_points} aerodynamic points, {model.n_dof} DOFs")
    ax.set_xlabel(f"span station y [{unit}]")
    ax.set_ylabel(f"chordwise x, aft [{unit}]")
    ax.invert_yaxis()  # leading edge up, as planforms are drawn
    ax.set_aspect("equal")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_modes(problem: Problem, model: StructuralModel, n: int, directory: Path) -> list[Path]:
    """Draw the first ``n`` mode shapes (vertical displacement) into ``directory``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.tri as mtri

    scale, unit = _unit(problem)
    modal = model.modes(n)
    mesh = getattr(model, "mesh", None)
    if mesh is not None:
        tri = mtri.Triangulation(mesh.y / scale, mesh.x / scale, mesh.triangles)
        w = mesh.w_rows() @ modal.shapes[0]
    else:
        s = model.surface
        tri = mtri.Triangulation(s.y[0] / scale, s.x[0] / scale)
        w = model.point_displacement(modal.shapes)[0][0]
    out = []
    for k in range(n):
        wk = w[:, k] / np.abs(w[:, k]).max()
        wk = wk * np.sign(wk[np.argmax(np.abs(wk))])
        fig, ax = plt.subplots(figsize=(7.0, 6.5))
        cs = ax.tricontourf(tri, wk, levels=np.linspace(-1, 1, 21), cmap="RdBu_r")
        ax.tricontour(tri, wk, levels=[0.0], colors="k", linewidths=1.0)
        fig.colorbar(cs, ax=ax, label="w / max|w|")
        om = float(modal.omega[0, k])
        ax.set_title(f"{problem.name} mode {k + 1}: omega = {om:.4g} rad/s "
                     f"({om / (2 * np.pi):.4g} Hz); black: nodal line")
        ax.set_xlabel(f"span station y [{unit}]")
        ax.set_ylabel(f"chordwise x, aft [{unit}]")
        ax.invert_yaxis()
        ax.set_aspect("equal")
        fig.tight_layout()
        path = directory / f"mode_{k + 1}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        out.append(path)
    return out


def run(args: argparse.Namespace) -> int:
    """Run ``fuzzywing plot``."""
    if args.modes < 1:
        raise DomainError(f"--modes must be >= 1, found {args.modes}", quantity="modes")
    try:
        import matplotlib  # noqa: F401
    except ImportError as exc:  # pragma: no cover - matplotlib is in the test extra
        raise FuzzyWingError("fuzzywing plot needs matplotlib (pip install "
                             "'fuzzywing[plot]')") from exc
    problem = load_problem(args.problem)
    directory = prepare_output_dir(args.directory, "output directory")
    model = _model(problem, args.refinement)
    paths = [plot_planform(problem, model, directory / "planform.png")]
    paths += plot_modes(problem, model, args.modes, directory)
    for p in paths:
        print(p)
    return 0
