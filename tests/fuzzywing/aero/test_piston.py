"""Piston theory: lift slope, aerodynamic-centre shift, linearisation, modal projection."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.aero.piston import (
    generalized_matrices,
    nonlinear_pressure_jump,
    point_forces,
    steady_force_coefficients,
    thickness_coefficients,
)
from fuzzywing.exceptions import DomainError
from fuzzywing.structure.beam import BeamWing

GAMMA = 1.4
RHO, A = np.array([0.38]), np.array([296.7])  # about Table 1's 35,000 ft air, SI


@pytest.fixture(scope="module")
def wing():
    # a double wedge of thickness ratio 0.1, chord 4 m, span 10 m
    return BeamWing(4.0, 0.4, 10.0, 7e10, 2.7e10, 2800.0, 0.1, n_elements=6)


def pitch_loads(wing, mach, order):
    """Lift and nose-up moment about mid-chord of a rigid unit pitch (dw/dx = -1)."""
    s = wing.surface
    f = point_forces(s, None, -np.ones((1, s.n_points, 1)), mach, RHO, A, order, GAMMA)[0, :, 0]
    lift = f.sum()
    moment = np.sum(f * (wing.chord[0] / 2 - s.x[0]))
    return lift, moment


@pytest.mark.parametrize("mach", [1.5, 2.0, 5.0, 10.0])
@pytest.mark.parametrize("order", [1, 2])
def test_lift_slope_is_4_over_mach(wing, mach, order):
    # Ackeret / first-order piston theory: C_L = 4 alpha / M; the second-order thickness term
    # is odd about the ridge of a double wedge and adds no lift
    lift, _ = pitch_loads(wing, mach, order)
    q = 0.5 * RHO[0] * (mach * A[0]) ** 2
    assert lift / (q * wing.surface.planform_area[0]) == pytest.approx(4 / mach, rel=1e-12)


def test_third_order_lift_slope(wing):
    # third order adds (gamma+1)/4 M^2 tau^2 to phi everywhere: C_L = 4/M (1 + (g+1)/4 M^2 tau^2)
    mach, tau = 3.0, 0.1
    lift, _ = pitch_loads(wing, mach, 3)
    q = 0.5 * RHO[0] * (mach * A[0]) ** 2
    exact = 4 / mach * (1 + (GAMMA + 1) / 4 * mach**2 * tau**2)
    assert lift / (q * wing.surface.planform_area[0]) == pytest.approx(exact, rel=1e-12)


@pytest.mark.parametrize("mach", [2.0, 8.0])
def test_aerodynamic_centre_shift_second_order(wing, mach):
    # second order: the centre of pressure of a pitching double wedge lies (gamma+1) M tau / 4
    # semichords ahead of mid-chord (Ashley & Zartarian 1956); first order: at mid-chord
    tau, b = 0.1, wing.chord[0] / 2
    lift, moment = pitch_loads(wing, mach, 2)
    assert moment / lift / b == pytest.approx((GAMMA + 1) * mach * tau / 4, rel=1e-12)
    lift1, moment1 = pitch_loads(wing, mach, 1)
    assert abs(moment1 / lift1) < 1e-12 * b


@pytest.mark.parametrize("order", [1, 2, 3])
def test_linearisation_matches_the_full_series(order):
    # d(Delta p)/dv at v = 0 of the nonlinear piston formula equals -2 rho a phi
    slope = np.array([0.08, -0.08, 0.0])
    mach, a, rho, dv = 4.0, 300.0, 0.4, 1e-3
    fd = (nonlinear_pressure_jump(slope, dv, mach, a, rho, order, GAMMA) -
          nonlinear_pressure_jump(slope, -dv, mach, a, rho, order, GAMMA)) / (2 * dv)
    c = thickness_coefficients(order, GAMMA)
    phi = sum(ck * (mach * slope) ** k for k, ck in enumerate(c))
    np.testing.assert_allclose(fd, -2 * rho * a * phi, rtol=1e-8)


def test_modal_matrices_reproduce_point_forces(wing):
    modes = wing.modes(4)
    w, wx = wing.point_displacement(modes.shapes)
    pm = generalized_matrices(wing.surface, w, wx, 3, GAMMA)
    rng = np.random.default_rng(3)
    q, qd = rng.normal(size=(1, 4, 1)), rng.normal(size=(1, 4, 1))
    mach = 6.5
    f = point_forces(wing.surface, w @ qd, wx @ q, mach, RHO, A, 3, GAMMA)
    gen = np.swapaxes(w, 1, 2) @ f  # Phi^T P^T f
    direct = -(pm.stiffness(mach, RHO, A) @ q + pm.damping(mach, RHO, A) @ qd)
    np.testing.assert_allclose(gen, direct, rtol=1e-10)
    # the steady coefficients are the steady case of point_forces
    c = steady_force_coefficients(wing.surface, mach, RHO, A, 3, GAMMA)
    np.testing.assert_allclose(c[:, :, None] * (wx @ q),
                               point_forces(wing.surface, None, wx @ q, mach, RHO, A, 3, GAMMA))
    # aerodynamic damping of piston theory is positive definite (energy is radiated)
    assert np.all(np.linalg.eigvalsh(pm.damping(mach, RHO, A)) > 0)


def test_bad_order():
    with pytest.raises(DomainError) as info:
        thickness_coefficients(4, GAMMA)
    assert info.value.quantity == "piston_order"
