"""Generalized eigenproblem of the FE wing and the SEREP reduction to the transverse DOFs.

Natural modes solve ``K phi = omega^2 M phi``. At the sizes of the wing (10^2-10^4 DOFs, a few
modes) a sparse shift-invert Lanczos iteration about ``sigma = 0``, reusing one sparse LU
factorization of ``K``, is much faster than a dense solve: our own unrestarted Lanczos with full
reorthogonalization (:func:`_lanczos`), falling back to ARPACK's implicitly restarted one
(:func:`scipy.sparse.linalg.eigsh`) if it has not converged; below :data:`DENSE_LIMIT` DOFs the
dense LAPACK solver is used.

SEREP (System Equivalent Reduction Expansion Process; O'Callahan, Avitabile & Riemer 1989):
with ``Phi_a`` the rows of the kept modes at the master DOFs, ``T = Phi Phi_a^+`` maps master
displacements to the full set, and ``K_a = T^T K T``, ``M_a = T^T M T``. With as many masters as
kept modes (and ``Phi_a`` well conditioned) the reduced eigenproblem has exactly the kept
frequencies; with more masters the reduced matrices are rank-deficient, so flutter is done in
modal coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from fuzzywing.exceptions import DomainError

__all__ = ["DENSE_LIMIT", "Serep", "choose_masters", "eigen", "factorize", "serep"]

#: Below this DOF count the dense solver is faster than shift-invert Lanczos.
DENSE_LIMIT = 300
#: Relative Ritz-residual bound ``|beta_j s_ji| / theta_i`` at which Lanczos stops.
LANCZOS_TOL = 1e-12
#: Lanczos steps before falling back to ARPACK's restarted iteration.
LANCZOS_MAXSTEPS = 80
#: Seed of the (fixed) random start vector, so results never depend on global random state.
LANCZOS_SEED = 20240


def factorize(K: sp.spmatrix) -> spla.SuperLU:
    """Sparse LU of a symmetric positive definite ``K`` without pivoting.

    A symmetric fill-reducing ordering (minimum degree on ``K^T + K``) and diagonal pivots
    (``SymmetricMode``, pivot threshold 0) are valid for SPD matrices and give about half the fill
    and a third of the solve time of SuperLU's default (COLAMD, partial pivoting) on the wing.
    """
    return spla.splu(sp.csc_matrix(K), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                     options={"SymmetricMode": True})


def eigen(K: sp.spmatrix, M: sp.spmatrix, n: int, lu: spla.SuperLU | None = None
          ) -> tuple[np.ndarray, np.ndarray]:
    """Return the ``n`` lowest modes of ``K phi = omega^2 M phi``.

    Parameters
    ----------
    K, M : scipy.sparse matrix
        Symmetric stiffness (positive definite) [N/m] and mass (positive definite) [kg].
    n : int
        Number of modes.
    lu : scipy.sparse.linalg.SuperLU, optional
        A factorization of ``K`` to reuse.

    Returns
    -------
    omega : numpy.ndarray
        (n,) circular frequencies, ascending [rad/s].
    phi : numpy.ndarray
        (n_dof, n) mode shapes with ``phi^T M phi = I``.

    """
    size = K.shape[0]
    if not 1 <= n < size:
        raise DomainError(f"asked for {n} modes of a {size}-DOF model", quantity="modes")
    if size <= DENSE_LIMIT:
        lam, phi = sla.eigh(K.toarray(), M.toarray(), subset_by_index=[0, n - 1])
    else:
        if lu is None:
            lu = factorize(K)
        found = _lanczos(K, M, n, lu)
        if found is None:  # not converged: ARPACK's implicitly restarted Lanczos
            op = spla.LinearOperator(K.shape, matvec=lu.solve, dtype=float)
            lam, phi = spla.eigsh(K, k=n, M=M, sigma=0.0, which="LM", OPinv=op,
                                  ncv=min(size - 1, max(2 * n + 1, 20)), tol=1e-12)
            order = np.argsort(lam)
            lam, phi = lam[order], phi[:, order]
        else:
            lam, phi = found
        # the vectors are M-orthonormal to the solver's tolerance; renormalize exactly
        phi = phi / np.sqrt(np.einsum("ij,ij->j", phi, M @ phi))
    if np.any(lam <= 0):
        raise DomainError("the stiffness matrix is not positive definite (a mechanism)",
                          quantity="stiffness")
    return np.sqrt(lam), phi


def _lanczos(K: sp.spmatrix, M: sp.spmatrix, n: int, lu: spla.SuperLU
             ) -> tuple[np.ndarray, np.ndarray] | None:
    """Shift-invert Lanczos about 0 with full M-reorthogonalization, no restarts.

    The Krylov space of ``K^-1 M`` from a fixed (seeded) start vector; the largest Ritz values
    ``theta`` of the tridiagonal matrix are ``1/lambda`` of the lowest modes, well separated, so
    a few dozen steps suffice. The loop uses einsum's own loops for the short products rather
    than threaded BLAS, whose start-up dominates at this size on a busy machine (ARPACK spends
    most of its time there). Returns ``None`` if the Ritz residuals do not fall below
    :data:`LANCZOS_TOL` within :data:`LANCZOS_MAXSTEPS` steps.
    """
    size = K.shape[0]
    m_max = min(size, LANCZOS_MAXSTEPS)
    V = np.empty((m_max, size))  # rows: M-orthonormal Lanczos vectors
    MV = np.empty((m_max, size))
    alpha = np.empty(m_max)
    beta = np.empty(m_max)
    v = np.random.default_rng(LANCZOS_SEED).standard_normal(size)
    Mv = M @ v
    nrm = np.sqrt(v @ Mv)
    v, Mv = v / nrm, Mv / nrm
    for j in range(m_max):
        V[j], MV[j] = v, Mv
        w = lu.solve(Mv)
        alpha[j] = w @ Mv
        for _ in range(2):  # classical Gram-Schmidt twice in the M inner product
            w -= np.einsum("ji,j->i", V[:j + 1], np.einsum("ji,i->j", MV[:j + 1], w))
        Mw = M @ w
        beta[j] = np.sqrt(max(w @ Mw, 0.0))
        steps = j + 1
        if steps >= n + 2 and (steps % 4 == 0 or beta[j] == 0.0 or steps == m_max):
            theta, S = sla.eigh_tridiagonal(alpha[:steps], beta[:steps - 1])
            top = np.argsort(theta)[::-1][:n]
            bound = np.abs(beta[j] * S[-1, top]) / theta[top]
            if np.all(bound <= LANCZOS_TOL):
                phi = np.einsum("ji,jk->ik", V[:steps], S[:, top])
                return 1.0 / theta[top], phi
        if beta[j] == 0.0:
            return None
        v, Mv = w / beta[j], Mw / beta[j]
    return None


def choose_masters(phi: np.ndarray, candidates: np.ndarray, n_masters: int) -> np.ndarray:
    """Pick ``n_masters`` of the ``candidates`` DOFs that keep ``Phi_a`` best conditioned.

    QR with column pivoting of ``Phi[candidates].T`` orders the candidate rows by how much
    independent modal information each adds (a standard choice for SEREP masters).
    """
    if n_masters > candidates.size:
        raise DomainError(f"asked for {n_masters} masters out of {candidates.size} candidates",
                          quantity="masters")
    _, _, piv = sla.qr(phi[candidates].T, pivoting=True, mode="economic")
    return np.sort(candidates[piv[:n_masters]])


@dataclass(frozen=True)
class Serep:
    """A SEREP reduction: masters, transformation and reduced matrices.

    Attributes
    ----------
    masters : numpy.ndarray
        Master DOF indices.
    T : numpy.ndarray
        (n_dof, n_masters) expansion: full displacements = ``T @ u_masters``.
    K, M : numpy.ndarray
        Reduced stiffness and mass (n_masters, n_masters).

    """

    masters: np.ndarray
    T: np.ndarray
    K: np.ndarray
    M: np.ndarray

    def frequencies(self) -> np.ndarray:
        """Circular frequencies of the reduced system [rad/s].

        Only meaningful when the masters are as many as the modes.
        """
        lam = sla.eigh(self.K, self.M, eigvals_only=True)
        return np.sqrt(np.abs(lam))


def serep(K: sp.spmatrix, M: sp.spmatrix, phi: np.ndarray, masters: np.ndarray) -> Serep:
    """SEREP reduction of ``(K, M)`` with the modes ``phi`` onto the DOFs ``masters``."""
    T = phi @ np.linalg.pinv(phi[masters])
    return Serep(np.asarray(masters), T, T.T @ (K @ T), T.T @ (M @ T))
