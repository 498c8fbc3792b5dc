"""Hurwitz margins from the eigenvalues (Orlando's formula), and the Hurwitz route's limit.

The count and margins from the characteristic polynomial itself are compiled, in
:mod:`~fuzzywing.analysis.flutter.hurwitz`.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["HURWITZ_MAX_MODES"]


#: Most modes for which ``method="auto"`` takes the Hurwitz route. The coefficients of the
#: characteristic polynomial span about ``(omega_n / omega_1)^(2n)``; with more modes the
#: Hurwitz determinant loses digits (measured over Example 1's design box: 1e-9 with 4 and 6
#: modes, errors up to 40 % with 8 at extreme designs, overflow with 12), so more modes use the
#: eigenvalues.
HURWITZ_MAX_MODES = 6


@lru_cache(maxsize=8)
def _root_pairs(n: int) -> tuple[np.ndarray, float]:
    """Index pairs ``i < j`` of ``n`` roots, (2, n(n-1)/2), and the sign ``(-1)^(n(n-1)/2)``.

    The sign is that of Orlando's rule; the pairs are read-only (shared between calls).
    """
    pairs = np.stack(np.triu_indices(n, 1))
    pairs.flags.writeable = False
    return pairs, (-1.0) ** (n * (n - 1) // 2)


def _orlando_margins(lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hurwitz margins of the monic characteristic polynomials with roots ``lam`` (..., N).

    Orlando's formula: the last Hurwitz determinant of a monic polynomial of degree ``N`` is
    ``Delta_{N-1} = (-1)^(N(N-1)/2) prod_{i<j} (lambda_i + lambda_j)`` (Gantmacher, *Theory
    of Matrices* II, Ch. XV), and ``p(0) = prod(-lambda_i)``. The same functions as
    :func:`~fuzzywing.analysis.flutter.hurwitz.hurwitz_points`' up to rounding, from one
    eigenvalue decomposition (the singular case of Routh's array).

    Returns
    -------
    delta, p0 : numpy.ndarray, shape (...)
        ``Delta_{N-1}`` and ``p(0)`` [in the time scale of the eigenvalues].

    """
    return _orlando_delta(lam), _orlando_p0(lam)


# the roots come in conjugate pairs, so both products below are real up to rounding


def _orlando_delta(lam: np.ndarray) -> np.ndarray:
    """``Delta_{N-1}`` of :func:`_orlando_margins` alone, shape (...)."""
    pairs, sign = _root_pairs(lam.shape[-1])
    # lambda_i + lambda_j of every pair, as the sum over the two roots of each pair
    return sign * np.multiply.reduce(np.add.reduce(lam[..., pairs], axis=-2), axis=-1).real


def _orlando_p0(lam: np.ndarray) -> np.ndarray:
    """``p(0)`` of :func:`_orlando_margins` alone, shape (...)."""
    return np.multiply.reduce(-lam, axis=-1).real
