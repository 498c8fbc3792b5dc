"""Analyses over a :class:`~fuzzywing.structure.base.StructuralModel`.

Static aeroelastic trim (:mod:`.trim`), natural modes (:mod:`.modal`), flutter (:mod:`.flutter`)
and the dynamic load cases register themselves in :mod:`.registry`, which the kernel runs.
"""

from fuzzywing.analysis.registry import (
    ANALYSES,
    Analysis,
    AnalysisContext,
    analysis_order,
    load_builtin,
    register_analysis,
)

__all__ = [
    "ANALYSES",
    "Analysis",
    "AnalysisContext",
    "analysis_order",
    "load_builtin",
    "register_analysis",
]
