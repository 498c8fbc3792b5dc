r"""Static aeroelastic trim of the symmetric pull-up: root angle of attack, tip deflection, stress.

At load factor ``n`` the two half wings carry the lift ``n W`` (``W`` the gross weight). The
half wing is pitched by the root angle of attack ``alpha_0`` (nose up, about
``surface.pitch_axis_x``) and deforms under its steady piston-theory load, which depends on the
deformation (elastic twist): with ``K`` the structural stiffness, ``A_s`` the steady
aerodynamic stiffness and ``F_a`` the load of a unit root angle,

.. math:: (K + A_s) u = \alpha_0 F_a + F_I, \qquad L(u, \alpha_0) = n W / 2 .

The system is linear: ``u = alpha_0 u_a + u_I`` with ``(K + A_s) u_a = F_a`` and
``(K + A_s) u_I = F_I``, two load cases of one matrix, after which the lift equation gives
``alpha_0`` in closed form. ``K + A_s`` is solved directly wherever that is affordable: by the
model's own solver when it has one (``model.solve_with_aero(coef, F, return_sign=True)``, with
``coef`` (B, P) the steady point forces per unit slope, ``f = coef * dw/dx``; the FE wing factorizes
the sparse matrix once per sample), else densely for small batches. For large batches of a small
model (the beam's Monte Carlo samples) the fixed-point iteration ``u <- K^{-1} (F_a - A_s u)``,
which needs only ``static_solve`` and the point maps, is faster; it converges below divergence at
the rate of the spectral radius of ``K^{-1} A_s``, which can approach one far from divergence (a
complex pair: 0.94 for the FE wing at Table 4's optimum), so the samples on which it fails are
solved directly. ``F_I`` is the inertia relief ``-n g M r`` of the wing's own mass, off by default
(the reading of Table 2; docs/example1.md). Tip deflection (``tip=``, ``[options].tip_deflection``):
``"elastic"`` (default), ``tip_vector @ u``, the elastic deflection of the model's tip point (the
beam's elastic axis, the FE wing's tip trailing-edge corner); ``"leading_edge"``, the upward
displacement of the tip's leading edge with the rigid root pitch, ``r_le @ u + alpha_0 (x_p -
x_le)`` (:func:`tip_leading_edge`; for the beam ``delta + (alpha_0 + theta_tip) C / 2``). Steady
stress ``model.stress(u)``.

Every sample gets a :attr:`TrimResult.status`: :data:`TRIMMED`; :data:`DIVERGED`, beyond static
divergence (``det(K + A_s) <= 0``: no equilibrium near the undeformed wing); :data:`NO_TRIM`, the
elastic wing's lift per unit root angle is not positive, so no nose-up angle gives the lift; or
:data:`NOT_CONVERGED` (only from ``method="iterate"``). The trim analysis warns
(:class:`TrimWarning`) with the count and reason of the samples it could not trim; their
responses are NaN.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzywing.aero.piston import steady_force_coefficients
from fuzzywing.analysis.registry import AnalysisContext, register_analysis
from fuzzywing.analysis.weights import (
    LBF,
    SLUG,
    _sample_float,
    additional_mass,
    gross_weight,
    load_factor,
    required_lift,
)
from fuzzywing.exceptions import UnknownNameError
from fuzzywing.structure.base import StructuralModel, solve_with_det_sign
from fuzzywing.units import G0

# the weights and the required lift live in fuzzywing.analysis.weights; their public names
# are the trim's too, as before that module was split off
__all__ = ["DIVERGED", "LBF", "NOT_CONVERGED", "NO_TRIM", "SLUG", "STATUS_MESSAGES",
           "TIP_DEFLECTIONS", "TRIMMED", "TrimResult", "TrimWarning", "additional_mass",
           "gross_weight", "load_factor", "required_lift", "tip_leading_edge", "trim"]

#: Largest ``B * n_dof**2`` for which :func:`trim` assembles and solves ``K + A_s`` directly.
DIRECT_LIMIT = 500_000
#: Work-array size [bytes] of one column block of the dense fall-back solve of a large batch.
DENSE_BLOCK_BYTES = 64 * 2**20

#: Trim status of a sample (:attr:`TrimResult.status`).
TRIMMED, DIVERGED, NO_TRIM, NOT_CONVERGED = 0, 1, 2, 3
STATUS_MESSAGES = {
    TRIMMED: "trimmed",
    DIVERGED: "beyond static divergence: det(K + A_s) <= 0, no equilibrium of the elastic wing",
    NO_TRIM: "no positive lift per unit root angle: no nose-up root angle gives the lift",
    NOT_CONVERGED: "the fixed-point iteration did not converge (use method='auto')",
}


#: Definitions of the trim's tip deflection (``[options].tip_deflection``; module docstring).
TIP_DEFLECTIONS = ("elastic", "leading_edge")


class TrimWarning(RuntimeWarning):
    """Some samples could not be trimmed; their trim responses are NaN."""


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
        Upward tip deflection [m], as :func:`trim`'s ``tip`` defines it.
    stress : numpy.ndarray
        Largest maximum principal stress of ``u`` [Pa].
    lift : numpy.ndarray
        Lift of the half wing [N].
    rigid_lift_fraction : numpy.ndarray
        Lift per unit root angle of the rigid wing over that of the elastic wing [-].
    nit : int
        Fixed-point iterations used.
    converged : numpy.ndarray of bool
        Whether the sample is trimmed (``status == TRIMMED``).
    status : numpy.ndarray of int
        :data:`TRIMMED`, :data:`DIVERGED`, :data:`NO_TRIM` or :data:`NOT_CONVERGED` per sample.
    method : str
        The solution method used (``"model"``, ``"direct"``, ``"iterate"``; ``"iterate"`` with
        a direct solve of the samples on which it failed when ``method="auto"``).

    """

    root_aoa: np.ndarray
    u: np.ndarray
    tip_deflection: np.ndarray
    stress: np.ndarray
    lift: np.ndarray
    rigid_lift_fraction: np.ndarray
    nit: int
    converged: np.ndarray
    status: np.ndarray
    method: str = "direct"

    @property
    def messages(self) -> list[str]:
        """The reason of :attr:`status` for every sample."""
        return [STATUS_MESSAGES[int(s)] for s in self.status]

    def summary(self) -> str:
        """One line: how many samples were trimmed, and why the others were not."""
        parts = [f"{int(np.count_nonzero(self.status == code))} of {self.status.size} samples "
                 f"{STATUS_MESSAGES[code]}" for code in (TRIMMED, DIVERGED, NO_TRIM,
                                                         NOT_CONVERGED)
                 if np.any(self.status == code)]
        return "; ".join(parts)




def tip_leading_edge(model: StructuralModel) -> tuple[np.ndarray, np.ndarray]:
    """Where the tip's leading edge is: its displacement selector and its arm to the pitch axis.

    The root angle of attack ``alpha_0`` is a rigid nose-up pitch about ``x_p =
    surface.pitch_axis_x`` (``dw/dx = -alpha_0``, so ``w = alpha_0 (x_p - x)``), and the elastic
    state adds ``r_le @ u`` there, so the tip leading edge rises by ``r_le @ u + alpha_0 arm``.

    * Beam (:class:`~fuzzywing.structure.beam.BeamWing`): ``w = h + (x_ea - x) theta`` on a
      section, with the elastic axis and the pitch axis at mid-chord and the leading edge at
      ``x = 0`` on every station (uniform chord ``C``), so ``r_le @ u = delta + theta_tip C / 2``
      (``theta_tip`` the last DOF in the beam's documented order) and ``arm = C / 2``: the tip
      chord is the root chord.
    * Finite-element wing (:class:`~fuzzywing.structure.fem.wing.FEWing`): the vertical
      displacement at the tip's leading-edge corner of the planform (``point_vector``) and
      ``arm = x_p - x_le(tip)``, the distance from the root mid-chord to the tip leading edge
      (negative on the swept wing, whose tip leading edge lies aft of the root mid-chord): for
      a tapered, swept planform neither the tip nor the root half chord is that distance.

    Parameters
    ----------
    model : StructuralModel
        The half wing (a beam or a finite-element wing).

    Returns
    -------
    selector : numpy.ndarray, shape (B, n_dof)
        ``selector @ u`` is the elastic upward displacement of the tip leading edge [m].
    arm : numpy.ndarray, shape (B,)
        ``x_p - x_le`` [m]: the rise of the tip leading edge per unit root angle [m/rad].

    Raises
    ------
    UnknownNameError
        For a structural model other than these two.

    """
    from fuzzywing.structure.beam import BeamWing
    from fuzzywing.structure.fem.wing import FEWing

    axis = np.asarray(model.surface.pitch_axis_x, dtype=float)
    if isinstance(model, BeamWing):
        selector = np.array(model.tip_vector, dtype=float)
        # DOF order w_1, w'_1, ..., w_n, w'_n, theta_1, ..., theta_n: theta_n is the tip's twist
        selector[:, -1] += 0.5 * model.chord  # x_ea - x_le: mid-chord axis, leading edge at 0
        return selector, axis.copy()  # x_le = 0
    if isinstance(model, FEWing):
        pf = model.mesh.layout.planform
        x_le = float(pf.x_le(pf.semispan))
        return model.point_vector(x_le, pf.semispan), axis - x_le
    raise UnknownNameError("structural model for the leading-edge tip deflection",
                           type(model).__name__, ["BeamWing", "FEWing"])


def trim(model: StructuralModel, lift: np.ndarray, rho: np.ndarray, a: np.ndarray,
         mach: np.ndarray, *, order: int = 2, gamma: np.ndarray | float = 1.4,
         inertia_accel: np.ndarray | None = None, rigid: bool = False, rtol: float = 1e-10,
         maxiter: int = 200, method: str = "auto", tip: str = "elastic") -> TrimResult:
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
    method : {"auto", "model", "direct", "iterate"}
        ``"model"`` hands ``K + A_s`` to the model's own solver ``model.solve_with_aero`` (the
        FE wing: one sparse LU per sample); ``"direct"`` assembles ``K + A_s`` densely
        (``n_dof`` columns through the point maps) and solves it; ``"iterate"`` runs the
        fixed-point iteration of the module docstring. ``"auto"`` takes ``"model"`` when the
        model has a solver, else ``"direct"`` while ``B n_dof^2 <= DIRECT_LIMIT``, else the
        iteration, and solves the samples on which the iteration fails directly (dense, in
        column blocks). The direct solves flag a state beyond divergence by
        ``det(K + A_s) <= 0`` (``K`` is positive definite and the first divergence flips the
        sign); a converged iteration is below divergence (spectral radius of ``K^-1 A_s`` < 1).
    tip : {"elastic", "leading_edge"}
        Tip deflection reported: the elastic deflection ``tip_vector @ u`` of the model's tip
        point, or the upward displacement of the tip leading edge with the rigid root pitch
        (:func:`tip_leading_edge`).

    Returns
    -------
    TrimResult
        NaN in the state, angle, deflection, stress and lift of every sample whose
        :attr:`TrimResult.status` is not :data:`TRIMMED`; :attr:`TrimResult.messages` says why.

    """
    if tip not in TIP_DEFLECTIONS:
        raise UnknownNameError("tip deflection", tip, list(TIP_DEFLECTIONS))
    b = model.batch
    surf = model.surface
    if b == 1:  # one sample: its air data as floats for the scalar factors (the same products)
        mach, rho, a, gamma = (_sample_float(v) for v in (mach, rho, a, gamma))
    coef2 = steady_force_coefficients(surf, mach, rho, a, order, gamma)
    coef = coef2[:, :, None]

    def aero(wx: np.ndarray) -> np.ndarray:
        return coef * wx

    f_alpha = -coef  # unit nose-up root angle: dw/dx = -1, so f = -c (B, P, 1)
    rhs = [model.point_loads(f_alpha)]
    if inertia_accel is not None:
        rhs.append(model.inertia_loads(inertia_accel)[:, :, None])
    load = rhs[0] if len(rhs) == 1 else np.concatenate(rhs, axis=2)  # (B, n_dof, 1 or 2)
    n = model.n_dof
    solver = getattr(model, "solve_with_aero", None)
    fallback = method == "auto"
    if method == "auto":
        method = ("model" if solver is not None else
                  "direct" if b * n * n <= DIRECT_LIMIT else "iterate")
    if method not in ("model", "direct", "iterate"):
        raise UnknownNameError("trim method", method, ["auto", "model", "direct", "iterate"])
    if method == "model" and solver is None:
        raise UnknownNameError("trim method", method, ["auto", "direct", "iterate"])
    status = np.empty(b, int)
    status[:] = TRIMMED
    nit = 0
    if rigid:
        u = model.static_solve(load)
    elif method == "model" and solver is not None:
        u, sign = solver(coef2, load, return_sign=True)
        status[~(sign > 0)] = DIVERGED
    elif method == "direct":
        u, sign = _dense_solve(model, coef2, aero, load, np.arange(b))
        status[~(sign > 0)] = DIVERGED
    else:
        u, done, nit = _iterate(model, aero, load, rtol, maxiter)
        status[~done] = NOT_CONVERGED
        if fallback and not done.all():
            # a slow or oscillating iteration (spectral radius of K^-1 A_s near one, possibly a
            # complex pair) or a state beyond divergence: the exact solve tells which
            idx = np.flatnonzero(~done)
            u_idx, sign = _dense_solve(model, coef2, aero, load, idx)
            u = u.copy()
            u[idx] = u_idx
            status[idx] = np.where(sign > 0, TRIMMED, DIVERGED)
    wx = model.point_slope(u)
    # lift of the deformation of each column, (B, 1 or 2); none on a rigid wing
    elastic = np.zeros((b, u.shape[2])) if rigid else np.add.reduce(aero(wx), axis=1)
    rigid_lift = np.add.reduce(f_alpha, axis=(1, 2))
    lift_alpha = rigid_lift + elastic[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        # without inertia relief there is no lift of the relief to subtract (lift - 0 is lift)
        alpha = (lift - elastic[:, 1] if u.shape[2] > 1 else lift) / lift_alpha
        fraction = rigid_lift / lift_alpha
    # below divergence the elastic lift per unit root angle is positive; where it is not, no
    # nose-up root angle produces the required lift
    status[(status == TRIMMED) & ~(lift_alpha > 0)] = NO_TRIM
    state = alpha[:, None] * u[:, :, 0] + (u[:, :, 1] if u.shape[2] > 1 else 0.0)
    bad = status != TRIMMED
    if np.count_nonzero(bad):
        alpha[bad] = np.nan
        state[bad] = np.nan
    if tip == "elastic":
        deflection = np.einsum("bd,bd->b", model.tip_vector, state)
    else:
        selector, arm = tip_leading_edge(model)
        deflection = np.einsum("bd,bd->b", selector, state) + alpha * arm
    stress = model.stress(state[:, :, None])[:, 0]
    return TrimResult(alpha, state, deflection, stress, np.where(bad, np.nan, lift), fraction, nit,
                      ~bad, status, method)


def _iterate(model: StructuralModel, aero: Any, load: np.ndarray, rtol: float, maxiter: int
             ) -> tuple[np.ndarray, np.ndarray, int]:
    """Aitken-accelerated fixed-point iteration ``u <- K^-1 (F + A_s u)`` on every sample.

    Returns the states, which samples converged (B,) and the iterations used.
    """
    b = model.batch
    u = model.static_solve(load)
    done = np.zeros(b, bool)
    prev = np.full(b, np.nan)
    nit = 0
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
    return u, done, nit


def _dense_solve(model: StructuralModel, coef: np.ndarray, aero: Any, load: np.ndarray,
                 idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Solve ``(K + A_s) u = F`` exactly for the samples ``idx``; states and det signs.

    Every sample, with work arrays (``B x P x n_dof`` for the default assembly through the
    point maps) near :data:`DENSE_BLOCK_BYTES`: the model's
    :meth:`StructuralModel.steady_aero_solve` of the steady force coefficients ``coef``
    (B, P). Otherwise ``A_s`` is assembled from the point maps in column blocks of that size,
    the maps acting on the whole batch, and solved densely on ``idx`` only.
    """
    b, n = model.batch, model.n_dof
    block = max(1, min(n, DENSE_BLOCK_BYTES // (8 * b * max(model.surface.n_points, n))))
    if idx.size == b and block >= n:
        return model.steady_aero_solve(coef, load)
    eye = np.eye(n)
    kmat, load_idx = model.stiffness_matrix()[idx], load[idx]  # copies (fancy indexing)
    for j in range(0, n, block):
        cols = np.broadcast_to(eye[:, j:j + block], (b, n, min(block, n - j)))
        kmat[:, :, j:j + block] -= model.point_loads(aero(model.point_slope(cols)))[idx]
    return solve_with_det_sign(kmat, load_idx)


@register_analysis("trim", responses={"root_aoa": "rad", "tip_deflection": "m",
                                      "stress_steady": "Pa", "trim_converged": "dimensionless"})
def trim_analysis(ctx: AnalysisContext) -> dict[str, np.ndarray]:
    """Trim the half wing in the pull-up of ``[flight]``."""
    air = ctx.air()
    opts = ctx.options
    n = load_factor(ctx.params, opts)
    relief = bool(opts["trim_inertia_relief"])
    res = trim(ctx.model, required_lift(ctx.model, ctx.params, opts), air.density,
               air.speed_of_sound, air.mach, order=int(opts["piston_order"]),
               gamma=air.gamma, inertia_accel=n * G0 if relief else None,
               tip=str(opts["tip_deflection"]))
    ctx.store["trim"] = res
    if np.count_nonzero(res.converged) < res.converged.size:
        warnings.warn(f"trim: {res.summary()}; their trim responses are NaN", TrimWarning,
                      stacklevel=2)
    return {"root_aoa": res.root_aoa, "tip_deflection": res.tip_deflection,
            "stress_steady": res.stress, "trim_converged": res.converged}
