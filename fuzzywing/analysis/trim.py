r"""Static aeroelastic trim of the symmetric pull-up: root angle of attack, tip deflection, stress.

At load factor ``n`` the two half wings carry the lift ``n W`` (``W`` the gross weight). The
half wing is pitched by the root angle of attack ``alpha_0`` (nose up, about
``surface.pitch_axis_x``) and deforms under its steady piston-theory load, which depends on the
deformation (elastic twist): with ``K`` the structural stiffness, ``A_s`` the steady
aerodynamic stiffness and ``F_a`` the load of a unit root angle,

.. math:: (K + A_s) u = \alpha_0 F_a + F_I, \qquad L(u, \alpha_0) = n W / 2 .

The system is linear: ``u = alpha_0 u_a + u_I`` with ``(K + A_s) u_a = F_a`` solved by the
fixed-point iteration ``u <- K^{-1} (F_a - A_s u)`` (convergent below divergence, with rate
``q / q_D``), which needs only the model's ``static_solve`` and the point maps. ``F_I`` is the
inertia relief ``-n g M r`` of the wing's own mass, off by default (the reading of Table 2;
docs/example1.md). Tip deflection ``tip_vector @ u``; steady stress ``model.stress(u)``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzywing.aero.piston import steady_force_coefficients
from fuzzywing.analysis.registry import AnalysisContext, register_analysis
from fuzzywing.exceptions import UnknownNameError
from fuzzywing.structure.base import StructuralModel
from fuzzywing.units import G0

__all__ = ["TrimResult", "gross_weight", "load_factor", "required_lift", "trim"]

#: Pound-force [N] and slug [kg] (exact by definition of the avoirdupois pound, NIST SP 811).
LBF = 4.4482216152605
SLUG = LBF / 0.3048  # 1 slug = 1 lbf s^2/ft = 14.593902937... kg

_ADDITIONAL = ("masses.fuselage", "masses.engines", "masses.fuel")

#: Largest ``B * n_dof**2`` for which :func:`trim` assembles and solves ``K + A_s`` directly.
DIRECT_LIMIT = 500_000


@dataclass(frozen=True)
class TrimResult:
    """Trimmed steady state; arrays (B,) in SI unless noted.

    Attributes
    ----------
    root_aoa : numpy.ndarray
        Root angle of attack [rad].
    u : numpy.ndarray, shape (B, n_dof)
        Displacement state.
    tip_deflection : numpy.ndarray
        Upward tip deflection [m].
    stress : numpy.ndarray
        Largest maximum principal stress of ``u`` [Pa].
    lift : numpy.ndarray
        Lift of the half wing [N].
    rigid_lift_fraction : numpy.ndarray
        Lift per unit root angle of the rigid wing over that of the elastic wing [-].
    nit : int
        Fixed-point iterations used.
    converged : numpy.ndarray of bool
        Whether the iteration converged (it does not at or beyond divergence).

    """

    root_aoa: np.ndarray
    u: np.ndarray
    tip_deflection: np.ndarray
    stress: np.ndarray
    lift: np.ndarray
    rigid_lift_fraction: np.ndarray
    nit: int
    converged: np.ndarray


def additional_mass(params: Mapping[str, np.ndarray], reading: str = "slug") -> np.ndarray:
    """Fuselage, engines and fuel of Table 1 as a mass [kg] under ``reading``.

    ``"slug"``: the printed numbers are masses in slugs (the problem file stores them as lbf,
    as printed); ``"weight"``: they are weights in lbf.
    """
    total = sum(np.asarray(params[k], float) for k in _ADDITIONAL if k in params)
    if reading == "slug":
        return np.asarray(total) / LBF * SLUG
    if reading == "weight":
        return np.asarray(total) / G0
    raise UnknownNameError("additional-mass reading", reading, ["slug", "weight"])


def gross_weight(model: StructuralModel, params: Mapping[str, np.ndarray],
                 options: Mapping[str, Any]) -> np.ndarray:
    """Gross weight of the airplane [N], shape (B,).

    ``masses.gross_weight`` when the problem states it; otherwise two half wings (structure and
    attached masses) plus the additional masses of ``[masses]``.
    """
    if "masses.gross_weight" in params:
        return np.broadcast_to(np.asarray(params["masses.gross_weight"], float),
                               (model.batch,)).copy()
    wings = 2.0 * (model.structural_mass + model.attached_mass)
    extra = additional_mass(params, str(options.get("additional_masses", "slug")))
    return (wings + extra) * G0


def load_factor(params: Mapping[str, np.ndarray], options: Mapping[str, Any]) -> np.ndarray:
    """Load factor ``n`` of the pull-up: ``1 + pullup`` (default) or ``pullup``."""
    pull = np.asarray(params["flight.pullup"], float)
    return pull + 1.0 if bool(options.get("load_factor_includes_1g", True)) else pull


def required_lift(model: StructuralModel, params: Mapping[str, np.ndarray],
                  options: Mapping[str, Any]) -> np.ndarray:
    """Lift of one half wing in the pull-up, ``n W / 2`` [N], shape (B,)."""
    return 0.5 * load_factor(params, options) * gross_weight(model, params, options)


def trim(model: StructuralModel, lift: np.ndarray, rho: np.ndarray, a: np.ndarray,
         mach: np.ndarray, *, order: int = 2, gamma: np.ndarray | float = 1.4,
         inertia_accel: np.ndarray | None = None, rigid: bool = False, rtol: float = 1e-10,
         maxiter: int = 200, method: str = "auto") -> TrimResult:
    """Trim the half wing to ``lift`` (B,) [N] at air data ``rho``, ``a``, ``mach`` (B,).

    Parameters
    ----------
    model : StructuralModel
        The half wing.
    lift : numpy.ndarray
        Required lift of the half wing [N].
    rho, a, mach : numpy.ndarray
        Air density [kg/m^3], speed of sound [m/s], Mach number [-].
    order : int
        Order of piston theory.
    gamma : float or numpy.ndarray
        Ratio of specific heats [-].
    inertia_accel : numpy.ndarray or None
        Upward acceleration ``n g`` [m/s^2] whose inertia relief is included (``None``: none).
    rigid : bool
        Ignore the aeroelastic feedback (rigid-wing load on the elastic wing).
    rtol : float
        Relative tolerance of the fixed-point iteration.
    maxiter : int
        Iteration limit.
    method : {"auto", "direct", "iterate"}
        ``"direct"`` assembles ``K + A_s`` (``n_dof`` columns through the point maps) and solves
        it; ``"iterate"`` runs the fixed-point iteration of the module docstring; ``"auto"``
        takes the direct solve while ``B n_dof^2 <= DIRECT_LIMIT``. The direct solve flags a
        state beyond divergence by ``det(K + A_s) <= 0`` (the first divergence flips its sign).

    """
    b = model.batch
    surf = model.surface

    coef = steady_force_coefficients(surf, mach, rho, a, order, gamma)[:, :, None]

    def aero(wx: np.ndarray) -> np.ndarray:
        return coef * wx

    f_alpha = aero(-np.ones((b, surf.n_points, 1)))  # unit nose-up root angle: dw/dx = -1
    rhs = [model.point_loads(f_alpha)]
    if inertia_accel is not None:
        rhs.append(model.inertia_loads(inertia_accel)[:, :, None])
    load = np.concatenate(rhs, axis=2)  # (B, n_dof, 1 or 2)
    n = model.n_dof
    if method == "auto":
        method = "direct" if b * n * n <= DIRECT_LIMIT else "iterate"
    if method not in ("direct", "iterate"):
        raise UnknownNameError("trim method", method, ["auto", "direct", "iterate"])
    converged = np.ones(b, bool)
    nit = 0
    if rigid:
        u = model.static_solve(load)
    elif method == "direct":
        wx_unit = model.point_slope(np.broadcast_to(np.eye(n), (b, n, n)))
        kmat = model.stiffness_matrix() - model.point_loads(aero(wx_unit))
        sign, _ = np.linalg.slogdet(kmat)
        converged = sign > 0
        u = np.linalg.solve(kmat, load)
    else:
        u = model.static_solve(load)
        done = np.zeros(b, bool)
        prev = np.full(b, np.nan)
        for nit in range(1, maxiter + 1):  # noqa: B007 - nit is reported
            u_new = model.static_solve(load + model.point_loads(aero(model.point_slope(u))))
            step = u_new - u
            change = np.abs(step).max(axis=(1, 2))
            scale = np.abs(u_new).max(axis=(1, 2))
            # linear convergence at rate r (about q/q_D): the remaining error is r/(1-r) times
            # the last step; estimated from two steps it also extrapolates (Aitken)
            with np.errstate(divide="ignore", invalid="ignore"):
                r = change / prev
                tail = np.where(r < 0.5, r / (1.0 - r), np.inf)
                small = change <= rtol * scale
                conv = small | (np.isfinite(tail) & (change * tail <= rtol * scale))
            jump = np.where(conv & ~small & np.isfinite(tail), tail, 0.0)
            active = ~done  # samples already converged keep their state
            u = np.where(active[:, None, None], u_new + jump[:, None, None] * step, u)
            done |= conv & active
            prev = np.where(active, change, prev)
            if np.all(done | ~np.isfinite(scale)):
                break
        converged = done
    wx = model.point_slope(u)
    # lift of the deformation of each column, (B, 1 or 2); none on a rigid wing
    elastic = np.zeros((b, u.shape[2])) if rigid else aero(wx).sum(axis=1)
    rigid_lift = f_alpha.sum(axis=(1, 2))
    lift_alpha = rigid_lift + elastic[:, 0]
    lift_inertia = elastic[:, 1] if u.shape[2] > 1 else np.zeros(b)
    alpha = (lift - lift_inertia) / lift_alpha
    state = alpha[:, None] * u[:, :, 0] + (u[:, :, 1] if u.shape[2] > 1 else 0.0)
    bad = ~converged
    alpha = np.where(bad, np.nan, alpha)
    state = np.where(bad[:, None], np.nan, state)
    tip = np.einsum("bd,bd->b", model.tip_vector, state)
    stress = model.stress(state[:, :, None])[:, 0]
    return TrimResult(alpha, state, tip, stress, np.where(bad, np.nan, lift),
                      rigid_lift / lift_alpha, nit, converged)


@register_analysis("trim", responses={"root_aoa": "rad", "tip_deflection": "m",
                                      "stress_steady": "Pa", "trim_converged": "dimensionless"})
def trim_analysis(ctx: AnalysisContext) -> dict[str, np.ndarray]:
    """Trim the half wing in the pull-up of ``[flight]``."""
    air = ctx.air()
    opts = ctx.options
    n = load_factor(ctx.params, opts)
    relief = bool(opts.get("trim_inertia_relief", False))
    res = trim(ctx.model, required_lift(ctx.model, ctx.params, opts), air.density,
               air.speed_of_sound, air.mach, order=int(opts.get("piston_order", 2)),
               gamma=air.gamma, inertia_accel=n * G0 if relief else None)
    ctx.store["trim"] = res
    return {"root_aoa": res.root_aoa, "tip_deflection": res.tip_deflection,
            "stress_steady": res.stress, "trim_converged": res.converged}
