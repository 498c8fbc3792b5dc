"""Kernel batches of a study split over worker processes.

A study evaluates the kernel on batches: the Monte Carlo sample of every design the optimizer
tries, the vertices of an interval box, the 10^4 points of a final re-check. Each sample is
independent (the kernel is a pure function, vectorized over samples), so a batch can be cut into
pieces that run in separate processes and be joined again in order; on a machine with ``p``
cores that divides the time of the large batches by nearly ``p``. The results agree with one
process to rounding: the per-sample arithmetic is the same, only batched reductions may sum in
another order.

:func:`worker_pool` starts the processes (``spawn``, with single-threaded BLAS in each: the
kernel's matrices are small, and threaded BLAS in several processes would oversubscribe the
cores); :func:`kernel_outputs` is :func:`~fuzzywing.kernel.analyze` followed by
:func:`~fuzzywing.study.model.response_outputs`, split over the workers when the batch is large
enough to pay for the transfer.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Iterator, Mapping
from concurrent.futures import Executor, ProcessPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzywing.exceptions import FuzzyWingError
from fuzzywing.kernel import analyze
from fuzzywing.problem import Problem
from fuzzywing.study.model import response_outputs

__all__ = ["MIN_PIECE", "Workers", "kernel_outputs", "study_workers", "worker_pool"]

#: Fewest samples per piece: a smaller batch runs in the calling process (the transfer and the
#: kernel's per-call overhead would eat the gain).
MIN_PIECE = 16

#: Thread counts of the numeric libraries in a worker process.
_SINGLE_THREAD = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@dataclass(frozen=True)
class Workers:
    """An executor and the number of pieces a batch is cut into (its worker count).

    Attributes
    ----------
    executor : concurrent.futures.Executor
        Runs the pieces (a process pool from :func:`worker_pool`, or a Dask client's
        ``get_executor()``).
    count : int
        Pieces per batch, >= 1.
    min_piece : int
        Fewest samples per piece (default :data:`MIN_PIECE`, for kernels of a few milliseconds
        per sample; 1 suits the finite-element wing, whose analysis costs about 0.1 s).
    """

    executor: Executor
    count: int
    min_piece: int = MIN_PIECE

    def __post_init__(self) -> None:
        if int(self.count) < 1:
            raise FuzzyWingError(f"worker count must be >= 1, got {self.count}")
        if int(self.min_piece) < 1:
            raise FuzzyWingError(f"min_piece must be >= 1, got {self.min_piece}")


def _ready() -> int:
    return os.getpid()


@contextmanager
def worker_pool(count: int, min_piece: int = MIN_PIECE) -> Iterator[Workers | None]:
    """``count`` worker processes for the duration of the block (``None`` for one).

    The workers are started at once, with the thread-count variables of the numeric libraries
    set to one for them only (the variables of this process are restored).
    """
    count = int(count)
    if count < 1:
        raise FuzzyWingError(f"workers must be a positive integer, got {count}")
    if count == 1:
        yield None
        return
    saved = {k: os.environ.get(k) for k in _SINGLE_THREAD}
    os.environ.update(_SINGLE_THREAD)
    try:
        pool = ProcessPoolExecutor(count, mp_context=multiprocessing.get_context("spawn"))
        # a pool starts its processes as tasks arrive while none is idle: several quick tasks
        # at once start all of them now, while the variables are set
        for f in [pool.submit(_ready) for _ in range(2 * count)]:
            f.result()
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    try:
        yield Workers(pool, count, min_piece)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


@contextmanager
def study_workers(workers: Workers | None, count: int) -> Iterator[Workers | None]:
    """The caller's ``workers`` if given, else a pool of ``count`` for the block."""
    if workers is not None:
        yield workers
        return
    with worker_pool(count) as pool:
        yield pool


def _outputs_task(problem: Problem, x: np.ndarray, params: Mapping[str, np.ndarray],
                  options: Mapping[str, Any] | None) -> dict[str, np.ndarray]:
    return response_outputs(analyze(problem, x=x, params=params,
                                    options=dict(options) if options else None))


def kernel_outputs(problem: Problem, x: np.ndarray, params: Mapping[str, Any] | None = None,
                   *, options: Mapping[str, Any] | None = None,
                   workers: Workers | None = None) -> dict[str, np.ndarray]:
    """Float outputs (B,) of the kernel at designs ``x`` (B, n_x) with ``params`` [SI].

    Parameters
    ----------
    problem : Problem
        The problem.
    x : numpy.ndarray, shape (B, n_x)
        Designs [SI].
    params : Mapping[str, array_like], optional
        Parameters by dotted key: floats or arrays (B,) [SI].
    options : Mapping, optional
        Overrides of the problem's options.
    workers : Workers, optional
        Split the batch into ``workers.count`` pieces (of at least ``workers.min_piece``
        samples) run by ``workers.executor``; ``None`` runs it here.

    Returns
    -------
    dict
        :func:`~fuzzywing.study.model.response_outputs` of the batch.
    """
    x = np.atleast_2d(np.asarray(x, float))
    b = x.shape[0]
    params = dict(params or {})
    pieces = 1 if workers is None else min(workers.count, b // workers.min_piece)
    if pieces <= 1:
        return _outputs_task(problem, x, params, options)
    assert workers is not None
    bounds = np.linspace(0, b, pieces + 1).round().astype(int)
    futures = []
    for lo, hi in zip(bounds[:-1], bounds[1:], strict=True):
        part = {k: (np.asarray(v)[lo:hi] if np.ndim(v) == 1 and np.shape(v)[0] == b else v)
                for k, v in params.items()}
        futures.append(workers.executor.submit(_outputs_task, problem, x[lo:hi], part, options))
    results = [f.result() for f in futures]
    return {k: np.concatenate([r[k] for r in results]) for k in results[0]}
