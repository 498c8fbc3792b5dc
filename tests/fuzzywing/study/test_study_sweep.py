"""The alpha sweep: resumable after a kill with identical results; alpha = 1 is deterministic."""

import json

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
    assert (tmp_path / "sweep.csv").exists() and (tmp_path / "level_0.5000.csv").exists()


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
