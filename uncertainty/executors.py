"""Fan work out over a :class:`concurrent.futures.Executor`, in chunks, with a progress bar.

Any ``concurrent.futures.Executor`` works (thread or process pools, a Dask distributed
client's ``client.get_executor()``); a Dask ``Client`` itself is accepted too and its
executor is taken. ``None`` runs the chunks in the calling thread. Results come back in the
order of the tasks whatever order the workers finish in, and a task's inputs never depend on
the number of workers, so results do not either.
"""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import os
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from .exceptions import InputError

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "GROUPS_PER_WORKER",
    "REUSE_MEMORY_ENV",
    "SINGLE_THREAD_ENV",
    "SubmittedTasks",
    "TASKS_PER_BATCH",
    "WORKER_ENV",
    "chunk_slices",
    "default_chunk_size",
    "process_pool",
    "resolve_executor",
    "run_tasks",
    "submit_tasks",
    "worker_count",
]

#: Points per chunk of a serial run when the caller gives none (a progress tick each).
DEFAULT_CHUNK_SIZE = 10_000
#: With an executor and no chunk size, a batch is split into about this many chunks: enough
#: to keep a few dozen workers busy, few enough that per-task overhead stays small. It depends
#: on the batch size only, never on the number of workers; the results do not depend on the
#: chunking at all (the model is a pure function of its inputs and the samples are drawn
#: before the split).
TASKS_PER_BATCH = 32


def default_chunk_size(k: int, executor: Any, chunk_size: int | None) -> int | None:
    """Chunk size to use for ``k`` points: the caller's, or the defaults above.

    Returns None for "one call with the whole batch" (serial, no chunk size given, and
    ``k <= DEFAULT_CHUNK_SIZE``).
    """
    if chunk_size is not None:
        return int(chunk_size)
    if executor is None:
        return None if k <= DEFAULT_CHUNK_SIZE else DEFAULT_CHUNK_SIZE
    return max(1, -(-k // TASKS_PER_BATCH))


def resolve_executor(executor: Any) -> concurrent.futures.Executor | None:
    """Return a ``concurrent.futures.Executor`` (or None) for what the caller passed."""
    if executor is None or isinstance(executor, concurrent.futures.Executor):
        return executor
    get = getattr(executor, "get_executor", None)
    if callable(get):  # a dask.distributed.Client
        ex = get()
        if isinstance(ex, concurrent.futures.Executor):
            return ex
    raise InputError(
        f"executor must be a concurrent.futures.Executor, an object with get_executor() "
        f"(a Dask Client) or None; got {type(executor).__name__}"
    )


def chunk_slices(n: int, chunk_size: int | None) -> list[slice]:
    """Consecutive slices of ``range(n)`` of length ``chunk_size`` (the last may be shorter)."""
    size = DEFAULT_CHUNK_SIZE if chunk_size is None else int(chunk_size)
    if size < 1:
        raise InputError(f"chunk_size must be a positive integer, got {chunk_size!r}")
    return [slice(i, min(i + size, n)) for i in range(0, n, size)] or [slice(0, 0)]


#: Submitted tasks per worker thread when chunks are grouped (see :func:`run_tasks`): enough
#: for load balancing, few enough that per-task scheduling overhead stays small.
GROUPS_PER_WORKER = 4


class _Shared:
    """Arguments common to every task, shipped to a Dask cluster once (see :func:`run_tasks`)."""

    def __init__(self, args: tuple[Any, ...]) -> None:
        self.args = args


def _run_group(fn: Callable[..., Any], shared: _Shared, group: Sequence[tuple[Any, ...]]) -> list:
    """Run consecutive chunks in one submitted task (module level, so that it pickles)."""
    return [fn(*shared.args, *t) for t in group]


def worker_count(executor: Any) -> int | None:
    """Worker threads behind an executor, where it says (pools, Dask); None otherwise."""
    client: Any = getattr(executor, "_client", None)  # dask.distributed's ClientExecutor
    if client is not None and callable(getattr(client, "nthreads", None)):
        try:
            return int(sum(client.nthreads().values())) or None
        except Exception:  # noqa: BLE001 - an unreachable cluster just means "unknown"
            return None
    n = getattr(executor, "_max_workers", None)  # ThreadPoolExecutor, ProcessPoolExecutor
    return n if isinstance(n, int) and n > 0 else None


class SubmittedTasks:
    """Tasks sent to an executor by :func:`submit_tasks`, not yet awaited.

    :meth:`result` waits for them and returns their results in task order; :meth:`cancel`
    withdraws those not started.
    """

    def __init__(self, futures: list[concurrent.futures.Future[Any]], sizes: list[int]) -> None:
        self._futures = futures
        self._sizes = sizes

    def result(self, progress: Any = None) -> list[Any]:
        """The results in task order (each submission's as it completes, in turn).

        ``progress`` is a tqdm bar (or anything with ``update(n)``) advanced per task.
        """
        out: list[Any] = []
        for future, size in zip(self._futures, self._sizes, strict=True):
            out.extend(future.result())
            if progress is not None:
                progress.update(size)
        return out

    def cancel(self) -> None:
        """Cancel the submissions that have not started (a started one runs to its end)."""
        for future in self._futures:
            future.cancel()


def submit_tasks(fn: Callable[..., Any], tasks: Sequence[tuple[Any, ...]], executor: Any, *,
                 shared: tuple[Any, ...] = ()) -> SubmittedTasks:
    """Send ``fn(*shared, *task)`` for every task to ``executor`` and return without waiting.

    The submissions of :func:`run_tasks` (the same grouping, the same results); the caller
    may send more work before it waits for these (:meth:`SubmittedTasks.result`).

    Raises
    ------
    InputError
        If there is no executor (``None``): serial work runs at its turn, by
        :func:`run_tasks`.

    """
    ex = resolve_executor(executor)
    if ex is None:
        raise InputError("submit_tasks needs an executor; run_tasks runs tasks serially")
    workers = worker_count(ex)
    n_groups = len(tasks) if workers is None else min(len(tasks), GROUPS_PER_WORKER * workers)
    size = -(-len(tasks) // max(n_groups, 1))
    groups = [list(tasks[i : i + size]) for i in range(0, len(tasks), size)]
    handle: Any = _Shared(shared)
    client: Any = getattr(ex, "_client", None)
    if shared and len(groups) > 1 and callable(getattr(client, "scatter", None)):
        handle = client.scatter(handle, broadcast=True, hash=False)
    futures = [ex.submit(_run_group, fn, handle, g) for g in groups]
    return SubmittedTasks(futures, [len(g) for g in groups])


def run_tasks(
    fn: Callable[..., Any],
    tasks: Sequence[tuple[Any, ...]],
    executor: Any = None,
    *,
    shared: tuple[Any, ...] = (),
    progress: bool | None = None,
    desc: str = "chunks",
) -> list[Any]:
    """Run ``fn(*shared, *task)`` for every task and return the results in task order.

    With an executor, consecutive tasks are grouped into about :data:`GROUPS_PER_WORKER`
    submissions per worker thread when the executor tells its worker count, so that per-task
    scheduling overhead (several ms on Dask) is paid per group, not per chunk. Grouping changes
    where chunks run, never what they compute: the results do not depend on it.

    Parameters
    ----------
    fn : callable
        Must be picklable for process-based executors (a module-level function).
    tasks : sequence of tuple
        Positional arguments, one tuple per call.
    executor : Executor, Dask Client or None
        Where to run; None runs serially in the calling thread.
    shared : tuple
        Leading arguments common to all tasks (typically the model). On a Dask cluster they are
        scattered to the workers once instead of being pickled with every task.
    progress : bool or None
        Show a tqdm progress bar: True always, False never, None only on a terminal and only
        for more than one task.
    desc : str
        Label of the progress bar.

    """
    from tqdm.auto import tqdm

    ex = resolve_executor(executor)
    disable: bool | None
    if progress is None:
        disable = True if len(tasks) <= 1 else None  # tqdm: None = off when not a TTY
    else:
        disable = not progress
    with tqdm(total=len(tasks), desc=desc, disable=disable, leave=False) as bar:
        if ex is None:
            out = []
            for t in tasks:
                out.append(fn(*shared, *t))
                bar.update(1)
            return out
        return submit_tasks(fn, tasks, ex, shared=shared).result(bar)


#: Thread counts of the numeric libraries in a worker process of :func:`process_pool`.
SINGLE_THREAD_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
                     "MKL_NUM_THREADS": "1"}

#: glibc's allocator settings in a worker process of :func:`process_pool`: keep the memory a
#: model call frees for the next call. By default a large array is mapped anew for each call
#: and returned to the system when freed, so every call touches fresh pages again, which the
#: system must fault in and zero: for a vectorized model with large temporaries, a tenth of
#: its time. Allocation does not change what is computed; other C libraries ignore the
#: variables.
REUSE_MEMORY_ENV = {"MALLOC_MMAP_THRESHOLD_": str(256 * 2**20),
                    "MALLOC_TRIM_THRESHOLD_": str(2**30)}

#: Every variable :func:`process_pool` sets for its workers.
WORKER_ENV = {**SINGLE_THREAD_ENV, **REUSE_MEMORY_ENV}


def _ready() -> int:
    return os.getpid()


#: Seconds between a worker's checks that the process that started it is alive.
PARENT_POLL = 0.5


def _exit_with_parent(parent: int) -> None:
    """Worker initializer: end this process when ``parent`` is gone.

    A process pool's workers wait on a queue whose pipe every process of the pool holds open,
    so a parent killed by SIGKILL (no chance to shut the pool down) would leave them blocked
    for ever. A daemon thread polls the parent's pid: once the worker has been re-parented
    (``os.getppid()`` changes), it exits at once.
    """
    import threading
    import time

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL)
        os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def _start_worker(parent: int, warm_up: Callable[[], object] | None) -> None:
    """Worker initializer: :func:`_exit_with_parent`, then ``warm_up()``."""
    _exit_with_parent(parent)
    if warm_up is not None:
        warm_up()


def _spawned(pool: concurrent.futures.ProcessPoolExecutor) -> int | None:
    """Processes a pool has started (None where the executor does not say)."""
    procs = getattr(pool, "_processes", None)
    return len(procs) if isinstance(procs, dict) else None


@contextmanager
def process_pool(count: int, warm_up: Callable[[], object] | None = None
                 ) -> Iterator[concurrent.futures.ProcessPoolExecutor]:
    """``count`` spawned worker processes with single-threaded BLAS, for the block.

    For models of many small matrix products, whose threaded BLAS in several processes would
    oversubscribe the cores. The workers are started at once, with the variables of
    :data:`WORKER_ENV` (one thread in the numeric libraries, allocated memory kept for reuse)
    set for them only (this process's are restored), and they exit by themselves if this
    process dies without shutting them down (e.g. on SIGKILL).

    The block is entered as soon as the processes exist: they start up while this process
    goes on, and the first tasks wait for them. ``warm_up``, a module-level function (it is
    pickled), runs in each worker as it starts: imports and set-up that the first task would
    otherwise do, such as importing the model's modules.

    Raises
    ------
    InputError
        If ``count`` is not a positive integer.

    """
    if int(count) != count or count < 1:
        raise InputError(f"a process pool needs a positive integer count, got {count!r}")
    saved = {k: os.environ.get(k) for k in WORKER_ENV}
    os.environ.update(WORKER_ENV)
    try:
        pool = concurrent.futures.ProcessPoolExecutor(
            int(count), mp_context=multiprocessing.get_context("spawn"),
            initializer=_start_worker, initargs=(os.getpid(), warm_up))
        # a pool starts a process as a task arrives while none is idle: quick tasks submitted
        # at once start all of them now, while the variables are set (a process is created
        # in submit itself, so the variables can be restored before the workers are up)
        ready = [pool.submit(_ready) for _ in range(int(count))]
        for _ in range(4 * int(count)):  # should a worker have taken a task already
            if (_spawned(pool) or 0) >= count:
                break
            ready.append(pool.submit(_ready))
        started = _spawned(pool)
        if started is None or started < count:  # cannot tell, or not all yet: wait for them
            for f in ready:
                f.result()
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    try:
        yield pool
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
