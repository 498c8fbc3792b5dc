"""The linear state-space model of the gust response and the decompositions both approaches share.

:func:`gust_model` assembles ``s' = A s + B f_g`` from modal data at the structural model's
surface points (strip aerodynamics with optional Wagner/Kussner lag states, the model of
:mod:`fuzzywing.analysis.gust`); :func:`_stacked_eig` diagonalizes the stack of state matrices
once for the discrete gust and the power-spectral response, and :func:`_delay_groups` gathers
the points by gust arrival time. Every array has the batch axis first, and every sample's
entries come from that sample's own data only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numba
import numpy as np

from fuzzywing.analysis._dynamics import batch_param, batch_size, modal_data
from fuzzywing.analysis.gust.aero import KUSSNER, WAGNER, lift_slope
from fuzzywing.exceptions import DomainError

__all__ = ["EIG_COND_MAX", "GustModel", "gust_model"]

#: Largest condition number of a sample's eigenvector matrix for which its responses are formed
#: by modal superposition; a sample above it (a nearly defective state matrix) takes the
#: direct state recursion and linear solves. 1e8 keeps the superposition's error, about the
#: condition number times the unit roundoff, near 1e-8 relative at worst.
EIG_COND_MAX = 1e8


@dataclass(frozen=True)
class GustModel:
    """Linear state-space model of the gust response, one sample per leading index.

    ``s' = A s + B f_g(t)``, where ``f_g`` (n_x) is the quasi-steady gust force vector
    ``(q a / V) sum_p A_p b_p w_g(t - tau_p)`` and ``s`` begins with the generalized coordinates
    ``x = (h, q)`` (or ``q`` without plunge) and their rates.

    Attributes
    ----------
    a : ndarray (B, ns, ns)
        State matrix [1/s].
    b : ndarray (B, ns, n_x)
        Input matrix of the gust force vector: ``M^-1`` (times the Kussner function's
        initial value) in the rate rows, the lag rates [1/s] in the Kussner lag rows.
    gust_weights : ndarray (B, n_x, P)
        ``(q a / V) A_p b_p``: f_g = gust_weights @ w_g(t - tau) [N s/m per DOF].
    delay : ndarray (B, P)
        Gust arrival delays ``tau_p`` [s].
    n_x : int
        Number of generalized coordinates.
    rigid_body : bool
        Whether the first coordinate is the rigid plunge.
    omega : ndarray (B, n)
        Structural natural frequencies of the modes [rad/s].

    """

    a: np.ndarray
    b: np.ndarray
    gust_weights: np.ndarray
    delay: np.ndarray
    n_x: int
    rigid_body: bool
    omega: np.ndarray
    #: Work shared by the two approaches: the stacked eigen-decomposition of ``a`` and the
    #: delay groups, each formed once.
    _cache: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False)


def _stacked_eig(model: GustModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues (B, ns) [1/s], eigenvectors (B, ns, ns) of ``model.a`` and where they serve.

    ``numpy.linalg.eig`` of the stack (LAPACK's ``geev`` of each matrix on its own), computed
    once per model: the discrete gust's step matrix ``exp(A dt)`` has the same eigenvectors and
    the eigenvalues ``exp(lambda dt)``, and the frequency response is a sum over the same modes.
    The third array (B,) bool marks the samples whose eigenvector matrix has a condition number
    of at most :data:`EIG_COND_MAX`; the others take the direct routines.
    """
    if "eig" not in model._cache:
        model._cache["eig"] = _eig(model.a)
    return model._cache["eig"]


def _eig(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stacked eigen-decomposition of ``a`` (B, n, n) and the samples it serves (see above)."""
    lam, vec = np.linalg.eig(a)
    with np.errstate(all="ignore"):
        cond = np.linalg.cond(vec)
    return lam, vec, np.isfinite(cond) & (cond <= EIG_COND_MAX)


def _delay_groups(model: GustModel) -> tuple[np.ndarray, np.ndarray]:
    """Distinct gust delays of every sample and the summed gust weights of each.

    Returns the delays (B, G) [s], ascending from each sample's first, and the summed gust
    weights (B, nx, G) [N s/m], G the largest number of distinct delays of a sample. A sample
    with fewer groups is padded at the end with delay 0 and weight 0: its padded groups add
    exact zeros after its own, so its sums do not change. The weights of a group are summed in
    the order of the points.
    """
    if "groups" in model._cache:
        return model._cache["groups"]
    delay = model.delay
    b, p = delay.shape
    order = np.argsort(delay, axis=1, kind="stable")
    ranked = np.take_along_axis(delay, order, axis=1)
    first = np.ones((b, p), dtype=bool)
    first[:, 1:] = ranked[:, 1:] != ranked[:, :-1]
    group_sorted = np.cumsum(first, axis=1) - 1
    ng = int(group_sorted[:, -1].max()) + 1
    group = np.empty((b, p), dtype=np.intp)
    np.put_along_axis(group, order, group_sorted, axis=1)
    tau = np.zeros((b, ng))
    rows, cols = np.nonzero(first)
    tau[rows, group_sorted[rows, cols]] = ranked[rows, cols]
    flat = (np.arange(b)[:, None] * ng + group).ravel()
    wts = np.stack([np.bincount(flat, weights=model.gust_weights[:, i, :].ravel(),
                                minlength=b * ng).reshape(b, ng)
                    for i in range(model.n_x)], axis=1)
    model._cache["groups"] = (tau, wts)
    return tau, wts


def _leading_edge_delay(x: np.ndarray, y: np.ndarray, speed: np.ndarray) -> np.ndarray:
    """Gust arrival delay of each point's strip [s]: x of the foremost point of the strip / V.

    A strip is the set of points within a spanwise tolerance of the point (half the mean spacing
    of the points' stations); delays are relative to the first point reached.

    Parameters
    ----------
    x, y : ndarray (B, P)
        Chordwise position (aft positive) and span station of the points [m].
    speed : ndarray (B,)
        Flight speed [m/s].

    """
    out = np.empty(np.shape(x))
    _strip_delays(np.ascontiguousarray(x, float), np.ascontiguousarray(y, float),
                  np.ascontiguousarray(speed, float), out)
    return out


# error_model='numpy': a zero speed gives inf or NaN, as the array division would
@numba.njit(cache=True, nogil=True, error_model="numpy")
def _strip_delays(x: np.ndarray, y: np.ndarray, speed: np.ndarray, out: np.ndarray) -> None:
    """:func:`_leading_edge_delay` written into ``out`` (B, P): the (P, P) search per sample.

    Compiled: every sample of a batch of designs has its own layout, and the search is a
    double loop over the points.
    """
    b, p = x.shape
    xle = np.empty(p)
    for s in range(b):
        lo, hi = np.inf, -np.inf
        for i in range(p):
            lo = min(lo, y[s, i])
            hi = max(hi, y[s, i])
        ptp = hi - lo
        tol = 0.5 * ptp / max(np.sqrt(p), 1.0) if ptp > 0 else np.inf
        first = np.inf
        for i in range(p):
            lead = np.inf
            for j in range(p):
                if abs(y[s, i] - y[s, j]) <= tol and x[s, j] < lead:
                    lead = x[s, j]
            xle[i] = lead
            first = min(first, lead)
        for i in range(p):
            out[s, i] = (xle[i] - first) / speed[s]


def gust_model(
    *,
    density: float | np.ndarray,
    speed: float | np.ndarray,
    mach: float | np.ndarray,
    area: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    w_shapes: np.ndarray,
    wx_shapes: np.ndarray,
    omega: np.ndarray,
    chord: float | np.ndarray,
    mass: float | np.ndarray | None = None,
    coupling: np.ndarray | None = None,
    damping: float | np.ndarray = 0.0,
    aero: str = "unsteady",
) -> GustModel:
    """Assemble the gust state-space model from modal data at the surface points.

    Parameters
    ----------
    density, speed, mach : float or ndarray (B,)
        Air density [kg/m^3], flight speed [m/s], Mach number [-] of the gust condition.
    area, x, y : ndarray (B, P)
        Planform area [m^2], chordwise position [m] and span station [m] of the points.
    w_shapes, wx_shapes : ndarray (B, P, n)
        Mode values at the points: upward displacement [m] and slope dw/dx [1/m] per unit modal
        coordinate.
    omega : ndarray (B, n) or (n,)
        Natural frequencies [rad/s], > 0 (a restrained "rigid" wing is a mode of its spring).
    chord : float or ndarray (B,)
        Reference (mean aerodynamic) chord [m] of the reduced time.
    mass, coupling : optional
        Total mass in rigid plunge [kg] and modal participation ``Phi^T M r`` (B, n)
        [kg^(1/2)]; with ``mass`` the rigid plunge is a coordinate, without it the wing is
        clamped.
    damping : float or ndarray (B,)
        Structural modal damping ratio [-].
    aero : {"unsteady", "quasi_steady"}
        Wagner/Kussner lags or none.

    Raises
    ------
    DomainError
        On non-positive density, speed, chord, area sum, mass or frequencies, or a bad ``aero``.

    """
    if aero not in ("unsteady", "quasi_steady"):
        raise DomainError(f"unknown gust aerodynamics {aero!r}; available: quasi_steady, "
                          "unsteady", quantity="aero")
    area = np.atleast_2d(np.asarray(area, dtype=float))
    n = np.shape(omega)[-1]
    b = batch_size(density, speed, mach, chord, mass, damping, area,
                   None if np.ndim(omega) < 2 else omega)
    rho = batch_param("density", density, b, positive=True)
    v = batch_param("speed", speed, b, positive=True)
    slope = lift_slope(batch_param("mach", mach, b, nonnegative=True))
    cref = batch_param("chord", chord, b, positive=True)
    zeta = batch_param("damping", damping, b, nonnegative=True)
    om = modal_data("omega", omega, b, n, positive=True)
    area = np.broadcast_to(area, (b, area.shape[-1]))
    if np.any(~np.isfinite(area)) or np.any(area < 0) or np.any(area.sum(axis=1) <= 0):
        raise DomainError("point areas must be >= 0 with a positive sum", quantity="area")
    x = np.broadcast_to(np.asarray(x, float), area.shape)
    y = np.broadcast_to(np.asarray(y, float), area.shape)
    w_shapes = np.broadcast_to(np.asarray(w_shapes, float), area.shape + (n,))
    wx_shapes = np.broadcast_to(np.asarray(wx_shapes, float), area.shape + (n,))
    rigid = mass is not None
    nx = n + int(rigid)
    # b_p (downwash of the motion) and s_p (slope) per generalized coordinate
    bp = np.concatenate([np.ones(area.shape + (1,)), w_shapes], axis=2) if rigid else w_shapes
    sp = np.concatenate([np.zeros(area.shape + (1,)), wx_shapes], axis=2) if rigid else wx_shapes
    qa = 0.5 * rho * v**2 * slope  # q a [Pa/rad]
    d_aero = (qa / v)[:, None, None] * np.einsum("bp,bpi,bpj->bij", area, bp, bp)
    k_aero = qa[:, None, None] * np.einsum("bp,bpi,bpj->bij", area, bp, sp)
    gust_w = (qa / v)[:, None, None] * np.einsum("bp,bpi->bip", area, bp)
    # structural matrices in (h, q) or q
    m = np.zeros((b, nx, nx))
    k = np.zeros((b, nx, nx))
    c = np.zeros((b, nx, nx))
    i0 = int(rigid)
    idx = np.arange(i0, nx)
    m[:, idx, idx] = 1.0
    k[:, idx, idx] = om**2
    c[:, idx, idx] = 2.0 * zeta[:, None] * om
    if rigid:
        mt = batch_param("mass", mass, b, positive=True)
        cp = modal_data("coupling", np.zeros(n) if coupling is None else coupling, b, n)
        if np.any(np.einsum("bi,bi->b", cp, cp) >= mt):
            raise DomainError("mass must exceed the wing's modal participation sum(L_i^2)",
                              quantity="mass")
        m[:, 0, 0] = mt
        m[:, 0, 1:] = cp
        m[:, 1:, 0] = cp
    minv = np.linalg.inv(m)
    lags_w = WAGNER if aero == "unsteady" else ()
    lags_k = KUSSNER if aero == "unsteady" else ()
    nl = len(lags_w) + len(lags_k)
    ns = 2 * nx + nl * nx
    a = np.zeros((b, ns, ns))
    bmat = np.zeros((b, ns, nx))
    eye = np.eye(nx)
    a[:, :nx, nx:2 * nx] = eye
    # quasi-steady motion force F_qs = -K_a x - D_a x'  as a row block on the state (x, x')
    fqs = np.concatenate([-k_aero, -d_aero], axis=2)  # (b, nx, 2nx)
    w0 = 1.0 - sum(aj for aj, _ in lags_w)
    k0 = 1.0 - sum(aj for aj, _ in lags_k)
    # accelerations: M x'' = -K x - C x' + F_motion + F_gust
    acc = np.concatenate([-k, -c], axis=2) + w0 * fqs
    a[:, nx:2 * nx, :2 * nx] = minv @ acc
    bmat[:, nx:2 * nx] = k0 * minv
    rate = 2.0 * v / cref  # [1/s] per unit b_j of the reduced time s = 2 V t / c
    col = 2 * nx
    for aj, bj in lags_w:
        blk = slice(col, col + nx)
        a[:, nx:2 * nx, blk] = aj * minv
        a[:, blk, :2 * nx] = (bj * rate)[:, None, None] * fqs
        a[:, blk, blk] = -(bj * rate)[:, None, None] * eye
        col += nx
    for aj, bj in lags_k:
        blk = slice(col, col + nx)
        a[:, nx:2 * nx, blk] = aj * minv
        bmat[:, blk] = (bj * rate)[:, None, None] * eye
        a[:, blk, blk] = -(bj * rate)[:, None, None] * eye
        col += nx
    return GustModel(a=a, b=bmat, gust_weights=gust_w, delay=_leading_edge_delay(x, y, v),
                     n_x=nx, rigid_body=rigid, omega=om)
