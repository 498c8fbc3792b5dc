"""Gust analysis against closed forms and documented limits: a batch of Jordan-block models,
the ends of the default frequency grid, and the inputs of the structural gust case."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.analysis.gust import GustModel, psd_gust_response
from fuzzywing.analysis.gust.model import _stacked_eig
from fuzzywing.exceptions import DomainError


def _jordan_models(lams: np.ndarray, weights: np.ndarray) -> GustModel:
    """One generalized coordinate ``x`` with states ``(x, x')``, ``A = [[l, 1], [0, l]]``.

    A Jordan block has a single eigenvector, so every sample is solved directly. The input
    enters the rate row (``B = (0, 1)``) and the gust force is ``W w_g`` (one point, no delay).
    """
    b = lams.size
    a = np.zeros((b, 2, 2))
    a[:, 0, 0] = a[:, 1, 1] = lams
    a[:, 0, 1] = 1.0
    bmat = np.zeros((b, 2, 1))
    bmat[:, 1, 0] = 1.0
    return GustModel(a=a, b=bmat, gust_weights=weights.reshape(b, 1, 1),
                     delay=np.zeros((b, 1)), n_x=1, rigid_body=False,
                     omega=np.full((b, 1), 3.0))


def test_a_batch_of_defective_models_meets_the_jordan_block_response():
    # (i w I - A)^-1 of a 2x2 Jordan block of eigenvalue l: [[1/d, 1/d^2], [0, 1/d]],
    # d = i w - l, so with B = (0, 1) the first state per unit force is 1/d^2 and the "stress"
    # c x per unit gust velocity is H(w) = c W / (i w - l)^2. Nine samples: more than two blocks
    # of the direct solve, each sample its own eigenvalue and weight.
    b = 9
    lams = -np.linspace(0.5, 4.5, b)
    weights = np.linspace(1.0, 3.0, b)
    gm = _jordan_models(lams, weights)
    assert not _stacked_eig(gm)[2].any()
    omega = np.linspace(0.0, 20.0, 801)
    coef = np.linspace(2.0, 10.0, b)
    res = psd_gust_response(gm, speed=100.0, scale=300.0, intensity=2.0,
                            stress_coeff=coef[:, None], omega=omega)
    exact = (coef * weights)[:, None] / (1j * omega[None, :] - lams[:, None]) ** 2
    np.testing.assert_allclose(res.stress_response[:, 0, :], exact, rtol=1e-12)


def test_default_grid_runs_from_a_thousandth_of_the_corner_to_twenty_peaks():
    # psd_gust_response's documented default: each sample's grid from 1e-3 V / L to 20 times
    # its highest peak, here with a mode far below the spectrum's corner V / L, whose refined
    # points would otherwise reach below the grid's start
    v, scale = 100.0, 300.0
    lams = np.array([-1e-3, -0.5])
    gm = _jordan_models(lams, np.ones(2))
    gm = GustModel(a=gm.a, b=gm.b, gust_weights=gm.gust_weights, delay=gm.delay, n_x=1,
                   rigid_body=False, omega=np.array([[3e-4], [5.0]]))
    res = psd_gust_response(gm, speed=v, scale=scale, intensity=1.0,
                            stress_coeff=np.ones((2, 1)))
    np.testing.assert_allclose(res.omega[:, 0], 1e-3 * v / scale, rtol=1e-12)
    np.testing.assert_allclose(res.omega[:, -1], [max(20 * 3e-4, 1.0), 20 * 5.0], rtol=1e-12)
    assert np.all(np.diff(res.omega, axis=1) >= 0.0)


@pytest.mark.parametrize("length", [0.0, -2.0])
def test_gust_case_names_a_bad_gust_length(length, nominal_params):
    from fuzzywing import load_problem
    from fuzzywing.analysis.gust import gust_of_model
    from fuzzywing.structure import build_model

    prob = load_problem("example1")
    params = nominal_params(prob)
    params["gust.length_chords"] = np.array([length])
    model = build_model(prob, prob.design.x0[None, :], params)
    with pytest.raises(DomainError) as err:
        gust_of_model(model, params, prob.options, model.modes(1))
    assert err.value.quantity == "gust.length_chords"


def _spring_wing(omega: float = 100.0) -> GustModel:
    """A restrained rigid wing on a spring (one mode, four points, quasi-steady strips)."""
    from fuzzywing.analysis.gust import gust_model

    return gust_model(density=0.55, speed=150.0, mach=0.5, area=np.full((1, 4), 2.5),
                      x=np.linspace(0.0, 1.0, 4)[None], y=np.zeros((1, 4)),
                      w_shapes=np.full((1, 4, 1), 0.1), wx_shapes=np.zeros((1, 4, 1)),
                      omega=[omega], chord=1.0, aero="quasi_steady")


@pytest.mark.parametrize("bad,quantity", [
    ({"speed": 0.0}, "speed"),
    ({"speed": -150.0}, "speed"),
    ({"scale": 0.0}, "scale"),
    ({"intensity": -1.0}, "intensity"),
])
def test_psd_response_names_bad_input(bad, quantity):
    kw = {"speed": 150.0, "scale": 700.0, "intensity": 3.0, "stress_coeff": np.ones((1, 1)),
          **bad}
    with pytest.raises(DomainError) as err:
        psd_gust_response(_spring_wing(), **kw)
    assert err.value.quantity == quantity
    # a zero intensity is allowed: no design stress
    zero = psd_gust_response(_spring_wing(), speed=150.0, scale=700.0, intensity=0.0,
                             stress_coeff=np.ones((1, 1)))
    assert zero.design_stress[0] == 0.0 and zero.a_bar[0] > 0.0


def test_discrete_gust_refuses_too_few_and_too_many_steps():
    from fuzzywing.analysis.gust import discrete_gust_response
    from fuzzywing.analysis.gust.discrete import MAX_GUST_STEPS

    gm = _spring_wing()
    kw = dict(speed=150.0, u_max=3.0, gust_length=30.0, stress=np.ones((1, 1)))
    with pytest.raises(DomainError) as err:
        discrete_gust_response(gm, n_out=2, **kw)
    assert err.value.quantity == "n_out" and "at least 3" in str(err.value)
    assert discrete_gust_response(gm, n_out=3, **kw).t.shape == (1, 3)
    with pytest.raises(DomainError) as err:
        discrete_gust_response(gm, duration=0.0, **kw)
    assert err.value.quantity == "duration"
    # the default step, 1/60 of the period of a 1e7 rad/s mode (1.05e-8 s), over the gust's
    # 0.2 s passage: 1.9e7 steps, beyond the limit
    with pytest.raises(DomainError) as err:
        discrete_gust_response(_spring_wing(1e7), **kw)
    assert err.value.quantity == "gust" and f"{MAX_GUST_STEPS:,}" in str(err.value)


def test_discrete_gust_without_a_stress_recovery_has_zero_stress():
    from fuzzywing.analysis.gust import discrete_gust_response

    res = discrete_gust_response(_spring_wing(), speed=150.0, u_max=3.0, gust_length=30.0,
                                 n_out=101)
    assert res.stress.shape == (1, 101) and not res.stress.any()
    assert res.max_stress[0] == 0.0
    assert np.abs(res.modal).max() > 0.0  # the wing did respond
    # the gust at the first strip: (U/2)(1 - cos(2 pi V t / L_g)) while it passes
    inside = 150.0 * res.t[0] <= 30.0
    np.testing.assert_allclose(
        res.gust_velocity[0][inside],
        1.5 * (1.0 - np.cos(2.0 * np.pi * 150.0 * res.t[0][inside] / 30.0)), atol=1e-12)
    np.testing.assert_array_equal(res.gust_velocity[0][~inside], 0.0)


# R. T. Jones's exponential approximations (Bisplinghoff, Ashley & Halfman, Aeroelasticity,
# 1955, Eqs. 5-311 and 5-379): phi(s) = 1 - sum A exp(-b s) for Wagner's function (lift
# growth after a step in angle of attack) and psi(s) likewise for Kussner's (lift growth in a
# sharp-edged gust), s = 2 V t / c the distance travelled in semichords
JONES_WAGNER = ((0.165, 0.0455), (0.335, 0.3))
JONES_KUSSNER = ((0.5, 0.13), (0.5, 1.0))


def test_jones_functions_start_at_half_and_at_zero_lift():
    from fuzzywing.analysis.gust import KUSSNER, WAGNER

    assert WAGNER == JONES_WAGNER and KUSSNER == JONES_KUSSNER
    # a step in angle of attack starts at half its final lift, a sharp-edged gust from zero
    assert 1.0 - sum(a for a, _ in JONES_WAGNER) == pytest.approx(0.5, abs=1e-15)
    assert 1.0 - sum(a for a, _ in JONES_KUSSNER) == pytest.approx(0.0, abs=1e-15)


def _plunge_by_duhamel(t, delays, *, mass, damping, rate, u_max, length, speed, unsteady):
    """Plunge h(t) of a rigid airplane in a 1-cosine gust, by Duhamel's integrals.

    ``M h'' = D sum_p/P int psi(t - tau) w_p'(tau) d tau - D int phi(t - tau) h''(tau) d tau``
    (the gust lift of each point through Kussner's function, the lift of the plunge's
    downwash h'/V through Wagner's, D = rho V a S / 2, w_p the gust reaching point p at
    ``tau_p``); ``psi = phi = 1`` for quasi-steady strips. The gust term in closed form,
    ``int_0^t' exp(-beta (t - tau)) sin(W tau) d tau
    = exp(-beta t) [exp(beta t') (beta sin W t' - W cos W t') + W] / (beta^2 + W^2)``,
    the Volterra equation of the second kind in ``h''`` by the trapezoidal rule on the grid
    ``t`` (even steps) and ``h`` by two trapezoidal integrations.
    """
    dt = t[1] - t[0]
    big_t, om = length / speed, 2.0 * np.pi * speed / length
    kussner = JONES_KUSSNER if unsteady else ()
    wagner = JONES_WAGNER if unsteady else ()
    force = np.zeros_like(t)
    for tau in delays:
        tl = np.maximum(t - tau, 0.0)
        tp = np.minimum(tl, big_t)
        g = 0.5 * u_max * (1.0 - np.cos(om * tp))
        for a_j, b_j in kussner:
            beta = b_j * rate
            conv = np.exp(-beta * tl) * (np.exp(beta * tp) * (beta * np.sin(om * tp)
                                                              - om * np.cos(om * tp)) + om)
            g = g - a_j * 0.5 * u_max * om * conv / (beta**2 + om**2)
        force += damping * g / len(delays)
    phi = np.ones_like(t) - sum(a_j * np.exp(-b_j * rate * t) for a_j, b_j in wagner)
    acc = np.zeros_like(t)
    acc[0] = force[0] / mass
    for k in range(1, t.size):
        conv = dt * (0.5 * phi[k] * acc[0] + phi[k - 1:0:-1] @ acc[1:k])
        acc[k] = (force[k] - damping * conv) / (mass + 0.5 * damping * dt * phi[0])
    vel = np.concatenate([[0.0], np.cumsum(0.5 * dt * (acc[1:] + acc[:-1]))])
    return np.concatenate([[0.0], np.cumsum(0.5 * dt * (vel[1:] + vel[:-1]))])


@pytest.mark.parametrize("aero", ["unsteady", "quasi_steady"])
@pytest.mark.parametrize("sweep", [0.0, 0.6])
def test_free_plunge_in_a_gust_meets_the_wagner_kussner_integral_equation(aero, sweep):
    # a rigid airplane of 600 kg on four strips of 2.5 m^2 (D = rho V a S / 2 = 2,993 kg/s, so
    # its time constant M / D is the gust's 0.2 s passage), a wing mode decoupled from it (no
    # coupling, no displacement at the points); with sweep the strips' leading edges are up
    # to 0.6 m aft and the gust reaches them x / V later
    from fuzzywing.analysis.gust import discrete_gust_response, gust_model

    rho, speed, mach, chord, mass, u_max, length = 0.55, 150.0, 0.5, 1.0, 600.0, 3.0, 30.0
    xs = np.linspace(0.0, sweep, 4)
    gm = gust_model(density=rho, speed=speed, mach=mach, area=np.full((1, 4), 2.5),
                    x=xs[None], y=np.linspace(0.0, 3.0, 4)[None], w_shapes=np.zeros((1, 4, 1)),
                    wx_shapes=np.zeros((1, 4, 1)), omega=[20.0], chord=chord, mass=mass,
                    coupling=[0.0], aero=aero)
    res = discrete_gust_response(gm, speed=speed, u_max=u_max, gust_length=length,
                                 duration=0.4, n_out=8001)
    damping = 0.5 * rho * speed * 2.0 * np.pi / np.sqrt(1.0 - mach**2) * 10.0
    ref = _plunge_by_duhamel(res.t[0], xs / speed, mass=mass, damping=damping,
                             rate=2.0 * speed / chord, u_max=u_max, length=length,
                             speed=speed, unsteady=aero == "unsteady")
    # both second order in the step (5e-5 s): they agree to 1.5e-8 of the peak plunge
    np.testing.assert_allclose(res.plunge[0], ref, rtol=0, atol=1e-6 * np.abs(ref).max())
    np.testing.assert_array_equal(res.modal, 0.0)


def test_standard_atmosphere_in_the_isothermal_layer():
    # U.S. Standard Atmosphere 1976 (Table I): at the tropopause, 11 km geopotential, T = 216.65 K
    # and p = 22,632.06 Pa; above it T stays and p = p_11 exp(-g0 (H - 11 km) / (R T)), so at
    # 15 km p = 12,044.6 Pa and rho = p / (R T) = 0.19367 kg/m^3; a = sqrt(1.4 R T) = 295.07 m/s
    from fuzzywing.analysis.gust import isa

    r_air, t11 = 287.05287, 216.65
    for h in (11000.0, 15000.0, 20000.0):
        p = 22632.06 * np.exp(-9.80665 * (h - 11000.0) / (r_air * t11))
        rho, a = isa(h)
        assert float(rho) == pytest.approx(p / (r_air * t11), rel=1e-5)
        assert float(a) == pytest.approx(295.07, abs=0.01)
    assert float(isa(15000.0)[0]) == pytest.approx(0.19367, rel=1e-4)
    # the batch keeps its shape: one value per altitude
    rho, a = isa(np.array([0.0, 15000.0]))
    assert rho.shape == a.shape == (2,)
    for bad in (20001.0, -1001.0, np.nan):
        with pytest.raises(DomainError) as err:
            isa(bad)
        assert err.value.quantity == "gust.altitude" and "[-1, 20] km" in str(err.value)


def test_first_order_hold_of_a_unit_step_is_the_exponential_approach():
    # s' = l s + u with u = 1 from t = 0 on (a constant is linear between the samples, so the
    # hold is exact): s(t) = (exp(l t) - 1) / l, for a stable, an unstable and a complex pole
    from fuzzywing.analysis.gust.hold import _hold_response

    lams = np.array([-3.0, 0.5, -1.0 + 4.0j])
    t = np.linspace(0.0, 2.0, 41)
    a = np.zeros((3, 2, 2))
    a[:2, 0, 0] = lams[:2].real
    # the complex pole as the real 2x2 block [[re, -im], [im, re]] driven in its first state:
    # s_1 + i s_2 = (exp(l t) - 1) / l
    a[:2, 1, 1] = -1.0
    a[2] = [[-1.0, -4.0], [4.0, -1.0]]
    bmat = np.zeros((3, 2, 1))
    bmat[:, 0, 0] = 1.0
    u = np.ones((3, 1, t.size))
    out = _hold_response(a, bmat, u, t[1] - t[0])
    exact = (np.exp(lams[:, None] * t[None, :]) - 1.0) / lams[:, None]
    np.testing.assert_allclose(out[:2, 0], exact[:2].real, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(out[2, 0] + 1j * out[2, 1], exact[2], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(out[:2, 1], 0.0, atol=1e-15)


def test_lift_slope_from_incompressible_to_the_subsonic_limit():
    from fuzzywing.analysis.gust import lift_slope

    # thin-airfoil theory 2 pi at M = 0, Prandtl-Glauert 2 pi / sqrt(1 - M^2) above
    assert float(lift_slope(0.0)) == pytest.approx(2.0 * np.pi, rel=1e-15)
    assert float(lift_slope(0.6)) == pytest.approx(2.0 * np.pi / 0.8, rel=1e-15)
    for bad in (-0.01, 0.95, np.nan):
        with pytest.raises(DomainError):
            lift_slope(bad)


def _strip_model(**over):
    from fuzzywing.analysis.gust import gust_model

    kw = dict(density=0.55, speed=150.0, mach=0.5, area=np.full((1, 4), 2.5),
              x=np.zeros((1, 4)), y=np.linspace(0.0, 3.0, 4)[None],
              w_shapes=np.full((1, 4, 1), 0.1), wx_shapes=np.zeros((1, 4, 1)), omega=[20.0],
              chord=1.0, aero="quasi_steady")
    kw.update(over)
    return gust_model(**kw)


def test_per_sample_damping_alone_sets_the_batch():
    # clamped wing, one mass-normalized mode (phi = 0.1 at the four points): the rate row of
    # the state matrix is -(2 zeta omega + (q a / V) sum A_p phi_p^2) on x'
    gm = _strip_model(damping=np.array([0.0, 0.05]))
    assert gm.a.shape == (2, 2, 2)
    qa_v = 0.5 * 0.55 * 150.0 * 2.0 * np.pi / np.sqrt(0.75)
    aero = qa_v * 10.0 * 0.1**2
    np.testing.assert_allclose(gm.a[:, 1, 1], [-aero, -(2 * 0.05 * 20.0 + aero)], rtol=1e-14)
    np.testing.assert_allclose(gm.a[:, 1, 0], -400.0, rtol=1e-14)


def test_gust_model_names_a_bad_chord_and_bad_areas():
    for chord in (0.0, -1.0):
        with pytest.raises(DomainError) as err:
            _strip_model(chord=chord)
        assert err.value.quantity == "chord"
    for area in (np.zeros((1, 4)), np.array([[1.0, -1.0, 1.0, 1.0]])):
        with pytest.raises(DomainError) as err:
            _strip_model(area=area)
        assert err.value.quantity == "area"
        assert "point areas must be >= 0 with a positive sum" in str(err.value)


def test_strips_of_a_three_point_layout():
    # the spanwise tolerance of a strip is half the mean spacing of the stations, taken as
    # ptp(y) / sqrt(P) for P points: 0.5 * 1 / sqrt(3) = 0.289 m here, so the points at
    # y = 0 and 0.27 m share a strip (its leading edge x = 0) and the one at 1 m is its own
    from fuzzywing.analysis.gust.model import _leading_edge_delay

    x = np.array([[0.0, 0.5, 0.3]])
    y = np.array([[0.0, 0.27, 1.0]])
    np.testing.assert_allclose(_leading_edge_delay(x, y, np.array([100.0])),
                               [[0.0, 0.0, 0.003]], rtol=1e-14)
    y_apart = np.array([[0.0, 0.30, 1.0]])  # 0.30 m apart: beyond the tolerance
    np.testing.assert_allclose(_leading_edge_delay(x, y_apart, np.array([100.0])),
                               [[0.0, 0.005, 0.003]], rtol=1e-14)
