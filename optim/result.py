"""The result of :func:`optim.minimize`: scipy's ``OptimizeResult`` with a history."""

from __future__ import annotations

from typing import Any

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
}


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
