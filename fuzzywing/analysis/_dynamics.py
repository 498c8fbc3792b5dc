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

from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import ModalResult, StructuralModel

__all__ = [
    "ModalBasis",
    "StressRecovery",
    "batch_param",
    "batch_size",
    "gear_modal_data",
    "half_airplane_mass",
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
    from fuzzywing.analysis.weights import gross_weight
    from fuzzywing.units import G0

    return np.asarray(gross_weight(model, params, options), dtype=float) / (2.0 * G0)
