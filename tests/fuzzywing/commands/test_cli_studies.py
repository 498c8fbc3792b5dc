"""The optimize and sweep commands."""

import json

from fuzzywing.cli import main


def test_optimize_json(capsys, tmp_path):
    rc = main(["optimize", "example1", "--mode", "deterministic", "--json", "--out",
               str(tmp_path)])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0
    assert out["mode"] == "deterministic" and out["feasible"] is True
    assert set(out["x"]) == {"T", "C"}
    assert (tmp_path / "result.json").exists() and (tmp_path / "history.csv").exists()


def test_sweep_writes_tables_and_plots(capsys, tmp_path):
    rc = main(["sweep", "example1", "--alphas", "0.5,1", "--out", str(tmp_path),
               "--uncertain", "none", "--recheck-samples", "200", "--no-progress"])
    assert rc == 0
    for name in ("sweep.csv", "level_0.5000.csv", "level_1.0000.json", "manifest.json",
                 "membership_flutter_mach.png", "membership_design.png"):
        assert (tmp_path / name).exists(), name
    assert "computed 2 level(s)" in capsys.readouterr().out


def test_sweep_bad_alpha_exits_2(capsys, tmp_path):
    assert main(["sweep", "example1", "--alphas", "0,x", "--out", str(tmp_path)]) == 2
    assert "'x' is not a number" in capsys.readouterr().err
