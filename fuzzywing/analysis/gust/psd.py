"""The power-spectral gust response: frequency grids, transfer functions and ``A_bar``.

``A_bar = sqrt(int |H_sigma(omega)|^2 Phi(omega) d omega)`` (von Karman ``Phi`` of unit variance)
from the frequency response of the gust model, on a grid per sample. The responses of the whole
batch come from the stacked eigen-decompositions of the state matrices (modal superposition);
a sample whose eigenvector matrix is ill-conditioned is solved directly at every frequency.
Each sample's arithmetic involves its own data only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fuzzywing.analysis._dynamics import batch_param
from fuzzywing.analysis.gust.aero import von_karman_psd
from fuzzywing.analysis.gust.model import GustModel, _delay_groups, _stacked_eig
from fuzzywing.exceptions import DomainError

__all__ = ["GustPSDResult", "frequency_grid", "psd_gust_response"]

#: Samples per block of the frequency responses (work arrays of a few MB).
_FREQ_BLOCK = 16
#: Samples per block of the direct solves (a (m, ns, ns) complex matrix stack per sample).
_SOLVE_BLOCK = 4
#: Default grid: the upper end in multiples of the highest peak (the response falls as
#: omega^-2 above it and the spectrum as omega^-5/3), the lower end in multiples of the
#: spectrum's corner frequency V / L (below it the spectrum is flat).
_TOP_PER_PEAK = 20.0
_BOTTOM_PER_CORNER = 1e-3
#: Imaginary parts of the state matrix's eigenvalues below this are not peaks [rad/s].
_PEAK_MIN = 1e-9


@dataclass(frozen=True)
class GustPSDResult:
    """Power-spectral gust response (batch axis first, SI units).

    Attributes
    ----------
    omega : ndarray (B, m)
        Frequency grid of each sample [rad/s]. A sample with fewer distinct peaks than the
        batch's widest repeats the points about its highest peak; repeated points add nothing
        to the integral.
    stress_response : ndarray (B, S, m)
        Stress per unit gust velocity at each stress point, ``H_sigma(omega)`` [Pa s/m].
    a_bar : ndarray (B,)
        RMS stress per unit RMS gust velocity, the largest over the stress points [Pa s/m].
    design_stress : ndarray (B,)
        ``U_sigma * a_bar`` [Pa].

    """

    omega: np.ndarray
    stress_response: np.ndarray
    a_bar: np.ndarray
    design_stress: np.ndarray


def frequency_grid(omega_modes: np.ndarray, omega_max: float, n_base: int = 400,
                   n_peak: int = 80, damping: float = 0.02,
                   omega_min: float | None = None) -> np.ndarray:
    """Return a frequency grid [rad/s] > 0: log-spaced, and dense near each mode.

    Parameters
    ----------
    omega_modes : ndarray
        Frequencies to refine around [rad/s] (those <= 0 are ignored).
    omega_max : float
        Last grid point [rad/s].
    n_base : int
        Log-spaced points from ``omega_min`` to ``omega_max``.
    n_peak : int
        Points about each mode, evenly over ``+-8 max(damping, 0.005)`` of its frequency.
    damping : float
        Damping ratio [-] setting the width of the refinement.
    omega_min : float, optional
        First grid point [rad/s] (default ``1e-4`` times the lowest mode).

    """
    om = np.asarray(omega_modes, float).ravel()
    om = om[om > 0]
    lo = omega_min if omega_min is not None else 1e-4 * (om.min() if om.size else 1.0)
    base = np.geomspace(lo, omega_max, n_base)  # omega = 0 is singular with a free plunge
    peaks = [w * (1.0 + np.linspace(-8, 8, n_peak) * max(damping, 0.005)) for w in om]
    grid = np.concatenate([base, *peaks]) if peaks else base
    # a fixed length for a fixed number of modes (repeated end points add nothing to the sum)
    return np.sort(np.clip(grid, lo, omega_max))


def _grid_peaks(omega: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """Peak frequencies of each sample's grid (B, w) [rad/s], padded by the largest.

    The distinct values among the natural frequencies ``omega`` (B, n) and the positive
    imaginary parts (> :data:`_PEAK_MIN`) of the state matrix's eigenvalues ``lam`` (B, ns),
    ascending, each row padded with its own largest value to the longest row's length ``w``:
    per row what ``np.pad(np.unique(...), mode="edge")`` gives, for the whole batch at once.
    """
    imag = np.where(lam.imag > _PEAK_MIN, lam.imag, np.nan)
    cand = np.sort(np.concatenate([omega, imag], axis=1), axis=1)  # NaN last
    keep = ~np.isnan(cand)
    keep[:, 1:] &= cand[:, 1:] != cand[:, :-1]
    top = np.max(np.where(keep, cand, -np.inf), axis=1)
    width = int(keep.sum(axis=1).max())
    return np.sort(np.where(keep, cand, top[:, None]), axis=1)[:, :width]


def _frequency_grids(peaks: np.ndarray, omega_max: np.ndarray, omega_min: np.ndarray,
                     n_base: int = 400, n_peak: int = 80, damping: float = 0.02) -> np.ndarray:
    """:func:`frequency_grid` of every sample (B, m) [rad/s], the batch in one pass.

    Parameters
    ----------
    peaks : ndarray (B, w)
        Frequencies > 0 to refine around [rad/s], the same number per sample.
    omega_max, omega_min : ndarray (B,)
        Last and first grid point of each sample [rad/s].
    n_base, n_peak, damping
        As in :func:`frequency_grid`.

    """
    lo = np.asarray(omega_min, dtype=float)
    hi = np.asarray(omega_max, dtype=float)
    base = np.geomspace(lo, hi, n_base, axis=1)
    spread = 1.0 + np.linspace(-8, 8, n_peak) * max(damping, 0.005)
    dense = (peaks[:, :, None] * spread).reshape(peaks.shape[0], -1)
    grid = np.concatenate([base, dense], axis=1)
    return np.sort(np.clip(grid, lo[:, None], hi[:, None]), axis=1)


def psd_gust_response(model: GustModel, *, speed: float | np.ndarray, scale: float | np.ndarray,
                      intensity: float | np.ndarray, stress_coeff: np.ndarray,
                      omega: np.ndarray | None = None) -> GustPSDResult:
    """RMS stress per unit RMS gust velocity (von Karman) and the design stress.

    Parameters
    ----------
    model : GustModel
        From :func:`~fuzzywing.analysis.gust.model.gust_model`.
    speed : float or ndarray (B,)
        Flight speed [m/s].
    scale : float or ndarray (B,)
        Scale of turbulence ``L`` [m] (Table 1: 2,500 ft).
    intensity : float or ndarray (B,)
        Design RMS gust velocity ``U_sigma`` [m/s].
    stress_coeff : ndarray (B, n) or (B, S, n)
        Signed stress per unit modal coordinate at S stress points [Pa].
    omega : ndarray (m,) or (B, m), optional
        Frequency grid [rad/s]; default per sample :func:`frequency_grid` from ``1e-3 V / L``
        to 20 times the highest peak, dense around each natural and aeroelastic frequency.

    """
    b = model.a.shape[0]
    v = batch_param("speed", speed, b, positive=True)
    sc = batch_param("scale", scale, b, positive=True)
    us = batch_param("intensity", intensity, b, nonnegative=True)
    c = np.asarray(stress_coeff, dtype=float)
    if c.ndim == 2:
        c = c[:, None, :]
    nq = model.n_x - int(model.rigid_body)
    c = np.broadcast_to(c, (b, c.shape[1], nq))
    # one stacked eigen-decomposition serves the grids' peaks and the modal superposition
    eig = _stacked_eig(model)
    if omega is None:
        # the same number of peaks for every sample, so that the grids stack
        peaks = _grid_peaks(model.omega, eig[0])
        grids = _frequency_grids(peaks, np.maximum(_TOP_PER_PEAK * peaks.max(axis=1), 1.0),
                                 _BOTTOM_PER_CORNER * v / sc)
    else:
        grids = np.broadcast_to(np.asarray(omega, dtype=float), (b, np.shape(omega)[-1]))
        if np.any(np.diff(grids, axis=1) < 0) or np.any(grids[:, 0] < 0):
            raise DomainError("omega must be an increasing grid of frequencies >= 0",
                              quantity="omega")
    hresp = _stress_response(model, grids, c, eig)
    # the band [0, omega_0] with the response and spectrum of omega_0 (both flat there)
    om_ext = np.concatenate([np.zeros((b, 1)), grids], axis=1)
    h_ext = np.concatenate([hresp[:, :, :1], hresp], axis=2)
    psd = von_karman_psd(om_ext, sc[:, None], v[:, None])  # (B, m + 1)
    integrand = np.abs(h_ext) ** 2 * psd[:, None, :]
    # trapezoidal rule summed in order: the zero-width intervals of repeated grid points add
    # exact zeros, so a sample's integral does not depend on the width of its batch's grids
    step = np.diff(om_ext, axis=1)[:, None, :]
    terms = step * (integrand[:, :, 1:] + integrand[:, :, :-1]) / 2.0
    rms = np.sqrt(np.cumsum(terms, axis=2, out=terms)[:, :, -1])  # (B, S)
    a_bar = rms.max(axis=1)
    return GustPSDResult(omega=grids, stress_response=hresp, a_bar=a_bar,
                         design_stress=us * a_bar)


def _stress_response(model: GustModel, grids: np.ndarray, c: np.ndarray,
                     eig: tuple[np.ndarray, np.ndarray, np.ndarray]) -> np.ndarray:
    """Stress per unit gust velocity ``H_sigma`` (B, S, m) [Pa s/m] on each sample's grid.

    A unit gust at the first strip reaches the group of delay ``tau_g`` as
    ``exp(-i omega tau_g)``. The samples that ``eig`` (:func:`_stacked_eig`) serves take the
    modal superposition, the others the direct solve.
    """
    lam, vec, good = eig
    tau, wts = _delay_groups(model)
    iq, nx = int(model.rigid_body), model.n_x
    if good.all():
        return _modal_response(lam, vec, model.b, wts, tau, c, grids, iq, nx)
    hresp = np.empty((grids.shape[0], c.shape[1], grids.shape[1]), dtype=complex)
    ok, bad = np.flatnonzero(good), np.flatnonzero(~good)
    if ok.size:
        hresp[ok] = _modal_response(lam[ok], vec[ok], model.b[ok], wts[ok], tau[ok], c[ok],
                                    grids[ok], iq, nx)
    hresp[bad] = _solved_response(model.a[bad], model.b[bad], wts[bad], tau[bad], c[bad],
                                  grids[bad], iq, nx)
    return hresp


def _phase(grids: np.ndarray, tau: np.ndarray) -> np.ndarray | None:
    """``exp(-i omega tau_g)`` (b, m) of one group, or ``None`` where every delay is 0."""
    if not np.any(tau):
        return None  # exp(-i omega 0) = 1 exactly
    return np.exp(-1j * grids * tau[:, None])


def _modal_response(lam: np.ndarray, vec: np.ndarray, bmat: np.ndarray, wts: np.ndarray,
                    tau: np.ndarray, c: np.ndarray, grids: np.ndarray, iq: int, nx: int
                    ) -> np.ndarray:
    """``H_sigma`` (B, S, m) by modal superposition of the state matrices ``V diag(lam) V^-1``.

    The state response to the gust groups of delays ``tau_g`` and weights ``W_g`` is
    ``(i omega - A)^-1 B W e = V diag(1 / (i omega - lambda)) V^-1 B W e``, ``e_g =
    exp(-i omega tau_g)``, so ``H_sigma(omega) = sum_j sum_g R_jg e_g / (i omega - lambda_j)``
    with residues ``R = (C V_q)_j (V^-1 B W)_jg``: a few complex operations per frequency
    instead of a linear solve.
    """
    b, ns = lam.shape
    nsp, ng = c.shape[1], tau.shape[1]
    g = np.linalg.solve(vec, (bmat @ wts).astype(complex))          # (B, ns, G)
    cv = c @ vec[:, iq:nx, :]                                         # (B, S, ns)
    res = cv[:, :, :, None] * g[:, None, :, :]                        # (B, S, ns, G)
    res = np.transpose(res, (0, 2, 1, 3)).reshape(b, ns, nsp * ng)
    m = grids.shape[1]
    h = np.empty((b, nsp, m), dtype=complex)
    # blocks of samples keep the (block, m, ns) work arrays small; einsum rather than a stacked
    # matmul, whose per-matrix BLAS calls of these small shapes are slow and thread-bound
    for lo in range(0, b, _FREQ_BLOCK):
        sl = slice(lo, min(lo + _FREQ_BLOCK, b))
        inv = np.subtract(1j * grids[sl, :, None], lam[sl, None, :])      # (b', m, ns)
        np.reciprocal(inv, out=inv)
        part = np.einsum("bmj,bjr->brm", inv, res[sl]).reshape(-1, nsp, ng, m)
        # the groups in order: a sample's padded groups (residue 0) come last and add zeros
        for gi in range(ng):
            phase = _phase(grids[sl], tau[sl, gi])
            term = part[:, :, gi] if phase is None else part[:, :, gi] * phase[:, None, :]
            if gi:
                h[sl] += term
            else:
                h[sl] = term
    return h


def _solved_response(a: np.ndarray, bmat: np.ndarray, wts: np.ndarray, tau: np.ndarray,
                     c: np.ndarray, grids: np.ndarray, iq: int, nx: int) -> np.ndarray:
    """``H_sigma`` (B, S, m) by a linear solve ``(i omega I - A) s = B f_g`` per frequency.

    For samples whose state matrix is (nearly) defective, where modal superposition is not
    safe; stacked over the frequencies and a few samples at a time.
    """
    b, ns = a.shape[:2]
    m = grids.shape[1]
    h = np.empty((b, c.shape[1], m), dtype=complex)
    eye = np.eye(ns)
    for lo in range(0, b, _SOLVE_BLOCK):
        sl = slice(lo, min(lo + _SOLVE_BLOCK, b))
        om = grids[sl]
        fg = np.zeros((om.shape[0], m, nx), dtype=complex)             # gust force per unit
        for gi in range(tau.shape[1]):  # in order, as in _modal_response
            phase = _phase(om, tau[sl, gi])
            weight = wts[sl, None, :, gi]
            fg += weight if phase is None else phase[:, :, None] * weight
        rhs = fg @ np.transpose(bmat[sl], (0, 2, 1))                      # (b', m, ns)
        lhs = 1j * om[:, :, None, None] * eye - a[sl, None]               # (b', m, ns, ns)
        states = np.linalg.solve(lhs, rhs[..., None])[..., 0]
        h[sl] = np.einsum("bsn,bmn->bsm", c[sl], states[:, :, iq:nx])
    return h
