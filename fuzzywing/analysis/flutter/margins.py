"""Stability margins and the unstable-root count at (sample, Mach number) points."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from fuzzywing.analysis.flutter.hurwitz import _hurwitz_points, hurwitz_points, state_at
from fuzzywing.analysis.flutter.polynomial import _orlando_margins
from fuzzywing.analysis.flutter.result import FLUTTER
from fuzzywing.analysis.flutter.system import AeroelasticSystem

__all__: list[str] = []


def _evaluate(system: AeroelasticSystem, mach: np.ndarray | float, method: str,
              samples: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unstable-root count and the flutter and divergence margins at (sample, Mach) points.

    ``mach`` (K,) or a float, at every sample of the batch; or, with ``samples`` (S,), the
    Mach numbers (G,) at each of those samples, the result in the order (G, S) flattened.

    ``"hurwitz"``: the count by Routh's array, the margins ``Delta_{N-1}`` and ``p(0)`` of
    the characteristic polynomial (:func:`~fuzzywing.analysis.flutter.hurwitz.hurwitz_points`;
    in the singular case of Routh's array, from the eigenvalues by Orlando's formula); ``"eig"``:
    the count from the eigenvalues, the product of the damping ratios ``-Re p / |p|`` of the
    roots ``p`` in the upper half plane, and ``det K(M)``. Every margin is positive while the
    system is stable.
    """
    b = system.batch
    if samples is None:  # one Mach number per sample, or one for all
        idx = np.arange(b)
        pts = np.asarray(mach, float)
        if pts.shape != (b,):
            pts = np.full(b, pts)
    else:  # the Mach numbers at each sample, in the order (G, S)
        m = np.asarray(mach, float)
        idx = np.empty((m.size, samples.size), np.int64)
        idx[:] = samples
        idx = idx.reshape(-1)
        pts = m.repeat(samples.size)
    return _evaluate_points(system, idx, pts, method)


def _evaluate_points(system: AeroelasticSystem, idx: np.ndarray, pts: np.ndarray, method: str
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_evaluate` at the points ``(idx[k], pts[k])``: sample and Mach number (K,)."""
    if method == "hurwitz":
        count, delta, p0 = hurwitz_points(system._state_poly, idx, pts,  # type: ignore[attr-defined]
                                          system.n_modes)
        bad = (count < 0).nonzero()[0]
        if bad.size:  # the singular case of Routh's array: the same from the eigenvalues
            lam = np.linalg.eigvals(_matrices(system, system._state_poly, idx[bad], pts[bad]))  # type: ignore[attr-defined]
            count[bad] = (lam.real >= 0).sum(axis=1)
            delta[bad] = _orlando_margins(lam)[0]
        return count, delta, p0
    a = _matrices(system, system._state_poly, idx, pts)  # type: ignore[attr-defined]
    lam = np.linalg.eigvals(a)
    count = (lam.real >= 0).sum(axis=1)
    # the product of the damping ratios of the oscillatory roots: like Delta_{N-1} it is zero
    # exactly when a pair is on the imaginary axis and proportional to its real part near
    # there, without the Hurwitz determinant's range of magnitudes
    upper = lam.imag > 0
    zeta = np.where(upper, -lam.real / np.where(upper, np.abs(lam), 1.0), 1.0)
    div = np.linalg.det(_matrices(system, system._stiff_poly, idx, pts))
    return count, zeta.prod(axis=1), div


def _matrices(system: AeroelasticSystem, poly: np.ndarray, idx: np.ndarray, pts: np.ndarray
              ) -> np.ndarray:
    """The matrices (K, N, N) of the polynomial ``poly`` (T, B, N, N) at ``(idx, pts)``.

    :meth:`AeroelasticSystem._scaled` of the samples ``idx`` (Horner's rule, in the order of
    the compiled kernel's products).
    """
    return system._scaled(poly[:, idx], pts)


def _state_one(system: AeroelasticSystem, mach: float) -> np.ndarray:
    """The scaled state matrix (2n, 2n) of a one-system batch at ``mach``."""
    return state_at(system._state_poly, 0, mach)  # type: ignore[attr-defined]


def _margin_one(system: AeroelasticSystem, kind: int, method: str) -> Callable[[float], float]:
    """The margin of kind ``kind`` of a one-system batch as a function of ``M`` on floats.

    The value of :func:`_evaluate_points` at the point; for ``"hurwitz"`` the compiled kernel
    is called on buffers made once (the root finder evaluates one point at a time).
    """
    col = 1 if kind == FLUTTER else 2
    if method != "hurwitz":
        return lambda mach: float(_evaluate(system, mach, method)[col][0])
    poly = system._state_poly  # type: ignore[attr-defined]
    half = system.n_modes
    idx, pts = np.zeros(1, np.int64), np.empty(1)
    count = np.empty(1, np.int64)
    out = (np.empty(1), np.empty(1))

    def func(mach: float) -> float:
        pts[0] = mach
        _hurwitz_points(poly, idx, pts, half, count, out[0], out[1])
        if count[0] < 0:  # the singular case: as _evaluate_points
            return float(_evaluate_points(system, idx, pts.copy(), method)[col][0])
        return float(out[col - 1][0])

    return func
