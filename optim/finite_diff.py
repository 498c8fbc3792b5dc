"""Finite-difference Jacobians whose sample points never leave the box bounds.

A step that would cross a bound is reflected to the other side; where the box is narrower than
the step on both sides, the step shrinks to fit the wider side. Central differences fall back to
the second-order one-sided three-point formula near a bound.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

#: Relative step of forward differences: sqrt(machine epsilon), which balances truncation
#: error O(h) against rounding error O(eps/h) (Nocedal & Wright, 2nd ed., Eq. 8.6).
FORWARD_REL_STEP = float(np.sqrt(np.finfo(float).eps))
#: Relative step of central differences: eps**(1/3), balancing O(h**2) against O(eps/h)
#: (Nocedal & Wright, 2nd ed., Eq. 8.9).
CENTRAL_REL_STEP = float(np.finfo(float).eps ** (1.0 / 3.0))

SCHEMES = ("forward", "central")


def approx_jacobian(
    fun: Callable[[NDArray[np.float64]], NDArray[np.float64]],
    x: NDArray[np.float64],
    f0: NDArray[np.float64],
    lb: NDArray[np.float64],
    ub: NDArray[np.float64],
    scheme: str = "forward",
) -> NDArray[np.float64]:
    """Jacobian of ``fun`` at ``x`` by finite differences inside ``lb <= x <= ub``.

    Parameters
    ----------
    fun : callable
        Vector function ``fun(x) -> (m,)`` array.
    x : ndarray, shape (n,)
        Point of differentiation; must satisfy the bounds.
    f0 : ndarray, shape (m,)
        ``fun(x)``, already known.
    lb, ub : ndarray, shape (n,)
        Box bounds (``-inf``/``inf`` where absent); no sample point leaves them.
    scheme : {"forward", "central"}
        Forward uses ``n`` extra calls, central ``2 n``.

    Returns
    -------
    ndarray, shape (m, n)
        The Jacobian estimate.

    """
    if scheme not in SCHEMES:
        raise ValueError(f"unknown finite-difference scheme {scheme!r}; available: {SCHEMES}")
    n = x.size
    f0 = np.atleast_1d(np.asarray(f0, dtype=float))
    jac = np.empty((f0.size, n))
    rel = FORWARD_REL_STEP if scheme == "forward" else CENTRAL_REL_STEP
    for i in range(n):
        h = rel * max(1.0, abs(x[i]))
        room_up = ub[i] - x[i]
        room_down = x[i] - lb[i]
        if scheme == "central" and room_up >= h and room_down >= h:
            xp = x.copy()
            xm = x.copy()
            xp[i] += h
            xm[i] -= h
            jac[:, i] = (np.asarray(fun(xp)) - np.asarray(fun(xm))) / (xp[i] - xm[i])
            continue
        # one-sided: forward if it fits, else backward, else the wider side with a shorter step
        if room_up >= h:
            sign = 1.0
        elif room_down >= h:
            sign = -1.0
        else:
            sign = 1.0 if room_up >= room_down else -1.0
            h = max(room_up, room_down)
            if scheme == "central":
                h *= 0.5
            if h <= 0.0:
                jac[:, i] = 0.0  # a fixed variable (lb == ub) has no derivative to speak of
                continue
        x1 = x.copy()
        x1[i] += sign * h
        h1 = x1[i] - x[i]  # the step actually representable in floating point
        f1 = np.asarray(fun(x1))
        if scheme == "forward":
            jac[:, i] = (f1 - f0) / h1
        else:
            x2 = x.copy()
            x2[i] += 2.0 * sign * h
            x2[i] = min(max(x2[i], lb[i]), ub[i])
            f2 = np.asarray(fun(x2))
            # second-order one-sided formula (-3 f0 + 4 f1 - f2) / (2 h)
            jac[:, i] = (-3.0 * f0 + 4.0 * f1 - f2) / (2.0 * h1)
    return jac
