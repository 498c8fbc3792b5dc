"""The per-evaluation record (fuzzywing.study.record), the iteration log and the progress bars.

The record's rows are counted against a spy on the kernel's entry point: every module of the
package that holds ``fuzzywing.kernel.analyze`` gets a wrapper that notes the batch size of
each call, so the count does not rely on the study layer's own bookkeeping.
"""

import dataclasses
import io
import logging
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pandas as pd
import pytest

from fuzzywing.exceptions import FuzzyWingError
from fuzzywing.study import StudyOptions, optimize_deterministic
from fuzzywing.study.interval import optimize_interval
from fuzzywing.study.probabilistic import optimize_probabilistic
from fuzzywing.study.record import (
    Batch,
    EvaluationRecord,
    read_record,
    recording,
)
from fuzzywing.units import from_si

FT = 0.3048  # m


def _spy_on_the_kernel(mp):
    """Wrap ``fuzzywing.kernel.analyze`` wherever the package holds it; returns the batch sizes."""
    import fuzzywing.kernel as kernel

    real = kernel.analyze
    sizes = []

    def spy(*args, **kwargs):
        resp = real(*args, **kwargs)
        sizes.append(resp.batch)
        return resp

    for name, module in list(sys.modules.items()):
        if (name == "fuzzywing" or name.startswith("fuzzywing.")) and \
                vars(module).get("analyze") is real:
            mp.setattr(module, "analyze", spy)
    return sizes


def _assert_rows_are_the_kernel_calls(df, sizes):
    assert sizes, "the spy saw no kernel call"
    assert len(df) == sum(sizes)
    # one call of the record per kernel call, its rows numbered 0..B-1, in the order made
    assert df.groupby("call", sort=True).size().tolist() == sizes
    assert df["call"].tolist() == [c for c, b in enumerate(sizes, 1) for _ in range(b)]
    assert df["point"].tolist() == [p for b in sizes for p in range(b)]


def _assert_numbers(df):
    for col in df.columns:
        if col != "stage":
            assert pd.api.types.is_numeric_dtype(df[col]), col
    assert pd.api.types.is_integer_dtype(df["call"]) and pd.api.types.is_integer_dtype(df["point"])


# -- deterministic ----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def deterministic(example1, tmp_path_factory):
    path = tmp_path_factory.mktemp("det") / "evaluations.csv"
    with pytest.MonkeyPatch.context() as mp:
        sizes = _spy_on_the_kernel(mp)
        res = optimize_deterministic(example1, StudyOptions(maxiter=3), record=path)
    return res, pd.read_csv(path), sizes


def test_deterministic_record_has_a_row_per_kernel_evaluation(deterministic):
    res, df, sizes = deterministic
    _assert_rows_are_the_kernel_calls(df, sizes)
    _assert_numbers(df)
    # the start design (the optimizer's first point, analysed once) and the optimizer's
    # other points are the analyses the study reports; the optimum's follows
    assert df["stage"].isin(["start", "optimizer"]).sum() == res.nfev
    assert (df["stage"] == "start").sum() == 1
    assert df["stage"].tolist()[0] == "start" and df["stage"].tolist()[-1] == "optimum"


def test_deterministic_optimum_row_is_the_reported_optimum(example1, deterministic):
    res, df, _ = deterministic
    last = df.iloc[-1]
    # design in the paper's unit (ft), written at full precision
    assert last["T [ft]"] == res.design_paper_units()["T"]
    assert last["C [ft]"] == res.design_paper_units()["C"]
    assert last["T [ft]"] == pytest.approx(res.x[0] / FT, rel=1e-15)
    assert last["flutter_mach"] == res.objective
    for name, g in res.constraints.items():
        assert last[f"g.{name}"] == g, name
    paper = res.responses_paper_units()
    # the same conversion, from two spellings of the unit ("lbf/ft**2", "lbf / ft ** 2")
    assert last["stress_taxi [lbf/ft**2]"] == pytest.approx(paper["stress_taxi"], rel=1e-15)
    assert last["tip_deflection [ft]"] == pytest.approx(paper["tip_deflection"], rel=1e-15)
    # the uncertain parameters at their nominal values, in the problem file's unit
    assert last["material.youngs_modulus [psi]"] == pytest.approx(15.95e6, rel=1e-12)
    assert last["flight.density [lbf*s**2/ft**4]"] == pytest.approx(7.36e-4, rel=1e-12)


# -- interval ---------------------------------------------------------------------------------

INTERVAL = StudyOptions(maxiter=2, uncertain="none", recheck_samples=20)


@pytest.fixture(scope="module")
def interval(example1, tmp_path_factory):
    path = tmp_path_factory.mktemp("int") / "evaluations.csv"
    with pytest.MonkeyPatch.context() as mp:
        sizes = _spy_on_the_kernel(mp)
        res = optimize_interval(example1, INTERVAL, record=path)
    return res, pd.read_csv(path), sizes


def test_interval_record_counts_every_vertex(interval):
    res, df, sizes = interval
    _assert_rows_are_the_kernel_calls(df, sizes)
    _assert_numbers(df)
    assert (df["stage"] == "check").sum() == res.check["samples"] == 20
    # the boxes' vertices (start, optimizer, final box) are the analyses the study reports;
    # the start box is the optimizer's first, propagated once
    assert df["stage"].isin(["start", "optimizer", "optimum"]).sum() == res.nfev
    assert (df["stage"] == "start").sum() == 4


def test_interval_optimum_rows_span_the_reported_intervals(interval):
    res, df, _ = interval
    box = df[df["stage"] == "optimum"]
    assert len(box) == 4  # the vertices of the two design tolerances
    lo, hi = res.responses["flutter_mach"]
    assert box["flutter_mach"].min() == lo and box["flutter_mach"].max() == hi
    for name, g in res.constraints.items():
        assert box[f"g.{name}"].max() == g, name
    np.testing.assert_allclose(box[["T [ft]", "C [ft]"]].min(), res.x_bounds[0] / FT,
                               rtol=1e-15)
    np.testing.assert_allclose(box[["T [ft]", "C [ft]"]].max(), res.x_bounds[1] / FT,
                               rtol=1e-15)


def test_boxes_on_workers_are_recorded_by_the_parent(example1, interval, tmp_path):
    # the sensitivity method's small boxes run whole on the workers; the workers send their
    # kernel calls back and the parent writes them: the same rows as a serial run
    from fuzzywing.study.parallel import worker_pool

    opts = StudyOptions(propagation="sensitivity", maxiter=2, recheck_samples=20,
                        uncertain="none", propagation_options={"check": False})
    optimize_interval(example1, opts, record=tmp_path / "serial.csv")
    with worker_pool(2) as workers:
        optimize_interval(example1, opts, workers=workers, record=tmp_path / "pooled.csv")
    serial, pooled = pd.read_csv(tmp_path / "serial.csv"), pd.read_csv(tmp_path / "pooled.csv")
    assert len(pooled) == len(serial) > 0
    assert pooled["call"].tolist() == serial["call"].tolist()
    assert pooled["stage"].tolist() == serial["stage"].tolist()
    numbers = [c for c in serial.columns if c != "stage"]
    np.testing.assert_allclose(pooled[numbers], serial[numbers], rtol=1e-12)  # rounding


# -- probabilistic ----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def probabilistic(example1, tmp_path_factory):
    path = tmp_path_factory.mktemp("prob") / "evaluations.csv"
    opts = StudyOptions(maxiter=2, n_samples=8, recheck_samples=30)
    with pytest.MonkeyPatch.context() as mp:
        sizes = _spy_on_the_kernel(mp)
        res = optimize_probabilistic(example1, opts, record=path)
    return res, pd.read_csv(path), sizes


def test_probabilistic_record_counts_every_sample(probabilistic):
    res, df, sizes = probabilistic
    _assert_rows_are_the_kernel_calls(df, sizes)
    _assert_numbers(df)
    # the Monte Carlo samples of the start (the optimizer's first point, analysed once) and
    # of the optimizer are the analyses reported
    assert df["stage"].isin(["start", "optimizer"]).sum() == res.nfev
    assert (df["stage"] == "start").sum() == 8


def test_probabilistic_rows_give_the_reported_statistics(probabilistic):
    res, df, _ = probabilistic
    check = df[df["stage"] == "check"]
    assert len(check) == res.check["samples"] == 30
    for name, p in res.check["probability"].items():
        assert np.count_nonzero(check[f"g.{name}"] <= 0.0) / 30 == p["estimate"], name
    # the inner sample about the optimum, one call, whose means are the responses (the
    # statistics of the optimum come from the same call)
    means = df[df["stage"] == "optimum"]
    assert len(means) == 8 and means["call"].nunique() == 1
    assert np.mean(means["flutter_mach"].to_numpy()) == res.responses["flutter_mach"]
    assert np.std(means["flutter_mach"].to_numpy(), ddof=1) == pytest.approx(
        res.responses["flutter_mach_std"], rel=1e-15)
    # the samples' parameters vary (the record holds what was evaluated, not the nominal)
    assert check["material.youngs_modulus [psi]"].nunique() == 30


# -- one call of the study layer, split into pieces -------------------------------------------

def test_a_batch_split_over_workers_is_one_call_of_its_points(example1, tmp_path, monkeypatch):
    from fuzzywing.study.parallel import MIN_PIECE, Workers, kernel_outputs

    sizes = _spy_on_the_kernel(monkeypatch)
    rec = EvaluationRecord(tmp_path / "r.csv", example1, ["flight.density"])
    x = np.repeat(example1.design.x0[None, :], 2 * MIN_PIECE + 3, axis=0)
    rho = example1.value("flight.density") * np.linspace(0.99, 1.01, x.shape[0])
    with ThreadPoolExecutor(2) as pool, recording(rec):
        out = kernel_outputs(example1, x, {"flight.density": rho}, workers=Workers(pool, 2))
    assert sorted(sizes) == [MIN_PIECE + 1, MIN_PIECE + 2]  # two pieces reached the kernel
    df = pd.read_csv(tmp_path / "r.csv")
    assert df["call"].tolist() == [1] * x.shape[0]
    np.testing.assert_array_equal(df["flutter_mach"], out["flutter_mach"])
    # the values passed, not the nominal one, in the problem file's unit (slug/ft^3)
    unit = example1.params["flight.density"].unit
    np.testing.assert_array_equal(df[f"flight.density [{unit.replace(' ', '')}]"],
                                  from_si(rho, unit))


# -- resume -----------------------------------------------------------------------------------

SWEEP = StudyOptions(uncertain="none", recheck_samples=10, maxiter=3)


class Killed(Exception):
    pass


def test_a_resumed_sweep_appends_to_the_record(example1, tmp_path, monkeypatch, capfd):
    from fuzzywing.study.sweep import run_sweep

    path = tmp_path / "evaluations.csv"

    def kill(alpha, summary):
        raise Killed

    first = _spy_on_the_kernel(monkeypatch)
    with pytest.raises(Killed):
        run_sweep(example1, (0.5, 1.0), SWEEP, out=tmp_path, record=path, on_level=kill)
    before = path.read_bytes()
    n_first = sum(first)
    first.clear()
    run_sweep(example1, (0.5, 1.0), SWEEP, out=tmp_path, resume=True, record=path)
    assert path.read_bytes().startswith(before)  # appended, nothing rewritten
    df = read_record(path)
    _assert_numbers(df)  # one header: a second one would make every column text
    assert len(df) == n_first + sum(first)
    assert df["call"].is_monotonic_increasing and df["call"].iloc[0] == 1
    assert df["call"].nunique() == df["call"].max()  # the count goes on: no call restarts at 1
    old, new = df.iloc[:n_first], df.iloc[n_first:]
    assert set(old["alpha"]) == {0.5} and set(new["alpha"]) == {1.0}  # 0.5 was kept, not rerun
    assert new.groupby("call").size().tolist() == first
    # progress bars were asked for (the default) but stderr is not a terminal: no output
    assert capfd.readouterr().err == ""


def test_a_sweep_refused_without_resume_leaves_the_record(example1, tmp_path):
    from fuzzywing.study.sweep import run_sweep

    path = tmp_path / "evaluations.csv"
    run_sweep(example1, (1.0,), SWEEP, out=tmp_path, record=path, progress=False)
    before = path.read_bytes()
    with pytest.raises(FuzzyWingError, match="holds the results of a sweep"):
        run_sweep(example1, (1.0,), SWEEP, out=tmp_path, record=path, progress=False)
    assert path.read_bytes() == before


# -- the record file itself (no kernel) -------------------------------------------------------

def _batch(problem, b, stage="optimizer", **params):
    x = np.repeat(problem.design.x0[None, :], b, axis=0)
    outputs = {"flutter_mach": np.arange(b, dtype=float), "tip_deflection": np.full(b, FT)}
    return Batch(x, {k: np.full(b, v) for k, v in params.items()}, outputs,
                 {"flutter_mach": "", "tip_deflection": "ft"}, stage)


def test_outputs_in_another_order_go_under_their_own_columns(example1, tmp_path):
    # the kernel's outputs are a mapping: a call that lists them in another order (the order
    # analyses ran in) is written by name, not by position
    rec = EvaluationRecord(tmp_path / "r.csv", example1)
    rec.add(_batch(example1, 2))
    second = _batch(example1, 1)
    rec.add(dataclasses.replace(second, outputs=dict(reversed(list(second.outputs.items())))))
    df = pd.read_csv(tmp_path / "r.csv")
    assert df["flutter_mach"].tolist() == [0.0, 1.0, 0.0]
    assert df["tip_deflection [ft]"].tolist() == pytest.approx([1.0, 1.0, 1.0], rel=1e-15)
    third = _batch(example1, 1)
    with pytest.raises(FuzzyWingError, match="outputs changed between calls"):
        rec.add(dataclasses.replace(third, outputs={"flutter_mach": third.outputs["flutter_mach"]}))


def test_append_repairs_a_row_cut_off_by_a_kill(example1, tmp_path):
    path = tmp_path / "r.csv"
    EvaluationRecord(path, example1).add(_batch(example1, 3))
    with open(path, "ab") as fh:
        fh.write(b"2,0,optimizer,1.6,18.7")  # a kill in the middle of a row
    # while the row is unfinished, read_record leaves it out (pandas would read a short row)
    assert len(read_record(path)) == 3
    assert len(pd.read_csv(path)) == 4
    again = EvaluationRecord(path, example1, append=True)
    again.add(_batch(example1, 2, stage="check"))
    df = pd.read_csv(path)
    assert df["call"].tolist() == [1, 1, 1, 2, 2]
    assert df["stage"].tolist() == ["optimizer"] * 3 + ["check"] * 2
    assert df["tip_deflection [ft]"].tolist() == pytest.approx([1.0] * 5, rel=1e-15)  # 0.3048 m
    assert df["T [ft]"].tolist() == pytest.approx([1.6] * 5, rel=1e-15)


def test_a_new_record_replaces_an_old_file_and_append_checks_the_columns(example1, tmp_path):
    path = tmp_path / "r.csv"
    EvaluationRecord(path, example1).add(_batch(example1, 2))
    EvaluationRecord(path, example1).add(_batch(example1, 1))
    assert len(pd.read_csv(path)) == 1  # not appended: a new study
    other = EvaluationRecord(path, example1, ["flight.density"], append=True)
    with pytest.raises(FuzzyWingError, match="columns differ"):
        other.add(_batch(example1, 1, **{"flight.density": 1.0}))


def test_a_parameter_without_a_column_is_refused(example1, tmp_path):
    rec = EvaluationRecord(tmp_path / "r.csv", example1, ["flight.density"])
    with pytest.raises(FuzzyWingError, match="material.density"):
        rec.add(_batch(example1, 1, **{"material.density": 4500.0}))
    with pytest.raises(FuzzyWingError, match="not a parameter"):
        EvaluationRecord(tmp_path / "s.csv", example1, ["flight.densty"])


def test_tags_fill_their_column_inside_the_block_only(example1, tmp_path):
    rec = EvaluationRecord(tmp_path / "r.csv", example1, tags=("alpha",))
    with rec.tagged(alpha=0.25):
        rec.add(_batch(example1, 2))
    rec.add(_batch(example1, 1))
    df = pd.read_csv(tmp_path / "r.csv")
    assert df["alpha"].iloc[:2].tolist() == [0.25, 0.25] and np.isnan(df["alpha"].iloc[2])
    with pytest.raises(FuzzyWingError, match="unknown tag"):
        with rec.tagged(beta=1):
            pass


# -- the iteration log ------------------------------------------------------------------------

def test_iteration_log_at_info(example1, caplog):
    caplog.set_level(logging.INFO, logger="fuzzywing.study")
    res = optimize_deterministic(example1, StudyOptions(maxiter=2))
    lines = [r for r in caplog.records if r.name == "fuzzywing.study.deterministic"]
    assert lines and all(r.levelno == logging.INFO for r in lines)
    iterations = [r.getMessage() for r in lines if r.getMessage().startswith("iteration ")]
    assert len(iterations) == len(res.history)
    for i, (msg, fm) in enumerate(zip(iterations, res.history["flutter_mach"], strict=True)):
        assert msg.startswith(f"iteration {i}: flutter Mach {fm:.8g}, max violation "), msg
        assert ", step " in msg and ", evaluations " in msg
    done = [r.getMessage() for r in lines if r.getMessage().startswith("optimizer (sqp)")]
    assert len(done) == 1
    assert "KKT residual " in done[0] and done[0].endswith(f"evaluations {res.nfev}")


def test_iteration_log_carries_the_kkt_residual_of_each_iteration(example1, caplog):
    # the INFO line of iterate i gives the scaled stationarity of iteration i - 1, passed by
    # the optimizer's callback while it runs; the DEBUG lines list the optimizer's history
    # after the run: the two must agree row for row
    import re

    caplog.set_level(logging.DEBUG, logger="fuzzywing.study")
    optimize_deterministic(example1, StudyOptions(maxiter=3))
    msgs = [r.getMessage() for r in caplog.records if r.name == "fuzzywing.study.deterministic"]
    live = {}  # iteration j -> the residual the line of iterate j + 1 gave for it
    for s in msgs:
        m = re.search(r"^iteration (\d+):.*KKT residual of iteration (\d+) (\S+)$", s)
        if m and int(m[1]) >= 1 and m[3] != "nan":
            assert int(m[2]) == int(m[1]) - 1
            live[int(m[2])] = float(m[3])
    after = {int(m[1]): float(m[2]) for m in (
        re.search(r"^optimizer history: iteration (\d+), .*stationarity (\S+),", s)
        for s in msgs) if m}
    assert len(live) >= 2
    for it, kkt in live.items():
        assert np.isfinite(kkt)
        assert kkt == pytest.approx(after[it], rel=1e-3)  # %.3e in both lines


# -- progress bars ----------------------------------------------------------------------------

class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_bars_only_on_a_terminal(example1, capfd, monkeypatch):
    opts = StudyOptions(maxiter=2)
    optimize_deterministic(example1, opts)
    assert capfd.readouterr().err == ""  # stderr is not a terminal here
    # the same run with a terminal as stderr draws the optimizer's bar ...
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    optimize_deterministic(example1, opts)
    assert "deterministic optimizer" in terminal.getvalue()
    # ... unless the study is asked for none
    quiet = _Terminal()
    monkeypatch.setattr(sys, "stderr", quiet)
    optimize_deterministic(example1, opts.replace(progress=False))
    assert quiet.getvalue() == ""


# -- the command line -------------------------------------------------------------------------

def test_optimize_writes_the_record_into_out(tmp_path, monkeypatch, capsys):
    import json

    from fuzzywing.cli import main

    sizes = _spy_on_the_kernel(monkeypatch)
    main(["optimize", "example1", "--maxiter", "2", "--out", str(tmp_path), "--json"])
    df = pd.read_csv(tmp_path / "evaluations.csv")
    _assert_rows_are_the_kernel_calls(df, sizes)
    summary = json.loads((tmp_path / "result.json").read_text())
    assert df["stage"].isin(["start", "optimizer"]).sum() == summary["nfev"]
    assert df.iloc[-1]["flutter_mach"] == summary["flutter_mach"]
    # stderr holds the "wrote FILE" lines only, one per file written (no bar off a terminal)
    err = capsys.readouterr().err.splitlines()
    assert err == [f"wrote {tmp_path / name}"
                   for name in ("result.json", "history.csv", "evaluations.csv")]
