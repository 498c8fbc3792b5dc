"""Trim and natural frequencies of the uniform beam wing against closed forms written out here.

The beam of Example 1 is a uniform cantilever of double-wedge section whose mass centre, elastic
axis and pitch axis lie at mid-chord, so its steady aeroelastic problem has closed forms that
share no code with :mod:`fuzzywing.analysis.trim`:

* the rigid wing's lift slope of piston theory (Ashley & Zartarian, "Piston theory - a new
  aerodynamic tool for the aeroelastician", J. Aeronaut. Sci. 23, 1956): the pressure
  ``p / p_inf = 1 + gamma lam + gamma (gamma + 1) lam^2 / 4 + gamma (gamma + 1) lam^3 / 12``
  of the piston's Mach number ``lam = v / a``;
* the uniform wing's torsion in steady flow and its divergence (Bisplinghoff, Ashley & Halfman,
  *Aeroelasticity*, 1955, Sec. 8-2): ``GJ theta'' + k (alpha_0 + theta) = 0``;
* the Euler-Bernoulli cantilever under a uniform load and under any load through its influence
  function ``eta^2 (3 s - eta) / (6 EI)`` (Timoshenko & Gere, *Mechanics of Materials*);
* the section stress ``sigma = M z / I`` of the root bending moment;
* the clamped-free beam's frequencies, ``beta_n s = 1.8751, 4.6941, ...`` in bending and
  ``(2 n - 1) pi / 2`` in torsion (Blevins, *Formulas for Natural Frequency and Mode Shape*,
  1979, Tables 8-1 and 8-19);
* the U.S. Standard Atmosphere, 1976 (NOAA/NASA/USAF), for Table 1's air data.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

import fuzzywing as fw
from fuzzywing.analysis import trim as tr
from fuzzywing.analysis.modal import ModeSelection, modal_analysis, select_mode
from fuzzywing.analysis.registry import AnalysisContext
from fuzzywing.analysis.weights import _SampleFloats
from fuzzywing.atmosphere import air_data
from fuzzywing.exceptions import DomainError, UnknownNameError
from fuzzywing.structure import build_model
from fuzzywing.structure.beam import BeamWing
from fuzzywing.structure.modeshares import ModeShares

#: Avoirdupois pound-force [N] and foot [m] (exact; NIST SP 811, Appendix B).
LBF_N = 4.4482216152605
FOOT = 0.3048
#: Standard gravity [m/s^2] (3rd CGPM, 1901).
G_STD = 9.80665
#: Roots of ``1 + cos(x) cosh(x) = 0``: clamped-free bending, ``omega = x^2 sqrt(EI / (m s^4))``.
BENDING_ROOTS = (1.8751040687, 4.6940911330)
#: Tolerance of the elastic trim against the continuum: the linear torsion elements' twist,
#: interpolated between exact nodal values, is low by about (h / s)^2 / 4 = 6e-4 of itself, and
#: it carries 2.2 % of the lift at Mach 2 (1.4e-5); feedback bugs are 1e-2 effects.
RTOL_TWIST = 3e-5


@pytest.fixture(scope="module")
def example1():
    """Example 1's problem, nominal parameters (arrays (1,)), design and beam model."""
    problem = fw.load_problem("example1")
    params = {k: np.atleast_1d(float(v.value)) for k, v in problem.params.items()
              if np.ndim(v.value) == 0}
    x = problem.design.x0[None]
    return problem, params, x, build_model(problem, x, params)


def _wing(model: BeamWing) -> SimpleNamespace:
    """The beam's data read from its attributes (sample 0)."""
    return SimpleNamespace(c=model.chord[0], t=model.thickness[0], s=model.semispan[0],
                           ei=model.bending_stiffness[0], gj=model.torsion_stiffness[0],
                           m=model.mass_per_length[0], ip=model.polar_mass_per_length[0])


def _air(params: dict, mach: float | None = None) -> SimpleNamespace:
    """Table 1's air data (sample 0) and ``q = rho (M a)^2 / 2``."""
    rho = float(params["flight.density"][0])
    a = float(params["flight.speed_of_sound"][0])
    gamma = float(params["flight.ratio_of_specific_heats"][0])
    m = float(params["flight.mach"][0]) if mach is None else mach
    return SimpleNamespace(rho=rho, a=a, gamma=gamma, mach=m, q=0.5 * rho * (m * a) ** 2)


def _torsion_parameter(w: SimpleNamespace, air: SimpleNamespace) -> float:
    """``lambda s`` of the uniform wing in steady second-order piston-theory flow.

    The thickness term ``(gamma + 1) M g' / 2`` of the linearised pressure is ``+tau`` ahead of
    mid-chord and ``-tau`` behind it (``tau = T / C``): the lift ``4 q C alpha / M`` per span
    acts ``(gamma + 1) M tau C / 8`` ahead of the elastic axis, a nose-up torque
    ``k alpha`` with ``k = q (gamma + 1) tau C^2 / 2``; ``lambda^2 = k / GJ``.
    """
    k = air.q * (air.gamma + 1.0) * (w.t / w.c) * w.c**2 / 2.0
    return math.sqrt(k / w.gj) * w.s


def _args(model, lift, air: SimpleNamespace):
    b = model.batch
    return (model, np.full(b, lift), np.full(b, air.rho), np.full(b, air.a),
            np.full(b, air.mach))


class _SolvingBeam(BeamWing):
    """The beam with a solver of its own, ``solve_with_aero`` (the FE wing's interface).

    ``K + A_s`` is assembled from the closed-form steady aerodynamic stiffness and solved by
    numpy; ``det`` reported as 0 for the samples in ``singular`` (a pencil exactly at
    divergence).
    """

    singular: tuple[int, ...] = ()

    def solve_with_aero(self, coef, load, return_sign=False):
        # the sign convention of A_s is fixed by the columns of point loads of a unit slope
        n = self.n_dof
        eye = np.broadcast_to(np.eye(n), (self.batch, n, n))
        a_s = -self.point_loads(coef[:, :, None] * self.point_slope(eye))
        mat = self.stiffness_matrix() + a_s
        sign, _ = np.linalg.slogdet(mat)
        sign[list(self.singular)] = 0.0
        u = np.linalg.solve(mat, load)
        return (u, sign) if return_sign else u


def _solving_beam(problem, x, params, singular=()) -> _SolvingBeam:
    d = dict(zip(problem.design.names, x.T, strict=True))
    model = _SolvingBeam(d["C"], d["T"], params["geometry.semispan"],
                         params["material.youngs_modulus"], params["material.shear_modulus"],
                         params["material.density"], params["geometry.solidity"],
                         section_model=str(problem.options["section_model"]),
                         n_elements=int(problem.options["beam_elements"]))
    model.singular = tuple(singular)
    return model


# -- the rigid wing -------------------------------------------------------------------------------

@pytest.mark.parametrize("order", [1, 2, 3])
def test_rigid_trim_has_the_piston_theory_lift_slope(example1, order):
    """Root angle of the rigid wing from lift = weight with piston theory's lift slope.

    Linearising the piston pressure about the wedge's own flow, ``lam_0 = M g'``, the lift of a
    slope ``alpha`` is ``2 rho a U alpha dp/dlam`` with ``dp/dlam = 1 + (gamma + 1) lam_0 / 2
    + (gamma + 1) lam_0^2 / 4`` (to the order kept). ``g' = +-tau`` on the two halves of the
    double wedge: the second-order term cancels over the chord, the third-order one does not,
    so ``C_L_alpha = 4 / M`` (orders 1, 2) and ``4 / M (1 + (gamma + 1) M^2 tau^2 / 4)``
    (order 3); ``4 / M`` is the large-Mach limit of Ackeret's ``4 / sqrt(M^2 - 1)``, which
    piston theory does not reproduce (15 % higher at Mach 2). A wrong sign of the unit-angle
    load or a missing thickness factor shifts alpha_0 by 100 % or by the 1.7 % of the
    third-order term.
    """
    _, params, _, model = example1
    w, air = _wing(model), _air(params)
    lift = 2.5e5  # [N]
    slope = 4.0 / air.mach
    if order == 3:
        slope *= 1.0 + (air.gamma + 1.0) * air.mach**2 * (w.t / w.c) ** 2 / 4.0
    alpha = lift / (air.q * w.c * w.s * slope)
    res = tr.trim(*_args(model, lift, air), order=order, gamma=air.gamma, rigid=True)
    assert res.root_aoa[0] == pytest.approx(alpha, rel=1e-12)
    assert res.rigid_lift_fraction[0] == 1.0  # the rigid wing's own lift slope
    # uniform lift per span l = L / s on the cantilever: tip l s^4 / (8 EI)
    assert res.tip_deflection[0] == pytest.approx(lift / w.s * w.s**4 / (8 * w.ei), rel=1e-9)


def test_rigid_trim_with_inertia_relief_is_the_cantilever_under_the_net_load(example1):
    """Inertia relief ``-m n g`` per span subtracts from the lift ``L / s`` per span.

    Tip deflection ``(L / s - m n g) s^4 / (8 EI)``; the angle is that of the rigid lift
    slope, because the relief does not lift. The steady stress combines the root's bending
    stress ``M z / I`` with Bredt's shear of the root torque, both as the 20 elements give
    them: the cubic element's root curvature of the exact quartic deflection ``l / (24 EI)
    (y^4 - 4 s y^3 + 6 s^2 y^2)`` is ``l (s^2 / 2 - h^2 / 12) / EI`` (the Hermite interpolant
    of ``y^4`` on ``[0, h]`` is ``2 h y^3 - h^2 y^2``), and the linear torsion element's twist
    rate is the exact twist's mean over ``[0, h]``, ``k alpha (s - h / 2) / GJ``, under the
    uniform nose-up torque ``k alpha`` of the thickness-shifted lift (it twists the wing even
    without aeroelastic feedback). A relief of the wrong sign, or relief lift subtracted from
    the required lift, changes these by tens of per cent.
    """
    _, params, _, model = example1
    w, air = _wing(model), _air(params)
    lift, accel = 2.5e5, 3.0 * G_STD
    res = tr.trim(*_args(model, lift, air), gamma=air.gamma, rigid=True,
                  inertia_accel=np.array([accel]))
    net = lift / w.s - w.m * accel  # [N/m]
    assert net > 0
    alpha = lift * air.mach / (4 * air.q * w.c * w.s)
    assert res.root_aoa[0] == pytest.approx(alpha, rel=1e-12)
    assert res.tip_deflection[0] == pytest.approx(net * w.s**4 / (8 * w.ei), rel=1e-9)
    h = w.s / model.n_elements
    sigma = net * (w.s**2 / 2 - h**2 / 12) * model.section.extreme_fibre[0] / \
        model.section.inertia[0]
    k = air.q * (air.gamma + 1.0) * (w.t / w.c) * w.c**2 / 2.0
    tau = k * alpha * (w.s - h / 2) * model.section.shear_stress_per_torque()[0]
    assert tau > 0.01 * sigma  # the shear counts
    principal = 0.5 * sigma + math.sqrt(0.25 * sigma**2 + tau**2)
    assert res.stress[0] == pytest.approx(principal, rel=1e-9)


# -- the elastic wing -----------------------------------------------------------------------------

def _elastic_reference(w: SimpleNamespace, air: SimpleNamespace, lift: float):
    """Root angle, rigid-lift fraction and elastic tip deflection of the uniform wing.

    ``theta = alpha_0 [cos(lambda (s - y)) / cos(lambda s) - 1]`` (``theta(0) = 0``, no torque
    at the tip), lift per span ``l = 4 q C (alpha_0 + theta) / M``, whose integral
    ``4 q C alpha_0 tan(lambda s) / (lambda M)`` is the required lift: ``alpha_0 = L M lambda /
    (4 q C tan(lambda s))`` and the rigid-lift fraction ``lambda s / tan(lambda s)``. The tip
    deflection is the integral of ``l`` against the cantilever's influence function
    ``eta^2 (3 s - eta) / (6 EI)`` (40-point Gauss-Legendre, exact to rounding here).
    """
    lam_s = _torsion_parameter(w, air)
    lam = lam_s / w.s
    alpha = lift * air.mach * lam / (4 * air.q * w.c * math.tan(lam_s))
    xi, wt = np.polynomial.legendre.leggauss(40)
    eta = 0.5 * w.s * (xi + 1.0)
    load = 4 * air.q * w.c / air.mach * alpha * np.cos(lam * (w.s - eta)) / math.cos(lam_s)
    tip = 0.5 * w.s * np.sum(wt * load * eta**2 * (3 * w.s - eta) / (6 * w.ei))
    return alpha, lam_s / math.tan(lam_s), tip


@pytest.mark.parametrize("method", ["direct", "iterate", "auto"])
def test_elastic_trim_against_the_uniform_wing_in_steady_flow(example1, method):
    """The elastic trim's angle, lift fraction and tip deflection against the closed form.

    At Mach 2 ``lambda s = 0.26``: the nose-up twist carries 2.2 % of the lift, so the angle is
    2.2 % below the rigid one. The 20 linear torsion elements interpolate the twist between
    the nodes, which undershoots its mean by about ``(h / s)^2 / 4 = 6e-4`` of it: 1.4e-5 of
    the lift (``RTOL_TWIST``). A twist of the wrong sign, or feedback left out, misses by 4.5
    or 2.2 %.
    """
    _, params, _, model = example1
    w, air = _wing(model), _air(params)
    lift = 2.5e5
    alpha, fraction, tip = _elastic_reference(w, air, lift)
    res = tr.trim(*_args(model, lift, air), gamma=air.gamma, method=method)
    assert res.status[0] == tr.TRIMMED and res.converged[0]
    assert res.root_aoa[0] == pytest.approx(alpha, rel=RTOL_TWIST)
    assert res.rigid_lift_fraction[0] == pytest.approx(fraction, rel=RTOL_TWIST)
    assert res.tip_deflection[0] == pytest.approx(tip, rel=RTOL_TWIST)
    assert res.lift.dtype == float and res.lift[0] == lift


def test_inertia_relief_on_the_elastic_beam_bends_it_without_twist(example1):
    """Relief of a beam whose mass centre lies on the elastic axis: superposed bending only.

    The relief ``-m n g`` per span loads the bending DOFs alone, so it neither twists the wing
    nor changes its lift: the trimmed angle is the one without relief, and the tip deflection
    falls by the cantilever's ``m n g s^4 / (8 EI)``. Subtracting the relief's (zero) lift
    from the wrong column, or dropping it, would show as a change of the angle.
    """
    _, params, _, model = example1
    w, air = _wing(model), _air(params)
    lift, accel = 2.5e5, 3.0 * G_STD
    args = _args(model, lift, air)
    for method in ("direct", "iterate"):
        base = tr.trim(*args, gamma=air.gamma, method=method)
        relief = tr.trim(*args, gamma=air.gamma, method=method, inertia_accel=np.array([accel]))
        assert relief.root_aoa[0] == pytest.approx(base.root_aoa[0], rel=1e-10)
        assert base.tip_deflection[0] - relief.tip_deflection[0] == pytest.approx(
            w.m * accel * w.s**4 / (8 * w.ei), rel=1e-8)


def test_the_model_s_own_solver_gives_the_closed_form_trim(example1):
    """``method="model"`` (the default when the model has a solver) against the closed form."""
    problem, params, x, _ = example1
    model = _solving_beam(problem, x, params)
    w, air = _wing(model), _air(params)
    alpha, fraction, tip = _elastic_reference(w, air, 2.5e5)
    res = tr.trim(*_args(model, 2.5e5, air), gamma=air.gamma)
    assert res.method == "model" and res.status[0] == tr.TRIMMED
    assert res.root_aoa[0] == pytest.approx(alpha, rel=RTOL_TWIST)
    assert res.tip_deflection[0] == pytest.approx(tip, rel=RTOL_TWIST)


def _divergence_mach(w: SimpleNamespace, air: SimpleNamespace) -> float:
    """Mach number of torsional divergence, ``lambda s = pi / 2``.

    ``q_D = (pi / 2)^2 GJ / (s^2 (gamma + 1) tau C^2 / 2)`` and ``q = rho a^2 M^2 / 2``.
    """
    q_d = (math.pi / 2) ** 2 * w.gj / (w.s**2 * (air.gamma + 1) * (w.t / w.c) * w.c**2 / 2)
    return math.sqrt(2 * q_d / (air.rho * air.a**2))


def test_divergence_at_the_closed_form_dynamic_pressure(example1):
    """Trimmed just below the torsional divergence Mach number, diverged just above it.

    ``det(K + A_s)`` changes sign where ``lambda s`` reaches ``pi / 2`` (the 20 linear torsion
    elements move the divergence Mach number 2.6e-4 up); 0.1 % on either side every solve path
    must tell the two apart.
    A sign test ``>= 0`` instead of ``> 0`` or a swapped branch shows as a wrong status here.
    """
    problem, params, x, model = example1
    w = _wing(model)
    m_d = _divergence_mach(w, _air(params))
    assert 11.0 < m_d < 13.0  # about 12 at 35,000 ft
    solving = _solving_beam(problem, x, params)
    for mach, expected in ((0.999 * m_d, tr.TRIMMED), (1.001 * m_d, tr.DIVERGED)):
        air = _air(params, mach)
        for mod, method in ((model, "direct"), (model, "auto"), (solving, "model")):
            res = tr.trim(*_args(mod, 1e5, air), gamma=air.gamma, method=method, maxiter=20)
            assert res.status[0] == expected, (mach, method)
            assert np.isnan(res.root_aoa[0]) == (expected != tr.TRIMMED)
            assert np.isnan(res.lift[0]) == (expected != tr.TRIMMED)
    # below divergence the nose-up twist amplifies the lift: fraction (lambda s) / tan(lambda s),
    # pi / 4 / tan(pi / 4) = 0.785 at half the divergence Mach number (the elements' twist is
    # 1.7e-4 low there, the rigid wing's fraction 1 is 27 % off)
    air = _air(params, 0.5 * m_d)
    res = tr.trim(*_args(model, 1e5, air), gamma=air.gamma, method="direct")
    lam_s = _torsion_parameter(w, air)
    assert lam_s == pytest.approx(math.pi / 4, rel=1e-12)
    assert res.rigid_lift_fraction[0] == pytest.approx(lam_s / math.tan(lam_s), rel=5e-4)


def test_a_solver_reporting_a_singular_matrix_is_beyond_divergence(example1):
    """``det(K + A_s) = 0``, the divergence boundary itself, is no equilibrium: DIVERGED.

    The documented test is ``det <= 0``; a sample whose solver reports a zero determinant
    must not be trimmed (its solution is meaningless), the other keeps its closed-form angle.
    """
    problem, params, _, _ = example1
    x = np.repeat(problem.design.x0[None], 2, axis=0)
    p2 = {k: np.repeat(v, 2) for k, v in params.items()}
    model = _solving_beam(problem, x, p2, singular=(1,))
    w, air = _wing(model), _air(params)
    res = tr.trim(*_args(model, 2.5e5, air), gamma=air.gamma)
    assert res.method == "model"
    assert res.status.tolist() == [tr.TRIMMED, tr.DIVERGED]
    assert res.converged.tolist() == [True, False]
    assert res.root_aoa[0] == pytest.approx(_elastic_reference(w, air, 2.5e5)[0], rel=RTOL_TWIST)
    assert np.isnan(res.root_aoa[1]) and np.isnan(res.tip_deflection[1])
    assert res.lift.dtype == float and np.isnan(res.lift[1]) and res.lift[0] == 2.5e5


def test_dense_solve_in_column_blocks_within_the_work_budget(example1, monkeypatch):
    """A work budget too small for all columns: ``A_s`` assembled a few columns at a time.

    The block is ``budget // (8 B max(P, n))`` columns of the (B, P, block) slope arrays; the
    solve must give the closed-form trim all the same. A block size computed wrongly (e.g.
    divided instead of multiplied by the array sizes) takes all columns at once and would
    exceed the memory the budget promises on a large batch.
    """
    problem, params, _, _ = example1
    x = np.repeat(problem.design.x0[None], 2, axis=0)
    p2 = {k: np.repeat(v, 2) for k, v in params.items()}
    model = build_model(problem, x, p2)
    w, air = _wing(model), _air(params)
    n, p = model.n_dof, model.surface.n_points
    block = 7
    monkeypatch.setattr(tr, "DENSE_BLOCK_BYTES", 8 * 2 * max(p, n) * block)
    widths = []
    real = model.point_slope

    def spy(u):
        widths.append(u.shape[2])
        return real(u)

    monkeypatch.setattr(model, "point_slope", spy)
    res = tr.trim(*_args(model, 2.5e5, air), gamma=air.gamma, method="direct")
    # the column blocks, then the one slope of the two load columns' state
    assert widths[:-1] == [block] * (n // block) + [n % block]
    alpha = _elastic_reference(w, air, 2.5e5)[0]
    np.testing.assert_allclose(res.root_aoa, alpha, rtol=RTOL_TWIST)


def test_the_iteration_stops_at_its_limit(example1):
    """``maxiter`` bounds the fixed-point iterations; a slow iteration is reported unconverged.

    Just below divergence (``lambda s`` near ``pi / 2``) the spectral radius of ``K^-1 A_s``
    is near one: three iterations cannot converge, and exactly three are used.
    """
    _, params, _, model = example1
    w = _wing(model)
    air = _air(params, 0.97 * _divergence_mach(w, _air(params)))
    res = tr.trim(*_args(model, 1e5, air), gamma=air.gamma, method="iterate", maxiter=3)
    assert res.nit == 3
    assert res.status[0] == tr.NOT_CONVERGED and not res.converged[0]
    assert "did not converge" in res.messages[0]


# -- readings, parameters and messages -----------------------------------------------------------

def test_readings_take_array_likes_and_default_to_slugs():
    """Table 1's masses as plain lists; the default reading is slugs.

    1 slug = 1 lbf s^2 / ft = LBF_N / FOOT kg, so a printed number ``v`` "lb" read as slugs is
    ``v * (LBF_N / FOOT) / LBF_N`` per stored newton ``v LBF_N``; read as a weight, ``v LBF_N /
    g``. A list must be added elementwise, not concatenated.
    """
    params = {"masses.fuselage": [279.25466 * LBF_N, 1.0 * LBF_N],
              "masses.engines": [139.62733 * LBF_N, 2.0 * LBF_N],
              "masses.fuel": [210.75 * LBF_N, 3.0 * LBF_N],
              "flight.pullup": [2.0, 0.5]}
    slugs = np.array([629.63199, 6.0])
    np.testing.assert_allclose(tr.additional_mass(params), slugs * LBF_N / FOOT, rtol=1e-12)
    np.testing.assert_allclose(tr.additional_mass(params, "weight"), slugs * LBF_N / G_STD,
                               rtol=1e-12)
    np.testing.assert_array_equal(
        tr.load_factor(params, {"load_factor_includes_1g": True}), [3.0, 1.5])
    np.testing.assert_array_equal(
        tr.load_factor(params, {"load_factor_includes_1g": False}), [2.0, 0.5])


def test_the_one_sample_view_is_the_parameters_as_floats():
    """The one-sample mapping has the parameters' keys, length and values, as Python floats."""
    params = {"flight.pullup": np.array([2.0]), "masses.fuel": np.array([3.5])}
    view = _SampleFloats(params)
    assert list(view) == list(params) and len(view) == 2
    assert "masses.fuel" in view and "masses.engines" not in view
    assert view["flight.pullup"] == 2.0 and type(view["masses.fuel"]) is float


def test_messages_name_the_choices(example1):
    """Refusals name what is available (sorted) and the option that asked."""
    _, params, _, model = example1
    air = _air(params)
    with pytest.raises(UnknownNameError, match=r"available: auto, direct, iterate, model$"):
        tr.trim(*_args(model, 1e5, air), method="lu")
    other = SimpleNamespace(surface=SimpleNamespace(pitch_axis_x=np.array([0.5])))
    with pytest.raises(UnknownNameError, match=r"'SimpleNamespace'; available: BeamWing, FEWing$"):
        tr.tip_leading_edge(other)
    shares = ModeShares(heave=np.array([[1.0, 0.0]]), twist=np.array([[0.0, 1.0]]))
    with pytest.raises(DomainError, match="no shape rule 'flap'; available: bending, torsion") \
            as info:
        select_mode(shares, "flap", option="frequency_1_mode")
    assert info.value.quantity == "frequency_1_mode"


# -- natural frequencies --------------------------------------------------------------------------

def test_frequencies_are_the_clamped_free_closed_forms_by_default(example1):
    """Without ``frequency_<i>_mode`` options the constrained frequencies are the lowest modes.

    Three constrained frequencies (a ``frequency_3`` limit) of the uniform cantilever:
    bending ``(beta_n s)^2 sqrt(EI / (m s^4))`` and torsion ``pi / (2 s) sqrt(GJ / I_p)``,
    merged in ascending order (bending 1, torsion 1, bending 2 for Example 1). Cubic bending
    elements are 1e-8 from the continuum; linear torsion elements (20) O(h^2), 2.6e-4. The
    rules default to positional (``"first"``, ``"second"``, ``"mode 3"``).
    """
    problem, params, x, model = example1
    w = _wing(model)
    bend = [r**2 * math.sqrt(w.ei / (w.m * w.s**4)) for r in BENDING_ROOTS]
    torsion = math.pi / (2 * w.s) * math.sqrt(w.gj / w.ip)
    expected = sorted([*bend, torsion])
    assert expected[1] == torsion
    p3 = dict(params, **{"limits.frequency_3_upper": np.array([1e4])})
    options = {k: v for k, v in problem.options.items() if not k.startswith("frequency_")}
    ctx = AnalysisContext(problem, model, x, p3, options)
    omega = modal_analysis(ctx)["frequencies"][0]
    assert omega.shape == (3,)
    assert omega[0] == pytest.approx(expected[0], rel=1e-7)
    assert omega[1] == pytest.approx(expected[1], rel=5e-4)
    assert omega[2] == pytest.approx(expected[2], rel=1e-5)
    sel = ctx.store["modal"]
    assert isinstance(sel, ModeSelection)
    assert sel.rules == ("first", "second", "mode 3")
    np.testing.assert_array_equal(sel.index, [[0, 1, 2]])


# -- air data -------------------------------------------------------------------------------------

def _standard_atmosphere(h: float) -> tuple[float, float, float]:
    """Pressure [Pa], density [kg/m^3], speed of sound [m/s] of the 1976 atmosphere, h < 11 km.

    Troposphere: ``T = T_0 - L h``, ``p = p_0 (T / T_0)^(g_0 M_0 / (R* L))``, ``rho = p M_0 /
    (R* T)``, ``a = sqrt(gamma R* T / M_0)`` with T_0 = 288.15 K, p_0 = 101,325 Pa,
    L = 6.5 K/km, M_0 = 28.9644 kg/kmol, R* = 8314.32 J/(kmol K), gamma = 1.4 (geopotential
    height ``h``).
    """
    t0, p0, lapse, m0, r_star = 288.15, 101325.0, 0.0065, 28.9644, 8314.32
    temp = t0 - lapse * h
    p = p0 * (temp / t0) ** (G_STD * m0 / (r_star * lapse))
    return p, p * m0 / (r_star * temp), math.sqrt(1.4 * r_star * temp / m0)


def test_table1_air_data_are_the_standard_atmosphere_at_35000_ft(example1):
    """The trim's air data (Table 1) against the 1976 standard atmosphere at 35,000 ft.

    The paper prints rounded values (498 lbf/ft^2, 7.36e-4 slug/ft^3, 973.3 ft/s), within
    0.1 % of the standard atmosphere's 497.96, 7.365e-4 and 972.9 at 35,000 ft geopotential;
    the check allows 0.5 %, which also covers reading the altitude as geometric (0.3 % in
    pressure). A unit slip (slug/ft^3 for kg/m^3: a factor 515) or another altitude (1,000 ft
    is 4.8 % in pressure) shows at once.
    """
    _, params, _, _ = example1
    h = float(params["flight.altitude"][0])
    assert h == pytest.approx(35000 * FOOT, rel=1e-12)
    p, rho, a = _standard_atmosphere(h)
    air = air_data(params)
    assert float(params["flight.pressure"][0]) == pytest.approx(p, rel=5e-3)
    assert air.density[0] == pytest.approx(rho, rel=5e-3)
    assert air.speed_of_sound[0] == pytest.approx(a, rel=5e-3)
    # and the stated data are nearly ideal-gas consistent: a^2 = gamma p / rho within 0.5 %
    assert air.speed_of_sound[0] ** 2 == pytest.approx(
        1.4 * float(params["flight.pressure"][0]) / air.density[0], rel=5e-3)
