"""Fuzzy numbers: cuts, membership, reconstruction from cuts, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from uncertainty import (
    FuzzyNumberError,
    Interval,
    PiecewiseLinearFuzzy,
    TrapezoidalFuzzy,
    TriangularFuzzy,
)


def test_triangular_cuts_and_membership():
    t = TriangularFuzzy(190.0, 200.0, 210.0)
    # cut(alpha) = [l + alpha (m - l), u - alpha (u - m)]
    for a in (0.0, 0.25, 0.5, 1.0):
        c = t.cut(a)
        assert float(c.lo) == pytest.approx(190 + 10 * a)
        assert float(c.hi) == pytest.approx(210 - 10 * a)
    np.testing.assert_allclose(t.membership([185, 190, 195, 200, 205, 210, 215]),
                               [0, 0, 0.5, 1, 0.5, 0, 0])
    assert t.nominal == 200.0
    # membership and cut are inverse: mu(cut(a).lo) = a
    for a in np.linspace(0.05, 1, 7):
        assert t.membership(float(t.cut(a).lo)) == pytest.approx(a)


def test_trapezoidal_and_crisp_interval_edges():
    z = TrapezoidalFuzzy(1.0, 2.0, 3.0, 5.0)
    assert float(z.cut(1).lo) == 2.0 and float(z.cut(1).hi) == 3.0
    assert float(z.cut(0.5).hi) == pytest.approx(4.0)
    np.testing.assert_allclose(z.membership([1.5, 2.5, 4.0]), [0.5, 1.0, 0.5])
    box = TrapezoidalFuzzy(1.0, 1.0, 2.0, 2.0)  # a crisp interval: vertical edges
    np.testing.assert_allclose(box.membership([0.99, 1.0, 1.5, 2.0, 2.01]), [0, 1, 1, 1, 0])
    assert float(box.cut(0).lo) == 1.0 and float(box.cut(0.7).hi) == 2.0


def test_piecewise_linear_general_shape():
    f = PiecewiseLinearFuzzy([(0.0, 0.0), (1.0, 0.8), (2.0, 1.0)], [(2.0, 1.0), (4.0, 0.0)])
    assert float(f.cut(0.4).lo) == pytest.approx(0.5)
    assert float(f.cut(0.9).lo) == pytest.approx(1.5)
    assert f.membership(1.0) == pytest.approx(0.8)


def test_from_cuts_rebuilds_the_membership():
    t = TriangularFuzzy(1.0, 2.0, 4.0)
    levels = [0.0, 0.25, 0.5, 0.75, 1.0]
    r = PiecewiseLinearFuzzy.from_cuts(levels, t.cuts(levels))
    xs = np.linspace(0.5, 4.5, 41)
    np.testing.assert_allclose(r.membership(xs), t.membership(xs), atol=1e-12)
    with pytest.raises(FuzzyNumberError, match="nested"):
        PiecewiseLinearFuzzy.from_cuts([0.0, 1.0], [Interval(1, 2), Interval(0, 3)])


def test_bad_fuzzy_input():
    with pytest.raises(FuzzyNumberError, match="lower <= mode"):
        TriangularFuzzy(2.0, 1.0, 3.0)
    with pytest.raises(FuzzyNumberError, match="mode <= upper"):
        TriangularFuzzy(1.0, 3.0, 2.0)
    with pytest.raises(FuzzyNumberError, match="NaN"):
        TriangularFuzzy(1.0, float("nan"), 2.0)
    with pytest.raises(FuzzyNumberError, match="a <= b <= c <= d"):
        TrapezoidalFuzzy(1.0, 3.0, 2.0, 4.0)
    t = TriangularFuzzy(1.0, 2.0, 3.0)
    for bad in (-0.1, 1.5, float("nan")):
        with pytest.raises(FuzzyNumberError, match="alpha"):
            t.cut(bad)
