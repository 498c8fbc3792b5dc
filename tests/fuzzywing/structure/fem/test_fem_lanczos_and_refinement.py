"""The FE wing's own Lanczos iteration and the modal refinement on spring chains whose spectrum
is known in closed form: any scale of the pencil, a repeatable result, and the refinement of
modes handed over in the wrong order."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from fuzzywing.structure.fem import modal
from fuzzywing.structure.fem.assembly import StrainEnergyOperator


def _chain(n, k, m):
    """Fixed-free chain of ``n`` masses ``m`` on springs ``k``: ``K = R^T (k I) R`` with ``R``
    the springs' elongations, and ``lambda_j = 4 k/m sin^2((2j - 1) pi / (2 (2n + 1)))``
    (e.g. Meirovitch, Elements of Vibration Analysis, Sec. 6.6)."""
    R = sp.diags([np.ones(n), -np.ones(n - 1)], [0, -1], format="csr")
    W = k * sp.identity(n, format="csr")
    K = (R.T @ W @ R).tocsr()
    M = m * sp.identity(n, format="csr")
    j = np.arange(1, n + 1)
    lam = 4 * k / m * np.sin((2 * j - 1) * np.pi / (2 * (2 * n + 1))) ** 2
    return K, M, lam, StrainEnergyOperator(R, R.T.tocsr(), W)


def test_lanczos_on_a_stiff_chain_and_repeatably():
    # a stiff pencil: the Lanczos vectors K^-1 M v are short (|w|_M << 1)
    K, M, lam_ref, _ = _chain(400, 3e6, 2.0)
    lu = modal.factorize(K)
    lam, phi = modal._lanczos(K, M, 4, lu)
    np.testing.assert_allclose(lam, lam_ref[:4], rtol=1e-11)
    np.testing.assert_allclose(phi.T @ (M @ phi), np.eye(4), atol=1e-10)
    again = modal._lanczos(K, M, 4, lu)
    np.testing.assert_array_equal(again[0], lam)  # a fixed start vector: the same numbers
    np.testing.assert_array_equal(again[1], phi)


def test_refinement_sorts_modes_handed_over_in_the_wrong_order():
    K, M, lam_ref, energy = _chain(60, 5.0, 0.5)
    lam, phi = np.linalg.eigh(K.toarray() / 0.5)
    phi = phi[:, :3] / np.sqrt(0.5)  # M-orthonormal
    lam = lam[:3]
    # the estimates of modes 1 and 2 swapped: the Ritz step puts them back in order
    est = phi[:, [1, 0, 2]]
    out_lam, out_phi = modal.refine_modes(M, lam[[1, 0, 2]], est, modal.factorize(K), energy)
    np.testing.assert_allclose(out_lam, lam_ref[:3], rtol=1e-12)
    np.testing.assert_allclose(out_phi.T @ (M @ out_phi), np.eye(3), atol=1e-12)
    np.testing.assert_allclose(np.abs(np.einsum("ij,ij->j", phi, M @ out_phi)), 1.0,
                               rtol=1e-12)
    # mode 3 was handed over in place: its sign is the estimate's
    assert np.einsum("i,i->", phi[:, 2], M @ out_phi[:, 2]) > 0


def test_refined_modes_of_the_dense_and_sparse_paths():
    # with the strain-energy form the modes are refined with guard modes; near the size of the
    # model there is room for fewer guards, and as many modes as asked come back
    for size, counts in ((60, (1, 3, 57, 58, 59)), (400, (4,))):
        K, M, lam_ref, energy = _chain(size, 5.0, 0.5)
        assert (size <= modal.DENSE_LIMIT) == (size == 60)
        for n in counts:
            om, phi = modal.eigen(K, M, n, energy=energy)
            assert om.shape == (n,) and phi.shape == (size, n)
            np.testing.assert_allclose(om, np.sqrt(lam_ref[:n]), rtol=1e-10)
            np.testing.assert_allclose(phi.T @ (M @ phi), np.eye(n), atol=1e-10)
