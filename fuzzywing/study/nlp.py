"""A nonlinear program over a batched model, with batched finite-difference derivatives.

The wing kernel evaluates a batch of designs in one vectorized call, so the forward-difference
gradient of the objective and the Jacobian of every constraint at a point cost ONE call on a
batch of ``n + 1`` designs. :class:`BatchedNLP` wraps such a batched function
``h(Z) -> (f (B,), g (B, m))`` (minimize ``f`` subject to ``g <= 0``) into the scipy-style
callables that :func:`optim.minimize` takes, caching by point so that the objective, the
constraints and their derivatives at one iterate share one kernel call.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

__all__ = ["BatchedNLP"]

BatchFunc = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]

#: Relative forward-difference step: about sqrt(machine epsilon) scaled by the variable, the
#: usual choice for a function computed to near full precision (Nocedal & Wright 2006, §8.1).
#: The flutter Mach number comes from a root finder with a relative tolerance near 1e-10, so the
#: step is set larger than sqrt(eps) to keep the truncation-to-noise ratio sound.
FD_STEP = 1e-6


@dataclass
class BatchedNLP:
    """``min f(z)`` subject to ``g(z) <= 0`` and ``lower <= z <= upper``.

    Parameters
    ----------
    func : callable
        ``func(Z) -> (f, g)`` with ``Z`` (B, n), ``f`` (B,), ``g`` (B, m).
    lower, upper : numpy.ndarray, shape (n,)
        Bounds of ``z``; finite-difference points never leave them.
    step : float
        Relative forward-difference step.
    """

    func: BatchFunc
    lower: np.ndarray
    upper: np.ndarray
    step: float = FD_STEP
    n_calls: int = 0
    n_points: int = 0
    _cache: OrderedDict[bytes, tuple[float, np.ndarray]] = field(default_factory=OrderedDict)
    _dcache: OrderedDict[bytes, tuple[np.ndarray, np.ndarray]] = field(
        default_factory=OrderedDict)

    def _key(self, z: np.ndarray) -> bytes:
        return np.ascontiguousarray(z, dtype=float).tobytes()

    def _store(self, cache: OrderedDict, key: bytes, value: object) -> None:
        cache[key] = value
        if len(cache) > 256:  # a bounded cache: the optimizer only revisits recent points
            cache.popitem(last=False)

    def _call(self, Z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        self.n_calls += 1
        self.n_points += Z.shape[0]
        f, g = self.func(Z)
        return np.asarray(f, dtype=float), np.atleast_2d(np.asarray(g, dtype=float))

    def values(self, z: np.ndarray) -> tuple[float, np.ndarray]:
        """``f(z)`` and ``g(z)`` (cached)."""
        z = np.asarray(z, dtype=float)
        key = self._key(z)
        if key not in self._cache:
            f, g = self._call(z[None, :])
            self._store(self._cache, key, (float(f[0]), g[0]))
        return self._cache[key]

    def derivatives(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Gradient of ``f`` (n,) and Jacobian of ``g`` (m, n) at ``z`` (one batched call)."""
        z = np.asarray(z, dtype=float)
        key = self._key(z)
        if key not in self._dcache:
            n = z.size
            h = self.step * np.maximum(1.0, np.abs(z))
            # step backward where a forward step would cross the upper bound
            back = z + h > self.upper
            h = np.where(back, -h, h)
            Z = np.repeat(z[None, :], n + 1, axis=0)
            Z[1 + np.arange(n), np.arange(n)] += h
            f, g = self._call(Z)
            self._store(self._cache, key, (float(f[0]), g[0]))
            grad = (f[1:] - f[0]) / h
            jac = ((g[1:] - g[0]) / h[:, None]).T
            self._store(self._dcache, key, (grad, jac))
        return self._dcache[key]

    # -- scipy-style callables ---------------------------------------------------------------

    def fun(self, z: np.ndarray) -> float:
        """Objective."""
        return self.values(z)[0]

    def jac(self, z: np.ndarray) -> np.ndarray:
        """Objective gradient."""
        return self.derivatives(z)[0]

    def ineq(self, z: np.ndarray) -> np.ndarray:
        """Constraints in scipy's sign (``c(z) = -g(z) >= 0``)."""
        return -self.values(z)[1]

    def ineq_jac(self, z: np.ndarray) -> np.ndarray:
        """Jacobian of :meth:`ineq`."""
        return -self.derivatives(z)[1]

    def constraints(self) -> list[dict[str, object]]:
        """The constraint list in scipy's dict form."""
        return [{"type": "ineq", "fun": self.ineq, "jac": self.ineq_jac}]
