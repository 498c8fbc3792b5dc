r"""The nonlinear program behind :func:`optim.minimize`, in one normal form.

Whatever scipy form the caller uses (constraint dicts, ``NonlinearConstraint``,
``LinearConstraint``, bound pairs or ``Bounds``), the problem becomes

.. math::

    \min_x f(x) \quad\text{s.t.}\quad c_E(x) = 0,\; c_I(x) \ge 0,\; l \le x \le u,

with counted evaluations and derivatives (analytic or bound-respecting finite differences).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import Bounds, LinearConstraint, NonlinearConstraint

from .exceptions import EvaluationError, InputError
from .finite_diff import SCHEMES, approx_jacobian

Array = NDArray[np.float64]

#: scipy's names of finite-difference Jacobians; all are taken to mean "use ours".
_FD_JAC_NAMES = {"2-point": "forward", "3-point": "central", "cs": "central"}


@dataclass
class _Block:
    """One user constraint object: raw values ``v(x)`` with ``lb <= v <= ub``."""

    fun: Callable[[Array], Array]
    jac: Callable[[Array], Array] | None
    lb: Array
    ub: Array
    label: str
    linear: bool = False
    eq_rows: Array = field(default_factory=lambda: np.empty(0, int))
    lo_rows: Array = field(default_factory=lambda: np.empty(0, int))
    up_rows: Array = field(default_factory=lambda: np.empty(0, int))


def _as_bounds(bounds: Any, n: int) -> tuple[Array, Array]:
    lb = np.full(n, -np.inf)
    ub = np.full(n, np.inf)
    if bounds is None:
        return lb, ub
    if isinstance(bounds, Bounds):
        lb = np.broadcast_to(np.asarray(bounds.lb, dtype=float), (n,)).copy()
        ub = np.broadcast_to(np.asarray(bounds.ub, dtype=float), (n,)).copy()
    else:
        pairs = list(bounds)
        if len(pairs) != n:
            raise InputError(f"bounds has {len(pairs)} pairs but x0 has {n} entries")
        for i, pair in enumerate(pairs):
            try:
                lo, hi = pair
            except (TypeError, ValueError) as e:
                raise InputError(f"bounds[{i}] = {pair!r} is not a (lower, upper) pair") from e
            lb[i] = -np.inf if lo is None else float(lo)
            ub[i] = np.inf if hi is None else float(hi)
    if np.any(np.isnan(lb)) or np.any(np.isnan(ub)):
        raise InputError("bounds contain NaN")
    bad = np.flatnonzero(lb > ub)
    if bad.size:
        i = int(bad[0])
        raise InputError(
            f"inverted bounds: lower bound {lb[i]:g} > upper bound {ub[i]:g} for variable {i}"
            + (f" (and {bad.size - 1} more)" if bad.size > 1 else "")
        )
    return lb, ub


def _wrap_jac(jac: Any, label: str) -> Callable[[Array], Array] | None | str:
    if jac is None or jac is False:
        return None
    if isinstance(jac, str):
        if jac not in _FD_JAC_NAMES:
            raise InputError(f"{label}: unknown jac {jac!r}; use a callable or one of "
                             f"{sorted(_FD_JAC_NAMES)}")
        return None
    if not callable(jac):
        raise InputError(f"{label}: jac must be callable, a finite-difference name or None")
    return jac


def _blocks_from_constraints(constraints: Any, n: int) -> list[_Block]:
    if constraints is None:
        return []
    if isinstance(constraints, dict | NonlinearConstraint | LinearConstraint):
        constraints = [constraints]
    blocks: list[_Block] = []
    for k, con in enumerate(constraints):
        label = f"constraints[{k}]"
        if isinstance(con, dict):
            unknown = set(con) - {"type", "fun", "jac", "args"}
            if unknown:
                raise InputError(f"{label}: unknown keys {sorted(unknown)}; "
                                 "valid: type, fun, jac, args")
            ctype = con.get("type")
            if ctype not in ("eq", "ineq"):
                raise InputError(f"{label}: 'type' must be 'eq' or 'ineq', got {ctype!r}")
            if not callable(con.get("fun")):
                raise InputError(f"{label}: 'fun' must be callable")
            args = tuple(con.get("args", ()))
            cfun = con["fun"]
            cjac = _wrap_jac(con.get("jac"), label)

            def fun_(x: Array, _f: Callable = cfun, _a: tuple = args) -> Array:
                return np.atleast_1d(np.asarray(_f(x, *_a), dtype=float)).ravel()

            jac_ = None
            if callable(cjac):
                def jac_(x: Array, _j: Callable = cjac, _a: tuple = args) -> Array:
                    return np.atleast_2d(np.asarray(_j(x, *_a), dtype=float))

            lo, hi = (0.0, 0.0) if ctype == "eq" else (0.0, np.inf)
            blocks.append(_Block(fun_, jac_, np.array([lo]), np.array([hi]),
                                 f"{label} ({ctype})"))
        elif isinstance(con, NonlinearConstraint):
            cfun = con.fun
            cjac = _wrap_jac(con.jac, label)

            def fun_n(x: Array, _f: Callable = cfun) -> Array:
                return np.atleast_1d(np.asarray(_f(x), dtype=float)).ravel()

            jac_n = None
            if callable(cjac):
                def jac_n(x: Array, _j: Callable = cjac) -> Array:
                    j = _j(x)
                    j = j.toarray() if hasattr(j, "toarray") else j
                    return np.atleast_2d(np.asarray(j, dtype=float))

            blocks.append(_Block(fun_n, jac_n, np.atleast_1d(np.asarray(con.lb, float)),
                                 np.atleast_1d(np.asarray(con.ub, float)), label))
        elif isinstance(con, LinearConstraint):
            a = con.A.toarray() if hasattr(con.A, "toarray") else np.asarray(con.A, float)
            a = np.atleast_2d(a)
            if a.shape[1] != n:
                raise InputError(f"{label}: LinearConstraint.A has {a.shape[1]} columns, "
                                 f"x0 has {n} entries")

            def fun_l(x: Array, _a: Array = a) -> Array:
                return _a @ x

            def jac_l(x: Array, _a: Array = a) -> Array:
                return _a

            blocks.append(_Block(fun_l, jac_l, np.atleast_1d(np.asarray(con.lb, float)),
                                 np.atleast_1d(np.asarray(con.ub, float)), label, linear=True))
        else:
            raise InputError(f"{label}: expected a dict, NonlinearConstraint or "
                             f"LinearConstraint, got {type(con).__name__}")
    return blocks


class NLP:
    """A normalised problem with evaluation counters.

    Parameters
    ----------
    fun : callable
        Objective ``fun(x, *args) -> float``.
    x0 : array_like, shape (n,)
        Start point; clipped into the bounds.
    args : tuple
        Extra arguments of ``fun`` and ``jac``.
    jac : callable, bool, str or None
        Gradient of ``fun``; ``True`` means ``fun`` returns ``(f, g)``; None or a scipy
        finite-difference name means finite differences.
    bounds, constraints :
        In any form scipy's ``minimize`` takes.
    finite_diff : {"forward", "central"}
        Scheme of every finite-difference derivative.

    """

    def __init__(self, fun: Callable, x0: Any, args: tuple = (), jac: Any = None,
                 bounds: Any = None, constraints: Any = (),
                 finite_diff: str = "forward") -> None:
        if not callable(fun):
            raise InputError("fun must be callable")
        x0a = np.asarray(x0, dtype=float)
        if x0a.ndim != 1:
            raise InputError(f"x0 must be a 1-D array, got shape {x0a.shape}")
        if x0a.size == 0:
            raise InputError("x0 is empty")
        if not np.all(np.isfinite(x0a)):
            raise InputError("x0 contains NaN or inf")
        if finite_diff not in SCHEMES:
            raise InputError(f"unknown finite_diff {finite_diff!r}; available: {list(SCHEMES)}")
        self.n = n = x0a.size
        self.fd = finite_diff
        self.lb, self.ub = _as_bounds(bounds, n)
        self.x0 = np.clip(x0a, self.lb, self.ub)
        self._fun = fun
        self._args = tuple(args)
        self._fun_and_grad = jac is True
        self._jac = None if (jac is True or jac is False) else _wrap_jac(jac, "jac")
        self.blocks = _blocks_from_constraints(constraints, n)
        self.nfev = 0
        self.njev = 0
        self.ncev = 0
        self._cache_f: tuple[bytes, float, Array | None] | None = None
        # rows of the normal form
        eq_src: list[tuple[int, int, float]] = []
        in_src: list[tuple[int, int, float, float]] = []
        raw0 = self.raw(self.x0) if self.blocks else []
        for b, blk in enumerate(self.blocks):
            m = raw0[b].size  # the number of rows is what the function returns at x0
            try:
                blk.lb = np.broadcast_to(blk.lb, (m,)).astype(float)
                blk.ub = np.broadcast_to(blk.ub, (m,)).astype(float)
            except ValueError as e:
                raise InputError(f"{blk.label}: returns {m} values but its bounds have "
                                 f"{max(blk.lb.size, blk.ub.size)}") from e
            if np.any(blk.lb > blk.ub):
                raise InputError(f"{blk.label}: lower bound above upper bound")
            for i in range(m):
                if blk.lb[i] == blk.ub[i]:
                    eq_src.append((b, i, blk.lb[i]))
                else:
                    if np.isfinite(blk.lb[i]):
                        in_src.append((b, i, 1.0, blk.lb[i]))
                    if np.isfinite(blk.ub[i]):
                        in_src.append((b, i, -1.0, blk.ub[i]))
        self._eq_src = eq_src
        self._in_src = in_src
        self.m_eq = len(eq_src)
        self.m_in = len(in_src)
        self.all_linear = all(b.linear for b in self.blocks)

    # ----------------------------------------------------------------- objective
    def _call_fun(self, x: Array) -> tuple[float, Array | None]:
        self.nfev += 1
        out = self._fun(x, *self._args)
        if self._fun_and_grad:
            fval, grad = out
            return _scalar(fval, "fun"), self._checked_gradient(grad, "fun's gradient")
        return _scalar(out, "fun"), None

    def _checked_gradient(self, grad: Any, label: str) -> Array:
        """``grad`` as an (n,) float array, or an :class:`InputError` naming its shape."""
        g = np.asarray(grad, dtype=float)
        if g.size != self.n or g.ndim > 2:
            raise InputError(f"{label} has shape {g.shape}, but x has {self.n} elements: "
                             f"expected shape ({self.n},)")
        return g.ravel()

    def f(self, x: Array) -> float:
        """Objective value at ``x`` (counted in ``nfev``)."""
        fval, grad = self._call_fun(x)
        self._cache_f = (x.tobytes(), fval, grad)
        return fval

    def grad(self, x: Array, fx: float | None = None) -> Array:
        """Objective gradient at ``x``: analytic, or finite differences inside the bounds."""
        if self._fun_and_grad:
            if self._cache_f is not None and self._cache_f[0] == x.tobytes():
                g = self._cache_f[2]
            else:
                _, g = self._call_fun(x)
            self.njev += 1
            assert g is not None
            return g.copy()
        if callable(self._jac):
            self.njev += 1
            return self._checked_gradient(self._jac(x, *self._args), "jac")
        if fx is None:
            fx = self.f(x)
        return approx_jacobian(lambda z: np.array([self._call_fun(z)[0]]), x,
                               np.array([fx]), self.lb, self.ub, self.fd)[0]

    @property
    def fd_gradient(self) -> bool:
        """True when the objective gradient comes from finite differences (costs ``nfev``)."""
        return not (self._fun_and_grad or callable(self._jac))

    # --------------------------------------------------------------- constraints
    def raw(self, x: Array) -> list[Array]:
        """Raw values of each constraint block at ``x`` (counted in ``ncev``)."""
        self.ncev += 1 if self.blocks else 0
        return [blk.fun(x) for blk in self.blocks]

    def cons(self, x: Array, raw: list[Array] | None = None) -> tuple[Array, Array]:
        """Equality residuals ``c_E(x)`` and inequality values ``c_I(x)`` (>= 0 feasible)."""
        if raw is None:
            raw = self.raw(x)
        ce = np.array([raw[b][i] - v for b, i, v in self._eq_src], dtype=float)
        ci = np.array([s * (raw[b][i] - v) for b, i, s, v in self._in_src], dtype=float)
        return ce, ci

    def cons_jac(self, x: Array, raw: list[Array] | None = None) -> tuple[Array, Array]:
        """Jacobians ``(J_E, J_I)`` of the normal-form constraints at ``x``."""
        if raw is None and any(blk.jac is None for blk in self.blocks):
            raw = self.raw(x)
        jacs = []
        for b, blk in enumerate(self.blocks):
            if blk.jac is not None:
                jb = np.asarray(blk.jac(x), dtype=float)
                if jb.size != blk.lb.size * self.n:
                    raise InputError(f"{blk.label}: its jac has shape {jb.shape}, expected "
                                     f"({blk.lb.size}, {self.n}) (rows: values, columns: x)")
                jb = jb.reshape(blk.lb.size, self.n)
            else:
                assert raw is not None
                jb = approx_jacobian(blk.fun, x, raw[b], self.lb, self.ub, self.fd)
                self.ncev += self.n if self.fd == "forward" else 2 * self.n
            jacs.append(jb)
        je = np.array([jacs[b][i] for b, i, _ in self._eq_src]).reshape(self.m_eq, self.n)
        ji = np.array([s * jacs[b][i] for b, i, s, _ in self._in_src]).reshape(self.m_in, self.n)
        return je, ji

    # --------------------------------------------------------------- utilities
    @staticmethod
    def violation(ce: Array, ci: Array) -> float:
        """Largest constraint violation ``max(|c_E|, max(0, -c_I))``; 0 if none."""
        v = 0.0
        if ce.size:
            v = max(v, float(np.max(np.abs(ce))))
        if ci.size:
            v = max(v, float(np.max(-ci, initial=0.0)))
        return v

    def check_start(self, fx: float, ce: Array, ci: Array) -> None:
        """Raise a clear error if the start point gives non-finite values."""
        if not np.isfinite(fx):
            raise EvaluationError(f"the objective is not finite at x0 (got {fx})")
        for name, c in (("equality", ce), ("inequality", ci)):
            bad = np.flatnonzero(~np.isfinite(c))
            if bad.size:
                raise EvaluationError(f"{name} constraint value {int(bad[0])} is not finite "
                                      "at x0")

    def split_multipliers(self, lam_e: Array, lam_i: Array) -> list[Array]:
        """Multipliers per user constraint block (sign: d f = sum lambda d v)."""
        out = [np.zeros(blk.lb.size) for blk in self.blocks]
        for k, (b, i, _) in enumerate(self._eq_src):
            out[b][i] += lam_e[k]
        for k, (b, i, s, _) in enumerate(self._in_src):
            out[b][i] += s * lam_i[k]
        return out


#: An objective below ``-UNBOUNDED_F * max(1, |f(x0)|)``, or an iterate beyond
#: ``UNBOUNDED_X * max(1, |x0|)`` in magnitude, ends a run as unbounded. A bound on ``f``
#: alone would not do: on ``f = -x`` L-BFGS-B's steps stall near 1e13 and it follows the
#: descent through every evaluation it is allowed.
UNBOUNDED_F = 1e20
UNBOUNDED_X = 1e12


def unbounded(x: Array, fx: float, f0: float, x0: Array) -> bool:
    """True if ``(x, f(x))`` has run away from the start ``(x0, f0)`` (see :data:`UNBOUNDED_F`)."""
    size = float(np.max(np.abs(x), initial=0.0))
    return bool(fx < -UNBOUNDED_F * max(1.0, abs(f0))
                or size > UNBOUNDED_X * max(1.0, float(np.max(np.abs(x0), initial=0.0))))


def _scalar(value: Any, label: str) -> float:
    """``value`` as a float, or an :class:`InputError` when it is not a single number."""
    v = np.asarray(value, dtype=float)
    if v.size != 1:
        raise InputError(f"{label} must return a scalar, got shape {v.shape}")
    return float(v.item())


def as_sequence(x: Any) -> Sequence:
    """Constraints argument as a list."""
    if x is None:
        return []
    if isinstance(x, dict | NonlinearConstraint | LinearConstraint):
        return [x]
    return list(x)
