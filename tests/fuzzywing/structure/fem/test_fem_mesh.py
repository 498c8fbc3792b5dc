"""Mesh generator: geometry, DOF map, constraints, and the bad-input errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import fuzzywing
from fuzzywing.exceptions import DomainError, ProblemFileError
from fuzzywing.structure.fem import Layout, Planform, assemble, generate_mesh, layout_from_problem
from fuzzywing.structure.fem.mesh import BASE_SUBDIVISIONS, DOF_U, DOF_V, DOF_W, DOF_WMID

SQFT = 0.3048**2


def test_example2_planform_area_is_table3s(example2):
    layout = layout_from_problem(example2)
    # Table 3: planform area 1,474.5 sq ft
    assert layout.planform.area / SQFT == pytest.approx(1474.5, rel=1e-4)


@pytest.mark.parametrize("level", [0, 1])
def test_mesh_covers_the_planform_and_counts(example2, level):
    layout = layout_from_problem(example2)
    mesh = generate_mesh(layout, level)
    A = assemble(mesh)
    assert A.tri_area.sum() == pytest.approx(layout.planform.area, rel=1e-12)
    assert np.all(A.tri_area > 0)
    bs, bc = BASE_SUBDIVISIONS
    n_stations = len(np.union1d(layout.rib_fractions, layout.skin_region_fractions))
    n_span = (n_stations - 1) * bs * 2**level
    n_chord = (len(layout.spar_fractions) - 1) * bc * 2**level
    assert mesh.n_top == (n_span + 1) * (n_chord + 1)
    assert len(mesh.triangles) == 2 * n_span * n_chord
    # every skin region gets the triangles whose centroid lies in its band
    for r in range(layout.n_regions):
        eta = A.centroid_y[mesh.tri_region == r] / layout.planform.semispan
        lo, hi = layout.skin_region_fractions[r:r + 2]
        assert np.all((eta > lo) & (eta < hi))
    # free DOFs: u, v of non-root top nodes, w of non-root web nodes (top and mid-plane)
    n_root = n_chord + 1
    n_web_root = n_root  # the root rib is a web line
    assert np.sum(mesh.dof_kind == DOF_U) == np.sum(mesh.dof_kind == DOF_V) == mesh.n_top - n_root
    assert np.sum(mesh.dof_kind == DOF_W) == np.sum(mesh.dof_kind == DOF_WMID) == \
        mesh.n_mid - n_web_root


def test_bay_constraint_reproduces_fields_linear_in_chord(example2):
    mesh = generate_mesh(layout_from_problem(example2), 0)
    rng = np.random.default_rng(0)
    a, b, c = rng.normal(size=3)
    # w = a + b x + c y on the free w DOFs (top) -> every top node gets the same field
    q = np.zeros(mesh.n_dof)
    top_w = mesh.dof_kind == DOF_W
    n = mesh.dof_node[top_w]
    q[top_w] = a + b * mesh.x[n] + c * mesh.y[n]
    w = mesh.w_rows() @ q
    root = mesh.y == 0.0
    np.testing.assert_allclose(w[~root], (a + b * mesh.x + c * mesh.y)[~root], rtol=1e-12)


def test_unconstrained_stiffness_has_the_rigid_motions_of_the_half_model(example2):
    mesh = generate_mesh(layout_from_problem(example2), 1)
    A = assemble(mesh, keep_full=True)
    nt = mesh.n_top
    th = 1e-3
    motions = {}
    d = np.zeros(mesh.n_full)
    d[2:3 * nt:3] = 1.0
    d[3 * nt:] = 1.0
    motions["heave"] = d
    # pitch about the y axis: u = th z, w = -th x (the mid-plane, z = 0, has u = 0)
    d = np.zeros(mesh.n_full)
    d[0:3 * nt:3] = th * mesh.z
    d[2:3 * nt:3] = -th * mesh.x
    d[3 * nt:] = -th * mesh.x[mesh.top_of_mid]
    motions["pitch"] = d
    # roll about the x axis: v = -th z, w = th y
    d = np.zeros(mesh.n_full)
    d[1:3 * nt:3] = -th * mesh.z
    d[2:3 * nt:3] = th * mesh.y
    d[3 * nt:] = th * mesh.y[mesh.top_of_mid]
    motions["roll"] = d
    for g, K in enumerate(A.full_stiffness):
        scale = abs(K).max()
        for name, d in motions.items():
            assert np.abs(K @ d).max() < 1e-10 * scale * np.abs(d).max(), (g, name)
    # and a bending state is not free: the clamped model is positive definite (checked by the
    # modal tests); here the webs resist a pure vertical shear of one web node
    d = np.zeros(mesh.n_full)
    d[3 * mesh.webs[0, 1] + 2] = 1.0
    assert np.abs(A.full_stiffness[-3] @ d).max() > 0


def test_bad_planforms_are_named():
    with pytest.raises(DomainError, match="self-intersecting planform") as exc:
        Planform([0.0, 5.0, 3.0, 10.0], [0.0, 1.0, 2.0, 3.0], [0.0, 10.0], [8.0, 8.0])
    assert exc.value.quantity == "leading_edge_y"  # the problem-file key to fix
    # edges cross: the leading edge runs aft of the trailing edge outboard
    with pytest.raises(DomainError, match="self-intersecting planform") as exc:
        Planform([0.0, 10.0], [0.0, 9.0], [0.0, 10.0], [8.0, 8.0])
    assert exc.value.quantity == "leading_edge_x"
    with pytest.raises(DomainError, match="both must end at the tip"):
        Planform([0.0, 10.0], [0.0, 5.0], [0.0, 9.0], [8.0, 8.0])


def _ok_planform():
    return Planform([0.0, 10.0], [0.0, 5.0], [0.0, 10.0], [8.0, 8.0])


def test_rib_outside_the_span_and_bad_fractions():
    with pytest.raises(DomainError, match="a rib outside the span") as exc:
        Layout(_ok_planform(), [0, 0.5, 1], [0, 0.5, 1.2], [0, 1], 0.03)
    assert exc.value.quantity == "rib_fractions"
    with pytest.raises(DomainError, match="strictly increasing"):
        Layout(_ok_planform(), [0, 0.6, 0.5, 1], [0, 1], [0, 1], 0.03)
    with pytest.raises(DomainError, match="must start at 0 and end at 1"):
        Layout(_ok_planform(), [0.1, 1], [0, 1], [0, 1], 0.03)


@pytest.mark.parametrize("depth", [0.0, -0.03])
def test_zero_or_negative_depth(depth):
    with pytest.raises(DomainError, match="depth_ratio") as exc:
        Layout(_ok_planform(), [0, 1], [0, 1], [0, 1], depth)
    assert exc.value.quantity == "depth_ratio"


def test_refinement_level_checked(box):
    for bad in (-1, 9, 1.5, True):
        with pytest.raises(DomainError, match="refinement level"):
            generate_mesh(box, bad)


def _problem_with_geometry(example2, **changes):
    params = dict(example2.params)
    for key, value in changes.items():
        params[f"geometry.{key}"] = dataclasses.replace(params[f"geometry.{key}"],
                                                        value=np.asarray(value, float))
    return dataclasses.replace(example2, params=params)


def test_problem_file_geometry_errors_name_the_key(example2, tmp_path):
    p = _problem_with_geometry(example2, rib_fractions=[0.0, 0.5, 1.5])
    with pytest.raises(ProblemFileError, match=r"\[geometry.rib_fractions\].*rib outside"):
        layout_from_problem(p)
    le_x = example2.params["geometry.leading_edge_x"].value.copy()
    le_x[-1] = 1.1 * example2.params["geometry.trailing_edge_x"].value[-1]
    p = _problem_with_geometry(example2, leading_edge_x=le_x)
    with pytest.raises(ProblemFileError,
                       match=r"\[geometry.leading_edge_x\].*self-intersecting planform"):
        layout_from_problem(p)
    # a planform whose area is not the stated one
    p = _problem_with_geometry(example2, planform_area=2 * example2.value("geometry.planform_area"))
    with pytest.raises(ProblemFileError, match="planform_area"):
        layout_from_problem(p)
    # through the loader: a copied problem file with a negative depth ratio
    from importlib import resources
    text = (resources.files("fuzzywing") / "problems" / "example2.toml").read_text()
    bad = tmp_path / "bad.toml"
    assert 'depth_ratio = "0.0268"' in text
    bad.write_text(text.replace('depth_ratio = "0.0268"', 'depth_ratio = "-0.03"'))
    with pytest.raises(ProblemFileError, match="depth_ratio"):
        fuzzywing.load_problem(bad)
