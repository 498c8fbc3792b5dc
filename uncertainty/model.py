"""The model protocol and the evaluator that every propagation method calls.

A *model* is a callable mapping a dict of input arrays, each with a leading batch axis of the
same length ``k``, to a dict of output arrays, each with leading axis ``k`` (any trailing shape):

>>> def model(inputs):
...     return {"y": inputs["a"] * inputs["b"]}

:class:`Evaluator` wraps a model for a fixed, ordered list of input names: it takes a matrix of
points ``X`` (``k`` rows, one column per input), checks what the model returns, counts model
evaluations (one per point), and splits large batches into chunks over an executor.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .exceptions import ModelOutputError
from .executors import chunk_slices, default_chunk_size, run_tasks

__all__ = ["Evaluator", "Model", "check_outputs"]

Model = Callable[[dict[str, Any]], Mapping[str, Any]]


def check_outputs(out: Any, batch: int, *, allow_intervals: bool = False) -> dict[str, Any]:
    """Check a model's return value: a dict of arrays whose leading axis has length ``batch``."""
    from .interval import Interval

    if not isinstance(out, Mapping):
        raise ModelOutputError(
            f"the model must return a dict of output arrays, got {type(out).__name__}"
        )
    if not out:
        raise ModelOutputError("the model returned no outputs")
    checked: dict[str, Any] = {}
    for name, v in out.items():
        if isinstance(v, Interval):
            if not allow_intervals:
                raise ModelOutputError(f"output {name!r} is an Interval; floats were expected")
            arr: Any = v
        else:
            try:
                arr = np.asarray(v, dtype=np.float64)
            except (TypeError, ValueError) as e:
                raise ModelOutputError(f"output {name!r} is not a float array: {e}") from e
        shape = arr.shape
        if len(shape) == 0 or shape[0] != batch:
            got = "a scalar" if len(shape) == 0 else f"{shape[0]} rows"
            raise ModelOutputError(
                f"the model returned {got} for output {name!r} but was given {batch} input "
                f"rows: every output needs the batch as its leading axis"
            )
        checked[str(name)] = arr
    return checked


def _call_model(
    model: Model, names: Sequence[str], constants: Mapping[str, float], X: NDArray[np.float64]
) -> dict[str, Any]:
    """Evaluate ``model`` on the rows of ``X`` (module level, so that it can be pickled)."""
    k = X.shape[0]
    inputs = {n: X[:, i].copy() for i, n in enumerate(names)}
    for n, v in constants.items():
        inputs[n] = np.full(k, v, dtype=np.float64)
    out = model(inputs)
    return check_outputs(out, k)


class Evaluator:
    """A model bound to ordered input names, with evaluation counting and chunking.

    Parameters
    ----------
    model : callable
        See the module docstring.
    names : sequence of str
        Input names, in the column order of the point matrices passed to :meth:`__call__`.
    constants : dict, optional
        Crisp inputs passed to the model with every call, broadcast to the batch.
    executor : Executor or None
        Where chunks run (see :mod:`uncertainty.executors`).
    chunk_size : int, optional
        Points per chunk. By default a serial run passes the whole batch to the model at once
        (up to 10,000 points) and an executor gets about 32 chunks per batch; see
        :func:`uncertainty.executors.default_chunk_size`.
    progress : bool or None
        Progress bar switch (see :func:`uncertainty.executors.run_tasks`).

    """

    def __init__(
        self,
        model: Model,
        names: Sequence[str],
        *,
        constants: Mapping[str, float] | None = None,
        executor: Any = None,
        chunk_size: int | None = None,
        progress: bool | None = None,
    ) -> None:
        if not callable(model):
            raise ModelOutputError(f"model must be callable, got {type(model).__name__}")
        self.model = model
        self.names = list(names)
        self.constants = dict(constants or {})
        self.executor = executor
        self.chunk_size = chunk_size
        self.progress = progress
        #: Number of model evaluations so far (points, not calls).
        self.nfev = 0
        #: Output names and trailing shapes, known after the first call.
        self.output_shapes: dict[str, tuple[int, ...]] = {}

    def __call__(self, X: NDArray[np.float64]) -> dict[str, NDArray[np.float64]]:
        """Evaluate the model at the rows of ``X`` (shape ``(k, len(names))``)."""
        X = np.atleast_2d(np.asarray(X, dtype=np.float64))
        if X.shape[1] != len(self.names):
            raise ValueError(f"point matrix has {X.shape[1]} columns for {len(self.names)} inputs")
        k = X.shape[0]
        model = self.model
        size = default_chunk_size(k, self.executor, self.chunk_size)
        if size is None or (self.executor is None and size >= k):
            out = _call_model(model, self.names, self.constants, X)
        else:
            slices = chunk_slices(k, size)
            parts = run_tasks(
                _call_model,
                [(X[s],) for s in slices],
                self.executor,
                shared=(model, self.names, self.constants),
                progress=self.progress,
                desc="model",
            )
            out = {n: np.concatenate([p[n] for p in parts], axis=0) for n in parts[0]}
        self.nfev += k
        shapes = {n: v.shape[1:] for n, v in out.items()}
        if self.output_shapes and shapes != self.output_shapes:
            raise ModelOutputError(
                f"the model's outputs changed between calls: {self.output_shapes} then {shapes}"
            )
        self.output_shapes = shapes
        return out

    def matrix(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        """Evaluate and flatten every output element into one column: shape ``(k, m)``."""
        out = self(X)
        k = np.atleast_2d(X).shape[0]
        return np.concatenate([out[n].reshape(k, -1) for n in out], axis=1)

    def unflatten(self, flat: NDArray[Any]) -> dict[str, NDArray[Any]]:
        """Split a vector of length ``m`` (or ``(..., m)``) back into named output arrays."""
        res: dict[str, NDArray[Any]] = {}
        i = 0
        lead = flat.shape[:-1]
        for n, shp in self.output_shapes.items():
            size = int(np.prod(shp)) if shp else 1
            res[n] = flat[..., i : i + size].reshape(tuple(lead) + tuple(shp))
            i += size
        return res

    @property
    def n_outputs(self) -> int:
        """Number of scalar output elements ``m`` (after the first call)."""
        return sum(int(np.prod(s)) if s else 1 for s in self.output_shapes.values())
