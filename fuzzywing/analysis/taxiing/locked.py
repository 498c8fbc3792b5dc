"""The locked linear solution: the trapezoidal step of the locked system, diagonalized.

While the oleos hold and both tires stay on the ground the taxi model is the linear system of
:mod:`~fuzzywing.analysis.taxiing.system`. Its trapezoidal rule (Newmark's average acceleration,
second order and unconditionally stable) is ``s_{k+1} = A_d s_k + B_h (u_k + u_{k+1})`` for the
state ``s = (x, x')`` and the runway elevations ``u = (r_main, r_nose)``. With ``A_d = V
diag(lambda) V^-1`` the eigen-coordinates ``xi = V^-1 s`` obey the scalar recursions
``xi_{k+1} = lambda xi_k + V^-1 B_h (u_k + u_{k+1})``; of a complex-conjugate pair one
coordinate is kept (the states are real), as in
:func:`~fuzzywing.analysis._numerics.linear_recursion`.

The outputs (the airframe DOFs, the tire force increments ``k_i (r_i - c_i . x)`` and the oleo
force increments ``m_i c_i . x'' - f_ti`` that the locked strut must transmit) are a fixed
linear map of ``(Re xi, Im xi)`` and the runway at the step, ``o = G y + D r``.

The step matrices of all samples are built and diagonalized as stacked small matrices, and the
recursions are advanced over time in a Python loop whose body works on arrays of many rows at
once (rows of samples, or of (sample, chunk) pairs: :func:`step_rows`).
"""

from __future__ import annotations

import numpy as np

from fuzzywing.analysis.taxiing.system import TaxiSystem, trapezoid

__all__ = ["MAX_COND", "LockedSteps", "outputs", "step_rows"]

#: Largest condition number of the eigenvector matrix for the diagonalized recursion (beyond,
#: the sample is integrated step by step instead).
MAX_COND = 1e8


class LockedSteps:
    """Step matrices, eigen-decomposition and output maps of the locked system of a batch.

    Attributes
    ----------
    good : ndarray of bool (b,)
        The step matrix is safely diagonalizable (eigenvector condition <= :data:`MAX_COND`).
    nk : int
        Eigen-coordinates kept per sample (the largest count of the batch; the others padded
        with zero coordinates).
    lam : ndarray complex (b, nk)
        Eigenvalues of the step matrix.
    vin : ndarray complex (b, nk, 2)
        Drive of each coordinate per unit ``u_k + u_{k+1}`` of the main and nose runway [1/m].
    gout : ndarray (b, n_out, 2 nk)
        Outputs per ``y = (Re xi_1, Im xi_1, ...)``: rows :attr:`q_rows` (modal coordinates
        [kg^(1/2) m]; with ``dofs`` all airframe DOFs, rows :attr:`x_rows`), :attr:`ft_rows`
        (tire force increments [N]), :attr:`fo_rows` (oleo force increments [N]);
        ``n_out = N + 4``, with ``dofs`` ``n_a + 4``.
    dout : ndarray (b, n_out, 2)
        Outputs per unit runway elevation at the step [N/m; zero for the DOFs].

    Parameters
    ----------
    system : TaxiSystem
        The samples.
    dofs : bool
        Output every airframe DOF (for the histories), not only the modal coordinates.

    """

    def __init__(self, system: TaxiSystem, dofs: bool = False) -> None:
        b, na, iq = system.b, system.na, system.iq
        kt, mg, c = system.kt, system.mg, system.c
        m_l, k_l, inp = system.locked()
        ad, bh, _ = trapezoid(m_l, system.ca, k_l, inp, system.h)
        ns = 2 * na
        lam, vec = np.linalg.eig(ad)
        with np.errstate(all="ignore"):
            cond = np.linalg.cond(vec)
        self.good = np.isfinite(cond) & (cond <= MAX_COND)
        vec = np.where(self.good[:, None, None], vec, np.eye(ns))
        lam = np.where(self.good[:, None], lam, 0.0)
        vin = np.linalg.solve(vec, bh.astype(complex))  # (b, ns, 2)
        keep = lam.imag >= 0.0
        nk = int(keep.sum(axis=1).max())
        order = np.argsort(~keep, axis=1, kind="stable")[:, :nk]
        kmask = np.take_along_axis(keep, order, axis=1)
        lamk = np.where(kmask, np.take_along_axis(lam, order, axis=1), 0.0)
        vink = np.take_along_axis(vin, order[:, :, None], axis=1) * kmask[:, :, None]
        weight = np.where(lamk.imag > 0.0, 2.0, 1.0) * kmask  # a pair counts twice its real part
        vw = np.take_along_axis(vec, order[:, None, :], axis=2) * weight[:, None, :]
        # real states s = G y, y = (Re xi_1, Im xi_1, Re xi_2, ...) as laid out in memory
        g = np.empty((b, ns, 2 * nk))
        g[:, :, 0::2] = vw.real
        g[:, :, 1::2] = -vw.imag
        gx, gv = g[:, :na], g[:, na:]
        minv = np.linalg.inv(m_l)
        g_ft = -kt[:, :, None] * (c @ gx)                         # tire force increments
        d_ft = np.zeros((b, 2, 2))
        d_ft[:, 0, 0], d_ft[:, 1, 1] = kt[:, 0], kt[:, 1]
        g_acc = -(minv @ system.ca) @ gv - (minv @ k_l) @ gx     # accelerations
        d_acc = minv @ inp
        g_fo = mg[:, :, None] * (c @ g_acc) - g_ft                # oleo force increments
        d_fo = mg[:, :, None] * (c @ d_acc) - d_ft
        self.nk = nk
        self.lam = lamk
        self.vin = vink
        first = 0 if dofs else iq  # the heave and pitch rows only for the histories
        nx = na - first
        self.gout = np.concatenate([gx[:, first:], g_ft, g_fo], axis=1)
        self.dout = np.concatenate([np.zeros((b, nx, 2)), d_ft, d_fo], axis=1)
        self.x_rows: slice | None = slice(0, nx) if dofs else None
        self.q_rows = slice(iq - first, nx)
        self.ft_rows = slice(nx, nx + 2)
        self.fo_rows = slice(nx + 2, nx + 4)


def step_rows(lam: np.ndarray, vin: np.ndarray, xi: np.ndarray, rr: np.ndarray) -> np.ndarray:
    """Advance the recursions of many rows over the steps of ``rr``; return the states.

    Parameters
    ----------
    lam, xi : ndarray complex (P, nk)
        Eigenvalues and start states of each row (``xi`` is updated in place to the last
        state).
    vin : ndarray complex (P, nk, 2)
        Drives per unit runway sum.
    rr : ndarray (P, 2, L+1)
        Runway [m] at the start and after each of the ``L`` steps (all zero on the flat: free
        motion, the same numbers as a zero drive).

    Returns
    -------
    ndarray (P, 2 nk, L)
        The real and imaginary parts of the eigen-coordinates after each step (stored
        time-major, so that each step of the loop touches contiguous memory; elementwise work
        on a long innermost axis, where numpy's loops are fast). A row's states depend on its
        own data only.

    """
    u = rr[:, :, :-1] + rr[:, :, 1:]
    steps = u.shape[2]
    out = np.empty((steps,) + xi.shape, dtype=complex)
    if not np.any(u):  # on the flat: free motion (most of a run after the feature)
        for step in range(steps):
            np.multiply(lam, xi, out=xi)
            out[step] = xi
        return np.transpose(out.view(float), (1, 2, 0))
    v0 = np.ascontiguousarray(vin[:, :, 0])
    v1 = np.ascontiguousarray(vin[:, :, 1])
    # the drive is formed inside the loop: per step the arrays (P, nk) stay in cache, where a
    # (L, P, nk) drive array would stream through memory
    u0 = np.ascontiguousarray(u[:, 0, :].T, dtype=complex)[:, :, None]  # (L, P, 1)
    u1 = np.ascontiguousarray(u[:, 1, :].T, dtype=complex)[:, :, None]
    tmp = np.empty_like(xi)
    for step in range(steps):
        np.multiply(lam, xi, out=xi)
        np.multiply(v0, u0[step], out=tmp)
        xi += tmp
        np.multiply(v1, u1[step], out=tmp)
        xi += tmp
        out[step] = xi
    return np.transpose(out.view(float), (1, 2, 0))


def outputs(gout: np.ndarray, dout: np.ndarray, y: np.ndarray, rr: np.ndarray) -> np.ndarray:
    """Outputs (P, n_out, L) of the states ``y`` (P, 2 nk, L) over the runway ``rr``.

    ``gout`` (P, n_out, 2 nk) and ``dout`` (P, n_out, 2) are the rows' output maps
    (:class:`LockedSteps`), ``rr`` (P, 2, L+1) the runway at the start and after each step.
    """
    out = np.matmul(gout, y)
    if np.any(rr[:, :, 1:]):
        out += np.matmul(dout, rr[:, :, 1:])
    return out
