"""A design analysed alone takes the batch's algorithm on floats: the two must agree.

A batch of one takes its own path through the flutter search (the bookkeeping between the
batch's evaluations on the sample's scalars, the root finder's scalar loop with the Hurwitz
margin from the eigenvalues, the critical root from the root finder's last decomposition) and
through the scalar factors of the beam, the trim, the aeroelastic system and the constraints
(Python floats instead of arrays of one element). These tests hold it to the batch path on
designs of both examples, on designs whose search range ends just before or just after their
crossing (the status changes there), and on built systems whose crossings the grid cannot see
(the guarantee of the counted search, for a system alone).
"""

from __future__ import annotations

import numpy as np
import pytest

import fuzzywing as fw
from fuzzywing.aero.piston import PistonMatrices
from fuzzywing.analysis.flutter import (
    DEFAULT_MACH_STEP,
    FLUTTER,
    FOUND,
    STABLE_TO_LIMIT,
    UNSTABLE_AT_START,
    AeroelasticSystem,
    find_flutter,
    flutter_search_options,
    flutter_system,
)
from fuzzywing.analysis.flutter.roots import _illinois, _illinois_one
from fuzzywing.analysis.flutter.search import _grid, _scan
from fuzzywing.kernel import analysis_context

CORE = ("trim", "flutter")
# rho a = 0.5 makes the aerodynamic damping D_a(M) = 2 rho a sum_k M^k D_k = sum_k M^k D_k
RHO, A = 0.5, 1.0


def decoupled(omega, damping_poly):
    """One system of uncoupled modes whose damping is a polynomial in M (closed-form roots).

    Mode i has ``d_i(M) = sum_k M^k p[i, k]`` and is unstable exactly where ``d_i(M) < 0``.
    """
    p = np.asarray(damping_poly, float)[None]
    _, n, t = p.shape
    damp = np.zeros((1, t, n, n))
    damp[:, :, np.arange(n), np.arange(n)] = p.transpose(0, 2, 1)
    return AeroelasticSystem(np.asarray(omega, float)[None], PistonMatrices(np.zeros_like(damp),
                                                                            damp),
                             np.full(1, RHO), np.full(1, A), np.zeros(1))


def _designs(problem, rng, count):
    d = problem.design
    return [d.x0, *(d.lower + (d.upper - d.lower) * rng.uniform(size=(count, len(d))))]


def _assert_same_result(one, many, index, rtol):
    """Sample ``index`` of ``many`` is ``one`` (a FlutterResult of one system)."""
    for name in ("found", "kind", "modes", "status", "unstable_at_start"):
        np.testing.assert_array_equal(getattr(many, name)[index], getattr(one, name)[0], name)
    for name in ("mach", "frequency", "participation"):
        np.testing.assert_allclose(getattr(many, name)[index], getattr(one, name)[0],
                                   rtol=rtol, atol=0, err_msg=name)
    assert many.mach_limit == one.mach_limit and many.mach_start == one.mach_start


@pytest.mark.parametrize("name", ["example1", "example2"])
def test_a_design_alone_gives_its_responses_in_a_batch(name):
    # every response and constraint of one design alone (the floats' path) and in a batch of
    # five (the arrays' path): the flutter Mach number to the batch-independence standard
    problem = fw.load_problem(name)
    rng = np.random.default_rng(21)
    designs = _designs(problem, rng, 3 if name == "example1" else 1)
    others = _designs(problem, rng, 4)[1:]
    for x in designs:
        alone = fw.analyze(problem, x, analyses=CORE)
        batch = fw.analyze(problem, np.vstack([others[:2], x, others[2:]]), analyses=CORE)
        for key, value in alone.values.items():
            if np.issubdtype(value.dtype, np.floating):
                np.testing.assert_allclose(batch[key][2], value[0], rtol=1e-12, atol=0,
                                           err_msg=key)
            else:
                np.testing.assert_array_equal(batch[key][2], value[0], key)
        assert list(batch.constraints) == list(alone.constraints)
        for key, g in alone.constraints.items():
            np.testing.assert_allclose(batch.constraints[key][2], g[0], rtol=1e-12,
                                       atol=1e-15, err_msg=key)


def test_the_search_alone_equals_the_batch_where_the_status_changes():
    # search ranges that end just before or just after a design's crossing: the outcome changes
    # there (found, unstable at the start, stable to the limit), and the one-system path must
    # change with the batch path, of three copies and among other systems
    problem = fw.load_problem("example1")
    ctx = analysis_context(problem, np.vstack(_designs(problem, np.random.default_rng(3), 3)))
    systems = flutter_system(ctx)
    base = flutter_search_options(ctx.options)
    crossings = find_flutter(systems, **base).mach
    assert np.all(np.isfinite(crossings))
    statuses = set()
    for i, m in enumerate(crossings):
        one_system = systems.take(np.array([i]))
        for rel in (-1e-3, -1e-7, 1e-7, 1e-3):
            for kw in ({"mach_min": m * (1 + rel)}, {"mach_max": m * (1 + rel)}):
                opts = {**base, **kw}
                one = find_flutter(one_system, **opts)
                statuses.add(int(one.status[0]))
                _assert_same_result(one, find_flutter(one_system.take(np.zeros(3, int)), **opts),
                                    1, 1e-12)
                big = find_flutter(systems.take(np.array([0, 1, 2, 3, i, 0])), **opts)
                _assert_same_result(one, big, 4, 1e-12)
                if one.status[0] == FOUND:
                    assert one.mach[0] == pytest.approx(m, rel=1e-8)
    assert statuses == {FOUND, STABLE_TO_LIMIT, UNSTABLE_AT_START}


def _one_cell(k):
    """A random cell ``[lo, lo + step]`` of the default grid from Mach 1, and two points in it."""
    lo = 1.0 + DEFAULT_MACH_STEP * k
    return lo, lo + DEFAULT_MACH_STEP * np.array([0.3, 0.7])


@pytest.mark.parametrize("k", [3, 17, 40, 71])
def test_a_system_alone_counts_crossings_the_grid_cannot_see(k):
    # each built system alone, through the one-system path: two modes going unstable inside
    # one cell (the count goes from 0 to 4, the sign of the last Hurwitz determinant does not
    # change) and a mode unstable only inside one cell (the count is 0 at both of its ends:
    # the hump guard must refine it); the first crossing to its closed form
    lo, (m1, m2) = _one_cell(k)
    two = decoupled([10.0, 25.0, 40.0], [[0.3 * m1, -0.3, 0.0], [0.5 * m2, -0.5, 0.0],
                                         [0.5, 0.0, 0.0]])
    hump = decoupled([12.0, 30.0], [[2.0 * m1 * m2, -2.0 * (m1 + m2), 2.0], [0.4, 0.0, 0.0]])
    for system, unstable_above in ((two, True), (hump, False)):
        assert system.batch == 1
        ends = [np.linalg.eigvals(system.state_matrix(e)).real.max()
                for e in (lo, lo + DEFAULT_MACH_STEP)]
        assert ends[0] < 0 and (ends[1] >= 0) == unstable_above
        for method in ("auto", "eig"):
            res = find_flutter(system, method=method)
            assert res.status[0] == FOUND and res.found[0]
            assert res.mach[0] == pytest.approx(m1, rel=1e-8)
            assert lo < res.mach[0] < lo + DEFAULT_MACH_STEP
    # the scan counts both pairs at the end of their cell, the first unstable grid point
    grid = _grid(1.0, 30.0, DEFAULT_MACH_STEP)
    for method in ("hurwitz", "eig"):
        count, _, stop, _ = _scan(two, grid, method)
        assert stop[0] == k + 1 and count[k + 1, 0] == 4 and np.all(count[:k + 1, 0] == 0)


def test_the_scalar_root_finder_takes_the_batched_steps():
    # one root-finder update for both loops: the same iterates, so the same root (to the bit)
    # and the same number of evaluations, including a flat margin that stops on its residual
    # and brackets whose secant step leaves them (the midpoint is taken instead)
    cases = [(lambda m: 9.7665 - m, 9.5, 10.0, 0.2665, -0.2335),
             (lambda m: (3.0 - m) * (1.0 + m * m), 1.0, 4.0, 4.0, -17.0),
             (lambda m: np.cbrt(2.5 - m), 2.0, 3.0, np.cbrt(0.5), np.cbrt(-0.5)),
             (lambda m: 1e-30 * (5.0 - m), 4.0, 6.0, 1e-30, -1e-30),
             (lambda m: np.exp(-m) - 0.1, 0.0, 10.0, 0.9, np.exp(-10.0) - 0.1)]
    for func, lo, hi, flo, fhi in cases:
        for xtol, maxiter in ((1e-9, 60), (1e-14, 60), (1e-9, 2)):
            root, nfev = _illinois_one(lambda m, f=func: float(f(m)), lo, hi, flo, fhi, xtol,
                                       maxiter)
            roots, nfevs = _illinois(lambda m, i, f=func: f(m), np.array([lo]), np.array([hi]),
                                     np.array([flo]), np.array([fhi]), xtol, maxiter)
            assert root == roots[0] and nfev == nfevs


@pytest.mark.parametrize("name", ["example1", "example2"])
def test_the_critical_root_is_that_of_the_state_matrix_at_the_crossing(name):
    # the frequency of a crossing located by the one-system path against the eigenvalues of
    # the unscaled state matrix [[0, I], [-K, -D]] built from the stiffness and damping at the
    # located Mach number (another construction of the matrix): the rightmost pair is on the
    # imaginary axis there, and its imaginary part is the flutter frequency [rad/s]
    system = flutter_system(analysis_context(fw.load_problem(name)))
    res = find_flutter(system)
    assert res.status[0] == FOUND and res.kind[0] == FLUTTER
    lam = np.linalg.eigvals(system.state_matrix(res.mach))[0]
    top = lam[np.argmax(lam.real)]
    assert abs(top.real) < 1e-6 * abs(top)
    assert res.frequency[0] == pytest.approx(abs(top.imag), rel=1e-9)
    # and the same mode pair as the batch path of three copies
    many = find_flutter(system.take(np.zeros(3, int)))
    _assert_same_result(res, many, 2, 1e-12)
