"""The taxi case of a structural model, and the registered ``taxiing`` analysis of the kernel."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzywing.analysis._dynamics import batch_param, half_airplane_mass, modal_basis
from fuzzywing.analysis.registry import AnalysisContext, register_analysis
from fuzzywing.analysis.runway import runway_from_problem
from fuzzywing.analysis.taxiing.response import TaxiResult, taxi_response
from fuzzywing.analysis.taxiing.system import GearData
from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import ModalResult, StructuralModel
from fuzzywing.units import G0

__all__ = ["TaxiCase", "taxi_analysis", "taxi_of_model"]


@dataclass(frozen=True)
class TaxiCase:
    """A taxi analysis of a structural model: the result and derived histories.

    Attributes
    ----------
    result : TaxiResult
        The time histories.
    tip_deflection : ndarray (B, k) or None
        Elastic tip deflection increment [m] (``None`` without the histories; NaN after a
        sample's own run, as the histories).
    profile : RunwayProfile
        The runway that was rolled over.

    """

    result: TaxiResult
    tip_deflection: np.ndarray | None
    profile: Any


def taxi_of_model(model: StructuralModel, params: Mapping[str, Any],
                  options: Mapping[str, Any],
                  modes: Any = None, method: str = "auto", keep_stress: bool = True) -> TaxiCase:
    """Run the taxi case of ``[taxi]`` on a structural model (B samples).

    Half-airplane model: the sprung mass is half of ``taxi.airplane_weight`` (Table 3's
    ``M_3g``) when the problem states it, else half the trim's gross weight, less the unsprung
    masses; the pitch inertia is half of ``taxi.pitch_inertia`` when stated (Table 3's ``M_4``),
    else the airplane only heaves. The main gear is on the wing at ``landing.gear_station``; the
    nose gear enters with half its mass, stiffness, static force and friction. The wing keeps
    ``options["taxi_modes"]`` modes (Table 1: 5) with damping ratio ``taxi.damping``. Each
    sample runs for its own ``taxi.duration`` when stated, else its own default duration.

    Parameters
    ----------
    model : StructuralModel
        The wing (B samples).
    params : Mapping[str, ndarray]
        Parameters by dotted key [SI].
    options : Mapping[str, Any]
        The problem's options (``runway_profile`` and ``runway.*``).
    modes : ModalResult, optional
        Precomputed modes.
    method : str
        See :func:`~fuzzywing.analysis.taxiing.taxi_response`.
    keep_stress : bool
        Keep the time histories (see :func:`~fuzzywing.analysis.taxiing.taxi_response`).

    Returns
    -------
    TaxiCase

    """
    b = model.batch

    def get(key: str, **kw: bool) -> np.ndarray:
        return batch_param(key, params[key], b, **kw)

    n = options["taxi_modes"]
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise DomainError(f"taxi_modes must be a whole number >= 1, found {n!r}",
                          quantity="taxi_modes")
    res = (model.modes(n) if modes is None else modes).truncate(n)
    # one memory layout of the mode shapes: the modal solver lays out a batch of one otherwise
    # than a larger batch (and a truncated result is a strided view), and einsum's summation
    # order follows the layout. The slow heave on the tires amplifies a last-bit change of the
    # modal coupling to about 1e-11 of the stress; in this layout a design's modal data are
    # bitwise the same in any batch
    basis = modal_basis(model, n, ModalResult(np.ascontiguousarray(res.omega),
                                              np.ascontiguousarray(res.shapes), res.labels,
                                              res.kinds))
    m1 = get("taxi.main_gear_weight", positive=True) / G0
    m2 = 0.5 * get("taxi.nose_gear_weight", positive=True) / G0
    if "taxi.airplane_weight" in params:
        half = 0.5 * get("taxi.airplane_weight", positive=True) / G0
    else:
        half = half_airplane_mass(model, params, options)
    sprung = half - m1 - m2
    if np.any(sprung <= 0):
        raise DomainError("the gear masses exceed half the airplane's mass",
                          quantity="taxi.main_gear_weight")
    pitch = 0.5 * get("taxi.pitch_inertia", positive=True) if "taxi.pitch_inertia" in params \
        else None
    profile = runway_from_problem(params, options)
    duration = get("taxi.duration", positive=True) if "taxi.duration" in params else None
    main = GearData(m1, params["taxi.main_tire_stiffness"], params["taxi.main_static_force"],
                    params["taxi.main_friction"])
    nose = GearData(m2, 0.5 * np.asarray(params["taxi.nose_tire_stiffness"], float),
                    0.5 * np.asarray(params["taxi.nose_static_force"], float),
                    0.5 * np.asarray(params["taxi.nose_friction"], float))
    out = taxi_response(
        airframe_mass=sprung, main=main, nose=nose, speed=params["taxi.speed"],
        gear_distance=params["taxi.gear_distance"], profile=profile,
        time_step=params["taxi.time_step"], duration=duration, omega=basis.omega,
        coupling=basis.coupling, gear_shape=basis.at_station(params["landing.gear_station"]),
        damping=params["taxi.damping"], pitch_inertia=pitch, stress=basis.stress, method=method,
        keep_stress=keep_stress)
    tip = None if out.modal is None else np.einsum("bn,bnk->bk", basis.tip, out.modal)
    return TaxiCase(result=out, tip_deflection=tip, profile=profile)


@register_analysis("taxiing", responses={"stress_taxi": "Pa", "taxi_tire_force": "N",
                                         "taxi_locked": "dimensionless"})
def taxi_analysis(ctx: AnalysisContext) -> dict[str, np.ndarray]:
    """Taxiing over the runway of ``[options].runway_profile``: maximum wing stress."""
    n = int(ctx.options["taxi_modes"])
    case = taxi_of_model(ctx.model, ctx.params, ctx.options, modes=ctx.modes(n),
                         keep_stress="taxiing" in ctx.keep)
    ctx.store["taxiing"] = case
    return {"stress_taxi": case.result.max_stress,
            "taxi_tire_force": case.result.max_tire_force[:, 0],
            "taxi_locked": case.result.locked}
