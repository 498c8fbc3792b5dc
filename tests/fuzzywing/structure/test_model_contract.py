"""The shared structural-model layer: modal results, the determinant-sign solve, the registry,
and the heave and twist shares of mode shapes against closed forms."""

from __future__ import annotations

import numpy as np
import pytest

import fuzzywing.structure as structure
from fuzzywing.exceptions import UnknownNameError
from fuzzywing.structure import beam as beam_module
from fuzzywing.structure.base import ModalResult, StructuralModel, solve_with_det_sign
from fuzzywing.structure.beam import BeamWing
from fuzzywing.structure.fem import wing as fem_wing
from fuzzywing.structure.modeshares import ModeShares, strip_shares


def _result(b=2, n=4, dof=5, kinds=True):
    rng = np.random.default_rng(0)
    k = np.array([[f"mode {i}" for i in range(n)]] * b) if kinds else None
    return ModalResult(np.sort(rng.random((b, n)), axis=1), rng.random((b, dof, n)),
                       tuple(f"mode {i}" for i in range(n)), k)


def test_truncate_keeps_the_first_modes_with_their_names():
    r = _result()
    t = r.truncate(2)
    np.testing.assert_array_equal(t.omega, r.omega[:, :2])
    np.testing.assert_array_equal(t.shapes, r.shapes[:, :, :2])
    assert t.labels == ("mode 0", "mode 1")
    np.testing.assert_array_equal(t.kinds, r.kinds[:, :2])
    assert _result(kinds=False).truncate(3).kinds is None
    with pytest.raises(ValueError, match=r"^asked for 5 modes, only 4 computed$"):
        r.truncate(5)
    np.testing.assert_allclose(r.frequency_hz, r.omega / (2 * np.pi), rtol=1e-15)


@pytest.mark.parametrize("b", [1, 2, 3])
@pytest.mark.parametrize("n", [1, 4])
def test_solve_with_det_sign_matches_the_determinant(b, n):
    rng = np.random.default_rng(10 * b + n)
    for _ in range(20):  # random matrices: both signs, pivoting rows
        kmat = rng.normal(size=(b, n, n))
        rhs = rng.normal(size=(b, n, 2))
        u, sign = solve_with_det_sign(kmat, rhs)
        assert u.shape == (b, n, 2) and sign.shape == (b,)
        np.testing.assert_array_equal(sign, np.sign(np.linalg.det(kmat)))
        np.testing.assert_allclose(kmat @ u, rhs, atol=1e-9 * np.abs(rhs).max())
    # a row interchange with a negative pivot: det [[0, 1], [-1, 0]] = +1
    u, sign = solve_with_det_sign(np.array([[[0.0, 1.0], [-1.0, 0.0]]]), np.ones((1, 2, 1)))
    assert sign[0] == 1.0
    np.testing.assert_allclose(u[0, :, 0], [-1.0, 1.0])


def test_singular_matrix_is_refused_as_numpy_does():
    # the first column vanishes: LAPACK getrf reports the first pivot as exactly zero
    with pytest.raises(np.linalg.LinAlgError, match="^Singular matrix$"):
        solve_with_det_sign(np.array([[[0.0, 0.0], [0.0, 1.0]]]), np.ones((1, 2, 1)))


def test_registry_and_declarations():
    reg = structure._ModelRegistry({"beam": "fuzzywing.structure.beam:build"})
    assert list(reg) == ["beam"] and len(reg) == 1
    reg.register("twin", beam_module.build)
    assert list(reg) == ["beam", "twin"] and reg["twin"] is beam_module.build
    assert reg["beam"] is beam_module.build  # resolved from its "module:function"
    with pytest.raises(UnknownNameError) as info:
        reg["plate"]
    assert str(info.value) == "unknown structural model 'plate'; available: beam, twin"
    assert structure.declarations("beam") is beam_module
    assert structure.declarations("fem") is fem_wing
    assert structure.declarations("plate") is None


def _beam(n=5):
    return BeamWing(2.0, 0.3, 10.0, 70e9, 27e9, 2700.0, 0.1, n_elements=n)


def test_beam_mode_shares_of_modes_and_of_their_combinations():
    m = _beam()
    r = m.modes(6)
    sh = m.mode_shares(r.shapes)
    bending = np.array([k.startswith("bending") for k in r.kinds[0]])
    np.testing.assert_array_equal(sh.heave[0], np.where(bending, 1.0, 0.0))
    np.testing.assert_array_equal(sh.twist[0], np.where(bending, 0.0, 1.0))
    # mass-normalized modes are M-orthonormal: a phi_bend + c phi_tors has kinetic energy
    # a^2 + c^2, of which a^2 is heave and c^2 twist
    ib, it = int(np.argmax(bending)), int(np.argmin(bending))
    a, c = 0.6, -1.7
    mix = a * r.shapes[:, :, ib] + c * r.shapes[:, :, it]
    shapes = np.stack([mix, 3.0 * mix, np.zeros_like(mix)], axis=2)
    sh = m.mode_shares(shapes)
    np.testing.assert_allclose(sh.heave[0, :2], a**2 / (a**2 + c**2), rtol=1e-12)
    np.testing.assert_allclose(sh.twist[0, :2], c**2 / (a**2 + c**2), rtol=1e-12)
    assert sh.heave[0, 2] == 0.0 and sh.twist[0, 2] == 0.0  # no motion, no shares
    np.testing.assert_allclose(sh.rest[0], [0.0, 0.0, 1.0], atol=1e-12)
    # the kinetic energy of each part is that of the consistent mass matrix on its DOFs
    mm = m.mass_matrix()[0]
    nb = 2 * m.n_elements
    ke_b = mix[0, :nb] @ mm[:nb, :nb] @ mix[0, :nb]
    assert sh.heave[0, 0] == pytest.approx(ke_b / (mix[0] @ mm @ mix[0]), rel=1e-12)


def test_the_default_mode_shares_is_not_implemented():
    with pytest.raises(NotImplementedError) as info:
        StructuralModel.mode_shares(_beam(), np.zeros((1, 15, 1)))
    assert str(info.value) == ("the BeamWing model does not split its modes into heave and "
                               "twist (StructuralModel.mode_shares)")


def test_strip_shares_by_the_parallel_axis_theorem():
    # two strips of three points each; strip 1 has unequal masses (its mass centre off the
    # middle point); a single point in strip 2 cannot twist
    x = np.array([0.0, 1.0, 2.0, 0.0, 1.0, 3.0, 5.0])
    mass = np.array([1.0, 2.0, 1.0, 2.0, 1.0, 1.0, 4.0])
    strip = np.array([0, 0, 0, 1, 1, 1, 2])
    xbar = np.array([(mass[strip == s] * x[strip == s]).sum() / mass[strip == s].sum()
                     for s in range(3)])
    d = 0.7  # rotation about an axis a distance d ahead of each strip's mass centre
    rot = x - (xbar[strip] - d)
    plunge = np.ones(7)
    w = np.stack([plunge, x - xbar[strip], rot, np.where(strip == 2, 1.0, 0.0)], axis=1)
    heave, twist = strip_shares(w, mass, x, strip)
    np.testing.assert_allclose(heave[:2], [1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(twist[:2], [0.0, 1.0], atol=1e-15)
    # the pitch inertia of the strips that can twist, I_s, and the heave of every strip with
    # M_s d^2 (parallel axes): twist share sum I_s / sum (I_s + M_s d^2) over all the mass
    m_s = np.array([mass[strip == s].sum() for s in range(3)])
    i_s = np.array([(mass[strip == s] * (x[strip == s] - xbar[s]) ** 2).sum() for s in range(3)])
    total = (i_s + m_s * d**2).sum()
    assert twist[2] == pytest.approx(i_s.sum() / total, rel=1e-13)
    assert heave[2] == pytest.approx((m_s * d**2).sum() / total, rel=1e-13)
    assert heave[3] == pytest.approx(1.0) and twist[3] == 0.0
    sh = ModeShares(heave=np.array([[0.3]]), twist=np.array([[0.5]]))
    np.testing.assert_allclose(sh.rest, [[0.2]], rtol=1e-15)


def test_strip_shares_are_ratios_without_invalid_operations():
    # the shares do not depend on the units of mass, length or displacement; strips without
    # mass, without pitch inertia or without motion contribute nothing (no 0/0 on the way)
    x = np.array([0.0, 1.0, 2.0, 0.5, 1.5, 4.0, 4.0, 7.0])
    mass = np.array([1.0, 2.0, 1.0, 3.0, 1.0, 2.0, 2.0, 0.0])
    strip = np.array([0, 0, 0, 1, 1, 2, 2, 3])  # strip 2 at one x, strip 3 without mass
    rng = np.random.default_rng(4)
    w = rng.normal(size=(8, 3))
    w[:, 2] = 0.0  # no motion at all
    with np.errstate(all="raise"):
        ref = strip_shares(w, mass, x, strip)
        small = strip_shares(1e-3 * w, 1e-2 * mass, 1e-2 * x, strip)
    for a, b in zip(ref, small, strict=True):
        np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-15)
    assert ref[0][2] == 0.0 and ref[1][2] == 0.0
    # by hand: strips 0 and 1 split into heave and twist about their mass centres, strip 2
    # (one x) is all heave, strip 3 carries nothing
    heave = twist = 0.0
    for s in range(2):
        sel = strip == s
        ms = mass[sel].sum()
        xb = (mass[sel] * x[sel]).sum() / ms
        d = x[sel] - xb
        heave += (mass[sel] @ w[sel, 0]) ** 2 / ms
        twist += ((mass[sel] * d) @ w[sel, 0]) ** 2 / (mass[sel] @ d**2)
    heave += (mass[strip == 2] @ w[strip == 2, 0]) ** 2 / mass[strip == 2].sum()
    total = mass @ w[:, 0] ** 2
    assert ref[0][0] == pytest.approx(heave / total, rel=1e-12)
    assert ref[1][0] == pytest.approx(twist / total, rel=1e-12)
    empty = strip_shares(np.zeros((0, 2)), np.zeros(0), np.zeros(0), np.zeros(0, dtype=int))
    np.testing.assert_array_equal(empty[0], [0.0, 0.0])
    np.testing.assert_array_equal(empty[1], [0.0, 0.0])
