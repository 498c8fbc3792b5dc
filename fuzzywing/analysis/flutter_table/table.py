"""The per-mode V-g / V-f text table of a flutter summary, in the style of Nastran SOL 145."""

from __future__ import annotations

import math

import numpy as np

from fuzzywing.analysis.flutter_table.summary import _TWO_PI, TABLE_ROW_STEP, FlutterSummary
from fuzzywing.exceptions import DomainError
from fuzzywing.problem import Problem

__all__ = ["format_flutter_table"]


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
