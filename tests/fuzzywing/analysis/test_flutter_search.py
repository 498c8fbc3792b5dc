"""The flutter search cannot step over a crossing: built systems with known answers, and the
real designs against a dense eigenvalue scan (an independent method: no Routh array, no Hurwitz
determinant, no guard)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.optimize

import fuzzywing as fw
from fuzzywing.aero.piston import PistonMatrices
from fuzzywing.analysis.flutter import (
    DEFAULT_MACH_STEP,
    FOUND,
    STABLE_TO_LIMIT,
    UNSTABLE_AT_START,
    AeroelasticSystem,
    find_flutter,
    flutter_search_options,
    flutter_system,
)
from fuzzywing.analysis.flutter.result import FLUTTER as FLUTTER_KIND
from fuzzywing.exceptions import DomainError
from fuzzywing.kernel import analysis_context

# rho a = 0.5 makes the aerodynamic damping D_a(M) = 2 rho a sum_k M^k D_k = sum_k M^k D_k
RHO, A = 0.5, 1.0


def decoupled(omega, damping_poly, coupling=None):
    """Systems of uncoupled modes whose damping is a polynomial in M.

    ``damping_poly`` (B, n, T): mode i of sample b has ``d_i(M) = sum_k M^k p[b, i, k]``, so its
    roots are ``-d_i / 2 +- i sqrt(omega_i^2 - d_i^2 / 4)``: the real part is ``-d_i(M) / 2``
    and mode i is unstable exactly where ``d_i(M) < 0`` (closed form). ``coupling`` (B, n, n)
    adds a symmetric stiffness coupling ``2 rho a^2 M C`` (no closed form then).
    """
    omega = np.asarray(omega, float)
    p = np.asarray(damping_poly, float)
    b, n, t = p.shape
    damp = np.zeros((b, t, n, n))
    idx = np.arange(n)
    damp[:, :, idx, idx] = p.transpose(0, 2, 1)
    stiff = np.zeros((b, t, n, n))
    if coupling is not None:
        stiff[:, 0] = coupling / (2 * RHO * A**2)
    return AeroelasticSystem(omega, PistonMatrices(stiff, damp), np.full(b, RHO), np.full(b, A),
                             np.zeros(b))


def dense_scan(system, mach_min=1.0, mach_max=30.0, points=900):
    """First Mach number with an eigenvalue of the state matrix in the right half plane.

    Largest real part of ``numpy.linalg.eigvals`` on a uniform grid, the first cell with a
    positive value refined by Brent's method on that largest real part; NaN where the grid
    finds none, or where the first point is already unstable.
    """
    grid = np.linspace(mach_min, mach_max, points)
    out = np.full(system.batch, np.nan)
    growth = np.stack([np.linalg.eigvals(system.state_matrix(m)).real.max(axis=1)
                       for m in grid])  # (G, B)
    for i in range(system.batch):
        bad = np.flatnonzero(growth[:, i] >= 0)
        if bad.size == 0 or bad[0] == 0:
            continue
        one = system.take(np.array([i]))

        def f(m, one=one):
            return np.linalg.eigvals(one.state_matrix(m)).real.max()

        out[i] = scipy.optimize.brentq(f, grid[bad[0] - 1], grid[bad[0]], xtol=1e-13)
    return out


def _cell_points(rng, b, step=DEFAULT_MACH_STEP):
    """Two sorted points inside one random cell of the default grid from Mach 1, (B, 2)."""
    k = rng.integers(2, 60, size=b)
    u = np.sort(rng.uniform(0.05, 0.95, size=(b, 2)), axis=1)
    return 1.0 + step * (k[:, None] + u)


def test_two_crossings_inside_one_grid_cell():
    # two modes whose damping turns negative at m_a < m_b, both inside one grid cell: the sign
    # of the last Hurwitz determinant (proportional to the product of the real parts) is the
    # same at both ends of the cell, the count of unstable roots goes from 0 to 4
    rng = np.random.default_rng(7)
    b = 60
    m = _cell_points(rng, b)
    beta = rng.uniform(0.05, 1.0, size=(b, 2))
    poly = np.zeros((b, 3, 2))
    poly[:, 0] = np.c_[beta[:, 0] * m[:, 0], -beta[:, 0]]  # d_1 = beta_1 (m_a - M)
    poly[:, 1] = np.c_[beta[:, 1] * m[:, 1], -beta[:, 1]]  # d_2 = beta_2 (m_b - M)
    poly[:, 2] = np.c_[rng.uniform(0.1, 1.0, b), np.zeros(b)]  # a stable third mode
    order = rng.permuted(np.tile(np.arange(3), (b, 1)), axis=1)  # modes in any order
    poly = np.take_along_axis(poly, order[:, :, None], axis=1)
    omega = np.sort(rng.uniform(5.0, 60.0, size=(b, 3)), axis=1)
    system = decoupled(omega, poly)
    res = find_flutter(system)
    assert np.all(res.status == FOUND)
    np.testing.assert_allclose(res.mach, m[:, 0], rtol=1e-8)  # closed form: the first root
    eig = find_flutter(system, method="eig")
    np.testing.assert_allclose(eig.mach, m[:, 0], rtol=1e-8)


def test_two_crossings_in_one_cell_with_coupling_agree_with_dense_scan():
    # the same with a random stiffness coupling: no closed form, so a dense eigenvalue scan
    # is the reference
    rng = np.random.default_rng(8)
    b = 30
    m = _cell_points(rng, b)
    poly = np.zeros((b, 3, 2))
    poly[:, 0] = np.c_[0.3 * m[:, 0], -0.3 * np.ones(b)]
    poly[:, 1] = np.c_[0.5 * m[:, 1], -0.5 * np.ones(b)]
    poly[:, 2] = np.c_[0.5 * np.ones(b), np.zeros(b)]
    c = rng.normal(scale=0.5, size=(b, 3, 3))
    system = decoupled(np.tile([10.0, 25.0, 40.0], (b, 1)), poly, c + c.transpose(0, 2, 1))
    ref = dense_scan(system, points=3000)
    assert np.all(np.isfinite(ref))
    res = find_flutter(system)
    np.testing.assert_allclose(res.mach, ref, rtol=1e-7)


def test_hump_mode_unstable_and_back_inside_one_cell():
    # d(M) = alpha (M - m1)(M - m2): the mode is unstable only between m1 and m2, both inside
    # one grid cell, and stable again at both grid points around it (the count is 0 there)
    rng = np.random.default_rng(9)
    b = 80
    lo = 1.0 + DEFAULT_MACH_STEP * rng.integers(2, 60, size=b)
    width = rng.uniform(0.02, 0.2, size=b) * DEFAULT_MACH_STEP / 0.25
    m1 = lo + rng.uniform(0.0, 1.0, size=b) * (DEFAULT_MACH_STEP - width)
    m2 = m1 + width
    alpha = rng.uniform(0.5, 5.0, size=b)
    poly = np.zeros((b, 2, 3))
    poly[:, 0] = np.c_[alpha * m1 * m2, -alpha * (m1 + m2), alpha]
    poly[:, 1] = np.c_[rng.uniform(0.1, 1.0, b), np.zeros(b), np.zeros(b)]
    system = decoupled(np.tile([12.0, 30.0], (b, 1)), poly)
    # the hump is between grid points: stable at both ends of its cell
    for k in range(0, b, 10):
        one = system.take(np.array([k]))
        for edge in (lo[k], lo[k] + DEFAULT_MACH_STEP):
            assert np.linalg.eigvals(one.state_matrix(edge)).real.max() < 0
    res = find_flutter(system)
    assert np.all(res.status == FOUND)
    np.testing.assert_allclose(res.mach, m1, rtol=1e-8)  # closed form
    np.testing.assert_allclose(find_flutter(system, method="eig").mach, m1, rtol=1e-8)


def test_unstable_at_the_lower_end_is_reported_as_such():
    # damping negative from M = 0.5 on: unstable at the start of the range
    system = decoupled([[10.0, 30.0]], [[[0.4, -0.8], [0.5, 0.0]]])
    res = find_flutter(system)
    assert not res.found[0] and res.status[0] == UNSTABLE_AT_START
    assert np.isnan(res.mach[0]) and np.isnan(res.frequency[0])
    assert "already unstable" in res.message(0)
    assert np.isnan(dense_scan(system)[0])  # the reference agrees: nothing to locate


def test_stable_over_the_whole_range_is_reported_as_such():
    system = decoupled([[10.0, 30.0]], [[[0.4, 0.01], [0.5, 0.0]]])
    for mach_max in (30.0, 300.0):
        res = find_flutter(system, mach_max=mach_max)
        assert not res.found[0] and res.status[0] == STABLE_TO_LIMIT
        assert np.isnan(res.mach[0])  # never a number at the range end
        assert f"Mach {mach_max:g}" in res.message(0)
    assert np.isnan(dense_scan(system)[0])


@pytest.mark.parametrize("kw", [{"mach_max": 1e300}, {"mach_max": np.inf},
                                {"mach_step": 0.0}, {"mach_step": -0.1},
                                {"mach_step": np.nan}, {"mach_min": 0.0}])
def test_absurd_ranges_are_input_errors(kw):
    system = decoupled([[10.0]], [[[0.4, 0.01]]])
    with pytest.raises(DomainError):
        find_flutter(system, **kw)


# --------------------------------------------------------------------- the real designs


def _systems(problem, x):
    """The kernel's aeroelastic systems of designs ``x`` (B, n_x) [SI] and search options."""
    ctx = analysis_context(problem, np.atleast_2d(x))
    return flutter_system(ctx), flutter_search_options(problem.options)


# Example 2's deterministic optimum as docs/results/example2_summary.json gave it on the
# search this test replaces [in, in, in, in, in, in^2]: that search reported 7.9516 there,
# a dense eigenvalue scan (900 and 3000 points) gives 6.7333.
EXAMPLE2_OPTIMUM_IN = [0.12662750916281812, 0.5, 0.49844516143846707, 0.1403493735677324,
                       0.49536184910160974, 0.3241398142025212]


def test_example2_reported_optimum_takes_the_first_crossing():
    problem = fw.load_problem("example2")
    inch = 0.0254
    x = np.array(EXAMPLE2_OPTIMUM_IN) * np.array([inch] * 5 + [inch**2])
    # the figures above are of the undamped wing (flutter_damping = 0 was the default then)
    undamped = {"flutter_damping": 0.0}
    r = fw.analyze(problem, x, analyses=("flutter",), options=undamped)
    assert r["flutter_mach"][0] == pytest.approx(6.733, abs=1e-3)
    system, _ = _systems(dataclasses.replace(problem, options={**problem.options, **undamped}),
                         x)
    assert r["flutter_mach"][0] == pytest.approx(dense_scan(system, points=3000)[0], rel=1e-6)


@pytest.mark.parametrize("damping", [None, 0.0])  # the problem's default, and undamped
@pytest.mark.parametrize("name", ["example1", "example2"])
def test_random_designs_match_a_dense_eigenvalue_scan(name, damping):
    problem = fw.load_problem(name)
    if damping is not None:  # undamped, the hump modes of Example 2 are there to be missed
        problem = dataclasses.replace(problem,
                                      options={**problem.options, "flutter_damping": damping})
    d = problem.design
    rng = np.random.default_rng(2026)
    x = d.lower + (d.upper - d.lower) * rng.uniform(size=(200, len(d)))
    r = fw.analyze(problem, x, analyses=("flutter",))
    system, opts = _systems(problem, x)
    ref = dense_scan(system, opts["mach_min"], opts["mach_max"], 900)
    assert np.all(np.isfinite(ref)) and np.all(r["flutter_status"] == FOUND)
    np.testing.assert_allclose(r["flutter_mach"], ref, rtol=1e-3)


@pytest.mark.parametrize("name", ["example1", "example2"])
def test_wider_range_leaves_the_initial_design_unchanged(name):
    problem = fw.load_problem(name)
    base = fw.analyze(problem, analyses=("flutter",))["flutter_mach"][0]
    for mach_max in (300.0, 1e4):
        wide = fw.analyze(problem, options={"flutter_mach_max": mach_max},
                          analyses=("flutter",))["flutter_mach"][0]
        assert wide == pytest.approx(base, rel=1e-6)


@pytest.mark.parametrize("line", ["flutter_mach_max = 1e300", "flutter_mach_step = 0.0",
                                  "flutter_mach_min = 40.0"])
def test_absurd_range_in_a_problem_file_is_refused_at_load(tmp_path, line):
    from importlib.resources import files

    from fuzzywing.exceptions import ProblemFileError

    key = line.split(" =")[0]
    text = (files("fuzzywing") / "problems" / "example1.toml").read_text()
    lines = [ln for ln in text.splitlines() if not ln.startswith(key + " ")]
    path = tmp_path / "p.toml"
    path.write_text("\n".join(lines).replace("\n[options]\n", f"\n[options]\n{line}\n", 1))
    with pytest.raises(ProblemFileError, match=r"options\.flutter_mach"):
        fw.load_problem(path)


def test_no_crossing_in_range_gives_a_decided_flutter_constraint():
    # Example 2's lower design corner is already unstable at Mach 1: no flutter Mach number
    # (NaN), but the constraint M_F >= 1.89 (Table 3) is violated, evaluated at mach_min = 1:
    # 1.89 / 1 - 1 = 0.89 (a NaN constraint would pass for satisfied)
    problem = fw.load_problem("example2")
    r = fw.analyze(problem, problem.design.lower, analyses=("flutter",))
    assert np.isnan(r["flutter_mach"][0]) and r["flutter_status"][0] == UNSTABLE_AT_START
    assert r.constraints["flutter_mach_lower"][0] == pytest.approx(1.89 / 1.0 - 1.0, rel=1e-12)
    # and a wing stable up to the limit satisfies it: evaluated at mach_max = 2.0 (M_F > 2)
    x = problem.design.x0
    r = fw.analyze(problem, x, analyses=("flutter",), options={"flutter_mach_max": 2.0})
    assert np.isnan(r["flutter_mach"][0]) and r["flutter_status"][0] == STABLE_TO_LIMIT
    assert r.constraints["flutter_mach_lower"][0] == pytest.approx(1.89 / 2.0 - 1.0, rel=1e-12)


@pytest.mark.parametrize("n", [-1, 0, 1000, 2.5, True])
def test_flutter_modes_out_of_range_is_an_input_error(n):
    problem = fw.load_problem("example1")
    with pytest.raises(DomainError, match="flutter_modes"):
        fw.analyze(problem, analyses=("flutter",), options={"flutter_modes": n})


@pytest.mark.parametrize("name", ["example1", "example2"])
def test_a_designs_flutter_does_not_depend_on_its_batch(name):
    # one design alone and inside batches of 2, 8 and (Example 1) 1000 random designs: the same
    # flutter Mach number to 1e-12 (the search's steps per sample do not see the others)
    problem = fw.load_problem(name)
    d = problem.design
    rng = np.random.default_rng(5)
    sizes = (2, 8, 1000) if name == "example1" else (2, 8)
    others = d.lower + (d.upper - d.lower) * rng.uniform(size=(max(sizes) - 1, len(d)))
    alone = fw.analyze(problem, d.x0, analyses=("flutter",))["flutter_mach"][0]
    for b in sizes:
        batch = np.vstack([others[:b // 2], d.x0, others[b // 2:b - 1]])
        r = fw.analyze(problem, batch, analyses=("flutter",))
        assert r["flutter_mach"][b // 2] == pytest.approx(alone, rel=1e-12, abs=0)


@pytest.mark.parametrize("batch", [1, 3])
def test_a_hump_before_a_crossing_in_the_same_cell_is_the_first_crossing(batch):
    # Mode 0's damping d0 = (M - 2.05)(M - 2.12) is negative on (2.05, 2.12) only: a hump.
    # Mode 1's d1 = 2.2 - M goes unstable at 2.2 and stays so. Both lie in the grid cell
    # [2.0, 2.25] (step 0.25 from 1.0), whose upper end is unstable (mode 1) and whose midpoint
    # 2.125 is stable, so halving on the count alone would step over the hump. Closed form
    # (decoupled modes): the first crossing is at 2.05, mode 0's, a flutter crossing.
    p = np.zeros((batch, 2, 3))
    p[:, 0] = [2.05 * 2.12, -(2.05 + 2.12), 1.0]
    p[:, 1] = [2.2, -1.0, 0.0]
    r = find_flutter(decoupled(np.tile([1.0, 3.0], (batch, 1)), p), mach_min=1.0, mach_max=4.0)
    assert np.all(r.found)
    np.testing.assert_allclose(r.mach, 2.05, rtol=1e-8)
    assert np.all(r.kind == FLUTTER_KIND)
