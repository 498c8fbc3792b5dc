"""KernelModel's ``options`` (overrides of the problem's ``[options]``) reach every kernel call.

Reference: ``fuzzywing.analyze`` called directly with the same options. The tip-deflection
reading ``leading_edge`` (docs/loads.md, "Readings of the tip deflection") adds the rigid pitch
of the tip chord, so it changes the tip deflection and nothing the test relies on otherwise.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import fuzzywing
from fuzzywing.study.model import KernelModel
from fuzzywing.study.parallel import Workers

OPTIONS = {"tip_deflection": "leading_edge"}


@pytest.mark.parametrize("split", [False, True])
def test_options_reach_the_single_call_and_the_batched_calls(example1, split):
    # split: the batch of two designs cut into two pieces run by an executor (Workers takes
    # any concurrent.futures.Executor; threads here, cheaper than processes)
    x = example1.design.x0[None, :] * np.array([[1.0, 1.0], [1.02, 0.99]])
    direct = fuzzywing.analyze(example1, x, options=OPTIONS)["tip_deflection"]
    default = fuzzywing.analyze(example1, x)["tip_deflection"]
    assert np.all(np.abs(direct - default) > 1e-6 * np.abs(default))  # the option matters

    with ThreadPoolExecutor(2) as pool:
        workers = Workers(pool, 2, min_piece=1) if split else None
        model = KernelModel(example1, options=OPTIONS, workers=workers)
        inputs = {"design.T": x[:, 0], "design.C": x[:, 1]}
        np.testing.assert_allclose(model(inputs)["tip_deflection"], direct, rtol=1e-12)
        (out,) = list(model.batches([inputs]))
        np.testing.assert_allclose(out["tip_deflection"], direct, rtol=1e-12)
    assert model.n_evaluations == 4


@pytest.mark.parametrize(("option", "value", "names"), [
    ("method", "newton", "sqp, penalty, slsqp"),
    ("ordering", "upper", "lower, midpoint, midpoint_radius"),
    ("sampler", "halton", "random, lhs, sobol"),
])
def test_a_bad_choice_lists_the_valid_ones(option, value, names):
    # the choices of StudyOptions' docstring, in its order, separated as a sentence lists them
    from fuzzywing.study import StudyOptions, StudyOptionsError

    with pytest.raises(StudyOptionsError) as info:
        StudyOptions(**{option: value})
    assert str(info.value) == f"option {option}={value!r} is not one of {names}"
