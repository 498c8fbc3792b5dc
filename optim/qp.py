r"""QP subproblems and the registry of QP back-ends.

A subproblem is

.. math::

    \min_d \tfrac12 d^T H d + g^T d \quad\text{s.t.}\quad A_E d = b_E,\; A_I d \ge b_I,
    \; l \le d \le u,

with multipliers in the sign convention of the Lagrangian
:math:`\tfrac12 d^T H d + g^T d - \lambda_E^T (A_E d - b_E) - \lambda_I^T (A_I d - b_I)
- \mu^T d`,
so :math:`\lambda_I \ge 0` and :math:`\mu > 0` at an active lower bound, :math:`\mu < 0` at an
active upper bound.

Back-ends are registered by name. ``"osqp"`` and ``"clarabel"`` go through
:func:`qpsolvers.solve_problem` with tight tolerances; any other solver that qpsolvers has
installed is available under its qpsolvers name with that solver's defaults; ``"cvxpy:NAME"``
solves through cvxpy when cvxpy is installed. Every answer is checked: qpsolvers' ``found`` flag
and our own primal and dual residuals.
"""

from __future__ import annotations

import contextlib
import os
import sys
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np
import qpsolvers
import scipy.sparse as sp
from numpy.typing import NDArray

from .exceptions import UnknownNameError

Array = NDArray[np.float64]

#: OSQP settings for SQP steps: OSQP's defaults (eps 1e-3) give steps and multipliers far too
#: coarse for superlinear SQP convergence, so ask for 1e-9 and polish the active set (which
#: solves the reduced KKT system exactly when the active set is right).
OSQP_SETTINGS: dict[str, object] = {"eps_abs": 1e-9, "eps_rel": 1e-9, "max_iter": 20000,
                                    "polish_refine_iter": 10}
#: Second try for OSQP when the first is inaccurate: more iterations, tighter still.
OSQP_RETRY_SETTINGS: dict[str, object] = {"eps_abs": 1e-11, "eps_rel": 1e-11,
                                          "max_iter": 200000, "polish_refine_iter": 25}
#: Clarabel's interior-point tolerances (its defaults are 1e-8).
CLARABEL_SETTINGS: dict[str, object] = {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10,
                                        "tol_feas": 1e-10, "max_iter": 200}
CLARABEL_RETRY_SETTINGS: dict[str, object] = {"tol_gap_abs": 1e-12, "tol_gap_rel": 1e-12,
                                              "tol_feas": 1e-12, "max_iter": 500,
                                              "static_regularization_constant": 1e-10}
#: Accepted residual of a QP answer, relative to the size of the data (see ``_accuracy``).
QP_RESIDUAL_TOL = 1e-7


@dataclass
class QP:
    """Data of one QP subproblem (dense; converted to CSC for the back-ends)."""

    H: Array
    g: Array
    A_eq: Array
    b_eq: Array
    A_in: Array
    b_in: Array
    lb: Array
    ub: Array

    @property
    def n(self) -> int:
        """Number of variables."""
        return self.g.size


@dataclass
class QPResult:
    """Answer of a QP back-end after checking.

    Attributes
    ----------
    ok : bool
        True when the back-end reported success and the residuals are within tolerance.
    status : str
        ``"solved"``, ``"infeasible"``, ``"inaccurate"`` or ``"failed"``.

    """

    ok: bool
    status: str
    solver: str
    d: Array | None = None
    lam_eq: Array = field(default_factory=lambda: np.empty(0))
    lam_in: Array = field(default_factory=lambda: np.empty(0))
    mu: Array = field(default_factory=lambda: np.empty(0))
    primal_residual: float = np.inf
    dual_residual: float = np.inf
    detail: str = ""


QPBackend = Callable[[QP, bool], QPResult]
_REGISTRY: dict[str, QPBackend] = {}


def register_qp_solver(name: str, backend: QPBackend) -> None:
    """Register ``backend(qp, retry) -> QPResult`` under ``name``."""
    _REGISTRY[name] = backend


def available_qp_solvers() -> list[str]:
    """Names accepted by the ``qp_solver`` option."""
    names = set(_REGISTRY)
    names.update(s for s in qpsolvers.available_solvers)
    if _cvxpy_installed():
        names.update(f"cvxpy:{s}" for s in _cvxpy_solvers())
    return sorted(names)


def get_qp_solver(name: str) -> QPBackend:
    """Return the back-end called ``name``; :class:`UnknownNameError` lists the valid ones."""
    if name in _REGISTRY:
        return _REGISTRY[name]
    if name in qpsolvers.available_solvers:
        return lambda qp, retry: _solve_qpsolvers(qp, name, {})
    if name.startswith("cvxpy:") and _cvxpy_installed() and name[6:] in _cvxpy_solvers():
        return lambda qp, retry: _solve_cvxpy(qp, name[6:])
    raise UnknownNameError("qp_solver", name, available_qp_solvers())


def _accuracy(qp: QP, d: Array, lam_eq: Array, lam_in: Array, mu: Array) -> tuple[float, float]:
    """Scaled primal and dual residuals of a candidate QP solution."""
    p = 0.0
    if qp.b_eq.size:
        p = max(p, float(np.max(np.abs(qp.A_eq @ d - qp.b_eq))))
    if qp.b_in.size:
        p = max(p, float(np.max(qp.b_in - qp.A_in @ d, initial=0.0)))
    p = max(p, float(np.max(qp.lb - d, initial=0.0)), float(np.max(d - qp.ub, initial=0.0)))
    pscale = 1.0 + max(np.max(np.abs(qp.b_eq), initial=0.0), np.max(np.abs(qp.b_in), initial=0.0))
    r = qp.H @ d + qp.g - qp.A_eq.T @ lam_eq - qp.A_in.T @ lam_in - mu
    dscale = 1.0 + max(float(np.max(np.abs(qp.g))), float(np.max(np.abs(qp.H @ d))))
    dres = float(np.max(np.abs(r)))
    # multipliers of the wrong sign count as dual infeasibility
    if lam_in.size:
        dres = max(dres, float(np.max(-lam_in, initial=0.0)))
    # complementarity: interior-point answers can be primal and dual feasible yet not
    # complementary (a slightly interior d with positive multipliers)
    comp = 0.0
    if lam_in.size:
        comp = float(np.max(np.abs(lam_in * (qp.A_in @ d - qp.b_in))))
    with np.errstate(invalid="ignore"):
        gap_lo = np.where(mu > 0.0, mu * (d - qp.lb), 0.0)
        gap_up = np.where(mu < 0.0, -mu * (qp.ub - d), 0.0)
    comp = max(comp, float(np.max(np.abs(gap_lo), initial=0.0)),
               float(np.max(np.abs(gap_up), initial=0.0)))
    return p / pscale, max(dres / dscale, comp / (dscale * pscale))


def _to_problem(qp: QP) -> qpsolvers.Problem:
    H = 0.5 * (qp.H + qp.H.T)
    has_box = np.any(np.isfinite(qp.lb)) or np.any(np.isfinite(qp.ub))
    return qpsolvers.Problem(
        sp.csc_matrix(H), qp.g.copy(),
        G=sp.csc_matrix(-qp.A_in) if qp.b_in.size else None,
        h=-qp.b_in if qp.b_in.size else None,
        A=sp.csc_matrix(qp.A_eq) if qp.b_eq.size else None,
        b=qp.b_eq if qp.b_eq.size else None,
        lb=qp.lb if has_box else None,
        ub=qp.ub if has_box else None,
    )


def _infeasible_status(solver: str, sol: qpsolvers.Solution) -> bool:
    extras = sol.extras or {}
    if solver == "osqp" and "info" in extras:
        return "infeasible" in str(extras["info"].status) and "dual" not in str(
            extras["info"].status)
    if solver == "clarabel" and "status" in extras:
        return "PrimalInfeasible" in str(extras["status"])
    return False


def _solve_qpsolvers(qp: QP, solver: str, settings: dict[str, object]) -> QPResult:
    problem = _to_problem(qp)
    if qp.b_eq.size == 0 and qp.b_in.size == 0 and problem.lb is None:
        # unconstrained: H is positive definite here, a Cholesky solve is exact
        d = np.asarray(np.linalg.solve(0.5 * (qp.H + qp.H.T), -qp.g), dtype=np.float64)
        z = np.zeros(0)
        return QPResult(True, "solved", "linalg", d, z, z, np.zeros(qp.n), 0.0, 0.0)
    try:
        with warnings.catch_warnings(), _quiet_stdout(solver == "osqp"):
            warnings.simplefilter("ignore")
            sol = qpsolvers.solve_problem(problem, solver, None, False, **settings)
    except Exception as e:  # a back-end crash is a failed QP, recovered by the caller
        return QPResult(False, "failed", solver, detail=f"{type(e).__name__}: {e}")
    if not sol.found or sol.x is None or not np.all(np.isfinite(sol.x)):
        status = "infeasible" if _infeasible_status(solver, sol) else "failed"
        return QPResult(False, status, solver, detail=_status_text(solver, sol))
    d = np.asarray(sol.x, dtype=float)
    lam_eq = -np.asarray(sol.y, dtype=float) if qp.b_eq.size else np.zeros(0)
    lam_in = np.asarray(sol.z, dtype=float) if qp.b_in.size else np.zeros(0)
    zb = sol.z_box if sol.z_box is not None and np.size(sol.z_box) == qp.n else np.zeros(qp.n)
    mu = -np.asarray(zb, dtype=float)
    # clean sign noise of interior-point multipliers of inactive constraints
    lam_in = np.maximum(lam_in, 0.0)
    pres, dres = _accuracy(qp, d, lam_eq, lam_in, mu)
    ok = pres <= QP_RESIDUAL_TOL and dres <= QP_RESIDUAL_TOL
    return QPResult(ok, "solved" if ok else "inaccurate", solver, d, lam_eq, lam_in, mu,
                    pres, dres, _status_text(solver, sol))


@contextlib.contextmanager
def _quiet_stdout(active: bool) -> Iterator[None]:
    """Silence C-level stdout: OSQP 1.x prints a polishing note even with verbose off."""
    if not active:
        yield
        return
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):
        yield
        return
    sys.stdout.flush()
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), fd)
            try:
                yield
            finally:
                os.dup2(saved, fd)
    finally:
        os.close(saved)


def _status_text(solver: str, sol: qpsolvers.Solution) -> str:
    extras = sol.extras or {}
    if "info" in extras:
        info = extras["info"]
        return f"{info.status} (polish {getattr(info, 'status_polish', '?')})"
    if "status" in extras:
        return str(extras["status"])
    return "found" if sol.found else "not found"


def _osqp_settings(base: dict[str, object]) -> dict[str, object]:
    import osqp

    s = dict(base)
    # OSQP 1.x renamed "polish" to "polishing"; older versions only know "polish"
    major = int(str(getattr(osqp, "__version__", "1")).split(".")[0])
    s["polishing" if major >= 1 else "polish"] = True
    return s


def _osqp(qp: QP, retry: bool) -> QPResult:
    return _solve_qpsolvers(qp, "osqp",
                            _osqp_settings(OSQP_RETRY_SETTINGS if retry else OSQP_SETTINGS))


def _clarabel(qp: QP, retry: bool) -> QPResult:
    return _solve_qpsolvers(qp, "clarabel",
                            CLARABEL_RETRY_SETTINGS if retry else CLARABEL_SETTINGS)


register_qp_solver("osqp", _osqp)
register_qp_solver("clarabel", _clarabel)


def _cvxpy_installed() -> bool:
    try:
        import cvxpy  # noqa: F401
    except ImportError:
        return False
    return True


def _cvxpy_solvers() -> list[str]:
    import cvxpy

    return list(cvxpy.installed_solvers())


def _solve_cvxpy(qp: QP, solver: str) -> QPResult:
    import cvxpy as cp

    d = cp.Variable(qp.n)
    H = 0.5 * (qp.H + qp.H.T)
    cons = []
    eq = qp.A_eq @ d == qp.b_eq if qp.b_eq.size else None
    ineq = qp.A_in @ d >= qp.b_in if qp.b_in.size else None
    fin_lo = np.isfinite(qp.lb)
    fin_up = np.isfinite(qp.ub)
    lo = d[fin_lo] >= qp.lb[fin_lo] if fin_lo.any() else None
    up = d[fin_up] <= qp.ub[fin_up] if fin_up.any() else None
    cons = [c for c in (eq, ineq, lo, up) if c is not None]
    prob = cp.Problem(cp.Minimize(0.5 * cp.quad_form(d, cp.psd_wrap(H)) + qp.g @ d), cons)
    name = f"cvxpy:{solver}"
    try:
        prob.solve(solver=solver)
    except Exception as e:
        return QPResult(False, "failed", name, detail=f"{type(e).__name__}: {e}")
    if prob.status in ("infeasible", "infeasible_inaccurate"):
        return QPResult(False, "infeasible", name, detail=prob.status)
    if prob.status != "optimal" or d.value is None:
        return QPResult(False, "failed", name, detail=str(prob.status))
    x = np.asarray(d.value, dtype=float)
    # cvxpy's Lagrangian is f + y (A d - b) for equalities, so our lambda_E is -y; for
    # A d >= b (taken as b - A d <= 0) the dual z >= 0 enters as -z (A d - b): lambda_I = z
    lam_eq = -np.asarray(eq.dual_value, float).ravel() if eq is not None else np.zeros(0)
    lam_in = np.asarray(ineq.dual_value, float).ravel() if ineq is not None else np.zeros(0)
    mu = np.zeros(qp.n)
    if lo is not None:
        mu[fin_lo] += np.asarray(lo.dual_value, float).ravel()
    if up is not None:
        mu[fin_up] -= np.asarray(up.dual_value, float).ravel()
    lam_in = np.maximum(lam_in, 0.0)
    pres, dres = _accuracy(qp, x, lam_eq, lam_in, mu)
    ok = pres <= QP_RESIDUAL_TOL and dres <= QP_RESIDUAL_TOL
    return QPResult(ok, "solved" if ok else "inaccurate", name, x, lam_eq, lam_in, mu,
                    pres, dres, str(prob.status))


#: Which back-end to fall back on when the chosen one fails twice.
_FALLBACK = {"osqp": "clarabel", "clarabel": "osqp"}


def solve_qp(qp: QP, solver: str) -> tuple[QPResult, list[str]]:
    """Solve ``qp`` with ``solver``, recovering from failures.

    Tries the chosen back-end, then the same back-end at tighter settings, then the other
    built-in back-end. An "infeasible" verdict is returned at once (the caller switches to the
    elastic problem). Returns the final answer and a log of the attempts.
    """
    log: list[str] = []
    backend = get_qp_solver(solver)
    res = backend(qp, False)
    log.append(f"{res.solver}:{res.status}")
    if res.ok or res.status == "infeasible":
        return res, log
    res2 = backend(qp, True)
    log.append(f"{res2.solver}(retry):{res2.status}")
    if res2.ok or res2.status == "infeasible":
        return res2, log
    other = _FALLBACK.get(solver, "clarabel")
    if other != solver:
        res3 = get_qp_solver(other)(qp, True)
        log.append(f"{res3.solver}(fallback):{res3.status}")
        if res3.ok or res3.status == "infeasible":
            return res3, log
    # all inaccurate: keep the most accurate answer, flagged as not ok
    cands = [r for r in (res, res2) if r.d is not None]
    if cands:
        best = min(cands, key=lambda r: max(r.primal_residual, r.dual_residual))
        return best, log
    return res2, log


def elastic_qp(qp: QP, rho: float) -> tuple[QP, int, int]:
    """Build the elastic form of ``qp``: slacks ``v, w, t >= 0`` with cost ``rho`` per unit.

    ``A_E d - v + w = b_E`` and ``A_I d + t >= b_I``; always feasible when the box on ``d``
    is non-empty. Returns the new QP and the numbers of equality and inequality rows.
    """
    n, me, mi = qp.n, qp.b_eq.size, qp.b_in.size
    ns = 2 * me + mi
    H = np.zeros((n + ns, n + ns))
    H[:n, :n] = qp.H
    g = np.concatenate([qp.g, np.full(ns, rho)])
    A_eq = np.hstack([qp.A_eq, -np.eye(me), np.eye(me), np.zeros((me, mi))])
    A_in = np.hstack([qp.A_in, np.zeros((mi, 2 * me)), np.eye(mi)])
    lb = np.concatenate([qp.lb, np.zeros(ns)])
    ub = np.concatenate([qp.ub, np.full(ns, np.inf)])
    return QP(H, g, A_eq, qp.b_eq, A_in, qp.b_in, lb, ub), me, mi
