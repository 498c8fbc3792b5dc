"""The package's exception hierarchy.

Everything raised on purpose by :mod:`uncertainty` derives from :class:`UncertaintyError`, and
each class also derives from the built-in exception a caller would expect (``ValueError``,
``KeyError``, ``ZeroDivisionError``), so ``except ValueError`` keeps working.
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = [
    "EmptyIntersectionError",
    "FuzzyNumberError",
    "InputError",
    "IntervalDomainError",
    "IntervalError",
    "ModelOutputError",
    "PropagationError",
    "UncertaintyError",
    "UnknownNameError",
]


class UncertaintyError(Exception):
    """Base class of every error raised on purpose by :mod:`uncertainty`."""


class IntervalError(UncertaintyError, ValueError):
    """Invalid interval bounds (``lo > hi``, NaN, a lower bound of +inf, ...)."""


class IntervalDomainError(IntervalError):
    """An interval lies wholly outside the domain of a function (``sqrt([-2, -1])``)."""


class EmptyIntersectionError(IntervalError):
    """Two intervals that were to be intersected do not overlap."""


class FuzzyNumberError(UncertaintyError, ValueError):
    """Invalid fuzzy number (``lower > mode``, NaN) or invalid alpha level."""


class InputError(UncertaintyError, ValueError):
    """An uncertain input, a mode or an option is not acceptable; the message names it."""


class ModelOutputError(UncertaintyError, ValueError):
    """The model returned something other than a dict of arrays with the right batch size."""


class PropagationError(UncertaintyError, RuntimeError):
    """A propagation method could not produce bounds (e.g. the model rejects intervals)."""


class UnknownNameError(UncertaintyError, KeyError):
    """A registry lookup failed; the message lists what is available."""

    def __init__(self, kind: str, name: str, available: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.available = tuple(sorted(available))
        super().__init__(f"unknown {kind} {name!r}; available: {', '.join(self.available)}")

    def __str__(self) -> str:  # KeyError would quote the message otherwise
        return str(self.args[0])
