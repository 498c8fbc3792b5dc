"""Section properties of the hollow double wedge against closed forms derived independently.

The references do not reuse the module's formulas: the solid and cavity diamonds are integrated
as polygons (Green's theorem), the thin wall as a line integral along its contour by Gauss
quadrature, and the torsion constant and shear flow follow Bredt-Batho from the contour's own
perimeter and enclosed area. Chord and thickness are of the same order here, so that a term in
``T^2`` is told from one in ``T^3``; every field is checked sample by sample in a batch.
"""

from __future__ import annotations

import numpy as np
import pytest

from fuzzywing.exceptions import UnknownNameError
from fuzzywing.structure.sections import SECTIONS, cavity, section_properties, thin_wall

CHORD = np.array([2.0, 1.5, 3.0])
THICK = np.array([1.2, 0.9, 0.4])
SOLID = np.array([0.3, 0.65, 0.1])


def _diamond(c: float, t: float, scale: float = 1.0) -> np.ndarray:
    """Vertices (x, z) of the diamond about its centre, counter-clockwise."""
    return scale * np.array([[c / 2, 0.0], [0.0, t / 2], [-c / 2, 0.0], [0.0, -t / 2]])


def _polygon_moments(p: np.ndarray) -> tuple[float, float, float]:
    """Area, int z^2 dA and int x^2 dA of a polygon by Green's theorem.

    With ``c_i = x_i z_(i+1) - x_(i+1) z_i``: ``A = sum c_i / 2``,
    ``int z^2 dA = sum c_i (z_i^2 + z_i z_(i+1) + z_(i+1)^2) / 12`` and likewise in x
    (the standard polygon formulas, e.g. Steger, "On the calculation of arbitrary moments of
    polygons", 1996).
    """
    x, z = p[:, 0], p[:, 1]
    x1, z1 = np.roll(x, -1), np.roll(z, -1)
    c = x * z1 - x1 * z
    return (c.sum() / 2, (c * (z * z + z * z1 + z1 * z1)).sum() / 12,
            (c * (x * x + x * x1 + x1 * x1)).sum() / 12)


def _contour(c: float, t: float) -> tuple[float, float]:
    """Perimeter and enclosed area of the outer diamond from its vertices."""
    p = _diamond(c, t)
    return float(np.hypot(*(np.roll(p, -1, axis=0) - p).T).sum()), _polygon_moments(p)[0]


def _line_moments(c: float, t: float, wall: float) -> tuple[float, float]:
    """``int z^2 t ds`` and ``int x^2 t ds`` along the diamond's contour (3-point Gauss, exact
    for the quadratic integrands on each straight side)."""
    p = _diamond(c, t)
    q = np.roll(p, -1, axis=0)
    g, w = np.polynomial.legendre.leggauss(3)
    s = 0.5 * (g + 1.0)
    iz = ix = 0.0
    for a, b in zip(p, q, strict=True):
        length = np.hypot(*(b - a))
        pts = a[None, :] + s[:, None] * (b - a)[None, :]
        iz += wall * length * 0.5 * (w * pts[:, 1] ** 2).sum()
        ix += wall * length * 0.5 * (w * pts[:, 0] ** 2).sum()
    return iz, ix


@pytest.mark.parametrize("model", sorted(SECTIONS))
def test_bredt_batho_torsion_and_shear_flow(model):
    # Bredt-Batho for a single closed cell of constant wall t (Megson, Aircraft Structures,
    # Sec. 18.1): the shear flow q = T_q / (2 A_e) is constant round the cell, so
    #   tau = q / t = T_q / (2 A_e t)          (shear stress per unit torque 1 / (2 A_e t))
    # and the rate of twist from the complementary energy, dtheta/dy = T_q ds/t / (4 A_e^2 G),
    #   J = 4 A_e^2 / (ds/t) = 4 A_e^2 t / p   (p the perimeter).
    # Both models carry the shear flow on the outer contour with the wall t = A / p that holds
    # the material area A = s C T / 2 (the module's docstring).
    sec = SECTIONS[model](CHORD, THICK, SOLID)
    for b in range(CHORD.size):
        p, a_e = _contour(CHORD[b], THICK[b])
        area = SOLID[b] * a_e  # the material is the fraction s of the enclosed diamond
        t = area / p
        assert sec.area[b] == pytest.approx(area, rel=1e-14)
        assert sec.enclosed_area[b] == pytest.approx(a_e, rel=1e-14)
        assert sec.wall_thickness[b] == pytest.approx(t, rel=1e-14)
        assert sec.torsion_constant[b] == pytest.approx(4 * a_e**2 * t / p, rel=1e-14)
        assert sec.shear_stress_per_torque()[b] == pytest.approx(1 / (2 * a_e * t), rel=1e-14)
        # the farthest material from the chord line is the ridge, half the thickness up
        assert sec.extreme_fibre[b] == pytest.approx(THICK[b] / 2, rel=1e-15)


def test_thin_square_tube_torsion_constant():
    # a diamond with C = T is a square of side a = C / sqrt(2) turned by 45 degrees; the thin
    # square tube of wall t has J = a^3 t (Bredt: 4 a^4 t / (4 a); Roark's Formulas for Stress
    # and Strain, Table 10.1, thin-walled closed sections)
    c = np.array([1.0, 2.5])
    s = np.array([0.05, 0.02])
    sec = thin_wall(c, c, s)
    a = c / np.sqrt(2)
    t = s * c * c / 2 / (4 * a)
    np.testing.assert_allclose(sec.wall_thickness, t, rtol=1e-14)
    np.testing.assert_allclose(sec.torsion_constant, a**3 * t, rtol=1e-14)


def test_thin_wall_second_moments_are_line_integrals_of_the_contour():
    sec = thin_wall(CHORD, THICK, SOLID)
    for b in range(CHORD.size):
        p, a_e = _contour(CHORD[b], THICK[b])
        iz, ix = _line_moments(CHORD[b], THICK[b], SOLID[b] * a_e / p)
        assert sec.inertia[b] == pytest.approx(iz, rel=1e-13)
        assert sec.inertia_inplane[b] == pytest.approx(ix, rel=1e-13)
        assert sec.polar_inertia[b] == pytest.approx(iz + ix, rel=1e-13)


def test_cavity_second_moments_are_those_of_the_diamond_minus_its_cavity():
    sec = cavity(CHORD, THICK, SOLID)
    for b in range(CHORD.size):
        outer = _polygon_moments(_diamond(CHORD[b], THICK[b]))
        # a similar cavity of scale k with 1 - k^2 = s, so that the material area is s C T / 2
        inner = _polygon_moments(_diamond(CHORD[b], THICK[b], np.sqrt(1 - SOLID[b])))
        area, iz, ix = (o - i for o, i in zip(outer, inner, strict=True))
        assert sec.area[b] == pytest.approx(area, rel=1e-13)
        assert sec.inertia[b] == pytest.approx(iz, rel=1e-13)
        assert sec.inertia_inplane[b] == pytest.approx(ix, rel=1e-13)
        assert sec.polar_inertia[b] == pytest.approx(iz + ix, rel=1e-13)


def test_section_properties_dispatches_and_names_the_unknown_model():
    for name, fn in SECTIONS.items():
        got = section_properties(name, list(CHORD), list(THICK), list(SOLID))
        ref = fn(CHORD, THICK, SOLID)
        for field in ("area", "inertia", "inertia_inplane", "torsion_constant",
                      "wall_thickness", "enclosed_area", "extreme_fibre"):
            np.testing.assert_array_equal(getattr(got, field), getattr(ref, field))
    with pytest.raises(UnknownNameError) as info:
        section_properties("solid", CHORD, THICK, SOLID)
    assert str(info.value) == "unknown section model 'solid'; available: cavity, thin_wall"
    assert info.value.kind == "section model" and info.value.name == "solid"


def test_one_section_takes_the_batch_values_bit_for_bit():
    """One section (computed on Python floats) equals the same section inside a batch.

    The one-section route must round every operation as numpy does on arrays; a square
    written ``x**2`` on a Python float goes through the C library's pow and differs from
    numpy's ``x * x`` in the last bit for about one input in a thousand, which this catches
    on 20,000 random sections of each model. The values themselves are checked against the
    closed forms above.
    """
    rng = np.random.default_rng(5)
    n = 20_000
    c, t, s = rng.uniform(0.5, 5.0, n), rng.uniform(0.02, 1.0, n), rng.uniform(0.01, 0.99, n)
    for name in SECTIONS:
        batch = section_properties(name, c, t, s)
        ones = [section_properties(name, c[b:b + 1], t[b:b + 1], s[b:b + 1]) for b in range(n)]
        for field, value in vars(batch).items():
            assert all(o.__dict__[field].shape == (1,) for o in ones), field
            np.testing.assert_array_equal(np.concatenate([o.__dict__[field] for o in ones]),
                                          value, err_msg=f"{name}.{field}")
