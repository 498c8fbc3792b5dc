"""Routh's count and the Hurwitz margins of state matrices polynomial in M, compiled.

One kernel serves every evaluation of the search: the scan of a batch over the grid, the hump
guard's refinement, the halving and the root finder, for a batch of one as for thousands.
Each point is a state matrix ``A(M) = sum_j M^j A_j`` of one sample, made by Horner's rule; its
characteristic polynomial by Faddeev-LeVerrier; the number of its roots in the closed right
half plane and its last Hurwitz determinant by Routh's array. The loops are compiled by numba:
the work per point is a few thousand floating-point operations on an 8x8 matrix, which numpy
spends mostly in its per-call overhead (measured: 40 points in 58 against 160 us, one point in
3 against 100 us).
"""

from __future__ import annotations

import numba
import numpy as np

__all__: list[str] = []


# error_model='numpy' on every kernel: a division by zero gives inf or NaN (the singular case
# of Routh's array, flagged by the caller), as in numpy, instead of raising


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _product_rows(a: np.ndarray, m: np.ndarray, am: np.ndarray, half: int) -> None:
    """Rows ``half, ..., N-1`` of ``am = a m`` ((N, N) each).

    Row ``i`` as a sum of rows of ``m`` (contiguous inner loop); each entry sums its products
    in the order ``q = 0, 1, ...``, as an inner product would.
    """
    n = a.shape[0]
    for i in range(half, n):
        for j in range(n):
            am[i, j] = 0.0
        for q in range(n):
            aiq = a[i, q]
            for j in range(n):
                am[i, j] += aiq * m[q, j]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _product_rows8(a: np.ndarray, m: np.ndarray, am: np.ndarray, half: int) -> None:
    """:func:`_product_rows` of 8 x 8 matrices (four modes, as both examples retain).

    The eight entries of a row are held in registers while their products are summed, in the
    same order, so the numbers are :func:`_product_rows`'s to the bit; the loop of length 8
    known to the compiler runs in two thirds of the instructions of the general one (about
    8,000 instead of 12,000 per characteristic polynomial, counted with callgrind).
    """
    for i in range(half, 8):
        r0 = r1 = r2 = r3 = r4 = r5 = r6 = r7 = 0.0
        for q in range(8):
            aiq = a[i, q]
            r0 += aiq * m[q, 0]
            r1 += aiq * m[q, 1]
            r2 += aiq * m[q, 2]
            r3 += aiq * m[q, 3]
            r4 += aiq * m[q, 4]
            r5 += aiq * m[q, 5]
            r6 += aiq * m[q, 6]
            r7 += aiq * m[q, 7]
        am[i, 0], am[i, 1], am[i, 2], am[i, 3] = r0, r1, r2, r3
        am[i, 4], am[i, 5], am[i, 6], am[i, 7] = r4, r5, r6, r7


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _faddeev(a: np.ndarray, m: np.ndarray, am: np.ndarray, c: np.ndarray, half: int) -> None:
    """Coefficients ``c`` (N+1,) of ``det(sI - a)``, leading 1, by Faddeev-LeVerrier.

    ``M_1 = A``, ``c_k = -tr(A M_(k-1)) / k``, ``M_k = A M_(k-1) + c_k I``; ``m`` and ``am``
    are work matrices (N, N). With ``half = n > 0``, ``a`` is a first-order form
    ``[[0, I], [X, Y]]`` (blocks n x n): the first ``n`` rows of ``A M`` are the last ``n``
    rows of ``M``, copied instead of multiplied (the same numbers for finite entries: the
    products with the zeros and the one are exact).
    """
    n = a.shape[0]
    c[0] = 1.0
    tr = 0.0
    for i in range(n):
        for j in range(n):
            m[i, j] = a[i, j]
        tr += a[i, i]
    c[1] = -tr
    for i in range(n):
        m[i, i] -= tr
    for step in range(2, n + 1):
        for i in range(half):
            for j in range(n):
                am[i, j] = m[half + i, j]
        if n == 8:
            _product_rows8(a, m, am, half)
        else:
            _product_rows(a, m, am, half)
        tr = 0.0
        for i in range(n):
            tr += am[i, i]
        ck = tr / -step
        c[step] = ck
        for i in range(n):
            am[i, i] += ck
        m, am = am, m


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _routh(c: np.ndarray, rows: np.ndarray) -> tuple[int, float]:
    """Unstable-root count and ``Delta_{N-1}`` of the monic polynomial ``c`` (N+1,).

    Routh's array in ``rows`` (N+1, (N+2)//2): rows 0 and 1 the even and odd coefficients, row
    r row r-2 less a multiple of row r-1 shifted one entry left. The count is the number of
    sign changes in its first column ``r_0 .. r_N`` and ``Delta_{N-1} = r_1 ... r_{N-1}``
    (Gantmacher, *Theory of Matrices* II, Ch. XV); a zero or non-finite entry of the first
    column (the singular case) gives the count ``-1``.
    """
    n1 = c.size
    w = rows.shape[1]
    for r in range(2):
        for j in range(w):
            idx = r + 2 * j
            rows[r, j] = c[idx] if idx < n1 else 0.0
    for r in range(2, n1):
        factor = rows[r - 2, 0] / rows[r - 1, 0]
        for j in range(w - 1):
            rows[r, j] = rows[r - 2, j + 1] - factor * rows[r - 1, j + 1]
        rows[r, w - 1] = 0.0
    changes = 0
    singular = False
    for r in range(n1):
        v = rows[r, 0]
        if not (np.isfinite(v) and v != 0.0):
            singular = True
        if r > 0 and (v > 0.0) != (rows[r - 1, 0] > 0.0):
            changes += 1
    prod = 1.0
    for r in range(1, n1 - 1):
        prod *= rows[r, 0]
    return (-1 if singular else changes), prod / rows[0, 0] ** (n1 - 2)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _horner(poly: np.ndarray, s: int, x: float, a: np.ndarray) -> None:
    """The matrix ``a`` (N, N) of sample ``s`` at ``x``: ``((A_T x + A_{T-1}) x + ...) x + A_0``.

    The products of the numpy evaluation (:meth:`AeroelasticSystem._scaled`), in the same
    order.
    """
    terms, _, n, _ = poly.shape
    for i in range(n):
        for j in range(n):
            acc = poly[terms - 1, s, i, j]
            for t in range(terms - 2, -1, -1):
                acc = acc * x + poly[t, s, i, j]
            a[i, j] = acc


def state_at(poly: np.ndarray, sample: int, mach: float) -> np.ndarray:
    """The matrix (N, N) of ``poly`` (T, B, N, N) of sample ``sample`` at ``mach``.

    The kernel's own evaluation of the state matrix at one point.
    """
    out = np.empty(poly.shape[2:])
    _horner(poly, int(sample), float(mach), out)
    return out


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _hurwitz_points(poly: np.ndarray, samples: np.ndarray, mach: np.ndarray, half: int,
                    count: np.ndarray, delta: np.ndarray, p0: np.ndarray) -> None:
    """:func:`hurwitz_points` written into the outputs ``count``, ``delta``, ``p0`` (K,)."""
    terms, _, n, _ = poly.shape
    a = np.empty((n, n))
    m = np.empty((n, n))
    am = np.empty((n, n))
    c = np.empty(n + 1)
    rows = np.empty((n + 1, (n + 2) // 2))
    for k in range(samples.size):
        _horner(poly, samples[k], mach[k], a)
        _faddeev(a, m, am, c, half)
        count[k], delta[k] = _routh(c, rows)
        p0[k] = c[n]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _charpoly_rows(a: np.ndarray, half: int, out: np.ndarray) -> None:
    """:func:`charpoly` written into ``out`` (B, N+1)."""
    n = a.shape[1]
    m = np.empty((n, n))
    am = np.empty((n, n))
    for k in range(a.shape[0]):
        _faddeev(a[k], m, am, out[k], half)


def charpoly(a: np.ndarray, half: int = 0) -> np.ndarray:
    """Characteristic polynomial coefficients (B, N+1) of the matrices ``a`` (B, N, N).

    ``det(sI - a) = sum_k c_k s^(N-k)``, leading coefficient 1 (Faddeev-LeVerrier, the
    algorithm of :func:`hurwitz_points`). ``half = n`` declares every matrix a first-order
    form ``[[0, I], [X, Y]]`` of ``n x n`` blocks (the state matrices of n modes).
    """
    out = np.empty((a.shape[0], a.shape[1] + 1))
    _charpoly_rows(np.ascontiguousarray(a, float), int(half), out)
    return out


def hurwitz_points(poly: np.ndarray, samples: np.ndarray, mach: np.ndarray, half: int = 0
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unstable-root count, ``Delta_{N-1}`` and ``p(0)`` at the points ``(samples, mach)``.

    Parameters
    ----------
    poly : numpy.ndarray, shape (T, B, N, N)
        Coefficients of the state matrix in the Mach number, ``A(M) = sum_j M^j poly[j]``
        (time-scaled: dimensionless).
    samples : numpy.ndarray of int, shape (K,)
        The sample of each point.
    mach : numpy.ndarray, shape (K,)
        The Mach number of each point [-].
    half : int
        ``n`` where every matrix is a first-order form ``[[0, I], [X, Y]]`` of ``n x n``
        blocks (the state matrix of ``n`` modes: its first rows of products are copies), else 0.

    Returns
    -------
    count : numpy.ndarray of int, shape (K,)
        Roots in the closed right half plane (Routh's theorem); ``-1`` where Routh's array is
        singular (the caller counts those points from their eigenvalues).
    delta : numpy.ndarray, shape (K,)
        The last Hurwitz determinant of the monic characteristic polynomial: zero exactly when
        two roots sum to zero (a pair on the imaginary axis), positive while stable.
    p0 : numpy.ndarray, shape (K,)
        The polynomial's constant term ``det(-A)``: zero when a real root is at the origin.

    """
    k = samples.size
    count = np.empty(k, np.int64)
    delta, p0 = np.empty(k), np.empty(k)
    _hurwitz_points(poly, samples, mach, int(half), count, delta, p0)
    return count, delta, p0
