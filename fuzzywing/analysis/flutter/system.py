"""The modal aeroelastic system of piston theory, as polynomials in the Mach number."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from fuzzywing.aero.piston import PistonMatrices, generalized_matrices
from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import ModalResult, StructuralModel

__all__ = ["AeroelasticSystem"]


def _batch_vector(value: np.ndarray | float, b: int) -> np.ndarray:
    """``value`` as a new float array (B,), broadcast when it is not one already."""
    v = np.asarray(value)
    return (v if v.shape == (b,) else np.broadcast_to(v, (b,))).astype(float)


@lru_cache(maxsize=8)
def _identity(n: int) -> np.ndarray:
    """The identity (n, n), read-only (shared between calls)."""
    out = np.eye(n)
    out.flags.writeable = False
    return out


@dataclass(frozen=True)
class AeroelasticSystem:
    """The modal aeroelastic system of a batch at fixed air data.

    Attributes
    ----------
    omega : numpy.ndarray, shape (B, n)
        Natural frequencies of the retained modes [rad/s].
    piston : PistonMatrices
        Generalized piston-theory matrices of the retained modes.
    rho, a : numpy.ndarray, shape (B,)
        Air density [kg/m^3] and speed of sound [m/s] of the flight altitude.
    damping_ratio : numpy.ndarray, shape (B,)
        Modal structural damping ratio ``zeta`` [-].

    """

    omega: np.ndarray
    piston: PistonMatrices
    rho: np.ndarray
    a: np.ndarray
    damping_ratio: np.ndarray

    def __post_init__(self) -> None:
        # the time-scaled state matrix as a polynomial in M, for fast sweeps:
        # A(M) / s = sum_j M^j A_j with s = omega_1 (well-scaled Hurwitz coefficients), written
        # in place: the lower blocks are minus the scaled stiffness and damping polynomials
        b, n = self.omega.shape
        terms = self.piston.stiffness_terms.shape[1]
        s: Any
        rho: Any
        a: Any
        zeta: Any
        if b == 1:  # one system: its scalar factors on Python floats (the same products)
            s, rho, a = float(self.omega[0, 0]), float(self.rho[0]), float(self.a[0])
            zeta = float(self.damping_ratio[0])
        else:
            s, rho, a, zeta = self.omega[:, 0], self.rho, self.a, self.damping_ratio
        c_k = 2.0 * rho * (a * a) / (s * s)
        c_d = 2.0 * rho * a / s
        if b != 1:  # the factors of the batch as columns
            c_k, c_d = c_k[:, None, None], c_d[:, None, None]
            s, zeta = s[:, None], zeta[:, None]
        sp = np.zeros((terms + 1, b, 2 * n, 2 * n))
        sp[0, :, :n, n:] = _identity(n)
        np.multiply(-c_k, self.piston.stiffness_terms.transpose(1, 0, 2, 3),
                    out=sp[1:, :, n:, :n])
        np.multiply(-c_d, self.piston.damping_terms.transpose(1, 0, 2, 3),
                    out=sp[:terms, :, n:, n:])
        ratio = self.omega / s
        # views of the diagonals of the two lower blocks: entries (n + i, i) and (n + i, n + i)
        flat = sp[0].reshape(b, 4 * n * n)
        stiff0 = flat[:, 2 * n * n::2 * n + 1][:, :n]
        damp0 = flat[:, 2 * n * n + n::2 * n + 1][:, :n]
        stiff0 -= ratio * ratio
        damp0 -= 2.0 * zeta * self.omega / s
        object.__setattr__(self, "_state_poly", sp)

    @property
    def _stiff_poly(self) -> np.ndarray:
        """``K(M) / s^2`` as a polynomial in ``M`` (T+1, B, n, n), made on first use.

        Minus the lower left block of the state polynomial (only the eigenvalue margins and
        the divergence check read it).
        """
        out: np.ndarray | None = self.__dict__.get("_stiff_cache")
        if out is None:
            n = self.n_modes
            out = -self._state_poly[:, :, n:, :n]  # type: ignore[attr-defined]
            object.__setattr__(self, "_stiff_cache", out)
        return out

    def _scaled(self, poly: np.ndarray, mach: np.ndarray | float) -> np.ndarray:
        # Horner's rule with elementwise products (a tensordot would start threaded BLAS)
        m = np.asarray(mach, float)
        m = m if m.ndim == 0 else m[:, None, None]
        out = poly[-1].copy()
        for j in range(poly.shape[0] - 2, -1, -1):
            out *= m
            out += poly[j]
        return out

    @classmethod
    def from_model(cls, model: StructuralModel, modal: ModalResult, rho: np.ndarray,
                   a: np.ndarray, *, order: int = 2, gamma: np.ndarray | float = 1.4,
                   damping_ratio: np.ndarray | float = 0.0) -> AeroelasticSystem:
        """Project piston theory of ``order`` on the modes ``modal`` of ``model``."""
        w, wx = model.point_displacement(modal.shapes)
        b = model.batch
        if b == 1 and np.size(gamma) == 1:  # one sample: the factor as a float (the same products)
            gamma = float(np.asarray(gamma, float).reshape(-1)[0])
        piston = generalized_matrices(model.surface, w, wx, order, gamma)
        if np.ndim(damping_ratio) == 0:  # the usual float option, checked as a float
            z = float(damping_ratio)
            if not (math.isfinite(z) and z >= 0):
                raise DomainError("structural damping ratio must be finite and >= 0",
                                  quantity="structural_damping")
            zeta = np.full(b, z)
        else:
            zeta = np.broadcast_to(np.asarray(damping_ratio, float), (b,)).copy()
            if np.any(~np.isfinite(zeta) | (zeta < 0)):
                raise DomainError("structural damping ratio must be finite and >= 0",
                                  quantity="structural_damping")
        return cls(modal.omega, piston, _batch_vector(rho, b), _batch_vector(a, b), zeta)

    @property
    def batch(self) -> int:
        """Number of samples ``B``."""
        return int(self.omega.shape[0])

    @property
    def n_modes(self) -> int:
        """Number of retained modes ``n``."""
        return int(self.omega.shape[1])

    def take(self, index: np.ndarray) -> AeroelasticSystem:
        """Return the sub-batch ``index``."""
        p = PistonMatrices(self.piston.stiffness_terms[index], self.piston.damping_terms[index])
        out = object.__new__(AeroelasticSystem)
        for name, value in (("omega", self.omega[index]), ("piston", p),
                            ("rho", self.rho[index]), ("a", self.a[index]),
                            ("damping_ratio", self.damping_ratio[index]),
                            ("_state_poly", self._state_poly[:, index])):  # type: ignore[attr-defined]
            object.__setattr__(out, name, value)
        return out

    def stiffness(self, mach: np.ndarray | float) -> np.ndarray:
        """``K_s + K_a(M)``, shape (B, n, n) [1/s^2]."""
        k = self.piston.stiffness(mach, self.rho, self.a)
        idx = np.arange(self.n_modes)
        k[:, idx, idx] += self.omega**2
        return k

    def damping(self, mach: np.ndarray | float) -> np.ndarray:
        """``D_s + D_a(M)``, shape (B, n, n) [1/s]."""
        d = self.piston.damping(mach, self.rho, self.a)
        idx = np.arange(self.n_modes)
        d[:, idx, idx] += 2.0 * self.damping_ratio[:, None] * self.omega
        return d

    def state_matrix(self, mach: np.ndarray | float, time_scale: np.ndarray | None = None
                     ) -> np.ndarray:
        """State matrix ``[[0, I], [-K, -D]]`` (B, 2n, 2n) [1/s].

        With ``time_scale`` ``s`` (B,) [rad/s] it is that of the time ``s t``: eigenvalues
        ``lambda / s`` (well-scaled coefficients for the Hurwitz test).
        """
        n = self.n_modes
        s = np.ones(self.batch) if time_scale is None else time_scale
        out = np.zeros((self.batch, 2 * n, 2 * n))
        out[:, :n, n:] = np.eye(n)
        out[:, n:, :n] = -self.stiffness(mach) / (s**2)[:, None, None]
        out[:, n:, n:] = -self.damping(mach) / s[:, None, None]
        return out

    def eigenvalues(self, mach: np.ndarray | float) -> np.ndarray:
        """Eigenvalues of the state matrix, (B, 2n) complex [1/s]."""
        return np.linalg.eigvals(self.state_matrix(mach))
