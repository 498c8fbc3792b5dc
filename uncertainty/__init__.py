"""uncertainty: intervals, fuzzy numbers, Monte Carlo and propagation of uncertain inputs.

The package knows nothing of wings. Its parts:

* :class:`Interval`: rigorous, outward-rounded, numpy-vectorized interval arithmetic.
* :class:`TriangularFuzzy`, :class:`TrapezoidalFuzzy`, :class:`PiecewiseLinearFuzzy`: fuzzy
  numbers with alpha-cuts and membership.
* :func:`propagate_interval` and the method registry of :mod:`uncertainty.propagation`
  ("arithmetic", "vertex", "sensitivity", "transformation", "optimization", "sampling", "auto").
* :func:`propagate` with the modes :class:`Deterministic`, :class:`MonteCarlo` and
  :class:`FuzzyAlphaCut`; the sample stream of a Monte Carlo run (:func:`draw_uniforms`,
  common random numbers by seed) and binomial confidence intervals
  (:func:`wilson_interval`, :func:`clopper_pearson_interval`).
"""

from .exceptions import (
    FuzzyNumberError,
    InputError,
    IntervalDomainError,
    IntervalError,
    ModelOutputError,
    PropagationError,
    UncertaintyError,
    UnknownNameError,
)
from .executors import SubmittedTasks, process_pool, run_tasks, submit_tasks
from .fuzzy import FuzzyNumber, PiecewiseLinearFuzzy, TrapezoidalFuzzy, TriangularFuzzy
from .interval import Interval, as_interval
from .model import Evaluator
from .modes import (
    MODES,
    Deterministic,
    DeterministicResult,
    FuzzyAlphaCut,
    FuzzyResult,
    MonteCarlo,
    propagate,
)
from .montecarlo import (
    SAMPLERS,
    Estimate,
    MonteCarloResult,
    ProbabilityEstimate,
    clopper_pearson_interval,
    draw_samples,
    draw_uniforms,
    wilson_interval,
)
from .propagation import (
    BoundKind,
    Box,
    IntervalResult,
    available_methods,
    get_method,
    propagate_interval,
    register_method,
)

__all__ = [
    "MODES",
    "SAMPLERS",
    "BoundKind",
    "Box",
    "Deterministic",
    "DeterministicResult",
    "Estimate",
    "Evaluator",
    "FuzzyAlphaCut",
    "FuzzyNumber",
    "FuzzyNumberError",
    "FuzzyResult",
    "InputError",
    "Interval",
    "IntervalDomainError",
    "IntervalError",
    "IntervalResult",
    "ModelOutputError",
    "MonteCarlo",
    "MonteCarloResult",
    "PiecewiseLinearFuzzy",
    "ProbabilityEstimate",
    "PropagationError",
    "SubmittedTasks",
    "TrapezoidalFuzzy",
    "TriangularFuzzy",
    "UncertaintyError",
    "UnknownNameError",
    "as_interval",
    "available_methods",
    "clopper_pearson_interval",
    "draw_samples",
    "draw_uniforms",
    "get_method",
    "process_pool",
    "propagate",
    "propagate_interval",
    "register_method",
    "run_tasks",
    "submit_tasks",
    "wilson_interval",
]
