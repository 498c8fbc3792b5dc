"""Landing impact of a half airplane on a nonlinear tire (paper Tables 1 and 3; docs/loads.md).

:mod:`~fuzzywing.analysis.landing.response` holds the model and :func:`landing_response`;
:mod:`~fuzzywing.analysis.landing.stepping` the equations of motion and their RK4 step;
:mod:`~fuzzywing.analysis.landing.integrator` the time integration, each sample on its own
grid (so a sample's result does not depend on its batch); :mod:`~fuzzywing.analysis.landing.case`
the case of a structural model and the registered ``landing`` analysis.
"""

from fuzzywing.analysis.landing.case import LandingCase, landing_analysis, landing_of_model
from fuzzywing.analysis.landing.response import (
    LandingResult,
    landing_response,
    tire_deflection_energy,
)

__all__ = [
    "LandingCase",
    "LandingResult",
    "landing_analysis",
    "landing_of_model",
    "landing_response",
    "tire_deflection_energy",
]
