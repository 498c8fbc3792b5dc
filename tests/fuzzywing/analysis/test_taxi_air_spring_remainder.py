"""The air spring's remainder of one step, rho = R(s_rest + w rho), against a bracketing root
finder on the polytropic law written out."""

from __future__ import annotations

import pytest
from scipy.optimize import brentq

from fuzzywing.analysis.taxiing.stepwise_loops import _remainder_solve

# a strut of static force F_s = 30 kN, gas column L0 = 0.1 m and exponent n = 1.3; its
# linearised stiffness k = n F_s / L0 (Milwitzky and Cook, NACA Report 1154, 1953)
FS, L0, N = 3.0e4, 0.1, 1.3
K = N * FS / L0


def _remainder(s):
    """R(s) = g(s) - k s with g(s) = F_s ((L0 / (L0 - s))^n - 1) [N]."""
    return FS * ((L0 / (L0 - s)) ** N - 1.0) - K * s


@pytest.mark.parametrize("s_rest,w,guess", [
    (0.05, -1e-6, 0.0),
    (-0.05, -1e-6, 0.0),      # extension: the remainder is negative
    (0.099, -1e-6, -1e5),     # a guess beyond rho_min = (L0 - s_rest) / w = -1,000 N
    (0.08, -1e-7, 5e5),       # a guess far right of the root
])
def test_remainder_is_the_root_of_its_equation(s_rest, w, guess):
    # f(rho) = rho - R(s_rest + w rho) increases and the stroke must stay below L0, that is
    # rho > (L0 - s_rest) / w for w < 0: the root is bracketed there
    lo = (L0 - s_rest) / w * (1.0 - 1e-12)
    root = brentq(lambda r: r - _remainder(s_rest + w * r), lo, 1e7, xtol=1e-12, rtol=1e-15)
    got = _remainder_solve((FS, K, L0, N), s_rest, w, guess)
    assert got == pytest.approx(root, rel=1e-12)
    assert got > lo
