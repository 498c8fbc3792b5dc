"""Exact maximum stress from few evaluations of the structural model's stress.

A principal stress magnitude of a linear stress recovery is a seminorm ``s`` of the modal
state, so for any direction ``d`` and number ``a``
``s(q) <= min(sum_i |q_i| s(phi_i), |a| s(d) + sum_i |q_i - a d_i| s(phi_i))``
(:func:`seminorm_bound`, the argument of :func:`~fuzzywing.analysis._numerics.max_stress`).
Only states whose bound exceeds a lower bound of the peak (an exact stress already evaluated)
can raise it: they are collected as :class:`Candidates` and evaluated largest bound first
until the bound of the next is below the best value found. The result is exact, not an
estimate, and each sample's value depends on its own states only.
"""

from __future__ import annotations

import numpy as np

from fuzzywing.analysis._dynamics import StressRecovery, stress_history

__all__ = ["Candidates", "MAX_WIDTH", "mode_stress", "seminorm_bound"]

#: Most candidate times per sample evaluated in one call of the stress recovery (the batch's
#: work array is B x N x this).
MAX_WIDTH = 1024
#: Relative margin by which a bound must exceed the best value found to be evaluated (the
#: rounding of the bound; a state that ties the peak does not change it).
_MARGIN = 1e-12


def mode_stress(stress: StressRecovery, b: int, n: int) -> np.ndarray:
    """Stress of each unit mode ``s(phi_i)`` (B, n) [Pa]."""
    return stress_history(stress, np.broadcast_to(np.eye(n), (b, n, n)).copy())


def seminorm_bound(q: np.ndarray, per_mode: np.ndarray, d: np.ndarray, s_d: np.ndarray,
                   plain: bool = True) -> np.ndarray:
    """Upper bound (b, m) [Pa] of the stress of the states ``q`` (b, n, m) (modes on axis 1).

    ``per_mode`` (b, n) is :func:`mode_stress`, ``d`` (b, n) a direction and ``s_d`` (b,) an
    upper bound of its stress [Pa] (its exact stress for the tightest bound); ``a`` is the
    least-squares coefficient of ``q`` along ``d``. Without ``plain`` only the bound about
    ``d`` (the one that decides near the peak; the caller takes the minimum with
    ``sum_i |q_i| s(phi_i)`` where it needs it). Summed mode by mode: for the few modes of a
    load case that is faster than a matrix product per sample.
    """
    n = q.shape[1]
    dd = np.maximum(np.einsum("bn,bn->b", d, d), np.finfo(float).tiny)
    a = d[:, :1] * q[:, 0]
    for i in range(1, n):
        a += d[:, i:i + 1] * q[:, i]
    a /= dd[:, None]
    tight = per_mode[:, :1] * np.abs(q[:, 0] - a * d[:, :1])
    for i in range(1, n):
        tight += per_mode[:, i:i + 1] * np.abs(q[:, i] - a * d[:, i:i + 1])
    tight += np.abs(a) * s_d[:, None]
    if not plain:
        return tight
    total = per_mode[:, :1] * np.abs(q[:, 0])
    for i in range(1, n):
        total += per_mode[:, i:i + 1] * np.abs(q[:, i])
    return np.minimum(total, tight)


class Candidates:
    """Modal states (with their stress bounds) that may exceed their sample's lower bound.

    Parameters
    ----------
    b, n : int
        Batch size and modes.

    """

    def __init__(self, b: int, n: int) -> None:
        self.b, self.n = b, n
        self._sample: list[np.ndarray] = []
        self._q: list[np.ndarray] = []
        self._bound: list[np.ndarray] = []

    def add(self, sample: np.ndarray, q: np.ndarray, bound: np.ndarray) -> None:
        """Add states ``q`` (m, n) of the samples ``sample`` (m,) with bounds ``bound`` [Pa]."""
        if sample.size:
            self._sample.append(np.asarray(sample, dtype=int))
            self._q.append(np.asarray(q, dtype=float))
            self._bound.append(np.asarray(bound, dtype=float))

    def drop(self, samples: np.ndarray) -> None:
        """Forget the candidates of the samples where ``samples`` (B,) is true."""
        for j, s in enumerate(self._sample):
            keep = ~samples[s]
            self._sample[j], self._q[j], self._bound[j] = s[keep], self._q[j][keep], \
                self._bound[j][keep]

    def peak(self, stress: StressRecovery, lower: np.ndarray) -> np.ndarray:
        """Exact maximum stress (B,) [Pa]: the largest of ``lower`` and the candidates' stress.

        ``lower`` (B,) is an exact stress of each sample (or 0). The candidates of each sample
        are evaluated in blocks, largest bound first, until the next bound is below the best
        value found.
        """
        best = np.array(lower, dtype=float)
        if not self._sample:
            return best
        sample = np.concatenate(self._sample)
        q = np.concatenate(self._q, axis=0)
        bound = np.concatenate(self._bound)
        order = np.lexsort((-bound, sample))
        sample, q, bound = sample[order], q[order], bound[order]
        rank = np.arange(sample.size) - np.searchsorted(sample, sample, side="left")
        pos, width = 0, 16
        while True:
            head = rank == pos
            hs = sample[head]
            live = hs[bound[head] > best[hs] * (1.0 + _MARGIN)]
            if live.size == 0:
                break
            is_live = np.zeros(self.b, dtype=bool)
            is_live[live] = True
            pick = is_live[sample] & (rank >= pos) & (rank < pos + width)
            block = np.zeros((self.b, self.n, width))
            block[sample[pick], :, rank[pick] - pos] = q[pick]
            # the other samples' columns are zero states (zero stress, below their best)
            best = np.maximum(best, stress_history(stress, block).max(axis=1))
            pos += width
            width = min(2 * width, MAX_WIDTH)
        return best
