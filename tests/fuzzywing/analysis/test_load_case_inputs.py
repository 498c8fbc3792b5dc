"""The shared pieces of the load cases: checked batch inputs, the heave-and-modes mass matrix,
stress recovery, and the modal basis of a structural model, against hand-built cases.

The structural model here is a stub whose every answer is written out by hand (a linear stress
``|S u|`` at one critical point, a station selector, an inertia load ``-M r``), so each result
of :mod:`fuzzywing.analysis._dynamics` has a closed form to meet.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from fuzzywing.analysis._dynamics import (
    batch_param,
    batch_size,
    gear_modal_data,
    half_airplane_mass,
    modal_basis,
    modal_data,
    rigid_modal_mass,
    stress_history,
)
from fuzzywing.exceptions import DomainError
from fuzzywing.units import G0

# -- batch_size, batch_param, modal_data, gear_modal_data ---------------------------------------


def test_batch_size_ignores_scalars_none_and_batches_of_one():
    assert batch_size(1.0, None, np.ones(1)) == 1
    assert batch_size(2.0, np.ones(4), np.ones((1, 3)), None) == 4
    assert batch_size(np.ones((5, 2)), 3.0) == 5
    with pytest.raises(DomainError) as err:
        batch_size(np.ones(3), np.ones(4))
    assert err.value.quantity == "batch" and "[3, 4]" in str(err.value)


def test_batch_param_broadcasts_and_copies():
    out = batch_param("x", 2, 3)
    assert out.dtype == float and out.shape == (3,)
    np.testing.assert_array_equal(out, [2.0, 2.0, 2.0])
    np.testing.assert_array_equal(batch_param("x", [1.5], 2), [1.5, 1.5])
    src = np.array([1.0, 2.0])
    got = batch_param("x", src, 2)
    got[0] = 9.0  # a writable array of its own, not a view of the input
    assert src[0] == 1.0
    # the edges of the sign checks: 0 is nonnegative but not positive
    np.testing.assert_array_equal(batch_param("x", [0.0, 1.0], 2, nonnegative=True), [0.0, 1.0])
    np.testing.assert_array_equal(batch_param("x", [1e-300], 1, positive=True), [1e-300])


@pytest.mark.parametrize("value,kw,text", [
    ("abc", {}, "x must be a number, got 'abc'"),
    (np.ones((2, 2)), {}, "x must be a scalar or have shape (2,), got (2, 2)"),
    (np.ones(3), {}, "x must be a scalar or have shape (2,), got (3,)"),
    ([1.0, np.inf], {}, "x must be finite"),
    ([1.0, 0.0], {"positive": True}, "x must be > 0, got 0"),
    ([-2.5, 1.0], {"nonnegative": True}, "x must be >= 0, got -2.5"),
])
def test_batch_param_rejects_bad_input_by_name(value, kw, text):
    with pytest.raises(DomainError) as err:
        batch_param("x", value, 2, **kw)
    assert err.value.quantity == "x"
    assert text in str(err.value)


def test_modal_data_shares_a_row_and_checks_shape_and_sign():
    np.testing.assert_array_equal(modal_data("om", [1.0, 2.0], 3, 2), [[1.0, 2.0]] * 3)
    np.testing.assert_array_equal(modal_data("om", [[1.0, 2.0]], 2, 2), [[1.0, 2.0]] * 2)
    per = np.array([[1.0, 2.0], [3.0, 4.0]])
    np.testing.assert_array_equal(modal_data("om", per, 2, 2), per)
    for bad in (np.ones(3), np.ones((3, 2)), np.ones((2, 2, 1))):
        with pytest.raises(DomainError) as err:
            modal_data("om", bad, 2, 2)
        assert err.value.quantity == "om" and "must have shape (2, 2)" in str(err.value)
    with pytest.raises(DomainError, match="must be finite"):
        modal_data("om", [1.0, np.nan], 2, 2)
    with pytest.raises(DomainError, match="zero frequency"):
        modal_data("om", [1.0, 0.0], 2, 2, positive=True)
    np.testing.assert_array_equal(modal_data("om", [1.0, 0.0], 1, 2), [[1.0, 0.0]])


def test_gear_modal_data_of_a_rigid_airplane_and_defaults():
    for om in (None, np.zeros((3, 0))):
        out = gear_modal_data(om, None, None, 3)
        assert all(a.shape == (3, 0) for a in out)
    om, cp, phi = gear_modal_data([10.0, 20.0], None, None, 2)
    np.testing.assert_array_equal(om, [[10.0, 20.0]] * 2)
    np.testing.assert_array_equal(cp, np.zeros((2, 2)))
    np.testing.assert_array_equal(phi, np.zeros((2, 2)))
    om, cp, phi = gear_modal_data([10.0], [3.0], [0.1], 2)
    np.testing.assert_array_equal(cp, [[3.0], [3.0]])
    np.testing.assert_array_equal(phi, [[0.1], [0.1]])
    for bad, name in (({"omega": [0.0]}, "omega"), ({"coupling": [np.nan]}, "coupling"),
                      ({"gear_shape": [1.0, 2.0]}, "gear_shape")):
        kw = {"omega": [10.0], "coupling": [3.0], "gear_shape": [0.1], **bad}
        with pytest.raises(DomainError) as err:
            gear_modal_data(kw["omega"], kw["coupling"], kw["gear_shape"], 2)
        assert err.value.quantity == name


# -- rigid_modal_mass ------------------------------------------------------------------------


def test_rigid_modal_mass_is_the_kinetic_energy_matrix():
    # T = (M z'^2 + 2 z' L.q' + q'.q') / 2 for u = r z + Phi q, Phi^T M Phi = I, L = Phi^T M r
    mg = rigid_modal_mass(np.array([10.0, 20.0]), np.array([[1.0, 2.0], [0.5, -1.0]]))
    np.testing.assert_array_equal(mg[0], [[10.0, 1.0, 2.0], [1.0, 1.0, 0.0], [2.0, 0.0, 1.0]])
    np.testing.assert_array_equal(mg[1], [[20.0, 0.5, -1.0], [0.5, 1.0, 0.0], [-1.0, 0.0, 1.0]])
    # sum L_i^2 = 5 = M: the airframe's share would be zero, which is refused
    with pytest.raises(DomainError) as err:
        rigid_modal_mass(np.array([5.0]), np.array([[1.0, 2.0]]))
    assert err.value.quantity == "mass" and "sum(L_i^2)" in str(err.value)
    rigid_modal_mass(np.array([5.0 + 1e-9]), np.array([[1.0, 2.0]]))  # just above: accepted


# -- stress_history ---------------------------------------------------------------------------


def test_stress_history_of_coefficients_and_of_a_callable():
    q = np.array([[[1.0, -2.0, 0.5], [3.0, 1.0, -1.0]]])  # (B=1, n=2, k=3)
    # |c . q| with c = (2, -1): |2 - 3|, |-4 - 1|, |1 + 1|
    np.testing.assert_array_equal(stress_history(np.array([[2.0, -1.0]]), q), [[1.0, 5.0, 2.0]])
    # two points, the larger magnitude per time: point 2 is q_1 + q_2 = (4, -1, -0.5)
    c3 = np.array([[[2.0, -1.0], [1.0, 1.0]]])
    np.testing.assert_array_equal(stress_history(c3, q), [[4.0, 5.0, 2.0]])
    np.testing.assert_array_equal(stress_history(lambda x: x[:, 0, :] * 2.0, q),
                                  [[2.0, -4.0, 1.0]])
    with pytest.raises(DomainError) as err:
        stress_history(lambda x: x[:, 0, :2], q)
    assert err.value.quantity == "stress" and "(1, 2)" in str(err.value)
    assert "expected (1, 3)" in str(err.value)
    with pytest.raises(DomainError) as err:
        stress_history(np.ones(2), q)
    assert err.value.quantity == "stress" and "(2,)" in str(err.value)


# -- ModalBasis and modal_basis of a hand-built structural model ------------------------------


class _LinearStressModel:
    """Three DOFs, stress ``|S u|`` at one critical point (the largest over two rows).

    ``inertia_loads(a) = -M r a`` with a diagonal mass ``M`` and ``r`` the unit translation of
    every DOF, the tip the third DOF, stations selecting DOF 0 (y < 1) or DOF 1 (y >= 1).
    """

    def __init__(self, s_rows: np.ndarray, masses: np.ndarray, omega: np.ndarray,
                 shapes: np.ndarray) -> None:
        self.s_rows = s_rows                        # (S, 3)
        self.masses = masses                        # (3,)
        self.batch = shapes.shape[0]
        self.tip_vector = np.broadcast_to([0.0, 0.0, 1.0], (self.batch, 3))
        self._omega, self._shapes = omega, shapes
        self.structural_mass = np.full(self.batch, 100.0)
        self.attached_mass = np.full(self.batch, 20.0)

    def stress(self, u: np.ndarray) -> np.ndarray:
        return np.abs(np.einsum("sd,bd...->bs...", self.s_rows, u)).max(axis=1)

    def inertia_loads(self, a: np.ndarray) -> np.ndarray:
        return -self.masses[None, :] * np.asarray(a)[:, None]

    def station_vector(self, y):
        y = np.broadcast_to(np.asarray(y, float), (self.batch,))
        out = np.zeros((self.batch, 3))
        out[np.arange(self.batch), np.where(y < 1.0, 0, 1)] = 1.0
        return out

    def modes(self, n: int):
        return SimpleNamespace(omega=self._omega[:, :n], shapes=self._shapes[:, :, :n])


def _stub(s_rows=((1.0, 2.0, -1.0),)):
    shapes = np.array([[[1.0, 0.5], [2.0, -1.0], [0.5, 3.0]],
                       [[-1.0, 1.0], [1.0, 1.0], [2.0, 0.0]]])  # (B=2, 3 DOFs, 2 modes)
    omega = np.array([[10.0, 30.0], [12.0, 40.0]])
    return _LinearStressModel(np.array(s_rows, float), np.array([1.0, 2.0, 4.0]), omega, shapes)


def test_modal_basis_of_a_stub_model():
    model = _stub()
    basis = modal_basis(model, 2)
    # L = Phi^T M r: sample 0 mode 0: 1*1 + 2*2 + 4*0.5 = 7; mode 1: 0.5 - 2 + 12 = 10.5
    np.testing.assert_allclose(basis.coupling, [[7.0, 10.5], [9.0, 3.0]])
    np.testing.assert_array_equal(basis.tip, [[0.5, 3.0], [2.0, 0.0]])
    np.testing.assert_array_equal(basis.omega, model._omega)
    # stations: y < 1 reads DOF 0, y >= 1 DOF 1 (per sample)
    np.testing.assert_array_equal(basis.at_station(np.array([0.5, 1.0])),
                                  [[1.0, 0.5], [1.0, 1.0]])
    one = modal_basis(model, 1)
    assert one.shapes.shape == (2, 3, 1)
    np.testing.assert_allclose(one.coupling, [[7.0], [9.0]])
    with pytest.raises(DomainError) as err:
        modal_basis(model, 0)
    assert err.value.quantity == "modes"
    # precomputed modes are truncated to n, not recomputed
    pre = SimpleNamespace(truncate=lambda n: SimpleNamespace(omega=model._omega[:, :n] * 2,
                                                             shapes=model._shapes[:, :, :n]))
    np.testing.assert_array_equal(modal_basis(model, 1, pre).omega, [[20.0], [24.0]])


def test_basis_displacement_and_stress_of_modal_histories():
    model = _stub()
    basis = modal_basis(model, 2)
    q = np.array([[[1.0, 0.0], [0.0, 2.0]], [[1.0, -1.0], [1.0, 1.0]]])  # (B, n, k)
    # u = Phi q; sample 0 at time 1: Phi[:, 1] * 2 = (1, -2, 6); S u = 1 - 4 - 6 = -9
    u = np.einsum("bdn,bnk->bdk", model._shapes, q)
    np.testing.assert_allclose(basis.displacement(model.tip_vector, q), u[:, 2, :])
    np.testing.assert_allclose(basis.stress(q)[0], [np.abs(1 + 4 - 0.5), 9.0])
    assert basis.stress_components is None


def test_basis_stress_through_stress_components():
    # a model with linear stress components: the basis forms them per mode once and the
    # magnitude per time, the same as the model's stress of Phi q
    class Components(_LinearStressModel):
        def stress_components(self, u):
            return np.einsum("sd,bd...->bs...", self.s_rows, u)

        def stress_of_components(self, c):
            return np.abs(c).max(axis=1)

    base = _stub(((1.0, 2.0, -1.0), (0.0, 1.0, 3.0)))
    model = Components(base.s_rows, base.masses, base._omega, base._shapes)
    basis = modal_basis(model, 2)
    np.testing.assert_allclose(basis.stress_components,
                               np.einsum("sd,bdn->bsn", model.s_rows, model._shapes))
    q = np.random.default_rng(1).normal(size=(2, 2, 5))
    u = np.einsum("bdn,bnk->bdk", model._shapes, q)
    np.testing.assert_allclose(basis.stress(q), base.stress(u), rtol=1e-14)


def test_signed_stress_coefficients_recover_the_signs_of_a_linear_stress():
    # stress |s . u| at one point: |s_i| = stress(phi_i) and the signs of s . phi_i relative to
    # the mode of largest stress; sample 0: s . phi = (1 + 4 - 0.5, 0.5 - 2 - 3) = (4.5, -4.5),
    # sample 1: (-1 + 2 - 2, 1 + 2 - 0) = (-1, 3), both up to one common sign
    model = _stub()
    coef = modal_basis(model, 2).signed_stress_coefficients()
    assert coef.shape == (2, 1, 2)
    exact = np.einsum("sd,bdn->bsn", model.s_rows, model._shapes)
    ratio = coef / exact
    np.testing.assert_allclose(np.abs(coef), np.abs(exact))
    np.testing.assert_allclose(ratio, ratio[:, :, :1] * np.ones((1, 1, 2)))  # one sign per sample
    # a mode of zero stress at the point keeps coefficient 0
    model.s_rows = np.array([[0.0, 0.0, 1.0]])
    model._shapes = model._shapes.copy()
    model._shapes[:, 2, 1] = 0.0
    coef = modal_basis(model, 2).signed_stress_coefficients()
    np.testing.assert_allclose(coef[:, 0, 1], 0.0)
    np.testing.assert_allclose(np.abs(coef[:, 0, 0]), [0.5, 2.0])
    # one mode: its magnitude, positive
    np.testing.assert_allclose(modal_basis(_stub(), 1).signed_stress_coefficients()[:, 0, 0],
                               [4.5, 1.0])


def test_half_airplane_mass_is_half_the_gross_weight_over_g():
    model = _stub()
    stated = half_airplane_mass(model, {"masses.gross_weight": np.array([2 * G0 * 300.0])}, {})
    np.testing.assert_allclose(stated, [300.0, 300.0])
