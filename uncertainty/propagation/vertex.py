"""The vertex method: the paper's *combinatorial approach*.

The model is evaluated at all ``2**n`` combinations of the input bounds and the output bounds
are the smallest and largest values found. The bounds are attained model values, so they lie
inside the exact range; they equal it when every output is monotone in each input over the box
(a monotone function of one variable takes its extrema at the ends, and the argument repeats
input by input). A function with an interior extremum, such as ``(x - 0.3)**2`` on ``[0, 1]``,
has its range underestimated: the tests show that case.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..exceptions import InputError
from ..model import Evaluator
from ._base import (
    BoundKind,
    Box,
    IntervalResult,
    bounds_from_points,
    check_options,
    register_method,
)

__all__ = ["vertex"]

#: Default cap on the number of free inputs: 2**16 = 65,536 model evaluations per box.
MAX_FREE_INPUTS = 16

CONDITIONS = (
    "exact if every output is monotone in each input over the box; otherwise an inner "
    "estimate (attained values; the exact range may be wider)"
)


@register_method("vertex")
def vertex(evaluator: Evaluator, boxes: Sequence[Box], **options: Any) -> list[IntervalResult]:
    """Bounds from all combinations of the input bounds (``2**n_free`` evaluations per box).

    Options
    -------
    max_inputs : int
        Refuse boxes with more free inputs than this (default :data:`MAX_FREE_INPUTS`).
    """
    check_options("vertex", options, ["max_inputs"])
    max_inputs = int(options.get("max_inputs", MAX_FREE_INPUTS))
    pts = []
    for b in boxes:
        nfree = int(np.count_nonzero(b.free))
        if nfree > max_inputs:
            raise InputError(
                f"vertex method: {nfree} free inputs means 2**{nfree} evaluations, above "
                f"max_inputs={max_inputs}; use 'sensitivity', 'optimization' or 'sampling'"
            )
        pts.append(b.vertices())
    # One batched call for all levels: fewer round trips to the model and the executor.
    F = evaluator.matrix(np.concatenate(pts))
    results = []
    start = 0
    for b, X in zip(boxes, pts, strict=True):
        Fk = F[start : start + len(X)]
        start += len(X)
        bounds, amin, amax, _, _ = bounds_from_points(evaluator, X, Fk)
        results.append(
            IntervalResult(
                bounds=bounds,
                kind=BoundKind.EXACT_IF,
                conditions=CONDITIONS,
                nfev=len(X),
                method="vertex",
                message=f"{len(X)} vertices of {int(np.count_nonzero(b.free))} free inputs",
                argmin=amin,
                argmax=amax,
            )
        )
    return results
