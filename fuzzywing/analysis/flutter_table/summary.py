"""The flutter summary of one design: eigenvalues by branch on a Mach grid, the crossing.

See :mod:`fuzzywing.analysis.flutter_table` for the conventions.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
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
from fuzzywing.exceptions import DomainError
from fuzzywing.kernel import analysis_context
from fuzzywing.problem import Problem

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = [
    "FREQUENCY_MATCH",
    "TABLE_MACH_STEP",
    "TABLE_OVERSHOOT",
    "TABLE_ROW_STEP",
    "FlutterSummary",
    "flutter_summary",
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
