"""Studies: the kernel, an uncertainty treatment and an optimizer, combined.

* :func:`optimize_deterministic`: nominal data.
* :func:`optimize_interval`: the worst case over the alpha-cut box of the fuzzy data.
* :func:`optimize_probabilistic`: a statistic of the flutter Mach number under chance
  constraints, by Monte Carlo with common random numbers.
* :func:`run_sweep`: the interval study at several alpha levels (fuzzy optima), resumable.
"""

from fuzzywing.study.deterministic import optimize_deterministic
from fuzzywing.study.options import StudyOptions, StudyOptionsError
from fuzzywing.study.result import StudyResult

__all__ = ["StudyOptions", "StudyOptionsError", "StudyResult", "optimize_deterministic"]
