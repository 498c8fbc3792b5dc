"""Speed of the studies: compare_methods (both examples, full settings) and alpha sweeps.

Figures: ``compare_example1_seconds`` (target <= 60 s) and ``compare_example2_seconds`` (target
<= 900 s), both with the script's default of one worker process per core; the 5-level Example 1
sweep (target <= 120 s) three ways: ``sweep5_example1_seconds`` (levels in turn, kernel batches
on one worker process per core), ``sweep5_example1_one_process_seconds`` (everything in this
process, the serial reference) and ``sweep5_example1_dask2_seconds`` (a Dask LocalCluster with
2 worker processes on loopback, levels in parallel), with the speed-ups over the serial run.
Set ``FUZZYWING_BENCH_SKIP_EXAMPLE2=1`` to leave out the long Example 2 run.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _timed(args: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, *args], cwd=ROOT, check=True, capture_output=True)
    return round(time.perf_counter() - t0, 2)


def run() -> dict[str, float | str]:
    import fuzzywing
    from fuzzywing.study import StudyOptions
    from fuzzywing.study.sweep import run_sweep

    out: dict[str, float | str] = {}
    with tempfile.TemporaryDirectory() as tmp:
        out["compare_example1_seconds"] = _timed(
            ["scripts/compare_methods.py", "--example", "1", "--out", f"{tmp}/e1"])
        if not os.environ.get("FUZZYWING_BENCH_SKIP_EXAMPLE2"):
            out["compare_example2_seconds"] = _timed(
                ["scripts/compare_methods.py", "--example", "2", "--out", f"{tmp}/e2"])
        problem = fuzzywing.load_problem("example1")
        alphas = (0.0, 0.25, 0.5, 0.75, 1.0)
        cores = os.cpu_count() or 1
        t0 = time.perf_counter()
        run_sweep(problem, alphas, StudyOptions(workers=cores), out=f"{tmp}/s0", progress=False)
        out["sweep5_example1_seconds"] = round(time.perf_counter() - t0, 2)
        t0 = time.perf_counter()
        run_sweep(problem, alphas, out=f"{tmp}/s1", progress=False)
        serial = time.perf_counter() - t0
        out["sweep5_example1_one_process_seconds"] = round(serial, 2)
        out["sweep5_workers_speedup"] = round(serial / out["sweep5_example1_seconds"], 2)
        try:
            from distributed import Client, LocalCluster
        except ImportError:  # pragma: no cover
            out["sweep5_example1_dask2_seconds"] = "distributed not installed"
            return out
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          host="127.0.0.1", dashboard_address=None) as cluster, \
                Client(cluster) as client:
            client.run(lambda: None)  # workers up before the clock starts
            t0 = time.perf_counter()
            run_sweep(problem, alphas, out=f"{tmp}/s2", executor=client.get_executor(),
                      progress=False)
            dask = time.perf_counter() - t0
        out["sweep5_example1_dask2_seconds"] = round(dask, 2)
        out["sweep5_dask_speedup"] = round(serial / dask, 2)
    return out
