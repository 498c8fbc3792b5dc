"""The V-g / V-f flutter summary: grid, critical branch against direct eigenvalues, outputs."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import fuzzywing as fw
from fuzzywing.analysis.flutter import flutter_system
from fuzzywing.analysis.flutter_table import (
    TABLE_MACH_STEP,
    TABLE_OVERSHOOT,
    flutter_summary,
    format_flutter_table,
    plot_vg,
)
from fuzzywing.analysis.registry import AnalysisContext
from fuzzywing.exceptions import DomainError, UnknownNameError
from fuzzywing.structure import build_model


@pytest.fixture(scope="module")
def problem():
    return fw.load_problem("example1")


@pytest.fixture(scope="module")
def summary(problem):
    return flutter_summary(problem)


@pytest.fixture(scope="module")
def system(problem, nominal_params):
    """Example 1's aeroelastic system at the initial design, made here from the kernel's parts."""
    x = problem.design.x0[None, :]
    params = nominal_params(problem)
    ctx = AnalysisContext(problem, build_model(problem, x, params), x, params, problem.options)
    return flutter_system(ctx)


def test_flutter_point_is_the_kernels(summary, problem):
    res = fw.analyze(problem, analyses=["flutter"])
    assert summary.found
    assert summary.flutter_mach == pytest.approx(float(res["flutter_mach"][0]), rel=1e-12)
    assert summary.flutter_frequency == pytest.approx(float(res["flutter_frequency"][0]),
                                                      rel=1e-12)
    assert summary.coalescing_modes == tuple(int(m) for m in res["flutter_modes"][0])


def test_default_grid(summary, problem):
    m, mf = summary.mach, summary.flutter_mach
    assert m[0] == problem.options["flutter_mach_min"]
    assert np.all(np.diff(m) > 0) and np.diff(m).max() <= TABLE_MACH_STEP + 1e-12
    assert m[-1] == pytest.approx(min(TABLE_OVERSHOOT * mf, problem.options["flutter_mach_max"]))
    assert m[summary.flutter_index] == mf  # the exact flutter point is a grid point
    g, n = summary.eigenvalues.shape
    assert g == m.size and n == problem.options["flutter_modes"]
    assert summary.damping.shape == summary.frequency.shape == (g, n)


def test_natural_frequencies_and_branch_start(summary, system):
    np.testing.assert_allclose(summary.natural_frequency, system.omega[0], rtol=1e-12)
    # each branch starts near its own in-vacuo mode: air adds little at the lowest Mach number
    np.testing.assert_allclose(summary.frequency[0], summary.natural_frequency, rtol=0.01)


def test_damping_is_nastrans_g(summary):
    p = summary.eigenvalues
    osc = p.imag != 0  # a real (overdamped) root has no g: NaN
    np.testing.assert_allclose(summary.damping[osc], 2 * p.real[osc] / np.abs(p.imag[osc]),
                               rtol=1e-12)
    assert np.all(np.isnan(summary.damping[~osc]))
    np.testing.assert_allclose(summary.frequency, np.abs(p.imag), rtol=1e-12)


def test_critical_branch_changes_sign_at_flutter_against_direct_eigenvalues(summary, system):
    k, j, mf = summary.flutter_index, summary.critical_mode, summary.flutter_mach
    assert j == 1  # Example 1: the second mode goes unstable
    below, above = summary.mach[k - 1], summary.mach[k + 1]
    assert mf - 0.06 < below < mf < above < mf + 0.06
    assert summary.damping[k - 1, j] < 0 <= summary.damping[k + 1, j]
    assert abs(summary.damping[k, j]) < 1e-8
    for mach, row in ((below, k - 1), (above, k + 1)):
        lam = np.linalg.eigvals(system.state_matrix(mach))[0]
        lam = lam[lam.imag > 0]
        # the table's eigenvalue of the critical branch is one of the state matrix's
        nearest = lam[np.argmin(np.abs(lam - summary.eigenvalues[row, j]))]
        assert nearest == pytest.approx(summary.eigenvalues[row, j], rel=1e-9)
        g_direct = 2 * nearest.real / abs(nearest.imag)
        if mach < mf:
            assert g_direct < 0 and lam.real.max() < 0  # every mode is stable below M_F
        else:
            assert g_direct >= 0
            # and it is the one eigenvalue that went unstable, at about the flutter frequency
            assert np.sum(lam.real >= 0) == 1 and lam[np.argmax(lam.real)] == nearest
            assert abs(nearest.imag) == pytest.approx(summary.flutter_frequency, rel=0.02)


def test_table_blocks_and_verdict(summary, problem):
    text = format_flutter_table(summary, problem)
    lines = text.splitlines()
    headers = [ln for ln in lines if ln.startswith("MODE ")]
    assert [h.split()[1] for h in headers] == ["1", "2", "3", "4"]
    assert "4.7189 Hz" in headers[0]  # 29.65 rad/s / 2 pi
    flagged = [ln for ln in lines if ln.endswith("<- flutter")]
    assert len(flagged) == 1 and flagged[0].split()[0] == f"{summary.flutter_mach:.4f}"
    assert float(flagged[0].split()[1]) == 0.0
    assert lines[-1].startswith(f"FLUTTER at Mach M_F = {summary.flutter_mach:.6f}")
    assert "critical mode 2; coalescing modes 1 and 2" in lines[-1]
    # rows about every 0.5 in Mach plus the flutter point and the end, not the whole grid
    rows = [ln for ln in lines[lines.index(headers[0]) + 2:lines.index(headers[1])] if ln]
    assert 15 <= len(rows) <= 25 < summary.mach.size


def test_no_flutter_in_range_says_so(problem):
    s = flutter_summary(problem, options={"flutter_mach_max": 5.0})
    assert not s.found and s.critical_mode == -1 and math.isnan(s.flutter_mach)
    assert s.mach[-1] == 5.0 and np.nanmax(s.damping) < 0
    text = format_flutter_table(s, problem)
    assert text.splitlines()[-1] == ("NO FLUTTER FOUND: every mode stays stable over the "
                                     "search range Mach 1 to 5")
    assert "M_F" not in text and "<- flutter" not in text
    d = s.to_dict()
    assert d["found"] is False and d["flutter_mach"] is None and d["critical_mode"] == -1


def test_given_grid_gets_the_flutter_point(problem, summary):
    s = flutter_summary(problem, mach=[12.0, 2.0, 5.0, 8.0])
    assert 8.0 < summary.flutter_mach < 12.0
    np.testing.assert_array_equal(s.mach, [2.0, 5.0, 8.0, summary.flutter_mach, 12.0])
    with pytest.raises(DomainError):
        flutter_summary(problem, mach=[3.0])


def test_design_and_parameters_change_the_flutter_point(problem, summary):
    thin = flutter_summary(problem, {"T": 0.9 * problem.design.x0[0]})
    assert thin.found and thin.flutter_mach < summary.flutter_mach
    rho = problem.value("flight.density")
    denser = flutter_summary(problem, params={"flight.density": 1.2 * rho})
    assert denser.flutter_mach < summary.flutter_mach


def test_one_design_only_and_names_checked(problem):
    with pytest.raises(DomainError, match="one design"):
        flutter_summary(problem, np.stack([problem.design.x0] * 2))
    with pytest.raises(UnknownNameError):
        flutter_summary(problem, {"Z": 1.0})


def test_frame_and_dict(summary):
    frame = summary.to_frame()
    g, n = summary.eigenvalues.shape
    assert list(frame.columns) == ["mode", "mach", "damping_g", "frequency_hz",
                                   "frequency_rad_s", "real", "imag"]
    assert len(frame) == g * n
    sub = frame[frame["mode"] == 2]
    np.testing.assert_allclose(sub["mach"], summary.mach)
    np.testing.assert_allclose(sub["damping_g"], summary.damping[:, 2])
    np.testing.assert_allclose(sub["frequency_hz"] * 2 * np.pi, summary.frequency[:, 2])
    d = json.loads(json.dumps(summary.to_dict(), allow_nan=False))
    assert d["critical_mode"] == summary.critical_mode
    assert d["flutter_frequency_hz"] == pytest.approx(summary.flutter_frequency / (2 * np.pi))
    assert len(d["modes"]) == n and len(d["modes"][1]["damping_g"]) == g


def test_plots_written_atomically(summary, tmp_path):
    out = tmp_path / "new" / "dir"
    paths = plot_vg(summary, out, title="example1")
    assert [p.name for p in paths] == ["vg.png", "vf.png"]
    for p in paths:
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
    assert sorted(p.name for p in out.iterdir()) == ["vf.png", "vg.png"]  # no temporaries left


def test_unstable_at_start_is_not_a_flutter_point(problem):
    s = flutter_summary(problem, options={"flutter_mach_min": 12.0})  # past Example 1's M_F
    assert not s.found and s.critical_mode == -1
    assert s.damping[0, 1] > 0  # mode 2 is already unstable at the first Mach number
    last = format_flutter_table(s, problem).splitlines()[-1]
    assert last.startswith("NO FLUTTER CROSSING FOUND: the system is already unstable at the "
                           "start of the search, Mach 12 (mode 2")
    assert "M_F" not in last


def test_unstable_at_start_plots_say_so(problem, tmp_path):
    s = flutter_summary(problem, options={"flutter_mach_min": 12.0})
    assert s.unstable_at_start and not s.found
    paths = plot_vg(s, tmp_path)
    assert [p.name for p in paths] == ["vg.png", "vf.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)
