"""Exceptions of the optim package.

Every error raised for bad input derives from :class:`ValueError` as well, so callers that treat
scipy's errors generically keep working.
"""

from __future__ import annotations

from collections.abc import Iterable


class OptimError(Exception):
    """Base class of every error raised by :mod:`optim`."""


class InputError(OptimError, ValueError):
    """An argument of :func:`optim.minimize` is malformed (shape, bounds, option, ...)."""


class UnknownNameError(InputError):
    """A name looked up in a registry (method, QP solver, option) does not exist.

    Parameters
    ----------
    kind : str
        What was looked up, e.g. ``"method"`` or ``"qp_solver"``.
    name : str
        The name that was asked for.
    available : iterable of str
        The valid names, listed in the message.

    """

    def __init__(self, kind: str, name: str, available: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.available = sorted(available)
        super().__init__(
            f"unknown {kind} {name!r}; available: {', '.join(self.available) or '(none)'}"
        )


class EvaluationError(InputError):
    """The objective or a constraint is not finite at the start point."""


class QPSolverError(OptimError):
    """A QP back-end raised or could not be set up; wraps the back-end's exception."""
