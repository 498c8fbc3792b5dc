"""Numerical kernels of the load cases.

A small-matrix exponential, the exact bounded search for a stress history's maximum, and the
first-order linear recursion of eigen-coordinates.
"""

from __future__ import annotations

import numpy as np
import scipy.signal

from fuzzywing.analysis._dynamics import StressRecovery, stress_history

__all__ = ["expm_small", "linear_recursion", "max_stress"]


def expm_small(a: np.ndarray) -> np.ndarray:
    """Matrix exponential of a small dense matrix by scaling and squaring of a Taylor series.

    ``a`` is scaled by ``2^-s`` to a 1-norm below 1/2, the series is summed to degree 18
    (truncation below ``0.5^19 / 19! ~ 1e-23`` relative) and squared ``s`` times (Moler & Van
    Loan, "Nineteen dubious ways...", SIAM Review 45, 2003, method 3). For the matrices of the
    load cases (tens of rows) this is much cheaper than a general-purpose routine.
    """
    a = np.asarray(a, dtype=float)
    norm = float(np.abs(a).sum(axis=0).max()) if a.size else 0.0
    s = max(0, int(np.ceil(np.log2(norm / 0.5)))) if norm > 0.5 else 0
    x = a / 2.0**s
    n = a.shape[0]
    out = np.eye(n)
    for k in range(18, 0, -1):  # Horner: I + x/1 (I + x/2 (I + ...))
        out = np.eye(n) + (x @ out) / k
    for _ in range(s):
        out = out @ out
    return out


def max_stress(stress: StressRecovery, q: np.ndarray, chunk: int = 256) -> np.ndarray:
    """Maximum over time of the stress magnitude of modal histories ``q`` (B, n, k) [Pa].

    Equal to ``stress_history(stress, q).max(axis=1)`` but evaluates the structural model's
    stress at few times: a stress magnitude that is a seminorm of the displacement (the largest
    principal-stress magnitude of a linear stress recovery is) obeys
    ``s(sum_i q_i phi_i) <= sum_i |q_i| s(phi_i)``, so the times are visited in decreasing
    order of that bound and the search stops when the bound of the next one is below the best
    value found. The result is exact, not an estimate.
    """
    if not callable(stress):
        return stress_history(stress, q).max(axis=1)
    b, n, k = q.shape
    per_mode = stress_history(stress, np.broadcast_to(np.eye(n), (b, n, n)).copy())  # (B, n)
    bound = np.einsum("bn,bnk->bk", per_mode, np.abs(q))
    rows = np.arange(b)
    # a tighter bound about the direction d of the largest bound: q = a d + r gives
    # s(q) <= |a| s(d) + sum_i |r_i| s(phi_i) for any a (least squares here)
    d = q[rows, :, np.argmax(bound, axis=1)]  # (B, n)
    s_d = stress_history(stress, d[:, :, None])[:, 0]
    dd = np.maximum(np.einsum("bn,bn->b", d, d), np.finfo(float).tiny)
    a = np.einsum("bn,bnk->bk", d, q) / dd[:, None]
    rest = q - a[:, None, :] * d[:, :, None]
    bound = np.minimum(bound, np.abs(a) * s_d[:, None]
                       + np.einsum("bn,bnk->bk", per_mode, np.abs(rest)))
    order = np.argsort(-bound, axis=1)
    best = s_d.copy()  # d is one of the states
    pos = 0
    while pos < k:
        if np.all(bound[rows, order[:, pos]] <= best * (1.0 + 1e-12)):
            break
        idx = order[:, pos:pos + chunk]
        vals = stress_history(stress, np.take_along_axis(q, idx[:, None, :], axis=2))
        best = np.maximum(best, vals.max(axis=1))
        pos += chunk
        chunk *= 2
    return best


def linear_recursion(ad: np.ndarray, b0: np.ndarray, b1: np.ndarray,
                     u: np.ndarray) -> np.ndarray | None:
    """States of ``s_{k+1} = A_d s_k + B_0 u_k + B_1 u_{k+1}`` from ``s_0 = 0``.

    ``A_d`` is diagonalized once and each eigen-coordinate is a first-order recursion run by
    ``scipy.signal.lfilter``; of a complex-conjugate pair only one is run (the states are real).

    Parameters
    ----------
    ad : ndarray (ns, ns)
        Step matrix.
    b0, b1 : ndarray (ns, m)
        Input matrices of the step's start and end.
    u : ndarray (m, k)
        Input samples.

    Returns
    -------
    ndarray (ns, k) or None
        The states, or ``None`` when ``A_d`` is not safely diagonalizable (defective).

    """
    lam, vec = np.linalg.eig(ad)
    if np.linalg.cond(vec) > 1e8:
        return None
    vin0 = np.linalg.solve(vec, b0)
    vin1 = np.linalg.solve(vec, b1)
    keep = lam.imag >= 0.0
    drive = vin0[keep] @ u[:, :-1] + vin1[keep] @ u[:, 1:]  # (nk, k-1)
    lk = lam[keep]
    xi = np.zeros((lk.size, u.shape[1]), dtype=complex)
    for j, lj in enumerate(lk):
        if lj.imag == 0.0:
            xi[j, 1:] = scipy.signal.lfilter([1.0], [1.0, -lj.real], drive[j].real)
        else:
            xi[j, 1:] = scipy.signal.lfilter([1.0], [1.0, -lj], drive[j])
    weight = np.where(lk.imag > 0.0, 2.0, 1.0)  # a pair contributes twice the real part
    vw = np.ascontiguousarray(vec[:, keep] * weight)
    return vw.real @ np.ascontiguousarray(xi.real) - vw.imag @ np.ascontiguousarray(xi.imag)
