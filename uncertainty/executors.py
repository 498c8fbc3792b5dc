"""Fan work out over a :class:`concurrent.futures.Executor`, in chunks, with a progress bar.

Any ``concurrent.futures.Executor`` works (thread or process pools, a Dask distributed
client's ``client.get_executor()``); a Dask ``Client`` itself is accepted too and its
executor is taken. ``None`` runs the chunks in the calling thread. Results come back in the
order of the tasks whatever order the workers finish in, and a task's inputs never depend on
the number of workers, so results do not either.
"""

from __future__ import annotations

import concurrent.futures
from collections.abc import Callable, Sequence
from typing import Any

from .exceptions import InputError

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "TASKS_PER_BATCH",
    "chunk_slices",
    "default_chunk_size",
    "resolve_executor",
    "run_tasks",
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


class _Shared:
    """Arguments common to every task, shipped to a Dask cluster once (see :func:`run_tasks`)."""

    def __init__(self, args: tuple[Any, ...]) -> None:
        self.args = args


def _call_shared(fn: Callable[..., Any], shared: _Shared, *args: Any) -> Any:
    return fn(*shared.args, *args)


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
        client: Any = getattr(ex, "_client", None)  # dask.distributed's ClientExecutor keeps it
        if shared and len(tasks) > 1 and callable(getattr(client, "scatter", None)):
            handle = client.scatter(_Shared(shared), broadcast=True, hash=False)
            futures = [ex.submit(_call_shared, fn, handle, *t) for t in tasks]
        else:
            futures = [ex.submit(fn, *shared, *t) for t in tasks]
        results = []
        for f in futures:
            results.append(f.result())
            bar.update(1)
        return results
