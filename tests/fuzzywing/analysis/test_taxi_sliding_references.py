"""The step-by-step taxi run where its oleos slide or stick, against independent references.

(a) A runway off zero at the start loads the tires at once: at t = 0 the airplane is at rest
in its static equilibrium, so each tire carries ``t0 + k_t r(0)``, and with locked struts the
whole run is the locked linear solution of the per-sample oracle
(``reference_taxiing.locked_solution``: the trapezoidal step matrices diagonalized and run by
``lfilter`` step by step; it shares neither the time loops nor the chunk jumps). (b) A
lossless run keeps the trapezoidal rule's energy identity: the energy of its state, written
out here from the masses and springs, changes by exactly the runway's work with the step's
mean tire forces. (c) A stuck strut does not move: over the steps in which its friction stays
strictly within the limit, its stroke, found from the tire force and the heave, is constant.
(d) A strut driven deep into its gas column still converges in every step, with its friction
within the limit. Against the oracle: (e) an overdamped wing mode (real eigenvalues of the
step), (f) a run that ends inside a chunk of the locked path, a batch set by one input alone,
and a profile that is not flat beyond its stated length. And the refusals: the sub-step
limit with its step count, and the inputs' checks with the quantity they name.
"""

from __future__ import annotations

import numpy as np
import pytest
from reference_taxiing import locked_solution

from fuzzywing.analysis.taxiing import GearData, taxi_response
from fuzzywing.analysis.taxiing.system import assemble
from fuzzywing.units import G0

# a rigid airplane in heave on two gears (test_taxi_oleo.py's airplane): airframe, unsprung
# masses [kg], tire stiffnesses [N/m], static strut forces [N]
M_AIR, M1, M2, K1, K2 = 8000.0, 300.0, 100.0, 1.0e6, 2.0e5
FS1, FS2 = 3.0e4, 1.5e4
T0 = np.array([FS1 + M1 * G0, FS2 + M2 * G0])  # static tire forces F_s + m g [N]
KT = np.array([K1, K2])
H = 0.002          # Table 1's time step [s]
LOCKED = 1e9       # friction that holds a strut locked [N]
L0, EXPONENT = 0.1, 1.3  # the struts' gas column [m] and polytropic exponent


def _gears(friction=(LOCKED, LOCKED), air=False, gas=(L0, L0)):
    """The main and nose gear with the given friction [N] and, if ``air``, gas columns [m]."""
    extra = [dict(gas_length=g, exponent=EXPONENT) if air else {} for g in gas]
    return (GearData(M1, K1, FS1, friction[0], **extra[0]),
            GearData(M2, K2, FS2, friction[1], **extra[1]))


def _gas_force(s, fs, length=L0):
    """The air spring's increment ``g(s) = F_s ((L0 / (L0 - s))^n - 1)`` [N] (NACA 1154)."""
    return fs * ((length / (length - s)) ** EXPONENT - 1.0)


def _gas_work(s, fs, length=L0):
    """``G(s) = int_0^s g`` [J]: ``F_s (L0 ((L0 / (L0 - s))^(n - 1) - 1) / (n - 1) - s)``."""
    return fs * (length * ((length / (length - s)) ** (EXPONENT - 1.0) - 1.0)
                 / (EXPONENT - 1.0) - s)


# -- (a) a runway off zero at the start -------------------------------------------------------


class Grade:
    """A runway falling at ``slope`` from ``top`` [m] at x = 0 (and rising behind it).

    The main gear starts ``gear_distance * slope`` higher than the nose, and both gears' runway
    moves from the first step on: the start's tire forces are those of ``r(0)``, not of the
    runway one step later.
    """

    def __init__(self, top: float, slope: float) -> None:
        self.top, self.slope = top, slope

    def __call__(self, x):
        return self.top - self.slope * np.asarray(x, float)


@pytest.mark.parametrize("air", [False, True])
def test_a_runway_off_zero_at_the_start_loads_the_tires_at_once(air):
    # both struts locked (a locked strut keeps its static stroke, so an air spring changes
    # nothing): the stepwise run must be the locked linear solution. A start that took the
    # runway one step late (the tire force of r(h) at t = 0, as if the airplane had been
    # settled on the runway there) is 1e-2 m/s x 2 ms x k_t = 20 N and 4 N off at the start
    speed, dist, top, slope = 10.0, 5.0, 0.005, 0.001
    main, nose = _gears(air=air)
    profile = Grade(top, slope)
    res = taxi_response(airframe_mass=M_AIR, main=main, nose=nose, speed=speed,
                        gear_distance=dist, profile=profile, time_step=H, duration=0.4,
                        method="stepwise")
    assert res.success and res.locked[0] and res.message == "stepwise"
    r0 = np.array([top + slope * dist, top])  # main gear dist behind the nose, on the grade
    # the start: at rest in the static equilibrium (y = 0), each tire compressed by r(0)
    np.testing.assert_allclose(res.tire_force[0, :, 0], T0 + KT * r0, rtol=1e-13)
    # the whole run against the oracle's locked solution (the unsprung masses ride on the
    # locked struts: tire force t0 + k_t (r - c . x))
    system = assemble(airframe_mass=M_AIR, main=main, nose=nose, speed=speed,
                      gear_distance=dist, time_step=H, duration=0.4)
    t = H * np.arange(system.steps[0] + 1)
    r = np.stack([profile(speed * t - dist), profile(speed * t)])
    x, _ = locked_solution(system, r)
    tire = T0[:, None] + KT[:, None] * (r - system.c[0] @ x)
    np.testing.assert_allclose(res.heave[0], x[0], rtol=0, atol=1e-9 * np.abs(x[0]).max())
    np.testing.assert_allclose(res.tire_force[0], tire, rtol=0, atol=1e-9 * tire.max())
    # the falling grade unloads the tires from the start on: the start is the largest force
    # of the run (a start one step late would report the smaller force of r(h))
    np.testing.assert_allclose(res.max_tire_force[0], tire.max(axis=1), rtol=1e-12)
    assert np.all(tire.argmax(axis=1) == 0)
    # the locked path (chunk jumps and their bounds) on the same run: its first step's tire
    # force is the same t0 + k_t r(0), with or without the histories
    for keep in (True, False):
        lin = taxi_response(airframe_mass=M_AIR, main=main, nose=nose, speed=speed,
                            gear_distance=dist, profile=profile, time_step=H, duration=0.4,
                            keep_stress=keep)
        assert lin.message == "linear" and lin.locked[0]
        np.testing.assert_allclose(lin.max_tire_force[0], T0 + KT * r0, rtol=1e-12)
        if keep:
            np.testing.assert_allclose(lin.tire_force[0], tire, rtol=0, atol=1e-9 * tire.max())


# -- (b) the energy balance of a lossless run -------------------------------------------------


def _recording_watch(monkeypatch):
    """Let every energy check of the next stepwise runs record its state and runway work."""
    import fuzzywing.analysis.taxiing.stepwise as stepwise

    watches = []

    class Recording(stepwise.EnergyWatch):
        def __init__(self, *args, **kw):
            super().__init__(*args, **kw)
            self.calls = []
            watches.append(self)

        def check(self, st, r, work, strokes=(0.0, 0.0)):
            self.calls.append((np.array(st, dtype=float), float(work)))
            return super().check(st, r, work, strokes)

    monkeypatch.setattr(stepwise, "EnergyWatch", Recording)
    return watches


def _energy(st, r, gas=None):
    """Energy [J] of the free-strut state ``(z, y1, y2, z', y1', y2')`` over the runway ``r``.

    Written out from the model (docs/loads.md): the kinetic energy of the airframe and the
    unsprung masses, the tires' ``k_t d^2 / 2`` (they stay on the ground here) at the
    compression increment ``d = r - y``, and with air springs their work ``G(s)`` at the stroke
    ``s = y - z`` (a friction strut stores nothing).
    """
    z, y, v = st[0], st[1:3], st[3:6]
    e = 0.5 * (M_AIR * v[0] ** 2 + M1 * v[1] ** 2 + M2 * v[2] ** 2)
    e += 0.5 * float(np.sum(KT * (r - y) ** 2))
    if gas is not None:
        e += _gas_work(y[0] - z, FS1, gas[0]) + _gas_work(y[1] - z, FS2, gas[1])
    return e


@pytest.mark.parametrize("air", [False, True])
def test_a_lossless_run_keeps_its_energy_balance(air, monkeypatch):
    # no damping, and friction that either holds the main strut locked (its force does no
    # work: the stick condition leaves zero relative velocity at every step's end, so the
    # strut's length does not change over a step) or is zero at the nose (its strut passes its
    # static force only): the energy changes by the runway's work alone. The trapezoidal rule
    # keeps that balance exactly for the linear part: over a step the kinetic energy changes by
    # the mean force times the displacement, and a quadratic potential by the mean force times
    # its stretch, so E_k - E_0 = sum (f_j + f_{j+1}) (r_{j+1} - r_j) / 2 with the tire force
    # increments f. A wrong work in the guard (a sign, the static force counted in) breaks it
    # by t0 (r - r(0)), tens of J here; a start energy of the runway one step late by
    # k_t r(0) v h slope, 0.02 J (nose) and 0.2 J (main) of 62 J
    from fuzzywing.analysis.taxiing.stepwise import stepwise_run

    watches = _recording_watch(monkeypatch)
    speed, dist, duration = 10.0, 5.0, 0.4
    profile = Grade(0.005, 0.001)
    gas = (L0, 1.0)
    main, nose = _gears(friction=(LOCKED, 0.0), air=air, gas=gas)
    system = assemble(airframe_mass=M_AIR, main=main, nose=nose, speed=speed,
                      gear_distance=dist, time_step=H, duration=duration)
    t = H * np.arange(system.steps[0] + 1)
    r = np.stack([profile(speed * t - dist), profile(speed * t)])
    run = stepwise_run(system, 0, r, profile)
    assert run.sub == 1 and run.converged and np.all(run.tire > 0.0)
    calls = watches[-1].calls
    assert len(calls) == t.size  # the start and every output step
    energy = np.array([_energy(st, r[:, k], gas if air else None) for k, (st, _) in enumerate(calls)])
    work = np.array([w for _, w in calls])
    assert energy[0] == pytest.approx(0.5 * float(np.sum(KT * r[:, 0] ** 2)), rel=1e-14)
    assert np.ptp(work) > 1.0  # the runway does work (J)
    # the air springs' remainder is integrated by the trapezoidal quadrature, not exactly (its
    # work error per step is of order h^3 times the remainder's third time derivative): with
    # the nose's free strut stroking 2 cm in its 1 m gas column, 3e-7 of the energy measured
    # (1e-15 without air springs)
    tol = (1e-5 if air else 1e-11) * energy.max()
    np.testing.assert_allclose(energy - energy[0], work, rtol=0, atol=tol)
    # the guard's own balance: no excess over the start and the input
    assert 0.0 <= run.worst < tol / energy.max()


# -- (c) a stuck strut does not move ----------------------------------------------------------


def _strokes_and_friction(res, kt=KT, t0=T0):
    """Strokes ``s = y - z`` [m] and friction forces [N] (2, k) from a run's outputs.

    A tire on the ground carries ``t0 + k_t (r - y)``, so ``y = r - (F - t0) / k_t``; the oleo
    history of an air-spring strut is its friction less the spring's increment ``g(s)``
    (the oleo force increment on the unsprung mass), so the friction is ``oleo + g(s)``.
    """
    y = res.runway[0] - (res.tire_force[0] - t0[:, None]) / kt[:, None]
    s = y - res.heave[0][None, :]
    friction = res.oleo_force[0] + np.stack([_gas_force(s[0], FS1), _gas_force(s[1], FS2)])
    return s, friction


@pytest.mark.parametrize("height,limit", [(0.03, 2000.0), (0.05, 6000.0)])
def test_a_stuck_air_spring_strut_keeps_its_stroke(height, limit):
    # the runway raised by 3 or 5 cm under both gears from the start: the tires push the
    # unsprung masses up into their struts, which slide against 2 or 6 kN of friction with
    # strokes up to 3.5 and 5 cm (a third and half the gas column: the main air spring's
    # remainder g(s) - k s reaches 9 and 26 kN) and stick again in between. Stuck (friction strictly within its limit at the ends
    # of a step), a strut's relative velocity is zero, and the trapezoidal rule moves its
    # stroke by h (v_k + v_(k+1)) / 2 = 0. A stick condition that weighed the air springs'
    # remainders wrongly (say the main's by the nose's coefficient) holds a wrong force, and
    # the "stuck" strut creeps, by 1e-5 m per step and more
    def profile(x):
        return np.full_like(np.asarray(x, float), height)

    main, nose = _gears(friction=(limit, limit), air=True)
    res = taxi_response(airframe_mass=M_AIR, main=main, nose=nose, speed=1.0,
                        gear_distance=5.0, profile=profile, time_step=H, duration=1.0,
                        method="stepwise")
    assert res.success and not res.locked[0] and np.all(res.tire_force[0] > 0.0)
    s, friction = _strokes_and_friction(res)
    assert s.max() > 0.4 * height and s.min() < -0.1 * height  # strokes of centimetres
    # the friction never exceeds its limit; it slides at it and sticks within it
    assert np.all(np.abs(friction) <= limit * (1 + 1e-6))
    stuck = np.abs(friction) < limit * (1 - 1e-6)
    held = stuck[:, 1:] & stuck[:, :-1]
    for j in (0, 1):
        assert held[j].sum() > 50  # both struts stick for a part of the run
        # the step solve's tolerance (1e-6 of the forces) leaves relative velocities of
        # order 1e-6 kN x h / m = 1e-7 m/s: strokes still to 1e-9 m (measured 1e-13)
        assert np.abs(np.diff(s[j])[held[j]]).max() < 1e-9


# -- an overdamped wing mode on the locked path -----------------------------------------------


@pytest.mark.parametrize("zeta", [0.05, 2.0])
def test_an_overdamped_wing_mode_against_the_oracle(zeta):
    # the locked path diagonalizes the step matrix and keeps one eigenvalue of each complex
    # pair, counting it twice (its conjugate's share); an overdamped mode has no conjugate and
    # must count once. Damping ratio 2 on a wing mode of 40 rad/s that the main gear barely
    # moves (mode value 0.02 m: the unsprung mass and the tire add 0.12 kg and 400 N/m to its
    # unit modal mass and 1,600 N/m) leaves it overdamped on the locked airplane: its roots
    # -omega (zeta -+ sqrt(zeta^2 - 1)) are real, and the trapezoidal rule maps them to two
    # real eigenvalues of the step (0.753 and 0.976). Against the oracle's per-step recursion
    # of the same locked system (reference_taxiing.locked_solution), over a 1-cosine bump,
    # with the struts locked; and a lightly damped mode (complex pairs only) as the control
    from fuzzywing.analysis.runway import OneMinusCosineBump

    kw = dict(airframe_mass=M_AIR, main=_gears()[0], nose=_gears()[1], speed=2.0,
              gear_distance=5.0, time_step=H, duration=1.5, omega=np.array([40.0]),
              coupling=np.array([20.0]), gear_shape=np.array([0.02]), damping=zeta)
    profile = OneMinusCosineBump(height=0.02, length=2.0)
    res = taxi_response(profile=profile, method="linear", **kw)
    system = assemble(**kw)
    t = H * np.arange(system.steps[0] + 1)
    r = np.stack([profile(2.0 * t - 5.0), profile(2.0 * t)])
    x, _ = locked_solution(system, r)
    tire = T0[:, None] + KT[:, None] * (r - system.c[0] @ x)
    assert np.abs(x[1]).max() > 1e-4  # the mode responds (kg^(1/2) m)
    np.testing.assert_allclose(res.heave[0], x[0], rtol=0, atol=1e-9 * np.abs(x[0]).max())
    np.testing.assert_allclose(res.modal[0, 0], x[1], rtol=0, atol=1e-9 * np.abs(x[1]).max())
    np.testing.assert_allclose(res.tire_force[0], tire, rtol=0, atol=1e-9 * tire.max())
    np.testing.assert_allclose(res.max_tire_force[0], tire.max(axis=1), rtol=1e-9)
    # a wing mode without a stress recovery: no stress (the documented zero), not an error
    assert res.max_stress[0] == 0.0 and np.all(res.stress[0] == 0.0)


def test_a_strut_deep_in_its_gas_column_converges():
    # the runway raised by 8 cm at once drives the main strut 4.1 cm into its 5 cm gas column
    # (the gas at a fifth of its volume: g = F_s (5^1.3 - 1) = 2.5e5 N, eight times the
    # static force). The step solve's convergence measure is relative above 1 N (PGS_TOL on
    # |change| / (1 + |value|)): a remainder of 2e5 N has converged when a sweep changes it by
    # 1e-6 of itself. An absolute measure scaled up by the force instead (|change| (1 + |value|))
    # asks for changes of 5e-12 N, below the rounding of 2e5 N (3e-11 N), and the solve never
    # converges (the run then reports "step solve did not converge")
    def profile(x):
        return np.full_like(np.asarray(x, float), 0.08)

    limit, gas = 3000.0, 0.05
    main, nose = _gears(friction=(limit, limit), air=True, gas=(gas, gas))
    res = taxi_response(airframe_mass=M_AIR, main=main, nose=nose, speed=1.0,
                        gear_distance=5.0, profile=profile, time_step=H, duration=0.6,
                        method="stepwise")
    assert res.success and res.message == "stepwise"
    assert np.all(res.tire_force[0] > 0.0)
    y = res.runway[0] - (res.tire_force[0] - T0[:, None]) / KT[:, None]
    s = y - res.heave[0][None, :]
    assert s[0].max() > 0.8 * gas
    # the solution the sweeps converged to: friction within its limit, at it while sliding
    friction = res.oleo_force[0] + np.stack([_gas_force(s[0], FS1, gas),
                                             _gas_force(s[1], FS2, gas)])
    assert np.all(np.abs(friction) <= limit * (1 + 1e-6))
    assert np.abs(friction).max() > limit * (1 - 1e-6)


# -- admissibility on the run's own steps ------------------------------------------------------


@pytest.mark.parametrize("keep", [True, False])
def test_a_run_ending_inside_a_chunk_is_judged_on_its_own_steps(keep):
    # the locked path jumps over chunks of 64 steps; the chunk in which a run ends is bounded
    # as a whole, but its end lies beyond the run and is no value of it. Over a 1-cosine bump
    # the nose strut's locked force rises through the second chunk: 1,275 N at the run's last
    # step (100) and 1,843 N at the chunk's end (128). With 1,500 N of friction the run is
    # locked on every step it has, as the oracle (every sample alone, its locked solution
    # checked step by step) finds; judged on the chunk's end it would slide
    from reference_taxiing import reference_taxi

    from fuzzywing.analysis.runway import OneMinusCosineBump

    kw = dict(airframe_mass=M_AIR, main=GearData(M1, K1, FS1, LOCKED),
              nose=GearData(M2, K2, FS2, 1500.0), speed=2.0, gear_distance=5.0,
              profile=OneMinusCosineBump(height=0.02, length=2.0), time_step=H,
              duration=100 * H)
    ref = reference_taxi(**kw)
    assert ref.locked[0] and not ref.stepped[0] and ref.steps[0] == 100
    assert 1200.0 < np.abs(ref.oleo[0][1]).max() < 1500.0
    res = taxi_response(keep_stress=keep, **kw)
    assert res.locked[0] and res.message == "linear"
    np.testing.assert_allclose(res.max_tire_force[0], ref.max_tire_force[0], rtol=1e-12)
    # the same run carried on to the chunk's end does slide (its force there exceeds 1,500 N)
    longer = reference_taxi(**{**kw, "duration": 128 * H})
    assert not longer.locked[0] and np.abs(longer.oleo[0][1]).max() <= 1500.0 * (1 + 1e-9)


# -- the sub-step limit and the stepwise run's record ----------------------------------------


def test_a_wheel_hop_too_fast_for_the_step_limit_names_its_steps():
    # stiff tires (6.7e9 N/m under the 300 kg main unsprung mass: a wheel hop of
    # sqrt(k_t / m) = 4,700 rad/s) over a runway 0.5 mm below them: the tires leave the
    # ground at once, and resolving the hop in MIN_HOP_STEPS = 20 steps per period asks for
    # ceil(omega h 20 / (2 pi)) = 31 sub-steps per step, over the 70,000 steps of a 140 s run
    # more than MAX_TAXI_STEPS (2e6): refused, with the count of steps it would take
    import math

    from fuzzywing.exceptions import DomainError
    from fuzzywing.schema import MAX_TAXI_STEPS

    kt_main, kt_nose = 6.7e9, 2.0e9
    omega = max(math.sqrt(kt_main / M1), math.sqrt(kt_nose / M2))
    sub = math.ceil(omega * H * 20 / (2 * math.pi))
    steps = 70_000
    assert sub * steps > MAX_TAXI_STEPS >= steps
    with pytest.raises(DomainError) as err:
        taxi_response(airframe_mass=M_AIR, main=GearData(M1, kt_main, FS1, LOCKED),
                      nose=GearData(M2, kt_nose, FS2, LOCKED), speed=1.0, gear_distance=5.0,
                      profile=lambda x: np.full_like(np.asarray(x, float), -5e-4),
                      time_step=H, duration=steps * H, method="stepwise")
    assert err.value.quantity == "duration"
    text = str(err.value)
    assert f"needs {sub} sub-steps per time step of 0.002 s, {sub * steps:,} steps over its " \
           f"140 s, more than the limit of {MAX_TAXI_STEPS:,}" in text


def test_a_stepwise_record_takes_its_largest_tire_forces_from_its_histories():
    # without the largest forces of the sub-steps, a record's maxima are those of its
    # histories, gear by gear (main: 5 N at the second step, nose: 7 N at the first)
    from fuzzywing.analysis.taxiing.stepwise import StepwiseRun

    tire = np.array([[1.0, 5.0, 2.0], [7.0, 3.0, 4.0]])
    run = StepwiseRun(np.zeros((1, 3)), tire, np.zeros((2, 3)), True, True)
    np.testing.assert_array_equal(run.max_tire, [5.0, 7.0])
    given = StepwiseRun(np.zeros((1, 3)), tire, np.zeros((2, 3)), True, True,
                        max_tire=np.array([6.0, 8.0]))
    np.testing.assert_array_equal(given.max_tire, [6.0, 8.0])


# -- the inputs' checks name what they refuse ---------------------------------------------------


def _flat(x):
    """A flat runway [m]."""
    return np.zeros_like(np.asarray(x, float))


@pytest.mark.parametrize("change,quantity,text", [
    (dict(main=GearData(M1, K1, FS1, LOCKED, gas_length=0.1)), "main gas length",
     "the main gear's air spring needs both gas_length and exponent"),
    (dict(main=GearData(M1, K1, FS1, LOCKED, gas_length=-0.1, exponent=1.3)),
     "main gas length", "main gas length must be > 0, got -0.1"),
    (dict(main=GearData(0.0, K1, FS1, LOCKED)), "main gear mass",
     "main gear mass must be > 0, got 0"),
    (dict(speed=-1.0), "speed", "speed must be > 0, got -1"),
    (dict(duration=-0.5), "duration", "duration must be > 0, got -0.5"),
    (dict(time_step=np.nan), "time_step", "time_step must be finite"),
    (dict(time_step=np.array([H, 2 * H]), speed=np.array([1.0, 2.0])), "time_step",
     "time_step must be the same for every sample (one time grid)"),
])
def test_refused_inputs_name_their_quantity(change, quantity, text):
    # a refusal names the quantity (DomainError.quantity, which the kernel maps back to the
    # problem's parameter) and the gear it belongs to: a message about the MAIN gear, or
    # about None, points the user nowhere
    from fuzzywing.exceptions import DomainError

    kw = dict(airframe_mass=M_AIR, main=GearData(M1, K1, FS1, LOCKED),
              nose=GearData(M2, K2, FS2, LOCKED), speed=1.0, gear_distance=5.0,
              profile=_flat, time_step=H, duration=0.1)
    kw.update(change)
    with pytest.raises(DomainError) as err:
        taxi_response(**kw)
    assert err.value.quantity == quantity
    assert text in str(err.value)


@pytest.mark.parametrize("batched", ["omega", "nose_tire"])
def test_one_batched_input_alone_sets_the_batch(batched):
    # the wing's frequency ((B, N) = (3, 1)) or the nose tire's stiffness ((3,)) as the only
    # input with a batch axis: three samples, each the run of its own data alone (the oracle
    # runs every sample by itself), not one sample (nor a refusal of the input's shape)
    from reference_taxiing import reference_taxi

    from fuzzywing.analysis.runway import OneMinusCosineBump

    omega = np.array([[30.0], [40.0], [60.0]]) if batched == "omega" else np.array([40.0])
    k2 = np.array([1.5e5, 2.0e5, 3.0e5]) if batched == "nose_tire" else K2
    kw = dict(airframe_mass=M_AIR, main=GearData(M1, K1, FS1, LOCKED),
              nose=GearData(M2, k2, FS2, LOCKED), speed=2.0, gear_distance=5.0,
              profile=OneMinusCosineBump(height=0.02, length=2.0), time_step=H,
              duration=1.0, omega=omega, coupling=np.array([20.0]),
              gear_shape=np.array([0.5]), damping=0.05)
    res = taxi_response(**kw)
    ref = reference_taxi(**kw)
    assert res.heave.shape[0] == 3
    for i in range(3):
        np.testing.assert_allclose(res.modal[i, 0], ref.x[i][1], rtol=0,
                                   atol=1e-9 * np.abs(ref.x[i][1]).max())
        np.testing.assert_allclose(res.max_tire_force[i], ref.max_tire_force[i], rtol=1e-10)
    assert np.ptp(res.max_tire_force[:, 1]) > 1.0  # the samples differ


# -- a profile that is not flat beyond its stated length --------------------------------------


class Mislabelled:
    """A runway zero up to its stated ``length`` [m], then ``height`` [m] on (L, ``end``].

    The locked path takes the run as free motion once both gears are past a profile's length,
    but only after checking two points beyond it (``flat_after``); this one fails the check
    and must be run over as it is.
    """

    def __init__(self, length: float, height: float, end: float) -> None:
        self.length, self.height, self.end = length, height, end

    def __call__(self, x):
        x = np.asarray(x, float)
        return np.where((x > self.length) & (x <= self.end), self.height, 0.0)


@pytest.mark.parametrize("height,end", [(1.0, np.inf), (0.01, 8.0)])
def test_a_profile_not_flat_beyond_its_length_is_run_over_as_it_is(height, end):
    # a step up to a 1 m plateau just beyond the stated 4 m, and a 1 cm slab on (4 m, 8 m]
    # (zero again at 2 L + 1 = 9 m, the check's second point). Both gears cross the stated
    # length by t = (5 m + 4 m) / (2 m/s) = 4.5 s; the run goes on to 6 s. The locked solution
    # (the 1 m step lifts the tires off: the linear method, which ignores that) against the
    # oracle's, which runs the locked system over every step of the runway as it is
    from reference_taxiing import reference_taxi

    kw = dict(airframe_mass=M_AIR, main=GearData(M1, K1, FS1, LOCKED),
              nose=GearData(M2, K2, FS2, LOCKED), speed=2.0, gear_distance=5.0,
              profile=Mislabelled(4.0, height, end), time_step=H, duration=6.0,
              method="linear")
    ref = reference_taxi(**kw)
    res = taxi_response(**kw)
    assert res.message == "linear"
    scale = np.abs(ref.x[0][0]).max()
    assert scale > 0.5 * height  # the airplane rides the plateau or the slab
    np.testing.assert_allclose(res.heave[0], ref.x[0][0], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(res.max_tire_force[0], ref.max_tire_force[0], rtol=1e-10)
