"""Positive-definite Hessian approximations for SQP.

:class:`DampedBFGS` is Powell's damped BFGS update (Powell 1978, "A fast algorithm for
nonlinearly constrained optimization calculations"; Nocedal & Wright, 2nd ed., Procedure 18.2),
which keeps the matrix positive definite even where the Lagrangian's curvature along the step is
negative. :func:`convexify` turns a user-supplied (possibly indefinite) Hessian into a positive
definite one by flipping and flooring its eigenvalues.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: Powell's damping threshold: the update keeps s^T r >= 0.2 s^T B s (Powell 1978, Eq. 5.8).
POWELL_DAMPING = 0.2
#: Smallest eigenvalue kept by :func:`convexify`, relative to the largest magnitude.
CONVEXIFY_FLOOR = 1e-8


class DampedBFGS:
    """Powell-damped BFGS approximation of the Hessian of the Lagrangian.

    Parameters
    ----------
    n : int
        Number of variables.
    scale_first : bool
        Scale the identity by ``y^T y / s^T y`` before the first update.

    """

    def __init__(self, n: int, scale_first: bool = False) -> None:
        self.B = np.eye(n)
        self.updates = 0
        self.damped = 0
        # Shanno-Phua scaling of the identity before the first update is optional: on the
        # Hock-Schittkowski set it cost more evaluations than it saved, so it is off by default
        self.scale_first = scale_first

    def reset(self) -> None:
        """Back to the identity (used after a failed line search)."""
        self.B = np.eye(self.B.shape[0])
        self.updates = 0

    def update(self, s: Array, y: Array) -> bool:
        """Update with step ``s`` and Lagrangian-gradient change ``y``; False if skipped."""
        ss = float(s @ s)
        if ss == 0.0 or not np.all(np.isfinite(y)):
            return False
        if self.updates == 0 and self.scale_first:
            # scale the identity to the curvature seen along the first step (Shanno & Phua
            # 1978; Nocedal & Wright Eq. 6.20) so the first update starts at the right size
            sy = float(s @ y)
            yy = float(y @ y)
            if sy > 0.0 and yy > 0.0:
                self.B = np.eye(s.size) * (yy / sy)
        Bs = self.B @ s
        sBs = float(s @ Bs)
        if sBs <= 0.0:
            self.reset()
            return False
        sy = float(s @ y)
        if sy >= POWELL_DAMPING * sBs:
            r = y
        else:
            theta = (1.0 - POWELL_DAMPING) * sBs / (sBs - sy)
            r = theta * y + (1.0 - theta) * Bs
            self.damped += 1
        sr = float(s @ r)
        if sr <= 1e-16 * sBs:
            return False
        B = self.B - np.outer(Bs, Bs) / sBs + np.outer(r, r) / sr
        B = 0.5 * (B + B.T)
        if not np.all(np.isfinite(B)):
            return False
        self.B = B
        self.updates += 1
        return True


def convexify(H: Array) -> Array:
    """Return a positive-definite matrix close to the symmetric part of ``H``.

    Eigenvalues are replaced by ``max(|lambda|, floor)``, with ``floor`` a fraction
    :data:`CONVEXIFY_FLOOR` of the largest magnitude (at least 1e-8), so directions of negative
    curvature keep their scale instead of collapsing.
    """
    H = 0.5 * (np.asarray(H, dtype=float) + np.asarray(H, dtype=float).T)
    w, V = np.linalg.eigh(H)
    floor = max(CONVEXIFY_FLOOR * float(np.max(np.abs(w), initial=0.0)), 1e-8)
    w = np.maximum(np.abs(w), floor)
    return (V * w) @ V.T
