"""Shared pieces of the dynamic load cases: input checks, batched modal data, stress recovery.

The landing, taxiing and gust analyses are written as functions of modal data with a leading
batch axis ``B`` (samples of designs or parameters). This module holds what they share:

* :func:`batch_param` and friends turn scalars or ``(B,)`` arrays into checked float arrays and
  raise :class:`~fuzzywing.exceptions.DomainError` naming the quantity on bad input;
* :func:`rigid_modal_mass` assembles the generalized mass matrix of "rigid heave + cantilever
  modes" from the modal coupling vector;
* :func:`stress_history` evaluates a stress recovery (linear modal coefficients or a callable
  from the structural model) on modal time histories.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Protocol, cast, runtime_checkable

import numpy as np
import scipy.signal

from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import ModalResult, StructuralModel

__all__ = [
    "ModalBasis",
    "StressRecovery",
    "batch_param",
    "batch_size",
    "expm_small",
    "gear_modal_data",
    "half_airplane_mass",
    "linear_recursion",
    "max_stress",
    "modal_basis",
    "modal_data",
    "rigid_modal_mass",
    "stress_history",
]

#: A stress recovery: either signed modal stress coefficients ``(B, n)`` or ``(B, S, n)`` [Pa per
#: unit modal coordinate] (stress at S points, a linear function of the modal coordinates), or a
#: callable mapping modal histories ``q (B, n, k)`` to the stress magnitude ``(B, k)`` [Pa].
StressRecovery = np.ndarray | Callable[[np.ndarray], np.ndarray]


def batch_size(*values: Any) -> int:
    """Return the common batch size of scalars and batched arrays (1 if all are scalar).

    Raises
    ------
    DomainError
        If two batched inputs disagree in their batch size.

    """
    sizes = {np.shape(v)[0] for v in values if v is not None and np.ndim(v) >= 1}
    sizes.discard(1)
    if len(sizes) > 1:
        raise DomainError(f"inputs disagree in batch size: {sorted(sizes)}", quantity="batch")
    return sizes.pop() if sizes else 1


def batch_param(name: str, value: Any, batch: int, *, positive: bool = False,
                nonnegative: bool = False) -> np.ndarray:
    """Return a scalar parameter as a checked ``(B,)`` float array.

    Parameters
    ----------
    name : str
        Name of the quantity, used in the error message.
    value : float or array_like, shape (B,) or (1,)
        The value(s) in SI.
    batch : int
        Batch size B.
    positive, nonnegative : bool
        Require ``value > 0`` (resp. ``>= 0``) for every sample.

    Raises
    ------
    DomainError
        If the value is not finite, has the wrong shape, or violates the sign requirement.

    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise DomainError(f"{name} must be a number, got {value!r}", quantity=name) from exc
    if arr.ndim > 1 or (arr.ndim == 1 and arr.shape[0] not in (1, batch)):
        raise DomainError(f"{name} must be a scalar or have shape ({batch},), got {arr.shape}",
                          quantity=name)
    arr = np.broadcast_to(arr, (batch,)).astype(float)
    if not np.all(np.isfinite(arr)):
        raise DomainError(f"{name} must be finite, got {arr}", quantity=name)
    if positive and np.any(arr <= 0.0):
        raise DomainError(f"{name} must be > 0, got {arr[arr <= 0.0][0]:g}", quantity=name)
    if nonnegative and np.any(arr < 0.0):
        raise DomainError(f"{name} must be >= 0, got {arr[arr < 0.0][0]:g}", quantity=name)
    return arr


def modal_data(name: str, value: Any, batch: int, n: int, *, positive: bool = False) -> np.ndarray:
    """Per-mode data (frequencies, shapes at a point) as a checked ``(B, n)`` array.

    A 1-D input of length n is shared by every sample.

    Raises
    ------
    DomainError
        If not finite, of the wrong shape, or (``positive``) not > 0.

    """
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != n or arr.shape[0] not in (1, batch):
        raise DomainError(f"{name} must have shape ({batch}, {n}), got {np.shape(value)}",
                          quantity=name)
    arr = np.broadcast_to(arr, (batch, n)).astype(float)
    if not np.all(np.isfinite(arr)):
        raise DomainError(f"{name} must be finite", quantity=name)
    if positive and np.any(arr <= 0.0):
        raise DomainError(f"{name} must be > 0 (a zero frequency means zero stiffness)",
                          quantity=name)
    return arr


def gear_modal_data(omega: Any, coupling: Any, gear_shape: Any, batch: int
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The wing's modal data of a gear case, checked: ``(omega, coupling, gear_shape)`` (B, n).

    ``omega`` None means a rigid airplane (n = 0); a missing coupling or gear shape is zero.
    Frequencies [rad/s] must be positive, modal participations [kg^(1/2)] and mode values at
    the gear [m per unit modal coordinate] finite (see :func:`modal_data`).
    """
    n = 0 if omega is None else np.shape(omega)[-1]
    if not n:
        empty = np.zeros((batch, 0))
        return empty, empty, empty
    om = modal_data("omega", omega, batch, n, positive=True)
    cp = modal_data("coupling", np.zeros(n) if coupling is None else coupling, batch, n)
    phi = modal_data("gear_shape", np.zeros(n) if gear_shape is None else gear_shape, batch, n)
    return om, cp, phi


def rigid_modal_mass(total_mass: np.ndarray, coupling: np.ndarray) -> np.ndarray:
    r"""Generalized mass matrix of rigid heave plus mass-normalized cantilever modes.

    With the structural displacement ``u = r z + Phi q`` (``r`` the rigid vertical translation
    of every DOF, ``Phi`` the cantilever modes, ``Phi^T M Phi = I``) the kinetic energy gives

    .. math:: \mathbf{M}_g = \begin{bmatrix} M & \mathbf{L}^T \\ \mathbf{L} & \mathbf{I}
              \end{bmatrix},\qquad \mathbf{L} = \Phi^T \mathbf{M} \mathbf{r},

    where ``M`` is the total mass moving with the rigid heave (airframe share + wing).

    Parameters
    ----------
    total_mass : ndarray, shape (B,)
        Mass in rigid heave [kg].
    coupling : ndarray, shape (B, n)
        Modal participation ``L`` [kg^(1/2)] (mass-normalized modes).

    Returns
    -------
    ndarray, shape (B, n+1, n+1)
        Generalized mass matrix, first row/column the heave.

    """
    b, n = coupling.shape
    mg = np.zeros((b, n + 1, n + 1))
    mg[:, 0, 0] = total_mass
    mg[:, 0, 1:] = coupling
    mg[:, 1:, 0] = coupling
    mg[:, 1:, 1:] = np.eye(n)
    # the wing's share of the heave mass is sum(L_i^2) in the limit of many modes, so
    # M < |L|^2 would mean a negative airframe mass: reject it
    if np.any(np.einsum("bi,bi->b", coupling, coupling) >= total_mass):
        raise DomainError("total mass in heave must exceed the wing's modal participation "
                          "sum(L_i^2)", quantity="mass")
    return mg


def stress_history(stress: StressRecovery, q: np.ndarray) -> np.ndarray:
    """Stress magnitude ``(B, k)`` [Pa] of modal histories ``q (B, n, k)``.

    With coefficients ``(B, n)`` this is ``|c . q|``; with ``(B, S, n)`` it is the maximum over
    the S points of ``|c_s . q|``; a callable is called as is.
    """
    if callable(stress):
        out = np.asarray(stress(q), dtype=float)
        if out.shape != (q.shape[0], q.shape[2]):
            raise DomainError(f"stress recovery returned shape {out.shape}, expected "
                              f"{(q.shape[0], q.shape[2])}", quantity="stress")
        return out
    c = np.asarray(stress, dtype=float)
    if c.ndim == 2:
        return np.abs(np.einsum("bn,bnk->bk", c, q))
    if c.ndim == 3:
        return np.abs(np.einsum("bsn,bnk->bsk", c, q)).max(axis=1)
    raise DomainError(f"stress coefficients must have shape (B, n) or (B, S, n), got {c.shape}",
                      quantity="stress")


# -- modal data of a structural model ---------------------------------------------------------


@runtime_checkable
class ComponentStress(Protocol):
    """A structural model whose stress is a nonlinear function of linear stress components.

    The finite-element wing: its stresses at the recovery points are linear in the
    displacements (``stress_components``, (B, C, k)) and the stress magnitude a function of
    those (``stress_of_components``, (B, k)), so a modal basis forms the components per mode
    once (:attr:`ModalBasis.stress_components`).
    """

    def stress_components(self, u: np.ndarray) -> np.ndarray:
        """Linear stress components (B, C, k) [Pa] of displacements ``u`` (B, n_dof, k)."""
        ...

    def stress_of_components(self, c: np.ndarray) -> np.ndarray:
        """Stress magnitude (B, k) [Pa] of components ``c`` (B, C, k)."""
        ...


@dataclass(frozen=True)
class ModalBasis:
    """The modal data the load cases need, taken from a structural model (batch axis first).

    Attributes
    ----------
    omega : ndarray (B, n)
        Natural frequencies [rad/s].
    shapes : ndarray (B, n_dof, n)
        Mass-normalized mode shapes.
    coupling : ndarray (B, n)
        Modal participation in rigid heave ``L = Phi^T M r`` [kg^(1/2)], from the model's
        :meth:`~fuzzywing.structure.base.StructuralModel.inertia_loads` (``-M r a``).
    tip : ndarray (B, n)
        Tip deflection per unit modal coordinate [m].

    """

    model: StructuralModel
    omega: np.ndarray
    shapes: np.ndarray
    coupling: np.ndarray
    tip: np.ndarray

    def at_station(self, y: np.ndarray | float) -> np.ndarray:
        """Mode values at span station ``y`` [m] (B, n) [m per unit modal coordinate]."""
        return np.einsum("bd,bdn->bn", self.model.station_vector(y), self.shapes)

    @cached_property
    def stress_components(self) -> np.ndarray | None:
        """Linear stress components of each mode (B, C, n) [Pa per unit modal coordinate].

        From the structural model's ``stress_components`` (the finite-element wing's stresses
        at its C recovery points), or ``None`` for a model without them. Formed once per
        basis: the components of a modal history are then the small product with ``q``.
        """
        if not isinstance(self.model, ComponentStress):
            return None
        return np.asarray(self.model.stress_components(self.shapes), dtype=float)

    def stress(self, q: np.ndarray) -> np.ndarray:
        """Stress magnitude (B, k) [Pa] of modal histories ``q`` (B, n, k).

        With :attr:`stress_components` the components of every time are ``C_modes q`` and
        only the magnitude is formed per time; otherwise the model's stress of ``Phi q``.
        """
        comp = self.stress_components
        if comp is None:
            return np.asarray(self.model.stress(np.einsum("bdn,bnk->bdk", self.shapes, q)))
        # einsum, not matmul: BLAS would start its threads for these (C, n) x (n, k) products
        # and a busy machine makes them cost more than the work
        model = cast(ComponentStress, self.model)  # it has components, so it is one
        return np.asarray(model.stress_of_components(np.einsum("bcn,bnk->bck", comp, q)))

    def displacement(self, r: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``r @ Phi q`` for a selector ``r`` (B, n_dof): (B, k) [m]."""
        return np.einsum("bd,bdn,bnk->bk", r, self.shapes, q)

    def signed_stress_coefficients(self) -> np.ndarray:
        """Signed modal stress coefficients (B, 1, n) [Pa] at the wing's critical point.

        The structural model reports stress magnitudes only. A magnitude is positively
        homogeneous, so ``|s_i| = stress(phi_i)`` exactly; the relative signs come from probing
        pairs of modes scaled to equal stress, ``stress(phi_r/s_r +- phi_j/s_j)``, against the
        mode ``r`` of largest stress (same sign when the sum is the larger). With one mode this
        is exact; with several it assumes one critical point shared by the modes.
        """
        b, _, n = self.shapes.shape
        mag = np.asarray(self.model.stress(self.shapes))  # (B, n)
        coef = mag.copy()
        if n > 1:
            ref = np.argmax(mag, axis=1)
            rows = np.arange(b)
            safe = np.where(mag > 0, mag, 1.0)
            unit = self.shapes / safe[:, None, :]
            ur = unit[rows, :, ref]  # (B, n_dof)
            plus = np.asarray(self.model.stress(ur[:, :, None] + unit))
            minus = np.asarray(self.model.stress(ur[:, :, None] - unit))
            coef = np.where(plus >= minus, mag, -mag)
        return coef[:, None, :]


def modal_basis(model: StructuralModel, n: int, modes: ModalResult | None = None) -> ModalBasis:
    """Return the first ``n`` modes of ``model`` as a :class:`ModalBasis`.

    Parameters
    ----------
    model : StructuralModel
        The structural model (batch B).
    n : int
        Number of modes, >= 1.
    modes : ModalResult, optional
        Precomputed modes (at least ``n``); computed with ``model.modes(n)`` otherwise.

    """
    if n < 1:
        raise DomainError(f"number of modes must be >= 1, got {n}", quantity="modes")
    res = model.modes(n) if modes is None else modes.truncate(n)
    shapes = np.asarray(res.shapes)
    inertia = np.asarray(model.inertia_loads(np.ones(model.batch)))  # -M r
    coupling = -np.einsum("bdn,bd->bn", shapes, inertia)
    tip = np.einsum("bd,bdn->bn", np.asarray(model.tip_vector), shapes)
    return ModalBasis(model=model, omega=np.asarray(res.omega), shapes=shapes, coupling=coupling,
                      tip=tip)


def half_airplane_mass(model: StructuralModel, params: Mapping[str, Any],
                       options: Mapping[str, Any]) -> np.ndarray:
    """Mass of half the airplane [kg] (B,): half the gross weight over g.

    The gross weight is the trim's (:func:`fuzzywing.analysis.trim.gross_weight`): the
    problem's ``masses.gross_weight`` when stated, otherwise two half wings plus the additional
    masses under the ``additional_masses`` reading.
    """
    from fuzzywing.analysis.trim import gross_weight
    from fuzzywing.units import G0

    return np.asarray(gross_weight(model, params, options), dtype=float) / (2.0 * G0)


def expm_small(a: np.ndarray) -> np.ndarray:
    """Matrix exponential of a small dense matrix by scaling and squaring of a Taylor series.

    ``a`` is scaled by ``2^-s`` to a 1-norm below 1/2, the series is summed to degree 18
    (truncation below ``0.5^19 / 19! ~ 1e-23`` relative) and squared ``s`` times (Moler & Van
    Loan, "Nineteen dubious ways...", SIAM Review 45, 2003, method 3). For the matrices of the
    load cases (tens of rows) this is much cheaper than a general-purpose routine.
    """
    a = np.asarray(a, dtype=float)
    norm = float(np.abs(a).sum(axis=0).max()) if a.size else 0.0
    s = max(0, int(np.ceil(np.log2(norm / 0.5)))) if norm > 0.5 else 0
    x = a / 2.0**s
    n = a.shape[0]
    out = np.eye(n)
    for k in range(18, 0, -1):  # Horner: I + x/1 (I + x/2 (I + ...))
        out = np.eye(n) + (x @ out) / k
    for _ in range(s):
        out = out @ out
    return out


def max_stress(stress: StressRecovery, q: np.ndarray, chunk: int = 256) -> np.ndarray:
    """Maximum over time of the stress magnitude of modal histories ``q`` (B, n, k) [Pa].

    Equal to ``stress_history(stress, q).max(axis=1)`` but evaluates the structural model's
    stress at few times: a stress magnitude that is a seminorm of the displacement (the largest
    principal-stress magnitude of a linear stress recovery is) obeys
    ``s(sum_i q_i phi_i) <= sum_i |q_i| s(phi_i)``, so the times are visited in decreasing
    order of that bound and the search stops when the bound of the next one is below the best
    value found. The result is exact, not an estimate.
    """
    if not callable(stress):
        return stress_history(stress, q).max(axis=1)
    b, n, k = q.shape
    per_mode = stress_history(stress, np.broadcast_to(np.eye(n), (b, n, n)).copy())  # (B, n)
    bound = np.einsum("bn,bnk->bk", per_mode, np.abs(q))
    rows = np.arange(b)
    # a tighter bound about the direction d of the largest bound: q = a d + r gives
    # s(q) <= |a| s(d) + sum_i |r_i| s(phi_i) for any a (least squares here)
    d = q[rows, :, np.argmax(bound, axis=1)]  # (B, n)
    s_d = stress_history(stress, d[:, :, None])[:, 0]
    dd = np.maximum(np.einsum("bn,bn->b", d, d), np.finfo(float).tiny)
    a = np.einsum("bn,bnk->bk", d, q) / dd[:, None]
    rest = q - a[:, None, :] * d[:, :, None]
    bound = np.minimum(bound, np.abs(a) * s_d[:, None]
                       + np.einsum("bn,bnk->bk", per_mode, np.abs(rest)))
    order = np.argsort(-bound, axis=1)
    best = s_d.copy()  # d is one of the states
    pos = 0
    while pos < k:
        if np.all(bound[rows, order[:, pos]] <= best * (1.0 + 1e-12)):
            break
        idx = order[:, pos:pos + chunk]
        vals = stress_history(stress, np.take_along_axis(q, idx[:, None, :], axis=2))
        best = np.maximum(best, vals.max(axis=1))
        pos += chunk
        chunk *= 2
    return best


def linear_recursion(ad: np.ndarray, b0: np.ndarray, b1: np.ndarray,
                     u: np.ndarray) -> np.ndarray | None:
    """States of ``s_{k+1} = A_d s_k + B_0 u_k + B_1 u_{k+1}`` from ``s_0 = 0``.

    ``A_d`` is diagonalized once and each eigen-coordinate is a first-order recursion run by
    ``scipy.signal.lfilter``; of a complex-conjugate pair only one is run (the states are real).

    Parameters
    ----------
    ad : ndarray (ns, ns)
        Step matrix.
    b0, b1 : ndarray (ns, m)
        Input matrices of the step's start and end.
    u : ndarray (m, k)
        Input samples.

    Returns
    -------
    ndarray (ns, k) or None
        The states, or ``None`` when ``A_d`` is not safely diagonalizable (defective).

    """
    lam, vec = np.linalg.eig(ad)
    if np.linalg.cond(vec) > 1e8:
        return None
    vin0 = np.linalg.solve(vec, b0)
    vin1 = np.linalg.solve(vec, b1)
    keep = lam.imag >= 0.0
    drive = vin0[keep] @ u[:, :-1] + vin1[keep] @ u[:, 1:]  # (nk, k-1)
    lk = lam[keep]
    xi = np.zeros((lk.size, u.shape[1]), dtype=complex)
    for j, lj in enumerate(lk):
        if lj.imag == 0.0:
            xi[j, 1:] = scipy.signal.lfilter([1.0], [1.0, -lj.real], drive[j].real)
        else:
            xi[j, 1:] = scipy.signal.lfilter([1.0], [1.0, -lj], drive[j])
    weight = np.where(lk.imag > 0.0, 2.0, 1.0)  # a pair contributes twice the real part
    vw = np.ascontiguousarray(vec[:, keep] * weight)
    return vw.real @ np.ascontiguousarray(xi.real) - vw.imag @ np.ascontiguousarray(xi.imag)
