"""The public entry point :func:`minimize` and its registry of methods."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np
import scipy.optimize

from .exceptions import InputError, UnknownNameError
from .problem import NLP
from .result import OptimResult
from .sqp import SQPOptions, minimize_sqp


def _parse_options(cls: type, options: dict[str, Any] | None, method: str) -> Any:
    options = dict(options or {})
    valid = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(options) - set(valid))
    if unknown:
        raise InputError(f"unknown option(s) {unknown} for method {method!r}; "
                         f"valid options: {', '.join(valid)}")
    opts = cls(**options)
    try:
        opts.check()
    except UnknownNameError:
        raise
    except ValueError as e:
        raise InputError(f"method {method!r}: {e}") from e
    return opts


def _run_sqp(fun: Callable, x0: Any, args: tuple, jac: Any, bounds: Any, constraints: Any,
             options: dict[str, Any] | None, callback: Callable | None) -> OptimResult:
    opts = _parse_options(SQPOptions, options, "sqp")
    nlp = NLP(fun, x0, args, jac, bounds, constraints, opts.finite_diff)
    return minimize_sqp(nlp, opts, callback)


def _run_penalty(fun: Callable, x0: Any, args: tuple, jac: Any, bounds: Any, constraints: Any,
                 options: dict[str, Any] | None, callback: Callable | None) -> OptimResult:
    from .penalty import PenaltyOptions, minimize_penalty

    opts = _parse_options(PenaltyOptions, options, "penalty")
    nlp = NLP(fun, x0, args, jac, bounds, constraints, opts.finite_diff)
    return minimize_penalty(nlp, opts, callback)


def _run_slsqp(fun: Callable, x0: Any, args: tuple, jac: Any, bounds: Any, constraints: Any,
               options: dict[str, Any] | None, callback: Callable | None) -> OptimResult:
    # validate shapes and bounds the same way as the other methods, then hand over to scipy
    NLP(fun, x0, args, jac, bounds, constraints)
    res = scipy.optimize.minimize(fun, np.asarray(x0, dtype=float), args=args, jac=jac,
                                  bounds=bounds, constraints=constraints, method="SLSQP",
                                  options=options, callback=callback)
    out = OptimResult(res)
    out.setdefault("njev", 0)
    out["method"] = "slsqp"
    nlp = NLP(fun, res.x, args, None, bounds, constraints)
    ce, ci = nlp.cons(res.x)
    out["maxcv"] = NLP.violation(ce, ci)
    out.setdefault("history", [])
    return out


#: name -> runner; every runner takes the arguments of :func:`minimize` in the same order.
METHODS: dict[str, Callable[..., OptimResult]] = {
    "sqp": _run_sqp,
    "penalty": _run_penalty,
    "slsqp": _run_slsqp,
}


def minimize(
    fun: Callable[..., Any],
    x0: Any,
    args: tuple = (),
    *,
    jac: Any = None,
    bounds: Any = None,
    constraints: Any = (),
    method: str = "sqp",
    options: dict[str, Any] | None = None,
    callback: Callable[..., Any] | None = None,
) -> OptimResult:
    """Minimise a scalar function subject to constraints and bounds.

    Parameters
    ----------
    fun : callable
        Objective ``fun(x, *args) -> float``.
    x0 : array_like, shape (n,)
        Start point (clipped into the bounds).
    args : tuple, optional
        Extra arguments passed to ``fun`` and ``jac``.
    jac : callable, bool or str, optional
        Gradient ``jac(x, *args) -> (n,)``; ``True`` if ``fun`` returns ``(f, grad)``; None or
        ``"2-point"``/``"3-point"`` for finite differences (scheme set by the ``finite_diff``
        option, steps kept inside the bounds).
    bounds : sequence of (min, max) pairs or scipy.optimize.Bounds, optional
        Box on ``x``; ``None`` means no bound on that side. Never violated where ``fun`` is
        evaluated.
    constraints : dict, NonlinearConstraint, LinearConstraint or a sequence of them
        In scipy's forms: dicts with ``type`` (``"eq"`` or ``"ineq"``, the latter meaning
        ``c(x) >= 0``), ``fun``, optional ``jac`` and ``args``.
    method : {"sqp", "penalty", "slsqp"}
        ``"sqp"``: SQP over qpsolvers (see :mod:`optim.sqp`); ``"penalty"``: sequential
        unconstrained minimisation (see :mod:`optim.penalty`); ``"slsqp"``: scipy's SLSQP,
        for comparison.
    options : dict, optional
        Method options; unknown names raise ``ValueError`` listing the valid ones. For
        ``"sqp"``: ``maxiter`` (200), ``tol`` (1e-6, scaled KKT), ``ctol`` (1e-8, constraint
        violation), ``ftol`` (1e-9: stationarity up to ``10 tol`` is accepted when the QP
        predicts a relative change of the merit below ``ftol``), ``qp_solver``
        (``"osqp"``, ``"clarabel"``, any solver qpsolvers has installed, or ``"cvxpy:NAME"``
        with cvxpy installed), ``hessian`` (``"bfgs"`` or a
        callable ``hess(x)`` / ``hess(x, v)`` giving the Hessian of the objective / of the
        Lagrangian ``f - sum_k v_k . c_k``), ``finite_diff`` (``"forward"``/``"central"``),
        ``soc`` (True), ``kkt_estimate`` (``"auto"``: with finite-difference gradients,
        stop on a contraction estimate of the KKT residual without a gradient at the last
        point; True/False to force), ``maxls`` (30), ``elastic_penalty`` (100),
        ``max_elastic_penalty`` (1e10), ``disp`` (False). For ``"penalty"`` see
        :class:`optim.penalty.PenaltyOptions`; for ``"slsqp"`` scipy's SLSQP options.
    callback : callable, optional
        ``callback(xk)`` or ``callback(intermediate_result=OptimizeResult)`` after each
        iteration; raising ``StopIteration`` stops the run (status 5).

    Returns
    -------
    OptimResult
        ``x, fun, success, status, message, nit, nfev, njev, maxcv, jac``, ``multipliers``,
        ``kkt`` and ``history`` (see :meth:`OptimResult.history_frame`). ``nfev`` counts every
        call of ``fun``, finite-difference calls included, as scipy does.

    Raises
    ------
    ValueError
        Mis-shaped ``x0``, inverted bounds, malformed constraints, unknown method or option,
        or an objective/constraint that is not finite at ``x0``.

    """
    if method not in METHODS:
        raise UnknownNameError("method", method, METHODS)
    return METHODS[method](fun, x0, tuple(args), jac, bounds, constraints, options, callback)
