"""Kernel batches split over worker processes (fuzzywing.study.parallel)."""

from concurrent.futures import Executor, Future

import numpy as np
import pytest

from fuzzywing import load_problem
from fuzzywing.exceptions import FuzzyWingError
from fuzzywing.study.parallel import MIN_PIECE, Workers, kernel_outputs, worker_pool


class _CountingExecutor(Executor):
    """Runs tasks at once in this process and counts the samples of each piece it is sent.

    The splitting without processes; a submission is one piece ``(problem, x, params,
    options)``, the problem pickled.
    """

    def __init__(self):
        self.calls = []

    def submit(self, fn, /, *args, **kwargs):
        # uncertainty.submit_tasks sends groups of tasks (blob, x, params, options)
        self.calls.append(sum(task[1].shape[0] for task in args[2]))
        f = Future()
        f.set_result(fn(*args, **kwargs))
        return f


def _assert_same(got, want):
    # a sample's outputs do not depend on the other samples of its batch
    assert got.keys() == want.keys()
    for k in want:
        np.testing.assert_allclose(got[k], want[k], rtol=1e-10, err_msg=k)  # rounding


def _batch(b, seed=0):
    prob = load_problem("example1")
    rng = np.random.default_rng(seed)
    x = prob.design.x0 * (1 + 0.02 * rng.uniform(-1, 1, (b, 2)))
    params = {"material.youngs_modulus": prob.value("material.youngs_modulus")
              * (1 + 0.01 * rng.standard_normal(b)),
              "flight.density": prob.value("flight.density")}  # a float is passed to all
    return prob, x, params


def test_pieces_join_in_order_and_equal_one_batch():
    prob, x, params = _batch(2 * MIN_PIECE + 5)
    ex = _CountingExecutor()
    split = kernel_outputs(prob, x, params, workers=Workers(ex, 3),
                           options={"flutter_modes": 4})
    whole = kernel_outputs(prob, x, params, options={"flutter_modes": 4})
    assert len(ex.calls) == 2 and sum(ex.calls) == x.shape[0]  # 37 samples: 2 pieces of >= 16
    _assert_same(split, whole)


def test_small_batches_stay_in_this_process():
    prob, x, params = _batch(MIN_PIECE + 3)
    ex = _CountingExecutor()
    kernel_outputs(prob, x, params, workers=Workers(ex, 2))
    assert ex.calls == []


def test_worker_pool_of_processes_gives_the_serial_outputs():
    # real spawned processes with single-threaded BLAS; the parent's variables are restored
    import os

    before = os.environ.get("OPENBLAS_NUM_THREADS")
    prob, x, params = _batch(2 * MIN_PIECE, seed=1)
    with worker_pool(2) as workers:
        assert os.environ.get("OPENBLAS_NUM_THREADS") == before
        pooled = kernel_outputs(prob, x, params, workers=workers)
        pids = {f.result() for f in [workers.executor.submit(os.getpid) for _ in range(4)]}
        assert os.getpid() not in pids
    _assert_same(pooled, kernel_outputs(prob, x, params))


def test_bad_worker_counts_are_refused():
    with pytest.raises(FuzzyWingError, match="positive"):
        with worker_pool(0):
            pass
    with pytest.raises(FuzzyWingError, match=">= 1"):
        Workers(_CountingExecutor(), 0)
    with worker_pool(1) as none:
        assert none is None


def test_interval_study_on_workers_equals_the_serial_one():
    # the sensitivity method's boxes are small: they run whole, one per worker
    from fuzzywing.study import StudyOptions
    from fuzzywing.study.interval import optimize_interval

    prob = load_problem("example1")
    # (the two design tolerances only, and no sign re-check on the way: few analyses per box)
    opts = StudyOptions(propagation="sensitivity", maxiter=2, recheck_samples=64,
                        uncertain="none", propagation_options={"check": False})
    serial = optimize_interval(prob, opts)
    with worker_pool(2) as workers:
        pooled = optimize_interval(prob, opts, workers=workers)
    np.testing.assert_allclose(pooled.x, serial.x, rtol=1e-12)
    assert pooled.objective == pytest.approx(serial.objective, rel=1e-12)
    assert pooled.nfev == serial.nfev
