"""Units: one pint registry, parsing of quantity strings, conversion to and from SI.

Problem files state every quantity with its unit as the paper prints it; the loader converts each
once to SI (m, kg, s, N, Pa, rad), which is the only system used inside the kernel. Reports
convert back to the paper's units with :func:`from_si`.
"""

from __future__ import annotations

import re
from functools import lru_cache
from typing import Any

import numpy as np
import pint

__all__ = ["G0", "from_si", "parse_quantity", "si_unit_of", "to_si", "ureg"]

ureg: pint.UnitRegistry = pint.UnitRegistry()
_NUMBER_FIRST = re.compile(r"^\s*[-+]?(\d|\.\d|nan\b|inf\b)", re.IGNORECASE)
"""The package's single unit registry (mixing registries is an error in pint)."""

#: Standard acceleration of gravity [m/s^2] (CGPM 1901; ISO 80000-3). The paper's g.
G0: float = 9.80665


@lru_cache(maxsize=4096)
def parse_quantity(text: str) -> pint.Quantity:
    """Parse ``"15.95e6 psi"`` (or a bare number, read as dimensionless) into a pint quantity.

    Raises
    ------
    ValueError
        If the text is not a number followed by a unit pint knows.
    """
    if not isinstance(text, str):
        raise ValueError(f"expected a quantity string such as '1.6 ft', found {text!r}")
    if not _NUMBER_FIRST.match(text):
        raise ValueError(f"cannot parse {text!r} as a quantity: it must start with a number, "
                         f"e.g. '1.6 ft'")
    try:
        q: Any = ureg.Quantity(text.strip())
    except Exception as exc:  # pint raises several unrelated types for bad strings
        raise ValueError(f"cannot parse {text!r} as a quantity: {exc}") from exc
    if not isinstance(q, ureg.Quantity):  # a bare number parses to a Python float
        q = ureg.Quantity(float(q), "")
    if not isinstance(q.magnitude, (int, float, np.floating, np.integer)):
        raise ValueError(f"expected one number with a unit, found {text!r}")
    return q


def to_si(q: pint.Quantity) -> float:
    """Magnitude of ``q`` in SI base units (radians for angles)."""
    return float(q.to_base_units().magnitude)


@lru_cache(maxsize=1024)
def _factor(unit: str) -> float:
    return float(ureg.Quantity(1.0, unit).to_base_units().magnitude)


def from_si(value: float | np.ndarray, unit: str) -> float | np.ndarray:
    """Convert an SI value (or array) to ``unit`` (e.g. ``from_si(1e5, "psi")``).

    Only multiplicative units (no offset temperatures) are supported, which is all the paper uses.
    """
    if unit in ("", "1", "dimensionless"):
        return value
    factor = _factor(unit)
    return np.asarray(value) / factor if isinstance(value, np.ndarray) else value / factor


def si_unit_of(unit: str) -> str:
    """The SI base unit string of ``unit`` (for messages and JSON)."""
    return f"{ureg.Quantity(1.0, unit).to_base_units().units:~}"
