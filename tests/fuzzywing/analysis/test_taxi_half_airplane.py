"""Taxi case of a structural model: the half airplane's masses and the nose gear's share, as
taxi_of_model hands them to taxi_response."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.units import G0


def test_half_airplane_masses_and_the_nose_gear_share(captured):
    # Table 3 reading (docs/loads.md): the sprung mass is half of taxi.airplane_weight over g
    # less the main gear's unsprung mass and half the nose gear's; the nose gear enters with
    # half its mass, tire stiffness, static force and friction
    from fuzzywing import load_problem
    from fuzzywing.analysis.taxiing import taxi_of_model
    from fuzzywing.kernel import _params
    from fuzzywing.structure import build_model

    prob = load_problem("example1")
    params, _ = _params(prob, None, 1)
    params = {**params, "taxi.airplane_weight": np.array([4.0e5])}
    model = build_model(prob, prob.design.x0[None, :], params)
    taxi_of_model(model, params, prob.options)
    kw = captured[-1]
    m1 = prob.value("taxi.main_gear_weight") / G0
    m2 = 0.5 * prob.value("taxi.nose_gear_weight") / G0
    np.testing.assert_allclose(kw["airframe_mass"], 0.5 * 4.0e5 / G0 - m1 - m2, rtol=1e-14)
    np.testing.assert_allclose(kw["main"].mass, m1, rtol=1e-14)
    np.testing.assert_allclose(kw["nose"].mass, m2, rtol=1e-14)
    for field, key in (("tire_stiffness", "taxi.nose_tire_stiffness"),
                       ("static_force", "taxi.nose_static_force"),
                       ("friction", "taxi.nose_friction")):
        np.testing.assert_allclose(getattr(kw["nose"], field), 0.5 * prob.value(key),
                                   rtol=1e-14, err_msg=field)
    # gear masses beyond half the airplane leave no sprung mass
    from fuzzywing.exceptions import DomainError

    light = {**params, "taxi.airplane_weight": np.array([1.5 * G0 * (m1 + m2)])}
    with pytest.raises(DomainError) as err:
        taxi_of_model(model, light, prob.options)
    assert err.value.quantity == "taxi.main_gear_weight"
