"""What the flutter search's second mutation sample showed unchecked (docs/pins.md).

The Illinois rule itself (which end's value is halved, and when), the residual and step tests
at their boundaries, the depth of the hump guard, the batched-evaluation count ``nfev`` of a
single system, the critical frequency when the odd part's scaled root is a root of the even
part, the eigenvalue margin's definition, the branch tracking's correlation, the state matrix
in a time scale, the scan check's defaults and its first cell, and the names of the input
errors. Closed forms wherever there is one: uncoupled modes whose damping and stiffness are
polynomials in M (:func:`test_flutter_search.decoupled`)."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
from test_flutter import TypicalSection
from test_flutter_closed_form_outcomes import _batch, _sample
from test_flutter_search import decoupled

import fuzzywing as fw
import fuzzywing.analysis.flutter.guard as guard_module
from fuzzywing.analysis.flutter import (
    DEFAULT_MACH_STEP,
    FLUTTER,
    FOUND,
    AeroelasticSystem,
    find_flutter,
    flutter_mach_by_scan,
    flutter_system,
    track_modes,
)
from fuzzywing.analysis.flutter.guard import REFINE_LEVELS, REFINE_POINTS
from fuzzywing.analysis.flutter.margins import _evaluate
from fuzzywing.analysis.flutter.roots import _ftol, _illinois, _illinois_one
from fuzzywing.analysis.flutter.search import _SINGLE_BLOCK, _grid
from fuzzywing.exceptions import DomainError
from fuzzywing.kernel import analysis_context

# ------------------------------------------------------------------ the Illinois root finder


def _textbook_illinois(f, lo, hi, flo, fhi, steps):
    """The points of the Illinois variant of regula falsi (Dowell & Jarratt 1971), ``steps``.

    For ``flo > 0 >= fhi``: the secant root of the bracket (its midpoint where that is not
    strictly inside); the lower end moves there where the value is positive, else the upper
    end; the value kept at an end that survives a second move of the other end in a row is
    halved. No stopping test: the caller compares a prefix.
    """
    points, side = [], 0
    for _ in range(steps):
        x = hi - fhi * (hi - lo) / (fhi - flo) if fhi != flo else math.nan
        if not (math.isfinite(x) and lo < x < hi):
            x = 0.5 * (lo + hi)
        fx = f(x)
        points.append(x)
        if fx == 0:
            break
        if fx > 0:
            lo, flo = x, fx
            if side == 1:
                fhi *= 0.5
            side = 1
        else:
            hi, fhi = x, fx
            if side == -1:
                flo *= 0.5
            side = -1
    return points


# a concave margin whose lower end moves at every step (plain regula falsi keeps the upper
# end for good), and a convex one whose upper end does; roots 0.5^0.1 and ln(100) / 8
CASES = [(lambda x: 0.5 - x**10, 0.5**0.1), (lambda x: math.exp(-8.0 * x) - 0.01,
                                               math.log(100.0) / 8.0)]


@pytest.mark.parametrize("case", [0, 1])
@pytest.mark.parametrize("xtol", [1e-9, 1e-12])
def test_illinois_points_are_the_textbook_rule(case, xtol):
    f, root = CASES[case]
    lo, hi = 0.0, 1.0
    ref = _textbook_illinois(f, lo, hi, f(lo), f(hi), 60)
    seen = []

    def spy(x):
        seen.append(x)
        return f(x)

    x, nfev = _illinois_one(spy, lo, hi, f(lo), f(hi), xtol, 60)
    assert nfev == len(seen) and 0 < nfev < 20  # superlinear: far below maxiter
    np.testing.assert_allclose(seen, ref[:nfev], rtol=1e-12)
    assert x == seen[-1] and abs(x - root) <= xtol * root
    # the batched finder takes the same points, each sample on its own
    other = 1 - case
    g, root_g = CASES[other]
    funcs = (f, g)
    trace = {0: [], 1: []}

    def batched(m, idx):
        out = []
        for xi, i in zip(m, idx, strict=True):
            trace[int(i)].append(float(xi))
            out.append(funcs[int(i)](float(xi)))
        return np.array(out)

    xs, _ = _illinois(batched, np.zeros(2), np.ones(2), np.array([f(0.0), g(0.0)]),
                      np.array([f(1.0), g(1.0)]), xtol, 60)
    np.testing.assert_allclose(trace[0], seen, rtol=1e-12)
    ref_g = _textbook_illinois(g, 0.0, 1.0, g(0.0), g(1.0), 60)
    np.testing.assert_allclose(trace[1], ref_g[:len(trace[1])], rtol=1e-12)
    assert abs(xs[1] - root_g) <= xtol * root_g


def test_a_zero_tolerance_stops_where_the_point_no_longer_moves():
    # xtol = 0: no bracket is that narrow and no residual that small, but once the point
    # repeats (a zero step) the iteration has nothing left to do: the same root and count
    # whatever the iteration limit, far below it
    f, root = CASES[0]
    one = [_illinois_one(f, 0.0, 1.0, 0.5, -0.5, 0.0, maxiter) for maxiter in (60, 1000)]
    assert one[0] == one[1]
    assert one[0][1] < 60 and abs(one[0][0] - root) <= 4 * np.spacing(root)

    def func(m, i):
        return 0.5 - m**10

    many = [_illinois(func, np.zeros(1), np.ones(1), np.full(1, 0.5), np.full(1, -0.5), 0.0,
                      maxiter) for maxiter in (60, 1000)]
    assert many[0][1] == many[1][1] == one[0][1]
    assert many[0][0][0] == many[1][0][0] == one[0][0]


def test_an_end_value_that_meets_the_residual_test_is_the_root():
    # the residual test is |f| <= ftol: a value exactly at the threshold, or exactly 0 with
    # xtol = 0 (threshold 0), makes the upper end the root, without an evaluation
    def never(*_):
        raise AssertionError("no evaluation: the end is the root")

    xtol = 1e-9
    fhi = -float(_ftol(1.0, 0.0, xtol))  # max(|flo|, |fhi|) = 1: the threshold itself
    assert abs(fhi) == float(_ftol(1.0, fhi, xtol))
    for fh, tol in ((fhi, xtol), (0.0, 0.0)):
        assert _illinois_one(never, 1.0, 1.25, 1.0, fh, tol, 60) == (1.25, 0)
        x, nfev = _illinois(never, np.array([1.0]), np.array([1.25]), np.array([1.0]),
                            np.array([fh]), tol, 60)
        assert nfev == 0 and x[0] == 1.25


# ------------------------------------------------------------------ the search's evaluations


@pytest.mark.parametrize("method", ["hurwitz", "eig"])
@pytest.mark.parametrize("diverge_at, flutter_at", [(2.004, 2.01), (2.02, 2.025)])
def test_nfev_of_one_system_equals_that_of_its_copies(method, diverge_at, flutter_at):
    # nfev counts batched evaluations: a batch of identical copies takes the same steps as
    # the system alone (its halving on the count, its guard levels, its Illinois steps), one
    # batched evaluation each. On a grid of at most _SINGLE_BLOCK points the scan is one
    # stacked evaluation in both paths, so the whole counts agree. The divergence just before
    # a flutter crossing in one refined sub-cell makes the search halve on the count.
    assert _grid(1.0, 4.0, DEFAULT_MACH_STEP).size <= _SINGLE_BLOCK
    one = _sample(flutter_at=flutter_at, diverge_at=diverge_at)
    runs = [find_flutter(_batch(*[one] * size), method=method, mach_max=4.0)
            for size in (1, 2, 3)]
    for r in runs:
        np.testing.assert_allclose(r.mach, diverge_at, rtol=1e-8)
    assert runs[0].nfev == runs[1].nfev == runs[2].nfev


def _hump(m1, m2, later=5.0, batch=1):
    """Mode 0 unstable on (m1, m2) only, ``d_0 = (M - m1)(M - m2)``; mode 1 flutters at
    ``later`` (``d_1 = 0.5 (later - M)``): closed forms."""
    p = np.zeros((batch, 2, 3))
    p[:, 0] = [m1 * m2, -(m1 + m2), 1.0]
    p[:, 1] = [0.5 * later, -0.5, 0.0]
    return decoupled(np.tile([10.0, 30.0], (batch, 1)), p)


@pytest.mark.parametrize("method", ["hurwitz", "eig"])
@pytest.mark.parametrize("batch", [1, 2])
def test_a_hump_between_the_first_refinement_points_is_found_by_the_second(method, batch):
    # the hump (2.04, 2.045) of the cell [2, 2.25] lies between the first level's points
    # 2.03125 and 2.0625; the second level splits [2.03125, 2.0625] and 2.04296875 is inside
    res = find_flutter(_hump(2.04, 2.045, batch=batch), method=method)
    assert np.all(res.status == FOUND) and np.all(res.kind == FLUTTER)
    np.testing.assert_allclose(res.mach, 2.04, rtol=1e-8)
    np.testing.assert_allclose(res.frequency, 10.0, rtol=1e-8)


@pytest.mark.parametrize("method", ["hurwitz", "eig"])
def test_the_guard_refines_REFINE_LEVELS_deep(monkeypatch, method):
    # a hump (2.0402, 2.0403) narrower than the last level's spacing 0.25 / 8^3 (guard.py:
    # "resolved down to 5e-4") and between two of its points: the cubic test flags its
    # sub-cell at every level, and the guard stops after REFINE_LEVELS batched evaluations,
    # each splitting its cells in REFINE_POINTS + 1
    spacing = []
    evaluate_points = guard_module._evaluate_points

    def spy(system, idx, pts, meth):
        steps = np.diff(np.asarray(pts).reshape(-1, REFINE_POINTS), axis=1)
        spacing.append((steps.min(), steps.max()))
        return evaluate_points(system, idx, pts, meth)

    monkeypatch.setattr(guard_module, "_evaluate_points", spy)
    find_flutter(_hump(2.0402, 2.0403), method=method)
    assert len(spacing) == REFINE_LEVELS
    for level, (low, high) in enumerate(spacing, start=1):
        expect = DEFAULT_MACH_STEP / (REFINE_POINTS + 1) ** level
        assert low == pytest.approx(expect, rel=1e-9) and high == pytest.approx(expect,
                                                                                rel=1e-9)


@pytest.mark.parametrize("method", ["hurwitz", "eig"])
def test_the_guard_refines_only_the_flagged_cells_of_each_sample(monkeypatch, method):
    # sample 0: a hump (2.04, 2.045) in the cell [2, 2.25], then flutter at 5.1; sample 1:
    # flutter at 5.1 alone, its margins monotone on the grid (no dip). The first level
    # refines each sample's flagged cells and its first unstable cell [5, 5.25], nothing else:
    # a flag of one sample does not refine the stable cells of another (closed forms)
    p = np.zeros((2, 2, 3))
    p[0, 0] = [2.04 * 2.045, -(2.04 + 2.045), 1.0]
    p[1, 0] = [0.5, 0.0, 0.0]
    p[:, 1] = [0.5 * 5.1, -0.5, 0.0]
    system = decoupled(np.tile([10.0, 30.0], (2, 1)), p)
    levels = []
    evaluate_points = guard_module._evaluate_points

    def spy(sub, idx, pts, meth):
        levels.append((np.array(idx), np.array(pts)))
        return evaluate_points(sub, idx, pts, meth)

    monkeypatch.setattr(guard_module, "_evaluate_points", spy)
    res = find_flutter(system, method=method)
    np.testing.assert_allclose(res.mach, [2.04, 5.1], rtol=1e-8)
    idx, pts = levels[0]
    first_point = DEFAULT_MACH_STEP / (REFINE_POINTS + 1)  # of a cell, above its lower end
    for sample, cells in ((0, [2.0, 5.0]), (1, [5.0])):
        lower = pts[idx == sample].reshape(-1, REFINE_POINTS)[:, 0] - first_point
        np.testing.assert_allclose(lower, cells, rtol=1e-12)


# ------------------------------------------------------------------ the critical root


@pytest.mark.parametrize("method", ["hurwitz", "eig"])
def test_critical_frequency_when_the_other_mode_has_half_its_stiffness(method):
    # mode 1 (omega 20) flutters at 3.3, mode 0 has omega^2 = 200, half of 400: the even part
    # of the characteristic polynomial (in z = w^2) vanishes at z = 200 as well as at 400, so
    # only the right root of the odd part gives the flutter frequency 20 (closed form). Nine
    # samples: the batch route through the odd part's companion matrix.
    b = 9
    omega = np.tile([10.0 * math.sqrt(2.0), 20.0], (b, 1))
    poly = np.zeros((b, 2, 2))
    poly[:, 0] = [0.5, 0.0]
    poly[:, 1] = [0.5 * 3.3, -0.5]
    res = find_flutter(decoupled(omega, poly), method=method)
    np.testing.assert_allclose(res.mach, 3.3, rtol=1e-8)
    np.testing.assert_allclose(res.frequency, 20.0, rtol=1e-8)
    assert np.all(res.kind == FLUTTER)
    np.testing.assert_allclose(res.participation, np.tile([0.0, 1.0], (b, 1)), atol=1e-6)


# ------------------------------------------------------------------ margins and matrices


def test_eigenvalue_margin_is_the_product_of_the_damping_ratios():
    # uncoupled modes: roots -d_i / 2 +- i sqrt(k_i - d_i^2 / 4), damping ratio
    # -Re p / |p| = d_i / (2 sqrt(k_i)), with k_i = omega_i^2 + M C_ii varying with M
    d = np.array([0.3, 0.7])
    c = np.array([40.0, -25.0])
    system = decoupled([[10.0, 30.0]], [[[d[0], 0.0], [d[1], 0.0]]], np.diag(c)[None])
    mach = np.array([1.0, 2.5, 7.0])
    count, margin, det_k = _evaluate(system.take(np.zeros(3, int)), mach, "eig")
    k = np.array([10.0, 30.0]) ** 2 + mach[:, None] * c
    np.testing.assert_array_equal(count, 0)
    np.testing.assert_allclose(margin, np.prod(d / (2 * np.sqrt(k)), axis=1), rtol=1e-10)
    np.testing.assert_allclose(det_k, np.prod(k / 100.0, axis=1), rtol=1e-10)  # K / omega_1^2


def test_state_matrix_in_a_time_scale():
    # "with time_scale s: that of the time s t, eigenvalues lambda / s"
    c = np.array([[[0.0, 20.0], [20.0, 0.0]]])
    system = decoupled([[10.0, 30.0]], [[[0.8, 0.1], [0.4, 0.2]]], c)
    for mach, s in ((2.0, 7.0), (4.0, 0.3)):
        plain = np.sort_complex(np.linalg.eigvals(system.state_matrix(mach))[0])
        scaled = np.sort_complex(
            np.linalg.eigvals(system.state_matrix(mach, time_scale=np.array([s])))[0])
        assert np.all(np.abs(plain) > 1.0)  # no root near 0: the relative test holds
        np.testing.assert_allclose(scaled, plain / s, rtol=1e-12)


def test_track_modes_follows_the_eigenvector_correlation():
    # two coupled modes whose frequencies change order between the two steps: the branch of a
    # root goes to the root whose eigenvector is most like its own (the modal assurance
    # criterion |u^H v|^2 / (|u|^2 |v|^2) of the displacement parts, the pairing of largest
    # sum), not to the nearest frequency
    system = decoupled([[10.0, 38.0]], [[[0.3], [0.5]]],
                       np.array([[[130.0, -70.0], [-70.0, -430.0]]]))
    mach = np.array([1.0, 3.0])
    branches = track_modes(system, mach)[:, 0]
    lam, vec = np.linalg.eig(np.concatenate([system.state_matrix(m) for m in mach]))
    first = np.argsort(-lam[0].imag)[:2]
    first = first[np.argsort(lam[0, first].imag)]  # branch j starts at mode j, upper roots
    second = np.argsort(-lam[1].imag)[:2]
    u, v = vec[0][:2, first], vec[1][:2, second]
    mac = np.abs(u.conj().T @ v) ** 2 / np.outer(np.sum(np.abs(u) ** 2, axis=0),
                                                 np.sum(np.abs(v) ** 2, axis=0))
    best = max(itertools.permutations(range(2)), key=lambda p: mac[0, p[0]] + mac[1, p[1]])
    np.testing.assert_allclose(branches[0], lam[0, first], rtol=1e-12)
    np.testing.assert_allclose(branches[1], lam[1, second[list(best)]], rtol=1e-12)
    # the eigenvectors decide here against the frequencies: branch 0 starts as the lower root
    # and ends as the upper one
    assert best == (0, 1) and branches[1, 0].imag > branches[1, 1].imag
    assert mac[0, 0] + mac[1, 1] > 2.5 * (mac[0, 1] + mac[1, 0])  # a clear decision


# ------------------------------------------------------------------ the dense-scan check


def test_flutter_mach_by_scan_default_range_and_first_cell():
    # flutter at 1.02 (inside the scan's first cell [1, 1 + 29/899]), at 1.6, and at 30.5
    # (past the default upper end 30): closed forms of _sample; the default range is [1, 30]
    system = _batch(_sample(flutter_at=1.02), _sample(flutter_at=1.6),
                    _sample(flutter_at=30.5))
    assert np.linspace(1.0, 30.0, 900)[1] > 1.02
    np.testing.assert_allclose(flutter_mach_by_scan(system), [1.02, 1.6, np.nan], rtol=1e-9)


# ------------------------------------------------------------------ the input errors' names


def test_input_errors_name_their_quantity():
    # the kernel refuses a flutter_modes option outside 2..40 before any analysis; a problem
    # whose options were replaced by hand reaches flutter_system's own check (1..n_dof)
    problem = fw.load_problem("example1")
    x = np.atleast_2d(problem.design.x0)
    n_dof = analysis_context(problem, x).model.n_dof
    for n in (0, n_dof + 1):
        hand = dataclasses.replace(problem, options={**problem.options, "flutter_modes": n})
        with pytest.raises(DomainError, match="flutter_modes must be a whole number") as err:
            flutter_system(analysis_context(hand, x))
        assert err.value.quantity == "flutter_modes"
    ts = TypicalSection(d=0.1, tau=0.04)
    modal = ts.modes(2)
    for bad in (-0.01, np.array([-0.01])):  # the float option and the array form
        with pytest.raises(DomainError) as err:
            AeroelasticSystem.from_model(ts, modal, np.array([0.2]), np.array([300.0]),
                                         damping_ratio=bad)
        assert err.value.quantity == "structural_damping"
