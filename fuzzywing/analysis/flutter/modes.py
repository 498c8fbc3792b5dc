"""The critical root, the flutter mode and the mode branches along a Mach sweep."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.linalg.lapack
import scipy.optimize

from fuzzywing.analysis.flutter.hurwitz import charpoly
from fuzzywing.analysis.flutter.polynomial import HURWITZ_MAX_MODES
from fuzzywing.analysis.flutter.result import FLUTTER
from fuzzywing.analysis.flutter.system import AeroelasticSystem

__all__ = ["track_modes"]


def _critical_root(system: AeroelasticSystem, a: np.ndarray, kind: np.ndarray) -> np.ndarray:
    """Eigenvalue on the imaginary axis of the scaled state matrices ``a`` (B, 2n, 2n).

    For a Hopf crossing ``p(i w) = 0``: the even and odd parts of the characteristic polynomial
    in ``z = w^2`` share a root; the roots of the odd part (degree n-1, a small companion
    matrix) are tested against the even part. Samples where that fails (divergence, one mode,
    a tolerance miss) and small batches take the eigenvalues of ``a`` instead. The result is in
    the time scale of ``a`` (multiply by ``omega_1`` for 1/s).
    """
    b, n = system.omega.shape
    out = np.full(b, np.nan, complex)
    todo = np.ones(b, bool)
    if 2 <= n <= HURWITZ_MAX_MODES and b > 8:
        c = charpoly(a, n)
        big = 2 * n
        odd = c[:, [big - (2 * j + 1) for j in range(n)]] * (-1.0) ** np.arange(n)
        even = c[:, [big - 2 * j for j in range(n + 1)]] * (-1.0) ** np.arange(n + 1)
        d = n - 1  # odd part o_0 + o_1 z + ... + o_d z^d; companion of the monic form
        comp = np.zeros((b, d, d))
        comp[:, 0, :] = -odd[:, d - 1::-1] / odd[:, d:d + 1] if d > 1 else \
            -odd[:, :1] / odd[:, 1:2]
        if d > 1:
            comp[:, 1:, :-1] = np.eye(d - 1)
        z = np.linalg.eigvals(comp)  # (B, d)
        zp = z[:, :, None] ** np.arange(n + 1)
        resid = np.abs(np.einsum("bj,bdj->bd", even, zp)) / \
            np.einsum("bj,bdj->bd", np.abs(even), np.abs(zp))
        usable = (z.real > 0) & (np.abs(z.imag) <= 1e-6 * np.abs(z))
        resid = np.where(usable, resid, np.inf)
        pick = resid.argmin(axis=1)
        best = resid[np.arange(b), pick]
        ok = (best < 1e-6) & (kind == FLUTTER)
        out[ok] = 1j * np.sqrt(z[np.arange(b), pick].real[ok])
        todo = ~ok
    if b == 1:  # one system: LAPACK directly (the optimizers' case)
        out[0] = _rightmost(*_eigenvalues_one(a[0]))
    elif np.any(todo):
        lam = np.linalg.eigvals(a[todo])
        out[todo] = np.take_along_axis(lam, lam.real.argmax(axis=1)[:, None], axis=1)[:, 0]
    return out


def _eigenvalues_one(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Real and imaginary parts of the eigenvalues of one matrix ``a`` (LAPACK ``dgeev``)."""
    wr, wi, _, _, info = scipy.linalg.lapack.dgeev(a, compute_vl=0, compute_vr=0)
    if info > 0:
        raise np.linalg.LinAlgError("eigenvalues did not converge")
    return wr, wi


def _rightmost(wr: np.ndarray, wi: np.ndarray) -> complex:
    """The eigenvalue of largest real part (the first of them), from its parts."""
    k = int(wr.argmax())
    return complex(wr[k], wi[k])


@lru_cache(maxsize=8)
def _generic_rhs(n: int) -> np.ndarray:
    """The right-hand side (1, n, 1) of the inverse iteration of :func:`_null_vector`."""
    rhs = np.linspace(1.0, 2.0, n)[None, :, None]
    rhs.flags.writeable = False
    return rhs


@lru_cache(maxsize=8)
def _generic_rhs_complex(n: int) -> np.ndarray:
    """:func:`_generic_rhs` of one system as the complex (n, 1) column ``zgesv`` takes."""
    rhs = _generic_rhs(n)[0].astype(complex)
    rhs.flags.writeable = False
    return rhs


def _null_vector(a: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Modal amplitudes ``q`` (B, n) of the motion ``q e^(i w t)`` at the crossing.

    ``a`` are the scaled state matrices and ``omega`` the scaled frequency. Inverse iteration
    on ``Z = K - w^2 I + i w D``, singular at the crossing: one solve with a generic right-hand
    side returns the null vector, magnified.
    """
    b, n = a.shape[0], a.shape[1] // 2
    if b == 1:
        return _null_vector_one(a[0], float(omega[0]))
    z = -a[:, n:, :n] - 1j * omega[:, None, None] * a[:, n:, n:]
    z.reshape(b, n * n)[:, ::n + 1] -= (omega**2)[:, None]  # the diagonal (z is a new array)
    return _solve_generic(z)


def _null_vector_one(a: np.ndarray, omega: float) -> np.ndarray:
    """:func:`_null_vector` of one scaled state matrix ``a`` (2n, 2n), shape (1, n).

    The same matrix ``Z`` (the same operations on one system's arrays, without the batch
    axis's indexing) and LAPACK's zgesv directly, as numpy.linalg.solve calls it.
    """
    n = a.shape[0] // 2
    z = -a[n:, :n] - (1j * omega) * a[n:, n:]
    z.reshape(n * n)[::n + 1] -= omega * omega  # the diagonal (z is a new array)
    _, _, q, info = scipy.linalg.lapack.zgesv(z, _generic_rhs_complex(n))
    if info == 0:
        return q.T
    return _solve_generic(z[None])


def _solve_generic(z: np.ndarray) -> np.ndarray:
    """``Z q = r`` for the generic right-hand side ``r``, ``z`` (B, n, n); shape (B, n).

    Where a matrix is exactly singular, its smallest right singular vector instead.
    """
    try:
        return np.linalg.solve(z, _generic_rhs(z.shape[1]))[:, :, 0]
    except np.linalg.LinAlgError:  # exactly singular: the smallest right singular vector
        return np.linalg.svd(z)[2][:, -1, :].conj()


def track_modes(system: AeroelasticSystem, mach: np.ndarray) -> np.ndarray:
    """Eigenvalues along a Mach sweep, ordered by branch, shape (G, B, n) complex [1/s].

    Branch ``j`` starts as the oscillatory root of mode ``j`` (upper half plane) at ``mach[0]``
    and is followed by eigenvector correlation (the modal assurance criterion between
    consecutive steps, assigned one-to-one by :func:`scipy.optimize.linear_sum_assignment`).
    Meant for root-locus plots and diagnostics (a loop over samples and steps).
    """
    n = system.n_modes
    out = np.empty((len(mach), system.batch, n), complex)
    prev_vec: list[np.ndarray | None] = [None] * system.batch
    for g, m in enumerate(mach):
        lam, vec = np.linalg.eig(system.state_matrix(float(m)))
        for b in range(system.batch):
            order = np.argsort(-lam[b].imag)[:n]  # the n roots of largest imaginary part
            lb, vb = lam[b, order], vec[b][:n, order]
            vb = vb / np.linalg.norm(vb, axis=0)
            last = prev_vec[b]
            if last is None:
                srt = np.argsort(lb.imag)
                lb, vb = lb[srt], vb[:, srt]
            else:
                mac = np.abs(last.conj().T @ vb) ** 2
                _, col = scipy.optimize.linear_sum_assignment(-mac)
                lb, vb = lb[col], vb[:, col]
            out[g, b] = lb
            prev_vec[b] = vb
    return out
