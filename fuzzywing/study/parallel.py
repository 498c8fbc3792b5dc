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
cores); they import the kernel while the study starts. :func:`kernel_outputs` is
:func:`~fuzzywing.kernel.analyze` followed by :func:`~fuzzywing.study.model.response_outputs`,
split over the workers when the batch is large enough to pay for the transfer;
:func:`kernel_batches` does the same for a sequence of batches (a re-check sample cut into
batches for its progress bar), the pieces of the next batches sent before one is awaited, so
that the workers do not wait for this process between two batches. They are the one place
where the study layer calls the kernel, so they report every call to the study's record
(:mod:`fuzzywing.study.record`), in the calling process, once the pieces are joined.

A worker receives the problem as its pickle and rebuilds it once (:func:`problem_from_blob`):
rebuilding parses the problem file, which would otherwise be done for every piece.
"""

from __future__ import annotations

import itertools
import pickle
from collections import OrderedDict, deque
from collections.abc import Iterable, Iterator, Mapping
from concurrent.futures import Executor
from contextlib import contextmanager
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from fuzzywing.exceptions import FuzzyWingError
from fuzzywing.kernel import analyze
from fuzzywing.problem import Problem
from fuzzywing.study import record
from fuzzywing.study.model import output_units, response_outputs
from uncertainty import SubmittedTasks, process_pool, submit_tasks

__all__ = ["AHEAD", "MIN_PIECE", "CallMemo", "Workers", "kernel_batches", "kernel_outputs",
           "problem_blob", "problem_from_blob", "study_workers", "worker_pool"]

#: Fewest samples per piece: a smaller batch runs in the calling process (the transfer and the
#: kernel's per-call overhead would eat the gain).
MIN_PIECE = 16

#: Batches :func:`kernel_batches` sends beyond the one it awaits: enough that the workers find
#: the next batch queued when they finish one, few enough that the outputs waiting to be
#: joined stay small.
AHEAD = 2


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


def _warm_up() -> None:
    """A worker's start: import this module, and with it the kernel and the study layer.

    Unpickling this function imports them, so the body has nothing left to do. The kernel's
    analyses are left to the first call, which imports them as in the parent process: the
    order they are imported in is the order of the kernel's outputs.
    """


@contextmanager
def worker_pool(count: int, min_piece: int = MIN_PIECE) -> Iterator[Workers | None]:
    """``count`` worker processes for the duration of the block (``None`` for one).

    :func:`uncertainty.process_pool`: spawned processes with single-threaded BLAS, which
    import the kernel as they start, while the block goes on.
    """
    count = int(count)
    if count < 1:
        raise FuzzyWingError(f"workers must be a positive integer, got {count}")
    if count == 1:
        yield None
        return
    with process_pool(count, warm_up=_warm_up) as pool:
        yield Workers(pool, count, min_piece)


@contextmanager
def study_workers(workers: Workers | None, count: int) -> Iterator[Workers | None]:
    """The caller's ``workers`` if given, else a pool of ``count`` for the block."""
    if workers is not None:
        yield workers
        return
    with worker_pool(count) as pool:
        yield pool


def problem_blob(problem: Problem) -> bytes:
    """``problem`` pickled, as a task sends it to a worker (:func:`problem_from_blob`)."""
    return pickle.dumps(problem)


@lru_cache(maxsize=8)
def problem_from_blob(blob: bytes) -> Problem:
    """The problem pickled as ``blob``, rebuilt once per process and then reused.

    A problem pickles as its file's text (:meth:`fuzzywing.problem.Problem.__reduce__`), so
    rebuilding it parses the file again: some milliseconds, which every piece sent to a worker
    would pay. The kernel does not change a problem, so one rebuilt problem serves every piece.
    """
    problem: Problem = pickle.loads(blob)
    return problem


def _outputs_task(problem: Problem, x: np.ndarray, params: Mapping[str, np.ndarray],
                  options: Mapping[str, Any] | None
                  ) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """The outputs of one piece and their paper units (for the record)."""
    resp = analyze(problem, x=x, params=params, options=dict(options) if options else None)
    return response_outputs(resp), output_units(resp)


def _piece_task(blob: bytes, x: np.ndarray, params: Mapping[str, np.ndarray],
                options: Mapping[str, Any] | None
                ) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """:func:`_outputs_task` in a worker, of the problem pickled as ``blob``."""
    return _outputs_task(problem_from_blob(blob), x, params, options)


def _call_key(x: np.ndarray, params: Mapping[str, Any], options: Mapping[str, Any] | None,
              pieces: int) -> tuple[Any, ...]:
    """Everything a kernel call's outputs depend on, bit for bit, as a hashable key.

    The designs and parameters by their bytes (their exact values; other data by its pickle),
    the options by their pickle and the number of pieces the batch is cut into (which fixes
    the batches the kernel sees, and whether they run here or in the workers). Equal keys
    mean equal inputs; equal inputs written differently (``-0.0`` for ``0.0``) only miss.
    """
    def exact(v: Any) -> tuple[Any, ...]:
        a = np.asarray(v)
        if a.dtype.hasobject:
            return ("pickle", pickle.dumps(v))
        return (a.dtype.str, a.shape, a.tobytes())

    return (exact(x), tuple((k, exact(params[k])) for k in sorted(params)),
            pickle.dumps(sorted(dict(options).items())) if options else None, pieces)


class CallMemo:
    """The outputs of a study's recent kernel calls, for a call made again with the same inputs.

    The kernel is a pure function of its inputs, so a call repeated with the same designs,
    parameters, options and split over the workers returns what it returned before, to the
    bit. A study passes its memo with the calls it may repeat -- the optimizer asks first for
    the start design, which the study has just evaluated to scale the objective -- and the
    repeated call is answered from here: the kernel and the record see it once.

    Parameters
    ----------
    size : int
        Calls kept, the most recent.

    Attributes
    ----------
    analyses : int
        Points the kernel evaluated for the calls made through this memo (not those answered
        from it).
    """

    def __init__(self, size: int = 8) -> None:
        self.size = int(size)
        self.analyses = 0
        self._calls: OrderedDict[tuple[Any, ...], dict[str, np.ndarray]] = OrderedDict()

    def get(self, key: tuple[Any, ...]) -> dict[str, np.ndarray] | None:
        """The outputs of the call ``key`` (a new dict of the same arrays), if kept."""
        out = self._calls.get(key)
        if out is None:
            return None
        self._calls.move_to_end(key)
        return dict(out)

    def put(self, key: tuple[Any, ...], out: Mapping[str, np.ndarray], points: int) -> None:
        """Keep the outputs of a call the kernel made on ``points`` points."""
        self.analyses += int(points)
        self._calls[key] = dict(out)
        while len(self._calls) > self.size:
            self._calls.popitem(last=False)


@dataclass
class _Call:
    """One kernel call of the study layer: its batch and, when split, its pieces' futures.

    ``known`` holds the outputs of a call a :class:`CallMemo` answered (nothing to run).
    """

    x: np.ndarray
    params: dict[str, Any]
    futures: SubmittedTasks | None
    key: tuple[Any, ...] | None = None
    known: dict[str, np.ndarray] | None = None


def _pieces(b: int, workers: Workers | None) -> int:
    """Pieces a batch of ``b`` points is cut into (1: it runs whole, in this process)."""
    return 1 if workers is None else max(1, min(workers.count, b // workers.min_piece))


def _start(problem: Problem, x: Any, params: Mapping[str, Any] | None,
           options: Mapping[str, Any] | None, workers: Workers | None,
           blob: bytes | None = None, memo: CallMemo | None = None) -> _Call:
    """Send the pieces of one batch to the workers (none when it runs here, at its turn).

    A call that ``memo`` has answered before is not sent.
    """
    x = np.atleast_2d(np.asarray(x, float))
    b = x.shape[0]
    params = dict(params or {})
    pieces = _pieces(b, workers)
    key = None
    if memo is not None:
        key = _call_key(x, params, options, pieces)
        known = memo.get(key)
        if known is not None:
            return _Call(x, params, None, key, known)
    if pieces == 1:
        return _Call(x, params, None, key)
    assert workers is not None
    blob = problem_blob(problem) if blob is None else blob
    bounds = np.linspace(0, b, pieces + 1).round().astype(int)
    tasks = []
    for lo, hi in zip(bounds[:-1], bounds[1:], strict=True):
        part = {k: (np.asarray(v)[lo:hi] if np.ndim(v) == 1 and np.shape(v)[0] == b else v)
                for k, v in params.items()}
        tasks.append((blob, x[lo:hi], part, options))
    return _Call(x, params, submit_tasks(_piece_task, tasks, workers.executor), key)


def _finish(problem: Problem, call: _Call, options: Mapping[str, Any] | None,
            memo: CallMemo | None = None) -> dict[str, np.ndarray]:
    """Join (or run) one batch and report it to the record (and to ``memo``)."""
    if call.known is not None:
        return call.known  # answered by the memo: no kernel call, no record
    if call.futures is None:
        out, units = _outputs_task(problem, call.x, call.params, options)
    else:
        results = call.futures.result()
        out = {k: np.concatenate([r[0][k] for r in results]) for k in results[0][0]}
        units = results[0][1]
    # the one place where the study layer calls the kernel: every call reaches the record
    # here, in the process that made it (the pieces above are joined first: one call)
    record.emit(call.x, call.params, out, units)
    if memo is not None and call.key is not None:
        memo.put(call.key, out, call.x.shape[0])
    return out


def kernel_outputs(problem: Problem, x: np.ndarray, params: Mapping[str, Any] | None = None,
                   *, options: Mapping[str, Any] | None = None,
                   workers: Workers | None = None,
                   memo: CallMemo | None = None) -> dict[str, np.ndarray]:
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
    memo : CallMemo, optional
        Answer a call made before with the same inputs from ``memo`` (no kernel call, no row
        in the record); a new call is kept there.

    Returns
    -------
    dict
        :func:`~fuzzywing.study.model.response_outputs` of the batch.
    """
    call = _start(problem, x, params, options, workers, memo=memo)
    return _finish(problem, call, options, memo)


def kernel_batches(problem: Problem, batches: Iterable[tuple[np.ndarray, Mapping[str, Any]]],
                   *, options: Mapping[str, Any] | None = None,
                   workers: Workers | None = None,
                   memo: CallMemo | None = None) -> Iterator[dict[str, np.ndarray]]:
    """:func:`kernel_outputs` of each ``(x, params)`` of ``batches``, in order.

    Each batch is one kernel call, split over ``workers`` as :func:`kernel_outputs` splits it
    (the same pieces, so the same outputs); but the pieces of the next :data:`AHEAD` batches
    are sent before a batch is awaited, so the workers go from one batch to the next while
    this process joins the pieces and writes the record. A batch too small to split runs
    here at its turn. The record receives the calls in the order of ``batches``, each as it
    is yielded; ``memo`` answers and keeps calls as in :func:`kernel_outputs`.

    Yields
    ------
    dict
        The outputs of each batch, as :func:`kernel_outputs` returns them.
    """
    todo = iter(batches)
    sent: deque[_Call] = deque()
    blob = problem_blob(problem) if workers is not None else None

    def send() -> None:
        for x, params in itertools.islice(todo, 1):
            sent.append(_start(problem, x, params, options, workers, blob, memo))

    try:
        for _ in range(1 + AHEAD):  # the first batch and the AHEAD after it
            send()
        while sent:
            out = _finish(problem, sent.popleft(), options, memo)
            send()  # again AHEAD batches beyond the next one awaited
            yield out
    finally:
        # a consumer that stops early (an error, a closed generator) leaves no work queued
        for call in sent:
            if call.futures is not None:
                call.futures.cancel()
