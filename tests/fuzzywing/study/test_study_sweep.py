"""The alpha sweep: resumable after a kill with identical results; alpha = 1 is deterministic."""

import json
import shutil

import numpy as np
import pytest

from fuzzywing.exceptions import FuzzyWingError
from fuzzywing.study import StudyOptions, optimize_deterministic
from fuzzywing.study.sweep import level_path, nested_lower_bounds, run_sweep

# Cheap settings: only the design tolerances are uncertain (4 vertices per design).
OPTS = StudyOptions(uncertain="none", recheck_samples=200, maxiter=30)
ALPHAS = (0.0, 0.5, 1.0)


class Killed(Exception):
    pass


@pytest.fixture(scope="module")
def full(example1, tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep_full")
    return run_sweep(example1, ALPHAS, OPTS, out=out, progress=False)


def test_killed_sweep_resumes_to_the_same_results(example1, full, tmp_path):
    def kill_after_second(alpha, summary):
        if alpha == ALPHAS[1]:
            raise Killed

    with pytest.raises(Killed):
        run_sweep(example1, ALPHAS, OPTS, out=tmp_path, progress=False,
                  on_level=kill_after_second)
    assert level_path(tmp_path, ALPHAS[0]).exists() and level_path(tmp_path, ALPHAS[1]).exists()
    assert not level_path(tmp_path, ALPHAS[2]).exists()
    resumed = run_sweep(example1, ALPHAS, OPTS, out=tmp_path, resume=True, progress=False)
    assert resumed.computed == (ALPHAS[2],)  # the finished levels were not recomputed
    for a, b in zip(full.levels, resumed.levels, strict=True):
        assert a["x"] == b["x"]
        assert a["flutter_mach"] == b["flutter_mach"]
    assert (tmp_path / "sweep.csv").exists() and (tmp_path / "level_0.5.csv").exists()


def test_resume_refuses_other_options(example1, full, tmp_path):
    run_sweep(example1, (1.0,), OPTS, out=tmp_path, progress=False)
    with pytest.raises(FuzzyWingError, match="cannot resume"):
        run_sweep(example1, (1.0,), OPTS.replace(maxiter=5), out=tmp_path, resume=True,
                  progress=False)


def test_alpha_one_level_is_the_deterministic_optimum(example1, full):
    det = optimize_deterministic(example1, OPTS)
    top = full.levels[-1]
    np.testing.assert_allclose(top["x_si"], det.x, rtol=1e-6)
    assert top["flutter_mach"][0] == pytest.approx(det.objective, rel=1e-9)


def test_cuts_nest(full):
    # lower bound of the optimum's flutter interval rises with alpha; intervals shrink to the
    # crisp value; every design box of level a contains the alpha = 1 design (tolerance boxes
    # about optima that move less than the tolerance)
    assert nested_lower_bounds(full)
    cuts = full.flutter_cuts()
    assert np.all(cuts["hi"] >= cuts["lo"])
    assert cuts["hi"].iloc[-1] == cuts["lo"].iloc[-1]
    widths = (cuts["hi"] - cuts["lo"]).to_numpy()
    assert np.all(np.diff(widths) <= 1e-9)


def test_manifest_records_seeds_and_options(full):
    manifest = json.loads((full.out / "manifest.json").read_text())
    assert manifest["options"]["seed"] == OPTS.seed
    assert manifest["alphas"] == list(ALPHAS)


def test_thread_pool_gives_the_serial_results(example1, full, tmp_path):
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(2) as pool:
        par = run_sweep(example1, ALPHAS, OPTS, out=tmp_path, executor=pool, progress=False)
    for a, b in zip(full.levels, par.levels, strict=True):
        assert a["x"] == b["x"]


def test_bad_alphas(example1):
    with pytest.raises(FuzzyWingError, match="alpha levels must lie in"):
        run_sweep(example1, (0.0, 1.5), OPTS, progress=False)


def test_dask_levels_use_the_loaded_problem_after_its_file_is_gone(full, tmp_path):
    # the workers rebuild the problem from its pickled text, not from the path: the file is
    # edited and then removed after loading, and the levels equal the serial ones
    distributed = pytest.importorskip("distributed")
    from importlib.resources import files

    import fuzzywing

    path = tmp_path / "p.toml"
    text = (files("fuzzywing") / "problems" / "example1.toml").read_text()
    path.write_text(text)
    prob = fuzzywing.load_problem(path)
    path.write_text(text.replace('density = "7.36e-4 lbf*s**2/ft**4"',
                                 'density = "3.68e-2 lbf*s**2/ft**4"', 1))
    path.unlink()
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        par = run_sweep(prob, (0.0, 1.0), OPTS, executor=client.get_executor(), progress=False)
    serial = dict(zip(full.alphas, full.levels, strict=True))
    for a, lv in zip(par.alphas, par.levels, strict=True):
        assert lv["x"] == serial[a]["x"]


def test_a_folder_holding_a_sweep_is_refused_without_resume(example1, full, tmp_path):
    # two runs with other options into one folder once mixed their results: the manifest said
    # maxiter 5, the levels 30, and --resume loaded them as done
    shutil.copytree(full.out, tmp_path, dirs_exist_ok=True)
    with pytest.raises(FuzzyWingError, match="holds the results of a sweep already"):
        run_sweep(example1, (1.0,), OPTS.replace(maxiter=5), out=tmp_path, progress=False)
    with pytest.raises(FuzzyWingError, match="holds the results of a sweep already"):
        run_sweep(example1, (1.0,), OPTS, out=tmp_path, progress=False)


def test_distinct_levels_never_share_a_file(tmp_path):
    # a 4-decimal name gave 1 and 0.99999 the same file
    names = {level_path(tmp_path, a).name for a in (1.0, 0.99999, 0.999999, 1e-5, 0.0, 0.5)}
    assert len(names) == 6
    assert level_path(tmp_path, 0.5).name == "level_0.5.json"


@pytest.mark.parametrize("damage", ["truncated", "empty", "other_run", "not_an_object"])
def test_a_damaged_level_file_is_recomputed_and_nothing_else_is_lost(example1, full, tmp_path,
                                                                    damage, caplog):
    shutil.copytree(full.out, tmp_path, dirs_exist_ok=True)
    bad = level_path(tmp_path, ALPHAS[1])
    good = level_path(tmp_path, ALPHAS[0])
    text = bad.read_text()
    bad.write_text({"truncated": text[: len(text) // 2], "empty": "",
                    "other_run": text.replace('"fingerprint": "', '"fingerprint": "0'),
                    "not_an_object": "[1, 2]"}[damage])
    before = good.read_text()
    with caplog.at_level("WARNING", logger="fuzzywing.study.sweep"):
        again = run_sweep(example1, ALPHAS, OPTS, out=tmp_path, resume=True, progress=False)
    assert again.computed == (ALPHAS[1],)
    assert bad.name in caplog.text
    assert good.read_text() == before  # the sound levels are kept as they were
    assert again.levels[1]["x"] == full.levels[1]["x"]


def test_an_unreadable_manifest_is_rebuilt(example1, full, tmp_path, caplog):
    shutil.copytree(full.out, tmp_path, dirs_exist_ok=True)
    (tmp_path / "manifest.json").write_text('{"fingerprint": ')
    with caplog.at_level("WARNING", logger="fuzzywing.study.sweep"):
        again = run_sweep(example1, ALPHAS, OPTS, out=tmp_path, resume=True, progress=False)
    assert again.computed == ()  # the levels carry their own fingerprint: kept
    assert "manifest.json" in caplog.text
    assert json.loads((tmp_path / "manifest.json").read_text())["alphas"] == list(ALPHAS)


def _children(pid):
    """Pids of the live processes whose parent is ``pid`` (from /proc)."""
    import os
    from pathlib import Path

    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid and fields[0] != "Z":
            out.append(int(stat.parent.name))
    return [p for p in out if p != os.getpid()]


def _alive(pid):
    import os

    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    from pathlib import Path

    try:  # a zombie has exited, only its entry is left
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.skipif(not __import__("pathlib").Path("/proc/self/stat").exists(),
                    reason="reads the process table from /proc")
def test_a_killed_sweep_with_workers_leaves_no_process_and_resumes(tmp_path):
    # SIGKILL gives the parent no chance to shut its pool down; the workers once stayed
    # blocked on their queue for ever
    import signal
    import subprocess
    import sys
    import time

    args = [sys.executable, "-m", "fuzzywing", "sweep", "example1", "--alphas", "0,1",
            "--out", str(tmp_path), "--workers", "2", "--uncertain", "none", "--maxiter", "30",
            "--recheck-samples", "200", "--no-progress"]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    workers = []
    while time.monotonic() < deadline and len(workers) < 2 and proc.poll() is None:
        time.sleep(0.2)
        workers = _children(proc.pid)
    assert proc.poll() is None and len(workers) >= 2, "the sweep's workers did not start"
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and any(_alive(p) for p in workers):
        time.sleep(0.2)
    assert not any(_alive(p) for p in workers), "worker processes outlived their parent"
    done = subprocess.run(args + ["--resume"], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    for a in (0.0, 1.0):
        assert level_path(tmp_path, a).exists()
