"""Smoke tests of the study scripts with --quick."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _run(*args, timeout=900):
    return subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True,
                          timeout=timeout)


@pytest.mark.parametrize("example", ["1", pytest.param("2", marks=pytest.mark.slow)])
def test_compare_methods_quick(tmp_path, example):
    proc = _run("scripts/compare_methods.py", "--example", example, "--out", str(tmp_path),
                "--quick")
    assert proc.returncode == 0, proc.stderr[-3000:]
    for name in ("comparison.md", "comparison.csv", "convergence.png", "summary.json"):
        assert (tmp_path / name).stat().st_size > 0, name
    s = json.loads((tmp_path / "summary.json").read_text())
    assert set(s["methods"]) == {"deterministic", "probabilistic", "interval"}
    for m in s["methods"].values():
        assert {"x", "flutter_mach", "constraints", "feasible", "nit", "nfev",
                "seconds"} <= set(m)
    lo, hi = s["methods"]["interval"]["flutter_mach"]
    assert lo <= hi
    assert "versions" in s and s["seed"] == s["options"]["seed"]
    md = (tmp_path / "comparison.md").read_text()
    assert "Flutter Mach number" in md and "paper optimum" in md


def test_alpha_sweep_script(tmp_path):
    proc = _run("scripts/alpha_sweep.py", "example1", "--alphas", "1", "--out", str(tmp_path),
                "--uncertain", "none", "--recheck-samples", "200", "--no-progress")
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (tmp_path / "level_1.0.json").exists()


def test_bench_lists_groups():
    proc = _run("scripts/bench.py", "nonexistent-group")
    assert proc.returncode == 2 and "available:" in proc.stderr
