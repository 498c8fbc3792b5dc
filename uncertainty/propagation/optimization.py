"""Optimization-based bounds: the minimum and maximum of each output over the box.

For every output element, ``min f`` and ``max f`` over the box are sought by a bound-constrained
optimizer, from several starts (multistart): the best points of a small space-filling screening
design, and, across alpha levels, the optimum of the previous level. Levels are processed from
the highest alpha (smallest box) down, so each level's optimum is a feasible start for the next
larger box (*warm start*), and each bound is at least as wide as the previous level's (nested).

The optimizer is ``optim.minimize(fun, x0, jac=..., bounds=..., method="sqp")`` from this
project's ``optim`` package, on the box mapped to the unit cube, with central-difference
gradients evaluated in one batched model call. Every point the optimizer visits is a model
evaluation, and the bound is the best value seen, so the bounds are attained values: an inner
estimate, exact when the optimizer finds the global extrema.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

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
from .sampling import sample_points

__all__ = ["optimization"]

#: Finite-difference step in the unit cube (central differences: error ~ h**2 + eps/h).
FD_STEP = 1e-6


class _Objective:
    """``sense * f_k(x(t))`` on the unit cube, remembering the best point seen."""

    def __init__(self, evaluator: Evaluator, box: Box, k: int, sense: float) -> None:
        self.ev = evaluator
        self.box = box
        self.k = k
        self.sense = sense
        self.free = np.flatnonzero(box.free)
        self.best_val = np.inf
        self.best_x: NDArray | None = None

    def x(self, t: NDArray) -> NDArray:
        x = self.box.lo.copy()
        x[self.free] = self.box.lo[self.free] + np.clip(t, 0, 1) * (
            self.box.hi[self.free] - self.box.lo[self.free]
        )
        return np.clip(x, self.box.lo, self.box.hi)

    def _eval(self, T: NDArray) -> NDArray:
        X = np.array([self.x(t) for t in T])
        v = self.sense * self.ev.matrix(X)[:, self.k]
        i = int(np.argmin(v))
        if v[i] < self.best_val:
            self.best_val = float(v[i])
            self.best_x = X[i]
        return v

    def fun(self, t: NDArray) -> float:
        return float(self._eval(np.asarray(t, dtype=np.float64)[None, :])[0])

    def jac(self, t: NDArray) -> NDArray:
        t = np.asarray(t, dtype=np.float64)
        d = len(t)
        up = np.minimum(t + FD_STEP, 1.0)
        dn = np.maximum(t - FD_STEP, 0.0)
        T = np.empty((2 * d, d))
        for i in range(d):
            T[2 * i] = t
            T[2 * i, i] = up[i]
            T[2 * i + 1] = t
            T[2 * i + 1, i] = dn[i]
        v = self._eval(T)
        return (v[0::2] - v[1::2]) / (up - dn)


def _run_optimizer(
    fun: Callable, jac: Callable, t0: NDArray, maxiter: int, errors: list[str]
) -> str:
    """Minimize on the unit cube; returns the name of the optimizer that ran."""
    bounds = [(0.0, 1.0)] * len(t0)
    try:
        import optim

        minimize = optim.minimize
    except (ImportError, AttributeError):
        minimize = None
    if minimize is not None:
        try:
            minimize(fun, t0, jac=jac, bounds=bounds, method="sqp", options={"maxiter": maxiter})
            return "optim.minimize(method='sqp')"
        except Exception as e:  # noqa: BLE001 - recorded, then the fallback below runs
            errors.append(f"optim.minimize failed: {type(e).__name__}: {e}")
    # Fallback, only while optim.minimize is missing or fails: scipy's L-BFGS-B on the same
    # bounded problem. The result's info["optimizer"] records that it ran.
    from scipy.optimize import minimize as scipy_minimize

    scipy_minimize(fun, t0, jac=jac, bounds=bounds, method="L-BFGS-B", options={"maxiter": maxiter})
    return "scipy.optimize.minimize(method='L-BFGS-B') [fallback: optim.minimize unavailable]"


@register_method("optimization")
def optimization(
    evaluator: Evaluator, boxes: Sequence[Box], **options: Any
) -> list[IntervalResult]:
    """Multistart bound-constrained min and max of every output element, per box.

    Options
    -------
    n_starts : int
        Starts per bound (default 3): the previous level's optimum when there is one, then the
        best screening points.
    n_screen : int
        Screening design size per box (default ``max(8, 4 * n_free)``), Latin hypercube.
    maxiter : int
        Iterations per optimizer run (default 100).
    seed : int
        Seed of the screening designs (default 0).
    warm_start : dict, optional
        ``{"argmin": {...}, "argmax": {...}}`` points (as in :class:`IntervalResult`) used as
        extra starts for the first box processed; :mod:`uncertainty.propagation.auto` passes the
        vertices or samples it already has.
    """
    check_options(
        "optimization", options, ["n_starts", "n_screen", "maxiter", "seed", "warm_start"]
    )
    n_starts = int(options.get("n_starts", 3))
    maxiter = int(options.get("maxiter", 100))
    seeds = np.random.SeedSequence(options.get("seed", 0)).spawn(len(boxes))
    warm = options.get("warm_start")
    prev_lo: NDArray | None = None
    prev_hi: NDArray | None = None
    prev_pmin: NDArray | None = None
    prev_pmax: NDArray | None = None
    probe_nfev = 0
    if warm is not None:
        if not evaluator.output_shapes:
            before = evaluator.nfev
            evaluator.matrix(boxes[-1].mid[None, :])  # learn the output layout
            probe_nfev = evaluator.nfev - before
        prev_pmin = flatten_points(warm["argmin"], evaluator)
        prev_pmax = flatten_points(warm["argmax"], evaluator)
    results: list[IntervalResult | None] = [None] * len(boxes)
    optimizers: set[str] = set()
    for j in reversed(range(len(boxes))):
        box = boxes[j]
        start_nfev = evaluator.nfev - probe_nfev  # the probe counts with the first box
        probe_nfev = 0
        errors: list[str] = []
        nfree = int(np.count_nonzero(box.free))
        n_screen = int(options.get("n_screen", max(8, 4 * nfree)))
        X0 = sample_points(box, n_screen if nfree else 0, "lhs", seeds[j])
        F0 = evaluator.matrix(X0)
        m = F0.shape[1]
        flo = F0.min(axis=0)
        fhi = F0.max(axis=0)
        pmin = X0[np.argmin(F0, axis=0)]
        pmax = X0[np.argmax(F0, axis=0)]
        if nfree:
            for k in range(m):
                for sense, F_order, warm_pts in (
                    (1.0, F0[:, k], prev_pmin),
                    (-1.0, -F0[:, k], prev_pmax),
                ):
                    obj = _Objective(evaluator, box, k, sense)
                    starts = []
                    if warm_pts is not None and box.contains(warm_pts[k]):
                        starts.append(warm_pts[k])
                    for i in np.argsort(F_order):
                        if len(starts) >= n_starts:
                            break
                        if not any(np.array_equal(X0[i], s) for s in starts):
                            starts.append(X0[i])
                    free = box.free
                    for s in starts:
                        t0 = (s[free] - box.lo[free]) / (box.hi[free] - box.lo[free])
                        optimizers.add(_run_optimizer(obj.fun, obj.jac, t0, maxiter, errors))
                    if obj.best_x is not None:
                        val = sense * obj.best_val
                        if sense > 0 and val < flo[k]:
                            flo[k], pmin[k] = val, obj.best_x
                        if sense < 0 and val > fhi[k]:
                            fhi[k], pmax[k] = val, obj.best_x
        # nesting: the smaller box's extrema are attained inside this box too
        if (
            prev_lo is not None
            and prev_hi is not None
            and prev_pmin is not None
            and prev_pmax is not None
            and j < len(boxes) - 1
        ):
            take = prev_lo < flo
            flo[take], pmin[take] = prev_lo[take], prev_pmin[take]
            take = prev_hi > fhi
            fhi[take], pmax[take] = prev_hi[take], prev_pmax[take]
        prev_lo, prev_hi, prev_pmin, prev_pmax = flo, fhi, pmin, pmax
        results[j] = IntervalResult(
            bounds=pack_bounds(evaluator, flo, fhi),
            kind=BoundKind.INNER,
            conditions=(
                f"inner estimate (attained values); exact if the multistart optimizer "
                f"({n_starts} starts per bound) found the global extrema"
            ),
            nfev=evaluator.nfev - start_nfev,
            method="optimization",
            success=not errors,
            message="; ".join(errors) if errors else "optimizations ran",
            argmin=points_by_output(evaluator, pmin),
            argmax=points_by_output(evaluator, pmax),
            info={"optimizer": sorted(optimizers), "optimizer_errors": errors},
        )
    return [r for r in results if r is not None]
