"""The landing equations of motion of a batch, and their classical Runge-Kutta step.

The state ``y = (x, dx/dt)`` of each sample obeys ``y' = A y + g f(delta)``: linear but for the
scalar tire force ``f = alpha delta^beta`` of the compression ``delta`` (see
:mod:`fuzzywing.analysis.landing.response` for the model). :class:`LandingEquations` evaluates
the right-hand side stage by stage; :class:`StepOperator` is the same RK4 step with its linear
parts formed once, which is what the integrator (:mod:`fuzzywing.analysis.landing.integrator`)
takes between kinks of the tire law. Every operation acts on each sample of the batch alone
(elementwise, or per sample's own matrix), so a sample's result does not depend on the others.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = ["KINK_SUBSTEPS", "LandingEquations", "StepOperator", "bisect", "hermite"]

#: RK4 sub-steps of a step that begins or ends at a kink of the tire law.
KINK_SUBSTEPS = 8


def hermite(d0: np.ndarray, m0: np.ndarray, d1: np.ndarray, m1: np.ndarray, h: np.ndarray
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Coefficients ``p(s) = a s^3 + b s^2 + c s + d`` of the cubic Hermite interpolant on a step.

    ``s`` in [0, 1] is the fraction of the step ``h`` [s]; ``d0, d1`` are the end values and
    ``m0, m1`` the end slopes (per second).
    """
    c = h * m0
    hm1 = h * m1
    return 2.0 * d0 - 2.0 * d1 + c + hm1, -3.0 * d0 + 3.0 * d1 - 2.0 * c - hm1, c, d0


def bisect(fun: Callable[[np.ndarray], np.ndarray], n: int, iterations: int = 30) -> np.ndarray:
    """Root in [0, 1] of ``fun`` by bisection, vectorized over ``n`` brackets.

    ``fun(0) >= 0 >= fun(1)`` (the caller normalizes the sign).
    """
    lo = np.zeros(n)
    hi = np.ones(n)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        pos = fun(mid) > 0.0
        lo = np.where(pos, mid, lo)
        hi = np.where(pos, hi, mid)
    return 0.5 * (lo + hi)


class LandingEquations:
    """The equations of motion of several samples, as arrays with the batch axis first."""

    def __init__(self, amat: np.ndarray, gvec: np.ndarray, bvec: np.ndarray, alpha: np.ndarray,
                 beta: np.ndarray, vv: np.ndarray, a0: np.ndarray, cos_t: np.ndarray) -> None:
        self.amat, self.gvec, self.bvec = amat, gvec, bvec
        self.alpha, self.beta, self.vv, self.a0, self.cos_t = alpha, beta, vv, a0, cos_t
        self.n1 = bvec.shape[1]

    def sub(self, idx: np.ndarray) -> LandingEquations:
        """The equations of samples ``idx``."""
        return LandingEquations(self.amat[idx], self.gvec[idx], self.bvec[idx],
                                self.alpha[idx], self.beta[idx], self.vv[idx], self.a0[idx],
                                self.cos_t[idx])

    def compression(self, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Tire compression ``delta`` [m] (negative in the air)."""
        bx = np.einsum("bi,bi->b", self.bvec, y[:, :self.n1])
        return self.cos_t * (self.vv * t - 0.5 * self.a0 * t * t - bx)

    def compression_rate(self, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """``d delta / dt`` [m/s]."""
        bv = np.einsum("bi,bi->b", self.bvec, y[:, self.n1:])
        return self.cos_t * (self.vv - self.a0 * t - bv)

    def rhs(self, t: np.ndarray, y: np.ndarray, contact: np.ndarray) -> np.ndarray:
        """``y'`` of states ``y`` (B, 2 n1) at times ``t`` (B,) [s], the tire on ``contact``."""
        d = np.where(contact, self.compression(t, y), 0.0)
        f = self.alpha * np.maximum(d, 0.0) ** self.beta
        return np.einsum("bij,bj->bi", self.amat, y) + self.gvec * f[:, None]

    def rk4(self, t: np.ndarray, y: np.ndarray, h: np.ndarray, contact: np.ndarray
            ) -> np.ndarray:
        """One classical Runge-Kutta step of length ``h`` (B,) [s] in a fixed contact state."""
        hc = h[:, None]
        k1 = self.rhs(t, y, contact)
        k2 = self.rhs(t + 0.5 * h, y + 0.5 * hc * k1, contact)
        k3 = self.rhs(t + 0.5 * h, y + 0.5 * hc * k2, contact)
        k4 = self.rhs(t + h, y + hc * k3, contact)
        return y + hc / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)

    def rk4_fine(self, t: np.ndarray, y: np.ndarray, h: np.ndarray, contact: np.ndarray
                 ) -> np.ndarray:
        """``KINK_SUBSTEPS`` RK4 steps over ``h``: a step ending or starting at a kink.

        The force ``alpha delta^beta`` is not smooth where ``delta = 0``, so RK4's error on a
        step touching it is of order ``h^(beta+1)`` rather than ``h^5``; the sub-steps reduce it.
        """
        hs = h / KINK_SUBSTEPS
        for i in range(KINK_SUBSTEPS):
            y = self.rk4(t + i * hs, y, hs, contact)
        return y


class StepOperator:
    """Classical RK4 steps of fixed length ``h`` for ``y' = A y + g f(delta)``, precomputed.

    The right-hand side is linear but for the scalar tire force ``f = alpha delta^beta`` of
    the compression ``delta = c(t) - w . y`` (``c(t) = cos(theta) (V_v t - a_0 t^2 / 2)``,
    ``w`` the gear point's row times ``cos(theta)``). Each stage state of one RK4 step is
    therefore a linear map of the step's start ``y`` and the earlier stages' forces
    ``f_1 .. f_{i-1}``: with these maps formed once per sample (the stage formulas of
    :meth:`LandingEquations.rk4` applied to a basis), a step is one product ``R y`` giving the end
    state's linear part and the four stages' ``w . Y_i``, four scalar force evaluations, and
    ``y_1 = M y + U f``. That is the same polynomial in ``h A`` as
    :meth:`LandingEquations.rk4` (equal to rounding) in a fraction of its array operations,
    which for batches of tens to hundreds of samples are what the time goes into.

    The tire coefficient ``alpha`` (0 for a sample in the air) is folded into the force
    columns, so the stage forces are carried as ``delta^beta``; :meth:`set_contact` updates the
    samples whose contact state changes.

    Attributes
    ----------
    rows : ndarray (ns, ns + 5, B)
        ``R = [M; w Y_1; w Y_2; w Y_3; w Y_4; w_v]`` on ``y``, column-major over ``y``:
        ``M`` the end state's linear part, ``w Y_i`` the stage compressions' linear parts,
        ``w_v`` the compression rate's.
    forces : ndarray (ns, 4, B)
        ``alpha U``: the end state per unit ``delta_i^beta`` of each stage (0 in the air).
    coupling : list of ndarray
        ``alpha w Y_i`` per unit ``delta_j^beta`` of the earlier stages, (i - 1, B) for stages
        i = 2, 3, 4 [m].

    """

    #: Stage times as fractions of the step.
    NODES = (0.0, 0.5, 0.5, 1.0)

    def __init__(self, eq: LandingEquations, h: np.ndarray, contact: np.ndarray) -> None:
        amat, gvec, bvec, cos_t = eq.amat, eq.gvec, eq.bvec, eq.cos_t
        self.eq, self.h = eq, h
        b, ns, _ = amat.shape
        n1 = bvec.shape[1]
        hc = h[:, None, None]
        y1 = np.zeros((b, ns, ns + 4))
        y1[:, :, :ns] = np.eye(ns)

        def slope(y: np.ndarray, i: int) -> np.ndarray:  # K_i = A Y_i + g e_{f_i}
            k = np.matmul(amat, y)
            k[:, :, ns + i] += gvec
            return k

        k1 = slope(y1, 0)
        y2 = y1 + 0.5 * hc * k1
        k2 = slope(y2, 1)
        y3 = y1 + 0.5 * hc * k2
        k3 = slope(y3, 2)
        y4 = y1 + hc * k3
        k4 = slope(y4, 3)
        end = y1 + hc / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
        w = np.zeros((b, ns))
        w[:, :n1] = bvec * cos_t[:, None]
        wv = np.zeros((b, ns))
        wv[:, n1:] = bvec * cos_t[:, None]
        stage = [np.einsum("bi,bij->bj", w, yi) for yi in (y1, y2, y3, y4)]  # (B, ns + 4)
        rows = np.concatenate([end[:, :, :ns]] + [st[:, None, :ns] for st in stage]
                              + [wv[:, None, :]], axis=1)  # (B, ns + 5, ns)
        # component-major: the products below are a multiply and a sum over the few columns
        # with the batch contiguous, far cheaper than a stacked matmul or einsum of these sizes
        self.rows = np.ascontiguousarray(np.transpose(rows, (2, 1, 0)))  # (ns, ns + 5, B)
        self._unit_forces = np.ascontiguousarray(np.transpose(end[:, :, ns:], (1, 2, 0)))
        self._unit_coupling = [np.ascontiguousarray(stage[i][:, ns:ns + i].T) for i in (1, 2, 3)]
        self.alpha = eq.alpha
        self.forces = np.empty_like(self._unit_forces)  # (ns, 4, B)
        self.coupling = [np.empty_like(c) for c in self._unit_coupling]
        self.ns = ns
        self._work = np.empty(b)
        self.set_contact(np.arange(b), contact)

    def set_contact(self, idx: np.ndarray, contact: np.ndarray) -> None:
        """Set the contact state of samples ``idx`` (``contact`` for the whole batch)."""
        gain = np.where(contact[idx], self.alpha[idx], 0.0)
        self.forces[:, :, idx] = self._unit_forces[:, :, idx] * gain
        for c, unit in zip(self.coupling, self._unit_coupling, strict=True):
            c[:, idx] = unit[:, idx] * gain

    def offsets(self, first: int, count: int) -> np.ndarray:
        """Stage compressions' time terms and the rate's of steps ``first .. first+count-1``.

        Returns ``c(t_i)`` at the four stages [m] and ``cos(theta) (V_v - a_0 t)`` at the
        step's start [m/s] (step ``k`` begins at ``k h``), shape (count, 5, B).
        """
        eq, h = self.eq, self.h
        steps = np.arange(first, first + count, dtype=float)
        ts = (steps[:, None, None] + np.array(self.NODES)[None, :, None]) * h  # (c, 4, B)
        out = np.empty((count, 5, h.size))
        out[:, :4] = eq.cos_t * (eq.vv * ts - 0.5 * eq.a0 * ts * ts)
        out[:, 4] = eq.cos_t * (eq.vv - eq.a0 * (steps[:, None] * h))
        return out

    def project(self, y: np.ndarray) -> np.ndarray:
        """``R y`` (ns + 5, B) of states ``y`` (ns, B).

        The end state's linear part, the four stage compressions' and the compression rate's.
        """
        return np.add.reduce(self.rows * y[:, None, :], axis=0)

    def step(self, z: np.ndarray, delta: np.ndarray, beta: np.ndarray,
             p: np.ndarray) -> np.ndarray:
        """End state (ns, B) of the step from ``z = R y`` and the stage offsets ``delta``.

        ``delta`` (>= 4, B) holds ``c(t_i) - w Y_i(y)`` in its first rows (the stage
        compressions without the forces' share) and ``p`` (4, B) is a work array for the
        stages' ``delta_i^beta``.
        """
        mx, pw, red = np.maximum, np.power, np.add.reduce
        s2, s3, s4 = self.coupling
        w = self._work
        pw(mx(delta[0], 0.0, out=w), beta, out=p[0])
        pw(mx(delta[1] - s2[0] * p[0], 0.0, out=w), beta, out=p[1])
        pw(mx(delta[2] - red(s3 * p[:2], axis=0), 0.0, out=w), beta, out=p[2])
        pw(mx(delta[3] - red(s4 * p[:3], axis=0), 0.0, out=w), beta, out=p[3])
        return z[:self.ns] + red(self.forces * p, axis=1)




class FloatStep:
    """:meth:`StepOperator.project` and :meth:`StepOperator.step` of one sample, on floats.

    For a batch of one the per-call cost of numpy's array operations is most of a step; the
    same arithmetic on Python floats, in the same order of operations (each sum taken term
    by term from the first, as ``np.add.reduce`` takes it along the outer axis), gives the
    same numbers and takes a fraction of the time. :meth:`refresh` follows the operator's
    contact state after :meth:`StepOperator.set_contact`.
    """

    def __init__(self, op: StepOperator) -> None:
        if op.rows.shape[2] != 1:
            raise ValueError("FloatStep is the step of a batch of one sample")
        self.op = op
        self.ns = op.ns
        self.rows = op.rows[:, :, 0].T.tolist()  # (ns + 5) rows of ns coefficients
        self.beta = float(op.eq.beta[0])
        self.refresh()

    def refresh(self) -> None:
        """Copy the operator's force columns (they change with the contact state)."""
        self.forces = self.op.forces[:, :, 0].tolist()  # ns rows of the 4 stage forces
        self.s2, self.s3, self.s4 = (c[:, 0].tolist() for c in self.op.coupling)

    def project(self, y: list[float]) -> list[float]:
        """``R y`` of a state ``y`` (ns floats): ns + 5 floats."""
        out = []
        for row in self.rows:
            acc = row[0] * y[0]
            for j in range(1, self.ns):
                acc += row[j] * y[j]
            out.append(acc)
        return out

    def step(self, z: list[float], delta: list[float]) -> list[float]:
        """End state (ns floats) from ``z = R y`` and the stage offsets ``delta``."""
        beta, s3, s4 = self.beta, self.s3, self.s4
        p0 = max(delta[0], 0.0) ** beta
        p1 = max(delta[1] - self.s2[0] * p0, 0.0) ** beta
        p2 = max(delta[2] - (s3[0] * p0 + s3[1] * p1), 0.0) ** beta
        p3 = max(delta[3] - ((s4[0] * p0 + s4[1] * p1) + s4[2] * p2), 0.0) ** beta
        return [z[i] + (((f[0] * p0 + f[1] * p1) + f[2] * p2) + f[3] * p3)
                for i, f in enumerate(self.forces)]
