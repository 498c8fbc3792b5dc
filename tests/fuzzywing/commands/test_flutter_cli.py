"""``fuzzywing flutter``: table and plots agree with the kernel, JSON, bad input exits 2."""

from __future__ import annotations

import contextlib
import io
import json
import re

import pytest

import fuzzywing as fw
from fuzzywing.cli import main

VERDICT = re.compile(r"^FLUTTER at Mach M_F = ([0-9.]+), frequency ([0-9.]+) Hz "
                     r"\(([0-9.]+) rad/s\); critical mode (\d+); coalescing modes (\d+) and "
                     r"(\d+)$", re.M)


def _run(argv):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(argv)
    return code, out.getvalue()


@pytest.fixture(scope="module")
def kernel():
    return fw.analyze(fw.load_problem("example1"))


@pytest.fixture(scope="module")
def plotted(tmp_path_factory):
    folder = tmp_path_factory.mktemp("flutter")
    code, out = _run(["flutter", "example1", "--plot", str(folder)])
    return folder, code, out


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_plot_writes_two_pngs(plotted):
    folder, code, out = plotted
    assert code == 0
    for name in ("vg.png", "vf.png"):
        data = (folder / name).read_bytes()
        width, height = _png_size(data)
        assert width >= 600 and height >= 400 and len(data) > 20_000, name
        assert f"wrote {folder / name}" in out


def test_table_agrees_with_the_kernel(plotted, kernel):
    _, _, out = plotted
    m = VERDICT.search(out)
    assert m, out[-400:]
    mach, hz, rad_s, critical, a, b = m.groups()
    assert float(mach) == pytest.approx(float(kernel["flutter_mach"][0]), rel=1e-6)
    assert float(rad_s) == pytest.approx(float(kernel["flutter_frequency"][0]), rel=1e-5)
    assert float(hz) == pytest.approx(float(rad_s) / (2 * 3.141592653589793), rel=1e-5)
    pair = [int(v) + 1 for v in kernel["flutter_modes"][0]]
    assert [int(a), int(b)] == pair
    assert int(critical) in pair and int(critical) == 2  # Example 1: mode 2 goes unstable
    # the flagged row sits in the critical mode's block, at the flutter Mach number, g = 0
    blocks = out.split("\nMODE ")
    flagged = [blk.split()[0] for blk in blocks[1:] if "<- flutter" in blk]
    assert flagged == [critical]
    row = next(ln for ln in out.splitlines() if ln.endswith("<- flutter"))
    assert float(row.split()[0]) == pytest.approx(float(mach), abs=5e-5)
    assert float(row.split()[1]) == 0.0


def test_json_carries_the_same_numbers(kernel, plotted, tmp_path):
    code, out = _run(["flutter", "example1", "--json", "--plot", str(tmp_path)])
    assert code == 0
    d = json.loads(out)  # stdout is one JSON document, the plot paths inside it
    assert d["problem"] == "example1" and d["found"] is True
    assert d["flutter_mach"] == pytest.approx(float(kernel["flutter_mach"][0]), rel=1e-12)
    assert d["flutter_frequency_rad_s"] == pytest.approx(
        float(kernel["flutter_frequency"][0]), rel=1e-12)
    assert d["coalescing_modes"] == [int(v) for v in kernel["flutter_modes"][0]]
    text_critical = int(VERDICT.search(plotted[2]).group(4))
    assert d["critical_mode"] == text_critical - 1  # 0-based in the data
    assert d["plots"] == [str(tmp_path / "vg.png"), str(tmp_path / "vf.png")]
    k = d["mach"].index(d["flutter_mach"])
    crit = d["modes"][d["critical_mode"]]
    assert len(crit["damping_g"]) == len(d["mach"])
    assert abs(crit["damping_g"][k]) < 1e-8 and crit["damping_g"][k - 1] < 0 < \
        crit["damping_g"][k + 1]
    assert crit["frequency_rad_s"][k] == pytest.approx(d["flutter_frequency_rad_s"], rel=1e-6)


def test_design_in_paper_units_moves_the_flutter_point(kernel):
    code, out = _run(["flutter", "example1", "--json", "--x", "T=1.44"])  # 0.9 x 1.6 ft
    assert code == 0
    thin = fw.analyze(fw.load_problem("example1"), x={"T": 1.44 * 0.3048},
                      analyses=["flutter"])
    d = json.loads(out)
    assert d["flutter_mach"] == pytest.approx(float(thin["flutter_mach"][0]), rel=1e-9)
    assert d["flutter_mach"] < float(kernel["flutter_mach"][0])


@pytest.mark.parametrize("value, message", [("Z=1", "unknown design variable 'Z'"),
                                            ("T=abc", "expected a number")])
def test_bad_design_exits_2_with_one_line(value, message, capsys):
    assert main(["flutter", "example1", "--x", value]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fuzzywing: error: ") and message in lines[0]
