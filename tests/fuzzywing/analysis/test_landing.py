"""Landing impact: energy balance, lift-off, modal limits, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.analysis.landing import landing_response, tire_deflection_energy
from fuzzywing.exceptions import DomainError
from fuzzywing.units import ureg

# Table 1 (alpha, beta) = (1.25e6 lbf/ft^1.22, 1.22), Table 3 (560,360 lbf/in^1.21, 1.21), in SI
TIRE_EX1 = (ureg.Quantity(1.25e6, "lbf/ft**1.22").to_base_units().magnitude, 1.22)
TIRE_EX2 = (ureg.Quantity(560360, "lbf/in**1.21").to_base_units().magnitude, 1.21)
SINK_EX1 = 3.0  # 118.1103 in/s (Table 1)
SINK_EX2 = ureg.Quantity(45, "in/s").to_base_units().magnitude  # Table 3


@pytest.mark.parametrize("tire,sink,mass", [(TIRE_EX1, SINK_EX1, 8822.0),
                                            (TIRE_EX2, SINK_EX2, 4.0e4)])
def test_rigid_mass_energy_balance(tire, sink, mass):
    # Closed form (issue 4): delta_max = ((beta+1) m V^2 / (2 alpha))^(1/(beta+1)), lift = weight
    alpha, beta = tire
    res = landing_response(mass=mass, sink_velocity=sink, tire_alpha=alpha, tire_beta=beta,
                           duration=0.3, lift_factor=1.0)
    exact = tire_deflection_energy(mass, sink, alpha, beta)
    assert res.success
    assert res.max_tire_deflection[0] == pytest.approx(exact, rel=5e-3)
    # the event-located peak is far better than the 0.5 % the issue asks for
    assert res.max_tire_deflection[0] == pytest.approx(exact, rel=1e-6)
    assert res.max_tire_force[0] == pytest.approx(alpha * exact**beta, rel=1e-5)


def test_unsprung_mass_adds_to_the_rigid_mass():
    alpha, beta = TIRE_EX1
    res = landing_response(mass=8000.0, unsprung_mass=822.0, sink_velocity=SINK_EX1,
                           tire_alpha=alpha, tire_beta=beta, duration=0.3)
    assert res.max_tire_deflection[0] == pytest.approx(
        tire_deflection_energy(8822.0, SINK_EX1, alpha, beta), rel=1e-6)


def test_elastic_rebound_and_lift_off():
    # lift = weight and a lossless tire: the mass leaves the tire at the sink velocity upward,
    # so the heave increment relative to the steady descent grows at 2 V after lift-off
    alpha, beta = TIRE_EX1
    res = landing_response(mass=2000.0, sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta,
                           duration=0.3, n_out=3001)
    off = res.tire_force[0] == 0.0
    assert off[-1] and not off[10]
    t, z = res.t[0], res.heave[0]
    rate = np.gradient(z, t)[-100:]
    np.testing.assert_allclose(rate, 2 * SINK_EX1, rtol=1e-5)


def test_lift_factor_above_one_softens_the_impact():
    alpha, beta = TIRE_EX1
    kw = dict(mass=8822.0, sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta, duration=0.3)
    base = landing_response(lift_factor=1.0, **kw).max_tire_deflection[0]
    more = landing_response(lift_factor=1.5, **kw).max_tire_deflection[0]
    assert more < base


def test_stiff_mode_approaches_the_rigid_airplane():
    # a wing mode far above the impact frequency barely deflects: the gear point moves with
    # the heave and the energy balance of the whole mass holds again
    alpha, beta = TIRE_EX1
    kw = dict(mass=8822.0, sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta, duration=0.3)
    exact = tire_deflection_energy(8822.0, SINK_EX1, alpha, beta)
    res = landing_response(omega=[3000.0], coupling=[40.0], gear_shape=[0.01],
                           stress=np.array([[1e7]]), **kw)
    assert res.max_tire_deflection[0] == pytest.approx(exact, rel=2e-3)
    soft = landing_response(omega=[20.0], coupling=[40.0], gear_shape=[0.01],
                            stress=np.array([[1e7]]), **kw)
    # a flexible wing lets the gear point give way: more travel, less tire compression
    assert soft.max_tire_deflection[0] < exact
    assert soft.max_stress[0] > res.max_stress[0]


def test_batch_matches_single_samples():
    alpha, beta = TIRE_EX1
    masses = np.array([5000.0, 8822.0])
    kw = dict(sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta, duration=0.3,
              omega=np.array([[30.0], [35.0]]), coupling=np.array([[40.0], [45.0]]),
              gear_shape=np.array([[0.01], [0.012]]), stress=np.array([[1e7], [2e7]]))
    both = landing_response(mass=masses, **kw)
    for i in range(2):
        one = landing_response(mass=masses[i], **{**kw, "omega": kw["omega"][i],
                                                  "coupling": kw["coupling"][i],
                                                  "gear_shape": kw["gear_shape"][i],
                                                  "stress": kw["stress"][i:i + 1]})
        assert both.max_stress[i] == pytest.approx(one.max_stress[0], rel=1e-12)


@pytest.mark.parametrize("bad,quantity", [
    ({"mass": -1.0}, "mass"),
    ({"duration": 0.0}, "duration"),
    ({"duration": -0.3}, "duration"),
    ({"tire_alpha": 0.0}, "tire_alpha"),
    ({"sink_velocity": np.nan}, "sink_velocity"),
    ({"omega": [0.0], "coupling": [1.0], "gear_shape": [0.01]}, "omega"),
    ({"strut_inclination": 2.0}, "strut_inclination"),
])
def test_bad_input_names_the_quantity(bad, quantity):
    alpha, beta = TIRE_EX1
    kw = dict(mass=8822.0, sink_velocity=SINK_EX1, tire_alpha=alpha, tire_beta=beta,
              duration=0.3)
    kw.update(bad)
    with pytest.raises(DomainError) as err:
        landing_response(**kw)
    assert err.value.quantity == quantity
    assert quantity in str(err.value)
