"""The FE wing's solver layer and its declarations, against independent references.

DOF counts against the mesh itself; the sign of a determinant from the LU factors against
numpy's; permutation parity against a count of inversions; the eigen solvers against dense
LAPACK; the selectors against a field linear in x and y, which the linear triangles and the bay
constraint reproduce exactly; and the caching the docstrings promise (one factorization and one
eigen solve per sample).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from conftest import box_layout

from fuzzywing.exceptions import DomainError
from fuzzywing.schema import AREA, LENGTH
from fuzzywing.structure.fem import FEWing, Layout, Planform, generate_mesh, modal
from fuzzywing.structure.fem import wing as fem_wing
from fuzzywing.structure.fem.mesh import DOF_W, DOF_WMID

X_BOX = np.array([2e-3, 3e-3, 1e-4])  # skin, web thickness [m], bar area [m^2]


@pytest.fixture(scope="module")
def box_wing(box):
    return FEWing(box, X_BOX, 70e9, 2700.0, 0.3, 150.0, 400.0)


def _layouts():
    swept = Planform([0.0, 6.0, 12.0], [0.0, 3.0, 7.0], [0.0, 12.0], [9.0, 10.0])
    return [box_layout(),
            Layout(swept, [0.0, 0.3, 0.7, 1.0], [0.0, 0.5, 1.0], [0.0, 0.35, 1.0], 0.05),
            Layout(swept, [0.0, 1.0], np.linspace(0.0, 1.0, 4), [0.0, 0.2, 0.6, 1.0], 0.05)]


@pytest.mark.parametrize("level", [0, 1])
@pytest.mark.parametrize("which", [0, 1, 2])
def test_free_dof_count_is_that_of_the_mesh(which, level):
    lay = _layouts()[which]
    mesh = generate_mesh(lay, level)
    assert fem_wing.free_dof_count(lay.spar_fractions, lay.rib_fractions,
                                   lay.skin_region_fractions, level) == mesh.n_dof
    values = {"geometry.spar_fractions": lay.spar_fractions,
              "geometry.rib_fractions": lay.rib_fractions,
              "geometry.skin_region_fractions": lay.skin_region_fractions}
    assert fem_wing.free_dofs({"refinement": level}, values) == mesh.n_dof


def test_design_declarations_follow_the_skin_regions():
    values = {"geometry.skin_region_fractions": [0.0, 0.25, 0.5, 0.75, 1.0]}
    six = [f"x{i}" for i in range(1, 7)]
    assert fem_wing.design_names_error(six, values) is None
    assert fem_wing.design_dimensions(six, values) == {**{n: LENGTH for n in six[:5]},
                                                       "x6": AREA}
    assert fem_wing.design_names_error(six[:5], values) == (
        "the FE wing needs 6 design variables, in this order: 4 skin thicknesses (one per "
        "region of geometry.skin_region_fractions, root first), the web thickness and the bar "
        "area; found 5 (x1, x2, x3, x4, x5)")
    assert fem_wing.design_dimensions(six[:5], values) == {}
    assert fem_wing.design_names_error(six[:5], {}) is None  # reported as a missing key


def _parity_by_inversions(perm):
    n = len(perm)
    inv = sum(1 for i in range(n) for j in range(i + 1, n) if perm[i] > perm[j])
    return -1 if inv % 2 else 1


def test_permutation_parity_counts_inversions():
    rng = np.random.default_rng(5)
    cases = [np.arange(1), np.arange(2), np.array([1, 0]), np.array([1, 2, 0]),
             np.array([0, 2, 1, 3]), np.arange(9)[::-1]]
    cases += [rng.permutation(n) for n in (3, 5, 8, 17, 33, 64, 100) for _ in range(3)]
    for perm in cases:
        assert fem_wing._permutation_parity(perm) == _parity_by_inversions(list(perm))


def test_lu_determinant_sign_against_numpy():
    rng = np.random.default_rng(8)
    for shift in (-3.0, -1.0, 0.0, 1.0, 3.0):
        for _ in range(4):
            a = rng.normal(size=(30, 30)) + shift * np.diag(rng.choice([-1.0, 1.0], 30))
            sign, _ = np.linalg.slogdet(a)
            lu = fem_wing._factorize_aeroelastic(sp.csr_matrix(a))
            assert fem_wing._lu_det_sign(lu) == sign
    spd = sp.csr_matrix(np.eye(6) * 2.0 + 0.1)
    assert fem_wing._lu_det_sign(modal.factorize(spd)) == 1.0
    # an exactly zero pivot means a singular matrix: sign 0 (SuperLU itself refuses to
    # factorize such a matrix, so the factors are given here)
    zero = SimpleNamespace(U=sp.diags([1.0, 0.0, -2.0]), perm_r=np.arange(3), perm_c=np.arange(3))
    assert fem_wing._lu_det_sign(zero) == 0.0


def test_factorizations_keep_the_fill_low(box_wing):
    # module docstrings: the symmetric ordering with diagonal pivots gives about half the fill
    # of SuperLU's default (COLAMD, partial pivoting)
    K = box_wing.stiffness_sparse()
    coef = 1e3 * np.random.default_rng(1).random(box_wing.surface.n_points)
    A = box_wing.assembly
    Ka = K - A.w_points_t @ sp.diags(coef) @ A.wx_points
    for mat, lu in ((K, modal.factorize(K)), (Ka, fem_wing._factorize_aeroelastic(Ka))):
        default = spla.splu(sp.csc_matrix(mat))
        assert lu.L.nnz + lu.U.nnz < 0.7 * (default.L.nnz + default.U.nnz)
        x = np.random.default_rng(2).normal(size=mat.shape[0])
        np.testing.assert_allclose(mat @ lu.solve(x), x, atol=1e-8 * np.abs(x).max())


def test_one_factorization_serves_the_modes_and_the_solves(box, monkeypatch):
    count = []

    def counting(K):
        count.append(1)
        return modal.splu_for_test(K)

    monkeypatch.setattr(modal, "splu_for_test", modal.factorize, raising=False)
    monkeypatch.setattr(modal, "factorize", counting)
    monkeypatch.setattr(fem_wing, "factorize", counting)
    w = FEWing(box, X_BOX, 70e9, 2700.0, 0.3, 150.0, 400.0)
    w.modes(3)
    w.static_solve(np.ones((1, w.n_dof, 1)))
    assert len(count) == 1 and w._factor(0) is w._factor(0)


def test_modes_are_computed_once_and_checked(box):
    w = FEWing(box, X_BOX, 70e9, 2700.0, 0.3, 150.0, 400.0)
    first = w.modes(4)  # prefetch_modes = 4: one solve
    assert w.modes(4) is first
    two = w.modes(2)
    np.testing.assert_array_equal(two.omega, first.omega[:, :2])
    np.testing.assert_array_equal(two.shapes, first.shapes[:, :, :2])
    assert w.modes(6).n_modes == 6 and w.modes(6) is w.modes(6)
    with pytest.raises(DomainError) as info:
        w.modes(0)
    assert str(info.value) == "asked for 0 modes" and info.value.quantity == "modes"


def test_integer_loads_are_solved_as_floats(box_wing):
    F = np.zeros((1, box_wing.n_dof, 1), dtype=int)
    F[0, np.flatnonzero(box_wing.rigid_vector)[-5:], 0] = 1000
    ref = box_wing.static_solve(F.astype(float))
    np.testing.assert_array_equal(box_wing.static_solve(F), ref)
    coef = np.zeros((1, box_wing.surface.n_points), dtype=int)
    np.testing.assert_allclose(box_wing.solve_with_aero(coef, F), ref, rtol=1e-10,
                               atol=1e-14 * np.abs(ref).max())


def _linear_field(w, a, b, c):
    """Free-DOF vector of ``w = a + b x + c y`` on every w DOF (top and mid-plane nodes)."""
    m = w.mesh
    node = np.where(m.dof_kind == DOF_WMID, m.top_of_mid[np.minimum(m.dof_node, m.n_mid - 1)],
                    m.dof_node)
    field = a + b * m.x[node] + c * m.y[node]
    return np.where((m.dof_kind == DOF_W) | (m.dof_kind == DOF_WMID), field, 0.0)


def test_station_and_point_selectors_reproduce_a_linear_field():
    lay = _layouts()[1]
    w = FEWing(lay, [2e-3, 2e-3, 3e-3, 1e-4], 70e9, 2700.0, 0.3, 0.0, 0.0)
    pf = lay.planform
    a, b, c = 1e-3, -2e-4, 5e-4
    u = _linear_field(w, a, b, c)
    # the clamped root row is zero: the field is reproduced beyond the first row of elements
    assert w.mesh.eta[1] * pf.semispan < 3.7
    for y in (3.7, 8.0, pf.semispan):
        for f in (0.25, 0.5, 0.9):
            x = float(pf.x_le(y) + f * pf.chord(y))
            assert w.station_vector(y, chord_fraction=f)[0] @ u == pytest.approx(
                a + b * x + c * y, rel=1e-12)
            assert w.point_vector(x, y)[0] @ u == pytest.approx(a + b * x + c * y, rel=1e-12)
    np.testing.assert_array_equal(w.station_vector(0.0), 0.0)  # the root is clamped
    assert np.any(w.station_vector(0.5) != 0.0)  # inboard of the first rib, less than 1 m out
    np.testing.assert_array_equal(w.station_vector(pf.semispan * (1 + 5e-13)),
                                  w.station_vector(pf.semispan))
    for y in (-1e-6, pf.semispan * (1 + 1e-9)):
        with pytest.raises(DomainError) as info:
            w.station_vector(y)
        assert str(info.value).startswith(f"span station must lie in [0, {pf.semispan:g} m]")
        assert info.value.quantity == "station"
    with pytest.raises(DomainError) as info:
        w.point_vector(-5.0, 1.0)
    assert str(info.value) == "point (x=-5 m, y=1 m) lies outside the planform"
    assert info.value.quantity == "station"
    with pytest.raises(DomainError) as info:
        w.inertia_loads(np.ones(3))
    assert info.value.quantity == "accel_z"
    assert str(info.value).startswith("accel_z: expected a scalar or an array of 1 samples")


def test_eigen_limits_and_mechanisms(box_wing):
    K, M = box_wing.stiffness_sparse(), box_wing.mass_sparse()
    size = K.shape[0]
    om1, phi1 = modal.eigen(K, M, 1)
    om3, _ = modal.eigen(K, M, 3)
    assert om1.shape == (1,) and phi1.shape == (size, 1)
    assert om1[0] == pytest.approx(om3[0], rel=1e-10)
    for n in (0, size):
        with pytest.raises(DomainError) as info:
            modal.eigen(K, M, n)
        assert str(info.value) == f"asked for {n} modes of a {size}-DOF model"
        assert info.value.quantity == "modes"
    # the dense path (few DOFs): a zero eigenvalue is a mechanism; small positive ones are fine
    eye = sp.identity(4, format="csr")
    with pytest.raises(DomainError) as info:
        modal.eigen(sp.diags([0.0, 1.0, 2.0, 3.0]).tocsr(), eye, 2)
    assert str(info.value) == "the stiffness matrix is not positive definite (a mechanism)"
    assert info.value.quantity == "stiffness"
    om, phi = modal.eigen(sp.diags([0.25, 0.5, 2.0, 3.0]).tocsr(), eye, 2)
    np.testing.assert_allclose(om, [0.5, np.sqrt(0.5)], rtol=1e-14)


def _spring_chain(n, k=3.0, m=2.0):
    """Fixed-free chain of ``n`` equal masses ``m`` and springs ``k``, with its eigenvalues
    ``lambda_j = 4 k/m sin^2((2j - 1) pi / (2 (2n + 1)))`` (e.g. Meirovitch, Elements of
    Vibration Analysis, Sec. 6.6: the discrete string's characteristic equation)."""
    main = np.full(n, 2.0)
    main[-1] = 1.0
    K = k * sp.diags([main, -np.ones(n - 1), -np.ones(n - 1)], [0, -1, 1], format="csr")
    M = m * sp.identity(n, format="csr")
    j = np.arange(1, n + 1)
    return K, M, 4 * k / m * np.sin((2 * j - 1) * np.pi / (2 * (2 * n + 1))) ** 2


def test_sparse_paths_against_a_closed_form_spectrum(monkeypatch):
    K, M, lam_ref = _spring_chain(400)
    assert K.shape[0] > modal.DENSE_LIMIT
    lu = modal.factorize(K)
    # the Lanczos iteration alone: the n converged pairs and the next ``extra`` ones
    lam, phi = modal._lanczos(K, M, 4, lu, extra=3)
    assert lam.shape == (7,) and phi.shape == (K.shape[0], 7)
    np.testing.assert_allclose(lam[:4], lam_ref[:4], rtol=1e-11)
    np.testing.assert_allclose(phi[:, :4].T @ (M @ phi[:, :4]), np.eye(4), atol=1e-10)
    res = K @ phi[:, :4] - (M @ phi[:, :4]) * lam[:4]
    assert np.abs(res).max() < 1e-9 * np.abs(K @ phi[:, :4]).max()

    # it converges here, so ARPACK is not needed
    def no_arpack(*args, **kwargs):
        raise AssertionError("ARPACK called")

    monkeypatch.setattr(modal.spla, "eigsh", no_arpack)
    om, phi = modal.eigen(K, M, 3)
    np.testing.assert_allclose(om, np.sqrt(lam_ref[:3]), rtol=1e-11)
    np.testing.assert_allclose(phi.T @ (M @ phi), np.eye(3), atol=1e-12)
    monkeypatch.undo()
    # too few Lanczos steps: the ARPACK fall-back gives the same modes, as many as asked
    monkeypatch.setattr(modal, "LANCZOS_MAXSTEPS", 5)
    assert modal._lanczos(K, M, 2, lu) is None
    om, phi = modal.eigen(K, M, 2)
    assert om.shape == (2,) and phi.shape == (K.shape[0], 2)
    np.testing.assert_allclose(om, np.sqrt(lam_ref[:2]), rtol=1e-11)
    np.testing.assert_allclose(phi.T @ (M @ phi), np.eye(2), atol=1e-12)


def test_choose_masters_limits(box_wing):
    phi = box_wing.modes(3).shapes[0]
    cand = box_wing.mesh.transverse_dofs[:3]
    np.testing.assert_array_equal(modal.choose_masters(phi, cand, 3), cand)
    with pytest.raises(DomainError) as info:
        modal.choose_masters(phi, cand, 4)
    assert str(info.value) == "asked for 4 masters out of 3 candidates"
    assert info.value.quantity == "masters"
