"""The sensitivity-guided vertex method: one vertex per bound, chosen by gradient signs.

For each output element the signs of the partial derivatives at the centre of the box (central
differences, ``2 n`` evaluations) say which bound of each input should give the largest value
and which the smallest; those two vertices are evaluated (at most ``2 m`` evaluations for ``m``
output elements, shared where they coincide). Then the signs are *checked*: the derivatives are
estimated again at each chosen vertex (one-sided differences pointing into the box, ``n``
evaluations per vertex) and must agree with the signs at the centre. When they agree the bounds
are exact for a function monotone in each input over the box; when they do not, the result
says so, and the bounds are only an inner estimate (they are still attained values).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..model import Evaluator
from ._base import (
    BoundKind,
    Box,
    IntervalResult,
    check_options,
    pack_bounds,
    points_by_output,
    register_method,
)

__all__ = ["gradient_signs", "sensitivity"]

#: Finite-difference step as a fraction of each input's width: small enough to stay local,
#: large enough (against round-off ~ eps/step) to get a sign right.
DEFAULT_STEP = 1e-4


def _fd_points(base: NDArray, box: Box, step: float, central: bool) -> tuple[NDArray, NDArray]:
    """Perturbed points around ``base`` for each free input; returns points and step sizes."""
    free = np.flatnonzero(box.free)
    h = step * (box.hi - box.lo)
    pts = []
    hs = []
    for i in free:
        if central:
            p, m = base.copy(), base.copy()
            p[i] += h[i]
            m[i] -= h[i]
            pts += [p, m]
            hs.append(2 * h[i])
        else:
            # one-sided, pointing into the box from a vertex (or from wherever base sits)
            direction = 1.0 if base[i] - box.lo[i] <= box.hi[i] - base[i] else -1.0
            p = base.copy()
            p[i] += direction * h[i]
            pts.append(p)
            hs.append(direction * h[i])
    return np.array(pts).reshape(-1, len(base)), np.array(hs)


def gradient_signs(
    evaluator: Evaluator, box: Box, base: NDArray, step: float, *, central: bool,
    f_base: NDArray | None = None,
) -> NDArray[np.int8]:
    """Signs (``-1, 0, +1``) of the partial derivatives, shape ``(m, n)``, free inputs only."""
    n = len(box.names)
    free = np.flatnonzero(box.free)
    P, h = _fd_points(base, box, step, central)
    if len(P) == 0:
        return np.zeros((evaluator.n_outputs, n), dtype=np.int8)
    F = evaluator.matrix(P)
    if central:
        g = (F[0::2] - F[1::2]) / h[:, None]
    else:
        assert f_base is not None
        g = (F - f_base[None, :]) / h[:, None]
    signs = np.zeros((F.shape[1], n), dtype=np.int8)
    signs[:, free] = np.sign(g.T).astype(np.int8)
    return signs


@register_method("sensitivity")
def sensitivity(
    evaluator: Evaluator, boxes: Sequence[Box], **options: Any
) -> list[IntervalResult]:
    """Gradient-sign vertices, then a monotonicity check at those vertices.

    Options
    -------
    step : float
        Finite-difference step as a fraction of each input's width (default 1e-4).
    check : bool
        Re-estimate the signs at the chosen vertices (default True).
    """
    check_options("sensitivity", options, ["step", "check"])
    step = float(options.get("step", DEFAULT_STEP))
    do_check = bool(options.get("check", True))
    results = []
    for box in boxes:
        start = evaluator.nfev
        c = box.mid
        f_c = evaluator.matrix(c[None, :])[0]
        s = gradient_signs(evaluator, box, c, step, central=True)  # (m, n)
        # zero slope: the input looks irrelevant to this output; either bound will do
        xmax = np.where(s >= 0, box.hi, box.lo)
        xmin = np.where(s >= 0, box.lo, box.hi)
        V = np.unique(np.concatenate([xmin, xmax]), axis=0)
        FV = evaluator.matrix(V)
        m = len(f_c)
        idx_min = np.array([np.flatnonzero((V == xmin[j]).all(axis=1))[0] for j in range(m)])
        idx_max = np.array([np.flatnonzero((V == xmax[j]).all(axis=1))[0] for j in range(m)])
        cols = np.arange(m)
        flo = np.minimum(FV[idx_min, cols], f_c)
        fhi = np.maximum(FV[idx_max, cols], f_c)
        pmin = np.where((FV[idx_min, cols] <= f_c)[:, None], xmin, c[None, :])
        pmax = np.where((FV[idx_max, cols] >= f_c)[:, None], xmax, c[None, :])
        failed: list[str] = []
        if do_check:
            for v, fv in zip(V, FV, strict=True):
                sv = gradient_signs(evaluator, box, v, step, central=False, f_base=fv)
                # outputs whose chosen vertex this is
                for j in range(m):
                    if (v == xmin[j]).all() or (v == xmax[j]).all():
                        bad = (sv[j] * s[j]) < 0
                        if bad.any():
                            names = [box.names[i] for i in np.flatnonzero(bad)]
                            failed.append(f"output element {j}: sign of d/d{names} changes")
        ok = not failed
        results.append(
            IntervalResult(
                bounds=pack_bounds(evaluator, flo, fhi),
                kind=BoundKind.EXACT_IF if ok else BoundKind.INNER,
                conditions=(
                    "exact if every output is monotone in each input over the box (gradient "
                    "signs agreed at the centre and at the chosen vertices)"
                    if ok
                    else "inner estimate: the monotonicity check failed ("
                    + "; ".join(sorted(set(failed))[:5])
                    + ")"
                ),
                nfev=evaluator.nfev - start,
                method="sensitivity",
                success=ok,
                message="signs checked" if do_check else "signs not checked",
                argmin=points_by_output(evaluator, pmin),
                argmax=points_by_output(evaluator, pmax),
                info={"signs": s},
            )
        )
    return results
