"""Hanss's transformation method, in its reduced and general forms.

The method (M. Hanss, "The transformation method for the simulation and analysis of systems
with uncertain parameters", *Fuzzy Sets and Systems* 130 (2002) 277-289) propagates fuzzy inputs
by decomposing them into alpha-cuts and evaluating the model on a grid built from each cut:

* **reduced form**: at every level each uncertain input takes its two cut bounds, and the model
  is evaluated at all ``2**n`` combinations. The output cut is the hull of the values. Exact for
  models monotone in each input over the cut.
* **general form**: at level ``j`` each uncertain input takes the bounds of its cuts at level
  ``j`` *and all higher levels* (up to ``2(m - j) + 1`` values for a fuzzy number with a crisp
  core, ``m`` the top level), and the model is evaluated on the full tensor product of these
  values. The grids of the higher levels are subsets of the level-0 grid, so only that grid is
  evaluated: ``(2m + 1)**n`` points for ``n`` triangular inputs. Combining bounds of different
  levels catches extrema that the reduced form misses.

In both forms the output cut at level ``j`` is the hull of the values at every evaluated point
inside cut ``j`` that belongs to level ``j`` or a higher one, which keeps the output cuts
nested. The bounds are attained values: an inner estimate, exact when each output's extrema
over the cut lie on the grid (for the reduced form: monotone outputs).
"""

from __future__ import annotations

import itertools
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

__all__ = ["grid_points", "level_values", "transformation"]

FORMS = ("general", "reduced")


def level_values(boxes: Sequence[Box], j: int) -> list[np.ndarray]:
    """Per input: the sorted distinct bounds of the cuts of levels ``j`` and above."""
    return [
        np.unique(np.concatenate([[b.lo[i], b.hi[i]] for b in boxes[j:]]))
        for i in range(len(boxes[0].names))
    ]


def grid_points(values: Sequence[np.ndarray]) -> np.ndarray:
    """Tensor product of per-input value sets, one point per row."""
    return np.array(list(itertools.product(*values)), dtype=np.float64).reshape(-1, len(values))


def _check_nested(boxes: Sequence[Box]) -> None:
    for k in range(len(boxes) - 1):
        a, b = boxes[k], boxes[k + 1]
        if np.any(b.lo < a.lo) or np.any(b.hi > a.hi):
            raise InputError(
                "transformation method: the boxes must be nested, lowest alpha first "
                f"(box {k + 1} is not inside box {k})"
            )


@register_method("transformation")
def transformation(
    evaluator: Evaluator, boxes: Sequence[Box], **options: Any
) -> list[IntervalResult]:
    """Hanss's transformation method over nested boxes (lowest alpha first).

    Options
    -------
    form : {"reduced", "general"}
        Default "general".
    max_points : int
        Refuse grids larger than this many points in total (default 200,000).
    """
    check_options("transformation", options, ["form", "max_points"])
    form = str(options.get("form", "general"))
    if form not in FORMS:
        raise InputError(f"transformation form must be one of {', '.join(FORMS)}, got {form!r}")
    max_points = int(options.get("max_points", 200_000))
    _check_nested(boxes)
    if form == "reduced":
        grids = [b.vertices() for b in boxes]
    else:
        # only the level-0 grid is evaluated; level j uses its points built from level-j values
        grids = [grid_points(level_values(boxes, 0))]
    total = sum(len(g) for g in grids)
    if total > max_points:
        raise InputError(
            f"transformation ({form}) needs {total} model evaluations, above max_points="
            f"{max_points}; use the reduced form or fewer levels"
        )
    X_all = np.concatenate(grids)
    F_all = evaluator.matrix(X_all)
    owner = np.concatenate([np.full(len(g), j) for j, g in enumerate(grids)])
    if form == "general":
        # a level-0 grid point belongs to level j if each coordinate is a level-j value
        owner = np.zeros(len(X_all), dtype=int)
        for j in range(1, len(boxes)):
            vals = level_values(boxes, j)
            member = np.all(
                [np.isin(X_all[:, i], vals[i]) for i in range(X_all.shape[1])], axis=0
            ) if X_all.shape[1] else np.ones(len(X_all), dtype=bool)
            owner[member] = j
    cond = (
        "exact if every output is monotone in each input over the cut; otherwise an inner "
        "estimate"
        if form == "reduced"
        else "inner estimate on the grid of cut bounds of this and higher levels; exact if "
        "each output's "
        "extrema over the cut lie on the grid (e.g. monotone outputs)"
    )
    results = []
    for j, b in enumerate(boxes):
        sel = owner >= j
        sel &= b.contains(X_all)
        bounds, amin, amax, _, _ = bounds_from_points(evaluator, X_all[sel], F_all[sel])
        if form == "reduced":
            nfev, msg = len(grids[j]), f"reduced form: {len(grids[j])} vertices at this level"
        else:
            nfev = total if j == 0 else 0
            where = (
                f" ({total} evaluated, shared by all levels)" if j == 0 else " (level-0 grid)"
            )
            msg = f"general form: {int(np.count_nonzero(owner >= j))} grid points here" + where
        results.append(
            IntervalResult(
                bounds=bounds,
                kind=BoundKind.EXACT_IF,
                conditions=cond,
                nfev=nfev,
                method="transformation",
                message=msg,
                argmin=amin,
                argmax=amax,
                info={"form": form},
            )
        )
    return results
