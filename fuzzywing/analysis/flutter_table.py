r"""The flutter summary of one design: V-g and V-f tables in the convention of Nastran SOL 145.

A flutter engineer reads the per-mode blocks of MSC Nastran's flutter summary first: for each
mode branch, the damping ``g`` and the frequency against the flight condition (here the Mach
number at the fixed air data of ``[flight]``). This module builds the same picture from the
piston-theory aeroelastic system of :mod:`fuzzywing.analysis.flutter`:

* the eigenvalues ``p`` of the state matrix ``A(M)`` on a Mach grid, ordered by branch with
  :func:`~fuzzywing.analysis.flutter.track_modes` (eigenvector correlation), branch ``j``
  starting at the in-vacuo mode ``j``;
* the damping ``g = 2 Re(p) / |Im(p)|`` (Nastran's: ``p = omega (g / 2 +- i)``, so ``g`` is
  twice the damping ratio for light damping) and the frequency ``|Im(p)|``;
* the flutter point of :func:`~fuzzywing.analysis.flutter.find_flutter`, inserted exactly into
  the grid, and the branch that crosses there (the critical mode).

:func:`flutter_summary` computes it, :func:`format_flutter_table` prints it and
:func:`plot_vg` draws the V-g and V-f pictures. Mode and branch numbers are 0-based in the
data (:class:`FlutterSummary`, its frame and dict) and 1-based in text and plots, as Nastran
prints them.
"""

from __future__ import annotations

import io
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from fuzzywing.analysis.flutter import (
    FOUND,
    UNSTABLE_AT_START,
    FlutterResult,
    find_flutter,
    flutter_search_options,
    flutter_system,
    track_modes,
)
from fuzzywing.exceptions import DomainError, FuzzyWingError
from fuzzywing.io import atomic_write_bytes
from fuzzywing.kernel import analysis_context
from fuzzywing.problem import Problem

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.figure import Figure

__all__ = [
    "FREQUENCY_MATCH",
    "TABLE_MACH_STEP",
    "TABLE_OVERSHOOT",
    "TABLE_ROW_STEP",
    "FlutterSummary",
    "flutter_summary",
    "format_flutter_table",
    "plot_vg",
]

#: Largest Mach step of the default grid [-]: fine enough that the eye follows each branch
#: and that MAC tracking does not jump between close branches.
TABLE_MACH_STEP = 0.05

#: The default grid ends at this multiple of the flutter Mach number, to show the branch past
#: the crossing (capped at ``flutter_mach_max``).
TABLE_OVERSHOOT = 1.25

#: Mach spacing of the rows printed by :func:`format_flutter_table` [-].
TABLE_ROW_STEP = 0.5

#: Relative distance of ``|Im p|`` from the flutter frequency within which a branch counts as
#: the crossing one (see :func:`flutter_summary`).
FREQUENCY_MATCH = 0.02

_TWO_PI = 2.0 * math.pi  # rad per cycle: frequencies in Hz are those in rad/s over 2 pi


@dataclass(frozen=True)
class FlutterSummary:
    """V-g / V-f data of one design along a Mach sweep, with its flutter point.

    Attributes
    ----------
    mach : numpy.ndarray, shape (G,)
        Mach grid [-], ascending; holds the flutter Mach number when one was found.
    eigenvalues : numpy.ndarray of complex, shape (G, n)
        Eigenvalues ``p`` of the state matrix [1/s], one column per tracked branch; branch
        ``j`` starts at in-vacuo mode ``j`` at ``mach[0]`` (upper half plane, ``Im p > 0``).
    damping : numpy.ndarray, shape (G, n)
        Damping ``g = 2 Re(p) / |Im(p)|`` [-] (Nastran's convention); NaN where ``Im p = 0``.
    frequency : numpy.ndarray, shape (G, n)
        Frequency ``|Im(p)|`` [rad/s].
    natural_frequency : numpy.ndarray, shape (n,)
        In-vacuo natural frequencies of the retained modes [rad/s].
    flutter : FlutterResult
        The flutter search's result (a batch of one).
    critical_mode : int
        0-based branch that loses stability at the flutter point; -1 if none was found.
    search_range : tuple of float
        ``(flutter_mach_min, flutter_mach_max)`` of the search [-].

    """

    mach: np.ndarray
    eigenvalues: np.ndarray
    damping: np.ndarray
    frequency: np.ndarray
    natural_frequency: np.ndarray
    flutter: FlutterResult
    critical_mode: int
    search_range: tuple[float, float] = (math.nan, math.nan)

    @property
    def n_modes(self) -> int:
        """Number of tracked branches ``n``."""
        return int(self.eigenvalues.shape[1])

    @property
    def found(self) -> bool:
        """Whether the search found a loss of stability inside its range (after its start)."""
        return int(self.flutter.status[0]) == FOUND

    @property
    def unstable_at_start(self) -> bool:
        """Whether the search found the system unstable at the start of its range."""
        return int(self.flutter.status[0]) == UNSTABLE_AT_START

    @property
    def flutter_mach(self) -> float:
        """Flutter Mach number ``M_F`` [-]; NaN when none was found."""
        return float(self.flutter.mach[0]) if self.found else math.nan

    @property
    def flutter_frequency(self) -> float:
        """Flutter frequency [rad/s]; NaN when no flutter was found."""
        return float(self.flutter.frequency[0]) if self.found else math.nan

    @property
    def coalescing_modes(self) -> tuple[int, ...]:
        """The two 0-based modes of largest participation at the flutter point (or ``()``)."""
        if not self.found:
            return ()
        return tuple(int(m) for m in np.asarray(self.flutter.modes)[0] if m >= 0)

    @property
    def flutter_index(self) -> int:
        """Row of :attr:`mach` at the flutter Mach number; -1 when none was found."""
        if not self.found:
            return -1
        return int(np.argmin(np.abs(self.mach - self.flutter_mach)))

    def to_frame(self) -> pd.DataFrame:
        """Return the sweep in long form, one row per (mode, Mach number).

        Returns
        -------
        pandas.DataFrame
            Columns ``mode`` (0-based branch), ``mach`` [-], ``damping_g`` [-],
            ``frequency_hz`` [Hz], ``frequency_rad_s`` [rad/s], ``real`` and ``imag``
            (``Re p``, ``Im p`` [1/s]); sorted by mode, then Mach number.

        """
        import pandas as pd

        g, n = self.eigenvalues.shape
        return pd.DataFrame({
            "mode": np.repeat(np.arange(n), g),
            "mach": np.tile(self.mach, n),
            "damping_g": self.damping.T.ravel(),
            "frequency_hz": self.frequency.T.ravel() / _TWO_PI,
            "frequency_rad_s": self.frequency.T.ravel(),
            "real": self.eigenvalues.real.T.ravel(),
            "imag": self.eigenvalues.imag.T.ravel(),
        })

    def to_dict(self) -> dict[str, Any]:
        """Return a JSON-able dict of the summary (NaN becomes ``None``; modes 0-based).

        Returns
        -------
        dict
            ``found``; ``flutter_mach`` [-]; ``flutter_frequency_rad_s`` [rad/s] and
            ``flutter_frequency_hz`` [Hz]; ``critical_mode`` and ``coalescing_modes``
            (0-based); ``search_range`` [-]; ``mach`` (G,) [-]; ``modes``: one entry per
            branch with ``mode``, ``natural_frequency_rad_s`` [rad/s],
            ``natural_frequency_hz`` [Hz] and the arrays (G,) ``damping_g`` [-],
            ``frequency_hz`` [Hz], ``frequency_rad_s`` [rad/s], ``real``, ``imag`` [1/s].

        """
        modes = []
        for j in range(self.n_modes):
            w0 = float(self.natural_frequency[j])
            modes.append({
                "mode": j,
                "natural_frequency_rad_s": _json_float(w0),
                "natural_frequency_hz": _json_float(w0 / _TWO_PI),
                "damping_g": _json_list(self.damping[:, j]),
                "frequency_hz": _json_list(self.frequency[:, j] / _TWO_PI),
                "frequency_rad_s": _json_list(self.frequency[:, j]),
                "real": _json_list(self.eigenvalues[:, j].real),
                "imag": _json_list(self.eigenvalues[:, j].imag),
            })
        return {
            "found": self.found,
            "flutter_mach": _json_float(self.flutter_mach),
            "flutter_frequency_rad_s": _json_float(self.flutter_frequency),
            "flutter_frequency_hz": _json_float(self.flutter_frequency / _TWO_PI),
            "critical_mode": int(self.critical_mode),
            "coalescing_modes": list(self.coalescing_modes),
            "search_range": [_json_float(v) for v in self.search_range],
            "mach": _json_list(self.mach),
            "modes": modes,
        }


def _json_float(value: float) -> float | None:
    v = float(value)
    return v if math.isfinite(v) else None  # JSON has no NaN


def _json_list(values: np.ndarray) -> list[float | None]:
    return [_json_float(v) for v in np.asarray(values, float)]


# -- the summary -------------------------------------------------------------------------------


def flutter_summary(problem: Problem, x: Any = None, params: Mapping[str, Any] | None = None,
                    options: Mapping[str, Any] | None = None, *,
                    mach: Any = None) -> FlutterSummary:
    """Flutter search and V-g / V-f sweep of one design.

    The structural model and the analysis context are made as in :func:`fuzzywing.analyze`;
    the aeroelastic system is that of the ``flutter`` analysis (same modes, piston order,
    air data and damping), so the flutter point agrees with ``analyze(...)["flutter_mach"]``.

    Parameters
    ----------
    problem : Problem
        A loaded problem (:func:`fuzzywing.load_problem`).
    x : array_like or Mapping[str, float], optional
        One design [SI]: (n_x,) or a mapping name -> value (missing names take their initial
        values). Default: the initial design ``problem.design.x0``.
    params : Mapping[str, float], optional
        Parameter overrides by dotted key [SI]; the others take their nominal values.
    options : Mapping[str, Any], optional
        Overrides of ``problem.options`` (e.g. ``{"flutter_modes": 6}``).
    mach : array_like, optional
        Mach grid of the sweep [-]: sorted, with the flutter Mach number inserted when it lies
        inside. Default: from ``flutter_mach_min`` in steps of :data:`TABLE_MACH_STEP` to
        :data:`TABLE_OVERSHOOT` times the flutter Mach number (at most ``flutter_mach_max``),
        or to ``flutter_mach_max`` when the search found nothing.

    Returns
    -------
    FlutterSummary
        The sweep, the search's result and the critical mode.

    Raises
    ------
    DomainError
        If ``x`` or ``params`` describe more than one design, or the grid is not finite,
        positive and of at least two distinct points.
    UnknownNameError
        For an unknown design variable or parameter.

    Notes
    -----
    The critical mode is chosen among the branches whose frequency ``|Im p|`` at the flutter
    Mach number lies within :data:`FREQUENCY_MATCH` (relative, of the flutter frequency or, for
    a divergence at zero frequency, of the lowest natural frequency) of the search's flutter
    frequency: the one whose real part is closest to zero. Where no branch matches (a search
    result in disagreement with the sweep), every branch is a candidate.

    """
    ctx = analysis_context(problem, x, params, options=options)
    if ctx.batch != 1:
        raise DomainError(f"flutter_summary analyses one design; x and params describe "
                          f"{ctx.batch}", quantity="x")
    system = flutter_system(ctx)
    search = flutter_search_options(ctx.options)
    result = find_flutter(system, **search)
    lo, hi = float(search["mach_min"]), float(search["mach_max"])
    found = int(result.status[0]) == FOUND
    mach_f = float(result.mach[0]) if found else math.nan
    grid = _default_grid(lo, hi, mach_f) if mach is None else _given_grid(mach, mach_f)

    lam = track_modes(system, grid)[:, 0, :]  # (G, n)
    freq = np.abs(lam.imag)
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(freq > 0, 2.0 * lam.real / np.where(freq > 0, freq, 1.0), np.nan)
    omega = np.asarray(system.omega[0], float)
    critical = -1
    if found:
        k = int(np.argmin(np.abs(grid - mach_f)))
        critical = _critical_branch(lam[k], float(result.frequency[0]), omega)
    return FlutterSummary(grid, lam, g, freq, omega, result, critical, (lo, hi))


def _default_grid(lo: float, limit: float, mach_f: float) -> np.ndarray:
    """``lo, lo + h, ...`` up to past the flutter point (or ``limit``), with ``M_F`` in it."""
    hi = limit if math.isnan(mach_f) else max(min(TABLE_OVERSHOOT * mach_f, limit), mach_f)
    # whole steps from lo, so that the printed rows fall on round Mach numbers
    steps = math.ceil((hi - lo) / TABLE_MACH_STEP - 1e-9)
    grid = lo + TABLE_MACH_STEP * np.arange(steps)
    grid = np.append(grid, hi)
    return _with_point(grid, mach_f)


def _given_grid(mach: Any, mach_f: float) -> np.ndarray:
    try:
        grid = np.unique(np.asarray(mach, float).ravel())
    except (TypeError, ValueError) as exc:
        raise DomainError(f"mach must be an array of Mach numbers: {exc}",
                          quantity="mach") from exc
    if grid.size < 2 or not np.all(np.isfinite(grid)) or grid[0] <= 0:
        raise DomainError("mach must hold at least two distinct finite positive Mach numbers",
                          quantity="mach")
    return _with_point(grid, mach_f) if grid[0] <= mach_f <= grid[-1] else grid


def _with_point(grid: np.ndarray, point: float) -> np.ndarray:
    """``grid`` with ``point`` in it: a grid point very close to it is moved onto it."""
    if math.isnan(point):
        return grid
    k = int(np.argmin(np.abs(grid - point)))
    spacing = float(np.min(np.diff(grid))) if grid.size > 1 else 1.0
    if abs(grid[k] - point) <= 1e-3 * spacing:  # no near-duplicate rows
        out = grid.copy()
        out[k] = point
        return out
    return np.insert(grid, int(np.searchsorted(grid, point)), point)


def _critical_branch(lam: np.ndarray, freq_f: float, omega: np.ndarray) -> int:
    """The branch crossing at the flutter point (rule in :func:`flutter_summary`'s notes)."""
    scale = freq_f if freq_f > 0 else float(np.min(omega))
    near = np.abs(np.abs(lam.imag) - freq_f) <= FREQUENCY_MATCH * scale  # False for NaN
    candidates = np.flatnonzero(near) if near.any() else np.arange(lam.size)
    return int(candidates[np.argmin(np.abs(lam.real[candidates]))])


# -- the table ---------------------------------------------------------------------------------


def format_flutter_table(summary: FlutterSummary, problem: Problem, *,
                         row_step: float = TABLE_ROW_STEP) -> str:
    """Return the per-mode V-g / V-f text table of ``summary``, in the style of Nastran.

    One block per mode: a header with the mode number (1-based) and its natural frequency
    [Hz, rad/s], then rows of Mach number [-], damping ``g`` [-], frequency [Hz, rad/s] and
    the eigenvalue's real and imaginary parts [1/s], about every ``row_step`` in Mach and at
    the flutter point (marked). A closing line names the flutter Mach number, the flutter
    frequency, the critical mode and the coalescing modes, or says plainly that the search
    found no flutter in its range.

    Parameters
    ----------
    summary : FlutterSummary
        The result of :func:`flutter_summary`.
    problem : Problem
        The problem it was made from (name and title of the heading).
    row_step : float
        Mach spacing of the printed rows [-].

    Returns
    -------
    str
        The table, without a trailing newline.

    """
    if not (math.isfinite(row_step) and row_step > 0):
        raise DomainError(f"row_step must be a positive number, found {row_step}",
                          quantity="row_step")
    rows = _table_rows(summary.mach, summary.flutter_index, row_step)
    kf = summary.flutter_index
    lines = [f"{problem.name}: flutter summary, V-g and V-f by mode ({problem.title})",
             f"{summary.n_modes} modes; damping g = 2 Re(p) / |Im(p)|; Mach and g "
             f"dimensionless, p in 1/s", ""]
    header = (f"{'MACH':>9} {'DAMPING g':>12} {'FREQ [Hz]':>11} {'FREQ [rad/s]':>13} "
              f"{'REAL p':>12} {'IMAG p':>12}")
    for j in range(summary.n_modes):
        w0 = float(summary.natural_frequency[j])
        lines += [f"MODE {j + 1}   natural frequency {w0 / _TWO_PI:.4f} Hz "
                  f"({w0:.4f} rad/s)", header]
        for k in rows:
            p = summary.eigenvalues[k, j]
            w = float(summary.frequency[k, j])
            mark = ""
            if k == kf:
                mark = "  <- flutter" if j == summary.critical_mode else "  (M_F)"
            lines.append(f"{summary.mach[k]:>9.4f} {_fmt_g(summary.damping[k, j]):>12} "
                         f"{w / _TWO_PI:>11.4f} {w:>13.4f} {p.real:>12.4e} "
                         f"{p.imag:>12.4e}{mark}")
        lines.append("")
    lines.append(_verdict(summary))
    return "\n".join(lines)


def _fmt_g(g: float) -> str:
    # rounded first so that a root-finder residual of -1e-12 prints as 0, not -0
    return "nan" if math.isnan(g) else f"{round(float(g), 5) + 0.0:.5f}"


def _table_rows(mach: np.ndarray, flutter_index: int, step: float) -> list[int]:
    """Rows nearest to ``mach[0] + k step``, the last one and the flutter point."""
    span = float(mach[-1] - mach[0])
    targets = mach[0] + step * np.arange(math.floor(span / step + 1e-9) + 1)
    rows = {int(np.argmin(np.abs(mach - t))) for t in targets}
    rows.add(mach.size - 1)
    if flutter_index >= 0:
        rows.add(flutter_index)
    return sorted(rows)


def _verdict(summary: FlutterSummary) -> str:
    lo, hi = summary.search_range
    if summary.found:
        wf = summary.flutter_frequency
        pair = " and ".join(str(m + 1) for m in summary.coalescing_modes) or "n/a"
        # a crossing at zero frequency is static divergence, not flutter
        what = "DIVERGENCE" if wf == 0 else "FLUTTER"
        return (f"{what} at Mach M_F = {summary.flutter_mach:.6f}, frequency "
                f"{wf / _TWO_PI:.6g} Hz ({wf:.6g} rad/s); critical mode "
                f"{summary.critical_mode + 1}; coalescing modes {pair}")
    # never a flutter Mach number at an end of the range: the search saw no crossing there
    if summary.unstable_at_start:
        j = int(np.argmax(summary.eigenvalues[0].real))
        return (f"NO FLUTTER CROSSING FOUND: the system is already unstable at the start of "
                f"the search, Mach {lo:g} (mode {j + 1}, g = {_fmt_g(summary.damping[0, j])}); "
                f"search range Mach {lo:g} to {hi:g}")
    return (f"NO FLUTTER FOUND: every mode stays stable over the search range Mach {lo:g} "
            f"to {hi:g}")


# -- the pictures ------------------------------------------------------------------------------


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
