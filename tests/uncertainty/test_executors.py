"""Same seed, same results: serial, thread pool and a Dask LocalCluster with 2 workers."""

from __future__ import annotations

from concurrent.futures import CancelledError, ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest
from scipy import stats
from uncertainty_models import cantilever

from uncertainty import FuzzyAlphaCut, InputError, MonteCarlo, TriangularFuzzy, propagate
from uncertainty.executors import chunk_slices, resolve_executor, run_tasks, worker_count

INPUTS = {"a": stats.norm(1.0, 0.3), "b": stats.uniform(0.0, 2.0)}


def nonlinear(d):
    return {"y": np.sin(d["a"]) * d["b"] ** 2, "z": d["a"] + d["b"]}


FUZZY = {
    "E": TriangularFuzzy(190e9, 200e9, 210e9),
    "P": TriangularFuzzy(900.0, 1000.0, 1100.0),
    "L": 1.0,
    "I": 1e-6,
}


def _runs(executor):
    out = {}
    for sampler in ("random", "lhs", "sobol"):
        r = propagate(nonlinear, INPUTS, MonteCarlo(n=4000, sampler=sampler, seed=42,
                                                    chunk_size=500, executor=executor,
                                                    progress=False))
        out[sampler] = r.samples.to_numpy()
    f = propagate(cantilever, FUZZY, FuzzyAlphaCut(levels=3, method="vertex", executor=executor,
                                                   chunk_size=2, progress=False))
    out["fuzzy"] = f.to_frame()[["lower", "upper"]].to_numpy()
    return out


def test_thread_and_process_pools_match_serial():
    serial = _runs(None)
    pools = [lambda: ThreadPoolExecutor(max_workers=1), lambda: ThreadPoolExecutor(max_workers=3),
             lambda: ProcessPoolExecutor(max_workers=2)]
    for make in pools:
        with make() as ex:
            pooled = _runs(ex)
        for key, arr in serial.items():
            np.testing.assert_array_equal(pooled[key], arr, err_msg=f"{key} {type(ex).__name__}")


def test_chunking_and_executor_functions():
    assert chunk_slices(10, 4) == [slice(0, 4), slice(4, 8), slice(8, 10)]
    with pytest.raises(InputError, match="chunk_size"):
        chunk_slices(10, 0)
    with pytest.raises(InputError, match="Executor"):
        resolve_executor("threads")
    assert run_tasks(pow, [(2, 3), (3, 2)], None, progress=False) == [8, 9]
    # progress bar on: same results, and it can be switched off
    assert run_tasks(pow, [(2, 3), (3, 2)], None, progress=True) == [8, 9]
    # shared leading arguments
    assert run_tasks(pow, [(3,), (2,)], None, shared=(2,), progress=False) == [8, 4]
    with ThreadPoolExecutor(2) as ex:
        assert run_tasks(pow, [(3,), (2,)], ex, shared=(2,), progress=False) == [8, 4]
        assert worker_count(ex) == 2
        # 23 tasks on 2 workers go out as 8 groups of consecutive tasks, results in order
        assert run_tasks(pow, [(k,) for k in range(23)], ex, shared=(3,)) == [3**k for k in range(23)]
    assert worker_count(object()) is None


def test_dask_local_cluster_matches_serial():
    distributed = pytest.importorskip("distributed")
    serial = _runs(None)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            assert len(client.scheduler_info()["workers"]) == 2
            dask_runs = _runs(client.get_executor())
            client_runs = _runs(client)  # a Client is accepted directly too
    for key, arr in serial.items():
        np.testing.assert_array_equal(dask_runs[key], arr, err_msg=key)
        np.testing.assert_array_equal(client_runs[key], arr, err_msg=key)


def test_process_pool_runs_spawned_single_threaded_workers():
    import os

    from uncertainty import InputError, process_pool

    before = os.environ.get("OPENBLAS_NUM_THREADS")
    with process_pool(1) as pool:
        assert os.environ.get("OPENBLAS_NUM_THREADS") == before  # this process's are restored
        pid = pool.submit(os.getpid).result()
        env = pool.submit(os.getenv, "OPENBLAS_NUM_THREADS").result()
    assert pid != os.getpid() and env == "1"
    with pytest.raises(InputError, match="positive integer"):
        with process_pool(0):
            pass


def _warm_up():
    """Run in each worker of a pool as it starts (module level: it is pickled)."""
    import os

    os.environ["UNCERTAINTY_TEST_WARMED"] = str(os.getpid())


def _environment():
    import os

    return dict(os.environ)


def test_process_pool_workers_start_warmed_up_with_their_environment():
    import os

    from uncertainty import process_pool
    from uncertainty.executors import REUSE_MEMORY_ENV, WORKER_ENV

    assert set(REUSE_MEMORY_ENV) <= set(WORKER_ENV)
    before = {k: os.environ.get(k) for k in WORKER_ENV}
    with process_pool(2, warm_up=_warm_up) as pool:
        # the block is entered with the processes started, not necessarily ready
        assert len(pool._processes) == 2
        assert {k: os.environ.get(k) for k in WORKER_ENV} == before
        seen = [pool.submit(_environment).result() for _ in range(8)]
    for env in seen:
        assert {k: env.get(k) for k in WORKER_ENV} == WORKER_ENV
        assert env["UNCERTAINTY_TEST_WARMED"] != str(os.getpid())  # each worker ran it
    assert "UNCERTAINTY_TEST_WARMED" not in os.environ


def _slow_square(delay, k):
    """k^2 after ``delay`` seconds (module level: picklable)."""
    import time

    time.sleep(delay)
    return k * k


def test_submitted_tasks_return_in_task_order_and_can_be_withdrawn():
    import threading

    from uncertainty import submit_tasks

    # one worker thread: the submissions queue behind the first, so the caller can send more
    # work (and withdraw it) before it waits; the results come in task order, whichever
    # finished first, and are those of run_tasks (the same groups)
    with ThreadPoolExecutor(max_workers=1) as ex:
        gate = threading.Event()
        first = ex.submit(gate.wait)  # holds the only worker until released
        sent = submit_tasks(_slow_square, [(k,) for k in range(6)], ex, shared=(0.0,))
        later = submit_tasks(_slow_square, [(k,) for k in range(3)], ex, shared=(0.0,))
        later.cancel()  # not started: withdrawn
        gate.set()
        first.result()
        assert sent.result() == [k * k for k in range(6)]
        assert sent.result() == run_tasks(_slow_square, [(k,) for k in range(6)], ex,
                                          shared=(0.0,))
        with pytest.raises(CancelledError):
            later.result()
    with pytest.raises(InputError, match="needs an executor"):
        submit_tasks(_slow_square, [(1,)], None)
