"""Stability margins and the unstable-root count at (sample, Mach number) points."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import scipy.linalg.lapack
import scipy.optimize

from fuzzywing.analysis.flutter.polynomial import _charpoly, _orlando_margins, _routh
from fuzzywing.analysis.flutter.result import FLUTTER
from fuzzywing.analysis.flutter.system import AeroelasticSystem

__all__ = ["ORLANDO_MAX_BATCH"]


#: Largest batch whose root finder takes the Hurwitz margins from the eigenvalues by
#: Orlando's formula (internal method ``"orlando"``) instead of the characteristic polynomial:
#: one LAPACK call against the ``N`` Python-level steps of Faddeev-LeVerrier, cheaper while
#: few systems are evaluated together (measured on 8x8 systems: 50 against 95 us for one
#: system, about equal at four).
ORLANDO_MAX_BATCH = 3


def _evaluate(system: AeroelasticSystem, mach: np.ndarray | float, method: str,
              samples: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unstable-root count and the flutter and divergence margins at (sample, Mach) points.

    ``mach`` (K,) or a float, at every sample of the batch; or, with ``samples`` (S,), the
    Mach numbers (G,) at each of those samples, the result in the order (G, S) flattened.

    ``"hurwitz"``: the count by Routh's array, the margins ``Delta_{N-1}`` and ``p(0)`` of
    the characteristic polynomial; ``"orlando"``: the same from the eigenvalues; ``"eig"``:
    the count from the eigenvalues, the product of the damping ratios ``-Re p / |p|`` of the
    roots ``p`` in the upper half plane, and ``det K(M)``. Every margin is positive while the
    system is stable.
    """
    def at(poly: np.ndarray) -> np.ndarray:
        if samples is None:
            return system._scaled(poly, mach)
        # Horner's rule broadcast over (G, S) without stacking copies of the system
        sub = poly if samples.size == system.batch else poly[:, samples]
        m = np.asarray(mach, float)[:, None, None, None]
        out = sub[-1] * m
        for j in range(sub.shape[0] - 2, 0, -1):
            out += sub[j]
            out *= m
        out += sub[0]
        return out.reshape((-1,) + out.shape[2:])

    a = at(system._state_poly)  # type: ignore[attr-defined]
    if method == "hurwitz" and a.shape[0] <= ORLANDO_MAX_BATCH:
        method = "orlando"  # the same count and margins, from one LAPACK call
    if method == "hurwitz":
        c = _charpoly(a)
        count, delta = _routh(c)
        bad = np.flatnonzero(count < 0)
        if bad.size:  # the singular case of Routh's array: the same from the eigenvalues
            lam = np.linalg.eigvals(a[bad])
            count[bad] = (lam.real >= 0).sum(axis=1)
            delta[bad] = _orlando_margins(lam)[0]
        return count, delta, c[:, -1]
    lam = np.linalg.eigvals(a)
    count = (lam.real >= 0).sum(axis=1)
    if method == "orlando":
        f, d = _orlando_margins(lam)
        return count, f, d
    # the product of the damping ratios of the oscillatory roots: like Delta_{N-1} it is zero
    # exactly when a pair is on the imaginary axis and proportional to its real part near
    # there, without the Hurwitz determinant's range of magnitudes
    upper = lam.imag > 0
    zeta = np.where(upper, -lam.real / np.where(upper, np.abs(lam), 1.0), 1.0)
    div = np.linalg.det(at(system._stiff_poly))  # type: ignore[attr-defined]
    return count, zeta.prod(axis=1), div


def _orlando_one(system: AeroelasticSystem, kind: int) -> Callable[[float], float]:
    """The Orlando margin of kind ``kind`` of a one-system batch as a function of ``M``.

    One LAPACK ``dgeev`` call per evaluation on the matrix of :meth:`_scaled`, without numpy's
    per-call wrapping (the root finder of a single design makes several in a row).
    """
    poly = system._state_poly  # type: ignore[attr-defined]

    def margin(mach: float) -> float:
        a = system._scaled(poly, mach)[0]
        if not np.isfinite(a).all():
            return math.nan
        wr, wi, _, _, info = scipy.linalg.lapack.dgeev(a, compute_vl=0, compute_vr=0)
        if info > 0:
            raise np.linalg.LinAlgError("eigenvalues did not converge")
        f, d = _orlando_margins((wr + 1j * wi)[None])
        return float(f[0] if kind == FLUTTER else d[0])

    return margin
