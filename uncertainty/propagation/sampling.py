"""The sampling method: an inner estimate from model values at points inside the box.

Points come from a seeded space-filling design (Latin hypercube by default) over the box, plus
its centre. Every bound is an attained value, so the estimate lies inside the exact range and
approaches it as the number of points grows; nothing is guaranteed about how fast.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..model import Evaluator
from ._base import (
    BoundKind,
    Box,
    IntervalResult,
    bounds_from_points,
    check_options,
    register_method,
    unit_design,
)

__all__ = ["sample_points", "sampling"]

#: Default number of points per box.
DEFAULT_POINTS = 256


def sample_points(box: Box, n: int, sampler: str, seed: Any) -> np.ndarray:
    """Return the centre of ``box`` and ``n`` design points inside it (only free inputs vary)."""
    free = box.free
    t = unit_design(sampler, n, int(np.count_nonzero(free)), seed)
    X = np.tile(box.lo, (n + 1, 1))
    X[0] = box.mid
    X[1:, free] = box.lo[free] + t * (box.hi[free] - box.lo[free])
    return np.clip(X, box.lo, box.hi)


@register_method("sampling")
def sampling(evaluator: Evaluator, boxes: Sequence[Box], **options: Any) -> list[IntervalResult]:
    """Inner estimate from ``n`` design points per box (``n + 1`` evaluations with the centre).

    Options
    -------
    n : int
        Points per box (default 256).
    sampler : {"lhs", "sobol", "random"}
        Design (default "lhs").
    seed : int or SeedSequence
        Seed of the design (default 0); each level gets its own stream spawned from it.
    """
    check_options("sampling", options, ["n", "sampler", "seed"])
    n = int(options.get("n", DEFAULT_POINTS))
    sampler = str(options.get("sampler", "lhs"))
    seeds = np.random.SeedSequence(options.get("seed", 0)).spawn(len(boxes))
    pts = [sample_points(b, n, sampler, s) for b, s in zip(boxes, seeds, strict=True)]
    # Points of smaller (higher-alpha) boxes lie in the larger ones: pool them downwards so the
    # estimates are nested.
    F = evaluator.matrix(np.concatenate(pts))
    all_X = np.concatenate(pts)
    results = []
    for b, X in zip(boxes, pts, strict=True):
        inside = b.contains(all_X)
        bounds, amin, amax, _, _ = bounds_from_points(evaluator, all_X[inside], F[inside])
        results.append(
            IntervalResult(
                bounds=bounds,
                kind=BoundKind.INNER,
                conditions=(
                    f"inner estimate from {len(X)} {sampler} points per box: attained values, "
                    f"the exact range may be wider"
                ),
                nfev=len(X),
                method="sampling",
                message=f"{int(np.count_nonzero(inside))} points inside the box",
                argmin=amin,
                argmax=amax,
            )
        )
    return results
