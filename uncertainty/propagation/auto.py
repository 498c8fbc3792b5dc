"""The "auto" method: pick the cheapest monotone-exact method, check it, repair where it fails.

1. *Pick by cost.* The vertex method costs ``2**n`` evaluations per box, the sensitivity
   method about ``1 + 2n + 2m(1 + n)`` (centre, gradient, two vertices per output element and
   their check). The cheaper one runs first.
2. *Check by sampling.* A Latin hypercube of ``n_check`` points per box is evaluated; if any
   value falls outside the bounds by more than a relative tolerance, the output is not monotone
   there (or the sensitivity check failed).
3. *Repair.* For the boxes where the check failed, the "optimization" method runs, started
   from the best vertices and samples, and the final bounds are the hull of everything found.

All bounds are attained values. When the check passes, the result is exact for monotone outputs
and the check is evidence (not proof) of monotonicity; when it fails, the result is the
optimizer's inner estimate.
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
    check_options,
    flatten_points,
    pack_bounds,
    points_by_output,
    register_method,
)
from .optimization import optimization
from .sampling import sample_points
from .sensitivity import sensitivity
from .vertex import vertex

__all__ = ["auto"]

#: Relative tolerance of the sampling check, against round-off in the model.
CHECK_RTOL = 1e-9


def _merge(ev: Evaluator, res: IntervalResult, X: np.ndarray, F: np.ndarray) -> tuple:
    """Hull of a result's flat bounds with values ``F`` at points ``X``; returns flat arrays."""
    lo = np.concatenate([res.bounds[n].lo.reshape(-1) for n in ev.output_shapes])
    hi = np.concatenate([res.bounds[n].hi.reshape(-1) for n in ev.output_shapes])
    pmin = flatten_points(res.argmin, ev) if res.argmin else np.tile(X[0], (len(lo), 1))
    pmax = flatten_points(res.argmax, ev) if res.argmax else np.tile(X[0], (len(lo), 1))
    i_lo = np.argmin(F, axis=0)
    i_hi = np.argmax(F, axis=0)
    cols = np.arange(F.shape[1])
    s_lo, s_hi = F[i_lo, cols], F[i_hi, cols]
    scale = np.maximum(np.abs(lo), np.abs(hi)) + np.finfo(float).tiny
    out_lo = s_lo < lo - CHECK_RTOL * scale
    out_hi = s_hi > hi + CHECK_RTOL * scale
    take = s_lo < lo
    lo = np.where(take, s_lo, lo)
    pmin[take] = X[i_lo[take]]
    take = s_hi > hi
    hi = np.where(take, s_hi, hi)
    pmax[take] = X[i_hi[take]]
    return lo, hi, pmin, pmax, bool(out_lo.any() or out_hi.any())


@register_method("auto")
def auto(evaluator: Evaluator, boxes: Sequence[Box], **options: Any) -> list[IntervalResult]:
    """Vertex or sensitivity by cost, a sampling check, optimization where the check fails.

    Options
    -------
    n_check : int
        Sampling-check points per box (default ``max(64, 16 * n_free)``).
    seed : int
        Seed of the check designs and of the optimizer's screening (default 0).
    optimization : dict
        Options passed to the "optimization" method.
    """
    check_options("auto", options, ["n_check", "seed", "optimization"])
    seed = options.get("seed", 0)
    opt_options = dict(options.get("optimization", {}))
    opt_options.setdefault("seed", seed)
    nfree = max(int(np.count_nonzero(b.free)) for b in boxes)
    probe = evaluator.matrix(boxes[-1].mid[None, :])  # learn m (one evaluation)
    m = probe.shape[1]
    cost_vertex = 2**nfree
    cost_sens = 1 + 2 * nfree + 2 * m * (1 + nfree)
    first = "vertex" if cost_vertex <= cost_sens else "sensitivity"
    base = (vertex if first == "vertex" else sensitivity)(evaluator, boxes)
    check_seeds = np.random.SeedSequence(seed).spawn(len(boxes))
    results = []
    for j, (box, res) in enumerate(zip(boxes, base, strict=True)):
        nf = int(np.count_nonzero(box.free))
        n_check = int(options.get("n_check", max(64, 16 * nf)))
        start = evaluator.nfev
        X = sample_points(box, n_check if nf else 0, "lhs", check_seeds[j])
        F = evaluator.matrix(X)
        lo, hi, pmin, pmax, outside = _merge(evaluator, res, X, F)
        steps = [f"{first} ({res.nfev} evaluations)", f"sampling check ({len(X)} points)"]
        failed = outside or not res.success
        nfev = res.nfev + (evaluator.nfev - start)
        if failed:
            start = evaluator.nfev
            warm = {
                "argmin": points_by_output(evaluator, pmin),
                "argmax": points_by_output(evaluator, pmax),
            }
            opt = optimization(evaluator, [box], warm_start=warm, **opt_options)[0]
            o_lo = np.concatenate([opt.bounds[n].lo.reshape(-1) for n in evaluator.output_shapes])
            o_hi = np.concatenate([opt.bounds[n].hi.reshape(-1) for n in evaluator.output_shapes])
            assert opt.argmin is not None and opt.argmax is not None
            o_pmin = flatten_points(opt.argmin, evaluator)
            o_pmax = flatten_points(opt.argmax, evaluator)
            take = o_lo < lo
            lo, pmin[take] = np.where(take, o_lo, lo), o_pmin[take]
            take = o_hi > hi
            hi, pmax[take] = np.where(take, o_hi, hi), o_pmax[take]
            nfev += evaluator.nfev - start
            steps.append(f"optimization ({opt.nfev} evaluations): {opt.info.get('optimizer')}")
            kind = BoundKind.INNER
            conditions = (
                "inner estimate: the sampling check found values outside the "
                f"{first} bounds (not monotone), so multistart optimization set the bounds; "
                "exact if its optima are global"
            )
        else:
            kind = BoundKind.EXACT_IF
            conditions = (
                f"exact if every output is monotone in each input over the box; a sampling "
                f"check of {len(X)} points found no value outside the {first} bounds"
            )
        results.append(
            IntervalResult(
                bounds=pack_bounds(evaluator, lo, hi),
                kind=kind,
                conditions=conditions,
                nfev=nfev,
                method="auto",
                message="; ".join(steps),
                argmin=points_by_output(evaluator, pmin),
                argmax=points_by_output(evaluator, pmax),
                info={"steps": steps, "first": first, "check_failed": failed},
            )
        )
    results[-1].nfev += 1  # the probe evaluation
    return results
