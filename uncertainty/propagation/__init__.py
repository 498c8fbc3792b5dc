"""Interval propagation methods for black-box models, behind one registry.

=================  ==============================================  ===========================
name               what it does                                    what its bounds are
=================  ==============================================  ===========================
"arithmetic"       the model run on Interval inputs (optional      enclosure (estimate when
                   truncation, the paper's truncation approach)    truncated)
"vertex"           all 2^n bound combinations (the paper's         exact if monotone, else
                   combinatorial approach)                         inner estimate
"sensitivity"      vertices chosen by gradient signs, then the     exact if monotone (checked),
                   signs re-checked at those vertices              else inner estimate
"transformation"   Hanss's transformation method, general or       exact if monotone (reduced) /
                   reduced form, all alpha levels at once          on the grid; inner estimate
"optimization"     min and max of each output by ``optim`` with    inner estimate, exact if the
                   multistart, warm-started across levels          optima are global
"sampling"         a space-filling design in the box               inner estimate
"auto"             cheapest of vertex/sensitivity, checked by      exact if monotone (checked),
                   sampling, optimization where the check fails    else inner estimate
=================  ==============================================  ===========================
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..exceptions import InputError
from ..interval import Interval
from ..model import Evaluator, Model
from . import arithmetic as _arithmetic  # noqa: F401  (registers)
from . import auto as _auto  # noqa: F401
from . import optimization as _optimization  # noqa: F401
from . import sampling as _sampling  # noqa: F401
from . import sensitivity as _sensitivity  # noqa: F401
from . import transformation as _transformation  # noqa: F401
from . import vertex as _vertex  # noqa: F401
from ._base import BoundKind, Box, IntervalResult, available_methods, get_method, register_method

__all__ = [
    "BoundKind",
    "Box",
    "IntervalResult",
    "available_methods",
    "get_method",
    "propagate_interval",
    "register_method",
]


def propagate_interval(
    model: Model,
    inputs: Mapping[str, Interval | float],
    method: str = "auto",
    *,
    executor: Any = None,
    chunk_size: int | None = None,
    progress: bool | None = None,
    **options: Any,
) -> IntervalResult:
    """Bound the outputs of ``model`` over a box of interval inputs.

    Parameters
    ----------
    model : callable
        Dict of input arrays (leading batch axis) to dict of output arrays.
    inputs : dict of str to Interval or float
        Scalar intervals; floats are crisp inputs.
    method : str
        A registered method name (:func:`available_methods`).
    executor, chunk_size, progress
        Fan-out of the model evaluations (see :class:`~uncertainty.model.Evaluator`).
    **options
        Options of the method (each method rejects unknown ones).

    """
    box, constants = box_from_inputs(inputs)
    ev = Evaluator(
        model, box.names, constants=constants, executor=executor, chunk_size=chunk_size,
        progress=progress,
    )
    return get_method(method)(ev, [box], **options)[0]


def box_from_inputs(inputs: Mapping[str, Interval | float]) -> tuple[Box, dict[str, float]]:
    """Split inputs into a box of the intervals and a dict of the crisp values."""
    names, lo, hi = [], [], []
    constants: dict[str, float] = {}
    for n, v in inputs.items():
        if isinstance(v, Interval):
            if v.shape not in ((), (1,)):
                raise InputError(f"input {n!r} must be a scalar Interval, got shape {v.shape}")
            names.append(str(n))
            lo.append(float(v.lo.reshape(-1)[0]))
            hi.append(float(v.hi.reshape(-1)[0]))
        else:
            try:
                constants[str(n)] = float(v)
            except (TypeError, ValueError) as e:
                raise InputError(f"input {n!r} must be an Interval or a float, got {v!r}") from e
    return Box(tuple(names), np.array(lo), np.array(hi)), constants
