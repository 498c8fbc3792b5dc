"""Interval arithmetic: enclosure against mpmath, tightness, dependency problem, errors."""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from uncertainty import Interval, IntervalDomainError, IntervalError
from uncertainty.interval import TRANSCENDENTAL_ULPS

mpmath.mp.prec = 200  # far beyond double precision: the reference is exact for our purpose

finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)
positive = st.floats(min_value=1e-6, max_value=1e6, allow_nan=False, allow_infinity=False)
unit = st.floats(min_value=0.0, max_value=1.0)


def interval_and_point(bound=finite):
    @st.composite
    def build(draw):
        a = draw(bound)
        b = draw(bound)
        lo, hi = min(a, b), max(a, b)
        t = draw(unit)
        p = min(max(lo + t * (hi - lo), lo), hi)
        return Interval(lo, hi), p

    return build()


def mp(x):
    return mpmath.mpf(float(x))


def encloses(iv: Interval, exact) -> bool:
    return mp(iv.lo) <= exact <= mp(iv.hi)


def ulp(x) -> float:
    return float(np.spacing(abs(float(x)))) if float(x) != 0 else 5e-324


BINARY = {
    "add": (lambda x, y: x + y, lambda p, q: p + q),
    "sub": (lambda x, y: x - y, lambda p, q: p - q),
    "mul": (lambda x, y: x * y, lambda p, q: p * q),
}


@settings(max_examples=300, deadline=None)
@given(interval_and_point(), interval_and_point(), st.sampled_from(sorted(BINARY)))
def test_binary_ops_enclose_point_values(xp, yq, op):
    (x, p), (y, q) = xp, yq
    f_iv, f_mp = BINARY[op]
    assert encloses(f_iv(x, y), f_mp(mp(p), mp(q)))


@settings(max_examples=300, deadline=None)
@given(interval_and_point(), interval_and_point(positive), st.booleans())
def test_division_encloses_point_values(xp, yq, negate):
    (x, p), (y, q) = xp, yq
    if negate:
        y, q = -y, -q
    assert encloses(x / y, mp(p) / mp(q))


UNARY = {
    "sqrt": (np.sqrt, mpmath.sqrt, positive),
    "exp": (np.exp, mpmath.exp, st.floats(-700, 700)),
    "log": (np.log, mpmath.log, positive),
    "sin": (np.sin, mpmath.sin, finite),
    "cos": (np.cos, mpmath.cos, finite),
    "tan": (np.tan, mpmath.tan, st.floats(-20, 20)),
    "arctan": (np.arctan, mpmath.atan, finite),
    "abs": (np.abs, abs, finite),
    "square": (np.square, lambda v: v * v, finite),
    "cube": (lambda x: x**3, lambda v: v**3, st.floats(-1e4, 1e4)),
    "pow2.5": (lambda x: x**2.5, lambda v: v ** mpmath.mpf(2.5), positive),
    "pow-2": (lambda x: x**-2, lambda v: v**-2, positive),
    "pow-3": (lambda x: x**-3, lambda v: v**-3, positive),
    "pow7": (lambda x: x**7, lambda v: v**7, st.floats(-100, 100)),
    "neg": (np.negative, lambda v: -v, finite),
    "reciprocal": (np.reciprocal, lambda v: 1 / v, positive),
    "rpow": (lambda x: 2.0**x, lambda v: mpmath.mpf(2) ** v, st.floats(-50, 50)),
}


@settings(max_examples=150, deadline=None)
@given(st.data(), st.sampled_from(sorted(UNARY)))
def test_unary_functions_enclose_point_values(data, name):
    f_iv, f_mp, domain = UNARY[name]
    x, p = data.draw(interval_and_point(domain))
    assert encloses(f_iv(x), f_mp(mp(p)))


@settings(max_examples=100, deadline=None)
@given(st.lists(interval_and_point(), min_size=1, max_size=12),
       st.lists(interval_and_point(), min_size=12, max_size=12))
def test_sum_and_dot_enclose_point_values(xs, ys):
    n = len(xs)
    x = Interval.stack([v for v, _ in xs])
    y = Interval.stack([v for v, _ in ys[:n]])
    px = [mp(p) for _, p in xs]
    py = [mp(p) for _, p in ys[:n]]
    assert encloses(x.sum(), mpmath.fsum(px))
    assert encloses(x @ y, mpmath.fsum(a * b for a, b in zip(px, py, strict=True)))


@settings(max_examples=150, deadline=None)
@given(interval_and_point(st.floats(0.01, 100)), interval_and_point(st.floats(-3, 3)))
def test_interval_power_encloses_point_values(xp, yq):
    (x, p), (y, q) = xp, yq
    assert encloses(x**y, mp(p) ** mp(q))


@settings(max_examples=150, deadline=None)
@given(interval_and_point(), interval_and_point())
def test_minimum_maximum_enclose(xp, yq):
    (x, p), (y, q) = xp, yq
    assert encloses(np.minimum(x, y), min(mp(p), mp(q)))
    assert encloses(np.maximum(x, y), max(mp(p), mp(q)))


@example(xp=(Interval(0.0, 150000.375), 0.0), yq=(Interval(0.0, 2.2250738585e-313), 0.0),
         op="mul")
@settings(max_examples=200, deadline=None)
@given(interval_and_point(), interval_and_point(), st.sampled_from(sorted(BINARY)))
def test_binary_ops_are_tight(xp, yq, op):
    # A single-use expression's exact range is attained at the corners; our bounds may lie
    # outside it by the rounding of the endpoint (half an ulp), the outward widening
    # t = eps |v| + tiny (eps |v| < 2 ulp(v), since ulp(v) > eps |v| / 2; tiny is one ulp of
    # the lowest binade) and the rounding of v + t (half an ulp): 3 ulps plus tiny, which is
    # 4 ulps in the lowest binade (a product of 3.3e-308 went out by 3.2 ulps, so the former
    # bound of 3 ulps was too tight there)
    (x, _), (y, _) = xp, yq
    f_iv, f_mp = BINARY[op]
    corners = [f_mp(mp(a), mp(b)) for a in (x.lo, x.hi) for b in (y.lo, y.hi)]
    r = f_iv(x, y)
    lo_ex, hi_ex = min(corners), max(corners)
    tiny = mp(float(np.finfo(np.float64).smallest_subnormal))
    assert mp(r.lo) >= lo_ex - 3 * ulp(lo_ex) - tiny
    assert mp(r.hi) <= hi_ex + 3 * ulp(hi_ex) + tiny


@settings(max_examples=200, deadline=None)
@given(interval_and_point(), interval_and_point(positive))
def test_division_is_tight(xp, yq):
    (x, _), (y, _) = xp, yq
    corners = [mp(a) / mp(b) for a in (x.lo, x.hi) for b in (y.lo, y.hi)]
    r = x / y
    lo_ex, hi_ex = min(corners), max(corners)
    assert mp(r.lo) <= lo_ex and mp(r.hi) >= hi_ex
    assert mp(r.lo) >= lo_ex - 3 * ulp(lo_ex)
    assert mp(r.hi) <= hi_ex + 3 * ulp(hi_ex)


@settings(max_examples=150, deadline=None)
@given(st.data(), st.sampled_from(["sqrt", "exp", "log", "arctan", "sin", "cos"]))
def test_unary_functions_tight_on_points(data, name):
    f_iv, f_mp, domain = UNARY[name]
    p = data.draw(domain)
    r = f_iv(Interval(p))
    v = f_mp(mp(p))
    # each side moves out by TRANSCENDENTAL_ULPS * eps * |v|, which is between that many and
    # twice that many ulps of v (eps * |v| <= 2 ulp(v)), plus numpy's own error (< 1 ulp here)
    k = 2 * (2 * TRANSCENDENTAL_ULPS + 1)
    assert float(r.hi - r.lo) <= k * ulp(v) + 1e-300


def test_dependency_problem_examples():
    x = Interval(1.0, 2.0)
    # x - x: exact range {0}; naive interval arithmetic gives [-1, 1] (every use independent)
    d = x - x
    assert d.contains(0.0)
    assert float(d.lo) == pytest.approx(-1.0) and float(d.hi) == pytest.approx(1.0)
    # x / (1 + x) on [1, 2]: increasing, exact range [1/2, 2/3]; naive gives [1/3, 1]
    q = x / (1 + x)
    assert float(q.lo) == pytest.approx(1 / 3) and float(q.hi) == pytest.approx(1.0)
    # the rewritten single-use form 1 / (1 + 1/x) is exact up to rounding
    s = 1 / (1 + 1 / x)
    assert float(s.lo) == pytest.approx(0.5, rel=1e-15)
    assert float(s.hi) == pytest.approx(2 / 3, rel=1e-15)
    assert s.contains(Interval(0.5, 2 / 3))


def test_division_by_interval_containing_zero():
    x = Interval(1.0, 2.0)
    r = x / Interval(-1.0, 1.0)
    assert float(r.lo) == -math.inf and float(r.hi) == math.inf
    r = x / Interval(0.0, 2.0)  # [1/2, +inf)
    assert float(r.lo) <= 0.5 and float(r.lo) > 0.5 - 1e-15 and float(r.hi) == math.inf
    r = x / Interval(-2.0, 0.0)  # (-inf, -1/2]
    assert float(r.lo) == -math.inf and -0.5 <= float(r.hi) < -0.5 + 1e-15
    r = Interval(0.0) / Interval(0.0, 1.0)  # 0 / y = 0 for every y != 0
    assert r.contains(0.0) and float(r.hi - r.lo) < 1e-320
    r = x / Interval(0.0)
    assert float(r.lo) == -math.inf and float(r.hi) == math.inf
    # vectorized: only the element with zero in the divisor becomes unbounded
    r = Interval([1.0, 1.0], [2.0, 2.0]) / Interval([1.0, -1.0], [2.0, 1.0])
    assert np.isfinite(r.lo[0]) and r.lo[1] == -math.inf


def test_even_powers_and_abs_of_straddling_interval():
    x = Interval(-1.0, 2.0)
    assert float((x**2).lo) == 0.0 and float((x**2).hi) == pytest.approx(4.0)
    assert float((x**4).lo) == 0.0 and float((x**4).hi) == pytest.approx(16.0)
    assert float(abs(x).lo) == 0.0 and float(abs(x).hi) == 2.0
    # x*x treats the two factors as independent: [-2, 4]
    assert float((x * x).lo) == pytest.approx(-2.0)


def test_trig_interior_extrema():
    s = np.sin(Interval(0.0, 3.0))  # max 1 at pi/2
    assert float(s.hi) == 1.0 and float(s.lo) <= 0.0
    c = np.cos(Interval(3.0, 3.5))  # min -1 at pi
    assert float(c.lo) == -1.0
    t = np.tan(Interval(1.0, 2.0))  # pole at pi/2
    assert float(t.lo) == -math.inf and float(t.hi) == math.inf
    t = np.tan(Interval(-1.0, 1.0))
    assert float(t.lo) == pytest.approx(math.tan(-1.0))
    assert float(t.hi) == pytest.approx(math.tan(1.0))


def test_domain_errors_and_clipping():
    with pytest.raises(IntervalDomainError, match="sqrt"):
        np.sqrt(Interval(-2.0, -1.0))
    with pytest.raises(IntervalDomainError, match="log"):
        np.log(Interval(-1.0, 0.0))
    r = np.sqrt(Interval(-1.0, 4.0))  # intersect with the domain, as IEEE 1788
    assert float(r.lo) == 0.0 and float(r.hi) >= 2.0
    assert float(np.log(Interval(0.0, 1.0)).lo) == -math.inf


def test_bad_bounds_are_rejected():
    with pytest.raises(IntervalError, match="exceeds"):
        Interval(2.0, 1.0)
    with pytest.raises(IntervalError, match="NaN"):
        Interval(float("nan"), 1.0)
    with pytest.raises(IntervalError, match="NaN"):
        Interval([0.0, 1.0], [1.0, float("nan")])
    with pytest.raises(IntervalError, match="index"):
        Interval([0.0, 3.0], [1.0, 2.0])
    with pytest.raises(IntervalError):
        Interval(math.inf, math.inf)
    with pytest.raises(TypeError):
        np.asarray(Interval(1.0, 2.0))
    with pytest.raises(TypeError):
        bool(Interval(1.0, 2.0))


def test_measures_and_set_operations():
    x = Interval([1.0, -2.0], [3.0, 2.0])
    np.testing.assert_allclose(x.mid, [2.0, 0.0])
    np.testing.assert_allclose(x.width, [2.0, 4.0])
    np.testing.assert_allclose(x.rad, [1.0, 2.0])
    assert list(x.contains([2.0, 5.0])) == [True, False]
    h = x.hull(Interval([0.0, 3.0], [0.5, 4.0]))
    np.testing.assert_array_equal(h.lo, [0.0, -2.0])
    np.testing.assert_array_equal(h.hi, [3.0, 4.0])
    i = x.intersect(Interval([2.0, 1.0], [5.0, 5.0]))
    np.testing.assert_array_equal(i.lo, [2.0, 1.0])
    np.testing.assert_array_equal(i.hi, [3.0, 2.0])
    with pytest.raises(IntervalError, match="empty"):
        x.intersect(Interval(10.0, 11.0))
    a, b = Interval(1.0, 2.0), Interval(3.0, 4.0)
    assert a.certainly_lt(b) and not b.certainly_lt(a)
    c = Interval(1.5, 3.5)
    assert not a.certainly_lt(c) and a.possibly_lt(c) and c.possibly_gt(a)
    assert not c.certainly_ge(a) and b.certainly_ge(a)


def test_numpy_interop_and_broadcasting():
    x = Interval([1.0, 2.0, 3.0], [1.5, 2.5, 3.5])
    y = np.array([2.0, 2.0, 2.0]) * x  # ndarray on the left dispatches to Interval
    assert isinstance(y, Interval)
    np.testing.assert_allclose(y.lo, [2.0, 4.0, 6.0])
    z = np.exp(x) + 1.0
    assert z.shape == (3,)
    assert isinstance(x[1], Interval) and x[1].shape == ()
    s = x.sum()
    assert s.contains(6.0 + 1.5) and float(s.hi) >= 7.5


def test_matrix_vector_product_encloses_every_selection():
    rng = np.random.default_rng(1)
    A = Interval(rng.uniform(-1, 0, (3, 4)), rng.uniform(0, 1, (3, 4)))
    x = Interval(rng.uniform(-2, 0, 4), rng.uniform(0, 2, 4))
    y = A @ x
    assert y.shape == (3,)
    for _ in range(200):
        Ap = A.lo + rng.random((3, 4)) * (A.hi - A.lo)
        xp = x.lo + rng.random(4) * (x.hi - x.lo)
        assert np.all(y.contains(Ap @ xp))
    # a float matrix times an interval vector; exact range of a row = sum of |a_ij| * x_j ranges
    M = np.array([[1.0, -1.0], [2.0, 0.5]])
    v = Interval([0.0, 1.0], [1.0, 2.0])
    w = M @ v
    np.testing.assert_allclose(w.lo, [-2.0, 0.5], atol=1e-14)
    np.testing.assert_allclose(w.hi, [0.0, 3.0], atol=1e-14)


def test_truncation_caps_relative_radius():
    x = Interval(1.0, 2.0).truncated(1 / 3)
    q = x / (1 + x)  # naive [1/3, 1], relative radius 1/2 > 1/3: cut to mid +- mid/3
    assert float(q.lo) == pytest.approx(2 / 3 - 2 / 9)
    assert float(q.hi) == pytest.approx(2 / 3 + 2 / 9)
    assert q.truncation_cap == pytest.approx(1 / 3)
    with pytest.raises(IntervalError):
        Interval(1.0, 2.0).truncated(-1.0)


@settings(max_examples=200, deadline=None)
@given(interval_and_point(), interval_and_point(), st.floats(0.0, 1.0))
def test_division_by_zero_containing_interval_encloses(xp, yq, shift):
    # divisor moved so that it contains zero (interior or endpoint); every p/q with q != 0
    # must lie in the extended-real result
    (x, p), (y, q) = xp, yq
    width = float(y.hi - y.lo)
    off = float(y.lo) + shift * width
    y0 = Interval(float(y.lo) - off, float(y.hi) - off)
    if not y0.contains(0.0):
        return
    q0 = q - off
    r = x / y0
    if q0 != 0:
        assert encloses(r, mp(p) / mp(q0))


def test_overflow_underflow_and_zero_times_infinity():
    big = Interval(1e308) * Interval(10.0)  # exact 1e309 is beyond the largest float
    assert float(big.lo) <= np.finfo(float).max and float(big.hi) == math.inf
    tiny = Interval(1e-200) * Interval(1e-200)  # exact 1e-400 underflows to 0
    assert float(tiny.lo) < 0.0 < float(tiny.hi)
    z = Interval(0.0) * Interval(-math.inf, math.inf)  # 0 times anything is 0
    assert z.contains(0.0) and float(z.hi - z.lo) < 1e-300
    h = Interval(0.0, 2.0) * Interval(3.0, math.inf)
    assert float(h.lo) <= 0.0 and float(h.hi) == math.inf


def test_interval_exponents_and_constructors():
    x = Interval(1.0, 2.0)
    r = x ** Interval(2.0, 3.0)  # increasing in both on x >= 1: [1, 8]
    assert r.contains(Interval(1.0, 8.0)) and float(r.hi) < 8 + 1e-12
    e = 2.0**x  # [2, 4]
    assert e.contains(Interval(2.0, 4.0)) and float(e.lo) > 2 - 1e-12
    m = Interval.from_mid_rad([1.0, 2.0], [0.5, 0.0])
    assert m.contains(Interval([0.5, 2.0], [1.5, 2.0])).all()
    s = Interval.stack([Interval(0, 1), 2.0, Interval(3, 4)])
    assert s.shape == (3,) and float(s[1].lo) == 2.0
    h = Interval.hull_of([[1.0, 5.0], [3.0, -1.0]])
    np.testing.assert_array_equal(h.lo, [1.0, -1.0])
    np.testing.assert_array_equal(h.hi, [3.0, 5.0])
    assert Interval(np.zeros((2, 3))).T.shape == (3, 2)
    assert "Interval(1.0, 2.0)" == repr(x)
    with pytest.raises(IntervalError, match="radius"):
        Interval.from_mid_rad(1.0, -1.0)


def test_remaining_queries():
    x = Interval([-3.0, 1.0], [2.0, 1.0])
    np.testing.assert_array_equal(x.mag, [3.0, 1.0])
    np.testing.assert_array_equal(x.is_degenerate(), [False, True])
    assert list(x.overlaps(Interval(2.0, 5.0))) == [True, False]
    assert list(x.equals(Interval([-3.0, 1.0], [2.0, 1.0]))) == [True, True]
    assert x.broadcast_to((3, 2)).shape == (3, 2)
    assert list(x.possibly_le(1.0)) == [True, True] and list(x.certainly_le(1.0)) == [False, True]
    assert list(x.possibly_ge(2.0)) == [True, False] and list(x.certainly_gt(-5.0)) == [True, True]
    assert len(x) == 2 and [str(v) for v in x] == ["[-3, 2]", "[1, 1]"]
    with pytest.raises(TypeError):
        len(Interval(1.0))
    with pytest.raises(TypeError):
        np.arcsin(Interval(0.0, 0.5))  # not implemented for intervals: numpy says so


def test_blocked_multiply_of_large_arrays_matches_small_path():
    # arrays above the block size take the cache-blocked path; both paths must agree exactly
    from uncertainty import interval as iv_mod

    rng = np.random.default_rng(4)
    n = 3 * iv_mod._BLOCK + 17
    a = rng.normal(size=n)
    b = a + rng.random(n)
    c = rng.normal(size=n)
    d = c + rng.random(n)
    big = Interval(a, b) * Interval(c, d)
    small = [Interval(a[i], b[i]) * Interval(c[i], d[i]) for i in (0, iv_mod._BLOCK, n - 1)]
    for k, i in enumerate((0, iv_mod._BLOCK, n - 1)):
        assert big.lo[i] == small[k].lo and big.hi[i] == small[k].hi
    p = a + rng.random(n) * (b - a)
    q = c + rng.random(n) * (d - c)
    assert np.all(big.contains(p * q))


wide = st.floats(min_value=-1e308, max_value=1e308, allow_nan=False, allow_infinity=False)
tiny_or_huge = st.one_of(wide, st.floats(min_value=-1e-300, max_value=1e-300))


@settings(max_examples=300, deadline=None)
@given(interval_and_point(tiny_or_huge), interval_and_point(tiny_or_huge),
       st.sampled_from(["add", "sub", "mul", "div"]))
def test_arithmetic_encloses_across_the_whole_float_range(xp, yq, op):
    # overflow to infinity and underflow to subnormals or zero must still be enclosed
    (x, p), (y, q) = xp, yq
    if op == "div":
        if q == 0:
            return
        assert encloses(x / y, mp(p) / mp(q))
        return
    f_iv, f_mp = BINARY[op]
    r = f_iv(x, y)
    exact = f_mp(mp(p), mp(q))
    lo = mp(r.lo) if np.isfinite(r.lo) else -mpmath.inf
    hi = mp(r.hi) if np.isfinite(r.hi) else mpmath.inf
    assert lo <= exact <= hi


@pytest.mark.parametrize("y,expected", [((0.1, 2.5), (0.0, 0.0)), ((-1.0, 1.0), (0.0, 0.0))])
def test_power_of_exactly_zero_follows_ieee_1788(y, expected):
    # IEEE 1788's pow is defined on x > 0 and on x = 0 with y > 0, where it is 0: a base of
    # [0, 0] gives [0, 0] over the part of y above zero (it was a domain error)
    r = Interval(0.0, 0.0) ** Interval(*y)
    assert (float(r.lo), float(r.hi)) == expected


def test_power_of_zero_with_no_positive_exponent_is_outside_the_domain():
    from uncertainty import IntervalDomainError

    with pytest.raises(IntervalDomainError, match="pow's domain"):
        Interval(0.0, 0.0) ** Interval(-1.0, 0.0)


def test_power_with_a_base_touching_zero_encloses_the_samples():
    # x in [0, 2], y in [0.1, 2.5]: the exact range is [0, 2^2.5]; checked against a grid
    r = Interval(0.0, 2.0) ** Interval(0.1, 2.5)
    xs, ys = np.meshgrid(np.linspace(0.0, 2.0, 41), np.linspace(0.1, 2.5, 41))
    vals = xs**ys
    assert r.lo <= vals.min() and r.hi >= vals.max()
    assert float(r.lo) == 0.0 and float(r.hi) == pytest.approx(2.0**2.5, rel=1e-12)
