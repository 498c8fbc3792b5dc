"""Landing: the inclined strut's energy balance, the precomputed modes of the structural case,
and a single bouncing landing (the one-sample float path) against the reference integrator."""

from __future__ import annotations

import numpy as np
import pytest
from reference_landing import reference_landing

from fuzzywing.analysis.landing import landing_of_model, landing_response, tire_deflection_energy
from fuzzywing.units import ureg

# Table 1: (alpha, beta) = (1.25e6 lbf/ft^1.22, 1.22) in SI, sink velocity 3 m/s (118.11 in/s)
ALPHA, BETA = ureg.Quantity(1.25e6, "lbf/ft**1.22").to_base_units().magnitude, 1.22
SINK = 3.0


@pytest.mark.parametrize("theta", [0.4, -0.7])
def test_inclined_strut_stores_the_descent_energy_in_the_same_compression(theta):
    # the tire compresses along the strut, delta = w cos(theta) for the vertical travel w, and
    # pushes along it: its vertical component F cos(theta) does the work
    # int F cos(theta) dw = int alpha delta^beta d delta = alpha delta^(beta+1) / (beta+1),
    # so with lift = weight the peak compression is the vertical strut's
    # ((beta+1) m V^2 / (2 alpha))^(1/(beta+1)), the vertical travel delta / cos(theta) and the
    # peak vertical force alpha delta^beta cos(theta)
    mass = 6000.0
    res = landing_response(mass=mass, sink_velocity=SINK, tire_alpha=ALPHA, tire_beta=BETA,
                           duration=0.3, strut_inclination=theta, n_out=1201)
    exact = tire_deflection_energy(mass, SINK, ALPHA, BETA)
    assert res.max_tire_deflection[0] == pytest.approx(exact, rel=1e-6)
    assert res.max_tire_force[0] == pytest.approx(ALPHA * exact**BETA * np.cos(theta), rel=1e-5)
    # the deepest heave increment below the steady descent is the vertical travel
    assert np.max(SINK * res.t[0] - res.heave[0]) == pytest.approx(exact / np.cos(theta),
                                                                    rel=1e-4)
    np.testing.assert_allclose(res.tire_force[0],
                               ALPHA * res.tire_deflection[0] ** BETA * np.cos(theta))


@pytest.fixture(scope="module")
def stiff_example1():
    """Example 1 with Young's modulus x 1e6 (the rigid half airplane), lift = weight."""
    from fuzzywing import load_problem
    from fuzzywing.kernel import _params
    from fuzzywing.structure import build_model

    prob = load_problem("example1")

    def make(e_factor, **over):
        e = prob.value("material.youngs_modulus") * e_factor
        params, _ = _params(prob, {"material.youngs_modulus": e, "landing.lift_factor": 1.0,
                                   **over}, 1)
        return build_model(prob, prob.design.x0[None, :], params), params

    return prob, make


def test_structural_case_passes_the_strut_inclination(stiff_example1):
    from fuzzywing.analysis._dynamics import half_airplane_mass

    prob, make = stiff_example1
    theta = 0.5
    model, params = make(1e6, **{"landing.strut_inclination": theta})
    case = landing_of_model(model, params, prob.options)
    mass = float(half_airplane_mass(model, params, prob.options)[0])
    exact = tire_deflection_energy(mass, prob.value("landing.sink_velocity"),
                                   prob.value("landing.tire_alpha"),
                                   prob.value("landing.tire_beta"))
    # the energy balance of the rigid half airplane on an inclined strut (test above)
    assert case.result.max_tire_deflection[0] == pytest.approx(exact, rel=5e-3)
    force = prob.value("landing.tire_alpha") * exact ** prob.value("landing.tire_beta")
    assert case.result.max_tire_force[0] == pytest.approx(force * np.cos(theta), rel=5e-3)


def test_structural_case_takes_the_precomputed_modes():
    # a beam's stiffness is linear in E and its mass independent of it: E x 4 doubles every
    # frequency and keeps the mass-normalized shapes, so the modes of the E x 4 wing handed to
    # the E x 1 wing give the heave, tire and modal histories of the E x 4 wing
    from fuzzywing import load_problem
    from fuzzywing.kernel import _params
    from fuzzywing.structure import build_model
    from fuzzywing.structure.base import ModalResult

    prob = load_problem("example1")
    e = prob.value("material.youngs_modulus")
    params1, _ = _params(prob, None, 1)
    params4, _ = _params(prob, {"material.youngs_modulus": 4 * e}, 1)
    model1 = build_model(prob, prob.design.x0[None, :], params1)
    model4 = build_model(prob, prob.design.x0[None, :], params4)
    n = int(prob.options["landing_modes"])
    m1 = model1.modes(n)
    doubled = ModalResult(2.0 * m1.omega, m1.shapes)
    np.testing.assert_allclose(doubled.omega, model4.modes(n).omega, rtol=1e-9)
    given = landing_of_model(model1, params1, prob.options, modes=doubled).result
    stiff = landing_of_model(model4, params4, prob.options).result
    own = landing_of_model(model1, params1, prob.options).result
    assert given.max_tire_deflection[0] == pytest.approx(stiff.max_tire_deflection[0], rel=1e-8)
    np.testing.assert_allclose(given.heave, stiff.heave, rtol=1e-7, atol=1e-9)
    assert abs(own.max_tire_deflection[0] / stiff.max_tire_deflection[0] - 1.0) > 1e-4


def test_a_single_landing_that_bounces_and_lands_again_matches_the_reference():
    # lift at 0.2 of the weight: the rigid mass leaves the tire at about the sink velocity and,
    # decelerated by 0.8 g, lands again after 2 V / (0.8 g) = 0.77 s (lift-off and re-contact
    # located inside steps); a batch of one takes the float path of the integrator. A linear
    # tire (beta = 1, 1.5e6 N/m) has the sharpest kink: its force's slope jumps at contact
    kw = dict(mass=5000.0, sink_velocity=SINK, tire_alpha=1.5e6, tire_beta=1.0, duration=1.2,
              lift_factor=0.2, n_out=241)
    res = landing_response(**kw)
    ref = reference_landing(rtol=1e-10, **kw)
    # the output at t = 0 has no force yet: touchdown and re-touchdown are two rises
    rises = np.diff((res.tire_force[0] > 0).astype(int)) > 0
    assert rises.sum() == 2
    assert (np.diff((ref["compression"] > 0).astype(int)) > 0).sum() == 2
    # the bounds of the batched test (test_landing): O(h^4) crossing times, 1e-7 on the peak
    assert res.max_tire_deflection[0] == pytest.approx(ref["max_compression"], rel=1e-7)
    heave_err = np.max(np.abs(res.heave[0] - ref["heave"])) / np.max(np.abs(ref["heave"]))
    assert heave_err < 1e-6
