"""The V-g and V-f pictures of a flutter summary."""

from __future__ import annotations

import io
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fuzzywing.analysis.flutter_table.summary import _TWO_PI, FlutterSummary
from fuzzywing.exceptions import FuzzyWingError
from fuzzywing.io import atomic_write_bytes

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["plot_vg"]


def plot_vg(summary: FlutterSummary, directory: str | Path, *,
            title: str | None = None) -> list[Path]:
    """Write the V-g and V-f pictures ``vg.png`` and ``vf.png`` into ``directory``.

    V-g: damping ``g`` [-] against Mach number [-], with the line ``g = 0``; V-f: frequency
    [Hz] against Mach number. One colour per mode (legend with its natural frequency
    [Hz]); the flutter point is marked on both (marker on the critical branch, dotted
    vertical line at ``M_F``, annotation). The ``g`` axis shows at most ``-1 <= g <= 1``,
    Nastran's usual window, so that a branch becoming nearly real does not flatten the others.
    Each file is written to a temporary file of ``directory`` first and moved into place.

    Parameters
    ----------
    summary : FlutterSummary
        The result of :func:`flutter_summary`.
    directory : str or pathlib.Path
        Output directory (created if missing).
    title : str, optional
        Prefix of the titles (e.g. the problem name).

    Returns
    -------
    list of pathlib.Path
        ``[directory / "vg.png", directory / "vf.png"]``.

    Raises
    ------
    FuzzyWingError
        If matplotlib is not installed.

    """
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as exc:  # pragma: no cover - matplotlib is in the plot and test extras
        raise FuzzyWingError("flutter plots need matplotlib (pip install "
                             "'fuzzywing[plot]')") from exc
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    prefix = f"{title}: " if title else ""
    paths = []
    for name, quantity in (("vg.png", "damping"), ("vf.png", "frequency")):
        # a Figure with its own Agg canvas: no pyplot state, no global backend switch
        fig = Figure(figsize=(8.0, 5.5), constrained_layout=True)
        FigureCanvasAgg(fig)
        _draw(fig, summary, quantity, prefix)
        path = out / name
        _save_atomic(fig, path)
        paths.append(path)
    return paths


def _draw(fig: Figure, summary: FlutterSummary, quantity: str, prefix: str) -> None:
    ax = fig.add_subplot()
    colours = [f"C{j % 10}" for j in range(summary.n_modes)]
    if quantity == "damping":
        values = summary.damping
        ax.axhline(0.0, color="k", linewidth=0.8)
        ax.set_ylabel("damping g = 2 Re(p) / |Im(p)| [-]")
        ax.set_title(f"{prefix}V-g: damping of each mode against Mach number")
    else:
        values = summary.frequency / _TWO_PI
        ax.set_ylabel("frequency |Im(p)| / 2 pi [Hz]")
        ax.set_title(f"{prefix}V-f: frequency of each mode against Mach number")
    for j in range(summary.n_modes):
        f0 = float(summary.natural_frequency[j]) / _TWO_PI
        ax.plot(summary.mach, values[:, j], color=colours[j],
                label=f"mode {j + 1} (f0 = {f0:#.4g} Hz)")
    if quantity == "damping":
        finite = values[np.isfinite(values)]
        if finite.size:
            top = min(max(float(finite.max()), 0.0), 1.0)
            bottom = max(min(float(finite.min()), 0.0), -1.0)
            pad = 0.05 * (top - bottom or 1.0)
            ax.set_ylim(bottom - pad, top + pad)
    ax.set_xlabel("Mach number M [-]")
    ax.set_xlim(float(summary.mach[0]), float(summary.mach[-1]))
    ax.grid(True, alpha=0.3)
    if summary.found and summary.critical_mode >= 0:
        mf, j = summary.flutter_mach, summary.critical_mode
        yf = float(values[summary.flutter_index, j])
        ax.axvline(mf, color="0.3", linestyle=":", linewidth=1.2)
        ax.plot([mf], [yf], marker="o", markersize=9, markerfacecolor="none",
                markeredgecolor="k", markeredgewidth=1.6, linestyle="none",
                label=f"flutter, mode {j + 1}")
        wf = summary.flutter_frequency
        ax.annotate(f"flutter: M_F = {mf:.4g}\nf_F = {wf / _TWO_PI:.4g} Hz "
                    f"({wf:.4g} rad/s)", xy=(mf, yf), xytext=(-12, 24),
                    textcoords="offset points", ha="right", fontsize="small",
                    bbox={"boxstyle": "round", "fc": "white", "ec": "0.6"},
                    arrowprops={"arrowstyle": "->", "color": "0.3"})
    else:
        lo, hi = summary.search_range
        note = f"already unstable at Mach {lo:g}, the start of the search (range {lo:g} to " \
            f"{hi:g})" if summary.unstable_at_start else \
            f"no flutter found for Mach {lo:g} to {hi:g}"
        ax.text(0.02, 0.04, note, transform=ax.transAxes, fontsize="small")
    ax.legend(loc="best", fontsize="small")


def _save_atomic(fig: Figure, path: Path) -> None:
    """Save ``fig`` as PNG at ``path`` atomically (:func:`fuzzywing.io.atomic_write_bytes`)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    atomic_write_bytes(path, buf.getvalue())
