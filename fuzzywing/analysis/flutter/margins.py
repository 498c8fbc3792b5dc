"""Stability margins and the unstable-root count at (sample, Mach number) points."""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg.lapack
import scipy.optimize

from fuzzywing.analysis.flutter.polynomial import (
    _charpoly,
    _orlando_delta,
    _orlando_margins,
    _orlando_p0,
    _routh,
)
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
        bad = (count < 0).nonzero()[0]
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
    div = np.linalg.det(at(system._stiff_poly))
    return count, zeta.prod(axis=1), div


class _OneSystem:
    """The Orlando margins of a one-system batch as functions of ``M`` on floats.

    The root finder of a single design evaluates one margin several times in a row: each
    evaluation is one LAPACK ``dgeev`` call on the matrix of
    :meth:`AeroelasticSystem._scaled` (the same products), without numpy's per-call
    wrapping. The last decomposition is kept (:attr:`last`): the critical root and mode at
    the located Mach number, which is the last point evaluated, reuse it.

    Attributes
    ----------
    last : tuple of (float, numpy.ndarray, numpy.ndarray, numpy.ndarray) or None
        ``(mach, a, wr, wi)`` of the last evaluation: the Mach number, the scaled state matrix
        (2n, 2n) and the real and imaginary parts of its eigenvalues.

    """

    def __init__(self, system: AeroelasticSystem) -> None:
        poly = system._state_poly  # type: ignore[attr-defined]
        self._terms = tuple(poly[j, 0] for j in range(poly.shape[0]))
        # the largest coefficient (NaN or inf if one is not finite) bounds the entries of the
        # matrix: while that bound is far from overflow, the matrix needs no finiteness test
        self._size = float(np.abs(poly).max())
        self.last: tuple[float, np.ndarray, np.ndarray, np.ndarray] | None = None

    def state(self, mach: float) -> np.ndarray:
        """The scaled state matrix at ``mach`` (2n, 2n): Horner's rule as ``_scaled``."""
        terms = self._terms
        if len(terms) == 1:
            return terms[0].copy()
        out = terms[-1] * mach  # the copy and first product of _scaled in one
        out += terms[-2]
        for term in terms[-3::-1]:
            out *= mach
            out += term
        return out

    def margin(self, mach: float, kind: int) -> float:
        """The Orlando margin of kind ``kind`` (``Delta_{N-1}`` or ``p(0)``) at ``mach``."""
        a = self.state(mach)
        bound = self._size * (1.0 + abs(mach)) ** (len(self._terms) - 1)
        if not bound < 1e300 and not np.isfinite(a).all():
            self.last = None
            return math.nan
        wr, wi, _, _, info = scipy.linalg.lapack.dgeev(a, compute_vl=0, compute_vr=0)
        if info > 0:
            raise np.linalg.LinAlgError("eigenvalues did not converge")
        self.last = (mach, a, wr, wi)
        lam = wr + 1j * wi
        return float(_orlando_delta(lam) if kind == FLUTTER else _orlando_p0(lam))
