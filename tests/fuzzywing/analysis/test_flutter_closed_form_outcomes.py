"""Flutter search outcomes against closed forms: uncoupled modes whose damping and stiffness
are polynomials in M, so every crossing is known exactly.

Mode i of such a system has the characteristic factor ``s^2 + d_i(M) s + k_i(M)``: it flutters
(a pair on the imaginary axis, frequency ``sqrt(k_i)``) where ``d_i(M) = 0`` with ``k_i > 0``,
and diverges (a real root at 0) where ``k_i(M) = 0`` with ``d_i > 0``. The systems are batched
in small and odd sizes (one, two, three samples), which take different paths of the search,
with the outcomes mixed in one batch, a crossing in the last grid cell, and a divergence and a
flutter crossing inside one refined sub-cell (the halving on the count then decides)."""

from __future__ import annotations

import numpy as np
import pytest
from test_flutter import TypicalSection, system_of
from test_flutter_search import decoupled

from fuzzywing.analysis.flutter import (
    DIVERGENCE,
    FLUTTER,
    FOUND,
    NONE,
    STABLE_TO_LIMIT,
    UNSTABLE_AT_START,
    AeroelasticSystem,
    divergence_mach,
    find_flutter,
    flutter_mach_by_scan,
)
from fuzzywing.exceptions import DomainError

OMEGA = (10.0, 30.0)  # natural frequencies of the two modes [rad/s]


def _sample(flutter_at=None, diverge_at=None, stable_from_start=True):
    """Damping polynomial (2, 2) and diagonal stiffness coupling (2, 2) of one sample.

    Mode 0: ``d_0 = 0.5 (flutter_at - M)``, so it flutters at ``flutter_at`` with the frequency
    ``OMEGA[0]`` (``d_0 = 0`` there); or ``d_0 = 0.4 + 0.01 M`` (always stable), or, with
    ``stable_from_start=False``, ``d_0 = 0.4 - 0.8 M`` (unstable from M = 0.5 on). Mode 1:
    ``d_1 = 0.5`` and ``k_1 = OMEGA[1]^2 - c M`` with ``c = OMEGA[1]^2 / diverge_at``, so it
    diverges at ``diverge_at`` (``k_1 = 0``); ``c = 0`` without it. The helper
    :func:`test_flutter_search.decoupled` makes the stiffness ``k_i(M) = omega_i^2 + M C_ii``.
    """
    if flutter_at is not None:
        d0 = [0.5 * flutter_at, -0.5]
    elif stable_from_start:
        d0 = [0.4, 0.01]
    else:
        d0 = [0.4, -0.8]
    c = 0.0 if diverge_at is None else OMEGA[1] ** 2 / diverge_at
    return [d0, [0.5, 0.0]], np.diag([0.0, -c])


def _batch(*samples):
    poly = np.array([p for p, _ in samples])
    coupling = np.array([c for _, c in samples])
    return decoupled(np.tile(OMEGA, (len(samples), 1)), poly, coupling)


FLUTTER_AT, DIVERGE_AT = 3.3, 7.3


@pytest.mark.parametrize("method", ["hurwitz", "eig"])
@pytest.mark.parametrize("order", [(0, 1, 2), (0, 2), (2, 0), (0,), (2,), (1,)])
def test_mixed_outcomes_in_batches_of_any_size(method, order):
    # sample 0 flutters at 3.3 (frequency omega_0 = 10), sample 1 is stable over the range,
    # sample 2 diverges at 7.3 (frequency 0): closed forms of _sample
    cases = [_sample(flutter_at=FLUTTER_AT), _sample(), _sample(diverge_at=DIVERGE_AT)]
    mach = [FLUTTER_AT, np.nan, DIVERGE_AT]
    status = [FOUND, STABLE_TO_LIMIT, FOUND]
    kind = [FLUTTER, NONE, DIVERGENCE]
    frequency = [OMEGA[0], np.nan, 0.0]
    mode = [0, None, 1]  # the mode that loses stability: its participation is 1, the other 0
    res = find_flutter(_batch(*(cases[i] for i in order)), method=method)
    for j, i in enumerate(order):
        assert res.status[j] == status[i]
        assert res.kind[j] == kind[i]
        assert res.found[j] == (status[i] == FOUND)
        np.testing.assert_allclose(res.mach[j], mach[i], rtol=1e-8)
        np.testing.assert_allclose(res.frequency[j], frequency[i], rtol=1e-8, atol=1e-8)
        if mode[i] is None:
            assert np.all(np.isnan(res.participation[j])) and np.all(res.modes[j] == -1)
        else:
            # participation is |q_i| normalized to a largest entry of 1 (FlutterResult); the
            # null vector of the uncoupled system at the crossing is the unit vector of the mode
            np.testing.assert_allclose(res.participation[j], np.eye(2)[mode[i]], atol=1e-6)
            np.testing.assert_array_equal(res.modes[j], [0, 1])
    # the words of the outcome (describe_outcome: the kind at the Mach number, or why none)
    words = {FLUTTER_AT: f"flutter at Mach {FLUTTER_AT:.6g}",
             DIVERGE_AT: f"divergence at Mach {DIVERGE_AT:.6g}"}
    for j, i in enumerate(order):
        if status[i] == FOUND:
            assert res.message(j) == words[mach[i]]
        else:
            assert res.message(j) == "no loss of stability up to the search limit (Mach 30)"


@pytest.mark.parametrize("method", ["hurwitz", "eig"])
@pytest.mark.parametrize("size", [1, 2, 3])
def test_a_crossing_in_the_last_grid_cell(method, size):
    # the default grid's last cell is [29.75, 30]; flutter at 29.9 (closed form)
    res = find_flutter(_batch(*[_sample(flutter_at=29.9)] * size), method=method)
    assert np.all(res.status == FOUND) and np.all(res.kind == FLUTTER)
    np.testing.assert_allclose(res.mach, 29.9, rtol=1e-8)
    np.testing.assert_allclose(res.frequency, OMEGA[0], rtol=1e-8)


# divergence first, flutter just after it, both inside the first refined sub-cell
# [2, 2 + 0.25 / 8] of the cell [2, 2.25] (the hump guard splits a cell into 8): the count at
# the sub-cell's upper end is 3, so the bracket is halved on the count until it holds the
# divergence alone. (2.004, 2.01): the first midpoint 2.015625 is unstable; (2.02, 2.025): it
# is stable.
@pytest.mark.parametrize("diverge_at, flutter_at", [(2.004, 2.01), (2.02, 2.025)])
@pytest.mark.parametrize("method", ["hurwitz", "eig"])
@pytest.mark.parametrize("size", [1, 2, 3])
def test_a_divergence_just_before_a_flutter_crossing(diverge_at, flutter_at, method, size):
    one = _sample(flutter_at=flutter_at, diverge_at=diverge_at)
    system = _batch(*[one] * size)
    # the closed form holds: stable below the divergence, three unstable roots past both
    for m, unstable in ((diverge_at - 1e-4, 0), (0.5 * (diverge_at + flutter_at), 1),
                        (flutter_at + 1e-4, 3), (2.0 + 0.25 / 8, 3)):
        assert (np.linalg.eigvals(system.state_matrix(m)).real > 0).sum(axis=1)[0] == unstable
    res = find_flutter(system, method=method)
    assert np.all(res.status == FOUND) and np.all(res.kind == DIVERGENCE)
    np.testing.assert_allclose(res.mach, diverge_at, rtol=1e-8)
    np.testing.assert_array_equal(res.frequency, 0.0)


def test_divergence_mach_from_the_default_lower_end():
    # k_1 = 900 - c M vanishes at 1.6 and at 7.3 (closed form); the default range starts at 1
    system = _batch(_sample(diverge_at=1.6), _sample(diverge_at=7.3), _sample())
    np.testing.assert_allclose(divergence_mach(system), [1.6, 7.3, np.nan], rtol=1e-9)
    np.testing.assert_allclose(divergence_mach(system.take(np.array([0]))), [1.6], rtol=1e-9)
    res = find_flutter(system.take(np.array([0])))
    assert res.kind[0] == DIVERGENCE
    assert res.mach[0] == pytest.approx(1.6, rel=1e-8)


# A crossing exactly on a grid point (1 + 0.25 k) leaves the margin exactly 0 at one end of its
# bracket; the secant point is then that end, not inside, so Illinois took the midpoint, and
# its step from the initial x (that same midpoint) was 0: it stopped there, up to half a
# (sub-)cell away from the root (1.375 or 1.515625 for 1.5, 3.265625 or 3.125 for 3.25).
@pytest.mark.parametrize("what", ["divergence_mach", "divergence", "flutter"])
def test_a_crossing_exactly_on_a_grid_point(what):
    if what == "divergence_mach":  # k_1 = 900 - 600 M is exactly 0 at M = 1.5
        got = divergence_mach(_batch(_sample(diverge_at=1.5)))[0]
        expect = 1.5
    elif what == "divergence":
        got = find_flutter(_batch(_sample(diverge_at=1.5))).mach[0]
        expect = 1.5
    else:  # d_0 = 0.5 (3.25 - M) is exactly 0 at M = 3.25
        got = find_flutter(_batch(_sample(flutter_at=3.25))).mach[0]
        expect = 3.25
    assert got == pytest.approx(expect, rel=1e-8)


def test_flutter_mach_by_scan_closed_forms():
    # flutter at 3.3 and at 29.9, stable over the range, unstable from M = 0.5 on: the scan's
    # NaN for no unstable point and for an unstable first point (its docstring)
    system = _batch(_sample(flutter_at=FLUTTER_AT), _sample(flutter_at=29.9), _sample(),
                    _sample(stable_from_start=False))
    np.testing.assert_allclose(flutter_mach_by_scan(system), [FLUTTER_AT, 29.9, np.nan, np.nan],
                               rtol=1e-9)
    res = find_flutter(system)
    np.testing.assert_array_equal(res.status, [FOUND, FOUND, STABLE_TO_LIMIT, UNSTABLE_AT_START])


def test_structural_damping_ratio_checks_and_array_form():
    ts = TypicalSection(d=0.1, tau=0.04)
    modal = ts.modes(2)
    rho, a = np.array([0.2]), np.array([300.0])
    for bad in (-0.01, np.nan, np.array([-0.01]), np.array([np.inf])):
        with pytest.raises(DomainError, match="structural damping ratio must be finite"):
            AeroelasticSystem.from_model(ts, modal, rho, a, damping_ratio=bad)
    zeta = 0.03
    undamped = system_of(ts, zeta=0.0)
    for value in (zeta, np.array([zeta]), np.array(zeta)):
        damped = AeroelasticSystem.from_model(ts, modal, rho, a, gamma=1.4,
                                              damping_ratio=value)
        np.testing.assert_array_equal(damped.damping_ratio, [zeta])
        # D_s = diag(2 zeta omega_i) (the flutter package's model) is all that changes:
        # the lower right block of the state matrix is -D
        diff = undamped.state_matrix(4.0) - damped.state_matrix(4.0)
        expect = np.zeros((4, 4))
        expect[2:, 2:] = np.diag(2 * zeta * modal.omega[0])
        np.testing.assert_allclose(diff[0], expect, atol=1e-12 * np.abs(diff).max())
        assert find_flutter(damped).mach[0] == pytest.approx(
            find_flutter(system_of(ts, zeta=zeta)).mach[0], rel=1e-9)
