"""Planform, layout, mesh and FE-wing paths that the other FE tests leave unchecked.

The stored outline's arrays and its checks (relative tip tolerance, the first crossing or fold
named), geometry values away from the layout's defaults, the planform stretches and the file
and key in their messages, a problem without a fuel or engine mass or Poisson's ratio or with
a shear modulus, the webs' end nodes and lengths, the aerodynamic points' area and first moments, the
heave and twist shares of rigid fields, the default level and sample, and the names in the
input checks. References are hand computations on boxes and trapezoids (shoelace and
trapezoid areas, counts and lengths of the grid), the parallel-axis theorem and the linear
scaling of the stiffness with Young's modulus.

Every model is built here from its own fresh layout, so that no cached assembly of another test
stands in for what is checked.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from test_fem_geometry_checks import _replace as _with_values

from fuzzywing.exceptions import DomainError, ProblemFileError
from fuzzywing.structure.fem import FEWing, Layout, Planform, layout_from_problem
from fuzzywing.structure.fem.mesh import DOF_W, DOF_WMID, generate_mesh
from fuzzywing.structure.fem.wing import build
from fuzzywing.units import G0

X = [2e-3, 3e-3, 1e-4]  # skin, web thickness [m], bar area [m^2]


def _box(semispan: float = 12.0, chord: float = 2.0) -> Layout:
    """A rectangular box, leading edge at x = 0: three spars, five ribs, one skin region."""
    pf = Planform([0.0, semispan], [0.0, 0.0], [0.0, semispan], [chord, chord])
    return Layout(pf, [0.0, 0.5, 1.0], np.linspace(0.0, 1.0, 5), [0.0, 1.0], 0.1)


def test_planform_stores_float_arrays_of_any_input_sequence():
    """The outline keeps its validated polylines as float arrays, whatever sequence came in.

    Integer tuples in; every stored polyline must be a float64 array with the input's values:
    the stretch of ``layout_from_problem`` and the mesh multiply and interpolate them, and a
    stored tuple would be repeated, not scaled, by ``2 * pf.le_y``.
    """
    pf = Planform((0, 5, 10), (0, 2, 5), (0, 10), (8, 8))
    for name, values in (("le_y", [0, 5, 10]), ("le_x", [0, 2, 5]), ("te_y", [0, 10]),
                         ("te_x", [8, 8])):
        arr = getattr(pf, name)
        assert isinstance(arr, np.ndarray) and arr.dtype == np.float64, name
        np.testing.assert_array_equal(arr, values)
    # a stretched copy of the stations is the stations stretched (a tuple would be doubled)
    np.testing.assert_array_equal(2 * pf.le_y, [0.0, 10.0, 20.0])
    # chords by hand from the vertices: 8 - 0 at the root, 8 - 2 at y = 5, 8 - 5 at the tip;
    # area: two trapezoids, (8 + 6) / 2 * 5 + (6 + 3) / 2 * 5 = 57.5 m^2
    np.testing.assert_allclose(pf.chord(np.array([0.0, 5.0, 10.0])), [8.0, 6.0, 3.0],
                               rtol=1e-15)
    assert pf.area == pytest.approx(57.5, rel=1e-15)


def test_layout_from_problem_carries_the_engine_point_and_section(example2):
    """Engine point and section thickness stated away from the layout's defaults reach it.

    Example 2 states the defaults (0.3, 0.8), so a key that is dropped on the way would go
    unseen there; values of the problem file and overrides in ``params`` must both arrive, or
    the engine mass would sit at the wrong station and the aerodynamic slope would use the
    wrong thickness.
    """
    lay = layout_from_problem(_with_values(example2, engine_span_fraction=0.45,
                                           engine_chord_fraction=0.6, thickness_ratio=0.021))
    assert (lay.engine_span_fraction, lay.engine_chord_fraction, lay.thickness_ratio) == (
        0.45, 0.6, 0.021)
    over = layout_from_problem(example2, {"geometry.engine_span_fraction": np.full(2, 0.55),
                                          "geometry.engine_chord_fraction": 0.35,
                                          "geometry.thickness_ratio": 0.025})
    assert (over.engine_span_fraction, over.engine_chord_fraction, over.thickness_ratio) == (
        0.55, 0.35, 0.025)


@pytest.mark.parametrize("absent", ["masses.fuel", "masses.engines"])
def test_build_without_a_fuel_or_engine_mass(example2, absent):
    """A problem that states no fuel (engine) mass builds a wing without it.

    The reference is the documented rule: half of each stated weight per half wing,
    ``W / g0 / 2``, and nothing for the mass that is absent. A missing default would fail to
    build the wing at all.
    """
    params = {k: v for k, v in example2.params.items() if k != absent}
    problem = dataclasses.replace(example2, params=params)
    half = {k: (0.0 if k == absent else example2.value(k) / G0 / 2.0)
            for k in ("masses.fuel", "masses.engines")}
    wing = build(problem, example2.design.x0[None], problem.nominal())
    np.testing.assert_allclose(wing.attached_mass, [sum(half.values())], rtol=1e-15)
    # the fuel and engine columns of the mass scales follow the design's
    nx = len(example2.design.names)
    assert wing._ms[0, nx] == pytest.approx(half["masses.fuel"], rel=1e-15)
    assert wing._ms[0, nx + 1] == pytest.approx(half["masses.engines"], rel=1e-15)


def _rigid_field(wing: FEWing, w_of_x) -> np.ndarray:
    """Free-DOF vector (n_dof,) with ``w = w_of_x(x)`` at every web node, top and mid-plane."""
    m = wing.mesh
    q = np.zeros(wing.n_dof)
    top = m.dof_kind == DOF_W
    mid = m.dof_kind == DOF_WMID
    q[top] = w_of_x(m.x[m.dof_node[top]])
    q[mid] = w_of_x(m.x[m.top_of_mid[m.dof_node[mid]]])
    return q


def test_mode_shares_of_rigid_heave_and_pitch():
    """Heave and twist shares of rigid fields, sample by sample.

    On every streamwise strip a rigid translation is all heave and a rigid rotation about the
    strip's mass centroid all twist. The box without an engine is mirror-symmetric about
    mid-chord (its diagonals alternate, its fuel is uniform per area), so every strip's centroid
    is at x = c / 2 = 1 m and pitch about that line is pure twist. With the engine at 80 % of
    the chord the centroid moves aft and the same pitch field has some heave, but a field
    linear in x on each strip is still exactly heave plus twist (parallel-axis theorem): the
    shares sum to 1. A solver that mixed the samples, or lost one of the two shares, fails.
    """
    wing = FEWing(_box(), [X, X], 70e9, 2700.0, 0.3, np.array([0.0, 5000.0]), 400.0,
                  subdivisions=(1, 1))
    heave = _rigid_field(wing, lambda x: np.ones_like(x))
    pitch = _rigid_field(wing, lambda x: x - 1.0)
    # the interior bay nodes are interpolated linearly in the chord fraction: they follow
    # (off the clamped root row, whose strip does not move and adds nothing to either share)
    off_root = wing.mesh.y > 0.0
    w_top = wing.mesh.w_rows() @ pitch
    np.testing.assert_allclose(w_top[off_root], wing.mesh.x[off_root] - 1.0, atol=1e-14)
    shapes = np.broadcast_to(np.stack([heave, pitch], axis=1), (2, wing.n_dof, 2))
    s = wing.mode_shares(shapes)
    assert s.heave.shape == s.twist.shape == (2, 2)
    np.testing.assert_allclose(s.heave[:, 0], 1.0, rtol=1e-13)
    np.testing.assert_allclose(s.twist[:, 0], 0.0, atol=1e-13)
    # sample 0: symmetric, pure twist
    assert s.heave[0, 1] == pytest.approx(0.0, abs=1e-12)
    assert s.twist[0, 1] == pytest.approx(1.0, rel=1e-12)
    # sample 1: the engine's offset gives a heave part; still heave + twist = 1
    assert s.heave[1, 1] > 1e-3
    assert s.heave[1, 1] + s.twist[1, 1] == pytest.approx(1.0, rel=1e-12)


def test_build_reads_shear_modulus_and_defaults_poissons_ratio(example2):
    """A stated web shear modulus is used; a missing Poisson's ratio is the documented 0.3.

    The webs' shear stiffness scales with ``G``: a stated value (here 26 GPa, not the isotropic
    ``E / (2 (1 + nu))`` of Example 2's aluminium, 26.5 GPa) must not be replaced by the
    isotropic one. Without ``material.poissons_ratio`` the cover is plane stress with
    ``nu = 0.3`` and the isotropic ``G = E / 2.6``.
    """
    E = example2.value("material.youngs_modulus")
    params = dict(example2.params)
    params["material.shear_modulus"] = dataclasses.replace(
        params["material.youngs_modulus"], key="material.shear_modulus", value=26e9)
    stated = dataclasses.replace(example2, params=params)
    wing = build(stated, example2.design.x0[None], stated.nominal())
    np.testing.assert_array_equal(wing.G, [26e9])
    params = {k: v for k, v in example2.params.items() if k != "material.poissons_ratio"}
    bare = dataclasses.replace(example2, params=params)
    wing = build(bare, example2.design.x0[None], bare.nominal())
    np.testing.assert_array_equal(wing.nu, [0.3])
    np.testing.assert_allclose(wing.G, [E / 2.6], rtol=1e-15)


def _shoelace(problem) -> float:
    """Half-wing area [m^2] of the outline's polygon by the shoelace formula.

    The polygon runs along the leading edge from root to tip, then back along the trailing
    edge from tip to root (a second computation, sharing nothing with the trapezoidal
    integral of the chord that ``Planform.area`` uses).
    """
    p = problem.params
    ys = np.r_[p["geometry.leading_edge_y"].value, p["geometry.trailing_edge_y"].value[::-1]]
    xs = np.r_[p["geometry.leading_edge_x"].value, p["geometry.trailing_edge_x"].value[::-1]]
    return 0.5 * abs(float(np.sum(xs * np.roll(ys, -1) - np.roll(xs, -1) * ys)))


def test_planform_stretches_and_their_messages(example2):
    """The stretch keys: the area by the product of the scales, errors with file and key.

    ``span_scale`` alone keeps the area (the chord scales by its inverse) and stretches the
    semispan; ``span_scale = 2`` with ``chord_scale = 0.75`` scales the area by 1.5 (not by
    their quotient, 2.67), which no longer
    matches the stated one: the message must say why (the stretch), since the stated value
    itself is right. Invalid scales name the file and the key.
    """
    area = _shoelace(example2)
    assert area == pytest.approx(example2.value("geometry.planform_area"), rel=5e-3)
    b = example2.params["geometry.leading_edge_y"].value[-1]
    lay = layout_from_problem(example2, {"geometry.span_scale": 1.25})
    assert lay.planform.semispan == pytest.approx(1.25 * b, rel=1e-15)
    assert lay.planform.area == pytest.approx(area, rel=1e-12)
    problem = dataclasses.replace(example2, source="wing.toml")
    with pytest.raises(ProblemFileError) as info:
        layout_from_problem(problem, {"geometry.span_scale": 2.0,
                                      "geometry.chord_scale": 0.75})
    stated = example2.value("geometry.planform_area")
    assert str(info.value) == (
        f"wing.toml [geometry.planform_area]: the stated planform area {stated:.6g} m^2 "
        f"differs from the area of the edge polylines (stretched by span_scale = 2 and "
        f"chord_scale = 0.75: the area scales by their product, 1.5; chord_scale = 1 / "
        f"span_scale, its default, keeps it), {1.5 * area:.6g} m^2, by more than 0.5%")
    assert info.value.path == "wing.toml"
    # a zero stretch is refused under its own key (not later as a degenerate outline)
    for key, value in (("span_scale", -1.0), ("chord_scale", np.inf), ("span_scale", 0.0),
                       ("chord_scale", 0.0)):
        with pytest.raises(ProblemFileError) as info:
            layout_from_problem(problem, {f"geometry.{key}": value})
        assert str(info.value) == (f"wing.toml [geometry.{key}]: {key}: the planform stretch "
                                   f"must be positive and finite, found {value:g}")
        assert (info.value.path, info.value.key) == ("wing.toml", f"geometry.{key}")
    # a missing key and an invalid layout value name the file too
    params = {k: v for k, v in problem.params.items() if k != "geometry.spar_fractions"}
    with pytest.raises(ProblemFileError) as info:
        layout_from_problem(dataclasses.replace(problem, params=params))
    assert str(info.value) == ("wing.toml [geometry]: missing key 'spar_fractions' of the "
                               "finite-element geometry")
    assert info.value.path == "wing.toml"
    with pytest.raises(ProblemFileError) as info:
        layout_from_problem(problem, {"geometry.depth_ratio": -0.5})
    assert str(info.value) == ("wing.toml [geometry.depth_ratio]: depth_ratio: the structural "
                               "depth must be positive, found -0.5")
    assert info.value.path == "wing.toml"


@pytest.mark.parametrize("spars,subdivisions,n_col,spar_col", [
    ([0.0, 0.5, 1.0], (2, 2), 5, (0, 2, 4)),
    ([0.0, 0.3, 0.6, 1.0], (2, 1), 4, (0, 1, 2, 3)),
    ([0.0, 1.0], (2, 5), 6, (0, 5)),
])
def test_webs_join_neighbours_along_spars_and_ribs(spars, subdivisions, n_col, spar_col):
    """Every shear panel joins two neighbouring grid nodes of one spar or one rib.

    The box (semispan 12 m, chord 2 m, ribs every quarter of the span) with two parts per rib
    bay has 9 span rows, node ``n_col k + l`` at span row ``k``, chord column ``l``, at
    ``y = 1.5 k`` m. Spar webs: one per spar and rib-bay part, ``(k, l)-(k + 1, l)`` for the
    spar columns ``l``; rib webs: one per rib and chord part, ``(k, l)-(k, l + 1)`` for
    ``k`` in 0, 2, 4, 6, 8. The spar webs are then ``n_spars x 12`` m long together, the rib
    webs 5 x 2 m, and the posts stand for half of each adjacent web: their strips add up to
    all the web. Webs joining the wrong nodes would put shear panels across bays and move
    the wing's shear centre. (An odd number of chord parts, the second and third cases, is needed
    to see rib webs paired across rows or across a row.)
    """
    pf = Planform([0.0, 12.0], [0.0, 0.0], [0.0, 12.0], [2.0, 2.0])
    layout = Layout(pf, spars, np.linspace(0.0, 1.0, 5), [0.0, 1.0], 0.1)
    mesh = generate_mesh(layout, subdivisions=subdivisions)
    assert mesh.x.size == 9 * n_col
    np.testing.assert_allclose(mesh.y, np.repeat(1.5 * np.arange(9), n_col), rtol=1e-15)
    spar = {(n_col * k + l, n_col * (k + 1) + l) for l in spar_col for k in range(8)}  # noqa: E741
    rib = {(n_col * k + l, n_col * k + l + 1) for k in (0, 2, 4, 6, 8)
           for l in range(n_col - 1)}  # noqa: E741
    # the grid rows of the ribs and columns of the spars, as the mesh records them
    np.testing.assert_array_equal(mesh.rib_rows, [0, 2, 4, 6, 8])
    np.testing.assert_array_equal(mesh.spar_cols, spar_col)
    webs = mesh.webs
    assert {tuple(sorted(w)) for w in webs[mesh.web_is_spar].tolist()} == spar
    assert {tuple(sorted(w)) for w in webs[~mesh.web_is_spar].tolist()} == rib
    assert len(webs) == len(spar) + len(rib) == len({tuple(sorted(w)) for w in webs.tolist()})
    xy = np.stack([mesh.x, mesh.y])
    length = np.hypot(*(xy[:, webs[:, 1]] - xy[:, webs[:, 0]]))
    assert length[mesh.web_is_spar].sum() == pytest.approx(12.0 * len(spars), rel=1e-14)
    assert length[~mesh.web_is_spar].sum() == pytest.approx(10.0, rel=1e-14)
    assert mesh.post_web_length.sum() == pytest.approx(12.0 * len(spars) + 10.0, rel=1e-14)


def test_planform_checks_are_relative_and_name_the_first_crossing():
    """The tip tolerance is relative only; a crossing outline is reported where it crosses.

    A 1 mm model wing whose edges end 5e-9 m apart (5e-6 of the span, far beyond rounding)
    must be refused: an absolute allowance of 1e-8 m would accept it. With chords 8, 0.5 and
    -1 m at y = 0, 5 and 10 m (leading edge x = 0, 7.5, 9 m against a straight trailing edge
    at 8 m) the outline crosses between 5 and 10 m: the message names y = 10 m, the first
    station of non-positive chord, not the first of a small one.
    """
    with pytest.raises(DomainError) as info:
        Planform([0.0, 1e-3], [0.0, 0.0], [0.0, 1e-3 + 5e-9], [2e-4, 2e-4])
    assert info.value.quantity == "trailing_edge_y"
    assert str(info.value).startswith("planform: the leading edge ends at y = 0.001 m")
    with pytest.raises(DomainError) as info:
        Planform([0.0, 5.0, 10.0], [0.0, 7.5, 9.0], [0.0, 10.0], [8.0, 8.0])
    assert str(info.value) == ("self-intersecting planform: the trailing edge is not aft of the "
                               "leading edge at y = 10 m (chord -1 m)")


def test_wing_surface_and_mass_input_names():
    """The aerodynamic points cover the planform; mass-input errors name their key.

    The cover triangles tile the 12 m x 2 m box: their areas add up to 24 m^2 and their
    area-weighted centroids to the rectangle's centroid (1 m, 6 m) -- the first moments
    24 m^2 x 1 m and 24 m^2 x 6 m. Points at the wrong span stations would put the lift at the
    wrong arm. A wrongly shaped engine or fuel mass, Poisson's ratio or shear modulus is
    reported under its problem-file key.
    """
    wing = FEWing(_box(), X, 70e9, 2700.0, 0.3, 100.0, 300.0, subdivisions=(1, 2))
    # one part per rib bay, two per spar bay: 5 x 5 grid, 4 x 4 cells, two triangles each
    assert (wing.mesh.eta.size, wing.mesh.xi.size) == (5, 5)
    s = wing.surface
    assert s.n_points == 32
    a = s.area[0]
    assert a.sum() == pytest.approx(24.0, rel=1e-13)
    assert (a * s.x[0]).sum() == pytest.approx(24.0, rel=1e-13)
    assert (a * s.y[0]).sum() == pytest.approx(144.0, rel=1e-13)
    assert s.y.shape == (1, s.n_points) and np.all((s.y > 0.0) & (s.y < 12.0))
    for kw, key in (({"engine_mass": np.ones(3)}, "masses.engines"),
                    ({"fuel_mass": np.ones(2)}, "masses.fuel"),
                    ({"nu": np.full(2, 0.3)}, "material.poissons_ratio"),
                    ({"shear_modulus": np.full(4, 26e9)}, "material.shear_modulus")):
        args = {"engine_mass": 100.0, "fuel_mass": 300.0, "nu": 0.3, "shear_modulus": None,
                **kw}
        with pytest.raises(DomainError) as info:
            FEWing(_box(), X, 70e9, 2700.0, args["nu"], args["engine_mass"], args["fuel_mass"],
                   shear_modulus=args["shear_modulus"], subdivisions=(1, 2))
        size = np.size(kw[next(iter(kw))])
        assert str(info.value) == (f"{key}: expected a scalar or an array of 1 samples, found "
                                   f"shape ({size},)")
        assert info.value.quantity == key


def test_layout_keeps_a_float_depth_and_a_planform_with_a_kinked_trailing_edge():
    """A depth ratio given as a 0-d array is stored as a float; three-point trailing edges work.

    The assembly is cached by the layout's values, which must be hashable: a depth ratio kept
    as the 0-d array it was given as (as read from a batched parameter) could not be cached,
    and no wing could be built. The tip check compares the edges' last points: a trailing
    edge with a kink at y = 4 m and the tip at 10 m (chords 10, 6.8, 2 m by hand: the straight
    leading edge is at x = 0, 3.2, 8 m there, the trailing edge at 10 m) is a valid outline.
    """
    pf = Planform([0.0, 10.0], [0.0, 8.0], [0.0, 4.0, 10.0], [10.0, 10.0, 10.0])
    np.testing.assert_allclose(pf.chord(np.array([0.0, 4.0, 10.0])), [10.0, 6.8, 2.0],
                               rtol=1e-15)
    lay = Layout(pf, [0.0, 1.0], [0.0, 1.0], [0.0, 1.0], np.array(0.05))
    assert type(lay.depth_ratio) is float and lay.depth_ratio == 0.05
    wing = FEWing(lay, X, 70e9, 2700.0, 0.3, 0.0, 0.0, subdivisions=(1, 1))
    # depth 0.05 c at the root: the top cover half of it above the mid-plane
    assert wing.mesh.z[0] == pytest.approx(0.25, rel=1e-15)


def test_build_names_modes_and_undeclared_shear_modulus(example2):
    """What ``build`` takes from the problem: design names, flutter modes, declared G only.

    The design-variable names of the problem appear in the design checks' messages (a problem
    with its own names: the defaults x1..x6 would name the wrong input). The modes computed at
    once are the flutter analysis's, at least two (the frequency limits need the first two).
    A shear modulus only in ``params``, not declared by the problem, is not used: the webs
    keep the isotropic ``G = E / (2 (1 + nu))``.
    """
    design = dataclasses.replace(example2.design, variables=tuple(
        dataclasses.replace(v, name=f"t{i}") for i, v in enumerate(example2.design.variables)))
    named = dataclasses.replace(example2, design=design)
    x = example2.design.x0.copy()
    x[4] = -1e-3
    with pytest.raises(DomainError) as info:
        build(named, x[None], named.nominal())
    assert str(info.value) == ("design variable t4 (web thickness) must be positive and "
                               "finite, found -0.001")
    assert info.value.quantity == "t4"
    for modes, expected in ((1, 2), (6, 6)):
        problem = dataclasses.replace(example2, options={**example2.options,
                                                         "flutter_modes": modes})
        assert build(problem, example2.design.x0[None],
                     problem.nominal()).prefetch_modes == expected
    E = example2.value("material.youngs_modulus")
    nu = example2.value("material.poissons_ratio")
    wing = build(example2, example2.design.x0[None],
                 {**example2.nominal(), "material.shear_modulus": 20e9})
    np.testing.assert_allclose(wing.G, [E / (2.0 * (1.0 + nu))], rtol=1e-15)


def test_stiffness_energy_defaults_to_the_first_sample():
    """``stiffness_energy()`` is sample 0's stiffness.

    Two samples whose Young's moduli differ by a factor 2 (isotropic shear modulus, the same
    design): every stiffness term is proportional to ``E``, so the second sample's strain-energy
    product is exactly twice the first's, and the default sample must be the first.
    """
    wing = FEWing(_box(), [X, X], np.array([70e9, 140e9]), 2700.0, 0.3, 0.0, 0.0,
                  subdivisions=(1, 1))
    u = np.random.default_rng(4).normal(size=(wing.n_dof, 2))
    k0 = wing.stiffness_energy().matmat(u)
    np.testing.assert_allclose(wing.stiffness_energy(1).matmat(u), 2.0 * k0, rtol=1e-12,
                               atol=1e-12 * np.abs(k0).max())
    np.testing.assert_allclose(k0, wing.stiffness_energy(0).matmat(u), rtol=1e-15)


def test_wing_defaults_level_pitch_axis_and_soft_webs():
    """The default mesh is level 0; the pitch axis is at half the root chord; any G > 0 goes.

    Level 0 splits each rib bay in 3 and each spar bay in 4 (``BASE_SUBDIVISIONS``): the box's
    4 rib bays and 2 spar bays give 13 x 9 grid points. On a tapered outline (chords 8 m at the
    root, 3 m at the 10 m tip, leading edge at x = 0, 5 m) the pitch axis of the aerodynamic
    surface is half the root chord, 4 m, not half a chord further out (7.75 m at y = 1 m).
    A positive shear modulus is valid however small (the check is positivity, not a scale).
    """
    wing = FEWing(_box(), X, 70e9, 2700.0, 0.3, 0.0, 0.0)
    assert wing.mesh.level == 0
    assert (wing.mesh.eta.size, wing.mesh.xi.size) == (13, 9)
    pf = Planform([0.0, 10.0], [0.0, 5.0], [0.0, 10.0], [8.0, 8.0])
    lay = Layout(pf, [0.0, 0.5, 1.0], [0.0, 0.5, 1.0], [0.0, 1.0], 0.05)
    tapered = FEWing(lay, X, 70e9, 2700.0, 0.3, 0.0, 0.0, subdivisions=(1, 1))
    np.testing.assert_array_equal(tapered.surface.pitch_axis_x, [4.0])
    soft = FEWing(lay, X, 70e9, 2700.0, 0.3, 0.0, 0.0, shear_modulus=0.5, subdivisions=(1, 1))
    np.testing.assert_array_equal(soft.G, [0.5])


def test_missing_inputs_are_domain_errors():
    """A missing value (None) among the inputs is reported as not finite, with its name.

    The inputs are read as floats, so that a ``None`` (a value absent from a table of samples)
    becomes NaN and meets the finiteness checks with the input's name, instead of failing
    with a ``TypeError`` somewhere in numpy.
    """
    with pytest.raises(DomainError) as info:
        FEWing(_box(), [2e-3, None, 1e-4], 70e9, 2700.0, 0.3, 0.0, 0.0, subdivisions=(1, 1))
    assert str(info.value) == ("design variable x2 (web thickness) must be positive and "
                               "finite, found nan")
    with pytest.raises(DomainError) as info:
        FEWing(_box(), X, 70e9, None, 0.3, 0.0, 0.0, subdivisions=(1, 1))
    assert str(info.value) == "material.density must be finite, found [nan]"
    assert info.value.quantity == "material.density"
    with pytest.raises(DomainError) as info:
        Layout(_box().planform, [0.0, 1.0], [0.0, None, 1.0], [0.0, 1.0], 0.1)
    assert str(info.value) == ("rib_fractions: expected a list of at least two finite "
                               "fractions, found [0.0, None, 1.0]")


def test_fold_is_reported_at_the_first_non_increasing_point():
    """A folded polyline is reported at its first non-increasing step, not its first short one.

    Leading edge stations 0, 0.5, 6, 6, 10 m: the steps are 0.5, 5.5, 0 and 4 m, so the fold
    is at point 3 (y = 6 m), which does not lie outboard of point 2 (y = 6 m); the short first
    step of 0.5 m is valid.
    """
    with pytest.raises(DomainError) as info:
        Planform([0.0, 0.5, 6.0, 6.0, 10.0], [0.0, 0.2, 1.0, 2.0, 3.0], [0.0, 10.0], [8.0, 8.0])
    assert str(info.value) == (
        "self-intersecting planform: the leading_edge polyline must run from root to tip with "
        "strictly increasing y, but point 3 (y = 6 m) does not lie outboard of point 2 "
        "(y = 6 m)")


def test_layout_from_a_problem_without_a_source(example2):
    """Any object with ``params`` and ``options`` is a problem; without ``source`` no path.

    The geometry is that of Example 2 (the same outline: semispan 14.313916 m, the last
    stated leading-edge station), and an error carries no file name.
    """
    from types import SimpleNamespace

    plain = SimpleNamespace(params=example2.params, options=example2.options)
    lay = layout_from_problem(plain)
    assert lay.planform.semispan == pytest.approx(14.313916, rel=1e-12)
    with pytest.raises(ProblemFileError) as info:
        layout_from_problem(plain, {"geometry.depth_ratio": 0.0})
    assert info.value.path is None
    assert str(info.value) == ("[geometry.depth_ratio]: depth_ratio: the structural depth "
                               "must be positive, found 0")
