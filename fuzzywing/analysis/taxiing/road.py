"""The runway under the gears of a taxi run: elevations at each gear along time.

The nose gear rolls at ``v t`` along the profile (:mod:`fuzzywing.analysis.runway`) and the
main gear ``dist`` behind it; a profile with a ``length`` is flat beyond it, which lets the
locked path jump over the rest of the run.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from fuzzywing.exceptions import DomainError

__all__ = ["flat_after", "runway_at"]


def runway_at(profile: Callable[[np.ndarray], np.ndarray], v: np.ndarray, dist: np.ndarray,
              t: np.ndarray) -> np.ndarray:
    """Runway elevation under the main and nose gear (b, 2, L) [m] at times ``t`` (L,) [s].

    The nose gear is at ``v t`` on the profile, the main gear ``dist`` behind it. When every
    sample has the same speed and gear distance (the usual case: they are rarely uncertain) the
    profile is evaluated once and broadcast (a read-only view, stride 0; the same numbers).

    Raises
    ------
    DomainError
        If the profile returns elevations that are not finite or not of the shape of ``x``.

    """
    if v.size > 1 and np.all(v == v[0]) and np.all(dist == dist[0]):
        one = runway_at(profile, v[:1], dist[:1], t)
        return np.broadcast_to(one, (v.size,) + one.shape[1:])
    x_nose = v[:, None] * t[None, :]
    rr = np.stack([np.asarray(profile(x_nose - dist[:, None]), dtype=float),
                   np.asarray(profile(x_nose), dtype=float)], axis=1)
    if rr.shape != (x_nose.shape[0], 2, t.size) or not np.all(np.isfinite(rr)):
        raise DomainError("the runway profile must return finite elevations of the shape of x",
                          quantity="runway profile")
    return rr


def flat_after(profile: Callable[[np.ndarray], np.ndarray], v: np.ndarray, dist: np.ndarray
               ) -> np.ndarray:
    """Time (B,) [s] after which both gears of each sample are on the flat (inf if unknown).

    A profile with a ``length`` is flat (zero) beyond it (:mod:`fuzzywing.analysis.runway`);
    that is checked at two points before it is relied on.
    """
    length = getattr(profile, "length", None)
    if length is None or not np.isfinite(length):
        return np.full(v.shape, np.inf)
    beyond = np.asarray(profile(np.array([length * (1 + 1e-9) + 1e-9, 2.0 * length + 1.0])))
    if beyond.shape != (2,) or np.any(beyond != 0.0):
        return np.full(v.shape, np.inf)
    return (dist + length) / v
