"""Element kinematics, vectorized over elements: constant-strain triangle, shear panel, bar.

Every element is described by a strain-displacement operator, so that its stiffness matrix is
``modulus * design_variable * measure * B^T C B`` and its stresses follow from the same ``B``:

- **Constant-strain triangle** (membrane, plane stress; Turner, Clough, Martin & Topp 1956):
  strains ``(eps_x, eps_y, gamma_xy) = B d`` with ``d = (u1, v1, w1, ..., w3)``, measure = area,
  ``C = (Da + nu Db) / (1 - nu^2)`` so the stiffness is linear in ``nu`` apart from the factor.
- **Shear panel** (web between a top-cover edge ``i-j`` and the mid-plane below it): one shear
  strain, ``gamma = (s_i/b_i + s_j/b_j)/2 + (wbar_j - wbar_i)/a``, with ``s`` the top nodes'
  displacement along the edge (zero at the mid-plane by symmetry), ``b`` the panel heights
  (half the local depth), ``a`` the edge length and ``wbar`` the mean of the top and mid-plane w
  at each end; measure = panel area ``a (b_i + b_j)/2``. Constant shear flow, zero strain in
  every rigid-body motion of the panel (also when tapered) and exact in pure shear.
- **Bar** (pin-jointed: caps along the top of every web, posts from every web node down to the
  mid-plane): axial strain ``eps = g . d``, measure = length.

The cover is faceted: each triangle is flat in its own (slightly inclined) plane, and its membrane
strains and those of the caps involve u, v and w through the facet and bar slopes, so that every
rigid motion of the half model (heave, pitch, roll) is strain-free.
"""

from __future__ import annotations

import numpy as np

__all__ = ["D_A", "D_B", "bar_operator", "cst_operator", "post_operator", "principal_max",
           "shear_panel_operator"]

#: Plane-stress constitutive matrix C = (D_A + nu D_B) / (1 - nu^2) (per unit Young's modulus).
D_A = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.5]])
D_B = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -0.5]])


def cst_operator(x: np.ndarray, y: np.ndarray, z: np.ndarray | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Strain operators and areas of constant-strain triangles.

    Parameters
    ----------
    x, y : numpy.ndarray
        (n, 3) node coordinates in plan [m], counter-clockwise (positive signed area).
    z : numpy.ndarray, optional
        (n, 3) node heights [m]. The facet is flat in its own plane; to first order in its
        slopes ``(z_x, z_y)`` its membrane strains are
        ``eps_x = u_x + z_x w_x``, ``eps_y = v_y + z_y w_y``,
        ``gamma_xy = u_y + v_x + z_x w_y + z_y w_x`` (shallow-shell membrane strains), which
        vanish in every rigid motion of the inclined facet.

    Returns
    -------
    B : numpy.ndarray
        (n, 3, 9) strain-displacement matrices [1/m], DOFs ``(u1, v1, w1, ..., u3, v3, w3)``.
    area : numpy.ndarray
        (n,) plan areas [m^2].

    """
    bi = np.roll(y, -1, axis=1) - np.roll(y, -2, axis=1)  # y_j - y_k
    ci = np.roll(x, -2, axis=1) - np.roll(x, -1, axis=1)  # x_k - x_j
    area = 0.5 * (x[:, 0] * bi[:, 0] + x[:, 1] * bi[:, 1] + x[:, 2] * bi[:, 2])
    B = np.zeros((x.shape[0], 3, 9))
    B[:, 0, 0::3] = bi
    B[:, 1, 1::3] = ci
    B[:, 2, 0::3] = ci
    B[:, 2, 1::3] = bi
    if z is not None:
        zx = (bi * z).sum(axis=1, keepdims=True) / (2.0 * area[:, None])
        zy = (ci * z).sum(axis=1, keepdims=True) / (2.0 * area[:, None])
        B[:, 0, 2::3] = zx * bi
        B[:, 1, 2::3] = zy * ci
        B[:, 2, 2::3] = zx * ci + zy * bi
    B /= (2.0 * area)[:, None, None]
    return B, area


def shear_panel_operator(xi: np.ndarray, yi: np.ndarray, bi: np.ndarray, xj: np.ndarray,
                         yj: np.ndarray, bj: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Shear-strain operators and areas of panels from top edges ``i-j`` to the mid-plane.

    Parameters
    ----------
    xi, yi, xj, yj : numpy.ndarray
        (n,) plan coordinates of the top edge's ends [m].
    bi, bj : numpy.ndarray
        (n,) panel heights at the two ends (top cover to mid-plane) [m].

    Returns
    -------
    g : numpy.ndarray
        (n, 8) operator [1/m] on ``(u_i, v_i, w_i, u_j, v_j, w_j, wmid_i, wmid_j)``.
    area : numpy.ndarray
        (n,) panel areas [m^2].

    """
    dx, dy = xj - xi, yj - yi
    a = np.hypot(dx, dy)
    ex, ey = dx / a, dy / a
    g = np.zeros((a.size, 8))
    g[:, 0], g[:, 1] = 0.5 * ex / bi, 0.5 * ey / bi
    g[:, 3], g[:, 4] = 0.5 * ex / bj, 0.5 * ey / bj
    g[:, 2] = g[:, 6] = -0.5 / a
    g[:, 5] = g[:, 7] = 0.5 / a
    return g, 0.5 * a * (bi + bj)


def bar_operator(xi: np.ndarray, yi: np.ndarray, zi: np.ndarray, xj: np.ndarray,
                 yj: np.ndarray, zj: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Axial-strain operators and lengths of bars (caps) between points ``i`` and ``j``.

    Returns
    -------
    g : numpy.ndarray
        (n, 6) operator [1/m] on ``(u_i, v_i, w_i, u_j, v_j, w_j)``.
    length : numpy.ndarray
        (n,) bar lengths [m].

    """
    d = np.stack([xj - xi, yj - yi, zj - zi], axis=1)
    length = np.linalg.norm(d, axis=1)
    e = d / length[:, None]
    g = np.concatenate([-e, e], axis=1) / length[:, None]
    return g, length


def post_operator(height: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Axial-strain operators and lengths of vertical posts.

    Returns
    -------
    g : numpy.ndarray
        (n, 2) operator [1/m] on ``(w_top, w_mid)``.
    length : numpy.ndarray
        (n,) post lengths [m] (= ``height``).

    """
    g = np.stack([1.0 / height, -1.0 / height], axis=1)
    return g, height


def principal_max(sx: np.ndarray, sy: np.ndarray, txy: np.ndarray) -> np.ndarray:
    """Largest principal stress magnitude of plane-stress states [same unit as the input]."""
    centre = 0.5 * (sx + sy)
    radius = np.sqrt((0.5 * (sx - sy)) ** 2 + txy**2)
    return np.abs(centre) + radius
