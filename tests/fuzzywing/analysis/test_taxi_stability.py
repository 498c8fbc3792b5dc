"""The step-by-step taxi integration with stiff tires that leave the ground.

A stiff tire used to blow the nonlinear integration up (the drops below reached 2.5e55 N with
``success`` true; Example 2 with ``taxi_tire_stiffness = "n_per_mm"`` over a short bump gave
NaN): the tire correction that cancels a pulling tire entered its step with full weight at
the step's end, while the tire spring it cancels enters with the trapezoidal weights. That
left a negative damper ``k_t h / 2`` on a tire in the air, and beyond ``omega h = 2`` a contact
solve whose divisor had changed sign (:mod:`fuzzywing.analysis.taxiing.stepwise`). Checked
here against the closed form of a mass dropped onto a stiff spring tire, with the guard that
no blow-up can pass silently (:mod:`fuzzywing.analysis.taxiing.guard`).
"""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.analysis.taxiing import GearData, taxi_response
from fuzzywing.exceptions import DomainError
from fuzzywing.units import G0

H = 0.002  # Table 1's time step [s]
M_AIR, M1, M2 = 8000.0, 300.0, 100.0
FS1, FS2 = 6.0e4, 1.5e4
T01, T02 = FS1 + M1 * G0, FS2 + M2 * G0      # static tire forces F_s + m g [N]
MASS, WEIGHT = M_AIR + M1 + M2, T01 + T02    # the whole airplane on its locked struts
# the contact frequency sqrt(K / M) at 2.5 / H: the step alone does not resolve it (the old
# scheme's contact solve changed sign at omega h = 2, see the module notes)
OMEGA = 2.5 / H
STIFF = MASS * OMEGA**2                      # both tires together, 1.3e10 N/m
SOFTER = 1e9                                 # omega h = 0.69 at H
DROP = 0.5e-3                                # the runway 0.5 mm below the static tires [m]
BIG = 1e12                                   # friction that holds the struts locked [N]


def _bounce(mass: float, k: float, weight: float, drop: float) -> tuple[float, float, float]:
    """Amplitude [m], period [s] and peak force [N] of a mass dropped onto a spring tire.

    A mass ``m`` under a constant load ``W`` on a unilateral spring ``k`` (static deflection
    ``delta = W / k``) starts at rest ``D`` above its equilibrium, with ``D > delta``: the
    spring is off the ground above ``z = delta`` (``z`` from the equilibrium, up). It falls
    freely (``z'' = -W / m = -omega^2 delta``, ``omega^2 = k / m``) to ``z = delta``, with
    ``v^2 = 2 omega^2 delta (D - delta)``; on the spring ``z = A cos(omega t + phi)`` with
    ``A^2 = delta^2 + v^2 / omega^2 = 2 D delta - delta^2`` (energy), so the spring carries
    the peak force ``k (delta + A)``, is in contact while ``cos <= delta / A``, for
    ``(2 pi - 2 acos(delta / A)) / omega``, and rebounds with the speed it landed with; the
    flight back to the apex ``D`` and down again takes ``2 v / (omega^2 delta) =
    2 sqrt(A^2 - delta^2) / (omega delta)``. The motion is periodic, apex to apex.
    """
    delta = weight / k
    amp = np.sqrt(2.0 * drop * delta - delta**2)
    omega = np.sqrt(k / mass)
    period = (2.0 * np.pi - 2.0 * np.arccos(delta / amp)
              + 2.0 * np.sqrt(amp**2 - delta**2) / delta) / omega
    return amp, period, k * (delta + amp)


def _drop(stiff: float = STIFF, h: float = H, duration: float = 0.5, **extra):
    """The airplane in heave on locked struts over a runway ``DROP`` below its static tires.

    Both tires have the same static deflection ``WEIGHT / stiff`` (stiffnesses in proportion
    to their static forces), so they leave and touch the ground together: one spring
    ``stiff`` [N/m] under the load ``WEIGHT`` on the mass ``MASS`` (:func:`_bounce`).
    """
    kw = dict(airframe_mass=M_AIR, main=GearData(M1, stiff * T01 / WEIGHT, FS1, BIG),
              nose=GearData(M2, stiff * T02 / WEIGHT, FS2, BIG), speed=1.0,
              gear_distance=5.0, profile=lambda x: np.full_like(np.asarray(x, float), -DROP),
              time_step=h, duration=duration)
    kw.update(extra)
    return taxi_response(**kw)


def _flights(res) -> list[tuple[float, float, float]]:
    """Apex time [s], apex heave [m] and acceleration [m/s^2] of every flight of the run.

    A flight is a run of at least four steps with both tire forces zero (to the rounding of
    ``t0 + k_t (r - y) + p`` with ``k_t`` of 1e10 N/m: 1e-9 N); the heave there is the
    parabola of the free fall, fitted by least squares (its curvature is returned, for the
    caller to check against the free fall's).
    """
    air = np.all(np.abs(res.tire_force[0]) < 1e-6 * np.array([[T01], [T02]]), axis=0)
    out = []
    edges = np.flatnonzero(np.diff(np.concatenate([[0], air.astype(int), [0]])))
    for lo, hi in zip(edges[::2], edges[1::2], strict=True):
        if hi - lo < 4:
            continue
        tt, zz = res.t[lo:hi], res.heave[0, lo:hi]
        c2, c1, c0 = np.polyfit(tt - tt[0], zz, 2)
        t_apex = tt[0] - c1 / (2.0 * c2)
        out.append((t_apex, c0 - c1**2 / (4.0 * c2), 2.0 * c2))
    return out


def _errors(res, stiff: float = STIFF) -> tuple[float, float, float, float]:
    """Largest relative errors of a drop run against :func:`_bounce`: the apex heights (over
    the fall ``D - delta``), the periods apex to apex, the peak main tire force; and the
    largest deviation of a flight's curvature from the free fall's ``-W / M``."""
    amp, period, peak = _bounce(MASS, stiff, WEIGHT, DROP)
    flights = _flights(res)
    assert len(flights) >= int(res.t[-1] / period)  # every bounce of the run
    t_apex = np.array([f[0] for f in flights])
    z_apex = np.array([f[1] for f in flights])
    acc = np.array([f[2] for f in flights])
    assert t_apex[0] == pytest.approx(0.0, abs=1e-9)  # the start, at rest at the apex
    return (float(np.abs(z_apex).max() / (DROP - WEIGHT / stiff)),
            float(np.abs(np.diff(t_apex) / period - 1.0).max()),
            abs(float(res.max_tire_force[0, 0]) / (peak * T01 / WEIGHT) - 1.0),
            float(np.abs(acc / (-WEIGHT / MASS) - 1.0).max()))


@pytest.mark.parametrize("stiff,sub", [(SOFTER, 11), (STIFF, 38)])
def test_stiff_tire_drop_bounces_as_the_closed_form(stiff, sub):
    # the bug: at the paper's step these drops reached tire forces of 2.5e55 N (and -3.4e86 N)
    # with success true (1e9 N/m), and -5.3e18 N with an unconverged step solve (1.3e10 N/m;
    # 1.2e201 N at a tenth of the step). Now the wheel hop (each unsprung mass alone on its
    # tire: 1,630 and 5,900 rad/s) is resolved in MIN_HOP_STEPS = 20 sub-steps per period once
    # a tire leaves the ground, 11 and 38 per step; the contact's omega h becomes 0.063, 0.066
    res = _drop(stiff)
    delta = WEIGHT / stiff
    amp, _, peak_force = _bounce(MASS, stiff, WEIGHT, DROP)
    assert amp == pytest.approx(np.sqrt(2 * DROP * delta), rel=delta / DROP)
    assert res.success and np.all(np.isfinite(res.heave))
    assert res.max_tire_force.sum() < 1.01 * peak_force  # both tires peak together: K (delta + A)
    assert np.all(res.tire_force >= -1e-6)  # no tire pulls
    assert not res.locked[0]
    assert f"{sub} sub-steps per step" in res.message and res.nit == sub * 250
    a = np.sqrt(stiff / MASS) * H / sub
    apex, period, peak, fall = _errors(res, stiff)
    # the free fall is integrated exactly (the trapezoidal rule of a constant force; the tire
    # corrections cancel the tire springs at both ends of every step): -W / M to rounding
    assert fall < 1e-9
    # energy: every flight rises back to the start, D above the equilibrium. A contact
    # switch's energy error is at most (omega h)^2 / 4 of the kinetic energy at the switch,
    # W (D - delta) (stepwise module notes); lift-off adds, landing takes out, and the apex
    # stays within two switches' worth (measured 1.4e-3 of 2.0e-3 and 6.5e-4 of 2.2e-3; at
    # 1.3e10 N/m the same holds at 40, 80 and 160 sub-steps per period: 4.3e-4, 2.1e-5,
    # 2.2e-7 against 5.4e-4, 1.4e-4, 3.4e-5)
    assert apex < 2 * a**2 / 4
    # frequency: apex to apex the closed-form period (at 1.3e10 N/m 11 % of it the contact,
    # the rest the flight the rebound speed sets): the flight time goes as sqrt(D - delta),
    # so half the apex error, plus the trapezoidal rule's (omega h)^2 / 12 in the contact
    # (measured 5.0e-4 of 1.3e-3 and 2.1e-4 of 1.4e-3)
    assert period < a**2 / 4 + a**2 / 12
    # amplitude: A^2 = 2 D delta - delta^2 moves by half the apex error's share, and the peak
    # over the sub-steps samples the crest at most (omega h)^2 / 8 low (measured 8e-6 of
    # 1.5e-3 and 2.0e-4 of 1.6e-3)
    assert peak < a**2 / 4 + a**2 / 8
    # the sub-steps: the fewest that put the faster wheel hop's omega h within 2 pi / 20
    from fuzzywing.analysis.taxiing.stepwise import MIN_HOP_STEPS, hop_frequency

    hop = np.sqrt(stiff * T01 / WEIGHT / M1)  # the main gear's, the faster
    assert hop_frequency(_system(stiff), 0) == pytest.approx(hop, rel=1e-12)
    assert hop * H / sub <= 2 * np.pi / MIN_HOP_STEPS < hop * H / (sub - 1)


def test_the_drop_converges_with_the_sub_steps(monkeypatch):
    # the switch errors fall off faster than the sub-step squared, though not monotonically
    # (where in a step a switch falls decides its error): from 20 to 80 sub-steps per wheel
    # hop period (4 times finer) the apex and period errors fall by 31 and 28 (16 for second
    # order), the peak force by 7.5 (its crest sampling, second order, at 20 is 4e-5 of it)
    import fuzzywing.analysis.taxiing.stepwise as stepwise

    coarse = _errors(_drop())
    monkeypatch.setattr(stepwise, "MIN_HOP_STEPS", 80)
    fine_run = _drop()
    assert "151 sub-steps per step" in fine_run.message
    fine = _errors(fine_run)
    assert fine[0] < coarse[0] / 16 and fine[1] < coarse[1] / 16
    assert fine[2] < coarse[2] / 4


def _system(stiff: float):
    """The assembled drop run of :func:`_drop` (a batch of one)."""
    from fuzzywing.analysis.taxiing.system import assemble

    return assemble(airframe_mass=M_AIR, main=GearData(M1, stiff * T01 / WEIGHT, FS1, BIG),
                    nose=GearData(M2, stiff * T02 / WEIGHT, FS2, BIG), speed=1.0,
                    gear_distance=5.0, time_step=H, duration=0.5)


@pytest.mark.parametrize("theta", [0.5, 1.0])
def test_contact_divisor_against_the_stability_analysis(theta, monkeypatch):
    # the contact solve divides by 1 - k_t w, w the tire's deflection per unit correction at
    # the step's end. For a friction oleo the unsprung mass m is its own DOF (no strut
    # stiffness), and the trapezoidal rule of m y'' = -k_t y + p with the weight theta at the
    # end gives y_{k+1} (1 + a^2 / 4) = theta h^2 p / (2 m) from rest, a = omega h: the divisor
    # is (1 + a^2 / 4 - theta a^2 / 2) / (1 + a^2 / 4): 1 / (1 + a^2 / 4) > 0 at theta = 1/2,
    # (1 - a^2 / 4) / (1 + a^2 / 4) at theta = 1, negative beyond a = 2 (Example 2's a = 5.5
    # and 7.8 as N/mm: -0.76 and -0.88)
    import fuzzywing.analysis.taxiing.stepwise as stepwise
    from fuzzywing.analysis.taxiing.system import assemble

    monkeypatch.setattr(stepwise, "TIRE_WEIGHT", theta)
    kt = SOFTER * T01 / WEIGHT
    omega = np.sqrt(kt / M1)
    for a in (0.1, 1.0, 2.0, 5.46, 7.81, 30.0):
        system = assemble(airframe_mass=M_AIR, main=GearData(M1, kt, FS1, BIG),
                          nose=GearData(M2, SOFTER * T02 / WEIGHT, FS2, BIG), speed=1.0,
                          gear_distance=5.0, time_step=a / omega, duration=1.0)
        mats, _ = stepwise.step_matrices(system, 0, 1)
        w = (mats.obs @ mats.hmat)[2, 2]
        q = a * a / 4
        assert 1.0 - kt * w == pytest.approx((1 + q - 2 * theta * q) / (1 + q), rel=1e-9,
                                             abs=1e-12)


def _flight_closed_form(theta: float, h: float, steps: int) -> np.ndarray:
    """Heave [m] of the drop's free fall after each of ``steps`` steps with tire weight theta.

    From the module notes of :mod:`fuzzywing.analysis.taxiing.stepwise`: with the corrections
    cancelling the spring at both ends, the mean force of a step is ``-W + K (theta - 1/2)
    (z_{k+1} - z_k)``, so with ``z_{k+1} - z_k = h (v_k + v_{k+1}) / 2`` and ``c = (theta -
    1/2) omega^2 h^2``: ``v_{k+1} = G v_k - g h / (1 - c / 2)``, ``G = (1 + c / 2) / (1 - c /
    2)``, ``g = W / M``. From rest ``v_k = -(g h / c) (G^k - 1)`` and ``z_k = h sum_{j<k} (v_j +
    v_{j+1}) / 2 = -(g h^2 / c) ((1 + G) (G^k - 1) / (2 (G - 1)) - k)``; as ``c -> 0`` the
    parabola ``-g (k h)^2 / 2``.
    """
    g = WEIGHT / MASS
    c = (theta - 0.5) * OMEGA**2 * h * h
    k = np.arange(steps + 1, dtype=float)
    if c == 0.0:
        return -0.5 * g * (k * h) ** 2
    big_g = (1 + c / 2) / (1 - c / 2)
    return -(g * h * h / c) * ((1 + big_g) * (big_g**k - 1) / (2 * (big_g - 1)) - k)


@pytest.mark.parametrize("theta", [0.5, 1.0])
def test_free_fall_against_the_stability_analysis(theta, monkeypatch):
    # the first fall (8 ms, before the tires touch down at 10 ms), in the 38 sub-steps per
    # step: the trapezoidal weights give the exact parabola, the former full weight at the
    # step's end the closed form of its negative damping k_t h / 2, a velocity growing by
    # G = 1.0022 per sub-step (the module notes' derivation); the two differ by 1 %
    import fuzzywing.analysis.taxiing.stepwise as stepwise

    monkeypatch.setattr(stepwise, "TIRE_WEIGHT", theta)
    res = _drop(duration=0.008)
    assert "38 sub-steps per step" in res.message
    exact = _flight_closed_form(theta, H / 38, 4 * 38)[::38]
    np.testing.assert_allclose(res.heave[0], exact, rtol=1e-8, atol=1e-15)
    parabola = _flight_closed_form(0.5, H / 38, 4 * 38)[::38]
    if theta == 1.0:
        assert np.abs(res.heave[0, -1] / parabola[-1] - 1) > 0.01


def test_the_former_scheme_is_refused_not_returned(monkeypatch):
    # the guard: the former weight blows the drop up again, and the run ends in an error that
    # names the time step and the likely fix instead of returning its numbers
    import fuzzywing.analysis.taxiing.stepwise as stepwise

    monkeypatch.setattr(stepwise, "TIRE_WEIGHT", 1.0)
    with pytest.raises(DomainError) as err:
        _drop()
    text = str(err.value)
    assert err.value.quantity == "time_step"
    assert "step-by-step taxi run of sample 0 failed at t = " in text
    assert "exceeds its start" in text and "the integration is unstable" in text
    assert "time step 0.002 s in 38 sub-step(s)" in text and "Likely fix: a shorter taxi.time_step" in text


def test_energy_watch_refuses_non_finite_states_and_growth():
    from fuzzywing.analysis.taxiing.guard import EnergyWatch

    na, nf = 1, 3
    quad = np.diag([0.0, 0.0, 0.0, 100.0, 10.0, 10.0])  # masses 100, 10, 10 kg; no springs
    watch = EnergyWatch(quad, na, [1e6, 1e6], [1e3, 1e3])
    st = np.zeros(2 * nf)
    assert watch.check(st, (0.0, 0.0), 0.0) is None and watch.start == 0.0
    # 10 J put in by the runway, and 10 J in the motion: balanced
    st[nf] = np.sqrt(2 * 10.0 / 100.0)
    assert watch.check(st, (0.0, 0.0), 10.0) is None
    assert watch.worst == pytest.approx(0.0, abs=1e-12)
    # 25 J with 10 J put in: 15 J out of nothing, above the 10 J the run ever had
    st[nf] = np.sqrt(2 * 25.0 / 100.0)
    assert "exceeds its start" in watch.check(st, (0.0, 0.0), 10.0)
    st[nf] = np.nan
    assert watch.check(st, (0.0, 0.0), 10.0) == "its states or forces are not finite"
    # the tire's potential: k d^2 / 2 on the ground, -t0 d - t0^2 / (2 k) in the air
    e = watch.energy(np.zeros(2 * nf), (1e-3, -2e-3))
    assert e == pytest.approx(0.5 * 1e6 * 1e-6 + (1e3 * 2e-3 - 1e6 / (2 * 1e6)))


# -- Example 2 with its tires read as N/mm over a short bump (the case of the bug) -------------


def _example2(time_step: float | None = None, keep: bool = False):
    from fuzzywing import load_problem
    from fuzzywing.kernel import analyze
    from fuzzywing.units import parse_quantity, to_si

    params = {"options.runway.bump_length": to_si(parse_quantity("1 ft")),
              "options.runway.bump_height": to_si(parse_quantity("0.04 ft"))}
    if time_step is not None:
        params["taxi.time_step"] = time_step
    return analyze(load_problem("example2"), analyses=["taxiing"], params=params,
                   options={"taxi_tire_stiffness": "n_per_mm"},
                   keep=("taxiing",) if keep else ())


def test_example2_stiff_tires_over_a_short_bump_give_a_finite_stress():
    # was NaN: Example 2's tires read as N/mm (1.7e10 and 1.2e9 N/m under unsprung masses of
    # 2,264 and 78 kg) have omega h = 5.5 and 7.8 at 0.002 s, beyond the 2 at which the
    # former contact solve's divisor (1 - a^2 / 4) / (1 + a^2 / 4) turned negative (-0.76 and
    # -0.88): tires in compression got corrections, tire forces of -8.7e6 N by 0.06 s, NaN by
    # 5.9 s. Now the divisor is 1 / (1 + a^2 / 4) (0.118 and 0.062)
    res = _example2(keep=True)
    run = res.objects["taxiing"].result
    stress = float(res["stress_taxi"][0])
    assert np.isfinite(stress) and run.success and not run.locked[0]
    # the struts slide (their friction is 4,448 N and 1,334 N against the bump's forces) and
    # pass at most the friction; the tires stay on the ground (no sub-steps asked)
    fr = np.array([4448.22161526, 0.5 * 2668.93297]) * (1 + 1e-9)
    assert np.all(np.abs(run.oleo_force[0]) <= fr[:, None])
    assert np.abs(run.oleo_force[0, 0]).max() == pytest.approx(fr[0], rel=1e-6)
    assert np.all(run.tire_force[0] > 0.0) and "sub-steps" not in run.message
    # at most the locked strut's 2,361 psi (the friction limit ignored, docs/loads.md) and
    # above the printed tires' 434 psi
    from fuzzywing.units import from_si

    assert 434.0 < from_si(stress, "psi") < 2361.0


def test_example2_former_scheme_is_refused_through_the_kernel(monkeypatch):
    # the former scheme exactly (full weight, no sub-steps), which returned NaN: now the guard
    # ends it in an error naming the problem, the taxiing analysis, the time step and the
    # likely fix. (Its spurious corrections count as a lift-off, and the sub-steps alone,
    # omega h = 0.31, would have kept even the former weight's divisor positive)
    import fuzzywing.analysis.taxiing.stepwise as stepwise

    monkeypatch.setattr(stepwise, "TIRE_WEIGHT", 1.0)
    monkeypatch.setattr(stepwise, "substeps", lambda omega, h: 1)
    with pytest.raises(DomainError) as err:
        _example2()
    text = str(err.value)
    assert text.startswith("example2 (") and ", the taxiing analysis: the step-by-step " in text
    assert "time step 0.002 s" in text and "taxi.time_step" in text
    assert err.value.quantity == "time_step"


@pytest.mark.slow
def test_example2_stiff_tires_converge_with_the_time_step():
    # halving the step: 481.77, 484.59, 485.21 psi (and 484.90, 485.12 at 0.00025 and
    # 0.000125 s): the changes fall by more than the first order of the stick-slip switches
    # asks (2.82 then 0.62 psi), and the paper's step is within 1 % of the finer ones
    from fuzzywing.units import from_si

    s = [from_si(float(_example2(h)["stress_taxi"][0]), "psi") for h in (0.002, 0.001, 0.0005)]
    assert abs(s[2] - s[1]) < 0.5 * abs(s[1] - s[0])
    assert abs(s[0] / s[2] - 1) < 0.01


# -- air springs --------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [1.0, 1.1, 1.4])
def test_air_spring_energy_is_the_work_of_its_law(n):
    # G(s) = int_0^s g: against the quadrature of the law, and the guard's float version
    import scipy.integrate

    from fuzzywing.analysis.taxiing.guard import _gas_work
    from fuzzywing.analysis.taxiing.oleo import air_spring_energy, air_spring_force

    fs, length = 3.0e4, 0.1
    for s in (-0.05, -1e-4, 1e-4, 0.03, 0.09):
        work, _ = scipy.integrate.quad(lambda u: float(air_spring_force(u, fs, length, n)),
                                       0.0, s, epsabs=0.0, epsrel=1e-13)
        assert float(air_spring_energy(s, fs, length, n)) == pytest.approx(work, rel=1e-10)
        assert _gas_work(s, fs, length, n) == pytest.approx(work, rel=1e-10)
    # small strokes: the linearised spring's k s^2 / 2, k = n F_s / L0
    assert float(air_spring_energy(1e-6, fs, length, n)) == pytest.approx(
        0.5 * n * fs / length * 1e-12, rel=1e-4)
    assert np.isnan(air_spring_energy(length, fs, length, n)) and np.isnan(
        _gas_work(length, fs, length, n))


def _air_drop():
    """The drop of the softer tires onto frictionless struts with air springs (2 s, 1 cm).

    No damping, no friction and no runway work: the energy stays its start's, but for the
    contact switches' errors, which the guard's balance measures (its ``worst``).
    """
    from fuzzywing.analysis.taxiing.road import runway_at
    from fuzzywing.analysis.taxiing.stepwise import stepwise_run
    from fuzzywing.analysis.taxiing.system import assemble

    def gear(mass, share, fs):
        return GearData(mass, SOFTER * share, fs, 0.0, gas_length=0.1, exponent=1.3)

    system = assemble(airframe_mass=M_AIR, main=gear(M1, T01 / WEIGHT, FS1),
                      nose=gear(M2, T02 / WEIGHT, FS2), speed=1.0, gear_distance=5.0,
                      time_step=H, duration=2.0)

    def profile(x):
        return np.full_like(np.asarray(x, float), -0.01)

    t = H * np.arange(system.steps[0] + 1)
    return stepwise_run(system, 0, runway_at(profile, system.v, system.dist, t)[0], profile)


def test_air_spring_drop_keeps_its_energy(monkeypatch):
    # the unsprung masses hop on their tires between the air springs and the ground; every
    # hop's switches may add (omega h)^2 / 4 = 2.2 % of the unsprung kinetic energy at 20
    # steps per hop period: measured 4.0 % of the energy at most over the run, 0.04 of the
    # guard's slack; resolving the hop twice as finely takes it to 3.8e-4 (second order: 4)
    import fuzzywing.analysis.taxiing.stepwise as stepwise

    run = _air_drop()
    assert run.sub == 11 and run.converged and not run.locked
    assert np.all(np.isfinite(run.x)) and np.all(run.tire >= -1e-6)
    assert 0.0 < run.worst < 0.1
    monkeypatch.setattr(stepwise, "MIN_HOP_STEPS", 40)
    fine = _air_drop()
    assert fine.sub == 21 and fine.worst < run.worst / 16
