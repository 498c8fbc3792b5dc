"""Speed of the uncertainty package.

Figures (targets from the package's issue):
- interval_mul_ratio: Interval multiply of 10^6 elements over float multiply (target <= 25).
- mc_overhead_s_<sampler>: wall time of a 10^5-sample Monte Carlo run of a trivial model
  (target <= 0.5 s): sampling, inverse CDFs, chunking and the result object.
- dask_speedup: serial time over Dask (LocalCluster, 2 worker processes) time for a Monte Carlo
  run of 100 chunks whose model burns 10 ms of CPU per chunk (target >= 1.5); cluster start
  excluded. The same with a model that sleeps 10 ms instead (executor overhead without
  competition for the cores), for Dask and for a 2-thread pool.
"""

from __future__ import annotations

import time

import numpy as np
from scipy import stats

from uncertainty import Interval, MonteCarlo, propagate


def _best(fn, repeat: int = 5) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def _interval_figures() -> dict[str, float]:
    rng = np.random.default_rng(0)
    n = 10**6
    a = rng.uniform(-1, 1, n)
    b = rng.uniform(-1, 1, n)
    x = Interval(np.minimum(a, b), np.maximum(a, b))
    c = rng.uniform(-1, 1, n)
    d = rng.uniform(-1, 1, n)
    y = Interval(np.minimum(c, d), np.maximum(c, d))
    t_float = _best(lambda: a * c, 30)
    t_mul = _best(lambda: x * y, 30)
    t_add = _best(lambda: x + y, 10)
    t_exp = _best(lambda: np.exp(x), 5)
    t_fexp = _best(lambda: np.exp(a), 5)
    return {
        "float_mul_ms": round(t_float * 1e3, 3),
        "interval_mul_ms": round(t_mul * 1e3, 3),
        "interval_mul_ratio": round(t_mul / t_float, 2),
        "interval_add_ratio": round(t_add / t_float, 2),
        "interval_exp_ratio": round(t_exp / t_fexp, 2),
    }


def _mc_figures() -> dict[str, float]:
    inputs = {"x": stats.norm(0.0, 1.0), "y": stats.uniform(0.0, 1.0)}

    def trivial(d):
        return {"z": d["x"] + d["y"]}

    out = {}
    for sampler in ("random", "lhs", "sobol"):
        mode = MonteCarlo(n=100_000, sampler=sampler, seed=1, progress=False)
        t = _best(lambda m=mode: propagate(trivial, inputs, m), 3)
        out[f"mc_overhead_s_{sampler}"] = round(t, 4)
    return out


class _Spin:
    """A model taking a fixed time per call (one call per chunk).

    ``cpu=True`` burns that much CPU time of its own thread (``time.thread_time``), holding the
    GIL: a CPU-bound model, timed in CPU seconds so that other jobs on the machine slow it down
    as they would a real computation. ``cpu=False`` sleeps, which isolates the overhead of the
    executor machinery from competition for the cores.
    """

    def __init__(self, seconds: float, cpu: bool = True) -> None:
        self.seconds = seconds
        self.cpu = cpu

    def __call__(self, d):
        if self.cpu:
            t0 = time.thread_time()
            acc = 0.0
            while time.thread_time() - t0 < self.seconds:
                acc += 1.0
        else:
            time.sleep(self.seconds)
        return {"z": d["x"] * 1.0}


def _burn(seconds: float) -> float:
    t0 = time.thread_time()
    while time.thread_time() - t0 < seconds:
        pass
    return seconds


def _available_parallelism() -> float:
    """Speed-up of two plain processes over one on 0.5 s of CPU each: the bound for Dask here.

    2 on an idle 2-core machine; 1 when other jobs already keep one core busy.
    """
    import multiprocessing as mp

    ctx = mp.get_context("fork")  # fork: the target needs no pickling (this file is no module)

    def two() -> None:
        procs = [ctx.Process(target=_burn, args=(0.5,)) for _ in range(2)]
        for p in procs:
            p.start()
        for p in procs:
            p.join()

    t_one = _best(lambda: _burn(0.5), 2)
    t_two = _best(two, 2)
    return 2 * t_one / t_two


def _dask_figures() -> dict[str, float | str]:
    try:
        import distributed
    except ImportError:
        return {"dask_speedup": "distributed not installed"}
    from concurrent.futures import ThreadPoolExecutor

    inputs = {"x": stats.norm(0.0, 1.0)}
    n_chunks = 100
    chunk = 100

    def run(model, executor):
        mode = MonteCarlo(n=n_chunks * chunk, seed=3, chunk_size=chunk, executor=executor,
                          progress=False)
        return propagate(model, inputs, mode)

    cpu, sleep = _Spin(0.010, cpu=True), _Spin(0.010, cpu=False)
    t_serial = _best(lambda: run(cpu, None), 3)
    t_serial_sleep = _best(lambda: run(sleep, None), 3)
    with ThreadPoolExecutor(max_workers=2) as pool:
        t_threads_sleep = _best(lambda: run(sleep, pool), 3)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            ex = client.get_executor()
            run(cpu, ex)  # warm-up: ships the model and imports on the workers
            t_dask = _best(lambda: run(cpu, ex), 3)
            t_dask_sleep = _best(lambda: run(sleep, ex), 3)
            same = bool(np.array_equal(run(cpu, ex).outputs["z"], run(cpu, None).outputs["z"]))
    return {
        "available_parallelism_2proc": round(_available_parallelism(), 2),
        "dask_serial_s": round(t_serial, 3),
        "dask_2workers_s": round(t_dask, 3),
        "dask_speedup": round(t_serial / t_dask, 2),
        "dask_speedup_sleep_model": round(t_serial_sleep / t_dask_sleep, 2),
        "threads_speedup_sleep_model": round(t_serial_sleep / t_threads_sleep, 2),
        "dask_same_results": str(same),
    }


def run() -> dict[str, float | int | str]:
    figures: dict[str, float | int | str] = {}
    figures.update(_interval_figures())
    figures.update(_mc_figures())
    figures.update(_dask_figures())
    return figures
