"""The ``flutter`` analysis of the kernel: the system of a context and its search."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from fuzzywing.analysis.flutter.search import find_flutter
from fuzzywing.analysis.flutter.system import AeroelasticSystem
from fuzzywing.analysis.registry import AnalysisContext, register_analysis
from fuzzywing.exceptions import DomainError

__all__ = ["flutter_analysis", "flutter_search_options", "flutter_system"]


def flutter_system(ctx: AnalysisContext) -> AeroelasticSystem:
    """The aeroelastic system of the context's designs at the flight altitude.

    Modes ``[options].flutter_modes``, piston theory of order ``piston_order`` and modal
    damping ratio ``flutter_damping``.
    """
    opts = ctx.options
    n = opts["flutter_modes"]
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= ctx.model.n_dof:
        raise DomainError(f"flutter_modes must be a whole number from 1 to the model's "
                          f"{ctx.model.n_dof} degrees of freedom, found {n!r}",
                          quantity="flutter_modes")
    air = ctx.air()
    return AeroelasticSystem.from_model(ctx.model, ctx.modes(n),
                                        air.density, air.speed_of_sound,
                                        order=int(opts["piston_order"]), gamma=air.gamma,
                                        damping_ratio=float(opts["flutter_damping"]))


def flutter_search_options(options: Mapping[str, Any]) -> dict[str, Any]:
    """Keyword arguments of :func:`find_flutter` from a problem's ``[options]``."""
    return {"mach_min": float(options["flutter_mach_min"]),
            "mach_max": float(options["flutter_mach_max"]),
            "mach_step": float(options["flutter_mach_step"]),
            "method": str(options["flutter_method"])}


@register_analysis("flutter", requires=("modal",),
                   responses={"flutter_mach": "dimensionless", "flutter_frequency": "rad/s",
                              "flutter_found": "dimensionless",
                              "flutter_status": "dimensionless",
                              "flutter_modes": "dimensionless"})


def flutter_analysis(ctx: AnalysisContext) -> dict[str, np.ndarray]:
    """Flutter Mach number at the flight altitude of ``[flight]``.

    ``flutter_mach`` is NaN where the search found no loss of stability inside its range
    (``flutter_status``: :data:`STABLE_TO_LIMIT` or :data:`UNSTABLE_AT_START`).
    """
    system = flutter_system(ctx)
    res = find_flutter(system, **flutter_search_options(ctx.options))
    ctx.store["flutter"] = res
    return {"flutter_mach": res.mach, "flutter_frequency": res.frequency,
            "flutter_found": res.found, "flutter_status": res.status,
            "flutter_modes": res.modes}
