"""Locate a bracketed loss of stability: halve on the count, then Illinois on one margin."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from fuzzywing.analysis.flutter.margins import _evaluate
from fuzzywing.analysis.flutter.result import DIVERGENCE, FLUTTER
from fuzzywing.analysis.flutter.roots import _illinois
from fuzzywing.analysis.flutter.system import AeroelasticSystem

__all__: list[str] = []


def _locate(system: AeroelasticSystem, bracket: np.ndarray, method: str, xtol: float,
            maxiter: int) -> tuple[np.ndarray, np.ndarray, int]:
    """Root of the first crossing in each bracket (rows of :data:`_BRACKET` values).

    The bracket is stable at its lower and unstable at its upper end. It is halved on the
    count until one margin alone changes sign across it with the count of a single crossing,
    then that margin's root is found (Illinois).
    """
    b = system.batch
    lo, hi, c_hi, f_lo, f_hi, d_lo, d_hi = (bracket[:, j].copy() for j in range(7))
    nfev = 0
    for _ in range(200):
        single_f, single_d = _single_crossing(c_hi, f_hi, d_hi)
        todo = np.flatnonzero(~(single_f | single_d) & (hi - lo > xtol * hi))
        if todo.size == 0:
            break
        mid = 0.5 * (lo[todo] + hi[todo])
        c, f, d = _evaluate(system.take(todo), mid, method)
        nfev += 1
        (lo[todo], hi[todo], c_hi[todo], f_lo[todo], f_hi[todo], d_lo[todo],
         d_hi[todo]) = _halve(np.where, c > 0, mid, lo[todo], hi[todo], c_hi[todo], f_lo[todo],
                              f_hi[todo], d_lo[todo], d_hi[todo], c, f, d)
    root = 0.5 * (lo + hi)  # brackets narrowed to xtol without a single-crossing sign change
    kind = np.full(b, FLUTTER)
    for k, sel, f0, f1 in ((FLUTTER, single_f, f_lo, f_hi), (DIVERGENCE, single_d, d_lo, d_hi)):
        idx = np.flatnonzero(sel)
        if idx.size == 0:
            continue
        r, nf = _illinois(_margin_of(system.take(idx), k, method), lo[idx], hi[idx], f0[idx],
                          f1[idx], xtol, maxiter)
        root[idx], kind[idx] = r, k
        nfev += nf
    return root, kind, nfev


def _single_crossing(c_hi: Any, f_hi: Any, d_hi: Any) -> tuple[Any, Any]:
    """Whether a bracket holds one flutter crossing, and whether it holds one divergence.

    Exactly one margin is not positive at the unstable end, with the count of that crossing
    alone: 2 roots for flutter, 1 for divergence. Arrays or scalars (the same test).
    """
    return ((f_hi <= 0) & (d_hi > 0) & (c_hi == 2), (d_hi <= 0) & (f_hi > 0) & (c_hi == 1))


def _halve(pick: Callable[[Any, Any, Any], Any], up: Any, mid: Any, lo: Any, hi: Any,
           c_hi: Any, f_lo: Any, f_hi: Any, d_lo: Any, d_hi: Any, c: Any, f: Any, d: Any
           ) -> tuple[Any, ...]:
    """The bracket after the count ``c`` and margins ``f``, ``d`` at its midpoint ``mid``.

    The half whose upper end is unstable (``up``: the midpoint where it is, else the upper
    end) holds the first crossing. ``pick`` as in :mod:`~fuzzywing.analysis.flutter.roots`.
    """
    return (pick(up, lo, mid), pick(up, mid, hi), pick(up, c, c_hi), pick(up, f_lo, f),
            pick(up, f, f_hi), pick(up, d_lo, d), pick(up, d, d_hi))


def _margin_of(sub: AeroelasticSystem, kind: int, method: str
               ) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """The margin of kind ``kind`` of the samples ``i`` of ``sub`` at ``m``, for Illinois."""
    def func(m: np.ndarray, i: np.ndarray) -> np.ndarray:
        _, f, d = _evaluate(sub if i.size == sub.batch else sub.take(i), m, method)
        return f if kind == FLUTTER else d

    return func
