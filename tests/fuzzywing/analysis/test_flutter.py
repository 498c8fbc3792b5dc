"""Flutter: typical-section closed forms, an independent state-space check, the beam wing."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize

import fuzzywing as fw
from fuzzywing.analysis.flutter import (
    DIVERGENCE,
    FLUTTER,
    STABLE_TO_LIMIT,
    UNSTABLE_AT_START,
    AeroelasticSystem,
    divergence_mach,
    find_flutter,
    track_modes,
)
from fuzzywing.atmosphere import air_data
from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import AeroSurface, ModalResult, StructuralModel
from fuzzywing.structure.beam import CHORD_POINTS, CHORD_SIGN, CHORD_WEIGHTS

GAMMA = 1.4
RHO, A = 0.2, 300.0  # air data of the typical-section tests [kg/m^3, m/s]


class TypicalSection(StructuralModel):
    """Rigid double-wedge strip (span ``s``) on heave and pitch springs; DOFs (h, alpha).

    Elastic axis at mid-chord; the centre of gravity ``d`` aft of it.
    """

    def __init__(self, chord=2.0, tau=0.05, span=1.0, mass=200.0, radius=0.5, d=0.0,
                 k_h=2.0e5, k_a=4.0e5):
        self.batch, self.n_dof = 1, 2
        self.c, self.s, self.d = chord, span, d
        i_cg = mass * (radius * chord / 2) ** 2
        self._m = np.array([[mass, -mass * d], [-mass * d, i_cg + mass * d**2]])
        self._k = np.diag([k_h, k_a])
        x = chord * CHORD_POINTS[None, :]
        self.surface = AeroSurface(x=x, y=np.zeros_like(x),
                                   area=(span * chord * CHORD_WEIGHTS)[None, :],
                                   thickness_slope=(tau * CHORD_SIGN)[None, :],
                                   chord=np.full_like(x, chord),
                                   pitch_axis_x=np.array([chord / 2]))
        self.tip_vector = np.array([[1.0, 0.0]])
        self.structural_mass = np.array([mass])
        self.attached_mass = np.zeros(1)
        self._arm = chord / 2 - x  # x_ea - x

    def mass_matrix(self):
        return self._m[None]

    def stiffness_matrix(self):
        return self._k[None]

    def modes(self, n):
        lam, phi = scipy.linalg.eigh(self._k, self._m)
        return ModalResult(np.sqrt(lam)[None, :n], phi[None, :, :n])

    def static_solve(self, F):
        return np.linalg.solve(self._k, F)

    def point_displacement(self, u):
        w = u[:, 0:1, :] + self._arm[:, :, None] * u[:, 1:2, :]
        return w, np.broadcast_to(-u[:, 1:2, :], w.shape)

    def point_loads(self, f):
        return np.stack([f.sum(axis=1), np.einsum("bpk,bp->bk", f, self._arm)], axis=1)

    def stress(self, u):
        return np.abs(u[:, 0, :])

    def station_vector(self, y):
        return np.array([[1.0, 0.0]])

    def inertia_loads(self, accel_z):
        return -self._m[None, :, 0] * np.asarray(accel_z)[:, None]


def system_of(model, order=2, zeta=0.0, n=None):
    modal = model.modes(n or model.n_dof)
    return AeroelasticSystem.from_model(model, modal, np.array([RHO]), np.array([A]),
                                        order=order, gamma=GAMMA, damping_ratio=zeta)


def hurwitz_last(coeffs):
    """Delta_{N-1}: the determinant of the leading (N-1) x (N-1) Hurwitz matrix (B, N+1).

    H_ij = a_(2j - i + 1) (0-based, zero outside 0..N), Hurwitz's definition (Gantmacher,
    *Theory of Matrices* II, Ch. XV), evaluated by LU (numpy.linalg.det).
    """
    b, n1 = coeffs.shape
    n = n1 - 1
    i, j = np.indices((n - 1, n - 1))
    k = 2 * j - i + 1
    padded = np.concatenate([coeffs, np.zeros((b, 1))], axis=1)
    return np.linalg.det(padded[:, np.where((k >= 0) & (k <= n), k, n + 1)])


def hand_state_matrix(ts, mach, order):
    """State matrix in (h, alpha) from the chord integrals of piston theory worked by hand.

    F_h = -2 rho a s [c h' + E alpha' - U c alpha], F_a = -2 rho a s [E h' + c^3/12 alpha'
    - U E alpha], E = (gamma+1) M tau c^2 / 8 for second order (0 for first).
    """
    c, s, u = ts.c, ts.s, mach * A
    tau = ts.surface.thickness_slope[0, 0]
    e = (GAMMA + 1) * mach * tau * c**2 / 8 if order >= 2 else 0.0
    ka = 2 * RHO * A * s * np.array([[0.0, -u * c], [0.0, -u * e]])
    da = 2 * RHO * A * s * np.array([[c, e], [e, c**3 / 12]])
    minv = np.linalg.inv(ts._m)
    return np.block([[np.zeros((2, 2)), np.eye(2)], [-minv @ (ts._k + ka), -minv @ da]])


def test_typical_section_divergence_closed_form():
    # k_alpha = q S C_La e with C_La = 4/M, e = (gamma+1) M tau c / 8 (second-order AC shift):
    # q_D = 2 k_alpha / (S (gamma+1) tau c), independent of M; M_D = sqrt(2 q_D / (rho a^2))
    ts = TypicalSection(tau=0.05, k_a=4.0e5, k_h=2.0e7)
    q_d = 2 * 4.0e5 / (ts.s * ts.c * (GAMMA + 1) * 0.05 * ts.c)
    m_d = np.sqrt(2 * q_d / (RHO * A**2))
    assert divergence_mach(system_of(ts), mach_max=40.0)[0] == pytest.approx(m_d, rel=1e-9)


@pytest.mark.parametrize("order", [2, 3])
def test_typical_section_flutter_matches_independent_state_space(order):
    ts = TypicalSection(d=0.1, tau=0.04)
    res = find_flutter(system_of(ts, order), mach_max=40.0)
    assert res.found[0] and res.kind[0] == FLUTTER
    if order == 3:  # hand matrices are second order; third order only checked for a result
        return

    def growth(m):
        return np.linalg.eigvals(hand_state_matrix(ts, m, 2)).real.max()

    grid = np.linspace(1.0, 40.0, 400)
    j = np.flatnonzero([growth(m) > 0 for m in grid])[0]
    ref = scipy.optimize.brentq(growth, grid[j - 1], grid[j], xtol=1e-12)
    assert res.mach[0] == pytest.approx(ref, rel=1e-7)
    lam = np.linalg.eigvals(hand_state_matrix(ts, ref, 2))
    assert res.frequency[0] == pytest.approx(abs(lam[np.argmax(lam.real)].imag), rel=1e-5)


@pytest.mark.parametrize("zeta", [0.025, 0.08])
def test_damped_typical_section_flutter_matches_independent_state_space(zeta):
    # modal damping zeta on both modes, built here in the physical coordinates (h, alpha):
    # C = M Phi diag(2 zeta omega) Phi^T M for mass-normalized modes Phi (the damping matrix
    # whose modal form is diag(2 zeta omega)); the search works in modal coordinates instead
    ts = TypicalSection(d=0.1, tau=0.04)
    lam, phi = scipy.linalg.eigh(ts._k, ts._m)
    c_s = ts._m @ phi @ np.diag(2.0 * zeta * np.sqrt(lam)) @ phi.T @ ts._m
    minv = np.linalg.inv(ts._m)

    def growth(m):
        a = hand_state_matrix(ts, m, 2)
        a[2:, 2:] -= minv @ c_s
        return np.linalg.eigvals(a).real.max()

    grid = np.linspace(1.0, 40.0, 400)
    j = np.flatnonzero([growth(m) > 0 for m in grid])[0]
    ref = scipy.optimize.brentq(growth, grid[j - 1], grid[j], xtol=1e-12)
    res = find_flutter(system_of(ts, 2, zeta=zeta), mach_max=40.0)
    assert res.found[0] and res.mach[0] == pytest.approx(ref, rel=1e-7)
    # the term matters: the undamped section flutters measurably earlier
    undamped = find_flutter(system_of(ts, 2), mach_max=40.0).mach[0]
    assert res.mach[0] > undamped * (1.0 + 1e-3)


def test_first_order_coincident_axes_no_flutter():
    # negative test (PHYSICS): first order with elastic axis, centre of gravity and aerodynamic
    # centre at mid-chord has no bending-torsion coupling: no flutter at any Mach number
    ts = TypicalSection(d=0.0)
    res = find_flutter(system_of(ts, order=1), mach_max=60.0)
    assert not res.found[0] and np.isnan(res.mach[0]) and np.isnan(res.frequency[0])
    assert res.status[0] == STABLE_TO_LIMIT and "up to the search limit" in res.message(0)
    assert res.kind[0] == 0 and np.all(res.modes[0] == -1)


@pytest.fixture(scope="module")
def beam_system():
    problem = fw.load_problem("example1")
    params = {k: np.atleast_1d(float(v.value)) for k, v in problem.params.items()}
    from fuzzywing.structure import build_model

    model = build_model(problem, problem.design.x0[None], params)
    air = air_data(params)

    def make(order=2, n=4, zeta=0.0):
        return AeroelasticSystem.from_model(model, model.modes(n), air.density,
                                            air.speed_of_sound, order=order, gamma=air.gamma,
                                            damping_ratio=zeta), model.modes(n)

    return make


def test_beam_first_order_has_no_flutter(beam_system):
    # the double wedge's elastic axis, centroid and first-order AC coincide at mid-chord
    system, _ = beam_system(order=1)
    res = find_flutter(system, mach_max=30.0)
    assert not res.found[0] and np.isnan(res.mach[0]) and res.mach_limit == 30.0
    assert res.status[0] == STABLE_TO_LIMIT


def test_beam_flutter_hurwitz_equals_eig_and_coalescence(beam_system):
    system, modal = beam_system()
    h = find_flutter(system, method="hurwitz")
    e = find_flutter(system, method="eig")
    assert h.found[0] and h.kind[0] == FLUTTER
    assert h.mach[0] == pytest.approx(e.mach[0], rel=1e-8)
    # bending 1 and torsion 1 coalesce; the frequency lies between their natural frequencies
    assert tuple(h.modes[0]) == (0, 1)
    assert [modal.kinds[0][i] for i in h.modes[0]] == ["bending 1", "torsion 1"]
    assert modal.omega[0, 0] < h.frequency[0] < modal.omega[0, 1]
    # stable just below, unstable just above
    lam_lo = system.eigenvalues(h.mach[0] * (1 - 1e-6)).real.max()
    lam_hi = system.eigenvalues(h.mach[0] * (1 + 1e-6)).real.max()
    assert lam_lo < 0 < lam_hi


def test_beam_flutter_converges_with_grid_and_modes(beam_system):
    system, _ = beam_system()
    machs = [find_flutter(system, mach_step=h).mach[0] for h in (2.0, 0.25, 0.05)]
    np.testing.assert_allclose(machs, machs[1], rtol=1e-8)  # the root, not the grid, decides
    by_modes = [find_flutter(beam_system(n=n)[0]).mach[0] for n in (2, 4, 6, 8)]
    diffs = np.abs(np.diff(by_modes))
    assert diffs[-1] < diffs[0] and diffs[-1] < 1e-2 * by_modes[-1]


def test_beam_no_flutter_below_limit_is_a_flag(beam_system):
    system, _ = beam_system()
    res = find_flutter(system, mach_max=5.0)
    assert not res.found[0] and np.isnan(res.mach[0]) and np.isnan(res.frequency[0])
    assert res.status[0] == STABLE_TO_LIMIT


def test_structural_damping_delays_flutter(beam_system):
    m0 = find_flutter(beam_system(zeta=0.0)[0]).mach[0]
    m2 = find_flutter(beam_system(zeta=0.02)[0]).mach[0]
    assert m2 > m0
    with pytest.raises(DomainError):
        beam_system(zeta=-0.1)


def test_track_modes_follows_the_coalescing_branches(beam_system):
    system, _ = beam_system()
    mf = find_flutter(system).mach[0]
    grid = np.linspace(1.0, mf + 1.0, 60)
    branches = track_modes(system, grid)[:, 0, :]  # (G, n)
    # branch 0 starts at bending 1, branch 1 at torsion 1; their frequencies approach each other
    gap = np.abs(branches[:, 1].imag - branches[:, 0].imag)
    assert gap[-1] < 0.5 * gap[0]
    # one of the two branches crosses into the right half plane between the grid points at M_F
    k = np.searchsorted(grid, mf)
    crossed = (branches[k - 1, :2].real < 0) & (branches[k, :2].real > 0)
    assert crossed.any()


def test_bad_search_range(beam_system):
    system, _ = beam_system()
    with pytest.raises(DomainError):
        find_flutter(system, mach_min=5.0, mach_max=2.0)


def test_divergence_reported_when_first(beam_system):
    # a typical section with very stiff heave, soft pitch and no mass coupling diverges first
    ts = TypicalSection(d=0.0, k_a=1.0e4, k_h=1.0e9)
    res = find_flutter(system_of(ts), mach_max=40.0)
    assert res.found[0] and res.kind[0] == DIVERGENCE and res.frequency[0] == 0.0
    assert res.mach[0] == pytest.approx(divergence_mach(system_of(ts), mach_max=40.0)[0],
                                        rel=1e-7)


def _hurwitz_of(a, poly=None, mach=None):
    """The compiled kernel's count and margins of the matrices ``a`` (B, N, N)."""
    from fuzzywing.analysis.flutter.hurwitz import hurwitz_points

    poly = a[None] if poly is None else poly
    b = poly.shape[1]
    return hurwitz_points(poly, np.arange(b), np.zeros(b) if mach is None else mach)


def test_routh_test_agrees_with_eigenvalues():
    rng = np.random.default_rng(11)
    a = rng.normal(size=(2000, 8, 8)) - 2.5 * np.eye(8)
    lam = np.linalg.eigvals(a)
    unstable = (lam.real >= 0).sum(axis=1)
    assert 0.2 < (unstable == 0).mean() < 0.8  # both outcomes are exercised
    assert len(set(unstable)) >= 4  # and several counts of unstable roots
    count, delta, p0 = _hurwitz_of(a)
    np.testing.assert_array_equal(count, unstable)
    # the Routh product is the last Hurwitz determinant, here by its definition (a determinant)
    # of the characteristic polynomial made from the eigenvalues (numpy.poly)
    c = np.array([np.poly(row).real for row in lam])
    ref = hurwitz_last(c)
    np.testing.assert_allclose(delta, ref, rtol=1e-8, atol=1e-10 * np.abs(ref).max())
    # p(0) = det(-A) (the constant term of det(sI - A))
    np.testing.assert_allclose(p0, np.linalg.det(-a), rtol=1e-9,
                               atol=1e-12 * np.abs(p0).max())


def test_hurwitz_kernel_closed_form_and_horner():
    # p(s) = (s + 1)(s + 2)(s + 3) = s^3 + 6 s^2 + 11 s + 6 (companion matrix): Delta_2 = 60,
    # p(0) = 6, no unstable root; its mirror (roots 1, 2, 3) has three
    comp = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-6.0, -11.0, -6.0]])
    count, delta, p0 = _hurwitz_of(np.stack([comp, -comp]))
    assert count.tolist() == [0, 3]
    assert delta[0] == pytest.approx(60.0, rel=1e-14) and p0[0] == pytest.approx(6.0, rel=1e-14)
    # a pair on the imaginary axis (s^2 + 4): Delta_1 = 0 (the singular case of Routh's array,
    # flagged -1 for the caller's eigenvalue count)
    count, delta, _ = _hurwitz_of(np.array([[[0.0, 1.0], [-4.0, 0.0]]]))
    assert count[0] == -1 and delta[0] == 0.0
    # A(M) = A0 + M A1 + M^2 A2 at the points (sample, M): the kernel's Horner evaluation
    # against the matrices made here, for two samples at three Mach numbers
    rng = np.random.default_rng(4)
    poly = rng.normal(size=(3, 2, 6, 6)) * np.array([1.0, 0.3, 0.05])[:, None, None, None]
    poly[0] -= 2.0 * np.eye(6)
    samples, mach = np.array([0, 1, 1, 0]), np.array([0.5, 1.5, 3.0, 2.0])
    direct = poly[0][samples] + mach[:, None, None] * poly[1][samples] \
        + mach[:, None, None] ** 2 * poly[2][samples]
    from fuzzywing.analysis.flutter.hurwitz import hurwitz_points

    got = hurwitz_points(poly, samples, mach)
    want = _hurwitz_of(direct)
    np.testing.assert_array_equal(got[0], want[0])
    np.testing.assert_allclose(got[1], want[1], rtol=1e-10)
    np.testing.assert_allclose(got[2], want[2], rtol=1e-10)
    # a first-order form [[0, I], [X, Y]] (a state matrix of three modes): the kernel's copy
    # of rows for the upper half gives the numbers of the full products, to the bit
    poly[:, :, :3, :] = 0.0
    poly[0, :, :3, 3:] = np.eye(3)
    full = hurwitz_points(poly, samples, mach)
    half = hurwitz_points(poly, samples, mach, 3)
    for a, b in zip(full, half, strict=True):
        np.testing.assert_array_equal(a, b)
    eig = np.linalg.eigvals(poly[0][samples] + mach[:, None, None] * poly[1][samples]
                            + mach[:, None, None] ** 2 * poly[2][samples])
    np.testing.assert_array_equal(half[0], (eig.real >= 0).sum(axis=1))


def test_the_eight_by_eight_products_are_the_general_ones_to_the_bit():
    # four modes (8 x 8 state matrices) take a product loop of fixed length; it must give the
    # numbers of the general loop exactly, for first-order forms (half = 4) and for general
    # matrices (half = 0), over magnitudes from 1e-3 to 1e3; and the characteristic
    # polynomial it serves must still be the eigenvalues' (numpy.poly, an independent route)
    from fuzzywing.analysis.flutter.hurwitz import _product_rows, _product_rows8, charpoly

    rng = np.random.default_rng(21)
    for half in (0, 4):
        for _ in range(200):
            a = rng.normal(size=(8, 8)) * 10.0 ** rng.uniform(-3, 3)
            if half:
                a[:4] = 0.0
                a[:4, 4:] = np.eye(4)
            m = rng.normal(size=(8, 8))
            general, fixed = np.full((8, 8), np.nan), np.full((8, 8), np.nan)
            _product_rows(a, m, general, half)
            _product_rows8(a, m, fixed, half)
            np.testing.assert_array_equal(fixed[half:], general[half:])
            assert np.isnan(fixed[:half]).all()  # the copied rows are left to the caller
        a = rng.normal(size=(50, 8, 8))
        if half:
            a[:, :4] = 0.0
            a[:, :4, 4:] = np.eye(4)
        ref = np.array([np.poly(row).real for row in np.linalg.eigvals(a)])
        np.testing.assert_allclose(charpoly(a, half), ref, rtol=1e-9, atol=1e-9)


def test_batched_search_equals_single(beam_system):
    # the large-batch code paths (Routh start, blocked grid, Illinois on subsets) agree with
    # one-at-a-time searches
    system, _ = beam_system()
    rng = np.random.default_rng(5)
    big = system.take(np.zeros(40, int))
    scale = 1 + 0.05 * rng.standard_normal(40)
    from fuzzywing.aero.piston import PistonMatrices

    varied = AeroelasticSystem(big.omega * scale[:, None],
                               PistonMatrices(big.piston.stiffness_terms,
                                              big.piston.damping_terms),
                               big.rho * scale, big.a, big.damping_ratio)
    res = find_flutter(varied)
    for i in (0, 17, 39):
        one = find_flutter(varied.take(np.array([i])))
        assert res.mach[i] == pytest.approx(one.mach[0], rel=1e-8)
        assert res.frequency[i] == pytest.approx(one.frequency[0], rel=1e-6)


def test_beam_divergence_against_continuous_closed_form():
    # uniform cantilever in strip theory: q_D = (pi/2)^2 GJ / (e c C_La L^2) (Bisplinghoff,
    # Ashley & Halfman, Aeroelasticity, Sec. 8-2); second-order piston theory gives
    # e c C_La = (gamma+1) tau c^2 / 2, independent of M
    from fuzzywing.structure.beam import BeamWing

    problem = fw.load_problem("example1")
    nominal = problem.nominal()
    air = air_data({k: np.atleast_1d(float(v)) for k, v in nominal.items()
                    if not isinstance(v, np.ndarray)})
    errors = []
    for n_el in (10, 20, 40):
        m = BeamWing(18.75 * 0.3048, 1.6 * 0.3048, nominal["geometry.semispan"],
                     nominal["material.youngs_modulus"], nominal["material.shear_modulus"],
                     nominal["material.density"], nominal["geometry.solidity"],
                     n_elements=n_el)
        tau = m.thickness[0] / m.chord[0]
        q_d = (np.pi / 2) ** 2 * m.torsion_stiffness[0] / (
            (GAMMA + 1) * tau * m.chord[0] ** 2 / 2 * m.semispan[0] ** 2)
        exact = np.sqrt(2 * q_d / (air.density[0] * air.speed_of_sound[0] ** 2))
        system = AeroelasticSystem.from_model(m, m.modes(4), air.density, air.speed_of_sound,
                                              order=2, gamma=GAMMA)
        errors.append(divergence_mach(system)[0] / exact - 1)
    assert abs(errors[1]) < 1e-3
    rates = np.log2(np.abs(errors[:-1]) / np.abs(errors[1:]))
    np.testing.assert_allclose(rates, 2.0, atol=0.1)  # linear torsion elements: h^2


def test_flutter_mach_converges_as_h2_in_beam_elements():
    problem = fw.load_problem("example1")
    machs = [fw.analyze(problem, analyses=("flutter",), options={"beam_elements": n})
             ["flutter_mach"][0] for n in (10, 20, 40)]
    d = np.abs(np.diff(machs))
    assert d[0] / d[1] == pytest.approx(4.0, rel=0.05)
    assert d[1] < 1e-3 * machs[-1]


@pytest.mark.parametrize("n_modes", [10, 12])
def test_many_modes_use_eigenvalues(beam_system, n_modes):
    # regression: the Hurwitz determinant of 20+ state variables loses digits (it gave a 6e-4
    # error with 10 modes and overflowed with 12); "auto" switches to the eigenvalues
    system, _ = beam_system(n=n_modes)
    auto = find_flutter(system)
    eig = find_flutter(system, method="eig")
    assert auto.mach[0] == pytest.approx(eig.mach[0], rel=1e-9)
    four = find_flutter(beam_system(n=4)[0]).mach[0]
    assert auto.mach[0] == pytest.approx(four, rel=1e-3)
    big = system.take(np.zeros(12, int))  # the batched paths (Routh start, polynomial root)
    res = find_flutter(big)
    np.testing.assert_allclose(res.mach, eig.mach[0], rtol=1e-9)
    np.testing.assert_allclose(res.frequency, eig.frequency[0], rtol=1e-7)


@pytest.mark.parametrize("n_modes", [4, 6, 8])
def test_auto_method_matches_eigenvalues_over_the_design_box(n_modes):
    # regression: with 8 modes the Hurwitz route erred by up to 40 % at extreme designs
    problem = fw.load_problem("example1")
    lo, hi = problem.design.lower, problem.design.upper
    rng = np.random.default_rng(1)
    x = np.vstack([lo + (hi - lo) * rng.random((40, 2)), [lo, hi, [lo[0], hi[1]],
                                                          [hi[0], lo[1]]]])
    opts = {"flutter_modes": n_modes}
    auto = fw.analyze(problem, x, analyses=("flutter",), options=opts)
    eig = fw.analyze(problem, x, analyses=("flutter",),
                     options={**opts, "flutter_method": "eig"})
    np.testing.assert_allclose(auto["flutter_mach"], eig["flutter_mach"], rtol=1e-8)
    np.testing.assert_allclose(auto["flutter_frequency"], eig["flutter_frequency"], rtol=1e-7)


def test_beam_flutter_agrees_with_analytic_mode_galerkin_model():
    # two models of the same wing: the FE modes + point quadrature + Hurwitz search of the
    # kernel, against exact cantilever modes (Blevins, Table 8-1 shapes; sin((2j-1) pi y/2L)),
    # hand-integrated chord integrals of second-order piston theory (see hand_state_matrix),
    # trapezoidal span integrals and an eigenvalue scan refined by brentq
    problem = fw.load_problem("example1")
    r = fw.analyze(problem, analyses=("flutter",))
    zeta = problem.options["flutter_damping"]
    assert zeta > 0  # the damped case: the modal damping term is part of the comparison
    from fuzzywing.structure import build_model

    params = {k: np.atleast_1d(float(v.value)) for k, v in problem.params.items()}
    m = build_model(problem, problem.design.x0[None], params)
    air = air_data(params)
    rho, a = air.density[0], air.speed_of_sound[0]
    ei, mu, gj, ip = (m.bending_stiffness[0], m.mass_per_length[0], m.torsion_stiffness[0],
                      m.polar_mass_per_length[0])
    span, c = m.semispan[0], m.chord[0]
    tau = m.thickness[0] / c
    y = np.linspace(0.0, span, 4001)
    bl = np.array([1.8751040687, 4.6940911330])  # beta_n L, cos x cosh x = -1
    shapes, omega = [], []
    for x in bl:
        b = x / span
        sig = (np.cosh(x) + np.cos(x)) / (np.sinh(x) + np.sin(x))
        phi = np.cosh(b * y) - np.cos(b * y) - sig * (np.sinh(b * y) - np.sin(b * y))
        phi /= np.sqrt(np.trapezoid(mu * phi**2, y))
        shapes.append((phi, np.zeros_like(y)))
        omega.append(x**2 * np.sqrt(ei / (mu * span**4)))
    for j in (1, 2):
        psi = np.sin((2 * j - 1) * np.pi * y / (2 * span))
        psi /= np.sqrt(np.trapezoid(ip * psi**2, y))
        shapes.append((np.zeros_like(y), psi))
        omega.append((2 * j - 1) * np.pi / (2 * span) * np.sqrt(gj / ip))
    order = np.argsort(omega)
    shapes = [shapes[i] for i in order]
    omega = np.array(omega)[order]

    def state(mach):
        u = mach * a
        e = (GAMMA + 1) * mach * tau * c**2 / 8
        n = len(shapes)
        ka, da = np.zeros((n, n)), np.zeros((n, n))
        for k, (hk, tk) in enumerate(shapes):
            for l_, (hl, tl) in enumerate(shapes):
                da[k, l_] = 2 * rho * a * np.trapezoid(
                    c * hk * hl + e * (hk * tl + tk * hl) + c**3 / 12 * tk * tl, y)
                ka[k, l_] = 2 * rho * a * u * np.trapezoid(-c * hk * tl - e * tk * tl, y)
        kk = np.diag(omega**2) + ka
        dd = np.diag(2 * zeta * omega) + da  # modal damping D_s = 2 zeta omega
        return np.block([[np.zeros((n, n)), np.eye(n)], [-kk, -dd]])

    def growth(mach):
        return np.linalg.eigvals(state(mach)).real.max()

    ref = scipy.optimize.brentq(growth, 7.0, 10.0, xtol=1e-10)
    assert r["flutter_mach"][0] == pytest.approx(ref, rel=1e-3)
    lam = np.linalg.eigvals(state(ref))
    assert r["flutter_frequency"][0] == pytest.approx(abs(lam[np.argmax(lam.real)].imag),
                                                      rel=1e-3)


def test_orlando_margins_equal_the_hurwitz_determinant():
    from fuzzywing.analysis.flutter.polynomial import _orlando_margins

    # closed form: roots -1, -2, -3 give p = s^3 + 6 s^2 + 11 s + 6, whose Hurwitz matrix
    # [[6, 6], [1, 11]] has Delta_2 = 6 * 11 - 6 = 60, and p(0) = 6
    delta, p0 = _orlando_margins(np.linalg.eigvals(np.diag([-1.0, -2.0, -3.0])[None]))
    assert delta[0] == pytest.approx(60.0, rel=1e-14) and p0[0] == pytest.approx(6.0, rel=1e-14)
    rng = np.random.default_rng(3)
    for size in (2, 3, 4, 7, 8, 12):  # both signs (-1)^(N(N-1)/2) of the formula
        a = rng.normal(size=(400, size, size)) / np.sqrt(size) - 0.6 * np.eye(size)
        stable = np.linalg.eigvals(a).real.max(axis=1) < 0
        assert 0.1 < stable.mean() < 0.9  # stable and unstable matrices
        delta, p0 = _orlando_margins(np.linalg.eigvals(a))
        # the reference: Hurwitz's determinant of the characteristic polynomial made by the
        # compiled kernel's Faddeev-LeVerrier, and p(0) = det(-A)
        _, ref, c0 = _hurwitz_of(a)
        np.testing.assert_allclose(delta, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())
        np.testing.assert_allclose(p0, c0, rtol=1e-9, atol=1e-12 * np.abs(c0).max())
        np.testing.assert_allclose(p0, np.linalg.det(-a), rtol=1e-9,
                                   atol=1e-12 * np.abs(p0).max())
        # a stable matrix has Delta_{N-1} > 0 and p(0) > 0 (Hurwitz)
        assert np.all(delta[stable] > 0) and np.all(p0[stable] > 0)


def _flutter_cases(beam_system):
    """Systems of one sample covering the outcomes of a search, with its keyword arguments."""
    system, _ = beam_system()
    damped, _ = beam_system(zeta=0.02)
    six, _ = beam_system(n=6)
    eight, _ = beam_system(n=8)  # more modes than the Hurwitz route takes: eigenvalue margins
    diverging = system_of(TypicalSection(d=0.0, k_a=1.0e4, k_h=1.0e9))
    return [(system, {}), (damped, {}), (six, {}), (eight, {}), (system, {"method": "eig"}),
            (system, {"mach_max": 5.0}),  # no flutter below the limit
            (system, {"mach_min": 12.0}),  # already unstable at the start
            (system, {"mach_step": 5.0}), (diverging, {"mach_max": 40.0})]


def test_single_system_path_equals_batched_paths(beam_system):
    # every evaluation goes through one kernel per point, so a system alone and in a batch of
    # copies takes the same steps on the same values
    for system, kw in _flutter_cases(beam_system):
        one = find_flutter(system, **kw)
        assert one.mach.shape == (1,) and one.modes.shape == (1, 2)
        for size, rtol in ((3, 1e-13), (12, 1e-13)):
            many = find_flutter(system.take(np.zeros(size, int)), **kw)
            for name in ("found", "kind", "modes", "unstable_at_start"):
                np.testing.assert_array_equal(getattr(many, name),
                                              np.repeat(getattr(one, name), size, axis=0))
            np.testing.assert_allclose(many.mach, one.mach[0], rtol=rtol)
            np.testing.assert_allclose(many.frequency, one.frequency[0], rtol=max(rtol, 1e-7))
            assert many.mach_limit == one.mach_limit
            np.testing.assert_array_equal(many.status, np.repeat(one.status, size))


def test_single_system_outcomes(beam_system):
    cases = {i: find_flutter(s, **kw) for i, (s, kw) in enumerate(_flutter_cases(beam_system))}
    assert cases[0].found[0] and cases[0].kind[0] == FLUTTER and not cases[0].unstable_at_start[0]
    assert cases[1].mach[0] > cases[0].mach[0]  # damping delays flutter
    assert not cases[5].found[0] and np.isnan(cases[5].mach[0])
    assert np.isnan(cases[5].frequency[0]) and cases[5].status[0] == STABLE_TO_LIMIT
    assert np.all(cases[5].modes == -1) and np.all(np.isnan(cases[5].participation))
    # unstable at the start of the range: reported as such, never as a number at the range end
    assert cases[6].unstable_at_start[0] and not cases[6].found[0]
    assert np.isnan(cases[6].mach[0]) and cases[6].status[0] == UNSTABLE_AT_START
    assert "already unstable" in cases[6].message(0)
    assert cases[8].kind[0] == DIVERGENCE and cases[8].frequency[0] == 0.0
    np.testing.assert_allclose(cases[7].mach, cases[0].mach, rtol=1e-8)  # coarse grid, same root


def test_the_flutter_mode_of_an_exactly_singular_system_and_of_a_generic_one():
    # two uncoupled modes (k = 4 and 9, damping 0 and 0.3): at w = 2 the first mode's row of
    # Z = K - w^2 I + i w D is exactly zero, so LAPACK's solve fails and the null vector comes
    # from the SVD: the first mode alone. At a frequency near it the inverse iteration's
    # solution is dominated by that mode, as the closed form 1 / (k_i - w^2 + i w d_i) says.
    from fuzzywing.analysis.flutter.modes import _null_vector, _null_vector_one

    a = np.zeros((4, 4))
    a[:2, 2:] = np.eye(2)
    a[2:, :2] = -np.diag([4.0, 9.0])
    a[2:, 2:] = -np.diag([0.0, 0.3])
    for q in (_null_vector_one(a, 2.0), _null_vector(a[None], np.array([2.0]))):
        assert q.shape == (1, 2)
        np.testing.assert_allclose(np.abs(q[0]), [1.0, 0.0], atol=1e-15)
    w = 2.0 + 1e-6
    rhs = np.linspace(1.0, 2.0, 2)  # the generic right-hand side of the inverse iteration
    want = rhs / (np.array([4.0, 9.0]) - w * w + 1j * w * np.array([0.0, 0.3]))
    for q in (_null_vector_one(a, w), _null_vector(a[None], np.array([w]))):
        np.testing.assert_allclose(q[0], want, rtol=1e-12)
