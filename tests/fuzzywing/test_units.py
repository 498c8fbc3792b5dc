"""Unit conversion spot checks against exact definitions."""

import pytest

from fuzzywing.units import G0, from_si, parse_quantity, to_si

# Exact definitions: 1 in = 0.0254 m, 1 ft = 0.3048 m, 1 lb = 0.45359237 kg, g0 = 9.80665 m/s^2.
LBF = 0.45359237 * 9.80665


def test_psi_to_pascal():
    assert to_si(parse_quantity("1 psi")) == pytest.approx(LBF / 0.0254**2, rel=1e-12)


def test_lb_per_cubic_inch_to_kg_per_cubic_metre():
    assert to_si(parse_quantity("0.10 lb/in**3")) == pytest.approx(0.1 * 0.45359237 / 0.0254**3,
                                                                   rel=1e-12)


def test_slug_per_cubic_foot():
    # 1 slug = 1 lbf s^2/ft = 14.5939 kg
    slug = LBF / 0.3048
    assert slug == pytest.approx(14.593902937, rel=1e-9)
    assert to_si(parse_quantity("1 slug/ft**3")) == pytest.approx(slug / 0.3048**3, rel=1e-9)
    assert to_si(parse_quantity("1 lbf*s**2/ft**4")) == pytest.approx(slug / 0.3048**3, rel=1e-12)


def test_angles_and_round_trip():
    assert to_si(parse_quantity("180 deg")) == pytest.approx(3.141592653589793)
    assert from_si(to_si(parse_quantity("2.5e4 psi")), "psi") == pytest.approx(2.5e4)
    assert from_si(1.0, "") == 1.0
    assert G0 == 9.80665


def test_bad_strings():
    for bad in ("psi 3", "3 furlongz", ""):
        with pytest.raises(ValueError):
            parse_quantity(bad)
