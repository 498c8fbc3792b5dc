"""The deterministic study's inputs: its start design ``x0`` and its parameter values ``params``.

Reference values come from the kernel itself (``fuzzywing.analyze``), called directly with the
same design and parameters: the study's first history row is its start design, and its reported
optimum is analysed with the study's data (optimize_deterministic's docstring). The study runs
inside the test (no shared fixture), two iterations.
"""

from __future__ import annotations

import numpy as np
import pytest

import fuzzywing
from fuzzywing.study import StudyOptions, optimize_deterministic


def test_a_start_design_and_parameters_reach_every_analysis(example1):
    # a start design off the initial one and a denser atmosphere than the file's nominal
    x0 = example1.design.x0 * np.array([1.05, 0.97])
    params = {"flight.density": 1.1 * example1.nominal()["flight.density"]}
    res = optimize_deterministic(example1, StudyOptions(maxiter=2, progress=False), x0=x0,
                                 params=params)

    start = fuzzywing.analyze(example1, x0, params)
    nominal = fuzzywing.analyze(example1, x0)
    # the parameters matter at this design (else the test could not tell them apart)
    assert abs(float(start["flutter_mach"][0]) - float(nominal["flutter_mach"][0])) > 1e-3
    # the history starts at x0, analysed with the given parameters
    assert res.history["flutter_mach"].iloc[0] == pytest.approx(
        float(start["flutter_mach"][0]), rel=1e-12)
    # the optimum too; the last history row is the optimum's
    at_opt = fuzzywing.analyze(example1, res.x, params)
    assert res.objective == pytest.approx(float(at_opt["flutter_mach"][0]), rel=1e-12)
    assert res.history["flutter_mach"].iloc[-1] == pytest.approx(res.objective, rel=1e-9)
    for name, g in res.constraints.items():
        assert g == pytest.approx(float(at_opt.constraints[name][0]), rel=1e-12, abs=1e-15)
    # StudyResult: success, status, message ... "From the optimizer"; the summary is JSON
    assert isinstance(res.message, str) and res.message
    assert res.summary()["message"] == res.message
