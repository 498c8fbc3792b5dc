"""The shared parts of the analysis layer against hand-made inputs and closed forms.

The analysis registry and its context (``fuzzywing.analysis.registry``), the numerical kernels of
the load cases (``fuzzywing.analysis._numerics``) and the flutter summary, its table and its
plots (``fuzzywing.analysis.flutter_table``). The flutter summary is driven here by hand-made
eigenvalue branches (the aeroelastic system, the search and the tracking are replaced by
stand-ins), so that every number it reports can be derived by hand; each test builds what it
checks itself (no module-scoped results).
"""

from __future__ import annotations

import json
import math
import re
import warnings
from types import SimpleNamespace

import numpy as np
import pytest
import scipy.linalg

import fuzzywing.analysis.flutter_table.plots as plots_mod
import fuzzywing.analysis.flutter_table.summary as summary_mod
from fuzzywing.analysis import registry
from fuzzywing.analysis._numerics import expm_small, linear_recursion, max_stress
from fuzzywing.analysis.flutter.result import (
    FOUND,
    STABLE_TO_LIMIT,
    UNSTABLE_AT_START,
    FlutterResult,
)
from fuzzywing.analysis.flutter_table import (
    FREQUENCY_MATCH,
    FlutterSummary,
    flutter_summary,
    format_flutter_table,
    plot_vg,
)
from fuzzywing.analysis.flutter_table.summary import _critical_branch, _given_grid, _with_point
from fuzzywing.analysis.registry import Analysis, AnalysisContext, analysis_order
from fuzzywing.exceptions import DomainError, UnknownNameError
from fuzzywing.structure.base import ModalResult

TAU = 2.0 * math.pi  # rad per cycle

# ---------------------------------------------------------------------------------------------
# registry: the context
# ---------------------------------------------------------------------------------------------


class _CountingModel:
    """A stand-in structural model: ``modes(n)`` records ``n`` and returns modes 1, 2, ... rad/s."""

    def __init__(self, n_dof: int, batch: int = 3) -> None:
        self.n_dof = n_dof
        self.batch = batch
        self.calls: list[int] = []

    def modes(self, n: int) -> ModalResult:
        self.calls.append(n)
        omega = np.tile(np.arange(1.0, n + 1.0), (self.batch, 1))
        return ModalResult(omega, np.zeros((self.batch, self.n_dof, n)))


def _context(model, flutter_modes=4, **kw):
    x = np.zeros((model.batch, 2))
    return AnalysisContext(None, model, x, kw.pop("params", {}), {"flutter_modes": flutter_modes},
                           **kw)


def test_context_batch_param_and_fresh_defaults():
    """``batch`` is the rows of ``x``; ``param`` is the array itself; defaults are per context.

    A shared default dict (``results``/``store``) would leak one batch's responses into the
    next; ``batch`` read off the wrong axis would give every analysis the wrong sample count.
    """
    p = np.array([1.0, 2.0, 3.0])
    a = _context(_CountingModel(5), params={"flight.density": p})
    b = _context(_CountingModel(5))
    assert a.batch == 3 and isinstance(a.batch, int)
    assert AnalysisContext(None, None, np.zeros((7, 1)), {}, {}).batch == 7
    assert a.param("flight.density") is p
    a.results["r"] = p
    a.store["s"] = 1
    assert b.results == {} and b.store == {} and a.keep == frozenset()


def test_context_modes_computed_once_with_the_flutter_modes():
    """The first request computes ``max(n, flutter_modes)`` modes (at most ``n_dof``), once.

    Hand derivation for ``n_dof = 5``, ``flutter_modes = 4``: ``modes(2)`` computes 4 and keeps
    2 of them; ``modes(3)`` and ``modes(4)`` reuse the 4; ``modes(5)`` needs a new solve with 5.
    Recomputing per request would multiply the cost of every load case; computing only ``n``
    would make the flutter analysis solve again.
    """
    model = _CountingModel(5)
    ctx = _context(model)
    two = ctx.modes(2)
    assert model.calls == [4]
    np.testing.assert_array_equal(two.omega, [[1.0, 2.0]] * 3)
    assert ctx.modes(3).n_modes == 3 and ctx.modes(4).n_modes == 4
    assert model.calls == [4]
    assert ctx.modes(5).n_modes == 5
    assert model.calls == [4, 5]
    # a request above the flutter modes is computed as asked
    big = _CountingModel(9)
    assert _context(big, flutter_modes=2).modes(6).n_modes == 6 and big.calls == [6]


def test_context_modes_capped_at_the_degrees_of_freedom():
    """``flutter_modes`` above ``n_dof`` is capped: a model cannot have more modes than DOFs."""
    model = _CountingModel(3)
    ctx = _context(model, flutter_modes=8)
    assert ctx.modes(1).n_modes == 1
    assert model.calls == [3]


def test_context_air_made_once_per_section(monkeypatch):
    """``air(section)`` calls ``air_data(params, section)`` once per section and keeps it."""
    calls = []

    def fake_air(params, section):
        calls.append((params, section))
        return SimpleNamespace(section=section)

    monkeypatch.setattr(registry, "air_data", fake_air)
    params = {"k": np.ones(3)}
    ctx = _context(_CountingModel(5), params=params)
    flight = ctx.air()
    assert flight.section == "flight" and ctx.air("flight") is flight
    ground = ctx.air("ground")
    assert ground.section == "ground" and ctx.air("ground") is ground
    assert calls == [(params, "flight"), (params, "ground")]
    assert ctx.store["air:flight"] is flight and ctx.store["air:ground"] is ground


# ---------------------------------------------------------------------------------------------
# registry: registration and order
# ---------------------------------------------------------------------------------------------


@pytest.fixture
def fresh_registry(monkeypatch):
    """An empty registry in place of the package's (restored afterwards)."""
    reg = registry._AnalysisRegistry()
    monkeypatch.setattr(registry, "ANALYSES", reg)
    return reg


def test_register_analysis_entry(fresh_registry):
    """The entry keeps the function, copies the mappings and takes its docstring's first line."""
    responses = {"stress_x": "Pa"}

    def run(ctx):
        """Compute the x stress.

        More text.
        """
        return {"stress_x": np.ones(ctx.batch)}

    back = registry.register_analysis("x", responses=responses, requires=iter(["a", "b"]),
                                      models=["beam"])(run)
    assert back is run  # the decorator gives the function back unchanged
    entry = fresh_registry["x"]
    assert entry.func is run and entry.name == "x"
    assert entry.responses == {"stress_x": "Pa"}
    responses["other"] = "m"  # a later change of the caller's mapping does not leak in
    assert entry.responses == {"stress_x": "Pa"}
    assert entry.requires == ("a", "b") and entry.models == ("beam",)
    assert entry.description == "Compute the x stress."
    out = fresh_registry["x"].func(SimpleNamespace(batch=2))
    np.testing.assert_array_equal(out["stress_x"], [1.0, 1.0])


def test_register_analysis_descriptions(fresh_registry):
    """No docstring gives ``""``; an explicit description wins; a re-registration replaces."""

    def bare(ctx):
        return {}

    registry.register_analysis("bare", responses={})(bare)
    assert fresh_registry["bare"].description == ""
    assert fresh_registry["bare"].models is None and fresh_registry["bare"].requires == ()

    def one_line(ctx):
        """Only line."""
        return {}

    registry.register_analysis("bare", responses={}, description="Told.")(one_line)
    assert fresh_registry["bare"].description == "Told." and fresh_registry["bare"].func is one_line
    registry.register_analysis("one", responses={})(one_line)
    assert fresh_registry["one"].description == "Only line."
    assert list(fresh_registry) == ["bare", "one"]


def test_applies_to():
    """``models=None`` applies to every model; a tuple to those listed only."""
    def f(ctx):
        return {}
    assert Analysis("a", f, {}).applies_to("anything")
    only = Analysis("a", f, {}, models=("fem",))
    assert only.applies_to("fem") and not only.applies_to("beam")


def _register_graph():
    """``a`` needs ``b`` and ``c``, ``b`` needs ``c``; ``d`` applies to the FE model only."""
    def f(ctx):
        return {}
    registry.register_analysis("a", responses={}, requires=("b", "c"))(f)
    registry.register_analysis("b", responses={}, requires=("c",))(f)
    registry.register_analysis("c", responses={})(f)
    registry.register_analysis("d", responses={}, models=("fem",))(f)


def test_analysis_order_dependencies_first(fresh_registry):
    """Depth-first order, each name once: a -> b -> c gives c, b, a (hand-traced).

    A wrong filter on ``model`` would run an FE-only analysis on the beam (or none at all);
    a missing ``in order`` check would run ``c`` twice.
    """
    _register_graph()
    assert analysis_order() == ["c", "b", "a", "d"]
    assert analysis_order(model="fem") == ["c", "b", "a", "d"]
    assert analysis_order(model="beam") == ["c", "b", "a"]
    assert analysis_order(["a"]) == ["c", "b", "a"]
    assert analysis_order(["b", "a"]) == ["c", "b", "a"]
    assert analysis_order(("d",), model="beam") == ["d"]  # names given: no filter


def test_analysis_order_errors(fresh_registry):
    """A cycle names where it closes; an unknown name or requirement is an UnknownNameError."""
    def f(ctx):
        return {}
    registry.register_analysis("e", responses={}, requires=("f",))(f)
    registry.register_analysis("f", responses={}, requires=("e",))(f)
    with pytest.raises(ValueError, match=r"^analysis requirements form a cycle through 'e'$"):
        analysis_order(["e"])
    registry.register_analysis("self", responses={}, requires=("self",))(f)
    with pytest.raises(ValueError, match="cycle through 'self'"):
        analysis_order(["self"])
    registry.register_analysis("g", responses={}, requires=("nope",))(f)
    with pytest.raises(UnknownNameError) as info:
        analysis_order(["g"])
    assert info.value.kind == "analysis" and info.value.name == "nope"
    assert info.value.available == ("e", "f", "self", "g")
    with pytest.raises(UnknownNameError, match="unknown analysis 'zz'"):
        fresh_registry["zz"]


def test_load_builtin_skips_absent_modules_only(monkeypatch):
    """A module that does not exist is skipped; one that fails on a missing import is raised."""
    seen = []

    def absent(name):
        seen.append(name)
        raise ModuleNotFoundError(f"No module named {name!r}", name=name)

    monkeypatch.setattr(registry, "importlib", SimpleNamespace(import_module=absent))
    registry.load_builtin()
    assert seen == list(registry.BUILTIN_MODULES)

    def broken(name):
        raise ModuleNotFoundError("No module named 'somedep'", name="somedep")

    monkeypatch.setattr(registry, "importlib", SimpleNamespace(import_module=broken))
    with pytest.raises(ModuleNotFoundError, match="somedep"):
        registry.load_builtin()


def test_load_builtin_registers_the_core_analyses():
    """After loading, the analyses the kernel needs are registered with their modules' functions."""
    registry.load_builtin()
    for name in ("modal", "trim", "flutter"):
        assert registry.ANALYSES[name].name == name
        assert callable(registry.ANALYSES[name].func)


# ---------------------------------------------------------------------------------------------
# _numerics: matrix exponential
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("x", [0.3, -0.45, -1.5, 2.0, 3.9, -3.9, 37.0])
def test_expm_small_scalar(x):
    """A 1 x 1 matrix: ``exp(x)`` (math.exp, correctly rounded to an ulp or two).

    Too little scaling (``s`` from ``norm * 0.5`` instead of ``norm / 0.5``) leaves the Taylor
    series at a norm up to 2, a relative error ~1e-12; rtol 1e-14 sees it. At x = -1.5 (the
    alternating series) a scaling to a norm of 1.5 instead of 0.5 leaves an error of ~8e-14.
    """
    out = expm_small(np.array([[x]]))
    assert out.shape == (1, 1)
    assert out[0, 0] == pytest.approx(math.exp(x), rel=2e-14, abs=0.0)


@pytest.mark.parametrize("theta", [0.2, 3.0, 40.0])
def test_expm_small_rotation(theta):
    """``expm([[0, -t], [t, 0]])`` is the rotation by ``t``: cos and sin in closed form."""
    out = expm_small(np.array([[0.0, -theta], [theta, 0.0]]))
    c, s = math.cos(theta), math.sin(theta)
    np.testing.assert_allclose(out, [[c, -s], [s, c]], rtol=0, atol=1e-13 * max(1.0, theta))


def test_expm_small_nilpotent_and_integer_input():
    """A strictly upper triangular N: ``exp(N) = I + N + N^2 / 2`` exactly; ints are floats.

    With N = [[0, a, b], [0, 0, c], [0, 0, 0]], N^2 has the one entry a c at (0, 2).
    """
    a, b, c = 3.0, -2.0, 5.0
    n = np.array([[0, a, b], [0, 0, c], [0, 0, 0]])
    expected = np.eye(3) + n
    expected[0, 2] += a * c / 2.0
    np.testing.assert_allclose(expm_small(n), expected, rtol=1e-14, atol=1e-14)
    out = expm_small(np.array([[1, 0], [0, 2]]))  # integers
    assert out.dtype == np.float64
    np.testing.assert_allclose(out, np.diag([math.e, math.exp(2.0)]), rtol=2e-14)


def test_expm_small_against_scipy():
    """A non-normal 6 x 6 matrix of 1-norm ~ 20 against scipy's Pade expm (another method)."""
    rng = np.random.default_rng(7)
    a = rng.normal(size=(6, 6)) * 2.0
    a[0, 5] = 8.0
    np.testing.assert_allclose(expm_small(a), scipy.linalg.expm(a), rtol=1e-11, atol=1e-11)
    assert expm_small(np.zeros((0, 0))).shape == (0, 0)


# ---------------------------------------------------------------------------------------------
# _numerics: the exact maximum of a stress history
# ---------------------------------------------------------------------------------------------


class _Euclid:
    """Stress as the Euclidean norm of ``C q`` (a seminorm), counting calls and time samples."""

    def __init__(self, c=None):
        self.c = c
        self.calls = 0
        self.columns = 0

    def __call__(self, q):
        self.calls += 1
        self.columns += q.shape[2]
        y = q if self.c is None else np.einsum("bsn,bnk->bsk", self.c, q)
        return np.sqrt(np.sum(y * y, axis=1))


def _circle(b, k, radius):
    """Histories (b, 2, k) on circles of the given radii, at angles that never repeat."""
    t = np.linspace(0.1, 2.9, k)[None, :] + np.arange(b)[:, None] * 0.37
    r = np.asarray(radius, float).reshape(b, 1)
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


def test_max_stress_visits_each_time_at_most_once():
    """On a circle every bound exceeds the best value but the maximum's: all times are visited.

    ``s = |q|`` on the unit circle is 1 at every time while the bound ``|q1| + |q2|`` (and the
    tighter one about the first direction) exceeds 1 except at that direction, so the search
    runs through all ``k`` times. With a start chunk of 1 and doubling it evaluates 1 + 2 + 4
    times: ``n`` per-mode values, the direction, and ``k`` times, none twice. A chunk position
    advanced wrongly (``pos = chunk``) evaluates overlapping chunks; a chunk that stops growing
    makes ~k calls of the model's stress instead of ~log2(k).
    """
    for k, chunk in ((7, 1), (1000, 1), (1000, 16)):
        stress = _Euclid()
        q = _circle(2, k, [1.0, 0.5])
        out = max_stress(stress, q, chunk=chunk)
        np.testing.assert_allclose(out, [1.0, 0.5], rtol=1e-14)
        n = q.shape[1]
        assert stress.columns <= n + 1 + k
        # per mode, the direction, then chunks c, 2c, 4c, ... covering k: ceil(log2(k/c + 1))
        assert stress.calls <= 2 + math.ceil(math.log2(k / chunk + 1))


def test_max_stress_stops_at_a_dominant_state():
    """Histories that are multiples of one state: the bound is exact and no time is searched."""
    stress = _Euclid()
    d = np.array([[0.6, -0.8], [2.0, 1.0]])  # (B, n)
    amp = np.array([[0.1, -0.5, 0.3, 0.05], [1.0, -3.0, 2.0, 0.5]])  # (B, k)
    q = d[:, :, None] * amp[:, None, :]
    out = max_stress(stress, q)
    # s(a d) = |a| |d|: sample 0 |d| = 1, largest |a| 0.5; sample 1 |d| = sqrt(5), |a| = 3
    np.testing.assert_allclose(out, [0.5, 3.0 * math.sqrt(5.0)], rtol=1e-14)
    assert stress.columns == 2 + 1  # the per-mode values and the direction only


def test_max_stress_largest_bound_first():
    """The time of largest bound is searched first, also when it is not the start direction.

    Two times of ``s = |q|``: q_a = (0.7, 0.7) (first bound 1.4, s = 0.99) is the direction d;
    q_b = (1.2, 0) (first bound 1.2, s = 1.2) gets the tightened bound
    0.857 * 0.99 + 0.6 + 0.6 = 2.05 (a = d.q_b / |d|^2 = 0.84 / 0.98), the largest, and holds
    the maximum 1.2; q_a's bound is 0.99, the value at d. A search that skipped the first time
    in order would stop at 0.99.
    """
    q = np.array([[[0.7, 1.2], [0.7, 0.0]]])
    np.testing.assert_allclose(max_stress(_Euclid(), q), [1.2], rtol=1e-14)


@pytest.mark.parametrize("chunk", [1, 5, 256])
def test_max_stress_exact_for_random_histories(chunk):
    """A three-point recovery ``|C q|`` on random histories against the brute-force maximum."""
    rng = np.random.default_rng(11)
    b, s, n, k = 3, 4, 5, 700
    c = rng.normal(size=(b, s, n))
    q = rng.normal(size=(b, n, k)) * np.exp(-np.linspace(0, 3, k))[None, None, :]
    stress = _Euclid(c)
    out = max_stress(stress, q, chunk=chunk)
    brute = np.sqrt(np.einsum("bsk,bsk->bk", *(2 * [np.einsum("bsn,bnk->bsk", c, q)])))
    np.testing.assert_allclose(out, brute.max(axis=1), rtol=1e-13)
    assert stress.columns <= n + 1 + k


def test_max_stress_coefficients():
    """Coefficient arrays: ``max_t |c . q|`` (B, n) and ``max_t max_s |c_s . q|`` (B, S, n)."""
    q = np.array([[[1.0, -2.0, 0.5], [0.0, 1.0, -1.0]]])  # (1, 2, 3)
    c2 = np.array([[2.0, 3.0]])
    # c . q over time: 2, -1, -2 -> max |.| = 2
    np.testing.assert_allclose(max_stress(c2, q), [2.0])
    c3 = np.array([[[2.0, 3.0], [0.0, -4.0]]])
    # second point: 0, -4, 4 -> 4
    np.testing.assert_allclose(max_stress(c3, q), [4.0])


# ---------------------------------------------------------------------------------------------
# _numerics: the linear recursion
# ---------------------------------------------------------------------------------------------


def _recursion_loop(ad, b0, b1, u):
    """``s_{k+1} = A s_k + B0 u_k + B1 u_{k+1}`` from ``s_0 = 0``, step by step."""
    s = np.zeros((ad.shape[0], u.shape[1]))
    for k in range(u.shape[1] - 1):
        s[:, k + 1] = ad @ s[:, k] + b0 @ u[:, k] + b1 @ u[:, k + 1]
    return s


def test_linear_recursion_against_the_loop():
    """Real (positive and negative) eigenvalues and a complex pair, mixed by a similarity."""
    rng = np.random.default_rng(3)
    r, phi = 0.93, 0.4
    core = np.zeros((5, 5))
    core[:2, :2] = r * np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    core[2, 2], core[3, 3], core[4, 4] = 0.5, -0.3, 0.8
    t = np.eye(5) + 0.3 * rng.normal(size=(5, 5))
    ad = t @ core @ np.linalg.inv(t)
    b0, b1 = rng.normal(size=(5, 2)), rng.normal(size=(5, 2))
    u = rng.normal(size=(2, 60))
    out = linear_recursion(ad, b0, b1, u)
    assert out.shape == (5, 60) and np.isrealobj(out)
    np.testing.assert_allclose(out, _recursion_loop(ad, b0, b1, u), rtol=1e-9, atol=1e-11)


def test_linear_recursion_quarter_turn():
    """The rotation by 90 degrees: eigenvalues exactly +-i (an undamped oscillator sampled at a
    quarter of its period). With ``B0 = 0``, ``B1 = e1`` and one unit pulse at step 1 the state
    is ``e1`` at step 1, then turns by 90 degrees a step: e2, -e1, -e2 (hand-traced).
    """
    ad = np.array([[0.0, -1.0], [1.0, 0.0]])
    u = np.array([[0.0, 1.0, 0.0, 0.0, 0.0]])
    out = linear_recursion(ad, np.zeros((2, 1)), np.array([[1.0], [0.0]]), u)
    expected = np.array([[0.0, 1.0, 0.0, -1.0, 0.0], [0.0, 0.0, 1.0, 0.0, -1.0]])
    np.testing.assert_allclose(out, expected, atol=1e-14)


def test_linear_recursion_defective_is_none():
    """A Jordan block has one eigenvector: not diagonalizable, the caller must fall back."""
    u = np.ones((1, 5))
    assert linear_recursion(np.array([[0.5, 1.0], [0.0, 0.5]]), np.ones((2, 1)),
                            np.ones((2, 1)), u) is None


# ---------------------------------------------------------------------------------------------
# flutter summary: hand-made branches in place of the aeroelastic system
# ---------------------------------------------------------------------------------------------

MF = 2.02  # the stand-in search's flutter Mach number
OMEGA = np.array([10.0, 20.0, 0.6])  # in-vacuo frequencies of the stand-in [rad/s]


def _branches(mach):
    """Eigenvalues (G, 1, 3) of three hand-made branches.

    Branch 0: ``-0.5 + 10i`` (g = -0.1); branch 1: ``0.4 (M - M_F) + i (20 - 2 (M - 1))``,
    crossing at M_F with frequency 17.96 rad/s; branch 2: ``-0.1 + 0.5i`` (g = -0.4, a
    frequency below 1 rad/s) up to Mach 2.5, then the real root ``-0.1`` (no g).
    """
    m = np.asarray(mach, float)
    b0 = np.full(m.shape, -0.5 + 10.0j)
    b1 = 0.4 * (m - MF) + 1j * (20.0 - 2.0 * (m - 1.0))
    b2 = -0.1 + 1j * np.where(m < 2.5, 0.5, 0.0)
    return np.stack([b0, b1, b2], axis=-1)[:, None, :]


def _result(status, mach=MF, freq=17.96, modes=(0, 1)):
    found = status == FOUND
    return FlutterResult(
        mach=np.array([mach if found else math.nan]), frequency=np.array([freq if found else
                                                                          math.nan]),
        found=np.array([found]), kind=np.array([1 if found else 0]),
        modes=np.array([modes if found else (-1, -1)]), participation=np.ones((1, 3)),
        unstable_at_start=np.array([status == UNSTABLE_AT_START]), nfev=1, mach_limit=3.0,
        status=np.array([status]), mach_start=1.0)


@pytest.fixture
def stand_in(monkeypatch):
    """Replace the context, system, search and tracking of :func:`flutter_summary`.

    Returns a namespace whose ``result``, ``branches``, ``omega`` and ``batch`` a test may set,
    and which records the arguments the summary passed on.
    """
    st = SimpleNamespace(result=_result(FOUND), branches=_branches, omega=OMEGA, batch=1,
                         context_args=None, search_kw=None)
    options = {"flutter_mach_min": 1.0, "flutter_mach_max": 3.0, "flutter_mach_step": 0.25,
               "flutter_method": "auto"}

    def context(problem, x, params, *, options=None):
        st.context_args = (problem, x, params, options)
        return SimpleNamespace(batch=st.batch, options=options_all)

    options_all = dict(options)

    def system(ctx):
        return SimpleNamespace(omega=np.array([st.omega]), ctx=ctx)

    def search(sys, **kw):
        st.search_kw = kw
        return st.result

    monkeypatch.setattr(summary_mod, "analysis_context", context)
    monkeypatch.setattr(summary_mod, "flutter_system", system)
    monkeypatch.setattr(summary_mod, "find_flutter", search)
    monkeypatch.setattr(summary_mod, "track_modes", lambda sys, grid: st.branches(grid))
    return st


def _expected_damping(lam):
    """g = 2 Re p / |Im p| element by element, NaN for a real root (written out as a loop)."""
    g = np.empty(lam.shape)
    for idx, p in np.ndenumerate(lam):
        g[idx] = math.nan if p.imag == 0 else 2.0 * p.real / abs(p.imag)
    return g


def test_summary_of_hand_made_branches(stand_in):
    """Grid, eigenvalues, damping, frequencies and the critical branch, all derived by hand.

    Default grid: M_F = 2.02 found, so it ends at min(1.25 * 2.02, 3) = 2.525; whole steps
    of 0.05 from 1 below that (1.00 ... 2.50), then 2.525, with 2.02 inserted (it is 0.02 from
    the nearest point, far more than 1e-3 of the smallest spacing 0.025).
    Critical branch: at M_F branch 1 has |Im p| = 17.96, the search's frequency: it is the one.
    """
    s = flutter_summary("problem", {"T": 1.0}, {"p": 2.0}, {"o": 3})
    assert stand_in.context_args == ("problem", {"T": 1.0}, {"p": 2.0}, {"o": 3})
    assert stand_in.search_kw == {"mach_min": 1.0, "mach_max": 3.0, "mach_step": 0.25,
                                  "method": "auto"}
    grid = np.r_[np.linspace(1.0, 2.0, 21), MF, np.linspace(2.05, 2.5, 10), 2.525]
    np.testing.assert_allclose(s.mach, grid, rtol=0, atol=1e-12)
    assert s.mach[21] == MF and s.flutter_index == 21
    lam = _branches(grid)[:, 0, :]
    np.testing.assert_allclose(s.eigenvalues, lam, atol=1e-12)
    expected_g = _expected_damping(lam)
    np.testing.assert_allclose(s.damping, expected_g, rtol=1e-12, atol=1e-15)
    # spot values: branch 0 is -0.1, branch 2 is -0.4 below Mach 2.5 and NaN from there
    assert np.allclose(s.damping[:, 0], -0.1) and s.damping[0, 2] == pytest.approx(-0.4)
    assert np.isnan(s.damping[-1, 2]) and np.isnan(s.damping[-2, 2])
    np.testing.assert_allclose(s.frequency, np.abs(lam.imag), atol=1e-12)
    np.testing.assert_array_equal(s.natural_frequency, OMEGA)
    assert s.natural_frequency.dtype == np.float64
    assert s.critical_mode == 1 and s.search_range == (1.0, 3.0)
    assert s.found and s.flutter_mach == MF and s.flutter_frequency == 17.96
    assert s.coalescing_modes == (0, 1) and s.n_modes == 3


def test_summary_divergence_uses_the_lowest_natural_frequency(stand_in):
    """At zero flutter frequency the match is relative to min(omega): 0.02 * 10 = 0.2 rad/s.

    Branch 0 (|Im p| = 0.005, within 0.2 of 0; Re p = -0.001 at M_F) is the only match,
    although branch 1 has the smaller |Re p| (1e-4); a scale of 0 (the flutter frequency
    itself) would match none and pick branch 1.
    """
    def branches(mach):
        m = np.asarray(mach, float)
        b0 = 0.01 * (m - MF) - 0.001 + 0.005j
        b1 = np.full(m.shape, -0.0001 + 19.0j)
        return np.stack([b0, b1], axis=-1)[:, None, :]

    stand_in.branches = branches
    stand_in.omega = np.array([10.0, 20.0])
    stand_in.result = _result(FOUND, freq=0.0)
    s = flutter_summary(None)
    assert s.critical_mode == 0
    assert format_flutter_table(s, SimpleNamespace(name="p", title="t")).splitlines()[-1] \
        .startswith("DIVERGENCE at Mach M_F = 2.020000, frequency 0 Hz (0 rad/s)")


def test_summary_not_found_grid_and_batch_check(stand_in):
    """No flutter: the grid runs from 1 to the search's end 3 in steps of 0.05 (41 points)."""
    stand_in.result = _result(STABLE_TO_LIMIT)
    s = flutter_summary(None)
    np.testing.assert_allclose(s.mach, np.linspace(1.0, 3.0, 41), rtol=0, atol=1e-12)
    assert s.critical_mode == -1 and s.flutter_index == -1 and not s.found
    assert math.isnan(s.flutter_mach) and math.isnan(s.flutter_frequency)
    assert s.coalescing_modes == ()
    stand_in.batch = 2
    with pytest.raises(DomainError) as info:
        flutter_summary(None)
    assert str(info.value) == "flutter_summary analyses one design; x and params describe 2"
    assert info.value.quantity == "x"


def test_summary_grid_capped_at_the_search_end(stand_in):
    """M_F = 2.9: 1.25 M_F = 3.625 is past the end 3, so the grid ends at 3 with 2.9 moved on."""
    stand_in.result = _result(FOUND, mach=2.9, freq=18.2)
    s = flutter_summary(None)
    grid = np.linspace(1.0, 3.0, 41)
    np.testing.assert_allclose(s.mach, grid, rtol=0, atol=1e-12)
    assert s.mach[38] == 2.9 and s.flutter_index == 38  # 1 + 38 * 0.05 is 2.9 to 1e-15


def test_given_grid_of_integers_gets_the_exact_flutter_point(stand_in):
    """A grid of ints is made float before M_F = 2.02 is inserted (not truncated to 2)."""
    s = flutter_summary(None, mach=[12, 2, 5, 8])
    np.testing.assert_array_equal(s.mach, [2.0, MF, 5.0, 8.0, 12.0])
    assert s.mach.dtype == np.float64 and s.flutter_index == 1
    # a grid that does not reach M_F is used as given
    np.testing.assert_array_equal(flutter_summary(None, mach=[3.0, 2.5]).mach, [2.5, 3.0])


@pytest.mark.parametrize("mach", [[3.0], [2.0, 2.0], [1.0, math.inf], [1.0, math.nan],
                                  [-1.0, 2.0], [0.0, 2.0]])
def test_given_grid_rejected(mach):
    """Fewer than two distinct points, a non-finite or a non-positive one: DomainError('mach')."""
    with pytest.raises(DomainError, match="^mach must hold at least two distinct finite "
                                          "positive Mach numbers$") as info:
        _given_grid(mach, math.nan)
    assert info.value.quantity == "mach"


def test_given_grid_not_numbers():
    """Text that is no number: DomainError naming ``mach``, the cause chained."""
    with pytest.raises(DomainError, match="^mach must be an array of Mach numbers: ") as info:
        _given_grid(["fast", "faster"], math.nan)
    assert info.value.quantity == "mach" and isinstance(info.value.__cause__, ValueError)


def test_with_point():
    """A point within 1e-3 of the smallest spacing replaces the grid point, else it is inserted."""
    grid = np.array([1.0, 2.0, 3.0])
    np.testing.assert_array_equal(_with_point(grid, 2.0005), [1.0, 2.0005, 3.0])
    np.testing.assert_array_equal(_with_point(grid, 2.0011), [1.0, 2.0, 2.0011, 3.0])
    np.testing.assert_array_equal(_with_point(grid, 2.5), [1.0, 2.0, 2.5, 3.0])
    assert _with_point(grid, math.nan) is grid
    np.testing.assert_array_equal(grid, [1.0, 2.0, 3.0])  # the input is not changed
    # two points: the spacing is their distance, 0.1, so the tolerance is 1e-4 and a point
    # 5e-4 away is inserted (a spacing taken as 1 would move the grid point onto it)
    np.testing.assert_array_equal(_with_point(np.array([1.0, 1.1]), 1.0005), [1.0, 1.0005, 1.1])
    np.testing.assert_array_equal(_with_point(np.array([1.0, 1.1]), 1.00005), [1.00005, 1.1])
    # one point (a search range of zero width): no spacing; the tolerance is 1e-3
    np.testing.assert_array_equal(_with_point(np.array([2.0]), 2.5), [2.0, 2.5])
    np.testing.assert_array_equal(_with_point(np.array([2.0]), 2.0005), [2.0005])
    # the edge counts as close: 0.001 from 0 is exactly 1e-3 of the spacing 1
    np.testing.assert_array_equal(_with_point(np.array([0.0, 1.0]), 0.001), [0.001, 1.0])


def test_critical_branch_rule():
    """Among branches within 2 % of the flutter frequency, the one of smallest |Re p|.

    Hand cases at flutter frequency 10 (tolerance 0.2): branches at 10 and 10.1 match, the one
    at 30 (smallest |Re p| of all) does not; with no match at all every branch is a candidate.
    """
    omega = np.array([1.0, 2.0, 3.0])
    lam = np.array([-0.3 + 10.0j, 0.01 + 10.1j, -0.001 + 30.0j])
    assert _critical_branch(lam, 10.0, omega) == 1
    assert _critical_branch(np.array([-0.3 + 5.0j, -0.05 + 7.0j, -0.2 + 9.0j]), 100.0, omega) == 1
    # the edge of the match: 2 % relative
    edge = np.array([-0.5 + 10.0 * (1 + 0.99 * FREQUENCY_MATCH) * 1j, -0.01 + 5.0j])
    assert _critical_branch(edge, 10.0, omega) == 0
    out = np.array([-0.5 + 10.0 * (1 + 1.01 * FREQUENCY_MATCH) * 1j, -0.01 + 5.0j])
    assert _critical_branch(out, 10.0, omega) == 1
    # "within" 2 % includes its edge: at flutter frequency 50 the tolerance is 0.02 * 50 = 1
    # exactly (in binary too), and |Im p| = 51 is that far
    assert FREQUENCY_MATCH * 50.0 == 1.0
    assert _critical_branch(np.array([-0.5 + 51.0j, -0.01 + 5.0j]), 50.0, omega) == 0
    # divergence (flutter frequency 0): the match is relative to the lowest natural frequency,
    # 0.02 * 1 = 0.02 here, so |Im p| = 0.01 matches and |Im p| = 0.03 does not
    div = np.array([-0.2 + 0.01j, -0.1 + 0.03j, -0.001 + 2.0j])
    assert _critical_branch(div, 0.0, omega) == 0


# ---------------------------------------------------------------------------------------------
# FlutterSummary: properties, frame and dict of a hand-made summary
# ---------------------------------------------------------------------------------------------


def _summary(status=FOUND, mach=None, lam=None, critical=1, modes=(0, 1), freq_f=None,
             damping=None, flutter_mach=2.0):
    """A summary of two modes of 3 Hz and 5 Hz on a hand-made grid."""
    mach = np.array([1.0, 1.5, 2.0, 2.6, 3.0, 3.5, 3.55]) if mach is None else np.asarray(mach)
    if lam is None:
        lam = np.stack([np.full(mach.shape, -0.2 + 18.0j), 0.3 * (mach - 2.0) + 30.0j], axis=1)
    g = _expected_damping(lam) if damping is None else np.asarray(damping, float)
    mf = flutter_mach if status == FOUND else math.nan
    ff = 30.0 if freq_f is None else freq_f
    res = FlutterResult(np.array([mf]), np.array([ff if status == FOUND else math.nan]),
                        np.array([status == FOUND]), np.array([1]), np.array([modes]),
                        np.ones((1, 2)), np.array([status == UNSTABLE_AT_START]), 1, 3.55,
                        np.array([status]), 1.0)
    return FlutterSummary(mach, lam, g, np.abs(lam.imag), np.array([3.0, 5.0]) * TAU, res,
                          critical if status == FOUND else -1, (1.0, 3.55))


def test_summary_properties_follow_the_status():
    """``found`` / ``unstable_at_start`` read the status; the flutter numbers only when found."""
    s = _summary()
    assert s.found and not s.unstable_at_start and s.flutter_mach == 2.0
    assert s.flutter_frequency == 30.0 and s.flutter_index == 2 and s.n_modes == 2
    u = _summary(UNSTABLE_AT_START)
    assert u.unstable_at_start and not u.found and u.flutter_index == -1
    assert _summary(modes=(-1, 1)).coalescing_modes == (1,)  # a missing mode is left out


def test_to_frame_long_form():
    """One row per (mode, Mach), mode-major, Hz = (rad/s) / 2 pi."""
    s = _summary()
    f = s.to_frame()
    assert list(f.columns) == ["mode", "mach", "damping_g", "frequency_hz", "frequency_rad_s",
                               "real", "imag"]
    assert f["mode"].tolist() == [0] * 7 + [1] * 7
    np.testing.assert_array_equal(f["mach"], np.r_[s.mach, s.mach])
    np.testing.assert_allclose(f["frequency_hz"], np.r_[[18.0 / TAU] * 7, [30.0 / TAU] * 7])
    np.testing.assert_allclose(f["frequency_rad_s"], np.r_[[18.0] * 7, [30.0] * 7])
    np.testing.assert_allclose(f["real"], np.r_[[-0.2] * 7, 0.3 * (s.mach - 2.0)], atol=1e-15)
    np.testing.assert_allclose(f["imag"], np.r_[[18.0] * 7, [30.0] * 7])
    np.testing.assert_allclose(f["damping_g"], np.r_[[-0.4 / 18.0] * 7,
                                                     0.6 * (s.mach - 2.0) / 30.0], atol=1e-15)


def test_to_dict_keys_and_values():
    """Every documented key, the frequencies in rad/s and Hz, NaN as None; survives JSON."""
    lam = np.array([[-0.2 + 18.0j, 0.1 + 0.0j], [-0.1 + 18.0j, 0.2 + 30.0j]])
    s = _summary(mach=[1.5, 2.0], lam=lam)
    d = json.loads(json.dumps(s.to_dict(), allow_nan=False))
    assert set(d) == {"found", "flutter_mach", "flutter_frequency_rad_s", "flutter_frequency_hz",
                      "critical_mode", "coalescing_modes", "search_range", "mach", "modes"}
    assert d["found"] is True and d["flutter_mach"] == 2.0 and d["critical_mode"] == 1
    assert d["flutter_frequency_rad_s"] == 30.0
    assert d["flutter_frequency_hz"] == pytest.approx(30.0 / TAU, rel=1e-15)
    assert d["coalescing_modes"] == [0, 1] and d["search_range"] == [1.0, 3.55]
    assert d["mach"] == [1.5, 2.0]
    m1 = d["modes"][1]
    assert set(m1) == {"mode", "natural_frequency_rad_s", "natural_frequency_hz", "damping_g",
                       "frequency_hz", "frequency_rad_s", "real", "imag"}
    assert m1["mode"] == 1
    assert m1["natural_frequency_rad_s"] == pytest.approx(5.0 * TAU, rel=1e-15)
    assert m1["natural_frequency_hz"] == pytest.approx(5.0, rel=1e-15)
    assert m1["damping_g"][0] is None and m1["damping_g"][1] == pytest.approx(0.4 / 30.0)
    assert m1["frequency_rad_s"] == [0.0, 30.0]
    assert m1["frequency_hz"] == pytest.approx([0.0, 30.0 / TAU], rel=1e-15)
    assert m1["real"] == [0.1, 0.2] and m1["imag"] == [0.0, 30.0]
    nf = _summary(STABLE_TO_LIMIT).to_dict()
    assert nf["flutter_frequency_rad_s"] is None and nf["flutter_frequency_hz"] is None
    assert nf["coalescing_modes"] == [] and nf["critical_mode"] == -1


# ---------------------------------------------------------------------------------------------
# the text table
# ---------------------------------------------------------------------------------------------

PROBLEM = SimpleNamespace(name="wing", title="a test wing")


def _blocks(text):
    """The rows (list of split lines) of each mode block, keyed by the 1-based mode number."""
    out, mode = {}, None
    for line in text.splitlines():
        if line.startswith("MODE "):
            mode = int(line.split()[1])
            out[mode] = []
        elif mode is not None and line and not line.lstrip().startswith("MACH"):
            out[mode].append(line)
        elif not line:
            mode = None
    return out


def test_table_rows_every_step_the_end_and_the_flutter_point():
    """Rows nearest 1, 1.5, ..., 3.5 and the last: here every row of the grid (hand-derived).

    Grid 1, 1.5, 2, 2.6, 3, 3.5, 3.55 and step 0.5: targets 1, 1.5, 2, 2.5 (-> 2.6), 3, 3.5
    and the last 3.55. A span measured from the second point would stop at 3.0 and drop 3.5.
    """
    s = _summary()
    text = format_flutter_table(s, PROBLEM)
    lines = text.splitlines()
    assert lines[0] == "wing: flutter summary, V-g and V-f by mode (a test wing)"
    assert lines[1].startswith("2 modes; damping g = 2 Re(p) / |Im(p)|")
    blocks = _blocks(text)
    assert sorted(blocks) == [1, 2]
    for rows in blocks.values():
        assert [float(r.split()[0]) for r in rows] == [1.0, 1.5, 2.0, 2.6, 3.0, 3.5, 3.55]
    # the flutter row is flagged on the critical branch and marked M_F on the others
    assert blocks[2][2].endswith("  <- flutter") and blocks[1][2].endswith("  (M_F)")
    assert sum(r.endswith(("<- flutter", "(M_F)")) for rows in blocks.values() for r in rows) == 2
    # 3 Hz = 18.8496 rad/s
    assert "MODE 1   natural frequency 3.0000 Hz (18.8496 rad/s)" in lines


def test_table_rows_up_to_the_last_target():
    """Grid 1, 1.5, 2, 2.5, 2.6, 4 and step 0.5: the target 3.0 picks 2.6, 3.5 and 4 pick 4.

    A span to the second-to-last point (1.6) would stop the targets at 2.5 and drop 2.6.
    Step 1.0 on the same grid: targets 1, 2, 3 (-> 2.6), 4: rows 1, 2, 2.6, 4.
    """
    mach = np.array([1.0, 1.5, 2.0, 2.5, 2.6, 4.0])
    s = _summary(STABLE_TO_LIMIT, mach=mach)
    rows = _blocks(format_flutter_table(s, PROBLEM))[1]
    assert [float(r.split()[0]) for r in rows] == [1.0, 1.5, 2.0, 2.5, 2.6, 4.0]
    rows = _blocks(format_flutter_table(s, PROBLEM, row_step=1.0))[1]
    assert [float(r.split()[0]) for r in rows] == [1.0, 2.0, 2.6, 4.0]
    # a step wider than the grid: the first and the last row
    rows = _blocks(format_flutter_table(s, PROBLEM, row_step=10.0))[1]
    assert [float(r.split()[0]) for r in rows] == [1.0, 4.0]


def test_table_row_values_and_damping_format():
    """A row: Mach, g to 5 places (a -1e-12 residual as 0, NaN as nan), Hz, rad/s, Re, Im."""
    lam = np.array([[-1e-12 + 30.0j, 0.25 + 0.0j], [0.5 + 30.0j, 0.25 + 0.0j]])
    g = np.array([[-1e-12 / 15.0, math.nan], [1.0 / 30.0, math.nan]])
    s = _summary(STABLE_TO_LIMIT, mach=[1.0, 3.55], lam=lam, damping=g)
    blocks = _blocks(format_flutter_table(s, PROBLEM))
    first = blocks[1][0].split()
    assert first[0] == "1.0000" and first[1] == "0.00000"  # not "-0.00000"
    assert float(first[2]) == pytest.approx(30.0 / TAU, abs=5e-5) and first[3] == "30.0000"
    assert float(first[4]) == pytest.approx(-1e-12) and float(first[5]) == 30.0
    assert blocks[1][1].split()[1] == "0.03333"
    assert blocks[2][0].split()[1] == "nan" == f"{math.nan:.5f}"  # Python's own spelling


def test_table_header_uses_the_defined_symbol():
    """The damping column is headed with the symbol the preamble defines (``g``), aligned."""
    text = format_flutter_table(_summary(), PROBLEM)
    lines = text.splitlines()
    symbol = re.search(r"damping (\w) = 2 Re\(p\)", lines[1]).group(1)
    header = next(ln for ln in lines if ln.lstrip().startswith("MACH"))
    assert f"DAMPING {symbol}" in header
    row = _blocks(text)[1][0]
    # right-aligned columns: each header field ends where its data field ends
    ends_h = [m.end() for m in re.finditer(r"MACH|DAMPING \w|FREQ \[Hz\]|FREQ \[rad/s\]|"
                                           r"REAL p|IMAG p", header)]
    ends_r = [m.end() for m in re.finditer(r"\S+", row)][:6]
    assert ends_h == ends_r


def test_table_verdicts():
    """Flutter (mode numbers 1-based), unstable at the start (the mode of largest Re p at the
    first Mach number), and the coalescing pair "n/a" when the search gave none."""
    s = _summary()
    last = format_flutter_table(s, PROBLEM).splitlines()[-1]
    assert last == (f"FLUTTER at Mach M_F = 2.000000, frequency {30.0 / TAU:.6g} Hz (30 rad/s); "
                    "critical mode 2; coalescing modes 1 and 2")
    assert format_flutter_table(_summary(modes=(-1, -1)), PROBLEM).splitlines()[-1].endswith(
        "coalescing modes n/a")
    # unstable at start: at Mach 1 mode 2 has the largest Re p (0.2), at the next Mach mode 1
    lam = np.array([[0.1 + 18.0j, 0.2 + 30.0j], [0.5 + 18.0j, 0.2 + 30.0j]])
    u = _summary(UNSTABLE_AT_START, mach=[1.0, 1.5], lam=lam)
    assert format_flutter_table(u, PROBLEM).splitlines()[-1] == (
        "NO FLUTTER CROSSING FOUND: the system is already unstable at the start of the search, "
        f"Mach 1 (mode 2, g = {0.4 / 30.0:.5f}); search range Mach 1 to 3.55")
    assert format_flutter_table(_summary(STABLE_TO_LIMIT), PROBLEM).splitlines()[-1] == (
        "NO FLUTTER FOUND: every mode stays stable over the search range Mach 1 to 3.55")


@pytest.mark.parametrize("step", [-0.5, 0.0, math.inf, math.nan])
def test_table_row_step_checked(step):
    """A row step that is not a positive finite number: DomainError naming ``row_step``."""
    with pytest.raises(DomainError, match=r"^row_step must be a positive number, found ") as info:
        format_flutter_table(_summary(), PROBLEM, row_step=step)
    assert info.value.quantity == "row_step" and str(step) in str(info.value)


# ---------------------------------------------------------------------------------------------
# the V-g and V-f pictures
# ---------------------------------------------------------------------------------------------


@pytest.fixture
def drawn(monkeypatch):
    """Call ``plot_vg`` and return its figures by file name instead of writing PNGs."""
    def run(summary, **kw):
        figs = {}
        monkeypatch.setattr(plots_mod, "_save_atomic",
                            lambda fig, path: figs.__setitem__(path.name, fig))
        with warnings.catch_warnings():
            # matplotlib warns (UserWarning) e.g. of grid(False, ...) given line properties
            warnings.simplefilter("error", UserWarning)
            paths = plot_vg(summary, kw.pop("directory"), **kw)
        assert [p.name for p in paths] == ["vg.png", "vf.png"] == list(figs)
        return figs

    return run


def _labelled(ax):
    return {ln.get_label(): ln for ln in ax.get_lines() if not ln.get_label().startswith("_")}


def test_plots_of_a_flutter_point(drawn, tmp_path):
    """Labels 1-based with f0 in Hz, curves of the summary, the flutter marker and its line."""
    s = _summary()
    figs = drawn(s, directory=tmp_path / "new", title="wing")
    assert (tmp_path / "new").is_dir()
    vg, vf = figs["vg.png"].axes[0], figs["vf.png"].axes[0]
    assert vg.get_title() == "wing: V-g: damping of each mode against Mach number"
    assert vf.get_title() == "wing: V-f: frequency of each mode against Mach number"
    assert vg.get_xlabel() == vf.get_xlabel() == "Mach number M [-]"
    assert vg.get_ylabel().startswith("damping g") and vf.get_ylabel().endswith("[Hz]")
    for ax, values in ((vg, s.damping), (vf, s.frequency / TAU)):
        lines = _labelled(ax)
        assert set(lines) == {"mode 1 (f0 = 3.000 Hz)", "mode 2 (f0 = 5.000 Hz)",
                              "flutter, mode 2"}
        assert [t.get_text() for t in ax.get_legend().get_texts()] == [
            "mode 1 (f0 = 3.000 Hz)", "mode 2 (f0 = 5.000 Hz)", "flutter, mode 2"]
        for j in (0, 1):
            line = lines[f"mode {j + 1} (f0 = {3.0 + 2 * j:.3f} Hz)"]
            np.testing.assert_array_equal(line.get_xdata(), s.mach)
            np.testing.assert_allclose(line.get_ydata(), values[:, j])
        marker = lines["flutter, mode 2"]
        assert list(marker.get_xdata()) == [2.0] and list(marker.get_ydata()) == [values[2, 1]]
        verticals = [ln for ln in ax.get_lines() if list(ln.get_xdata()) == [2.0, 2.0]]
        assert len(verticals) == 1 and verticals[0].get_linestyle() == ":"
        assert ax.get_xlim() == (1.0, 3.55)
        assert ax.xaxis.get_gridlines()[0].get_visible()
        (note,) = [t for t in ax.texts]
        assert note.get_text() == f"flutter: M_F = 2\nf_F = {30.0 / TAU:.4g} Hz (30 rad/s)"
        assert note.xy == (2.0, values[2, 1])
    # the g = 0 line on the V-g picture only
    zero = [ln for ln in vg.get_lines() if list(ln.get_ydata()) == [0.0, 0.0]]
    assert len(zero) == 1
    assert not [ln for ln in vf.get_lines() if list(ln.get_ydata()) == [0.0, 0.0]]


def test_plots_without_title_and_g_window(drawn, tmp_path):
    """No title: no prefix; the g axis spans [min(g, 0), max(g, 0)] clipped to [-1, 1], 5 % pad.

    Hand values: g in [-0.4/18, 0.6 * 1.55 / 30] = [-0.0222, 0.031] -> window
    [-0.0222 - p, 0.031 + p] with p = 0.05 * 0.0532.
    """
    s = _summary()
    vg = drawn(s, directory=tmp_path)["vg.png"].axes[0]
    assert vg.get_title() == "V-g: damping of each mode against Mach number"
    lo, hi = -0.4 / 18.0, 0.6 * 1.55 / 30.0
    pad = 0.05 * (hi - lo)
    np.testing.assert_allclose(vg.get_ylim(), (lo - pad, hi + pad), rtol=1e-12)


@pytest.mark.parametrize(("g", "window"), [
    ([[0.1, 0.3], [0.2, math.nan]], (0.0 - 0.015, 0.3 + 0.015)),  # all positive: from 0
    ([[-3.0, 0.5], [2.5, 0.0]], (-1.1, 1.1)),  # clipped to [-1, 1], pad 0.05 * 2
    ([[0.0, 0.0], [0.0, 0.0]], (-0.05, 0.05)),  # no spread: a pad of 0.05
])
def test_plots_g_window_cases(drawn, tmp_path, g, window):
    """The g window in the three hand cases: positive only, beyond +-1, all zero."""
    lam = np.array([[0.1 + 18.0j, 0.2 + 30.0j], [0.5 + 18.0j, 0.2 + 30.0j]])
    s = _summary(STABLE_TO_LIMIT, mach=[1.0, 3.55], lam=lam, damping=g)
    vg = drawn(s, directory=tmp_path)["vg.png"].axes[0]
    np.testing.assert_allclose(vg.get_ylim(), window, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize(("status", "text"), [
    (STABLE_TO_LIMIT, "no flutter found for Mach 1 to 3.55"),
    (UNSTABLE_AT_START, "already unstable at Mach 1, the start of the search (range 1 to 3.55)"),
])
def test_plots_without_a_flutter_point_say_why(drawn, tmp_path, status, text):
    """The note names the outcome and sits inside the axes (axes coordinates, lower left)."""
    figs = drawn(_summary(status), directory=tmp_path)
    for fig in figs.values():
        ax = fig.axes[0]
        assert "flutter, mode 2" not in _labelled(ax)
        (note,) = ax.texts
        assert note.get_text() == text
        fig.canvas.draw()
        box, frame = note.get_window_extent(), ax.get_window_extent()
        assert frame.x0 <= box.x0 < box.x1 <= frame.x1 and frame.y0 <= box.y0 < box.y1 <= frame.y1


def test_plots_flutter_note_stays_inside_at_the_end_of_the_grid(drawn, tmp_path):
    """A flutter point near the end of the grid (M_F just below ``flutter_mach_max``, where the
    default grid stops) keeps its note inside the axes: the note runs to the left of the point.

    A note anchored at its left edge would run past the right edge of the axes there.
    """
    s = _summary(flutter_mach=3.5, freq_f=1234.5678)
    figs = drawn(s, directory=tmp_path)
    for fig in figs.values():
        ax = fig.axes[0]
        (note,) = ax.texts
        assert note.xy[0] == 3.5
        fig.canvas.draw()
        box, frame = note.get_window_extent(), ax.get_window_extent()
        assert frame.x0 <= box.x0 < box.x1 <= frame.x1


def _png_size(path):
    """Width and height of a PNG from its IHDR chunk (bytes 16-24, big-endian)."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_plot_files_do_not_depend_on_the_users_matplotlib_settings(tmp_path):
    """``vg.png`` is a PNG of the same size whatever the user's ``savefig`` settings say.

    The reference is the same call under matplotlib's defaults; a save that left the format or
    the resolution to the rc settings would write an SVG into ``vg.png``, or a picture of
    another size, for a user whose ``matplotlibrc`` asks for those.
    """
    import matplotlib

    s = _summary()
    with matplotlib.rc_context(rc=matplotlib.rcParamsDefault):
        ref = [_png_size(p) for p in plot_vg(s, tmp_path / "ref")]
    with matplotlib.rc_context({"savefig.format": "svg", "savefig.dpi": 20, "figure.dpi": 20}):
        got = [_png_size(p) for p in plot_vg(s, tmp_path / "user")]
    assert got == ref


def test_plots_of_a_flutter_point_on_the_first_branch(drawn, tmp_path):
    """Critical mode 0 (branch 1) is marked too, with a visible marker at (M_F, g_F)."""
    s = _summary(critical=0)
    for fig in drawn(s, directory=tmp_path).values():
        marker = _labelled(fig.axes[0])["flutter, mode 1"]
        assert marker.get_marker() not in (None, "", " ", "None", "none")
        assert list(marker.get_xdata()) == [2.0]


def test_plots_without_matplotlib(monkeypatch, tmp_path):
    """Without matplotlib the error names the extra to install, ``plot`` of pyproject.toml."""
    import sys

    from fuzzywing.exceptions import FuzzyWingError

    monkeypatch.setitem(sys.modules, "matplotlib.backends.backend_agg", None)  # ImportError
    with pytest.raises(FuzzyWingError) as info:
        plot_vg(_summary(), tmp_path)
    assert str(info.value) == "flutter plots need matplotlib (pip install 'fuzzywing[plot]')"
    assert isinstance(info.value.__cause__, ImportError)
    assert not any(tmp_path.iterdir())
