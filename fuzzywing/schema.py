"""What a problem file may contain: every key, its physical dimension and its admissible range.

The schema is data, not code: one :class:`QuantitySpec` per numeric key and one
:class:`OptionSpec` per setting, grouped by section. Structural models add their own keys by
calling :func:`register_model_schema` (the beam and the finite-element wing differ in
``[geometry]`` and in a few load-case keys). The loader (:mod:`fuzzywing.problem`) checks a file
against the union of the common schema and its model's schema.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from typing import Any

__all__ = [
    "COMMON_SCHEMA",
    "OptionSpec",
    "QuantitySpec",
    "model_schema",
    "option_error",
    "register_model_schema",
]

# pint dimensionality strings
DIMENSIONLESS = "dimensionless"
LENGTH = "[length]"
AREA = "[length] ** 2"
MASS = "[mass]"
TIME = "[time]"
VELOCITY = "[length] / [time]"
FORCE = "[length] * [mass] / [time] ** 2"
PRESSURE = "[mass] / [length] / [time] ** 2"
DENSITY = "[mass] / [length] ** 3"
FREQUENCY = "1 / [time]"
ANGLE = "dimensionless"  # pint treats radians and degrees as dimensionless
STIFFNESS = "[mass] / [time] ** 2"
INERTIA = "[length] ** 2 * [mass]"
TIRE = "tire"  # alpha of F = alpha*delta**beta: force / length**beta, checked against beta


@dataclass(frozen=True)
class QuantitySpec:
    """One numeric key: its dimension and what values are admissible.

    Attributes
    ----------
    dimension : str
        pint dimensionality string, e.g. ``"[mass] / [length] / [time] ** 2"`` for a stress.
    positive : bool
        The value must be > 0 (a stiffness, a density); otherwise >= 0 is required when
        ``nonnegative`` and any finite value otherwise.
    required : bool
        The key must be present.
    array : bool
        The value is a list of quantities (a polyline), not one quantity.
    example : str
        An example of a valid value, quoted in error messages.
    """

    dimension: str
    positive: bool = True
    nonnegative: bool = True
    required: bool = True
    array: bool = False
    example: str = ""
    upper: float | None = None  # an inclusive SI upper limit, e.g. 1 for a fraction


@dataclass(frozen=True)
class OptionSpec:
    """One non-numeric setting: its type, its choices and its default."""

    type: type | tuple[type, ...]
    default: Any
    choices: tuple[Any, ...] | None = None
    description: str = ""


def _q(dim: str, example: str, **kw: Any) -> QuantitySpec:
    return QuantitySpec(dimension=dim, example=example, **kw)


_UNIT_FRACTION = dict(upper=1.0)

COMMON_SCHEMA: dict[str, dict[str, QuantitySpec]] = {
    "material": {
        "youngs_modulus": _q(PRESSURE, "15.95e6 psi"),
        "shear_modulus": _q(PRESSURE, "6.38e6 psi", required=False),
        "poissons_ratio": _q(DIMENSIONLESS, "0.333", required=False, upper=0.5),
        "density": _q(DENSITY, "0.10 lb/in**3"),
    },
    "masses": {
        "fuselage": _q(FORCE, "279.25 lbf", required=False),
        "engines": _q(FORCE, "139.6 lbf", required=False),
        "fuel": _q(FORCE, "210.75 lbf", required=False, positive=False),
        "fuselage_payload": _q(FORCE, "72000 lbf", required=False),
        "gross_weight": _q(FORCE, "192500 lbf", required=False),
    },
    "flight": {
        "altitude": _q(LENGTH, "35000 ft", positive=False),
        "pressure": _q(PRESSURE, "498 lbf/ft**2"),
        "speed_of_sound": _q(VELOCITY, "973.3 ft/s", required=False),
        "density": _q(DENSITY, "7.36e-4 lbf*s**2/ft**4"),
        "mach": _q(DIMENSIONLESS, "2.0"),
        "pullup": _q(DIMENSIONLESS, "2.0"),
        "duration": _q(TIME, "1 hour", required=False),
        "ratio_of_specific_heats": _q(DIMENSIONLESS, "1.4"),
    },
    "landing": {
        "unsprung_weight": _q(FORCE, "719.36 lbf"),
        "strut_inclination": _q(ANGLE, "0 deg", positive=False, nonnegative=False),
        "gear_station": _q(LENGTH, "5.904 ft", positive=False),
        "gear_x": _q(LENGTH, "80.5 in", positive=False, nonnegative=False, required=False),
        "lift_factor": _q(DIMENSIONLESS, "1.01", positive=False),
        "duration": _q(TIME, "0.3 s"),
        "tire_alpha": _q(TIRE, "1.25e6 lbf/ft**1.22"),
        "tire_beta": _q(DIMENSIONLESS, "1.22"),
        "sink_velocity": _q(VELOCITY, "118.1 in/s"),
        "horizontal_velocity": _q(VELOCITY, "147.6 in/s", positive=False),
    },
    "gust": {
        "max_velocity": _q(VELOCITY, "9.84 ft/s"),
        "length_chords": _q(DIMENSIONLESS, "10"),
        "forward_velocity": _q(VELOCITY, "508 ft/s"),
        "altitude": _q(LENGTH, "24993.6 ft", positive=False),
        "turbulence_scale": _q(LENGTH, "2500 ft"),
        "design_intensity": _q(VELOCITY, "9.84 ft/s"),
    },
    "taxi": {
        "speed": _q(VELOCITY, "2 ft/s"),
        "main_gear_weight": _q(FORCE, "719.36 lbf"),
        "nose_gear_weight": _q(FORCE, "359.68 lbf"),
        "airplane_weight": _q(FORCE, "386464 lbf", required=False),
        "pitch_inertia": _q(INERTIA, "0.645e8 lbf*in*s**2", required=False),
        "damping": _q(DIMENSIONLESS, "0.025", positive=False),
        "time_step": _q(TIME, "0.002 s"),
        "main_tire_stiffness": _q(STIFFNESS, "7.1377 lbf/in"),
        "nose_tire_stiffness": _q(STIFFNESS, "0.9993 lbf/in"),
        "main_static_force": _q(FORCE, "6519 lbf"),
        "nose_static_force": _q(FORCE, "786.87 lbf"),
        "main_friction": _q(FORCE, "505.8 lbf", positive=False),
        "nose_friction": _q(FORCE, "303.5 lbf", positive=False),
        "gear_distance": _q(LENGTH, "20 ft"),
        # not in the paper: simulated time of the taxi run (default: both gears over the profile
        # plus one period of the slowest mode on the tires; fuzzywing.analysis.taxiing)
        "duration": _q(TIME, "30 s", required=False),
    },
    "limits": {
        "frequency_1_lower": _q(FREQUENCY, "12.5664 rad/s", positive=False),
        "frequency_1_upper": _q(FREQUENCY, "45.1328 rad/s"),
        "frequency_2_lower": _q(FREQUENCY, "10.2656 rad/s", positive=False),
        "frequency_2_upper": _q(FREQUENCY, "150.7968 rad/s"),
        "tip_deflection": _q(LENGTH, "5.937 ft"),
        "root_aoa": _q(ANGLE, "0.05 rad"),
        "stress_steady": _q(PRESSURE, "3.5756e7 lbf/ft**2"),
        "stress_taxi": _q(PRESSURE, "8.2213e4 lbf/ft**2"),
        "stress_landing": _q(PRESSURE, "1.7731e7 lbf/ft**2"),
        "stress_gust": _q(PRESSURE, "4.665e5 lbf/ft**2"),
        "flutter_mach_lower": _q(DIMENSIONLESS, "1.89", required=False),
    },
    "options.runway": {
        "bump_height": _q(LENGTH, "0.1 ft", positive=False),
        "bump_length": _q(LENGTH, "20 ft"),
        "roughness_coefficient": _q(LENGTH, "5e-6 ft", positive=False),
    },
}

#: Settings of ``[options]`` common to every model.
COMMON_OPTIONS: dict[str, OptionSpec] = {
    "flutter_modes": OptionSpec(int, 4, description="modes kept in the flutter analysis"),
    "piston_order": OptionSpec(int, 2, (1, 2, 3), "order of piston theory"),
    "structural_damping": OptionSpec((int, float), 0.0,
                                     description="modal damping ratio of the landing and "
                                                 "gust modes"),
    "flutter_mach_max": OptionSpec((int, float), 30.0, description="flutter search limit"),
    "flutter_mach_min": OptionSpec((int, float), 1.0,
                                   description="lowest Mach number of the flutter search"),
    "flutter_mach_step": OptionSpec((int, float), 0.25,
                                    description="Mach step of the flutter search's grid"),
    "flutter_damping": OptionSpec((int, float), 0.0,
                                  description="modal damping ratio in flutter"),
    "flutter_method": OptionSpec(str, "auto", ("auto", "hurwitz", "eig"),
                                 "stability function of the flutter search"),
    "additional_masses": OptionSpec(str, "slug", ("slug", "weight"),
                                    "reading of Table 1's additional masses"),
    "load_factor_includes_1g": OptionSpec(bool, True,
                                          description="n = 1 + pull-up (else n = pull-up)"),
    "taxi_modes": OptionSpec(int, 5, description="wing modes of the taxiing analysis "
                                                 "(Tables 1 and 3: N = 5)"),
    "landing_modes": OptionSpec(int, 1, description="wing modes of the landing analysis "
                                                    "(besides the rigid body)"),
    "gust_modes": OptionSpec(int, 1, description="wing modes of the gust analysis "
                                                 "(besides the rigid body)"),
    "gust_aero": OptionSpec(str, "unsteady", ("unsteady", "quasi_steady"),
                            "gust aerodynamics: Wagner and Kussner lags, or quasi-steady"),
    "trim_inertia_relief": OptionSpec(bool, False,
                                      description="include the wing's inertia relief in trim"),
    "runway_profile": OptionSpec(str, "one_minus_cosine", ("one_minus_cosine", "psd"),
                                 "taxiing runway profile"),
}

#: ``[options.runway]`` settings that are not quantities.
RUNWAY_OPTIONS: dict[str, OptionSpec] = {
    "seed": OptionSpec(int, 1, description="seed of the stochastic runway profile"),
}

def option_error(value: Any, spec: OptionSpec) -> str | None:
    """What is wrong with ``value`` for the option ``spec``, or None if nothing is."""
    types = spec.type if isinstance(spec.type, tuple) else (spec.type,)
    ok = bool in types if isinstance(value, bool) else isinstance(value, types)
    if not ok:
        names = " or ".join(t.__name__ for t in types)
        return f"expected {names} ({spec.description}), found {value!r}"
    if spec.choices is not None and value not in spec.choices:
        close = difflib.get_close_matches(str(value), [str(c) for c in spec.choices], n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        return f"expected one of {', '.join(map(repr, spec.choices))}, found {value!r}{hint}"
    if isinstance(value, float) and not math.isfinite(value):
        return f"expected a finite number, found {value!r}"
    return None


_MODEL_SCHEMAS: dict[str, tuple[dict[str, dict[str, QuantitySpec]], dict[str, OptionSpec]]] = {}


def register_model_schema(
    model: str,
    quantities: dict[str, dict[str, QuantitySpec]],
    options: dict[str, OptionSpec],
) -> None:
    """Declare the extra keys (by section) and options of a structural model."""
    _MODEL_SCHEMAS[model] = (quantities, options)


def known_models() -> tuple[str, ...]:
    """Names of the models that have a schema."""
    return tuple(sorted(_MODEL_SCHEMAS))


def model_schema(model: str) -> tuple[dict[str, dict[str, QuantitySpec]], dict[str, OptionSpec]]:
    """The full schema (quantities by section, options) of ``model``.

    Raises
    ------
    KeyError
        If ``model`` has no registered schema.
    """
    extra_q, extra_o = _MODEL_SCHEMAS[model]
    quantities = {sec: dict(keys) for sec, keys in COMMON_SCHEMA.items()}
    for sec, keys in extra_q.items():
        quantities.setdefault(sec, {}).update(keys)
    options = {**COMMON_OPTIONS, **extra_o}
    return quantities, options


# --- the two structural models of the paper --------------------------------------------------

register_model_schema(
    "beam",
    {
        "geometry": {
            "semispan": _q(LENGTH, "29.52756 ft"),
            "solidity": _q(DIMENSIONLESS, "0.075", **_UNIT_FRACTION),
        },
    },
    {
        "section_model": OptionSpec(str, "cavity", ("cavity", "thin_wall"),
                                    "hollow double-wedge section model"),
        "beam_elements": OptionSpec(int, 20, description="beam finite elements along the span"),
    },
)

register_model_schema(
    "fem",
    {
        "geometry": {
            "planform_area": _q(AREA, "1474.5 ft**2"),
            "leading_edge_y": _q(LENGTH, '["0 in", "563 in"]', positive=False, array=True),
            "leading_edge_x": _q(LENGTH, '["0 in", "930 in"]', positive=False, nonnegative=False,
                                 array=True),
            "trailing_edge_y": _q(LENGTH, '["0 in", "563 in"]', positive=False, array=True),
            "trailing_edge_x": _q(LENGTH, '["1000 in", "1000 in"]', positive=False,
                                  nonnegative=False, array=True),
            "depth_ratio": _q(DIMENSIONLESS, "0.03", **_UNIT_FRACTION),
            "spar_fractions": _q(DIMENSIONLESS, '["0", "0.5", "1"]', positive=False, array=True,
                                 **_UNIT_FRACTION),
            "rib_fractions": _q(DIMENSIONLESS, '["0", "0.5", "1"]', positive=False, array=True,
                                **_UNIT_FRACTION),
            "skin_region_fractions": _q(DIMENSIONLESS, '["0", "0.25", "0.5", "0.75", "1"]',
                                        positive=False, array=True, **_UNIT_FRACTION),
            "thickness_ratio": _q(DIMENSIONLESS, "0.03", required=False, **_UNIT_FRACTION),
            "engine_span_fraction": _q(DIMENSIONLESS, "0.3", required=False, positive=False,
                                       **_UNIT_FRACTION),
            "engine_chord_fraction": _q(DIMENSIONLESS, "0.8", required=False, positive=False,
                                        **_UNIT_FRACTION),
        },
    },
    {
        "refinement": OptionSpec(int, 0, description="mesh refinement level of the FE wing"),
        "fuel_distribution": OptionSpec(str, "area", ("area", "volume"),
                                        "fuel mass uniform per planform area or per box volume"),
    },
)

#: Keys of ``[uncertainty]`` and of the per-quantity uncertainty tables.
UNCERTAINTY_KEYS = ("default_fuzzy", "default_distribution", "reliability", "quantities")
FUZZY_KINDS = ("triangular", "interval", "trapezoidal")
DISTRIBUTION_KINDS = ("normal", "lognormal", "uniform")

