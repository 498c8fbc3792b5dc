"""Interval arithmetic: the model itself run on :class:`~uncertainty.interval.Interval` inputs.

Each input arrives as an Interval of shape ``(k,)`` (one element per box); the model must
compute its outputs with operations that Interval supports (``+ - * /``, powers, numpy ufuncs)
and return Intervals (or floats, for outputs that do not depend on the inputs). Without
truncation the result is a guaranteed enclosure of the exact range, usually wider than it when
an input occurs more than once in the model's formulas (the *dependency problem*: ``x - x`` on
``[1, 2]`` gives ``[-1, 1]``, not 0).

The paper's *truncation approach* (its Sec. 2, after its ref. 3) compares the ranges of the
computed responses with those of the inputs and trims a response before it enters the next
operation. The paper does not give the rule; the one used here is:

* the *reference spread* is the sum of the inputs' relative radii ``rad/|mid|`` over the box,
  which is, to first order, the relative radius of any product or quotient of the inputs
  each used once (the exact range of the cantilever deflection ``P L^3 / (3 E I)``, for
  instance, has relative radius 0.149 for the inputs' 0.10 + 0.05);
* after every interval operation, an intermediate result that excludes zero and has a
  relative radius above ``truncation`` times the reference spread is cut back to that
  relative radius about its midpoint.

Truncated bounds are estimates, not enclosures: for responses that are not of product form
they can miss part of the exact range. ``docs/uncertainty.md`` records measurements.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..exceptions import ModelOutputError, PropagationError
from ..interval import Interval
from ..model import Evaluator, check_outputs
from ._base import BoundKind, Box, IntervalResult, check_options, register_method

__all__ = ["arithmetic", "reference_spread"]


def reference_spread(box: Box) -> float:
    """Sum over the free inputs of ``rad / |mid|`` (inputs with ``mid = 0`` are skipped)."""
    mid = box.mid
    rad = 0.5 * (box.hi - box.lo)
    ok = box.free & (mid != 0)
    return float(np.sum(rad[ok] / np.abs(mid[ok])))


@register_method("arithmetic")
def arithmetic(
    evaluator: Evaluator, boxes: Sequence[Box], **options: Any
) -> list[IntervalResult]:
    """Run the model once on Interval inputs holding all boxes (counts one evaluation per box).

    Options
    -------
    truncation : float or None
        Truncation factor (see the module docstring); None (default) for plain, rigorous
        interval arithmetic.
    """
    check_options("arithmetic", options, ["truncation"])
    factor = options.get("truncation")
    if factor is not None and not (float(factor) > 0):
        raise PropagationError(f"truncation factor must be positive, got {factor!r}")
    k = len(boxes)
    names = evaluator.names
    lo = np.array([b.lo for b in boxes]).reshape(k, len(names))
    hi = np.array([b.hi for b in boxes]).reshape(k, len(names))
    caps = None
    if factor is not None:
        # One cap for all boxes keeps the Interval vectorized; take the spread of the largest box.
        spread = max(reference_spread(b) for b in boxes)
        caps = float(factor) * spread if spread > 0 else None
    inputs: dict[str, Any] = {}
    for i, n in enumerate(names):
        iv = Interval(lo[:, i], hi[:, i])
        inputs[n] = iv.truncated(caps) if caps is not None else iv
    for n, v in evaluator.constants.items():
        inputs[n] = Interval(np.full(k, v))
    try:
        raw = evaluator.model(inputs)
    except (TypeError, ValueError) as e:
        raise PropagationError(
            f"the model cannot be evaluated in interval arithmetic ({type(e).__name__}: {e}); "
            f"use a point-evaluating method such as 'vertex' or 'optimization'"
        ) from e
    out = check_outputs(raw, k, allow_intervals=True)
    evaluator.nfev += k
    evaluator.output_shapes = {n: tuple(v.shape[1:]) for n, v in out.items()}
    results = []
    for j in range(k):
        bounds = {}
        for n, v in out.items():
            iv = v if isinstance(v, Interval) else Interval(v)
            bounds[n] = iv[j]
        truncated = caps is not None
        results.append(
            IntervalResult(
                bounds=bounds,
                kind=BoundKind.ESTIMATE if truncated else BoundKind.ENCLOSURE,
                conditions=(
                    f"truncated interval arithmetic (factor {factor}, cap on relative radius "
                    f"{caps:.4g}): an estimate, may miss part of the exact range"
                    if truncated
                    else "guaranteed enclosure, provided the model computes every output with "
                    "Interval operations only"
                ),
                nfev=1,
                method="arithmetic",
                message="one evaluation of the model in interval arithmetic",
                info={"truncation": factor, "cap": caps},
            )
        )
    if not results:
        raise ModelOutputError("no boxes to propagate")
    return results
