"""The landing case of a structural model, and the registered ``landing`` analysis."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzywing.analysis._dynamics import batch_param, half_airplane_mass, modal_basis
from fuzzywing.analysis.landing.response import LandingResult, landing_response
from fuzzywing.analysis.registry import AnalysisContext, register_analysis
from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import StructuralModel
from fuzzywing.units import G0

__all__ = ["LandingCase", "landing_analysis", "landing_of_model"]


@dataclass(frozen=True)
class LandingCase:
    """A landing analysis of a structural model: the result and the derived histories.

    Attributes
    ----------
    result : LandingResult
        The modal time histories.
    tip_deflection : ndarray (B, k)
        Elastic tip deflection increment [m].
    gear_mass : ndarray (B,)
        Unsprung mass [kg]. sprung_mass : ndarray (B,) the sprung mass in heave [kg].

    """

    result: LandingResult
    tip_deflection: np.ndarray
    gear_mass: np.ndarray
    sprung_mass: np.ndarray


def landing_of_model(model: StructuralModel, params: Mapping[str, Any],
                     options: Mapping[str, Any],
                     modes: Any = None, n_out: int = 601, keep_stress: bool = True
                     ) -> LandingCase:
    """Run the landing case of ``[landing]`` on a structural model (B samples).

    The half airplane (half the trim's gross weight) lands on one main gear at
    ``landing.gear_station``; the wing keeps ``options["landing_modes"]`` modes (default 1, the
    paper's first bending mode) with damping ratio ``options["structural_damping"]``.

    Parameters
    ----------
    model : StructuralModel
        The wing (B samples).
    params : Mapping[str, ndarray]
        Parameters by dotted key [SI].
    options : Mapping[str, Any]
        The problem's options.
    modes : ModalResult, optional
        Precomputed modes.
    n_out : int
        Output times.
    keep_stress : bool
        As in :func:`~fuzzywing.analysis.landing.response.landing_response`.

    Returns
    -------
    LandingCase

    """
    n = int(options["landing_modes"])
    basis = modal_basis(model, n, modes)
    b = model.batch
    unsprung = batch_param("landing.unsprung_weight", params["landing.unsprung_weight"], b,
                           positive=True) / G0
    half = half_airplane_mass(model, params, options)
    sprung = half - unsprung
    if np.any(sprung <= 0):
        raise DomainError("the unsprung mass exceeds half the airplane's mass",
                          quantity="landing.unsprung_weight")
    res = landing_response(
        mass=sprung, unsprung_mass=unsprung, sink_velocity=params["landing.sink_velocity"],
        tire_alpha=params["landing.tire_alpha"], tire_beta=params["landing.tire_beta"],
        duration=params["landing.duration"], lift_factor=params["landing.lift_factor"],
        strut_inclination=params["landing.strut_inclination"],
        horizontal_velocity=params["landing.horizontal_velocity"],
        damping=float(options["structural_damping"]), omega=basis.omega,
        coupling=basis.coupling, gear_shape=basis.at_station(params["landing.gear_station"]),
        stress=basis.stress, n_out=n_out, keep_stress=keep_stress)
    tip = np.einsum("bn,bnk->bk", basis.tip, res.modal)
    return LandingCase(result=res, tip_deflection=tip, gear_mass=unsprung, sprung_mass=sprung)


@register_analysis("landing", responses={"stress_landing": "Pa", "landing_tire_force": "N",
                                         "landing_tire_deflection": "m"})
def landing_analysis(ctx: AnalysisContext) -> dict[str, np.ndarray]:
    """Landing impact of ``[landing]``: maximum wing stress, tire force and deflection."""
    case = landing_of_model(ctx.model, ctx.params, ctx.options,
                            modes=ctx.modes(int(ctx.options["landing_modes"])),
                            keep_stress="landing" in ctx.keep)
    ctx.store["landing"] = case
    return {"stress_landing": case.result.max_stress,
            "landing_tire_force": case.result.max_tire_force,
            "landing_tire_deflection": case.result.max_tire_deflection}
