"""Problems of the Hock-Schittkowski collection, with their start points and known optima.

Source of every problem (objective, constraints, bounds, start point ``x0``, optimum ``f*``):
W. Hock and K. Schittkowski, *Test Examples for Nonlinear Programming Codes*, Lecture Notes in
Economics and Mathematical Systems 187, Springer, 1981 (problem numbers as there). Where the
optimum has a closed form it is computed from it; otherwise ``f*`` is the value printed in the
collection. Constraints are in scipy's convention: ``"ineq"`` means ``c(x) >= 0``.

``x0`` is the collection's start point; where it lies outside the bounds (HS21) the methods
clip it into the box, as scipy does.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

HS_SOURCE = ("Hock & Schittkowski, Test Examples for Nonlinear Programming Codes, "
             "LNEMS 187, Springer 1981")

SQRT2 = float(np.sqrt(2.0))
SQRT3 = float(np.sqrt(3.0))


@dataclass(frozen=True)
class TestProblem:
    """One constrained test problem with a documented optimum.

    Attributes
    ----------
    name : str
        ``"hs071"`` etc.
    fun : callable
        Objective ``fun(x) -> float``.
    x0 : ndarray
        The collection's start point.
    f_star : float
        Known optimal value (closed form or as printed in the source).
    eq, ineq : callable or None
        Vector equality ``c(x) = 0`` and inequality ``c(x) >= 0`` constraints.
    bounds : list of (lo, hi) or None
        Box on ``x`` (``None`` for an absent side).
    x_star : ndarray or None
        A known minimiser, where the source gives one.
    smooth : bool
        False if the problem's functions are not twice differentiable everywhere the
        methods may go (excluded from the penalty-method tests).
    source : str
        Where the problem and its optimum come from.

    """

    __test__ = False  # not a pytest class despite its name

    name: str
    fun: Callable[[Array], float]
    x0: Array
    f_star: float
    eq: Callable[[Array], Array] | None = None
    ineq: Callable[[Array], Array] | None = None
    bounds: Sequence[tuple[float | None, float | None]] | None = None
    x_star: Array | None = None
    smooth: bool = True
    source: str = HS_SOURCE
    notes: str = field(default="")

    @property
    def n(self) -> int:
        """Number of variables."""
        return int(self.x0.size)

    def constraints(self) -> list[dict[str, Any]]:
        """Return the constraints as scipy dicts."""
        out: list[dict[str, Any]] = []
        if self.eq is not None:
            out.append({"type": "eq", "fun": self.eq})
        if self.ineq is not None:
            out.append({"type": "ineq", "fun": self.ineq})
        return out

    def maxcv(self, x: Array) -> float:
        """Largest violation of constraints and bounds at ``x``."""
        v = 0.0
        if self.eq is not None:
            v = max(v, float(np.max(np.abs(self.eq(x)))))
        if self.ineq is not None:
            v = max(v, float(np.max(-np.asarray(self.ineq(x)), initial=0.0)))
        if self.bounds is not None:
            for xi, (lo, hi) in zip(x, self.bounds, strict=True):
                if lo is not None:
                    v = max(v, lo - xi)
                if hi is not None:
                    v = max(v, xi - hi)
        return v

    def f_error(self, f: float) -> float:
        """``|f - f*| / max(1, |f*|)``: relative error, absolute near a zero optimum."""
        return abs(f - self.f_star) / max(1.0, abs(self.f_star))

    @property
    def kinds(self) -> set[str]:
        """Which of "eq", "ineq", "bounds" the problem has."""
        k = set()
        if self.eq is not None:
            k.add("eq")
        if self.ineq is not None:
            k.add("ineq")
        if self.bounds is not None:
            k.add("bounds")
        return k


def _a(*v: Any) -> Array:
    return np.array(v, dtype=float)


P: list[TestProblem] = []

# HS6: f* = 0 at (1, 1)
P.append(TestProblem("hs006", lambda x: (1 - x[0]) ** 2, _a(-1.2, 1.0), 0.0,
                     eq=lambda x: _a(10 * (x[1] - x[0] ** 2)), x_star=_a(1, 1)))
# HS7: f* = -sqrt(3) at (0, sqrt 3)
P.append(TestProblem("hs007", lambda x: np.log(1 + x[0] ** 2) - x[1], _a(2, 2), -SQRT3,
                     eq=lambda x: _a((1 + x[0] ** 2) ** 2 + x[1] ** 2 - 4),
                     x_star=_a(0, SQRT3)))
# HS9: f* = -0.5 at (12k - 3, 16k - 4)
P.append(TestProblem("hs009", lambda x: np.sin(np.pi * x[0] / 12) * np.cos(np.pi * x[1] / 16),
                     _a(0, 0), -0.5, eq=lambda x: _a(4 * x[0] - 3 * x[1]), x_star=_a(-3, -4)))
# HS10: f* = -1 at (0, 1)
P.append(TestProblem("hs010", lambda x: x[0] - x[1], _a(-10, 10), -1.0,
                     ineq=lambda x: _a(-3 * x[0] ** 2 + 2 * x[0] * x[1] - x[1] ** 2 + 1),
                     x_star=_a(0, 1)))
# HS11: f* = -8.498464223 (printed)
P.append(TestProblem("hs011", lambda x: (x[0] - 5) ** 2 + x[1] ** 2 - 25, _a(4.9, 0.1),
                     -8.498464223, ineq=lambda x: _a(-x[0] ** 2 + x[1]),
                     x_star=_a(1.234679, 1.524482)))
# HS12: f* = -30 at (2, 3)
P.append(TestProblem("hs012", lambda x: 0.5 * x[0] ** 2 + x[1] ** 2 - x[0] * x[1] - 7 * x[0]
                     - 7 * x[1], _a(0, 0), -30.0,
                     ineq=lambda x: _a(25 - 4 * x[0] ** 2 - x[1] ** 2), x_star=_a(2, 3)))
# HS14: f* = 9 - 23 sqrt(7) / 8 at ((sqrt 7 - 1) / 2, (sqrt 7 + 1) / 4)
P.append(TestProblem("hs014", lambda x: (x[0] - 2) ** 2 + (x[1] - 1) ** 2, _a(2, 2),
                     9 - 23 * np.sqrt(7) / 8, eq=lambda x: _a(x[0] - 2 * x[1] + 1),
                     ineq=lambda x: _a(-x[0] ** 2 / 4 - x[1] ** 2 + 1),
                     x_star=_a((np.sqrt(7) - 1) / 2, (np.sqrt(7) + 1) / 4)))
# HS15: f* = 306.5 at (0.5, 2)
P.append(TestProblem("hs015", lambda x: 100 * (x[1] - x[0] ** 2) ** 2 + (1 - x[0]) ** 2,
                     _a(-2, 1), 306.5,
                     ineq=lambda x: _a(x[0] * x[1] - 1, x[0] + x[1] ** 2),
                     bounds=[(None, 0.5), (None, None)], x_star=_a(0.5, 2)))
# HS18: f* = 5 at (sqrt 250, sqrt 2.5)
P.append(TestProblem("hs018", lambda x: 0.01 * x[0] ** 2 + x[1] ** 2, _a(2, 2), 5.0,
                     ineq=lambda x: _a(x[0] * x[1] - 25, x[0] ** 2 + x[1] ** 2 - 25),
                     bounds=[(2, 50), (0, 50)], x_star=_a(np.sqrt(250), np.sqrt(2.5))))
# HS21: f* = -99.96 at (2, 0); x0 = (-1, -1) lies outside the box
P.append(TestProblem("hs021", lambda x: 0.01 * x[0] ** 2 + x[1] ** 2 - 100, _a(-1, -1),
                     -99.96, ineq=lambda x: _a(10 * x[0] - x[1] - 10),
                     bounds=[(2, 50), (-50, 50)], x_star=_a(2, 0)))
# HS22: f* = 1 at (1, 1)
P.append(TestProblem("hs022", lambda x: (x[0] - 2) ** 2 + (x[1] - 1) ** 2, _a(2, 2), 1.0,
                     ineq=lambda x: _a(-x[0] - x[1] + 2, -x[0] ** 2 + x[1]),
                     x_star=_a(1, 1)))
# HS23: f* = 2 at (1, 1)
P.append(TestProblem("hs023", lambda x: x[0] ** 2 + x[1] ** 2, _a(3, 1), 2.0,
                     ineq=lambda x: _a(x[0] + x[1] - 1, x[0] ** 2 + x[1] ** 2 - 1,
                                       9 * x[0] ** 2 + x[1] ** 2 - 9, x[0] ** 2 - x[1],
                                       x[1] ** 2 - x[0]),
                     bounds=[(-50, 50)] * 2, x_star=_a(1, 1)))
# HS24: f* = -1 at (3, sqrt 3)
P.append(TestProblem("hs024", lambda x: ((x[0] - 3) ** 2 - 9) * x[1] ** 3 / (27 * SQRT3),
                     _a(1, 0.5), -1.0,
                     ineq=lambda x: _a(x[0] / SQRT3 - x[1], x[0] + SQRT3 * x[1],
                                       -x[0] - SQRT3 * x[1] + 6),
                     bounds=[(0, None), (0, None)], x_star=_a(3, SQRT3)))
# HS27: f* = 0.04 at (-1, 1, 0)
P.append(TestProblem("hs027", lambda x: 0.01 * (x[0] - 1) ** 2 + (x[1] - x[0] ** 2) ** 2,
                     _a(2, 2, 2), 0.04, eq=lambda x: _a(x[0] + x[2] ** 2 + 1),
                     x_star=_a(-1, 1, 0)))
# HS28: f* = 0 at (0.5, -0.5, 0.5)
P.append(TestProblem("hs028", lambda x: (x[0] + x[1]) ** 2 + (x[1] + x[2]) ** 2,
                     _a(-4, 1, 1), 0.0, eq=lambda x: _a(x[0] + 2 * x[1] + 3 * x[2] - 1),
                     x_star=_a(0.5, -0.5, 0.5)))
# HS29: f* = -16 sqrt 2 at (4, 2 sqrt 2, 2)
P.append(TestProblem("hs029", lambda x: -x[0] * x[1] * x[2], _a(1, 1, 1), -16 * SQRT2,
                     ineq=lambda x: _a(-x[0] ** 2 - 2 * x[1] ** 2 - 4 * x[2] ** 2 + 48),
                     x_star=_a(4, 2 * SQRT2, 2)))
# HS30: f* = 1 at (1, 0, 0)
P.append(TestProblem("hs030", lambda x: x[0] ** 2 + x[1] ** 2 + x[2] ** 2, _a(1, 1, 1), 1.0,
                     ineq=lambda x: _a(x[0] ** 2 + x[1] ** 2 - 1),
                     bounds=[(1, 10), (-10, 10), (-10, 10)], x_star=_a(1, 0, 0)))
# HS31: f* = 6 at (1/sqrt 3, sqrt 3, 0)
P.append(TestProblem("hs031", lambda x: 9 * x[0] ** 2 + x[1] ** 2 + 9 * x[2] ** 2,
                     _a(1, 1, 1), 6.0, ineq=lambda x: _a(x[0] * x[1] - 1),
                     bounds=[(-10, 10), (1, 10), (-10, 1)], x_star=_a(1 / SQRT3, SQRT3, 0)))
# HS32: f* = 1 at (0, 0, 1)
P.append(TestProblem("hs032", lambda x: (x[0] + 3 * x[1] + x[2]) ** 2 + 4 * (x[0] - x[1]) ** 2,
                     _a(0.1, 0.7, 0.2), 1.0, eq=lambda x: _a(1 - x[0] - x[1] - x[2]),
                     ineq=lambda x: _a(6 * x[1] + 4 * x[2] - x[0] ** 3 - 3),
                     bounds=[(0, None)] * 3, x_star=_a(0, 0, 1)))
# HS34: f* = -ln(ln 10) at (ln ln 10, ln 10, 10)
P.append(TestProblem("hs034", lambda x: -x[0], _a(0, 1.05, 2.9), -np.log(np.log(10)),
                     ineq=lambda x: _a(x[1] - np.exp(x[0]), x[2] - np.exp(x[1])),
                     bounds=[(0, 100), (0, 100), (0, 10)],
                     x_star=_a(np.log(np.log(10)), np.log(10), 10)))
# HS35: f* = 1/9 at (4/3, 7/9, 4/9)
P.append(TestProblem("hs035", lambda x: 9 - 8 * x[0] - 6 * x[1] - 4 * x[2] + 2 * x[0] ** 2
                     + 2 * x[1] ** 2 + x[2] ** 2 + 2 * x[0] * x[1] + 2 * x[0] * x[2],
                     _a(0.5, 0.5, 0.5), 1 / 9,
                     ineq=lambda x: _a(3 - x[0] - x[1] - 2 * x[2]), bounds=[(0, None)] * 3,
                     x_star=_a(4 / 3, 7 / 9, 4 / 9)))
# HS36: f* = -3300 at (20, 11, 15)
P.append(TestProblem("hs036", lambda x: -x[0] * x[1] * x[2], _a(10, 10, 10), -3300.0,
                     ineq=lambda x: _a(72 - x[0] - 2 * x[1] - 2 * x[2]),
                     bounds=[(0, 20), (0, 11), (0, 42)], x_star=_a(20, 11, 15)))
# HS37: f* = -3456 at (24, 12, 12)
P.append(TestProblem("hs037", lambda x: -x[0] * x[1] * x[2], _a(10, 10, 10), -3456.0,
                     ineq=lambda x: _a(72 - x[0] - 2 * x[1] - 2 * x[2],
                                       x[0] + 2 * x[1] + 2 * x[2]),
                     bounds=[(0, 42)] * 3, x_star=_a(24, 12, 12)))
# HS39: f* = -1 at (1, 1, 0, 0)
P.append(TestProblem("hs039", lambda x: -x[0], _a(2, 2, 2, 2), -1.0,
                     eq=lambda x: _a(x[1] - x[0] ** 3 - x[2] ** 2, x[0] ** 2 - x[1] - x[3] ** 2),
                     x_star=_a(1, 1, 0, 0)))
# HS40: f* = -1/4 at (2^(-1/3), 2^(-1/2), 2^(-11/12), 2^(-1/4))
P.append(TestProblem("hs040", lambda x: -x[0] * x[1] * x[2] * x[3], _a(0.8, 0.8, 0.8, 0.8),
                     -0.25,
                     eq=lambda x: _a(x[0] ** 3 + x[1] ** 2 - 1, x[0] ** 2 * x[3] - x[2],
                                     x[3] ** 2 - x[1]),
                     x_star=_a(2 ** (-1 / 3), 2 ** (-1 / 2), 2 ** (-11 / 12), 2 ** (-1 / 4))))
# HS42: f* = 28 - 10 sqrt 2 at (2, 2, 0.6 sqrt 2, 0.8 sqrt 2)
P.append(TestProblem("hs042", lambda x: (x[0] - 1) ** 2 + (x[1] - 2) ** 2 + (x[2] - 3) ** 2
                     + (x[3] - 4) ** 2, _a(1, 1, 1, 1), 28 - 10 * SQRT2,
                     eq=lambda x: _a(x[0] - 2, x[2] ** 2 + x[3] ** 2 - 2),
                     x_star=_a(2, 2, 0.6 * SQRT2, 0.8 * SQRT2)))
# HS43 (Rosen-Suzuki): f* = -44 at (0, 1, 2, -1)
P.append(TestProblem("hs043", lambda x: x[0] ** 2 + x[1] ** 2 + 2 * x[2] ** 2 + x[3] ** 2
                     - 5 * x[0] - 5 * x[1] - 21 * x[2] + 7 * x[3], _a(0, 0, 0, 0), -44.0,
                     ineq=lambda x: _a(
                         8 - x[0] ** 2 - x[1] ** 2 - x[2] ** 2 - x[3] ** 2 - x[0] + x[1] - x[2]
                         + x[3],
                         10 - x[0] ** 2 - 2 * x[1] ** 2 - x[2] ** 2 - 2 * x[3] ** 2 + x[0] + x[3],
                         5 - 2 * x[0] ** 2 - x[1] ** 2 - x[2] ** 2 - 2 * x[0] + x[1] + x[3]),
                     x_star=_a(0, 1, 2, -1)))
# HS48: f* = 0 at (1, 1, 1, 1, 1)
P.append(TestProblem("hs048", lambda x: (x[0] - 1) ** 2 + (x[1] - x[2]) ** 2
                     + (x[3] - x[4]) ** 2, _a(3, 5, -3, 2, -2), 0.0,
                     eq=lambda x: _a(np.sum(x) - 5, x[2] - 2 * (x[3] + x[4]) + 3),
                     x_star=np.ones(5)))
# HS52: f* = 1859/349 at (-33, 11, 180, -158, 11)/349
P.append(TestProblem("hs052", lambda x: (4 * x[0] - x[1]) ** 2 + (x[1] + x[2] - 2) ** 2
                     + (x[3] - 1) ** 2 + (x[4] - 1) ** 2, _a(2, 2, 2, 2, 2), 1859 / 349,
                     eq=lambda x: _a(x[0] + 3 * x[1], x[2] + x[3] - 2 * x[4], x[1] - x[4]),
                     x_star=_a(-33, 11, 180, -158, 11) / 349))
# HS53: f* = 176/43 at (-33, 11, 27, -5, 11)/43
P.append(TestProblem("hs053", lambda x: (x[0] - x[1]) ** 2 + (x[1] + x[2] - 2) ** 2
                     + (x[3] - 1) ** 2 + (x[4] - 1) ** 2, _a(2, 2, 2, 2, 2), 176 / 43,
                     eq=lambda x: _a(x[0] + 3 * x[1], x[2] + x[3] - 2 * x[4], x[1] - x[4]),
                     bounds=[(-10, 10)] * 5, x_star=_a(-33, 11, 27, -5, 11) / 43))
# HS60: f* = 0.03256820025 (printed)
P.append(TestProblem("hs060", lambda x: (x[0] - 1) ** 2 + (x[0] - x[1]) ** 2
                     + (x[1] - x[2]) ** 4, _a(2, 2, 2), 0.03256820025,
                     eq=lambda x: _a(x[0] * (1 + x[1] ** 2) + x[2] ** 4 - 4 - 3 * SQRT2),
                     bounds=[(-10, 10)] * 3, x_star=_a(1.104859024, 1.196674194, 1.535262257)))
# HS65: f* = 0.9535288567 (printed)
P.append(TestProblem("hs065", lambda x: (x[0] - x[1]) ** 2 + (x[0] + x[1] - 10) ** 2 / 9
                     + (x[2] - 5) ** 2, _a(-5, 5, 0), 0.9535288567,
                     ineq=lambda x: _a(48 - x[0] ** 2 - x[1] ** 2 - x[2] ** 2),
                     bounds=[(-4.5, 4.5), (-4.5, 4.5), (-5, 5)],
                     x_star=_a(3.650461821, 3.650461821, 4.620417010)))
# HS66: f* = 0.5181632741 (printed)
P.append(TestProblem("hs066", lambda x: 0.2 * x[2] - 0.8 * x[0], _a(0, 1.05, 2.9),
                     0.5181632741,
                     ineq=lambda x: _a(x[1] - np.exp(x[0]), x[2] - np.exp(x[1])),
                     bounds=[(0, 100), (0, 100), (0, 10)],
                     x_star=_a(0.1841264879, 1.202167873, 3.327322322)))
# HS71: f* = 17.0140173 (printed)
P.append(TestProblem("hs071", lambda x: x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2],
                     _a(1, 5, 5, 1), 17.0140173,
                     eq=lambda x: _a(x @ x - 40),
                     ineq=lambda x: _a(x[0] * x[1] * x[2] * x[3] - 25),
                     bounds=[(1, 5)] * 4, x_star=_a(1, 4.7429994, 3.8211503, 1.3794082)))
# HS76: f* = -4.681818181 (printed; exactly -103/22 at (3/11, 23/11, 0, 6/11))
P.append(TestProblem("hs076", lambda x: x[0] ** 2 + 0.5 * x[1] ** 2 + x[2] ** 2
                     + 0.5 * x[3] ** 2 - x[0] * x[2] + x[2] * x[3] - x[0] - 3 * x[1] + x[2]
                     - x[3], _a(0.5, 0.5, 0.5, 0.5), -103 / 22,
                     ineq=lambda x: _a(5 - x[0] - 2 * x[1] - x[2] - x[3],
                                       4 - 3 * x[0] - x[1] - 2 * x[2] + x[3],
                                       x[1] + 4 * x[2] - 1.5),
                     bounds=[(0, None)] * 4, x_star=_a(3 / 11, 23 / 11, 0, 6 / 11)))
# HS77: f* = 0.24150513 (printed)
P.append(TestProblem("hs077", lambda x: (x[0] - 1) ** 2 + (x[0] - x[1]) ** 2 + (x[2] - 1) ** 2
                     + (x[3] - 1) ** 4 + (x[4] - 1) ** 6, _a(2, 2, 2, 2, 2), 0.24150513,
                     eq=lambda x: _a(x[0] ** 2 * x[3] + np.sin(x[3] - x[4]) - 2 * SQRT2,
                                     x[1] + x[2] ** 4 * x[3] ** 2 - 8 - SQRT2),
                     x_star=_a(1.166172, 1.182111, 1.380257, 1.506036, 0.6109203)))
# HS78: f* = -2.91970041 (printed)
P.append(TestProblem("hs078", lambda x: x[0] * x[1] * x[2] * x[3] * x[4],
                     _a(-2, 1.5, 2, -1, -1), -2.91970041,
                     eq=lambda x: _a(x @ x - 10, x[1] * x[2] - 5 * x[3] * x[4],
                                     x[0] ** 3 + x[1] ** 3 + 1),
                     x_star=_a(-1.717143, 1.595709, 1.827247, -0.7636413, -0.7636450)))
# HS79: f* = 0.0787768209 (printed)
P.append(TestProblem("hs079", lambda x: (x[0] - 1) ** 2 + (x[0] - x[1]) ** 2
                     + (x[1] - x[2]) ** 2 + (x[2] - x[3]) ** 4 + (x[3] - x[4]) ** 4,
                     _a(2, 2, 2, 2, 2), 0.0787768209,
                     eq=lambda x: _a(x[0] + x[1] ** 2 + x[2] ** 3 - 2 - 3 * SQRT2,
                                     x[1] - x[2] ** 2 + x[3] + 2 - 2 * SQRT2,
                                     x[0] * x[4] - 2),
                     x_star=_a(1.191127, 1.362603, 1.472818, 1.635017, 1.679081)))
# HS80: f* = 0.0539498478 (printed)
P.append(TestProblem("hs080", lambda x: np.exp(x[0] * x[1] * x[2] * x[3] * x[4]),
                     _a(-2, 2, 2, -1, -1), 0.0539498478,
                     eq=lambda x: _a(x @ x - 10, x[1] * x[2] - 5 * x[3] * x[4],
                                     x[0] ** 3 + x[1] ** 3 + 1),
                     bounds=[(-2.3, 2.3)] * 2 + [(-3.2, 3.2)] * 3,
                     x_star=_a(-1.717143, 1.595709, 1.827247, -0.7636413, -0.7636450)))


def _hs100(x: Array) -> float:
    return ((x[0] - 10) ** 2 + 5 * (x[1] - 12) ** 2 + x[2] ** 4 + 3 * (x[3] - 11) ** 2
            + 10 * x[4] ** 6 + 7 * x[5] ** 2 + x[6] ** 4 - 4 * x[5] * x[6] - 10 * x[5]
            - 8 * x[6])


# HS100: f* = 680.6300573 (printed)
P.append(TestProblem("hs100", _hs100, _a(1, 2, 0, 4, 0, 1, 1), 680.6300573,
                     ineq=lambda x: _a(
                         127 - 2 * x[0] ** 2 - 3 * x[1] ** 4 - x[2] - 4 * x[3] ** 2 - 5 * x[4],
                         282 - 7 * x[0] - 3 * x[1] - 10 * x[2] ** 2 - x[3] + x[4],
                         196 - 23 * x[0] - x[1] ** 2 - 6 * x[5] ** 2 + 8 * x[6],
                         -4 * x[0] ** 2 - x[1] ** 2 + 3 * x[0] * x[1] - 2 * x[2] ** 2
                         - 5 * x[5] + 11 * x[6]),
                     x_star=_a(2.330499, 1.951372, -0.4775414, 4.365726, -0.6244870,
                               1.038131, 1.594227)))


def _hs104(x: Array) -> float:
    return (0.4 * x[0] ** 0.67 * x[6] ** -0.67 + 0.4 * x[1] ** 0.67 * x[7] ** -0.67
            + 10 - x[0] - x[1])


# HS104: f* = 3.9511634396 (printed); powers need x > 0, kept by the bounds
P.append(TestProblem("hs104", _hs104, _a(6, 3, 0.4, 0.2, 6, 6, 1, 0.5), 3.9511634396,
                     ineq=lambda x: _a(
                         1 - 0.0588 * x[4] * x[6] - 0.1 * x[0],
                         1 - 0.0588 * x[5] * x[7] - 0.1 * x[0] - 0.1 * x[1],
                         1 - 4 * x[2] / x[4] - 2 / (x[2] ** 0.71 * x[4])
                         - 0.0588 * x[6] / x[2] ** 1.3,
                         1 - 4 * x[3] / x[5] - 2 / (x[3] ** 0.71 * x[5])
                         - 0.0588 * x[7] / x[3] ** 1.3,
                         _hs104(x) - 0.1, 4.2 - _hs104(x)),
                     bounds=[(0.1, 10)] * 8,
                     x_star=_a(6.465114, 2.232709, 0.6673975, 0.5957564, 5.932676, 5.527235,
                               1.013322, 0.4006682)))


def _hs113(x: Array) -> float:
    return (x[0] ** 2 + x[1] ** 2 + x[0] * x[1] - 14 * x[0] - 16 * x[1] + (x[2] - 10) ** 2
            + 4 * (x[3] - 5) ** 2 + (x[4] - 3) ** 2 + 2 * (x[5] - 1) ** 2 + 5 * x[6] ** 2
            + 7 * (x[7] - 11) ** 2 + 2 * (x[8] - 10) ** 2 + (x[9] - 7) ** 2 + 45)


# HS113: f* = 24.3062091 (printed)
P.append(TestProblem("hs113", _hs113, _a(2, 3, 5, 5, 1, 2, 7, 3, 6, 10), 24.3062091,
                     ineq=lambda x: _a(
                         105 - 4 * x[0] - 5 * x[1] + 3 * x[6] - 9 * x[7],
                         -10 * x[0] + 8 * x[1] + 17 * x[6] - 2 * x[7],
                         8 * x[0] - 2 * x[1] - 5 * x[8] + 2 * x[9] + 12,
                         -3 * (x[0] - 2) ** 2 - 4 * (x[1] - 3) ** 2 - 2 * x[2] ** 2 + 7 * x[3]
                         + 120,
                         -5 * x[0] ** 2 - 8 * x[1] - (x[2] - 6) ** 2 + 2 * x[3] + 40,
                         -0.5 * (x[0] - 8) ** 2 - 2 * (x[1] - 4) ** 2 - 3 * x[4] ** 2 + x[5] + 30,
                         -x[0] ** 2 - 2 * (x[1] - 2) ** 2 + 2 * x[0] * x[1] - 14 * x[4]
                         + 6 * x[5],
                         3 * x[0] - 6 * x[1] - 12 * (x[8] - 8) ** 2 + 7 * x[9]),
                     x_star=_a(2.171996, 2.363683, 8.773926, 5.095984, 0.9906548, 1.430574,
                               1.321644, 9.828726, 8.280092, 8.375927)))

#: Every problem, by name.
HS_PROBLEMS: dict[str, TestProblem] = {p.name: p for p in P}


def get_problem(name: str) -> TestProblem:
    """Return the problem called ``name`` (``"hs071"``); a ``KeyError`` lists the available ones."""
    try:
        return HS_PROBLEMS[name]
    except KeyError:
        raise KeyError(f"unknown test problem {name!r}; available: "
                       f"{', '.join(HS_PROBLEMS)}") from None
