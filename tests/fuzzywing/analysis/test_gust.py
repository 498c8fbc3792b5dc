"""Gust: atmosphere, spectrum, quasi-static limit, single-DOF PSD closed forms, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from fuzzywing.analysis.gust import (
    VON_KARMAN_CONSTANT,
    discrete_gust_response,
    gust_model,
    isa,
    lift_slope,
    one_minus_cosine_gust,
    psd_gust_response,
    quasi_static_gust_load,
    spectral_rms,
    von_karman_psd,
)
from fuzzywing.exceptions import DomainError
from fuzzywing.units import ureg

ALT = ureg.Quantity(24993.6, "ft").to("m").magnitude   # Tables 1 and 3, gust altitude
SPEED = ureg.Quantity(508, "ft/s").to("m/s").magnitude  # Tables 1 and 3, forward velocity
SCALE = ureg.Quantity(2500, "ft").to("m").magnitude     # Tables 1 and 3, scale of turbulence


def test_standard_atmosphere_at_the_gust_altitude():
    rho, a = isa(ALT)
    # Table 3 prints 0.001066 lb-s^2/ft^4 at 25,000 ft (ISA); 1 slug/ft^3 = 515.379 kg/m^3
    assert float(rho) == pytest.approx(0.001066 * 515.379, rel=2e-3)
    # so 508 ft/s is Mach 0.50 (PHYSICS.md: "about M 0.49")
    assert SPEED / float(a) == pytest.approx(0.500, abs=2e-3)
    # sea level: 1.225 kg/m^3 and 340.29 m/s (ICAO Doc 7488)
    rho0, a0 = isa(0.0)
    assert float(rho0) == pytest.approx(1.225, rel=1e-4)
    assert float(a0) == pytest.approx(340.294, rel=1e-5)


def test_von_karman_spectrum_has_unit_variance():
    # with u = 1.339 L omega / V the integral is (1/(1.339 pi)) int (1 + 8u^2/3)/(1+u^2)^(11/6) du
    # = (B(1/2, 4/3) + 8/3 B(3/2, 1/3)) / (2 * 1.339 pi) (Euler's Beta integral) = 1
    from scipy.special import beta

    assert VON_KARMAN_CONSTANT == pytest.approx(1.339, abs=1e-3)  # MIL-F-8785C's rounding
    unit = (beta(0.5, 4 / 3) + 8 / 3 * beta(1.5, 1 / 3)) / (2 * VON_KARMAN_CONSTANT * np.pi)
    assert unit == pytest.approx(1.0, rel=1e-12)
    u = np.geomspace(1e-3, 1e3, 5)
    w = u * SPEED / (VON_KARMAN_CONSTANT * SCALE)
    expected = SCALE / (np.pi * SPEED) * (1 + 8 / 3 * u**2) / (1 + u**2) ** (11 / 6)
    np.testing.assert_allclose(von_karman_psd(w, SCALE, SPEED), expected, rtol=1e-12)
    total = sum(quad(lambda x: float(von_karman_psd(x, SCALE, SPEED)), lo, hi, limit=200)[0]
                for lo, hi in ((0, 1), (1, 1e3), (1e3, 1e6)))
    assert total == pytest.approx(1.0, abs=1e-4)  # the omega^-5/3 tail beyond 1e6 rad/s


def _restrained_dof(aero: str, k: float = 1e6, m: float = 100.0, area: float = 10.0):
    """A rigid wing on a spring (one DOF, clamped: no plunge), unit-mass-normalized shape."""
    rho, a = isa(ALT)
    pts = 4
    gm = gust_model(density=rho, speed=SPEED, mach=SPEED / a, area=np.full((1, pts), area / pts),
                    x=np.linspace(0.0, 1.0, pts)[None], y=np.zeros((1, pts)),
                    w_shapes=np.full((1, pts, 1), 1 / np.sqrt(m)), wx_shapes=np.zeros((1, pts, 1)),
                    omega=[np.sqrt(k / m)], chord=1.0, aero=aero)
    spring_stress = np.array([[k / np.sqrt(m)]])  # "stress" = spring force per unit q
    return gm, spring_stress, float(rho), float(a)


@pytest.mark.parametrize("aero", ["quasi_steady", "unsteady"])
def test_long_gust_approaches_the_quasi_static_load(aero):
    gm, coef, rho, a = _restrained_dof(aero)
    qs = quasi_static_gust_load(rho, SPEED, float(lift_slope(SPEED / a)), 10.0, 3.0)
    ratios = []
    for lg in (100.0, 1000.0, 10000.0):
        res = discrete_gust_response(gm, speed=SPEED, u_max=3.0, gust_length=lg, stress=coef,
                                     n_out=4001)
        ratios.append(res.max_stress[0] / qs)
    dev = np.abs(np.array(ratios) - 1.0)
    assert dev[2] < 1e-4 and dev[0] > dev[1] > dev[2]


def test_kussner_lag_lowers_the_peak_of_a_short_gust():
    qs_model, coef, *_ = _restrained_dof("quasi_steady")
    un_model, *_ = _restrained_dof("unsteady")
    kw = dict(speed=SPEED, u_max=3.0, gust_length=3.0, stress=coef, n_out=4001)
    assert discrete_gust_response(un_model, **kw).max_stress[0] < \
        discrete_gust_response(qs_model, **kw).max_stress[0]


def test_spectral_rms_of_a_single_dof_oscillator_in_white_noise():
    # x'' + 2 z w x' + w^2 x = f/m, one-sided white force spectrum G0:
    # sigma_x^2 = pi G0 / (4 z w^3 m^2) (Crandall & Mark, Random Vibration, 1963)
    m, w, z, g0 = 2.0, 10.0, 0.02, 3.0
    om = np.concatenate([np.linspace(0, 9, 2000), np.linspace(9, 11, 20000)[1:],
                         np.linspace(11, 1e4, 200000)[1:]])
    h = 1.0 / (m * (w**2 - om**2 + 2j * z * w * om))
    exact = np.sqrt(np.pi * g0 / (4 * z * w**3 * m**2))
    assert float(spectral_rms(om, h, np.full_like(om, g0))) == pytest.approx(exact, rel=1e-4)


@pytest.mark.parametrize("aero", ["quasi_steady"])
def test_psd_of_a_single_dof_matches_its_closed_form_transfer(aero):
    # quasi-steady strip theory on a restrained rigid wing:
    # m x'' + (rho V a S / 2) x' + k x = (rho V a S / 2) w_g  (aerodynamic damping only)
    k, m, area = 1e6, 100.0, 10.0
    gm, coef, rho, a = _restrained_dof(aero, k=k, m=m, area=area)
    res = psd_gust_response(gm, speed=SPEED, scale=SCALE, intensity=3.0, stress_coeff=coef)
    d = 0.5 * rho * SPEED * float(lift_slope(SPEED / a)) * area

    def integrand(w):
        hx = d / (k - m * w**2 + 1j * w * d)  # spring force k x per unit gust velocity
        return abs(k * hx) ** 2 * float(von_karman_psd(w, SCALE, SPEED))

    w0 = np.sqrt(k / m)
    parts = [quad(integrand, lo, hi, limit=400)[0]
             for lo, hi in ((0, 0.5 * w0), (0.5 * w0, 2 * w0), (2 * w0, np.inf))]
    exact = np.sqrt(sum(parts))
    assert res.a_bar[0] == pytest.approx(exact, rel=2e-3)
    assert res.design_stress[0] == pytest.approx(3.0 * res.a_bar[0], rel=1e-12)
    # low-frequency limit of the response: the quasi-static gust load
    assert abs(res.stress_response[0, 0, 0]) == pytest.approx(d, rel=1e-3)


def test_free_plunge_alleviates_the_gust_load():
    # the same spring wing mounted on a free airplane: the plunge relieves the load
    rho, a = isa(ALT)
    pts, m, k, area = 4, 100.0, 1e6, 10.0
    common = dict(density=rho, speed=SPEED, mach=SPEED / a, area=np.full((1, pts), area / pts),
                  x=np.linspace(0.0, 1.0, pts)[None], y=np.zeros((1, pts)),
                  w_shapes=np.full((1, pts, 1), 1 / np.sqrt(m)), wx_shapes=np.zeros((1, pts, 1)),
                  omega=[np.sqrt(k / m)], chord=1.0)
    coef = np.array([[k / np.sqrt(m)]])
    clamped = gust_model(**common)
    free = gust_model(mass=500.0, coupling=[np.sqrt(m)], **common)
    kw = dict(speed=SPEED, u_max=3.0, gust_length=30.0, stress=coef, n_out=4001)
    assert discrete_gust_response(free, **kw).max_stress[0] < \
        discrete_gust_response(clamped, **kw).max_stress[0]


@pytest.mark.parametrize("bad,quantity", [
    ({"density": 0.0}, "density"),
    ({"mach": 0.97}, "gust mach"),
    ({"omega": [0.0]}, "omega"),
    ({"aero": "theodorsen"}, "aero"),
    ({"mass": -3.0}, "mass"),
])
def test_bad_input_names_the_quantity(bad, quantity):
    kw = dict(density=0.55, speed=SPEED, mach=0.5, area=np.ones((1, 2)), x=np.zeros((1, 2)),
              y=np.zeros((1, 2)), w_shapes=np.ones((1, 2, 1)), wx_shapes=np.zeros((1, 2, 1)),
              omega=[10.0], chord=1.0)
    kw.update(bad)
    with pytest.raises(DomainError) as err:
        gust_model(**kw)
    assert err.value.quantity == quantity


def test_bad_gust_length():
    gm, coef, *_ = _restrained_dof("quasi_steady")
    with pytest.raises(DomainError) as err:
        discrete_gust_response(gm, speed=SPEED, u_max=3.0, gust_length=0.0, stress=coef)
    assert err.value.quantity == "gust_length"


# -- wired to the structural model (Example 1 beam) -----------------------------------------------


def test_example1_gust_takes_the_larger_approach():
    from fuzzywing import load_problem
    from fuzzywing.kernel import analyze

    prob = load_problem("example1")
    res = analyze(prob, analyses=["gust"])
    big = np.maximum(res["stress_gust_discrete"], res["stress_gust_psd"])
    np.testing.assert_array_equal(res["stress_gust"], big)
    assert res["gust_mach"][0] == pytest.approx(0.5, abs=2e-3)
    assert res.constraints["stress_gust"][0] == pytest.approx(
        res["stress_gust"][0] / prob.value("limits.stress_gust") - 1.0)


def test_example1_long_gust_on_a_heavy_airplane_is_quasi_static():
    # airplane 1e6 times heavier in a gust 2000 chords long: the plunge's time constant
    # M V / (q a S) ~ 5e5 s dwarfs the 74 s of the gust, and the first mode responds statically
    # to the quasi-steady gust lift q a A_p U / V of the points
    from fuzzywing import load_problem
    from fuzzywing.analysis._dynamics import modal_basis
    from fuzzywing.analysis.gust import gust_of_model
    from fuzzywing.kernel import _params
    from fuzzywing.structure import build_model

    prob = load_problem("example1")
    heavy = {"masses.fuselage": prob.value("masses.fuselage") * 1e6, "gust.length_chords": 2000.0}
    params, _ = _params(prob, heavy, 1)
    model = build_model(prob, prob.design.x0[None, :], params)
    case = gust_of_model(model, params, {**prob.options, "gust_aero": "quasi_steady"}, n_out=4001)
    rho, a = isa(prob.value("gust.altitude"))
    v = prob.value("gust.forward_velocity")
    u = prob.value("gust.max_velocity")
    f = 0.5 * rho * v**2 * lift_slope(v / a) * model.surface.area * u / v  # (1, P) [N]
    basis = modal_basis(model, 1)
    load = model.point_loads(f[:, :, None])  # (1, n_dof, 1)
    q = np.einsum("bdn,bdk->bnk", basis.shapes, load) / basis.omega[:, :, None] ** 2
    static = basis.stress(q)[0, 0]
    assert case.discrete.max_stress[0] == pytest.approx(static, rel=2e-3)


def test_small_matrix_exponential_matches_scipy():
    import scipy.linalg

    from fuzzywing.analysis._dynamics import expm_small

    rng = np.random.default_rng(7)
    for n, scale in ((2, 0.1), (6, 3.0), (16, 40.0)):
        a = rng.normal(size=(n, n)) * scale
        ref = scipy.linalg.expm(a)
        np.testing.assert_allclose(expm_small(a), ref, rtol=0, atol=1e-11 * np.abs(ref).max())
    # a nilpotent (defective) matrix: exp([[0, t], [0, 0]]) = [[1, t], [0, 1]]
    np.testing.assert_allclose(expm_small(np.array([[0.0, 2.5], [0.0, 0.0]])),
                               [[1.0, 2.5], [0.0, 1.0]], atol=1e-15)


def test_default_frequency_grid_is_converged_for_example1():
    # the per-sample grid (log-spaced + dense near the natural and aeroelastic frequencies)
    # against 400,000 log-spaced points
    from fuzzywing import load_problem
    from fuzzywing.analysis._dynamics import half_airplane_mass, modal_basis
    from fuzzywing.kernel import _params
    from fuzzywing.structure import build_model

    prob = load_problem("example1")
    params, _ = _params(prob, None, 1)
    model = build_model(prob, prob.design.x0[None, :], params)
    basis = modal_basis(model, 1)
    surf = model.surface
    mac = (surf.area * surf.chord).sum(axis=1) / surf.area.sum(axis=1)
    rho, a = isa(params["gust.altitude"])
    v = params["gust.forward_velocity"]
    w, wx = model.point_displacement(basis.shapes)
    gm = gust_model(density=rho, speed=v, mach=v / a, area=surf.area, x=surf.x, y=surf.y,
                    w_shapes=w, wx_shapes=wx, omega=basis.omega, chord=mac,
                    mass=half_airplane_mass(model, params, prob.options), coupling=basis.coupling)
    kw = dict(speed=v, scale=params["gust.turbulence_scale"],
              intensity=params["gust.design_intensity"],
              stress_coeff=basis.signed_stress_coefficients())
    default = psd_gust_response(gm, **kw)
    fine = psd_gust_response(gm, omega=np.geomspace(1e-5, 1e4, 400_000), **kw)
    assert default.a_bar[0] == pytest.approx(fine.a_bar[0], rel=1e-3)


def test_time_and_frequency_domain_agree():
    # the discrete-gust history of the unsteady (Wagner/Kussner) model equals the inverse
    # Fourier transform of its frequency response times the gust's spectrum: the PSD and the
    # discrete approach use one model
    gm, coef, *_ = _restrained_dof("unsteady", k=2e5, m=100.0)
    lg, u = 20.0, 3.0
    dt, n = 1e-3, 2**15  # 32.8 s: the response has decayed
    res = discrete_gust_response(gm, speed=SPEED, u_max=u, gust_length=lg, stress=coef,
                                 duration=(n - 1) * dt, n_out=n)
    signed = coef[0, 0] * res.modal[0, 0]
    t = np.arange(n) * dt
    wg = np.where(SPEED * t <= lg, 0.5 * u * (1 - np.cos(2 * np.pi * SPEED * t / lg)), 0.0)
    omega = 2 * np.pi * np.fft.rfftfreq(n, dt)
    h = psd_gust_response(gm, speed=SPEED, scale=SCALE, intensity=1.0, stress_coeff=coef,
                          omega=omega).stress_response[0, 0]
    via_fft = np.fft.irfft(h * np.fft.rfft(wg), n)
    # the two differ by the sampling of the input (first-order hold against the FFT's
    # trigonometric interpolation), second order in dt: 9e-5 of the peak at 1 ms
    np.testing.assert_allclose(via_fft, signed, rtol=0, atol=3e-4 * np.abs(signed).max())


@pytest.mark.parametrize("delayed", [False, True])
def test_batched_psd_response_matches_the_per_sample_solve(delayed, monkeypatch,
                                                           varied_example1):
    # varied Example 1 designs and data: the stacked eigen-decompositions (modal superposition
    # of the frequency response) give the per-sample linear solves' a_bar; with made-up gust
    # delays (a swept wing's penetration) the phase factors of the delay groups are exercised
    import dataclasses

    from fuzzywing.analysis import gust

    b = 9
    prob, model, params = varied_example1(b, 5, ("material.youngs_modulus", "geometry.semispan"))
    rng = np.random.default_rng(5)  # the made-up delays
    seen = {}
    plain = gust.psd_gust_response

    def capture(gm, **kw):
        seen.update(gm=gm, kw=kw)
        return plain(gm, **kw)

    monkeypatch.setattr(gust, "psd_gust_response", capture)
    gust.gust_of_model(model, params, prob.options, model.modes(3))
    assert b >= gust.BATCHED_MIN
    gm, kw = seen["gm"], seen["kw"]
    if delayed:
        delay = np.round(rng.uniform(0, 0.02, gm.delay.shape), 3)  # a few distinct groups
        gm = dataclasses.replace(gm, delay=delay)
    new = plain(gm, batched=True, **kw)
    ref = plain(gm, batched=False, **kw)
    assert np.ptp(ref.a_bar) > 0.01 * ref.a_bar.mean()
    np.testing.assert_allclose(new.a_bar, ref.a_bar, rtol=1e-10)
    scale = np.abs(ref.stress_response).max(axis=2, keepdims=True)
    assert np.all(np.abs(new.stress_response - ref.stress_response) <= 1e-10 * scale)


def test_leading_edge_delay_of_a_swept_strip_layout():
    # two strips of two points each, the outer strip 0.3 m further aft: its delay is 0.3 / V
    from fuzzywing.analysis.gust import _leading_edge_delay

    x = np.array([[0.0, 1.0, 0.3, 1.3]])
    y = np.array([[1.0, 1.0, 2.0, 2.0]])
    np.testing.assert_allclose(_leading_edge_delay(x, y, np.array([150.0])),
                               [[0.0, 0.0, 0.002, 0.002]], rtol=1e-12)


@pytest.mark.parametrize("options", [{}, {"gust_aero": "quasi_steady", "gust_modes": 2}])
def test_batched_discrete_gust_matches_the_per_sample_recursions(options, monkeypatch,
                                                                 varied_example1):
    # varied Example 1 samples: stacked matrix exponentials, eigen-decompositions and the time
    # loop over the batch give the per-sample histories and peaks
    from fuzzywing.analysis import gust

    b = 9
    prob, model, params = varied_example1(b, 6, ("material.youngs_modulus", "geometry.semispan"))
    opts = {**prob.options, **options}
    modes = model.modes(3)
    assert b >= gust.BATCHED_MIN
    new = gust.gust_of_model(model, params, opts, modes).discrete
    monkeypatch.setattr(gust, "BATCHED_MIN", 10**9)
    ref = gust.gust_of_model(model, params, opts, modes).discrete
    assert np.ptp(ref.max_stress) > 0.01 * ref.max_stress.mean()
    np.testing.assert_allclose(new.max_stress, ref.max_stress, rtol=1e-10)
    assert np.abs(new.modal - ref.modal).max() <= 1e-10 * np.abs(ref.modal).max()


def test_batched_matrix_exponential_matches_the_single_matrix_routine():
    # matrices of very different norms (different scalings 2^-s) in one stack
    from fuzzywing.analysis._dynamics import expm_small
    from fuzzywing.analysis.gust import _batched_expm

    rng = np.random.default_rng(7)
    a = rng.normal(size=(4, 5, 5)) * np.array([0.01, 1.0, 30.0, 0.0])[:, None, None]
    out = _batched_expm(a)
    for i in range(4):
        np.testing.assert_allclose(out[i], expm_small(a[i]), rtol=1e-12, atol=1e-14)


def test_kernel_gust_maximum_without_the_history_equals_the_history_maximum(nominal_params):
    # the registered analysis skips the stress history and finds its maximum by the exact
    # bounded search: the same value as the maximum of the full history
    from fuzzywing import load_problem
    from fuzzywing.analysis.gust import gust_of_model
    from fuzzywing.kernel import analyze
    from fuzzywing.structure import build_model

    prob = load_problem("example1")
    params = nominal_params(prob)
    model = build_model(prob, prob.design.x0[None, :], params)
    opts = {**prob.options, "gust_modes": 3}
    full = gust_of_model(model, params, opts, model.modes(3)).discrete
    lean = gust_of_model(model, params, opts, model.modes(3), keep_stress=False).discrete
    assert lean.stress is None and full.stress is not None
    np.testing.assert_allclose(lean.max_stress, full.stress.max(axis=1), rtol=1e-13)
    res = analyze(prob, analyses=["gust"], options={"gust_modes": 3})
    np.testing.assert_allclose(res["stress_gust_discrete"], full.max_stress, rtol=1e-12)


def _random_gust_model(b: int, seed: int):
    """A small clamped two-mode gust model of ``b`` samples with distinct data per sample."""
    rng = np.random.default_rng(seed)
    pts = 6
    rho, a = isa(ALT)
    return gust_model(density=rho, speed=SPEED * (1 + 0.05 * rng.uniform(-1, 1, b)),
                      mach=SPEED / a, area=rng.uniform(0.5, 1.5, (b, pts)),
                      x=rng.uniform(0, 2, (b, pts)), y=rng.uniform(0, 5, (b, pts)),
                      w_shapes=rng.normal(size=(b, pts, 2)) * 0.1,
                      wx_shapes=rng.normal(size=(b, pts, 2)) * 0.01,
                      omega=np.array([20.0, 70.0]) * (1 + 0.1 * rng.uniform(-1, 1, (b, 1))),
                      chord=2.0, mass=500.0 * (1 + 0.1 * rng.uniform(-1, 1, b)),
                      coupling=rng.uniform(0.5, 1.0, (b, 2)))


def test_batched_delay_groups_equal_the_per_sample_groups():
    # repeated delays (points of one strip) and a different number of groups per sample: the
    # padded batch arrays hold each sample's distinct delays and summed weights, in the same
    # summation order (bit for bit)
    import dataclasses

    from fuzzywing.analysis.gust import _batched_delay_groups, _delay_groups

    gm = _random_gust_model(4, 11)
    delay = np.array([[0.0, 0.0, 0.01, 0.01, 0.01, 0.03],
                      [0.02, 0.0, 0.02, 0.0, 0.02, 0.0],
                      [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                      [0.05, 0.04, 0.03, 0.02, 0.01, 0.0]])
    gm = dataclasses.replace(gm, delay=delay)
    tau, wts = _batched_delay_groups(gm)
    assert tau.shape == (4, 6) and wts.shape == (4, gm.n_x, 6)
    for s in range(4):
        d, w = _delay_groups(gm, s)
        np.testing.assert_array_equal(tau[s, :d.size], d)
        np.testing.assert_array_equal(wts[s, :, :d.size], w)
        assert not np.any(tau[s, d.size:]) and not np.any(wts[s, :, d.size:])


def test_batched_frequency_grids_equal_the_per_sample_grid():
    # the vectorized peaks (distinct natural and aeroelastic frequencies, padded by the largest)
    # and grids against np.unique + np.pad + frequency_grid per sample
    from fuzzywing.analysis.gust import _frequency_grids, _grid_peaks, frequency_grid

    rng = np.random.default_rng(12)
    b = 5
    omega = rng.uniform(5, 50, (b, 2))
    omega[1, 1] = omega[1, 0]  # a repeated natural frequency
    pair = rng.uniform(-2, -0.1, (b, 2)) + 1j * rng.uniform(1, 80, (b, 2))
    lam = np.concatenate([pair, pair.conj(), rng.uniform(-30, -1, (b, 3)) + 0j], axis=1)
    lam[2, 0] = lam[2, 2] = -1.0 + 1j * omega[2, 0]  # an imaginary part equal to a mode
    lam[2, 2] = lam[2, 0].conjugate()
    lam[3, 1] = lam[3, 3] = -0.5 + 0j  # a pair turned real: fewer peaks in this sample
    peaks = _grid_peaks(omega, lam)
    lo = rng.uniform(1e-3, 1e-2, b)
    hi = np.maximum(20.0 * peaks.max(axis=1), 1.0)
    grids = _frequency_grids(peaks, hi, lo)
    rows = [np.unique(np.concatenate([omega[s], lam[s].imag[lam[s].imag > 1e-9]]))
            for s in range(b)]
    width = max(r.size for r in rows)
    assert peaks.shape == (b, width) and rows[3].size < width
    for s, r in enumerate(rows):
        np.testing.assert_array_equal(peaks[s], np.pad(r, (0, width - r.size), mode="edge"))
        np.testing.assert_array_equal(grids[s], frequency_grid(peaks[s], hi[s], omega_min=lo[s]))


def test_leading_edge_delay_of_a_batch_with_two_layouts():
    # samples of one batch may have different point layouts: each sample's delays are those of
    # its own layout and speed
    from fuzzywing.analysis.gust import _leading_edge_delay

    rng = np.random.default_rng(13)
    x1, y1 = rng.uniform(0, 2, 12), np.repeat(np.arange(4.0), 3)
    x2, y2 = rng.uniform(0, 3, 12), np.repeat(np.arange(3.0), 4)
    x = np.stack([x1, x2, x1, x2])
    y = np.stack([y1, y2, y1, y2])
    v = np.array([150.0, 160.0, 170.0, 150.0])
    out = _leading_edge_delay(x, y, v)
    for s in range(4):
        np.testing.assert_array_equal(out[s], _leading_edge_delay(x[s:s + 1], y[s:s + 1],
                                                                  v[s:s + 1])[0])
    assert np.ptp(out[0]) > 0 and np.ptp(out[1]) > 0
    np.testing.assert_allclose(out[1] * 160.0, out[3] * 150.0, rtol=1e-15)  # same layout


def test_batched_hold_response_from_the_state_eigenvectors_matches_its_own_decomposition():
    # the step matrix exp(A dt) diagonalized through A's eigenvectors and exp(lambda dt)
    # against the decomposition of exp(A dt) itself, and the leading rows alone against all
    from fuzzywing.analysis.gust import _batched_delay_groups, _batched_foh_response, _stacked_eig

    gm = _random_gust_model(6, 14)
    tau, wts = _batched_delay_groups(gm)
    t = np.linspace(0.0, 0.5, 301)
    wg = one_minus_cosine_gust(SPEED * (t[None, None, :] - tau[:, :, None]), 3.0, 20.0)
    u = np.matmul(wts, wg)
    dt = t[1] - t[0]
    own, good_own = _batched_foh_response(gm.a, gm.b, u, dt)
    shared, good = _batched_foh_response(gm.a, gm.b, u, dt, rows=gm.n_x, eig=_stacked_eig(gm))
    assert good.all() and good_own.all() and shared.shape == (6, gm.n_x, t.size)
    scale = np.abs(own[:, :gm.n_x]).max(axis=2, keepdims=True)
    assert np.all(scale > 0)
    assert np.all(np.abs(shared - own[:, :gm.n_x]) <= 1e-10 * scale)
    # and the per-sample routine (lfilter on the eigen-coordinates)
    from fuzzywing.analysis.gust import _foh_response

    for s in range(6):
        ref = _foh_response(gm.a[s], gm.b[s], u[s], dt)[:gm.n_x]
        assert np.all(np.abs(shared[s] - ref) <= 1e-10 * scale[s])


def test_discrete_gust_of_a_sample_does_not_depend_on_its_batch():
    # each sample takes its own time step and duration (from its own frequencies and gust
    # passage), so the samples that share a batch do not move its sampled peak
    import fuzzywing as fw

    prob = fw.load_problem("example1")
    rng = np.random.default_rng(4)
    b = 12
    x = prob.design.x0 * (1 + 0.05 * rng.uniform(-1, 1, (b, 2)))
    e = prob.value("material.youngs_modulus") * (1 + 0.05 * rng.uniform(-1, 1, b))
    whole = fw.analyze(prob, x, {"material.youngs_modulus": e}, analyses=("gust",))
    part = fw.analyze(prob, x[8:], {"material.youngs_modulus": e[8:]}, analyses=("gust",))
    one = fw.analyze(prob, x[9], {"material.youngs_modulus": e[9]}, analyses=("gust",))
    for key in ("stress_gust_discrete", "stress_gust"):
        np.testing.assert_allclose(whole[key][8:], part[key], rtol=1e-10)
        np.testing.assert_allclose(whole[key][9], one[key][0], rtol=1e-10)
