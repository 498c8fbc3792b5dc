r"""Supersonic flutter from the eigenvalues of the piston-theory aeroelastic state matrix.

Piston theory is quasi-steady, so in ``n`` modal coordinates (mass-normalized modes, natural
frequencies ``omega_i``, modal damping ratio ``zeta``) the aeroelastic system at fixed air data
(``rho``, ``a``; ``U = M a``) is

.. math:: \ddot q + (D_s + D_a(M)) \dot q + (K_s + K_a(M)) q = 0, \quad
          K_s = \mathrm{diag}(\omega_i^2), \; D_s = \mathrm{diag}(2 \zeta \omega_i),

with ``K_a``, ``D_a`` polynomials in ``M`` (:class:`fuzzywing.aero.piston.PistonMatrices`). No
reduced-frequency iteration is needed (contrast the paper's double iterative p-k-like scheme).
The flutter Mach number is the lowest ``M`` at which an eigenvalue of the state matrix
``A(M) = [[0, I], [-K, -D]]`` crosses into the right half plane.

Search (vectorized over the batch): starting from a stable ``M_min`` (checked by the eigenvalues),
a uniform Mach grid up to the search limit brackets the first loss of stability, then the
Illinois variant of regula falsi refines it. Along a continuous path from a stable point an
eigenvalue can only leave the left half plane through ``0`` (divergence: ``det K(M) = 0``) or
through ``+-i omega`` (flutter), where the last Hurwitz determinant ``Delta_{N-1}`` of the
characteristic polynomial vanishes (Orlando's formula: ``Delta_{N-1}`` is, up to sign, the
product of ``lambda_i + lambda_j`` over ``i < j``; Gantmacher, *Theory of Matrices* II, Ch. XV).
Both are smooth in ``M`` and cheap to evaluate for thousands of 8x8 systems, so they are the
bracketing and root-finding functions (``method="hurwitz"``); ``method="eig"`` uses the largest
real part of the eigenvalues instead, as a cross-check. At the root the eigenvalues give the
flutter frequency and the eigenvector the participating (coalescing) modes;
:func:`track_modes` follows the branches across ``M`` by eigenvector correlation.

A batch of one system (one design, the optimizers' case) takes the same steps on Python floats
(:func:`_find_flutter_one`): the root finder's Hurwitz margins then come from the eigenvalues
by Orlando's formula, one LAPACK call per step instead of the ``2n`` matrix products of the
characteristic polynomial, and the decomposition of the last step gives the flutter frequency.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg.lapack
import scipy.optimize

from fuzzywing.aero.piston import PistonMatrices, generalized_matrices
from fuzzywing.analysis.registry import AnalysisContext, register_analysis
from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import ModalResult, StructuralModel

__all__ = [
    "AeroelasticSystem",
    "FlutterResult",
    "divergence_mach",
    "find_flutter",
    "track_modes",
]

#: Most modes for which ``method="auto"`` takes the Hurwitz route. The coefficients of the
#: characteristic polynomial span about ``(omega_n / omega_1)^(2n)``; with more modes the
#: Hurwitz determinant loses digits (measured over Example 1's design box: 1e-9 with 4 and 6
#: modes, errors up to 40 % with 8 at extreme designs, overflow with 12), so more modes use the
#: eigenvalues.
HURWITZ_MAX_MODES = 6

#: Kinds of instability reported in :attr:`FlutterResult.kind`.
NONE, FLUTTER, DIVERGENCE = 0, 1, 2


def _batch_vector(value: np.ndarray | float, b: int) -> np.ndarray:
    """``value`` as a new float array (B,), broadcast when it is not one already."""
    v = np.asarray(value)
    return (v if v.shape == (b,) else np.broadcast_to(v, (b,))).astype(float)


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
        # the time-scaled state and stiffness matrices as polynomials in M, for fast sweeps:
        # A(M) / s = sum_j M^j A_j with s = omega_1 (well-scaled Hurwitz coefficients)
        b, n = self.omega.shape
        terms = self.piston.stiffness_terms.shape[1]
        s = self.omega[:, 0]
        idx = np.arange(n)
        kp = np.zeros((terms + 1, b, n, n))
        dp = np.zeros((terms + 1, b, n, n))
        kp[0][:, idx, idx] = (self.omega / s[:, None]) ** 2
        dp[0][:, idx, idx] = 2.0 * self.damping_ratio[:, None] * self.omega / s[:, None]
        c_k = (2.0 * self.rho * self.a**2 / s**2)[:, None, None]
        c_d = (2.0 * self.rho * self.a / s)[:, None, None]
        kp[1:] = c_k * self.piston.stiffness_terms.transpose(1, 0, 2, 3)
        dp[:terms] += c_d * self.piston.damping_terms.transpose(1, 0, 2, 3)
        sp = np.zeros((terms + 1, b, 2 * n, 2 * n))
        sp[0][:, :n, n:] = np.eye(n)
        sp[:, :, n:, :n] = -kp
        sp[:, :, n:, n:] = -dp
        object.__setattr__(self, "_stiff_poly", kp)
        object.__setattr__(self, "_state_poly", sp)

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
        piston = generalized_matrices(model.surface, w, wx, order, gamma)
        b = model.batch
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
                            ("_stiff_poly", self._stiff_poly[:, index]),  # type: ignore[attr-defined]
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


@dataclass(frozen=True)
class FlutterResult:
    """Result of a flutter search; arrays (B,) unless noted.

    Attributes
    ----------
    mach : numpy.ndarray
        Flutter (or divergence) Mach number; the search limit where none was found [-].
    frequency : numpy.ndarray
        Flutter frequency ``|Im lambda|`` at the crossing [rad/s]; 0 for divergence, NaN when
        no instability was found.
    found : numpy.ndarray of bool
        An instability was found below the search limit.
    kind : numpy.ndarray of int
        ``0`` none, ``1`` flutter, ``2`` divergence.
    modes : numpy.ndarray of int, shape (B, 2)
        The two modes (0-based) with the largest participation in the critical eigenvector,
        ascending: the coalescing pair; ``-1`` when none was found.
    participation : numpy.ndarray, shape (B, n)
        ``|q_i|`` of the critical eigenvector normalized to a largest entry of 1.
    unstable_at_start : numpy.ndarray of bool
        The system is already unstable at the lowest Mach number of the search.
    nfev : int
        Batched evaluations of the stability function.
    mach_limit : float
        The search limit.

    """

    mach: np.ndarray
    frequency: np.ndarray
    found: np.ndarray
    kind: np.ndarray
    modes: np.ndarray
    participation: np.ndarray
    unstable_at_start: np.ndarray
    nfev: int
    mach_limit: float


def _charpoly(a: np.ndarray) -> np.ndarray:
    """Characteristic polynomial coefficients (B, N+1), leading 1 (Faddeev-LeVerrier)."""
    b, n, _ = a.shape
    coeffs = np.empty((b, n + 1))
    coeffs[:, 0] = 1.0
    # two work matrices written in turn, with views of their diagonals made once: each step
    # is a product, a trace and a diagonal update, without new arrays
    work = [a.copy(), np.empty_like(a)]
    diags = [w.reshape(b, n * n)[:, ::n + 1] for w in work]
    ck = -np.add.reduce(diags[0], axis=1, keepdims=True)  # minus the trace
    coeffs[:, 1:2] = ck
    diags[0] += ck
    for k in range(2, n + 1):
        m, am = work[k % 2], work[(k + 1) % 2]  # m = M_(k-1); am = A M_(k-1)
        np.matmul(a, m, out=am)
        d = diags[(k + 1) % 2]
        ck = np.add.reduce(d, axis=1, keepdims=True) / -k
        coeffs[:, k:k + 1] = ck
        d += ck
    return coeffs


def _routh_stable(coeffs: np.ndarray) -> np.ndarray:
    """Whether every root of the polynomials (B, N+1) lies in the open left half plane.

    Routh's test: the first column of the Routh array is positive (a zero there, the singular
    case, counts as not stable).
    """
    b, n1 = coeffs.shape
    row0 = coeffs[:, 0::2].copy()
    row1 = np.zeros_like(row0)
    row1[:, :coeffs[:, 1::2].shape[1]] = coeffs[:, 1::2]
    ok = (row0[:, 0] > 0) & (row1[:, 0] > 0) if n1 > 1 else row0[:, 0] > 0
    for _ in range(n1 - 2):
        with np.errstate(divide="ignore", invalid="ignore"):
            factor = row0[:, :1] / row1[:, :1]
        nxt = np.zeros_like(row0)
        nxt[:, :-1] = row0[:, 1:] - factor * row1[:, 1:]
        row0, row1 = row1, nxt
        ok &= row1[:, 0] > 0
    return ok


@lru_cache(maxsize=8)
def _hurwitz_index(n: int) -> np.ndarray:
    """Index into ``[a_0 .. a_n, 0]`` of the entries of the leading (n-1) Hurwitz matrix."""
    i, j = np.indices((n - 1, n - 1))
    k = 2 * j - i + 1  # H_ij = a_(2j - i + 1), zero outside 0..n (0-based i, j)
    return np.where((k >= 0) & (k <= n), k, n + 1)


def _hurwitz_last(coeffs: np.ndarray) -> np.ndarray:
    """Return the Hurwitz determinant ``Delta_{N-1}`` of polynomials with coefficients (B, N+1)."""
    b, n1 = coeffs.shape
    padded = np.concatenate([coeffs, np.zeros((b, 1))], axis=1)
    return np.linalg.det(padded[:, _hurwitz_index(n1 - 1)])


@lru_cache(maxsize=8)
def _root_pairs(n: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Index pairs ``i < j`` of ``n`` roots and the sign ``(-1)^(n(n-1)/2)`` of Orlando's rule."""
    i, j = np.triu_indices(n, 1)
    return i, j, (-1.0) ** (n * (n - 1) // 2)


def _orlando_margins(lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hurwitz margins of the monic characteristic polynomials with roots ``lam`` (..., N).

    Orlando's formula: the last Hurwitz determinant of a monic polynomial of degree ``N`` is
    ``Delta_{N-1} = (-1)^(N(N-1)/2) prod_{i<j} (lambda_i + lambda_j)`` (Gantmacher, *Theory
    of Matrices* II, Ch. XV), and ``p(0) = prod(-lambda_i)``. The same functions as
    ``_hurwitz_last(_charpoly(a))`` and ``_charpoly(a)[:, -1]`` up to rounding, from one
    eigenvalue decomposition instead of the polynomial's ``N`` matrix products.

    Returns
    -------
    delta, p0 : numpy.ndarray, shape (...)
        ``Delta_{N-1}`` and ``p(0)`` [in the time scale of the eigenvalues].

    """
    i, j, sign = _root_pairs(lam.shape[-1])
    # the roots come in conjugate pairs, so both products are real up to rounding
    delta = sign * (lam[..., i] + lam[..., j]).prod(axis=-1).real
    return delta, (-lam).prod(axis=-1).real


#: Largest batch whose root finder takes the Hurwitz margins from the eigenvalues by
#: Orlando's formula (internal method ``"orlando"``) instead of the characteristic polynomial:
#: one LAPACK call against the ``N`` Python-level steps of Faddeev-LeVerrier, cheaper while
#: few systems are evaluated together (measured on 8x8 systems: 50 against 95 us for one
#: system, about equal at four). Decided per search, not per step, so that a sample's result
#: does not depend on how many others are still iterating.
ORLANDO_MAX_BATCH = 3


def _hurwitz_margins(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``Delta_{N-1}`` and ``p(0) = det(-A) = det K`` (scaled) of state matrices ``a`` (B, N, N)."""
    c = _charpoly(a)
    return _hurwitz_last(c), c[:, -1]


def _margins(system: AeroelasticSystem, mach: np.ndarray | float, method: str
             ) -> tuple[np.ndarray, np.ndarray]:
    """Flutter and divergence margins (B,): both > 0 while stable (near the start path)."""
    a = system._scaled(system._state_poly, mach)  # type: ignore[attr-defined]
    if method == "hurwitz":
        return _hurwitz_margins(a)
    if method == "orlando":  # the same functions from the eigenvalues
        return _orlando_margins(np.linalg.eigvals(a))
    div = np.linalg.det(system._scaled(system._stiff_poly, mach))  # type: ignore[attr-defined]
    if method == "eig":
        return -np.linalg.eigvals(a).real.max(axis=1), div
    raise DomainError(f"unknown flutter method {method!r}; available: eig, hurwitz, orlando",
                      quantity="flutter_method")


def _illinois(func: Callable[[np.ndarray, np.ndarray], np.ndarray], lo: np.ndarray,
              hi: np.ndarray, flo: np.ndarray, fhi: np.ndarray, xtol: float, maxiter: int
              ) -> tuple[np.ndarray, int]:
    """Vectorized Illinois regula falsi for roots bracketed by ``flo > 0 >= fhi``.

    ``func(x, idx)`` evaluates the samples ``idx`` at ``x``; only unconverged samples are
    evaluated. A sample has converged when its bracket or its last step is below
    ``xtol * x``.
    """
    lo, hi, flo, fhi = lo.copy(), hi.copy(), flo.copy(), fhi.copy()
    # a residual far below the bracket's values: for the nearly linear margins the root is then
    # within about 1e-3 xtol times the bracket width
    ftol = 1e-3 * xtol * np.maximum(np.abs(flo), np.abs(fhi))
    side = np.zeros(lo.shape, int)
    x = 0.5 * (lo + hi)
    active = np.arange(lo.size)
    nfev = 0
    for _ in range(maxiter):
        a = active
        xa = hi[a] - fhi[a] * (hi[a] - lo[a]) / (fhi[a] - flo[a])
        xa = np.where(np.isfinite(xa) & (xa > lo[a]) & (xa < hi[a]), xa, 0.5 * (lo[a] + hi[a]))
        step = np.abs(xa - x[a])
        x[a] = xa
        fx = func(xa, a)
        nfev += 1
        pos = fx > 0  # root in (x, hi] when f(x) > 0, else in [lo, x]
        lo[a] = np.where(pos, xa, lo[a])
        hi[a] = np.where(pos, hi[a], xa)
        fl = np.where(pos, fx, flo[a])
        fh = np.where(pos, fhi[a], fx)
        # Illinois: halve the value kept at an end point that survives twice in a row
        fhi[a] = np.where(pos & (side[a] == 1), 0.5 * fh, fh)
        flo[a] = np.where(~pos & (side[a] == -1), 0.5 * fl, fl)
        side[a] = np.where(pos, 1, -1)
        done = (hi[a] - lo[a] <= xtol * hi[a]) | (step <= xtol * xa) | (np.abs(fx) <= ftol[a])
        active = a[~done]
        if active.size == 0:
            break
    return x, nfev


#: Systems evaluated together when a grid block is stacked (bounds the work arrays).
_BLOCK = 4096


def _margins_block(system: AeroelasticSystem, machs: np.ndarray, method: str
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Margins at several Mach numbers at once, each (G, B)."""
    g, b = machs.size, system.batch
    stacked = system if g == 1 else system.take(np.tile(np.arange(b), g))
    fl, dv = _margins(stacked, np.repeat(machs, b), method)
    return fl.reshape(g, b), dv.reshape(g, b)


def _first_crossing(system: AeroelasticSystem, grid: np.ndarray, method: str, which: str
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """Grid scan: for each sample the first interval where a margin changes sign.

    Blocks of grid points are evaluated together (all of them for a single design), and
    samples leave the scan as soon as their crossing is bracketed.
    """
    b = system.batch
    lo = np.full(b, np.nan)
    hi = np.full(b, np.nan)
    kind = np.zeros(b, int)
    flo = np.full(b, np.nan)
    fhi = np.full(b, np.nan)
    g0 = int(min(grid.size, max(1, _BLOCK // b)))  # the start and as many points as fit
    f0, d0 = _margins_block(system, grid[:g0], method)
    if which == "divergence":
        f0 = np.full_like(d0, np.inf)
    nfev = g0
    active = np.arange(b)
    prev_f, prev_d = f0[0], d0[0]
    j = 1
    pending: tuple[np.ndarray, np.ndarray] | None = (f0[1:], d0[1:]) if g0 > 1 else None
    while j < grid.size and active.size:
        if pending is not None:  # evaluated with the start point
            fl, dv = pending
            g = fl.shape[0]
            pending = None
        else:
            g = int(max(1, min(grid.size - j, _BLOCK // active.size)))
            sub = system if active.size == b else system.take(active)
            fl, dv = _margins_block(sub, grid[j:j + g], method)
            nfev += g
        if which == "divergence":
            fl = np.full_like(dv, np.inf)
        allf = np.concatenate([prev_f[None], fl], axis=0)  # (g + 1, A)
        alld = np.concatenate([prev_d[None], dv], axis=0)
        allm = grid[j - 1:j + g]
        bad = (allf[1:] <= 0) | (alld[1:] <= 0)  # (g, A)
        hit = bad.any(axis=0)
        t = np.argmax(bad, axis=0)  # first bad interval of each sample
        cols = np.flatnonzero(hit)
        if cols.size:
            tt = t[cols]
            pf, cf = allf[tt, cols], allf[tt + 1, cols]
            pd, cd = alld[tt, cols], alld[tt + 1, cols]
            hit_f, hit_d = cf <= 0, cd <= 0
            # where both flipped in one interval, keep the one that flipped first (linear guess)
            with np.errstate(divide="ignore", invalid="ignore"):
                use_d = hit_d & (~hit_f | (pd / (pd - cd) < pf / (pf - cf)))
            idx = active[cols]
            lo[idx], hi[idx] = allm[tt], allm[tt + 1]
            kind[idx] = np.where(use_d, DIVERGENCE, FLUTTER)
            flo[idx] = np.where(use_d, pd, pf)
            fhi[idx] = np.where(use_d, cd, cf)
        keep = ~hit
        prev_f, prev_d = allf[-1, keep], alld[-1, keep]
        active = active[keep]
        j += g
    return lo, hi, flo, fhi, kind, nfev


def find_flutter(system: AeroelasticSystem, *, mach_min: float = 1.0, mach_max: float = 30.0,
                 grid_points: int = 30, method: str = "auto", xtol: float = 1e-9,
                 maxiter: int = 60) -> FlutterResult:
    """Lowest Mach number in ``[mach_min, mach_max]`` at which the system loses stability.

    Parameters
    ----------
    system : AeroelasticSystem
        The batch of modal aeroelastic systems.
    mach_min, mach_max : float
        Search range of the Mach number [-].
    grid_points : int
        Points of the uniform bracketing grid (including both ends).
    method : {"auto", "hurwitz", "eig"}
        Stability function (module docstring); the Hurwitz determinant is cheaper per system
        and nearly linear in ``M`` near the root (4 Illinois steps against about 8), but
        ill-conditioned for many modes: ``"auto"`` takes it up to :data:`HURWITZ_MAX_MODES`
        modes and the eigenvalues above.
    xtol : float
        Relative tolerance of the root.
    maxiter : int
        Iteration limit of the root finder.

    """
    if not (np.isfinite(mach_min) and np.isfinite(mach_max) and 0 < mach_min < mach_max):
        raise DomainError(f"flutter search needs 0 < mach_min < mach_max, found "
                          f"{mach_min}, {mach_max}", quantity="flutter_mach_max")
    if grid_points < 2:
        raise DomainError("flutter grid needs at least 2 points", quantity="flutter_grid_points")
    b, n = system.batch, system.n_modes
    grid = _grid(float(mach_min), float(mach_max), int(grid_points))
    if method == "auto":
        method = "hurwitz" if n <= HURWITZ_MAX_MODES else "eig"
    if method not in ("hurwitz", "eig"):
        raise DomainError(f"unknown flutter method {method!r}; available: auto, eig, hurwitz",
                          quantity="flutter_method")
    if b == 1:
        return _find_flutter_one(system, grid, method, xtol, maxiter, float(mach_min),
                                 float(mach_max))
    a0 = system._scaled(system._state_poly, mach_min)  # type: ignore[attr-defined]
    if b <= 8 or n > HURWITZ_MAX_MODES:  # few systems (eigenvalues are cheaper) or many modes
        unstable0 = np.linalg.eigvals(a0).real.max(axis=1) >= 0
    else:
        unstable0 = ~_routh_stable(_charpoly(a0))
    lo, hi, flo, fhi, kind, nfev = _first_crossing(system, grid, method, "both")
    refine = "orlando" if method == "hurwitz" and b <= ORLANDO_MAX_BATCH else method
    mach = np.full(b, float(mach_max))
    found = kind > NONE
    for k in (FLUTTER, DIVERGENCE):
        idx = np.flatnonzero(kind == k)
        if idx.size == 0:
            continue
        sub = system.take(idx)

        def func(m: np.ndarray, i: np.ndarray, sub: AeroelasticSystem = sub, k: int = k
                 ) -> np.ndarray:
            f, d = _margins(sub if i.size == sub.batch else sub.take(i), m, refine)
            return f if k == FLUTTER else d

        root, nf = _illinois(func, lo[idx], hi[idx], flo[idx], fhi[idx], xtol, maxiter)
        mach[idx] = root
        nfev += nf
    mach[unstable0] = mach_min
    found |= unstable0
    kind[unstable0 & (kind == NONE)] = FLUTTER
    freq = np.full(b, np.nan)
    modes = np.full((b, 2), -1)
    part = np.full((b, n), np.nan)
    idx = np.flatnonzero(found)
    if idx.size:
        sub = system if idx.size == b else system.take(idx)
        a = sub._scaled(sub._state_poly, mach[idx])  # type: ignore[attr-defined]
        lc = _critical_root(sub, a, kind[idx])  # in units of omega_1
        # a real critical root is divergence (the eigenvalue margin cannot tell them apart)
        real_root = np.abs(lc.imag) <= 1e-6
        kind[idx] = np.where(real_root, DIVERGENCE, kind[idx])
        w = np.where(kind[idx] == DIVERGENCE, 0.0, np.abs(lc.imag))
        freq[idx] = w * sub.omega[:, 0]
        amp = np.abs(_null_vector(a, w))
        amp /= amp.max(axis=1, keepdims=True)
        part[idx] = amp
        modes[idx] = np.sort(np.argsort(-amp, axis=1)[:, :2], axis=1) if n > 1 else 0
    return FlutterResult(mach, freq, found, kind, modes, part, unstable0, nfev, float(mach_max))


@lru_cache(maxsize=16)
def _grid(mach_min: float, mach_max: float, points: int) -> np.ndarray:
    """The bracketing grid (read-only: it is shared between calls)."""
    grid = np.linspace(mach_min, mach_max, points)
    grid.flags.writeable = False
    return grid


def _horner(poly: np.ndarray, mach: float | np.ndarray) -> np.ndarray:
    """``sum_j M^j poly[j]`` of one system's matrix polynomial ``poly`` (T+1, m, m).

    ``mach`` is a float (result (m, m)) or an array (G,) (result (G, m, m)); the operations of
    :meth:`AeroelasticSystem._scaled` in the same order, so the matrices agree bit for bit
    with those of the batched search.
    """
    m = mach[:, None, None] if isinstance(mach, np.ndarray) else mach
    if poly.shape[0] == 1:
        return np.broadcast_to(poly[0], np.shape(poly[0] * m)).copy()
    out = poly[-1] * m
    for j in range(poly.shape[0] - 2, 0, -1):
        out += poly[j]
        out *= m
    out += poly[0]
    return out


def _eigvals_one(a: np.ndarray) -> np.ndarray:
    """Eigenvalues (complex) of one real square matrix ``a``.

    LAPACK ``dgeev`` called directly, the routine behind :func:`numpy.linalg.eigvals`,
    without numpy's per-call checks and wrapping (measured on an 8x8 matrix: 24 against
    35 us).

    Raises
    ------
    numpy.linalg.LinAlgError
        If ``a`` is not finite or the QR iteration does not converge (as numpy).

    """
    if not np.isfinite(a).all():
        raise np.linalg.LinAlgError("Array must not contain infs or NaNs")
    wr, wi, _, _, info = scipy.linalg.lapack.dgeev(a, compute_vl=0, compute_vr=0)
    if info > 0:
        raise np.linalg.LinAlgError("Eigenvalues did not converge")
    return wr + 1j * wi


def _routh_stable_one(coeffs: list[float]) -> bool:
    """:func:`_routh_stable` of one polynomial, coefficients highest power first."""
    row0 = coeffs[0::2]
    row1 = coeffs[1::2]
    row1 += [0.0] * (len(row0) - len(row1))
    if not (row0[0] > 0 and (len(coeffs) == 1 or row1[0] > 0)):
        return False
    for _ in range(len(coeffs) - 2):
        factor = row0[0] / row1[0]  # row1[0] > 0 here
        row0, row1 = row1, [a - factor * b for a, b in zip(row0[1:], row1[1:], strict=True)]
        row1.append(0.0)
        if not row1[0] > 0:  # a zero (the singular case) or NaN is not stable
            return False
    return True


def _ieee_ratio(p: float, q: float) -> float:
    """``p / q`` of Python floats with the IEEE result (inf or NaN) where ``q`` is zero."""
    if q != 0.0:
        return p / q
    if p == 0.0 or math.isnan(p):
        return math.nan
    return math.copysign(math.inf, p) * math.copysign(1.0, q)


def _find_flutter_one(system: AeroelasticSystem, grid: np.ndarray, method: str, xtol: float,
                      maxiter: int, mach_min: float, mach_max: float) -> FlutterResult:
    """:func:`find_flutter` of a batch of one system, with Python floats for the scalars.

    The steps of the batched search without its bookkeeping: the whole grid in one block
    (:func:`_first_crossing`), then the Illinois steps (:func:`_illinois`: same updates and
    stopping tests) on margins from the eigenvalues (Orlando's formula for the Hurwitz
    method); the last decomposition, at the root, gives the critical eigenvalue
    (:func:`_critical_root`).
    """
    n = system.n_modes
    state = system._state_poly[:, 0]  # type: ignore[attr-defined]
    stiff = system._stiff_poly[:, 0]  # type: ignore[attr-defined]

    def margins(mach: float) -> tuple[float, float, np.ndarray, np.ndarray]:
        a = _horner(state, mach)
        lam = _eigvals_one(a)
        if method == "hurwitz":
            f, d = _orlando_margins(lam)
            return float(f), float(d), a, lam
        return -float(lam.real.max()), float(np.linalg.det(_horner(stiff, mach))), a, lam

    ag = _horner(state, grid)  # (G, 2n, 2n); ag[0] is at mach_min
    lam0: np.ndarray | None = None
    if method == "hurwitz":
        c = _charpoly(ag)
        fl, dv = _hurwitz_last(c), c[:, -1]
        # stability at the start from the polynomial at hand (Routh, as the large batches)
        unstable0 = not _routh_stable_one(c[0].tolist())
    else:
        lam_grid = np.linalg.eigvals(ag)
        fl, dv = -lam_grid.real.max(axis=1), np.linalg.det(_horner(stiff, grid))
        lam0 = lam_grid[0]
        unstable0 = bool(lam0.real.max() >= 0)
    nfev = int(grid.size)
    bad = (fl[1:] <= 0) | (dv[1:] <= 0)
    t = int(np.argmax(bad)) if bad.size else 0
    kind = NONE
    mach = mach_max
    last: tuple[float, np.ndarray, np.ndarray] | None = None
    if bad.size and bad[t]:
        pf, cf, pd, cd = float(fl[t]), float(fl[t + 1]), float(dv[t]), float(dv[t + 1])
        hit_f, hit_d = cf <= 0, cd <= 0
        # where both flipped in one interval, keep the one that flipped first (linear guess)
        use_d = hit_d and (not hit_f or _ieee_ratio(pd, pd - cd) < _ieee_ratio(pf, pf - cf))
        kind = DIVERGENCE if use_d else FLUTTER
        lo, hi = float(grid[t]), float(grid[t + 1])
        flo, fhi = (pd, cd) if use_d else (pf, cf)
        ftol = 1e-3 * xtol * float(np.maximum(abs(flo), abs(fhi)))  # NaN-propagating max
        x = 0.5 * (lo + hi)
        side = 0
        for _ in range(maxiter):
            xa = hi - _ieee_ratio(fhi * (hi - lo), fhi - flo)
            if not (math.isfinite(xa) and lo < xa < hi):
                xa = 0.5 * (lo + hi)
            step = abs(xa - x)
            x = xa
            f, d, a, lam = margins(xa)
            last = (xa, a, lam)
            fx = d if use_d else f
            nfev += 1
            pos = fx > 0  # root in (x, hi] when f(x) > 0, else in [lo, x]
            if pos:
                lo, fl_new, fh_new = xa, fx, fhi
            else:
                hi, fl_new, fh_new = xa, flo, fx
            # Illinois: halve the value kept at an end point that survives twice in a row
            fhi = 0.5 * fh_new if pos and side == 1 else fh_new
            flo = 0.5 * fl_new if not pos and side == -1 else fl_new
            side = 1 if pos else -1
            if hi - lo <= xtol * hi or step <= xtol * xa or abs(fx) <= ftol:
                break
        mach = x
    found = kind > NONE or unstable0
    if unstable0:
        mach = mach_min
        kind = FLUTTER if kind == NONE else kind
        last = (mach_min, ag[0], _eigvals_one(ag[0]) if lam0 is None else lam0)
    freq = math.nan
    modes = np.full((1, 2), -1)
    part = np.full((1, n), np.nan)
    if found:
        if last is None or last[0] != mach:  # no Illinois step ended at the root
            a = _horner(state, mach)
            last = (mach, a, _eigvals_one(a))
        _, a, lam = last
        lc = complex(lam[int(np.argmax(lam.real))])  # in units of omega_1
        # a real critical root is divergence (the eigenvalue margin cannot tell them apart)
        if abs(lc.imag) <= 1e-6:
            kind = DIVERGENCE
        w = 0.0 if kind == DIVERGENCE else abs(lc.imag)
        freq = w * float(system.omega[0, 0])
        part = np.abs(_null_vector(a[None], np.array([w])))
        part /= part.max(axis=1, keepdims=True)
        modes = np.sort(np.argsort(-part, axis=1)[:, :2], axis=1) if n > 1 else \
            np.zeros((1, 2), int)
    return FlutterResult(np.array([mach]), np.array([freq]), np.array([found]),
                         np.array([kind]), modes, part, np.array([unstable0]), nfev, mach_max)


def _critical_root(system: AeroelasticSystem, a: np.ndarray, kind: np.ndarray) -> np.ndarray:
    """Eigenvalue on the imaginary axis of the scaled state matrices ``a`` (B, 2n, 2n).

    For a Hopf crossing ``p(i w) = 0``: the even and odd parts of the characteristic polynomial
    in ``z = w^2`` share a root; the roots of the odd part (degree n-1, a small companion
    matrix) are tested against the even part. Samples where that fails (divergence, one mode,
    a tolerance miss) and small batches take the eigenvalues of ``a`` instead. The result is in
    the time scale of ``a`` (multiply by ``omega_1`` for 1/s).
    """
    b, n = system.omega.shape
    out = np.full(b, np.nan, complex)
    todo = np.ones(b, bool)
    if 2 <= n <= HURWITZ_MAX_MODES and b > 8:
        c = _charpoly(a)
        big = 2 * n
        odd = c[:, [big - (2 * j + 1) for j in range(n)]] * (-1.0) ** np.arange(n)
        even = c[:, [big - 2 * j for j in range(n + 1)]] * (-1.0) ** np.arange(n + 1)
        d = n - 1  # odd part o_0 + o_1 z + ... + o_d z^d; companion of the monic form
        comp = np.zeros((b, d, d))
        comp[:, 0, :] = -odd[:, d - 1::-1] / odd[:, d:d + 1] if d > 1 else \
            -odd[:, :1] / odd[:, 1:2]
        if d > 1:
            comp[:, 1:, :-1] = np.eye(d - 1)
        z = np.linalg.eigvals(comp)  # (B, d)
        zp = z[:, :, None] ** np.arange(n + 1)
        resid = np.abs(np.einsum("bj,bdj->bd", even, zp)) / \
            np.einsum("bj,bdj->bd", np.abs(even), np.abs(zp))
        usable = (z.real > 0) & (np.abs(z.imag) <= 1e-6 * np.abs(z))
        resid = np.where(usable, resid, np.inf)
        pick = resid.argmin(axis=1)
        best = resid[np.arange(b), pick]
        ok = (best < 1e-6) & (kind == FLUTTER)
        out[ok] = 1j * np.sqrt(z[np.arange(b), pick].real[ok])
        todo = ~ok
    if np.any(todo):
        lam = np.linalg.eigvals(a[todo])
        out[todo] = np.take_along_axis(lam, lam.real.argmax(axis=1)[:, None], axis=1)[:, 0]
    return out


@lru_cache(maxsize=8)
def _generic_rhs(n: int) -> np.ndarray:
    """The right-hand side (1, n, 1) of the inverse iteration of :func:`_null_vector`."""
    rhs = np.linspace(1.0, 2.0, n)[None, :, None]
    rhs.flags.writeable = False
    return rhs


def _null_vector(a: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Modal amplitudes ``q`` (B, n) of the motion ``q e^(i w t)`` at the crossing.

    ``a`` are the scaled state matrices and ``omega`` the scaled frequency. Inverse iteration
    on ``Z = K - w^2 I + i w D``, singular at the crossing: one solve with a generic right-hand
    side returns the null vector, magnified.
    """
    b, n = a.shape[0], a.shape[1] // 2
    z = -a[:, n:, :n] - 1j * omega[:, None, None] * a[:, n:, n:]
    z.reshape(b, n * n)[:, ::n + 1] -= (omega**2)[:, None]  # the diagonal (z is a new array)
    try:
        return np.linalg.solve(z, _generic_rhs(n))[:, :, 0]
    except np.linalg.LinAlgError:  # exactly singular: the smallest right singular vector
        return np.linalg.svd(z)[2][:, -1, :].conj()


def divergence_mach(system: AeroelasticSystem, *, mach_min: float = 1.0,
                    mach_max: float = 30.0, grid_points: int = 30, xtol: float = 1e-12
                    ) -> np.ndarray:
    """Lowest Mach number where ``det(K_s + K_a(M)) = 0`` (static divergence); NaN if none."""
    grid = np.linspace(mach_min, mach_max, int(grid_points))
    lo, hi, flo, fhi, kind, _ = _first_crossing(system, grid, "eig", "divergence")
    out = np.full(system.batch, np.nan)
    idx = np.flatnonzero(kind == DIVERGENCE)
    if idx.size:
        sub = system.take(idx)
        def func(m: np.ndarray, i: np.ndarray) -> np.ndarray:
            return _margins(sub if i.size == sub.batch else sub.take(i), m, "eig")[1]

        root, _ = _illinois(func, lo[idx], hi[idx], flo[idx], fhi[idx], xtol, 100)
        out[idx] = root
    return out


def track_modes(system: AeroelasticSystem, mach: np.ndarray) -> np.ndarray:
    """Eigenvalues along a Mach sweep, ordered by branch, shape (G, B, n) complex [1/s].

    Branch ``j`` starts as the oscillatory root of mode ``j`` (upper half plane) at ``mach[0]``
    and is followed by eigenvector correlation (the modal assurance criterion between
    consecutive steps, assigned one-to-one by :func:`scipy.optimize.linear_sum_assignment`).
    Meant for root-locus plots and diagnostics (a loop over samples and steps).
    """
    n = system.n_modes
    out = np.empty((len(mach), system.batch, n), complex)
    prev_vec: list[np.ndarray | None] = [None] * system.batch
    for g, m in enumerate(mach):
        lam, vec = np.linalg.eig(system.state_matrix(float(m)))
        for b in range(system.batch):
            order = np.argsort(-lam[b].imag)[:n]  # the n roots of largest imaginary part
            lb, vb = lam[b, order], vec[b][:n, order]
            vb = vb / np.linalg.norm(vb, axis=0)
            last = prev_vec[b]
            if last is None:
                srt = np.argsort(lb.imag)
                lb, vb = lb[srt], vb[:, srt]
            else:
                mac = np.abs(last.conj().T @ vb) ** 2
                _, col = scipy.optimize.linear_sum_assignment(-mac)
                lb, vb = lb[col], vb[:, col]
            out[g, b] = lb
            prev_vec[b] = vb
    return out


@register_analysis("flutter", requires=("modal",),
                   responses={"flutter_mach": "dimensionless", "flutter_frequency": "rad/s",
                              "flutter_found": "dimensionless",
                              "flutter_modes": "dimensionless"})
def flutter_analysis(ctx: AnalysisContext) -> dict[str, np.ndarray]:
    """Flutter Mach number at the flight altitude of ``[flight]``."""
    opts = ctx.options
    air = ctx.air()
    n = int(opts.get("flutter_modes", 4))
    system = AeroelasticSystem.from_model(ctx.model, ctx.modes(n), air.density,
                                          air.speed_of_sound,
                                          order=int(opts.get("piston_order", 2)),
                                          gamma=air.gamma,
                                          damping_ratio=float(opts.get("structural_damping", 0.0)))
    res = find_flutter(system, mach_min=float(opts.get("flutter_mach_min", 1.0)),
                       mach_max=float(opts.get("flutter_mach_max", 30.0)),
                       grid_points=int(opts.get("flutter_grid_points", 30)),
                       method=str(opts.get("flutter_method", "auto")))
    ctx.store["flutter"] = res
    return {"flutter_mach": res.mach, "flutter_frequency": res.frequency,
            "flutter_found": res.found, "flutter_modes": res.modes}
