"""What the pull-up's trim must carry: the airplane's weight, the load factor, the lift.

The gross weight is ``masses.gross_weight`` when a problem states it, else two half wings
(structure and attached masses) and the additional masses of ``[masses]`` (fuselage, engines,
fuel; Table 1 of the paper prints them as numbers that are read as masses in slugs by default,
``[options].additional_masses``, or as weights in lbf). The load factor of the pull-up is
``1 + flight.pullup`` (or ``flight.pullup`` itself, ``[options].load_factor_includes_1g``), and
one half wing carries ``n W / 2``. The formulas take arrays (B,), or one sample's Python floats
(:class:`_SampleFloats`), which give the same numbers without the cost of arrays of one
element.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from fuzzywing.exceptions import UnknownNameError
from fuzzywing.structure.base import StructuralModel
from fuzzywing.units import G0

__all__ = ["LBF", "SLUG", "additional_mass", "gross_weight", "load_factor", "required_lift"]

#: Pound-force [N] and slug [kg] (exact by definition of the avoirdupois pound, NIST SP 811).
LBF = 4.4482216152605
SLUG = LBF / 0.3048  # 1 slug = 1 lbf s^2/ft = 14.593902937... kg

_ADDITIONAL = ("masses.fuselage", "masses.engines", "masses.fuel")


def _num(value: Any) -> Any:
    """A Python float as it is (one sample's value, :class:`_SampleFloats`), else an array."""
    return value if isinstance(value, float) else np.asarray(value, float)


def _sample_float(value: Any) -> Any:
    """A value of one element (an array (1,) or a number) as a Python float, else as it is."""
    if isinstance(value, float):
        return value
    v = np.asarray(value, float)
    return v.item() if v.size == 1 else value


class _SampleFloats(Mapping[str, float]):
    """The parameters of a batch of one sample as Python floats.

    The scalar formulas below (:func:`load_factor`, :func:`additional_mass`) read their
    values through :func:`_num`, so the same formulas evaluate on these floats, without the
    per-operation cost of arrays of one element, and give the same numbers.
    """

    def __init__(self, params: Mapping[str, np.ndarray]) -> None:
        self._params = params

    def __getitem__(self, key: str) -> float:
        value: float = np.asarray(self._params[key], float).item()
        return value

    def __contains__(self, key: object) -> bool:
        return key in self._params

    def __iter__(self) -> Any:
        return iter(self._params)

    def __len__(self) -> int:
        return len(self._params)


def additional_mass(params: Mapping[str, np.ndarray], reading: str = "slug") -> np.ndarray:
    """Fuselage, engines and fuel of Table 1 as a mass [kg] under ``reading``.

    ``"slug"``: the printed numbers are masses in slugs (the problem file stores them as lbf,
    as printed); ``"weight"``: they are weights in lbf.
    """
    total = sum(_num(params[k]) for k in _ADDITIONAL if k in params)
    if reading == "slug":
        return _num(total) / LBF * SLUG
    if reading == "weight":
        return _num(total) / G0
    raise UnknownNameError("additional-mass reading", reading, ["slug", "weight"])


def gross_weight(model: StructuralModel, params: Mapping[str, np.ndarray],
                 options: Mapping[str, Any]) -> np.ndarray:
    """Gross weight of the airplane [N], shape (B,).

    ``masses.gross_weight`` when the problem states it; otherwise two half wings (structure and
    attached masses) plus the additional masses of ``[masses]``.
    """
    return _gross_weight(model.structural_mass, model.attached_mass, model.batch, params,
                         options)


def _gross_weight(structural: Any, attached: Any, batch: int, params: Mapping[str, Any],
                  options: Mapping[str, Any]) -> Any:
    """:func:`gross_weight` of the half wing's masses, arrays (B,) or one sample's floats."""
    if "masses.gross_weight" in params:
        return np.broadcast_to(np.asarray(params["masses.gross_weight"], float),
                               (batch,)).copy()
    wings = 2.0 * (structural + attached)
    extra = additional_mass(params, str(options["additional_masses"]))
    return (wings + extra) * G0


def load_factor(params: Mapping[str, np.ndarray], options: Mapping[str, Any]) -> np.ndarray:
    """Load factor ``n`` of the pull-up: ``1 + pullup`` (default) or ``pullup``."""
    pull = _num(params["flight.pullup"])
    return pull + 1.0 if bool(options["load_factor_includes_1g"]) else pull


def required_lift(model: StructuralModel, params: Mapping[str, np.ndarray],
                  options: Mapping[str, Any]) -> np.ndarray:
    """Lift of one half wing in the pull-up, ``n W / 2`` [N], shape (B,)."""
    if model.batch == 1:  # one sample: the same formulas on its floats
        sample = _SampleFloats(params)
        lift = _required_lift(model.structural_mass.item(), model.attached_mass.item(), 1,
                              sample, options)
        return np.asarray(lift, float).reshape(1)
    return _required_lift(model.structural_mass, model.attached_mass, model.batch, params,
                          options)


def _required_lift(structural: Any, attached: Any, batch: int, params: Mapping[str, Any],
                   options: Mapping[str, Any]) -> Any:
    """:func:`required_lift` of the half wing's masses, arrays (B,) or one sample's floats."""
    return 0.5 * load_factor(params, options) * _gross_weight(structural, attached, batch,
                                                              params, options)
