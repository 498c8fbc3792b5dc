"""The characteristic polynomial: Faddeev-LeVerrier, Routh's array, Orlando's formula."""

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


def _charpoly(a: np.ndarray) -> np.ndarray:
    """Characteristic polynomial coefficients (B, N+1), leading 1 (Faddeev-LeVerrier)."""
    b, n, _ = a.shape
    # coefficient k in row k (contiguous), each written in place by the reduction that makes it
    coeffs = np.empty((n + 1, b))
    coeffs[0] = 1.0
    # two work matrices written in turn, with views of their diagonals made once: each step
    # is a product, a trace and a diagonal update, without new arrays
    m, am = a.copy(), np.empty_like(a)
    dm, dam = m.reshape(b, n * n)[:, ::n + 1], am.reshape(b, n * n)[:, ::n + 1]
    rows, cols = list(coeffs), list(coeffs[:, :, None])  # the views of each step, made at once
    np.add.reduce(dm, axis=1, out=rows[1])
    np.negative(rows[1], out=rows[1])  # minus the trace
    dm += cols[1]
    for k in range(2, n + 1):
        np.matmul(a, m, out=am)  # A M_(k-1)
        np.add.reduce(dam, axis=1, out=rows[k])
        np.divide(rows[k], -k, out=rows[k])
        dam += cols[k]
        m, am, dm, dam = am, m, dam, dm
    return coeffs.T


def _routh(coeffs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unstable-root count and last Hurwitz determinant of polynomials (B, N+1), leading > 0.

    Routh's theorem: the number of roots in the closed right half plane is the number of sign
    changes in the first column ``r_0, r_1, ..., r_N`` of the Routh array. The array is the
    elimination of the Hurwitz matrix, so its first column also gives the Hurwitz determinants
    ``Delta_k = r_1 r_2 ... r_k`` for a monic polynomial (Gantmacher, *Theory of Matrices* II,
    Ch. XV); ``Delta_{N-1}``, zero exactly when two roots sum to zero (a pair on the imaginary
    axis), comes with the count at no extra cost. A zero (or NaN) in the first column, the
    singular case, gives the count ``-1``: the caller counts those samples from their
    eigenvalues.

    Returns
    -------
    count : numpy.ndarray of int, shape (B,)
    delta : numpy.ndarray, shape (B,)
        ``Delta_{N-1}`` (of ``coeffs / coeffs[:, :1]``).

    """
    b, n1 = coeffs.shape
    w = (n1 + 1) // 2
    # the whole array, row k in rows[k] with its entries along the second axis (contiguous per
    # entry): row k is row k-2 less a multiple of row k-1, shifted one entry left, and its
    # last entry stays zero
    rows = np.zeros((n1, w, b))
    rows[0, :(n1 + 1) // 2] = coeffs[:, 0::2].T
    rows[1, :n1 // 2] = coeffs[:, 1::2].T
    factor = np.empty(b)
    work = np.empty((w - 1, b))
    # the views of each step, made at once: first entries, the rest, and where a row goes
    heads, tails, dest = list(rows[:, 0]), list(rows[:, 1:]), list(rows[:, :-1])
    with np.errstate(divide="ignore", invalid="ignore"):  # the singular case, flagged below
        for k in range(2, n1):
            np.divide(heads[k - 2], heads[k - 1], out=factor)
            np.multiply(factor, tails[k - 1], out=work)
            np.subtract(tails[k - 2], work, out=dest[k])
    first = rows[:, 0]
    pos = first > 0
    count = np.add.reduce(pos[1:] != pos[:-1], axis=0).astype(int)
    singular = ~np.logical_and.reduce(np.isfinite(first) & (first != 0), axis=0)
    count[singular] = -1
    delta = np.multiply.reduce(first[1:n1 - 1], axis=0) / first[0] ** (n1 - 2)
    return count, delta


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
    :func:`_routh`'s and ``_charpoly(a)[:, -1]`` up to rounding, from one eigenvalue
    decomposition instead of the polynomial's ``N`` matrix products.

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
