"""optim: nonlinear programming (SQP over qpsolvers, penalty methods) with scipy's interface."""

from ._minimize import METHODS, minimize
from .exceptions import EvaluationError, InputError, OptimError, QPSolverError, UnknownNameError
from .qp import available_qp_solvers, get_qp_solver, register_qp_solver
from .result import STATUS_MESSAGES, OptimResult

__all__ = [
    "METHODS",
    "STATUS_MESSAGES",
    "EvaluationError",
    "InputError",
    "OptimError",
    "OptimResult",
    "QPSolverError",
    "UnknownNameError",
    "available_qp_solvers",
    "get_qp_solver",
    "minimize",
    "register_qp_solver",
]
