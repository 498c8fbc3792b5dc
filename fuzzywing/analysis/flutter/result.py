"""The result of a flutter search: its kinds, its outcomes and their words."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DIVERGENCE", "FLUTTER", "FOUND", "NONE", "STABLE_TO_LIMIT", "UNSTABLE_AT_START",
           "FlutterResult", "describe_outcome"]


#: Kinds of instability reported in :attr:`FlutterResult.kind`.
NONE, FLUTTER, DIVERGENCE = 0, 1, 2


#: Outcomes of a search, :attr:`FlutterResult.status`.
FOUND, STABLE_TO_LIMIT, UNSTABLE_AT_START = 0, 1, 2


_MESSAGES = {
    FOUND: "loss of stability found",
    STABLE_TO_LIMIT: "no loss of stability up to the search limit",
    UNSTABLE_AT_START: "already unstable at the lowest Mach number of the search",
}


@dataclass(frozen=True)
class FlutterResult:
    """Result of a flutter search; arrays (B,) unless noted.

    Attributes
    ----------
    mach : numpy.ndarray
        Flutter (or divergence) Mach number [-]; NaN where none was found in the range
        (:attr:`status` says why).
    frequency : numpy.ndarray
        Flutter frequency ``|Im lambda|`` at the crossing [rad/s]; 0 for divergence, NaN when
        none was found.
    found : numpy.ndarray of bool
        A loss of stability was found inside the search range.
    kind : numpy.ndarray of int
        ``0`` none, ``1`` flutter, ``2`` divergence.
    status : numpy.ndarray of int
        :data:`FOUND`, :data:`STABLE_TO_LIMIT` or :data:`UNSTABLE_AT_START`.
    modes : numpy.ndarray of int, shape (B, 2)
        The two modes (0-based) with the largest participation in the critical eigenvector,
        ascending: the coalescing pair; ``-1`` when none was found.
    participation : numpy.ndarray, shape (B, n)
        ``|q_i|`` of the critical eigenvector normalized to a largest entry of 1.
    unstable_at_start : numpy.ndarray of bool
        The system is already unstable at the lowest Mach number of the search.
    nfev : int
        Batched evaluations of the stability functions.
    mach_limit : float
        The upper end of the search range.
    mach_start : float
        The lower end of the search range.

    """

    mach: np.ndarray
    frequency: np.ndarray
    found: np.ndarray
    kind: np.ndarray
    modes: np.ndarray
    participation: np.ndarray
    unstable_at_start: np.ndarray
    nfev: int
    mach_limit: float
    status: np.ndarray
    mach_start: float = 1.0

    def message(self, index: int = 0) -> str:
        """Why sample ``index`` has the result it has, in words."""
        return describe_outcome(int(self.status[index]), float(self.mach[index]),
                                int(self.kind[index]), self.mach_start, self.mach_limit)


def describe_outcome(status: int, mach: float, kind: int, mach_min: float,
                     mach_max: float) -> str:
    """The outcome of one search in words: the crossing, or why there is none in range."""
    if status == FOUND:
        what = "divergence" if kind == DIVERGENCE else "flutter"
        return f"{what} at Mach {mach:.6g}"
    if status == STABLE_TO_LIMIT:
        return f"{_MESSAGES[status]} (Mach {mach_max:g})"
    return f"{_MESSAGES[status]} (Mach {mach_min:g})"
