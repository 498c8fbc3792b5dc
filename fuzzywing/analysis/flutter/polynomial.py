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
    coeffs = np.empty((b, n + 1))
    coeffs[:, 0] = 1.0
    # two work matrices written in turn, with views of their diagonals made once: each step
    # is a product, a trace and a diagonal update, without new arrays
    work = [a.copy(), np.empty_like(a)]
    diags = [w.reshape(b, n * n)[:, ::n + 1] for w in work]
    ck = -np.add.reduce(diags[0], axis=1, keepdims=True)  # minus the trace
    coeffs[:, 1:2] = ck
    diags[0] += ck
    for k in range(2, n + 1):
        m, am = work[k % 2], work[(k + 1) % 2]  # m = M_(k-1); am = A M_(k-1)
        np.matmul(a, m, out=am)
        d = diags[(k + 1) % 2]
        ck = np.add.reduce(d, axis=1, keepdims=True) / -k
        coeffs[:, k:k + 1] = ck
        d += ck
    return coeffs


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
    # the two current rows, entries along the first axis (contiguous per entry)
    r0 = np.zeros((w + 1, b))
    r1 = np.zeros((w + 1, b))
    r0[:(n1 + 1) // 2] = coeffs[:, 0::2].T
    r1[:n1 // 2] = coeffs[:, 1::2].T
    first = np.empty((n1, b))
    first[0], first[1] = r0[0], r1[0]
    factor = np.empty(b)
    with np.errstate(divide="ignore", invalid="ignore"):  # the singular case, flagged below
        for k in range(2, n1):
            np.divide(r0[0], r1[0], out=factor)
            r0[:-1] -= factor * r1[:-1]  # row k in place of row k-2, shifted one entry below
            r0[:-1] = r0[1:]
            r0, r1 = r1, r0
            first[k] = r1[0]
    pos = first > 0
    count = np.add.reduce(pos[1:] != pos[:-1], axis=0).astype(int)
    singular = ~(np.isfinite(first) & (first != 0)).all(axis=0)
    count[singular] = -1
    delta = np.multiply.reduce(first[1:n1 - 1], axis=0) / first[0] ** (n1 - 2)
    return count, delta


@lru_cache(maxsize=8)
def _root_pairs(n: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Index pairs ``i < j`` of ``n`` roots and the sign ``(-1)^(n(n-1)/2)`` of Orlando's rule."""
    i, j = np.triu_indices(n, 1)
    return i, j, (-1.0) ** (n * (n - 1) // 2)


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
    i, j, sign = _root_pairs(lam.shape[-1])
    # the roots come in conjugate pairs, so both products are real up to rounding
    delta = sign * (lam[..., i] + lam[..., j]).prod(axis=-1).real
    return delta, (-lam).prod(axis=-1).real
