"""``fuzzywing export``: the FE mesh and mode shapes as a VTK file read back with meshio."""

from __future__ import annotations

import meshio
import numpy as np

import fuzzywing
from fuzzywing.cli import main
from fuzzywing.structure import build_model


def test_export_vtu_round_trip(tmp_path, capsys):
    path = tmp_path / "wing.vtu"
    assert main(["export", "example2", str(path), "--modes", "3"]) == 0
    out = capsys.readouterr().out
    assert "mode_1: omega" in out
    m = meshio.read(path)
    p = fuzzywing.load_problem("example2")
    wing = build_model(p, p.design.x0[None], p.nominal())
    mesh = wing.mesh
    assert len(m.points) == mesh.n_top + mesh.n_mid
    counts = {c.type: len(c.data) for c in m.cells}
    assert counts["triangle"] == len(mesh.triangles)
    assert counts["quad"] == len(mesh.webs)
    assert set(m.point_data) == {"mode_1", "mode_2", "mode_3"}
    # the exported w of mode 1 is the model's mode shape at the top nodes
    w = m.point_data["mode_1"][: mesh.n_top, 2]
    ref = mesh.w_rows() @ wing.modes(1).shapes[0, :, 0]
    np.testing.assert_allclose(np.abs(w), np.abs(ref), rtol=1e-6, atol=1e-9 * np.abs(ref).max())
    kinds = np.concatenate([np.ravel(k) for k in m.cell_data["kind"]])
    assert set(np.unique(kinds)) == {0, 1, 2, 3, 4}


def test_export_beam_problem_is_refused(tmp_path, capsys):
    assert main(["export", "example1", str(tmp_path / "x.vtu")]) == 2
    assert "finite-element" in capsys.readouterr().err
