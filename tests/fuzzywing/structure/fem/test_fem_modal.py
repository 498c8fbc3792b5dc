"""Modal analysis of the FE wing: eigen solvers, orthogonality, SEREP, mesh convergence."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from fuzzywing.exceptions import DomainError
from fuzzywing.structure import build_model
from fuzzywing.structure.fem import eigen
from fuzzywing.structure.fem.modal import serep


@pytest.fixture(scope="module")
def wing(example2):
    return build_model(example2, example2.design.x0[None], example2.nominal())


def test_modes_are_mass_normalized_and_stiffness_orthogonal(wing):
    res = wing.modes(6)
    phi, om = res.shapes[0], res.omega[0]
    K, M = wing.stiffness_sparse(), wing.mass_sparse()
    np.testing.assert_allclose(phi.T @ (M @ phi), np.eye(6), atol=1e-10)
    np.testing.assert_allclose(phi.T @ (K @ phi), np.diag(om**2), rtol=1e-9, atol=1e-8 * om[-1]**2)
    assert np.all(np.diff(om) > 0)
    # residual of each eigenpair
    r = K @ phi - (M @ phi) * om**2
    assert np.abs(r).max() < 1e-8 * np.abs(K @ phi).max()


def test_sparse_shift_invert_matches_dense(example2):
    import scipy.sparse.linalg as spla

    from fuzzywing.structure.fem import layout_from_problem
    from fuzzywing.structure.fem.wing import FEWing

    m = FEWing(layout_from_problem(example2), example2.design.x0, 70e9, 2700.0, 0.33,
               2000.0, 9000.0, subdivisions=(1, 2))
    K, M = m.stiffness_sparse(), m.mass_sparse()
    lam = sla.eigh(K.toarray(), M.toarray(), eigvals_only=True, subset_by_index=[0, 4])
    lam_s = np.sort(spla.eigsh(K, k=5, M=M, sigma=0.0)[0])
    # the dense solver resolves the lowest eigenvalues of this stiff (posts, webs) pencil only to
    # ~cond(K) * eps relative to the largest: 1e-7 is its accuracy here, not the method's
    np.testing.assert_allclose(np.sqrt(lam_s), np.sqrt(lam), rtol=1e-7)
    np.testing.assert_allclose(eigen(K, M, 5)[0], np.sqrt(lam), rtol=1e-7)
    with pytest.raises(DomainError):
        eigen(K, M, K.shape[0])


@pytest.mark.parametrize("n", [2, 4, 6])
def test_serep_with_as_many_masters_as_modes_is_exact(wing, n):
    red = wing.serep(n)
    # the masters are transverse DOFs (the paper keeps only those)
    assert np.all(np.isin(red.masters, wing.mesh.transverse_dofs))
    om = wing.modes(n).omega[0]
    np.testing.assert_allclose(np.sort(red.frequencies()), om, rtol=1e-8)
    # expansion reproduces the modes from their master values
    phi = wing.modes(n).shapes[0]
    np.testing.assert_allclose(red.T @ phi[red.masters], phi, atol=1e-9 * np.abs(phi).max())


def test_serep_with_more_masters_is_rank_deficient(wing):
    phi = wing.modes(4).shapes[0]
    masters = wing.mesh.transverse_dofs[::25][:12]
    red = serep(wing.stiffness_sparse(), wing.mass_sparse(), phi, masters)
    s = np.linalg.svd(red.K, compute_uv=False)
    assert np.sum(s > 1e-8 * s[0]) == 4  # rank = number of kept modes


def test_transverse_dofs_are_about_a_third(wing):
    # the paper: "reducing its order to one-third" by keeping the transverse DOFs
    frac = wing.mesh.transverse_dofs.size / wing.n_dof
    assert 0.2 < frac < 0.4


def test_default_mesh_is_converged_to_two_percent(example2):
    # issue: the first four frequencies and the flutter Mach number change by less than 2 % on
    # the next refinement level
    import fuzzywing

    runs = []
    for level in (example2.options["refinement"], example2.options["refinement"] + 1):
        r = fuzzywing.analyze(example2, options={"refinement": level},
                              analyses=("modal", "flutter"))
        m = build_model(fuzzywing.kernel.dataclasses.replace(
            example2, options={**example2.options, "refinement": level}),
            example2.design.x0[None], example2.nominal())
        runs.append((m.modes(4).omega[0], float(r["flutter_mach"][0]), m.n_dof))
    (om0, mf0, n0), (om1, mf1, n1) = runs
    assert n1 > 3 * n0
    np.testing.assert_array_less(np.abs(om0 / om1 - 1), 0.02)
    assert abs(mf0 / mf1 - 1) < 0.02


def test_lanczos_matches_arpack_and_falls_back(wing, monkeypatch):
    import scipy.sparse.linalg as spla

    import fuzzywing.structure.fem.modal as modal

    K, M = wing.stiffness_sparse(), wing.mass_sparse()
    assert K.shape[0] > modal.DENSE_LIMIT  # the sparse path
    lam = np.sort(spla.eigsh(K, k=6, M=M, sigma=0.0, tol=1e-14)[0])
    om, phi = eigen(K, M, 6)
    # both solvers sit at the round-off floor of this pencil (~1e-9 relative residual)
    np.testing.assert_allclose(om, np.sqrt(lam), rtol=1e-8)
    # too few Lanczos steps: the restarted ARPACK iteration takes over, same answer
    monkeypatch.setattr(modal, "LANCZOS_MAXSTEPS", 5)
    assert modal._lanczos(K, M, 6, modal.factorize(K)) is None
    om2, phi2 = eigen(K, M, 6)
    np.testing.assert_allclose(om2, om, rtol=1e-8)
    np.testing.assert_allclose(np.abs(np.einsum("ij,ij->j", phi, M @ phi2)), 1.0, atol=1e-6)
