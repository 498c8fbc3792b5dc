r"""Piston theory of first, second and third order for thin symmetric sections.

Lighthill (1953) and Ashley & Zartarian (1956): the pressure on a surface moving with normal
velocity ``v_n`` into the fluid is that on a piston in a tube,

.. math:: p - p_\infty = \rho a^2 \left[\frac{v_n}{a} + \frac{\gamma+1}{4}
          \left(\frac{v_n}{a}\right)^2
          + \frac{\gamma+1}{12}\left(\frac{v_n}{a}\right)^3\right]

truncated after the first, second or third term. For a section of half-thickness ``g(x)`` with
mid-surface displacement ``z_m(x, y, t)`` the upper surface pushes the fluid with
``U g' + v`` and the lower with ``U g' - v``, where ``v = dz_m/dt + U dz_m/dx``. The net upward
pressure (lower minus upper), linearised in the motion about the thickness-induced state, is

.. math:: \Delta p = -2 \rho a \, v \, \phi(x), \qquad
          \phi = 1 + \frac{\gamma+1}{2} M g' + \frac{\gamma+1}{4} M^2 g'^2

(the last term for third order only). Terms quadratic in the motion cancel between the two
surfaces; the product of thickness and motion survives and moves the aerodynamic centre.

On the structural model's aerodynamic points (:class:`~fuzzywing.structure.base.AeroSurface`)
the point force is ``f = Delta p * area``. In modal coordinates ``q`` (shapes with ``w``,
``dw/dx`` at the points), with ``U = M a`` at fixed air data, the generalized aerodynamic force is
``-K_a(M) q - D_a(M) q'`` with

.. math:: K_a = 2 \rho a^2 \sum_k M^{k+1} S_k, \quad D_a = 2 \rho a \sum_k M^k D_k,
          \quad (S_k)_{ij} = \sum_p c_k A_p g_p'^k w_{pi} w_{x,pj}, \quad
          (D_k)_{ij} = \sum_p c_k A_p g_p'^k w_{pi} w_{pj},

polynomials in ``M``, so a Mach sweep only re-weights precomputed matrices.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import AeroSurface

__all__ = [
    "PISTON_ORDERS",
    "PistonMatrices",
    "generalized_matrices",
    "nonlinear_pressure_jump",
    "point_forces",
    "steady_force_coefficients",
    "thickness_coefficients",
    "thickness_factor",
]

#: Orders of piston theory implemented.
PISTON_ORDERS = (1, 2, 3)


def thickness_coefficients(order: int, gamma: Any) -> tuple[Any, ...]:
    """Coefficients ``c_k`` of ``phi = sum_k c_k (M g')^k`` for piston theory of ``order``.

    From the derivative of the pressure series above with respect to ``v_n``: ``1``,
    ``2 (gamma+1)/4 = (gamma+1)/2`` and ``3 (gamma+1)/12 = (gamma+1)/4``. ``gamma`` may be a
    float or an array; so are the coefficients.
    """
    if order not in PISTON_ORDERS:
        raise DomainError(f"piston theory order must be one of {PISTON_ORDERS}, found {order!r}",
                          quantity="piston_order")
    if order == 1:
        return (1.0,)
    if order == 2:
        return 1.0, 0.5 * (gamma + 1.0)
    return 1.0, 0.5 * (gamma + 1.0), 0.25 * (gamma + 1.0)


def _column(value: np.ndarray | float) -> np.ndarray | float:
    """A Python float as it is (one sample's factor), else an array with a trailing axis."""
    if isinstance(value, float):
        return value
    v = np.asarray(value, float)
    return v[..., None] if v.ndim else v


def thickness_factor(thickness_slope: np.ndarray, mach: np.ndarray | float, order: int,
                     gamma: float | np.ndarray) -> np.ndarray:
    """Return the factor ``phi`` of the linearised pressure at each point [-]."""
    m, g = _column(mach), _column(gamma)
    coeffs = thickness_coefficients(order, g)
    if order == 1:
        return np.ones_like(thickness_slope * m)
    mg = m * thickness_slope
    phi = 1.0 + coeffs[1] * mg  # the sum from 1, term by term
    if order == 3:
        phi = phi + coeffs[2] * mg**2
    return phi


def point_forces(surface: AeroSurface, w_dot: np.ndarray | None, wx: np.ndarray,
                 mach: np.ndarray | float, rho: np.ndarray, a: np.ndarray, order: int,
                 gamma: np.ndarray | float) -> np.ndarray:
    """Upward point forces of linearised piston theory, shape (B, P, k) [N].

    Parameters
    ----------
    surface : AeroSurface
        The aerodynamic points.
    w_dot : numpy.ndarray or None, shape (B, P, k)
        Vertical velocity of the mid-surface at the points [m/s] (``None``: steady).
    wx : numpy.ndarray, shape (B, P, k)
        Mid-surface slope ``dw/dx`` at the points [-].
    mach : float or numpy.ndarray (B,)
        Flight Mach number [-].
    rho, a : numpy.ndarray, shape (B,)
        Air density [kg/m^3] and speed of sound [m/s].
    order : int
        Order of piston theory (1, 2 or 3).
    gamma : float or numpy.ndarray (B,)
        Ratio of specific heats [-].

    """
    phi = thickness_factor(surface.thickness_slope, mach, order, gamma)  # (B, P)
    u = (np.asarray(mach, float) * a)
    u = u[:, None, None] if np.ndim(u) else u
    v = u * wx if w_dot is None else w_dot + u * wx
    return -2.0 * (rho * a)[:, None, None] * (phi * surface.area)[:, :, None] * v


def steady_force_coefficients(surface: AeroSurface, mach: np.ndarray | float, rho: np.ndarray,
                              a: np.ndarray, order: int, gamma: np.ndarray | float
                              ) -> np.ndarray:
    """Coefficients ``c`` (B, P) [N] of the steady point forces ``f = c * dw/dx``.

    ``c = -2 rho a^2 M phi A``: the steady case of :func:`point_forces`, computed once for the
    iterations of a trim.
    """
    phi = thickness_factor(surface.thickness_slope, mach, order, gamma)
    if isinstance(rho, float) and isinstance(a, float) and isinstance(mach, float):
        scale: np.ndarray | float = -2.0 * (rho * (a * a)) * mach  # one sample: floats
    else:
        m = np.asarray(mach, float)
        scale = -2.0 * (rho * a**2)[:, None] * (m[:, None] if m.ndim else m)
    return scale * phi * surface.area


def nonlinear_pressure_jump(thickness_slope: np.ndarray, v: np.ndarray, mach: float, a: float,
                            rho: float, order: int, gamma: float) -> np.ndarray:
    """Net upward pressure (lower minus upper) of the full piston series [Pa].

    ``v`` is the motion's normal velocity ``dz/dt + U dz/dx`` [m/s]; used to check the
    linearisation (its derivative in ``v`` at ``v = 0`` is ``-2 rho a phi``).
    """
    coeffs = (1.0, 0.25 * (gamma + 1.0), (gamma + 1.0) / 12.0)[:order]
    u = mach * a

    def p(vn: np.ndarray) -> np.ndarray:
        r = vn / a
        return np.asarray(rho * a**2 * sum(c * r ** (k + 1) for k, c in enumerate(coeffs)))

    upper = p(u * thickness_slope + v)
    lower = p(u * thickness_slope - v)
    return lower - upper


@dataclass(frozen=True)
class PistonMatrices:
    """Generalized aerodynamic stiffness and damping of piston theory as polynomials in ``M``.

    Attributes
    ----------
    stiffness_terms : numpy.ndarray, shape (B, K, n, n)
        ``S_k``: ``K_a(M) = 2 rho a^2 sum_k M^(k+1) S_k`` [m^2 per generalized unit].
    damping_terms : numpy.ndarray, shape (B, K, n, n)
        ``D_k``: ``D_a(M) = 2 rho a sum_k M^k D_k``.

    """

    stiffness_terms: np.ndarray
    damping_terms: np.ndarray

    def stiffness(self, mach: np.ndarray | float, rho: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Generalized aerodynamic stiffness ``K_a(M)``, shape (B, n, n)."""
        m = np.broadcast_to(np.asarray(mach, float), rho.shape)
        powers = m[:, None] ** np.arange(1, self.stiffness_terms.shape[1] + 1)[None, :]
        return 2.0 * (rho * a**2)[:, None, None] * np.einsum("bk,bkij->bij", powers,
                                                             self.stiffness_terms)

    def damping(self, mach: np.ndarray | float, rho: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Generalized aerodynamic damping ``D_a(M)``, shape (B, n, n)."""
        m = np.broadcast_to(np.asarray(mach, float), rho.shape)
        powers = m[:, None] ** np.arange(self.damping_terms.shape[1])[None, :]
        return 2.0 * (rho * a)[:, None, None] * np.einsum("bk,bkij->bij", powers,
                                                          self.damping_terms)


def generalized_matrices(surface: AeroSurface, w: np.ndarray, wx: np.ndarray, order: int,
                         gamma: np.ndarray | float) -> PistonMatrices:
    """Project piston theory on shapes with ``w``, ``wx`` (B, P, n) at the surface points."""
    g = _column(gamma)  # a float as it is (one sample), else a column (B, 1)
    coeffs = thickness_coefficients(order, g)
    area, slope = surface.area, surface.thickness_slope
    # the weights c_k A_p g_p'^k, (B, K, P), written in place; the first is the area itself
    wk = np.empty((area.shape[0], order, area.shape[-1]))
    wk[:, 0] = area
    for k in range(1, order):
        np.multiply(coeffs[k] * area, slope if k == 1 else slope**k, out=wk[:, k])
    wt = w.swapaxes(1, 2)[:, None]  # (B, 1, n, P)
    weighted = wt * wk[:, :, None, :]  # (B, K, n, P)
    return PistonMatrices(np.matmul(weighted, wx[:, None]), np.matmul(weighted, w[:, None]))
