"""The package's exception hierarchy.

Library code raises these (never a bare ``ValueError`` from deep inside a model), so that the CLI
can print one clear message and exit with code 2, and callers can catch everything of ours with
``except FuzzyWingError``.
"""

from __future__ import annotations

import difflib

__all__ = ["DomainError", "FuzzyWingError", "OutputError", "ProblemFileError",
           "UnknownNameError"]


class FuzzyWingError(Exception):
    """Base class of every error raised on purpose by :mod:`fuzzywing`."""


class ProblemFileError(FuzzyWingError, ValueError):
    """A problem file cannot be read or does not validate.

    The message names the file, the key path, what was expected and what was found.
    """

    def __init__(self, message: str, *, path: str | None = None, key: str | None = None) -> None:
        self.path = path
        self.key = key
        where = []
        if path is not None:
            where.append(str(path))
        if key is not None:
            where.append(f"[{key}]")
        prefix = ": ".join([" ".join(where)]) + ": " if where else ""
        super().__init__(prefix + message)


class DomainError(FuzzyWingError, ValueError):
    """A physical quantity passed to an analysis is out of its domain (non-positive, NaN, ...).

    ``quantity`` names the offending input.
    """

    def __init__(self, message: str, *, quantity: str | None = None) -> None:
        self.quantity = quantity
        super().__init__(message)


class UnknownNameError(FuzzyWingError, KeyError):
    """A registry lookup failed; the message lists what is available."""

    def __init__(self, kind: str, name: str, available: list[str] | tuple[str, ...]) -> None:
        self.kind = kind
        self.name = name
        self.available = tuple(available)
        close = difflib.get_close_matches(str(name), [str(a) for a in self.available], n=1,
                                          cutoff=0.6)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        super().__init__(f"unknown {kind} {name!r}{hint}; "
                         f"available: {', '.join(sorted(available))}")

    def __str__(self) -> str:  # KeyError would quote the message otherwise
        return str(self.args[0])


class OutputError(FuzzyWingError, OSError):
    """An output folder cannot be created or written (found before any computation starts)."""
