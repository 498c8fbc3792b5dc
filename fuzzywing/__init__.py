"""fuzzywing: supersonic wing flutter optimization with uncertain data.

The wing-analysis kernel (beam and finite-element wings, piston-theory aerodynamics, trim,
modes, flutter, dynamic loads), problem files with units, and studies that combine the kernel
with the :mod:`uncertainty` modes and the :mod:`optim` optimizers.
"""

from fuzzywing._version import __version__
from fuzzywing.exceptions import DomainError, FuzzyWingError, ProblemFileError, UnknownNameError
from fuzzywing.kernel import Response, analyze
from fuzzywing.problem import Problem, builtin_problems, load_problem

__all__ = [
    "DomainError",
    "FuzzyWingError",
    "Problem",
    "ProblemFileError",
    "Response",
    "UnknownNameError",
    "__version__",
    "analyze",
    "builtin_problems",
    "load_problem",
]
