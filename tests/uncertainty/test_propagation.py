"""Interval propagation methods against closed-form ranges."""

from __future__ import annotations

import numpy as np
import pytest
from uncertainty_models import (
    CANTILEVER_EXACT,
    bump,
    cantilever,
    sine_product,
    springs_exact,
    springs_gauss,
)
from uncertainty_models import cantilever_inputs as make_cantilever_inputs

from uncertainty import (
    BoundKind,
    FuzzyAlphaCut,
    InputError,
    Interval,
    PropagationError,
    UnknownNameError,
    available_methods,
    propagate,
    propagate_interval,
)

POINT_METHODS = ["vertex", "sensitivity", "transformation", "optimization", "auto"]


@pytest.mark.parametrize("method", POINT_METHODS + ["arithmetic"])
def test_cantilever_by_every_method(method):
    cantilever_inputs = make_cantilever_inputs()
    res = propagate(cantilever, cantilever_inputs, FuzzyAlphaCut(levels=[0, 0.5, 1], method=method))
    for a, (lo, hi) in CANTILEVER_EXACT.items():
        c = res.cut(a)["w"]
        assert float(c.lo) == pytest.approx(lo, rel=1e-9)
        assert float(c.hi) == pytest.approx(hi, rel=1e-9)
    assert res.nfev > 0
    # alpha = 1 equals the deterministic result
    det = propagate(cantilever, cantilever_inputs)
    assert float(res.cut(1.0)["w"].mid) == pytest.approx(float(det["w"]), rel=1e-12)
    if method == "arithmetic":
        assert res.kinds[0] is BoundKind.ENCLOSURE
        for a, (lo, hi) in CANTILEVER_EXACT.items():
            assert res.cut(a)["w"].contains(Interval(lo, hi))


def test_cantilever_by_sampling_is_an_inner_estimate():
    cantilever_inputs = make_cantilever_inputs()
    gaps = []
    for n in (50, 2000):
        res = propagate(cantilever, cantilever_inputs,
                        FuzzyAlphaCut(levels=[0, 0.5, 1], method="sampling", options={"n": n}))
        assert res.kinds[0] is BoundKind.INNER
        for a, (lo, hi) in CANTILEVER_EXACT.items():
            c = res.cut(a)["w"]
            # inside the exact range (the extrema sit in corners, which samples rarely hit)
            assert lo * (1 - 1e-12) <= float(c.lo) and float(c.hi) <= hi * (1 + 1e-12)
        c0 = res.cut(0)["w"]
        lo, hi = CANTILEVER_EXACT[0.0]
        gaps.append((hi - lo) - float(c0.hi - c0.lo))
        assert float(res.cut(1)["w"].lo) == pytest.approx(lo / 0.9 * 1.0 * 210 / 200, rel=1e-12)
    # more points, closer to the exact range
    assert gaps[1] < 0.5 * gaps[0]


@pytest.mark.parametrize("method", ["vertex", "optimization", "auto", "transformation"])
def test_two_springs_in_series_exact(method):
    k = Interval(0.9, 1.1)
    r = propagate_interval(springs_exact, {"k1": k, "k2": k}, method)
    # u1 = 1/k1 in [1/1.1, 1/0.9]; u2 = 1/k1 + 1/k2 in [2/1.1, 2/0.9]
    assert float(r["u1"].lo) == pytest.approx(0.909091, abs=1e-6)
    assert float(r["u1"].hi) == pytest.approx(1.111111, abs=1e-6)
    assert float(r["u2"].lo) == pytest.approx(1.818182, abs=1e-6)
    assert float(r["u2"].hi) == pytest.approx(2.222222, abs=1e-6)


def test_two_springs_naive_gaussian_elimination_is_wider():
    k = Interval(0.9, 1.1)
    naive = propagate_interval(springs_gauss, {"k1": k, "k2": k}, "arithmetic")
    exact_u2 = Interval(2 / 1.1, 2 / 0.9)
    assert naive.kind is BoundKind.ENCLOSURE
    assert naive["u2"].contains(exact_u2)
    # hand computation: a22' = [0.9, 1.1] - [0.81, 1.21] / [1.8, 2.2] = [0.2273, 0.7322],
    # u2 = 1 / a22' = [1.3659, 4.3864] -- more than seven times the exact width 0.404
    assert float(naive["u2"].lo) == pytest.approx(1 / (1.1 - 0.81 / 2.2), rel=1e-12)
    assert float(naive["u2"].hi) == pytest.approx(1 / (0.9 - 1.21 / 1.8), rel=1e-12)
    assert float(naive["u2"].width) > 7 * float(exact_u2.width)
    # the same model evaluated at points (vertex) gives the exact range
    v = propagate_interval(springs_gauss, {"k1": k, "k2": k}, "vertex")
    assert float(v["u2"].lo) == pytest.approx(2 / 1.1, rel=1e-12)
    assert float(v["u2"].hi) == pytest.approx(2 / 0.9, rel=1e-12)


def test_vertex_misses_interior_extremum_and_auto_finds_it():
    box = {"x": Interval(0.0, 1.0)}
    v = propagate_interval(bump, box, "vertex")
    assert float(v["y"].lo) == pytest.approx(0.09)  # corner value, exact minimum is 0
    a = propagate_interval(bump, box, "auto")
    assert float(a["y"].lo) == pytest.approx(0.0, abs=1e-10)
    assert float(a["y"].hi) == pytest.approx(0.49, rel=1e-12)
    assert a.kind is BoundKind.INNER and a.info["check_failed"]
    box2 = {"x1": Interval(0.0, 3.0), "x2": Interval(1.0, 2.0)}
    v2 = propagate_interval(sine_product, box2, "vertex")
    assert float(v2["y"].hi) == pytest.approx(2 * np.sin(3.0))  # 0.282, true maximum 2
    a2 = propagate_interval(sine_product, box2, "auto")
    assert float(a2["y"].hi) == pytest.approx(2.0, abs=1e-8)
    assert float(a2["y"].lo) == pytest.approx(0.0, abs=1e-12)


def test_auto_on_monotone_model_keeps_vertex_and_says_so():
    r = propagate_interval(cantilever, {"E": Interval(190e9, 210e9), "P": Interval(900, 1100),
                                        "L": 1.0, "I": 1e-6}, "auto")
    assert r.kind is BoundKind.EXACT_IF and not r.info["check_failed"]
    assert r.info["first"] == "vertex"


def test_sensitivity_check_flags_non_monotone():
    r = propagate_interval(bump, {"x": Interval(0.0, 1.0)}, "sensitivity")
    assert not r.success and r.kind is BoundKind.INNER
    assert "monotonicity check failed" in r.conditions


def test_transformation_general_catches_mixed_level_extremum():
    from uncertainty import TriangularFuzzy

    # f = (x1 - x2 + 0.25)^2 is 0 along x2 = x1 + 0.25, e.g. at (0, 0.25): x1 at the alpha-0
    # bound and x2 at the alpha-0.5 bound. The reduced form combines bounds of one level only
    # and finds 0.0625; the general form combines bounds of all levels >= alpha and finds 0.
    def f(d):
        return {"y": (d["x1"] - d["x2"] + 0.25) ** 2}

    x = TriangularFuzzy(0.0, 0.5, 1.0)
    inputs = {"x1": x, "x2": x}
    red = propagate(f, inputs, FuzzyAlphaCut(levels=3, method="transformation",
                                             options={"form": "reduced"}))
    gen = propagate(f, inputs, FuzzyAlphaCut(levels=3, method="transformation",
                                             options={"form": "general"}))
    assert float(red.cut(0)["y"].lo) == pytest.approx(0.0625)
    assert float(gen.cut(0)["y"].lo) == pytest.approx(0.0, abs=1e-15)
    assert float(gen.cut(0)["y"].hi) == pytest.approx(1.25**2)
    # cost: reduced 4 + 4 + 1 points; general one 5 x 5 grid (bounds 0, .25, .5, .75, 1)
    assert red.nfev == 9 and gen.nfev == 25


def test_optimization_records_optimizer_and_cost():
    r = propagate_interval(sine_product, {"x1": Interval(0.0, 3.0), "x2": Interval(1.0, 2.0)},
                           "optimization")
    assert float(r["y"].hi) == pytest.approx(2.0, abs=1e-8)
    assert r.nfev > 0 and r.info["optimizer"]
    assert all(("optim.minimize" in o) or ("L-BFGS-B" in o) for o in r.info["optimizer"])


def test_truncation_measured_against_exact_ranges():
    cantilever_inputs = make_cantilever_inputs()
    x = {"x": Interval(1.0, 2.0)}
    f = lambda d: {"y": d["x"] / (1 + d["x"])}  # noqa: E731 - exact [0.5, 0.6667]
    plain = propagate_interval(f, x, "arithmetic")
    trunc = propagate_interval(f, x, "arithmetic", truncation=1.0)
    assert trunc.kind is BoundKind.ESTIMATE
    exact = Interval(0.5, 2 / 3)
    assert plain["y"].contains(exact) and trunc["y"].contains(exact)
    assert float(trunc["y"].width) < float(plain["y"].width)
    # the product-form cantilever is left alone by truncation factor 1
    res = propagate(cantilever, cantilever_inputs,
                    FuzzyAlphaCut(levels=[0, 1], method="arithmetic", options={"truncation": 1.0}))
    lo, hi = CANTILEVER_EXACT[0.0]
    assert float(res.cut(0)["w"].lo) == pytest.approx(lo, rel=1e-9)


def test_registry_and_option_errors():
    assert set(available_methods()) >= {"arithmetic", "vertex", "sensitivity", "transformation",
                                        "optimization", "sampling", "auto"}
    with pytest.raises(UnknownNameError, match="available: arithmetic"):
        propagate_interval(bump, {"x": Interval(0, 1)}, "nonsense")
    with pytest.raises(InputError, match="unknown option"):
        propagate_interval(bump, {"x": Interval(0, 1)}, "vertex", n=3)


def test_arithmetic_rejects_models_that_need_floats():
    def needs_float(d):
        return {"y": np.array([float(np.asarray(d["x"])[0])])}

    with pytest.raises(PropagationError, match="interval arithmetic"):
        propagate_interval(needs_float, {"x": Interval(0, 1)}, "arithmetic")


@pytest.mark.parametrize("method", ["auto", "optimization"])
def test_fuzzy_non_monotone_every_level(method):
    from uncertainty import TriangularFuzzy

    # x = tri(0, 0.3, 1): cut(alpha) = [0.3 alpha, 1 - 0.7 alpha] always contains 0.3, so the
    # exact range of (x - 0.3)^2 is [0, max((lo - 0.3)^2, (hi - 0.3)^2)]
    res = propagate(bump, {"x": TriangularFuzzy(0.0, 0.3, 1.0)},
                    FuzzyAlphaCut(levels=5, method=method))
    for a in res.levels:
        lo, hi = 0.3 * a, 1 - 0.7 * a
        c = res.cut(a)["y"]
        assert float(c.lo) == pytest.approx(0.0, abs=1e-10)
        assert float(c.hi) == pytest.approx(max((lo - 0.3) ** 2, (hi - 0.3) ** 2), rel=1e-9)


def test_optimization_warm_start_across_levels_reaches_interior_max():
    from uncertainty import TriangularFuzzy

    inputs = {"x1": TriangularFuzzy(0.0, 1.5, 3.0), "x2": TriangularFuzzy(1.0, 1.5, 2.0)}
    res = propagate(sine_product, inputs, FuzzyAlphaCut(levels=4, method="optimization"))
    for a in res.levels:
        # x1 cut [1.5 a, 3 - 1.5 a] contains pi/2 below alpha 1 (at alpha 1 it is {1.5});
        # sin > 0 there, so the maximum takes x2 at its upper bound 2 - 0.5 a
        lo1, hi1 = 1.5 * a, 3 - 1.5 * a
        s_max = 1.0 if lo1 <= np.pi / 2 <= hi1 else max(np.sin(lo1), np.sin(hi1))
        assert float(res.cut(a)["y"].hi) == pytest.approx(s_max * (2 - 0.5 * a), rel=1e-8)
    assert all(r.success for r in res.results)


def test_sensitivity_with_vector_outputs_picks_vertices_per_element():
    def model(d):
        return {"v": np.stack([d["a"] - d["b"], d["a"] * d["b"]], axis=1)}

    r = propagate_interval(model, {"a": Interval(1.0, 2.0), "b": Interval(3.0, 5.0)},
                           "sensitivity")
    np.testing.assert_allclose(r["v"].lo, [1 - 5, 3])
    np.testing.assert_allclose(r["v"].hi, [2 - 3, 10])
    assert r.success and r.kind is BoundKind.EXACT_IF
    np.testing.assert_allclose(r.argmin["v"][0], [1.0, 5.0])


def test_truncation_can_lose_enclosure():
    # Measured (docs/uncertainty.md, truncation table): for u1 of the naively eliminated
    # springs, factor 1 cuts the result to [0.9126, 1.369], missing [0.9091, 0.9126) of the
    # exact [1/1.1, 1/0.9]; factor 2 keeps the enclosure.
    k = Interval(0.9, 1.1)
    exact = Interval(1 / 1.1, 1 / 0.9)
    t1 = propagate_interval(springs_gauss, {"k1": k, "k2": k}, "arithmetic", truncation=1.0)
    t2 = propagate_interval(springs_gauss, {"k1": k, "k2": k}, "arithmetic", truncation=2.0)
    assert not t1["u1"].contains(exact) and float(t1["u1"].lo) > float(exact.lo)
    assert t2["u1"].contains(exact)
    assert t1.kind is BoundKind.ESTIMATE


@pytest.mark.parametrize("method", sorted(set(POINT_METHODS) | {"sampling"}))
def test_reported_cost_is_the_number_of_model_evaluations(method):
    from uncertainty import Evaluator, TriangularFuzzy
    from uncertainty.modes import FuzzyAlphaCut as Mode

    calls = []

    def counting(d):
        calls.append(len(d["x1"]))
        return sine_product(d)

    inputs = {"x1": TriangularFuzzy(0.0, 1.0, 3.0), "x2": TriangularFuzzy(1.0, 1.5, 2.0)}
    res = propagate(counting, inputs, Mode(levels=3, method=method))
    assert res.nfev == sum(calls)
    assert all(r.nfev >= 0 for r in res.results)
    ev = Evaluator(sine_product, ["x1", "x2"])
    from uncertainty.propagation import Box, get_method

    box = Box(("x1", "x2"), np.array([0.0, 1.0]), np.array([3.0, 2.0]))
    out = get_method(method)(ev, [box])
    assert out[0].nfev == ev.nfev
