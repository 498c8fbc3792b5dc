"""Exact response of stacked linear systems to piecewise-linear input (first-order hold).

The discrete gust's integrator. For ``s' = A s + B u`` with ``u`` linear between samples a
step ``h`` apart, the exponential of the augmented matrix ``[[A h, B h, 0], [0, 0, I],
[0, 0, 0]]`` gives the exact recursion ``s_{k+1} = A_d s_k + G_0 u_k + G_1 u_{k+1}`` with
``A_d = e^{A h}``, ``G_0 = h (phi_1 - phi_2)(A h) B`` and ``G_1 = h phi_2(A h) B`` (Franklin,
Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed., 1998, Sec. 6.3.2). In the
eigen-coordinates of ``A`` these matrices are diagonal, so a sample that its eigen-decomposition
serves runs one scalar recursion per eigen-coordinate with the ``phi`` functions of its
eigenvalues; a sample whose eigenvector matrix is ill-conditioned takes the stacked matrix
exponential and the state recursion. Each sample's arithmetic involves its own data only, so
its result does not depend on its batch.
"""

from __future__ import annotations

import math

import numpy as np

from fuzzywing.analysis.gust.model import _eig

__all__: list[str] = []

#: Steps of the eigen-coordinate recursion held at once; the states of a block of steps are
#: formed by one product. Keeps the work arrays in cache (3 kB per sample of twelve states;
#: measured fastest for batches of 100 to 1,000); the blocking does not change the arithmetic.
_TIME_BLOCK = 16
#: Degree of the Taylor polynomials of :func:`_phi` for ``|z| < 1``: the truncation error is
#: below ``1 / 19! ~ 8e-18``, where ``|phi_1|`` and ``|phi_2|`` exceed 1/3.
_PHI_DEGREE = 17
#: Degree of the Taylor polynomial of :func:`_stacked_expm`: after scaling to a 1-norm below
#: 1/2 its truncation error is below ``0.5^19 / 19! ~ 1.6e-23`` relative.
_EXPM_DEGREE = 18


def _stacked_expm(a: np.ndarray) -> np.ndarray:
    """Matrix exponentials of stacked small dense matrices ``a`` (B, n, n).

    Scaling and squaring of a Taylor series (Moler & Van Loan, "Nineteen dubious ways to
    compute the exponential of a matrix, twenty-five years later", SIAM Review 45, 2003,
    method 3): each matrix is scaled by its own ``2^-s`` to a 1-norm below 1/2, the series is
    summed by Horner's rule to degree :data:`_EXPM_DEGREE` and squared ``s`` times, the
    squarings masked to the matrices that need them. The arithmetic of one matrix is the same
    in any stack. For the matrices of the gust model (tens of rows) this is much cheaper than a
    general-purpose routine.
    """
    norm = np.abs(a).sum(axis=1).max(axis=1)  # 1-norm of each matrix
    with np.errstate(divide="ignore"):
        sc = np.where(norm > 0.5, np.ceil(np.log2(np.where(norm > 0, norm, 1.0) / 0.5)), 0.0)
    sc = np.maximum(sc, 0.0).astype(int)
    x = a / (2.0 ** sc)[:, None, None]
    n = a.shape[1]
    out = np.broadcast_to(np.eye(n), a.shape).copy()
    for k in range(_EXPM_DEGREE, 0, -1):  # I + x/1 (I + x/2 (I + ...))
        out = np.eye(n) + (x @ out) / k
    for i in range(int(sc.max(initial=0))):
        more = sc > i
        out[more] = out[more] @ out[more]
    return out


def _hold_matrices(a: np.ndarray, bmat: np.ndarray, dt: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """First-order-hold matrices ``A_d`` (B, ns, ns), ``G_0`` and ``G_1`` (B, ns, m).

    Parameters
    ----------
    a : ndarray (B, ns, ns)
        State matrices [1/s].
    bmat : ndarray (B, ns, m)
        Input matrices [state per unit input per s].
    dt : ndarray (B,)
        Time step of each sample [s].

    """
    b, ns, m = bmat.shape
    big = np.zeros((b, ns + 2 * m, ns + 2 * m))
    big[:, :ns, :ns] = a * dt[:, None, None]
    big[:, :ns, ns:ns + m] = bmat * dt[:, None, None]
    big[:, ns:ns + m, ns + m:] = np.eye(m)
    e = _stacked_expm(big)
    g1 = e[:, :ns, ns + m:]
    return e[:, :ns, :ns], e[:, :ns, ns:ns + m] - g1, g1


def _hold_response(a: np.ndarray, bmat: np.ndarray, u: np.ndarray, dt: float | np.ndarray,
                   rows: int | None = None,
                   eig: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """States of ``s' = A s + B u`` from rest for ``u`` linear between samples: (B, rows, k).

    A sample that its eigen-decomposition ``A = V diag(lambda) V^-1`` serves takes the
    eigen-coordinates, where the hold matrices are diagonal:
    ``V^-1 G_0 = dt (phi_1 - phi_2)(lambda dt) V^-1 B``, ``V^-1 G_1 = dt phi_2(lambda dt) V^-1 B``
    and ``V^-1 A_d V = exp(lambda dt)`` (:func:`_phi`), so it needs no matrix exponential. The
    other samples take the stacked matrix exponential and the state recursion.

    Parameters
    ----------
    a : ndarray (B, ns, ns)
        State matrices [1/s].
    bmat : ndarray (B, ns, m)
        Input matrices.
    u : ndarray (B, m, k)
        Input samples, ``dt`` apart.
    dt : float or ndarray (B,)
        Time step [s], one or one per sample.
    rows : int, optional
        Number of leading states returned (default all).
    eig : tuple, optional
        :func:`~fuzzywing.analysis.gust.model._stacked_eig` of ``a`` when at hand: the
        eigenvalues (B, ns) [1/s], eigenvectors (B, ns, ns) and the samples they serve (B,)
        bool; computed if not given.

    """
    b, ns, m = bmat.shape
    rows = ns if rows is None else int(rows)
    dts = np.broadcast_to(np.asarray(dt, dtype=float), (b,))
    lam, vec, good = _eig(a) if eig is None else eig
    if good.all():  # the usual case: no copies of the stack
        return _modal_recursion(lam, vec, bmat, u, dts, rows)
    # the samples are split by their own condition numbers; the arithmetic of a sample in a
    # subset is that of the whole stack
    out = np.zeros((b, rows, u.shape[2]))
    ok, bad = np.flatnonzero(good), np.flatnonzero(~good)
    if ok.size:
        out[ok] = _modal_recursion(lam[ok], vec[ok], bmat[ok], u[ok], dts[ok], rows)
    out[bad] = _state_recursion(*_hold_matrices(a[bad], bmat[bad], dts[bad]), u[bad], rows)
    return out


def _phi(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``phi_1(z) = (e^z - 1) / z`` and ``phi_2(z) = (e^z - 1 - z) / z^2`` of complex ``z``.

    By their Taylor series ``phi_k(z) = sum_n z^n / (n + k)!`` for ``|z| < 1`` (the closed
    forms cancel there), summed to degree :data:`_PHI_DEGREE`, and by the closed forms
    elsewhere.
    """
    small = np.abs(z) < 1.0
    zs = np.where(small, z, 0.0)
    phi1 = np.zeros_like(zs)
    phi2 = np.zeros_like(zs)
    for n in range(_PHI_DEGREE, -1, -1):  # Horner
        phi1 = phi1 * zs + 1.0 / math.factorial(n + 1)
        phi2 = phi2 * zs + 1.0 / math.factorial(n + 2)
    if not small.all():
        zl = np.where(small, 1.0, z)
        em1 = np.exp(zl) - 1.0
        phi1 = np.where(small, phi1, em1 / zl)
        phi2 = np.where(small, phi2, (em1 - zl) / zl**2)
    return phi1, phi2


def _last_drive(u: np.ndarray) -> int:
    """Number of recursion steps with a nonzero drive: one past the last nonzero input."""
    live = np.flatnonzero(np.any(u != 0.0, axis=(0, 1)))
    return min(int(live[-1]) + 1, u.shape[2] - 1) if live.size else 0


def _modal_recursion(lam: np.ndarray, vec: np.ndarray, bmat: np.ndarray, u: np.ndarray,
                     dt: np.ndarray, rows: int) -> np.ndarray:
    """The hold recursion in the eigen-coordinates ``xi = V^-1 s``: states (B, rows, k).

    Each coordinate runs ``xi_{j+1} = exp(lambda dt) xi_j + d_j``,
    ``d_j = V^-1 (G_0 u_j + G_1 u_{j+1})``, in a time loop over the stack, and the states are
    ``Re(V xi)`` (the coordinates of a conjugate pair are conjugate). A gust's input ends with
    its passage: the drive is formed up to the last nonzero input of the stack, beyond which a
    sample's own drive is zero anyway.
    """
    b, ns = lam.shape
    k = u.shape[2]
    z = lam * dt[:, None]
    step = np.exp(z)
    phi1, phi2 = _phi(z)
    bv = np.linalg.solve(vec, bmat.astype(complex))  # V^-1 B (B, ns, m)
    vin = np.concatenate([(dt[:, None] * (phi1 - phi2))[:, :, None] * bv,
                          (dt[:, None] * phi2)[:, :, None] * bv], axis=2)  # (B, ns, 2m)
    vin_re, vin_im = np.ascontiguousarray(vin.real), np.ascontiguousarray(vin.imag)
    # Re(V xi) = [Re V, -Im V] . [Re xi, Im xi], the parts interleaved as numpy stores them
    parts = np.empty((b, rows, ns, 2))
    parts[..., 0] = vec[:, :rows].real
    parts[..., 1] = -vec[:, :rows].imag
    wri = parts.reshape(b, rows, 2 * ns)
    n_drive = _last_drive(u)
    out = np.zeros((b, rows, k))
    xi = np.zeros((b, ns), dtype=complex)
    for c0 in range(1, k, _TIME_BLOCK):  # states c0 .. c1 - 1 (state 0 is rest)
        c1 = min(c0 + _TIME_BLOCK, k)
        hist = np.empty((c1 - c0, b, ns), dtype=complex)
        nd = max(min(c1, n_drive + 1) - c0, 0)  # steps of this block with a drive
        if nd:
            # d_{c0-1} .. d_{c0+nd-2}, time-major for the loop; the input is real, so the
            # drive's real and imaginary parts are two real products
            u2 = np.concatenate([u[:, :, c0 - 1:c0 - 1 + nd], u[:, :, c0:c0 + nd]], axis=1)
            drive = np.empty((nd, b, ns), dtype=complex)
            drive.real = np.matmul(vin_re, u2).transpose(2, 0, 1)
            drive.imag = np.matmul(vin_im, u2).transpose(2, 0, 1)
        for i in range(c1 - c0):
            np.multiply(step, xi, out=hist[i])
            if i < nd:
                hist[i] += drive[i]
            xi = hist[i]
        out[:, :, c0:c1] = np.einsum("nbj,brj->brn", hist.view(float), wri)
    return out


def _state_recursion(ad: np.ndarray, g0: np.ndarray, g1: np.ndarray, u: np.ndarray,
                     rows: int) -> np.ndarray:
    """The hold recursion ``s_{j+1} = A_d s_j + G_0 u_j + G_1 u_{j+1}`` itself: (B, rows, k).

    For samples whose state matrix is (nearly) defective, where the eigen-coordinates are not
    safe: a time loop of stacked matrix-vector products.
    """
    b, ns = ad.shape[:2]
    k = u.shape[2]
    drive = np.matmul(g0, u[:, :, :-1]) + np.matmul(g1, u[:, :, 1:])  # (B, ns, k - 1)
    out = np.zeros((b, rows, k))
    s = np.zeros((b, ns, 1))
    for j in range(k - 1):
        s = np.matmul(ad, s) + drive[:, :, j:j + 1]
        out[:, :, j + 1] = s[:, :rows, 0]
    return out
