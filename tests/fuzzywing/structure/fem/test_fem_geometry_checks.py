"""The FE wing's planform and layout: exact geometry of simple outlines and every input check,
each with its whole message and the problem-file key it names."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fuzzywing.exceptions import DomainError, ProblemFileError
from fuzzywing.structure.fem import Layout, Planform, layout_from_problem
from fuzzywing.structure.fem.geometry import _unbatched


def _cranked():
    # leading edge kinked at y = 4 m; trailing edge straight: chords 10, 7, 2 m at y = 0, 4, 10
    return Planform([0.0, 4.0, 10.0], [0.0, 3.0, 8.0], [0.0, 10.0], [10.0, 10.0])


def test_planform_geometry_of_a_cranked_outline():
    pf = _cranked()
    assert pf.semispan == 10.0
    np.testing.assert_array_equal(pf.breakpoints, [0.0, 4.0, 10.0])
    np.testing.assert_allclose(pf.x_le(np.array([2.0, 4.0, 7.0])), [1.5, 3.0, 5.5], rtol=1e-15)
    np.testing.assert_allclose(pf.x_te(7.0), 10.0, rtol=1e-15)
    np.testing.assert_allclose(pf.chord(np.array([0.0, 4.0, 10.0])), [10.0, 7.0, 2.0],
                               rtol=1e-15)
    # two trapezoids: (10 + 7) / 2 * 4 + (7 + 2) / 2 * 6
    assert pf.area == pytest.approx(34.0 + 27.0, rel=1e-15)
    lay = Layout(pf, [0.0, 1.0], [0.0, 1.0], [0.0, 0.4, 1.0], 0.05)
    assert lay.n_regions == 2 and lay.thickness_ratio == 0.05  # the depth ratio by default
    np.testing.assert_allclose(lay.depth(np.array([0.0, 4.0])), [0.5, 0.35], rtol=1e-15)
    assert lay.engine_span_fraction == 0.3 and lay.engine_chord_fraction == 0.8
    assert lay.fuel_distribution == "area"
    assert Layout(pf, [0.0, 1.0], [0.0, 1.0], [0.0, 1.0], 0.05, thickness_ratio=0.03,
                  engine_span_fraction=0.0, engine_chord_fraction=1.0).thickness_ratio == 0.03
    # the tips may differ by rounding
    Planform([0.0, 10.0], [0.0, 5.0], [0.0, 10.0 * (1 + 1e-12)], [8.0, 8.0])


def _error(call):
    with pytest.raises(DomainError) as info:
        call()
    return str(info.value), info.value.quantity


def test_polyline_checks():
    assert _error(lambda: Planform([0.0], [0.0], [0.0, 1.0], [1.0, 1.0])) == (
        "leading_edge: expected matching lists of at least two y and x values, found 1 y and "
        "1 x", "leading_edge_y")
    assert _error(lambda: Planform([0.0, 1.0], [0.0, 0.0], [0.0, 1.0], [1.0, 1.0, 2.0])) == (
        "trailing_edge: expected matching lists of at least two y and x values, found 2 y and "
        "3 x", "trailing_edge_y")
    assert _error(lambda: Planform([[0.0, 1.0]], [[0.0, 0.0]], [0.0, 1.0], [1.0, 1.0]))[1] == \
        "leading_edge_y"
    assert _error(lambda: Planform([0.0, 1.0], [0.0, np.nan], [0.0, 1.0], [1.0, 1.0])) == (
        "leading_edge: non-finite coordinate", "leading_edge_x")
    assert _error(lambda: Planform([0.0, 1.0], [0.0, 0.0], [0.0, np.inf], [1.0, 1.0])) == (
        "trailing_edge: non-finite coordinate", "trailing_edge_x")
    assert _error(lambda: Planform([0.0, 6.0, 6.0, 10.0], [0.0, 1.0, 2.0, 3.0], [0.0, 10.0],
                                   [8.0, 8.0])) == (
        "self-intersecting planform: the leading_edge polyline must run from root to tip with "
        "strictly increasing y, but point 2 (y = 6 m) does not lie outboard of point 1 "
        "(y = 6 m)", "leading_edge_y")


def test_planform_checks():
    assert _error(lambda: Planform([1.0, 10.0], [0.0, 5.0], [0.0, 10.0], [8.0, 8.0])) == (
        "planform: both edges must start at the root, y = 0", "leading_edge_y")
    assert _error(lambda: Planform([0.0, 10.0], [0.0, 5.0], [0.5, 10.0], [8.0, 8.0])) == (
        "planform: both edges must start at the root, y = 0", "trailing_edge_y")
    assert _error(lambda: Planform([0.0, 10.0], [0.0, 5.0], [0.0, 9.0], [8.0, 8.0])) == (
        "planform: the leading edge ends at y = 10 m but the trailing edge at y = 9 m; both "
        "must end at the tip", "trailing_edge_y")
    assert _error(lambda: Planform([0.0, 10.0], [0.0, 9.0], [0.0, 10.0], [8.0, 8.0])) == (
        "self-intersecting planform: the trailing edge is not aft of the leading edge at "
        "y = 10 m (chord -1 m)", "leading_edge_x")
    # a tip of zero chord is refused too
    assert _error(lambda: Planform([0.0, 10.0], [0.0, 8.0], [0.0, 10.0], [8.0, 8.0]))[0] == (
        "self-intersecting planform: the trailing edge is not aft of the leading edge at "
        "y = 10 m (chord 0 m)")


@pytest.mark.parametrize("name,values,message", [
    ("spar_fractions", [0.5], "spar_fractions: expected a list of at least two finite "
                              "fractions, found [0.5]"),
    ("rib_fractions", [0.0, np.nan, 1.0], "rib_fractions: expected a list of at least two "
                                          "finite fractions, found [0.0, nan, 1.0]"),
    ("skin_region_fractions", [[0.0, 1.0]], "skin_region_fractions: expected a list of at "
                                            "least two finite fractions, found [[0.0, 1.0]]"),
    ("rib_fractions", [0.0, 0.5, 1.2], "rib_fractions: a rib outside the span: 1.2 is not "
                                       "within [0, 1] (fractions of the semispan)"),
    ("spar_fractions", [-0.1, 1.0], "spar_fractions: a station outside [0, 1]: -0.1 is not "
                                    "within [0, 1] (fractions of the local chord)"),
    ("skin_region_fractions", [0.0, 1.5], "skin_region_fractions: a station outside [0, 1]: "
                                          "1.5 is not within [0, 1] (fractions of the "
                                          "semispan)"),
    ("spar_fractions", [0.0, 0.6, 0.5, 1.0], "spar_fractions: fractions must be strictly "
                                             "increasing, found [0.0, 0.6, 0.5, 1.0]"),
    ("rib_fractions", [0.0, 0.5, 0.5, 1.0], "rib_fractions: fractions must be strictly "
                                            "increasing, found [0.0, 0.5, 0.5, 1.0]"),
    ("spar_fractions", [0.1, 1.0], "spar_fractions: must start at 0 and end at 1 (the "
                                   "structure covers the whole planform), found [0.1, 1.0]"),
    ("skin_region_fractions", [0.0, 0.9], "skin_region_fractions: must start at 0 and end at 1 "
                                          "(the structure covers the whole planform), found "
                                          "[0.0, 0.9]"),
])
def test_fraction_checks(name, values, message):
    args = {"spar_fractions": [0.0, 1.0], "rib_fractions": [0.0, 1.0],
            "skin_region_fractions": [0.0, 1.0]}
    args[name] = values
    assert _error(lambda: Layout(_cranked(), args["spar_fractions"], args["rib_fractions"],
                                 args["skin_region_fractions"], 0.05)) == (message, name)


@pytest.mark.parametrize("kwargs,message,quantity", [
    ({"depth_ratio": np.nan}, "depth_ratio: the structural depth must be positive, found nan",
     "depth_ratio"),
    ({"depth_ratio": 0.0}, "depth_ratio: the structural depth must be positive, found 0",
     "depth_ratio"),
    ({"engine_span_fraction": 1.5}, "engine_span_fraction: 1.5 is not within [0, 1]",
     "engine_span_fraction"),
    ({"engine_chord_fraction": -0.2}, "engine_chord_fraction: -0.2 is not within [0, 1]",
     "engine_chord_fraction"),
    ({"thickness_ratio": 0.0}, "thickness_ratio: the section thickness must be positive, "
                               "found 0", "thickness_ratio"),
    ({"thickness_ratio": np.inf}, "thickness_ratio: the section thickness must be positive, "
                                  "found inf", "thickness_ratio"),
    ({"fuel_distribution": "mass"}, "fuel_distribution: unknown 'mass'; available: area, "
                                    "volume", "fuel_distribution"),
])
def test_layout_checks(kwargs, message, quantity):
    args = {"depth_ratio": 0.05, **kwargs}
    depth = args.pop("depth_ratio")
    assert _error(lambda: Layout(_cranked(), [0.0, 1.0], [0.0, 1.0], [0.0, 1.0], depth,
                                 **args)) == (message, quantity)


def _replace(problem, **changes):
    params = dict(problem.params)
    for key, value in changes.items():
        params[f"geometry.{key}"] = dataclasses.replace(params[f"geometry.{key}"],
                                                        value=np.asarray(value, float))
    return dataclasses.replace(problem, params=params)


def test_layout_from_problem_overrides_and_errors(example2):
    base = layout_from_problem(example2)
    # a batched parameter that is the same in every sample overrides the file's value
    over = layout_from_problem(example2, {"geometry.depth_ratio": np.full(3, 0.03),
                                          "geometry.spar_fractions":
                                              np.tile(base.spar_fractions, (2, 1))})
    assert over.depth_ratio == 0.03
    np.testing.assert_array_equal(over.spar_fractions, base.spar_fractions)
    with pytest.raises(DomainError) as info:
        layout_from_problem(example2, {"geometry.depth_ratio": np.array([0.03, 0.04])})
    assert str(info.value) == ("geometry.depth_ratio: the finite-element geometry must be the "
                               "same for every sample of a batch, found [0.03, 0.04]")
    # a stated area that is not the outline's
    area = example2.value("geometry.planform_area")
    bad = _replace(example2, planform_area=2 * area)
    with pytest.raises(ProblemFileError) as info:
        layout_from_problem(bad)
    assert info.value.key == "geometry.planform_area"
    assert f"the stated planform area {2 * area:.6g} m^2 differs from the area of the edge " \
           f"polylines, {base.planform.area:.6g} m^2, by more than 0.5%" in str(info.value)
    # within the tolerance it is accepted
    layout_from_problem(_replace(example2, planform_area=area * (1 + 4e-3)))
    # a key missing from [geometry]
    params = {k: v for k, v in example2.params.items() if k != "geometry.rib_fractions"}
    with pytest.raises(ProblemFileError) as info:
        layout_from_problem(dataclasses.replace(example2, params=params))
    assert info.value.key == "geometry"
    assert str(info.value).endswith("missing key 'rib_fractions' of the finite-element geometry")
    # a layout error names the key of the problem file
    with pytest.raises(ProblemFileError) as info:
        layout_from_problem(_replace(example2, depth_ratio=-1.0))
    assert info.value.key == "geometry.depth_ratio"


def test_unbatched_values():
    assert _unbatched("geometry.depth_ratio", np.array([0.02, 0.02]), scalar=True) == 0.02
    with pytest.raises(DomainError) as info:
        _unbatched("geometry.depth_ratio", np.array([]), scalar=True)
    assert info.value.quantity == "geometry.depth_ratio"
    rows = np.array([[0.0, 0.5, 1.0], [0.0, 0.5, 1.0]])
    np.testing.assert_array_equal(_unbatched("geometry.rib_fractions", rows, scalar=False),
                                  [0.0, 0.5, 1.0])
    rows[1, 1] = 0.4
    with pytest.raises(DomainError) as info:
        _unbatched("geometry.rib_fractions", rows, scalar=False)
    assert str(info.value) == ("geometry.rib_fractions: the finite-element geometry must be the "
                               "same for every sample of a batch")
    assert info.value.quantity == "geometry.rib_fractions"
    one = np.array([0.0, 1.0])
    np.testing.assert_array_equal(_unbatched("geometry.spar_fractions", one, scalar=False), one)
