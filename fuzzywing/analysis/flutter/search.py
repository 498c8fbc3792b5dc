"""The flutter search: count, guard, locate (:func:`find_flutter`).

The brackets from the scan and the hump guard are made in
:mod:`~fuzzywing.analysis.flutter.brackets`; the last stage, locating a bracketed crossing, is
in :mod:`~fuzzywing.analysis.flutter.locate`.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from fuzzywing.analysis.flutter.brackets import _brackets
from fuzzywing.analysis.flutter.locate import _halve, _locate, _single_crossing
from fuzzywing.analysis.flutter.margins import _evaluate, _margin_one, _state_one
from fuzzywing.analysis.flutter.modes import (
    _critical_root,
    _eigenvalues_one,
    _null_vector,
    _null_vector_one,
    _rightmost,
)
from fuzzywing.analysis.flutter.polynomial import HURWITZ_MAX_MODES
from fuzzywing.analysis.flutter.result import (
    DIVERGENCE,
    FLUTTER,
    FOUND,
    STABLE_TO_LIMIT,
    UNSTABLE_AT_START,
    FlutterResult,
)
from fuzzywing.analysis.flutter.roots import _illinois_one, _pick
from fuzzywing.analysis.flutter.system import AeroelasticSystem
from fuzzywing.exceptions import DomainError

__all__ = ["DEFAULT_MACH_STEP", "MAX_GRID_POINTS", "check_search_range", "find_flutter"]


#: Default Mach step of the search grid. The grid is set by its step, so widening the range
#: adds points instead of coarsening it.
DEFAULT_MACH_STEP = 0.25


#: Most grid points one search may take; a range or step that needs more is refused as an
#: input error (``(mach_max - mach_min) / mach_step`` above this is no flutter search).
MAX_GRID_POINTS = 1_000_000


#: Systems evaluated together when grid points are stacked (bounds the work arrays).
_BLOCK = 4096


#: Grid points of a single system evaluated together in the scan (one stacked evaluation
#: covers the usual flutter range of the examples; the scan stops at the first unstable one).
_SINGLE_BLOCK = 40


def _scan(system: AeroelasticSystem, grid: np.ndarray, method: str
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Counts and margins on the grid, each sample up to its first unstable point.

    Returns
    -------
    count : numpy.ndarray of int, shape (G, B)
        Unstable roots at each grid point (-1 past the sample's first unstable point).
    margins : numpy.ndarray, shape (2, G, B)
        The flutter and the divergence margin there (NaN past it), one array: the hump
        guard reads both together.
    stop : numpy.ndarray of int, shape (B,)
        Index of the first unstable grid point, ``G`` where none is.
    nfev : int
        Batched evaluations.

    """
    b, g_all = system.batch, grid.size
    count = np.empty((g_all, b), int)
    count.fill(-1)
    margins = np.empty((2, g_all, b))
    margins.fill(np.nan)
    flut, div = margins
    stop = np.empty(b, int)
    stop.fill(g_all)
    active = np.arange(b)
    j, nfev = 0, 0
    while j < g_all and active.size:
        cap = _SINGLE_BLOCK if active.size == 1 else _BLOCK // active.size
        g = int(max(1, min(g_all - j, cap)))
        c, f, d = _evaluate(system, grid[j:j + g], method, samples=active)
        nfev += g
        if b == 1:  # one sample: its values up to and including its first unstable point
            ups = (c > 0).nonzero()[0]
            last = int(ups[0]) + 1 if ups.size else g
            count[j:j + last, 0] = c[:last]
            flut[j:j + last, 0] = f[:last]
            div[j:j + last, 0] = d[:last]
            if ups.size:
                stop[0] = j + last - 1
                break
            j += g
            continue
        c, f, d = (v.reshape(g, active.size) for v in (c, f, d))
        unstable = c > 0
        hit = unstable.any(axis=0)
        first = np.where(hit, np.argmax(unstable, axis=0), g)
        rows = np.arange(g)[:, None] <= first[None, :]  # up to and including the first
        cols = slice(None) if active.size == b else active  # every sample: no gather
        count[j:j + g, cols] = np.where(rows, c, -1)
        flut[j:j + g, cols] = np.where(rows, f, np.nan)
        div[j:j + g, cols] = np.where(rows, d, np.nan)
        stop[active[hit]] = j + first[hit]
        active = active[~hit]
        j += g
    return count, margins, stop, nfev


@lru_cache(maxsize=16)
def _grid(mach_min: float, mach_max: float, mach_step: float) -> np.ndarray:
    """The scan grid: ``mach_min`` in steps of ``mach_step``, the last point ``mach_max``.

    Read-only: it is shared between calls.
    """
    cells = max(1, math.ceil((mach_max - mach_min) / mach_step - 1e-9))
    grid = mach_min + mach_step * np.arange(cells + 1)
    grid[-1] = mach_max
    grid.flags.writeable = False
    return grid


@lru_cache(maxsize=16)
def _search_grid(mach_min: float, mach_max: float, mach_step: float) -> np.ndarray:
    """:func:`_grid` of a range that :func:`check_search_range` accepts (checked once)."""
    check_search_range(mach_min, mach_max, mach_step)
    return _grid(mach_min, mach_max, mach_step)


def check_search_range(mach_min: float, mach_max: float, mach_step: float) -> None:
    """Refuse a search range or step that is not a flutter search (input errors).

    Raises
    ------
    DomainError
        If the range is not ``0 < mach_min < mach_max`` with finite ends, the step is not
        finite and positive, or the grid would need more than :data:`MAX_GRID_POINTS` points.

    """
    if not (math.isfinite(mach_min) and math.isfinite(mach_max) and 0 < mach_min < mach_max):
        raise DomainError(f"flutter search needs 0 < mach_min < mach_max, both finite; found "
                          f"{mach_min}, {mach_max}", quantity="flutter_mach_max")
    if not (math.isfinite(mach_step) and mach_step > 0):
        raise DomainError(f"flutter Mach step must be finite and > 0, found {mach_step}",
                          quantity="flutter_mach_step")
    points = (mach_max - mach_min) / mach_step
    if points > MAX_GRID_POINTS:
        raise DomainError(f"flutter search range [{mach_min:g}, {mach_max:g}] in steps of "
                          f"{mach_step:g} needs {points:.3g} grid points, more than "
                          f"{MAX_GRID_POINTS:,}: narrow the range (flutter_mach_max) or "
                          f"widen the step (flutter_mach_step)", quantity="flutter_mach_max")


def find_flutter(system: AeroelasticSystem, *, mach_min: float = 1.0, mach_max: float = 30.0,
                 mach_step: float = DEFAULT_MACH_STEP, method: str = "auto",
                 xtol: float = 1e-9, maxiter: int = 60) -> FlutterResult:
    """First Mach number in ``[mach_min, mach_max]`` at which the system loses stability.

    Parameters
    ----------
    system : AeroelasticSystem
        The batch of modal aeroelastic systems.
    mach_min, mach_max : float
        Search range of the Mach number [-].
    mach_step : float
        Step of the scan grid [-]; the last cell ends at ``mach_max``.
    method : {"auto", "hurwitz", "eig"}
        How the unstable roots are counted and which margins bracket the crossing:
        ``"hurwitz"`` Routh's array and the Hurwitz determinant of the characteristic
        polynomial (cheap for large batches, but ill-conditioned for many modes),
        ``"eig"`` the eigenvalues and the spectral abscissa; ``"auto"`` takes the first up
        to :data:`HURWITZ_MAX_MODES` modes.
    xtol : float
        Relative tolerance of the root.
    maxiter : int
        Iteration limit of the root finder.

    Returns
    -------
    FlutterResult
        ``mach`` is NaN where no loss of stability lies inside the range; ``status`` tells
        an instability at ``mach_min`` from stability up to ``mach_max``.

    Raises
    ------
    DomainError
        If the range or step is not finite and positive, or needs more than
        :data:`MAX_GRID_POINTS` grid points, or ``method`` is unknown.

    Notes
    -----
    The search has three stages.

    1. **Count.** At every point of the grid the unstable roots are counted (Routh's array,
       or the eigenvalues). The first grid point with a positive count brackets a loss of
       stability with the point before it, whatever happened inside the cell: two pairs
       going unstable together, one going unstable while another re-stabilizes, a
       divergence beside a flutter crossing. A sign test of one determinant cancels in
       these cases; a count does not.
    2. **Hump guard.** A root that goes unstable and back inside one cell leaves the count
       at both ends at zero. Each stable cell is tested by the cubic through the four
       nearest samples of each margin (the last Hurwitz determinant, or for ``"eig"`` the
       product of the modal damping ratios, both zero exactly when a pair of roots is on
       the imaginary axis; and ``p(0) = det K``, zero when a real root is at 0): where the
       cubic dips below :data:`~fuzzywing.analysis.flutter.guard.DIP_FRACTION` of the smaller
       end value inside the cell, the cell is split into ``REFINE_POINTS + 1`` sub-cells whose
       counts are taken, and the test repeats on them, :data:`REFINE_LEVELS` deep. The cell of the
       first unstable grid point is refined the same way, since a hump before the crossing
       there would leave its lower end (and perhaps its midpoint) stable. The earliest
       unstable point found brackets the crossing.
    3. **Locate.** The bracket is halved on the count until exactly one margin changes
       sign across it with the count of a single crossing (2 roots for flutter, 1 for
       divergence), then the Illinois variant of regula falsi finds that margin's root.

    Guarantee and limits: every crossing that changes the number of unstable roots between
    two grid points is found, and the first one of them is located, whatever the number of
    crossings inside the cell. A hump (a root unstable only between two grid points) is
    found when the margin's cubic model over the four nearest samples shows the dip, which
    holds when the hump is wide against the grid step relative to how the margin bends; a
    hump narrower than about a tenth of the step at the bottom of a margin that stays large
    at every sample can be missed. The margins are in floating point: a root within about
    ``1e-12`` (relative) of the axis is counted on either side.
    """
    mach_min, mach_max, mach_step = float(mach_min), float(mach_max), float(mach_step)
    grid = _search_grid(mach_min, mach_max, mach_step)
    b, n = system.batch, system.n_modes
    if method == "auto":
        method = "hurwitz" if n <= HURWITZ_MAX_MODES else "eig"
    if method not in ("hurwitz", "eig"):
        raise DomainError(f"unknown flutter method {method!r}; available: auto, eig, hurwitz",
                          quantity="flutter_method")
    if b == 1:
        return _find_one(system, grid, method, xtol, maxiter, mach_min, mach_max)
    count, margins, stop, nfev = _scan(system, grid, method)
    brk, has, unstable0, nf = _brackets(system, grid, count, margins, stop, method)
    nfev += nf
    mach = np.full(b, np.nan)
    kind = np.zeros(b, int)
    idx = np.flatnonzero(has)
    if idx.size:
        root, k_idx, nf = _locate(system if idx.size == b else system.take(idx), brk[idx],
                                  method, xtol, maxiter)
        mach[idx], kind[idx] = root, k_idx
        nfev += nf
    status = np.where(unstable0, UNSTABLE_AT_START, np.where(has, FOUND, STABLE_TO_LIMIT))
    return _finish(system, mach, kind, has, status, unstable0, nfev, mach_min, mach_max)


def _find_one(system: AeroelasticSystem, grid: np.ndarray, method: str, xtol: float,
              maxiter: int, mach_min: float, mach_max: float) -> FlutterResult:
    """:func:`find_flutter` of a batch of one system: the same stages on its scalars.

    The scan, the brackets with the hump guard (:func:`_brackets`) and the evaluations are
    the batch's; the halving and the root finder take the batch's tests and updates on the
    sample's floats (:func:`_single_crossing`, :func:`_halve`,
    :func:`~fuzzywing.analysis.flutter.roots._illinois_one`).
    """
    count, margins, stop, nfev = _scan(system, grid, method)
    brk, has, unstable0, nf = _brackets(system, grid, count, margins, stop, method)
    nfev += nf
    if unstable0[0]:  # unstable at the lowest Mach number
        return _result_one(system, math.nan, 0, UNSTABLE_AT_START, nfev, mach_min, mach_max)
    if not has[0]:
        return _result_one(system, math.nan, 0, STABLE_TO_LIMIT, nfev, mach_min, mach_max)
    lo, hi, c_hi, f_lo, f_hi, d_lo, d_hi = brk[0].tolist()
    for _ in range(200):  # halve on the count until one margin alone brackets the crossing
        single_f, single_d = _single_crossing(c_hi, f_hi, d_hi)
        if single_f or single_d or not hi - lo > xtol * hi:
            break
        mid = 0.5 * (lo + hi)
        c, fm, dm = _evaluate(system, np.array([mid]), method)
        nfev += 1
        lo, hi, c_hi, f_lo, f_hi, d_lo, d_hi = _halve(_pick, c[0] > 0, mid, lo, hi, c_hi, f_lo,
                                                      f_hi, d_lo, d_hi, c[0], fm[0], dm[0])
    if not (single_f or single_d):  # narrowed to xtol without a single-crossing sign change
        return _result_one(system, float(0.5 * (lo + hi)), FLUTTER, FOUND, nfev,
                           mach_min, mach_max)
    kind, f0, f1 = (FLUTTER, f_lo, f_hi) if single_f else (DIVERGENCE, d_lo, d_hi)
    root, nf = _illinois_one(_margin_one(system, kind, method), float(lo), float(hi),
                             float(f0), float(f1), xtol, maxiter)
    return _result_one(system, root, kind, FOUND, nfev + nf, mach_min, mach_max)


def _result_one(system: AeroelasticSystem, mach: float, kind: int, status: int, nfev: int,
                mach_min: float, mach_max: float) -> FlutterResult:
    """The :class:`FlutterResult` of one system, as :func:`_finish` makes it for a batch."""
    n = system.n_modes
    found = status == FOUND
    if not found:
        return FlutterResult(np.array([math.nan]), np.array([math.nan]), np.array([False]),
                             np.array([0]), np.full((1, 2), -1), np.full((1, n), np.nan),
                             np.array([status == UNSTABLE_AT_START]), nfev, mach_max,
                             np.array([status]), mach_min)
    a = _state_one(system, mach)
    wr, wi = _eigenvalues_one(a)
    lc = _rightmost(wr, wi)  # in units of omega_1
    # a real critical root is divergence (the eigenvalue margin cannot tell them apart)
    if abs(lc.imag) <= 1e-6:
        kind = DIVERGENCE
    w = 0.0 if kind == DIVERGENCE else abs(lc.imag)
    amp = np.abs(_null_vector_one(a, w))
    amp /= amp.max()  # (1, n): the row's largest, as _finish's max along the row
    modes = (-amp).argsort(axis=1)[:, :2] if n > 1 else np.zeros((1, 2), int)
    modes.sort(axis=1)  # the two largest participations, ascending (as _finish's np.sort)
    return FlutterResult(np.array([mach]), np.array([w * float(system.omega[0, 0])]),
                         np.array([True]), np.array([kind]), modes, amp, np.array([False]),
                         nfev, mach_max, np.array([FOUND]), mach_min)


def _finish(system: AeroelasticSystem, mach: np.ndarray, kind: np.ndarray, found: np.ndarray,
            status: np.ndarray, unstable0: np.ndarray, nfev: int, mach_min: float,
            mach_max: float) -> FlutterResult:
    """The result with the critical root's frequency and the participating modes."""
    b, n = system.omega.shape
    freq = np.full(b, np.nan)
    modes = np.full((b, 2), -1)
    part = np.full((b, n), np.nan)
    idx = np.flatnonzero(found)
    if idx.size:
        sub = system if idx.size == b else system.take(idx)
        a = sub._scaled(sub._state_poly, mach[idx])  # type: ignore[attr-defined]
        lc = _critical_root(sub, a, kind[idx])  # in units of omega_1
        # a real critical root is divergence (the eigenvalue margin cannot tell them apart)
        real_root = np.abs(lc.imag) <= 1e-6
        kind[idx] = np.where(real_root, DIVERGENCE, kind[idx])
        w = np.where(kind[idx] == DIVERGENCE, 0.0, np.abs(lc.imag))
        freq[idx] = w * sub.omega[:, 0]
        amp = np.abs(_null_vector(a, w))
        amp /= amp.max(axis=1, keepdims=True)
        part[idx] = amp
        modes[idx] = np.sort(np.argsort(-amp, axis=1)[:, :2], axis=1) if n > 1 else 0
    return FlutterResult(mach, freq, found, kind, modes, part, unstable0, nfev, mach_max,
                         status, mach_min)
