"""Reference models shared by the uncertainty tests, each with its closed-form answer."""

from __future__ import annotations

import numpy as np

from uncertainty import TriangularFuzzy

# Cantilever tip deflection w = P L^3 / (3 E I) (Euler-Bernoulli, e.g. Gere & Timoshenko,
# Mechanics of Materials, Table G-1, case 4). w decreases in E and increases in P, so the
# exact cut is [P_lo L^3 / (3 E_hi I), P_hi L^3 / (3 E_lo I)]:
#   alpha 0:   E in [190, 210] GPa, P in [0.9, 1.1] kN -> [1.428571e-3, 1.929825e-3] m
#   alpha 0.5: E in [195, 205] GPa, P in [0.95, 1.05] kN -> [1.544715e-3, 1.794872e-3] m
#   alpha 1:   1.666667e-3 m
CANTILEVER_EXACT = {
    0.0: (900.0 / (3 * 210e9 * 1e-6), 1100.0 / (3 * 190e9 * 1e-6)),
    0.5: (950.0 / (3 * 205e9 * 1e-6), 1050.0 / (3 * 195e9 * 1e-6)),
    1.0: (1000.0 / (3 * 200e9 * 1e-6), 1000.0 / (3 * 200e9 * 1e-6)),
}


def cantilever(inputs):
    return {"w": inputs["P"] * inputs["L"] ** 3 / (3 * inputs["E"] * inputs["I"])}


def cantilever_inputs():
    """E = tri(190, 200, 210) GPa, P = tri(0.9, 1.0, 1.1) kN, L = 1 m, I = 1e-6 m^4."""
    return {
        "E": TriangularFuzzy(190e9, 200e9, 210e9),
        "P": TriangularFuzzy(900.0, 1000.0, 1100.0),
        "L": 1.0,
        "I": 1e-6,
    }


def springs_exact(inputs):
    """Two springs in series, unit load at the free end: u1 = 1/k1, u2 = 1/k1 + 1/k2."""
    k1, k2 = inputs["k1"], inputs["k2"]
    return {"u1": 1.0 / k1, "u2": 1.0 / k1 + 1.0 / k2}


def springs_gauss(inputs):
    """The same springs by naive Gaussian elimination of K u = f.

    K = [[k1 + k2, -k2], [-k2, k2]], f = [0, 1]. Each entry is an independent interval to the
    elimination, so k2 appears several times: the dependency problem widens the result.
    """
    k1, k2 = inputs["k1"], inputs["k2"]
    a11, a12, a21, a22 = k1 + k2, -k2, -k2, k2
    f1, f2 = 0.0 * k1, 1.0 + 0.0 * k1
    m = a21 / a11
    a22p = a22 - m * a12
    f2p = f2 - m * f1
    u2 = f2p / a22p
    u1 = (f1 - a12 * u2) / a11
    return {"u1": u1, "u2": u2}


def bump(inputs):
    """(x - 0.3)^2 on [0, 1]: interior minimum 0 at x = 0.3, range [0, 0.49]."""
    return {"y": (inputs["x"] - 0.3) ** 2}


def sine_product(inputs):
    """sin(x1) x2 on [0, 3] x [1, 2]: interior maximum 2 at x1 = pi/2; range [0, 2]."""
    return {"y": np.sin(inputs["x1"]) * inputs["x2"]}
