"""Reference problems with known optima, shared by the tests and the benchmark."""

from .hock_schittkowski import HS_PROBLEMS, TestProblem, get_problem

__all__ = ["HS_PROBLEMS", "TestProblem", "get_problem"]
