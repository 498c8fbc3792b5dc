"""The result of :func:`optim.minimize`: scipy's ``OptimizeResult`` with a history."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.optimize import OptimizeResult

#: Status codes shared by every method of :mod:`optim`.
STATUS_MESSAGES: dict[int, str] = {
    0: "Optimization terminated successfully (scaled KKT conditions satisfied).",
    1: "Iteration limit reached.",
    2: "Problem appears infeasible: converged to a point that minimises constraint violation "
       "without satisfying the constraints.",
    3: "Line search failed to reduce the merit function.",
    4: "QP subproblem could not be solved accurately by any back-end.",
    5: "Stopped by the callback.",
    6: "Inner unconstrained minimisation failed.",
    7: "Problem appears unbounded below.",
    8: "Function evaluation limit reached.",
}


def callback_reporter(callback: Callable[..., Any] | None
                      ) -> Callable[[np.ndarray, float], bool] | None:
    """The user's callback in either of scipy's styles, as ``report(x, f) -> stop``.

    ``callback(intermediate_result=OptimizeResult(x=..., fun=...))`` when the callback has a
    parameter of that name, else ``callback(x)``; ``report`` returns True when the callback
    raised ``StopIteration`` (scipy's way to ask for a stop). ``None`` for no callback.
    """
    if callback is None:
        return None
    try:
        wants_result = "intermediate_result" in inspect.signature(callback).parameters
    except (TypeError, ValueError):
        wants_result = False

    def report(x: np.ndarray, f: float) -> bool:
        try:
            if wants_result:
                callback(intermediate_result=OptimizeResult(x=x.copy(), fun=f))
            else:
                callback(x.copy())
        except StopIteration:
            return True
        return False

    return report


class OptimResult(OptimizeResult):
    """Result of :func:`optim.minimize`.

    Besides scipy's fields (``x, fun, success, status, message, nit, nfev, njev, maxcv, jac``)
    it holds ``multipliers`` (dict with ``"eq"``, ``"ineq"`` in the order of the normal form,
    ``"lower"``/``"upper"`` for the bounds, and ``"constraints"``: one array per user constraint
    object), ``kkt`` (final scaled stationarity and complementarity), ``method``, ``qp_solver``
    and ``history``: a list with one dict per iteration.

    History columns of ``"sqp"``: ``nit``, ``fun``, ``maxcv`` (largest violation),
    ``stationarity`` and ``complementarity`` (scaled KKT residuals at that iterate, with the
    multipliers of the QP solved there), ``step_length`` (line-search step that led to the
    iterate), ``step_norm`` (max-norm of the QP step taken from it), ``merit`` (l1 merit value),
    ``qp_status``, ``qp_solver``, ``qp_log`` (every QP attempt), ``elastic``, ``soc`` (whether a
    second-order correction was accepted) and ``nfev``. Of ``"penalty"``: ``nit``, ``fun``,
    ``maxcv``, ``penalty`` (r), ``eps`` (interior transition), ``inner_nit``,
    ``inner_success``, ``inner_message``, ``nfev``.
    """

    def history_frame(self) -> Any:
        """Return the per-iteration history as a :class:`pandas.DataFrame`, a row per iteration."""
        import pandas as pd

        return pd.DataFrame(list(self.get("history", [])))

    def kkt_residual(self) -> float:
        """Largest of the final scaled stationarity and complementarity residuals."""
        kkt = self.get("kkt", {})
        return float(max(kkt.get("stationarity", float("inf")),
                         kkt.get("complementarity", 0.0)))
