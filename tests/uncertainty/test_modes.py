"""The propagate() interface: modes, results, bad input."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats
from uncertainty_models import CANTILEVER_EXACT, cantilever
from uncertainty_models import cantilever_inputs as make_cantilever_inputs

from uncertainty import (
    MODES,
    Deterministic,
    FuzzyAlphaCut,
    FuzzyNumberError,
    InputError,
    Interval,
    ModelOutputError,
    MonteCarlo,
    TriangularFuzzy,
    UnknownNameError,
    propagate,
)


def test_deterministic_nominal_values():
    cantilever_inputs = make_cantilever_inputs()
    r = propagate(cantilever, cantilever_inputs, Deterministic())
    assert float(r["w"]) == pytest.approx(1000.0 / (3 * 200e9 * 1e-6), rel=1e-15)
    assert r.inputs["E"] == 200e9 and r.nfev == 1
    r = propagate(lambda d: {"y": d["a"] + d["b"]},
                  {"a": Interval(1.0, 3.0), "b": stats.lognorm(0.5, scale=1.0)},
                  Deterministic(nominal="median"))
    assert float(r["y"]) == pytest.approx(2.0 + 1.0)
    assert isinstance(propagate(cantilever, cantilever_inputs, "deterministic").values, dict)


def test_fuzzy_result_cuts_nested_and_frame():
    cantilever_inputs = make_cantilever_inputs()
    r = propagate(cantilever, cantilever_inputs, FuzzyAlphaCut(levels=5, method="vertex"))
    np.testing.assert_allclose(r.levels, [0, 0.25, 0.5, 0.75, 1])
    cuts = [r.cut(a)["w"] for a in r.levels]
    for outer, inner in zip(cuts, cuts[1:], strict=False):
        assert outer.contains(inner)
    df = r.to_frame()
    assert isinstance(df, pd.DataFrame) and len(df) == 5
    assert set(df.columns) >= {"alpha", "output", "lower", "upper", "kind", "nfev"}
    lo, hi = CANTILEVER_EXACT[0.5]
    row = df[df.alpha == 0.5].iloc[0]
    assert row.lower == pytest.approx(lo) and row.upper == pytest.approx(hi)
    mu = r.membership("w")
    assert mu.membership(float(mu.core.lo)) == 1.0
    assert mu.membership(lo) == pytest.approx(0.5)
    with pytest.raises(FuzzyNumberError, match="not computed"):
        r.cut(0.3)


def test_vector_outputs_through_every_mode():
    def model(d):
        x = d["x"]
        return {"v": np.stack([x, 2 * x], axis=1)}

    fz = propagate(model, {"x": TriangularFuzzy(1, 2, 3)}, FuzzyAlphaCut(levels=2, method="vertex"))
    c = fz.cut(0)["v"]
    assert c.shape == (2,)
    np.testing.assert_allclose(c.lo, [1, 2])
    np.testing.assert_allclose(c.hi, [3, 6])
    assert "v[1]" in set(fz.to_frame().output)
    mc = propagate(model, {"x": stats.uniform(0, 1)}, MonteCarlo(n=100, seed=0))
    assert "v[1]" in mc.samples.columns and mc.mean("v").estimate.shape == (2,)


def test_bad_input_is_reported_clearly():
    cantilever_inputs = make_cantilever_inputs()
    with pytest.raises(ModelOutputError, match="2 rows for output 'y' but was given 1"):
        propagate(lambda d: {"y": np.zeros(2)}, {"x": 1.0})
    with pytest.raises(ModelOutputError, match="dict"):
        propagate(lambda d: d["x"], {"x": 1.0})
    with pytest.raises(ModelOutputError, match="rows"):
        propagate(lambda d: {"y": np.zeros(7)}, {"x": TriangularFuzzy(0, 1, 2)},
                  FuzzyAlphaCut(levels=2, method="vertex"))
    with pytest.raises(FuzzyNumberError, match="alpha"):
        propagate(cantilever, cantilever_inputs, FuzzyAlphaCut(levels=[0, 1.5]))
    with pytest.raises(InputError, match="distribution"):
        propagate(cantilever, {**cantilever_inputs, "E": stats.norm(2e11, 1e10)},
                  FuzzyAlphaCut(levels=2))
    with pytest.raises(UnknownNameError, match="available: deterministic, fuzzy, montecarlo"):
        propagate(cantilever, cantilever_inputs, "bayes")
    with pytest.raises(InputError, match="mode must be"):
        propagate(cantilever, cantilever_inputs, 42)
    assert set(MODES) == {"deterministic", "montecarlo", "fuzzy"}
