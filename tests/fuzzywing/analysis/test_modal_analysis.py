"""Modal analysis entry: the constrained frequencies are the model's lowest modes."""

from __future__ import annotations

import numpy as np

import fuzzywing as fw
from fuzzywing.analysis.modal import constrained_frequency_count, modal_analysis
from fuzzywing.analysis.registry import ANALYSES, AnalysisContext, load_builtin
from fuzzywing.structure import build_model


def test_frequency_count_from_limits():
    keys = ["limits.frequency_1_lower", "limits.frequency_2_upper", "limits.tip_deflection"]
    assert constrained_frequency_count(keys) == 2
    assert constrained_frequency_count(["limits.frequency_3_upper"]) == 3
    assert constrained_frequency_count(["limits.stress_gust"]) == 0


def test_modal_entry_matches_model_modes():
    load_builtin()
    assert "modal" in ANALYSES and "flutter" in ANALYSES and "trim" in ANALYSES
    assert ANALYSES["flutter"].requires == ("modal",)
    problem = fw.load_problem("example1")
    x = np.array([[1.6, 18.75], [1.2, 15.0]]) * 0.3048
    params = {k: np.full(2, float(v.value)) for k, v in problem.params.items()}
    model = build_model(problem, x, params)
    ctx = AnalysisContext(problem, model, x, params, problem.options)
    out = modal_analysis(ctx)
    assert out["frequencies"].shape == (2, 2)
    np.testing.assert_allclose(out["frequencies"], model.modes(2).omega)
    # the context computes the modes once for the largest request and truncates
    assert ctx.modes(4).n_modes == 4 and ctx.modes(2).n_modes == 2
