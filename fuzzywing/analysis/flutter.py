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

Search (:func:`find_flutter`, vectorized over the batch; its Notes state the guarantee and
its limits): the unstable roots are counted at every point of a grid set by its Mach step
(Routh's array of the characteristic polynomial, or the eigenvalues), so that no number of
crossings inside one cell can cancel; a hump guard refines the cells where a margin's cubic
model dips toward zero (a root unstable only between two grid points); and the first crossing
is located by halving on the count and the Illinois variant of regula falsi on the margin that
changes sign. Along a continuous path from a stable point an eigenvalue can only leave the left
half plane through ``0`` (divergence: ``det K(M) = 0``) or through ``+-i omega`` (flutter),
where the last Hurwitz determinant ``Delta_{N-1}`` vanishes (Orlando's formula:
``Delta_{N-1}`` is, up to sign, the product of ``lambda_i + lambda_j`` over ``i < j``;
Gantmacher, *Theory of Matrices* II, Ch. XV); these two are the margins. At the root the
eigenvalues give the flutter frequency and the eigenvector the participating (coalescing)
modes; :func:`track_modes` follows the branches across ``M`` by eigenvector correlation, and
:mod:`fuzzywing.analysis.flutter_table` turns them into the V-g/V-f table.
:func:`flutter_mach_by_scan` is an independent check (a dense eigenvalue scan).

A batch of one system (one design, the optimizers' case) takes the same steps; its root
finder runs on Python floats with the Hurwitz margins from the eigenvalues by Orlando's
formula, one LAPACK call per step instead of the ``2n`` matrix products of the characteristic
polynomial.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
import scipy.linalg.lapack
import scipy.optimize

from fuzzywing.aero.piston import PistonMatrices, generalized_matrices
from fuzzywing.analysis.registry import AnalysisContext, register_analysis
from fuzzywing.exceptions import DomainError
from fuzzywing.structure.base import ModalResult, StructuralModel

__all__ = [
    "DEFAULT_MACH_STEP",
    "FOUND",
    "STABLE_TO_LIMIT",
    "UNSTABLE_AT_START",
    "AeroelasticSystem",
    "FlutterResult",
    "check_search_range",
    "describe_outcome",
    "divergence_mach",
    "find_flutter",
    "flutter_mach_by_scan",
    "flutter_search_options",
    "flutter_system",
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


#: Outcomes of a search, :attr:`FlutterResult.status`.
FOUND, STABLE_TO_LIMIT, UNSTABLE_AT_START = 0, 1, 2

#: Default Mach step of the search grid. The grid is set by its step, so widening the range
#: adds points instead of coarsening it.
DEFAULT_MACH_STEP = 0.25

#: Most grid points one search may take; a range or step that needs more is refused as an
#: input error (``(mach_max - mach_min) / mach_step`` above this is no flutter search).
MAX_GRID_POINTS = 1_000_000

#: Interior points of a cell refined by the hump guard (the cell is split into this many plus
#: one sub-cells), and the refinement depth: a flagged cell of the default grid is resolved
#: down to ``0.25 / 8^3 = 5e-4`` in Mach.
REFINE_POINTS = 7
REFINE_LEVELS = 3

#: The hump guard flags a cell where the cubic through the margin's four nearest samples dips
#: inside the cell below this fraction of the smaller end value (a root approaches the
#: imaginary axis there and may touch it between the samples).
DIP_FRACTION = 0.5

_MESSAGES = {
    FOUND: "loss of stability found",
    STABLE_TO_LIMIT: "no loss of stability up to the search limit",
    UNSTABLE_AT_START: "already unstable at the lowest Mach number of the search",
}


@dataclass(frozen=True)
class FlutterResult:
    """Result of a flutter search; arrays (B,) unless noted.

    Attributes
    ----------
    mach : numpy.ndarray
        Flutter (or divergence) Mach number [-]; NaN where none was found in the range
        (:attr:`status` says why).
    frequency : numpy.ndarray
        Flutter frequency ``|Im lambda|`` at the crossing [rad/s]; 0 for divergence, NaN when
        none was found.
    found : numpy.ndarray of bool
        A loss of stability was found inside the search range.
    kind : numpy.ndarray of int
        ``0`` none, ``1`` flutter, ``2`` divergence.
    status : numpy.ndarray of int
        :data:`FOUND`, :data:`STABLE_TO_LIMIT` or :data:`UNSTABLE_AT_START`.
    modes : numpy.ndarray of int, shape (B, 2)
        The two modes (0-based) with the largest participation in the critical eigenvector,
        ascending: the coalescing pair; ``-1`` when none was found.
    participation : numpy.ndarray, shape (B, n)
        ``|q_i|`` of the critical eigenvector normalized to a largest entry of 1.
    unstable_at_start : numpy.ndarray of bool
        The system is already unstable at the lowest Mach number of the search.
    nfev : int
        Batched evaluations of the stability functions.
    mach_limit : float
        The upper end of the search range.
    mach_start : float
        The lower end of the search range.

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
    status: np.ndarray
    mach_start: float = 1.0

    def message(self, index: int = 0) -> str:
        """Why sample ``index`` has the result it has, in words."""
        return describe_outcome(int(self.status[index]), float(self.mach[index]),
                                int(self.kind[index]), self.mach_start, self.mach_limit)


def describe_outcome(status: int, mach: float, kind: int, mach_min: float,
                     mach_max: float) -> str:
    """The outcome of one search in words: the crossing, or why there is none in range."""
    if status == FOUND:
        what = "divergence" if kind == DIVERGENCE else "flutter"
        return f"{what} at Mach {mach:.6g}"
    if status == STABLE_TO_LIMIT:
        return f"{_MESSAGES[status]} (Mach {mach_max:g})"
    return f"{_MESSAGES[status]} (Mach {mach_min:g})"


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


def _routh(coeffs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unstable-root count and last Hurwitz determinant of polynomials (B, N+1), leading > 0.

    Routh's theorem: the number of roots in the closed right half plane is the number of sign
    changes in the first column ``r_0, r_1, ..., r_N`` of the Routh array. The array is the
    elimination of the Hurwitz matrix, so its first column also gives the Hurwitz determinants
    ``Delta_k = r_1 r_2 ... r_k`` for a monic polynomial (Gantmacher, *Theory of Matrices* II,
    Ch. XV); ``Delta_{N-1}``, zero exactly when two roots sum to zero (a pair on the imaginary
    axis), comes with the count at no extra cost. A zero (or NaN) in the first column, the
    singular case, gives the count ``-1``: the caller counts those samples from their
    eigenvalues.

    Returns
    -------
    count : numpy.ndarray of int, shape (B,)
    delta : numpy.ndarray, shape (B,)
        ``Delta_{N-1}`` (of ``coeffs / coeffs[:, :1]``).

    """
    b, n1 = coeffs.shape
    w = (n1 + 1) // 2
    # the two current rows, entries along the first axis (contiguous per entry)
    r0 = np.zeros((w + 1, b))
    r1 = np.zeros((w + 1, b))
    r0[:(n1 + 1) // 2] = coeffs[:, 0::2].T
    r1[:n1 // 2] = coeffs[:, 1::2].T
    first = np.empty((n1, b))
    first[0], first[1] = r0[0], r1[0]
    factor = np.empty(b)
    with np.errstate(divide="ignore", invalid="ignore"):  # the singular case, flagged below
        for k in range(2, n1):
            np.divide(r0[0], r1[0], out=factor)
            r0[:-1] -= factor * r1[:-1]  # row k in place of row k-2, shifted one entry below
            r0[:-1] = r0[1:]
            r0, r1 = r1, r0
            first[k] = r1[0]
    pos = first > 0
    count = np.add.reduce(pos[1:] != pos[:-1], axis=0).astype(int)
    singular = ~(np.isfinite(first) & (first != 0)).all(axis=0)
    count[singular] = -1
    delta = np.multiply.reduce(first[1:n1 - 1], axis=0) / first[0] ** (n1 - 2)
    return count, delta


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
    :func:`_routh`'s and ``_charpoly(a)[:, -1]`` up to rounding, from one eigenvalue
    decomposition instead of the polynomial's ``N`` matrix products.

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
#: system, about equal at four).
ORLANDO_MAX_BATCH = 3


def _evaluate(system: AeroelasticSystem, mach: np.ndarray | float, method: str,
              samples: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unstable-root count and the flutter and divergence margins at (sample, Mach) points.

    ``mach`` (K,) or a float, at every sample of the batch; or, with ``samples`` (S,), the
    Mach numbers (G,) at each of those samples, the result in the order (G, S) flattened.

    ``"hurwitz"``: the count by Routh's array, the margins ``Delta_{N-1}`` and ``p(0)`` of
    the characteristic polynomial; ``"orlando"``: the same from the eigenvalues; ``"eig"``:
    the count from the eigenvalues, the product of the damping ratios ``-Re p / |p|`` of the
    roots ``p`` in the upper half plane, and ``det K(M)``. Every margin is positive while the
    system is stable.
    """
    def at(poly: np.ndarray) -> np.ndarray:
        if samples is None:
            return system._scaled(poly, mach)
        # Horner's rule broadcast over (G, S) without stacking copies of the system
        sub = poly if samples.size == system.batch else poly[:, samples]
        m = np.asarray(mach, float)[:, None, None, None]
        out = sub[-1] * m
        for j in range(sub.shape[0] - 2, 0, -1):
            out += sub[j]
            out *= m
        out += sub[0]
        return out.reshape((-1,) + out.shape[2:])

    a = at(system._state_poly)  # type: ignore[attr-defined]
    if method == "hurwitz" and a.shape[0] <= ORLANDO_MAX_BATCH:
        method = "orlando"  # the same count and margins, from one LAPACK call
    if method == "hurwitz":
        c = _charpoly(a)
        count, delta = _routh(c)
        bad = np.flatnonzero(count < 0)
        if bad.size:  # the singular case of Routh's array: the same from the eigenvalues
            lam = np.linalg.eigvals(a[bad])
            count[bad] = (lam.real >= 0).sum(axis=1)
            delta[bad] = _orlando_margins(lam)[0]
        return count, delta, c[:, -1]
    lam = np.linalg.eigvals(a)
    count = (lam.real >= 0).sum(axis=1)
    if method == "orlando":
        f, d = _orlando_margins(lam)
        return count, f, d
    # the product of the damping ratios of the oscillatory roots: like Delta_{N-1} it is zero
    # exactly when a pair is on the imaginary axis and proportional to its real part near
    # there, without the Hurwitz determinant's range of magnitudes
    upper = lam.imag > 0
    zeta = np.where(upper, -lam.real / np.where(upper, np.abs(lam), 1.0), 1.0)
    div = np.linalg.det(at(system._stiff_poly))  # type: ignore[attr-defined]
    return count, zeta.prod(axis=1), div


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
        with np.errstate(divide="ignore", invalid="ignore"):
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


def _orlando_one(system: AeroelasticSystem, kind: int) -> Callable[[float], float]:
    """The Orlando margin of kind ``kind`` of a one-system batch as a function of ``M``.

    One LAPACK ``dgeev`` call per evaluation on the matrix of :meth:`_scaled`, without numpy's
    per-call wrapping (the root finder of a single design makes several in a row).
    """
    poly = system._state_poly  # type: ignore[attr-defined]

    def margin(mach: float) -> float:
        a = system._scaled(poly, mach)[0]
        if not np.isfinite(a).all():
            return math.nan
        wr, wi, _, _, info = scipy.linalg.lapack.dgeev(a, compute_vl=0, compute_vr=0)
        if info > 0:
            raise np.linalg.LinAlgError("eigenvalues did not converge")
        f, d = _orlando_margins((wr + 1j * wi)[None])
        return float(f[0] if kind == FLUTTER else d[0])

    return margin


def _illinois_one(func: Callable[[float], float], lo: float, hi: float, flo: float,
                  fhi: float, xtol: float, maxiter: int) -> tuple[float, int]:
    """:func:`_illinois` of one bracket, on Python floats (the same updates and tests)."""
    ftol = 1e-3 * xtol * max(abs(flo), abs(fhi))
    side = 0
    x = 0.5 * (lo + hi)
    nfev = 0
    for _ in range(maxiter):
        den = fhi - flo
        xa = hi - fhi * (hi - lo) / den if den != 0.0 else math.nan
        if not (math.isfinite(xa) and lo < xa < hi):
            xa = 0.5 * (lo + hi)
        step = abs(xa - x)
        x = xa
        fx = func(xa)
        nfev += 1
        pos = fx > 0  # root in (x, hi] when f(x) > 0, else in [lo, x]
        if pos:
            lo, fl, fh = xa, fx, fhi
        else:
            hi, fl, fh = xa, flo, fx
        # Illinois: halve the value kept at an end point that survives twice in a row
        fhi = 0.5 * fh if pos and side == 1 else fh
        flo = 0.5 * fl if not pos and side == -1 else fl
        side = 1 if pos else -1
        if hi - lo <= xtol * hi or step <= xtol * xa or abs(fx) <= ftol:
            break
    return x, nfev


#: The columns of a bracket's row: its ends, the count at the upper end and both margins at
#: both ends.
_BRACKET = ("lo", "hi", "count_hi", "flutter_lo", "flutter_hi", "divergence_lo",
            "divergence_hi")

#: Systems evaluated together when grid points are stacked (bounds the work arrays).
_BLOCK = 4096

#: Grid points of a single system evaluated together in the scan (one stacked evaluation
#: covers the usual flutter range of the examples; the scan stops at the first unstable one).
_SINGLE_BLOCK = 40


@lru_cache(maxsize=16)
def _cubic_weights(points: int) -> np.ndarray:
    """Weights (3, points, 4) of the cubic through four equally spaced samples.

    For a cell between samples ``1, 2`` of the window (``[0]``), ``0, 1`` (``[1]``, the first
    cell of a sequence) and ``2, 3`` (``[2]``, the last), the cubic's values at ``points``
    interior points of the cell.
    """
    t = np.arange(1, points + 1) / (points + 1)
    nodes = np.arange(4.0)
    out = np.empty((3, points, 4))
    for w, start in enumerate((1.0, 0.0, 2.0)):
        x = start + t
        for j in range(4):
            others = nodes[nodes != j]
            out[w, :, j] = np.prod((x[:, None] - others) / (j - others), axis=1)
    out.flags.writeable = False
    return out


@lru_cache(maxsize=64)
def _windows(points: int) -> np.ndarray:
    """Index (points - 3, 4) of the windows of four consecutive samples (read-only)."""
    out = np.arange(points - 3)[:, None] + np.arange(4)[None, :]
    out.flags.writeable = False
    return out


def _dip_flags(values: np.ndarray) -> np.ndarray:
    """Cells (..., S-1) of sample sequences (..., S) where the hump guard asks for refinement.

    ``values`` are a positive margin at equally spaced points. A cell is flagged where the
    cubic through the four nearest samples dips inside it below :data:`DIP_FRACTION` of the
    smaller end value (or to zero). Sequences of fewer than four points are interpolated
    linearly, which cannot dip.
    """
    s = values.shape[-1]
    cells = s - 1
    if s < 4:
        return np.zeros(values.shape[:-1] + (cells,), bool)
    w = _cubic_weights(7)
    # windows of four samples: cell k uses k-1..k+2, the first and the last cells the window at
    # their end of the sequence
    win = values[..., _windows(s)]  # (..., S-3, 4)
    model = np.concatenate([win[..., :1, :] @ w[1].T, win @ w[0].T, win[..., -1:, :] @ w[2].T],
                           axis=-2)  # (..., S-1, 7)
    ends = np.minimum(values[..., :-1], values[..., 1:])
    low = model.min(axis=-1)
    return (low < DIP_FRACTION * ends) | ~np.isfinite(low)


def _scan(system: AeroelasticSystem, grid: np.ndarray, method: str
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """Counts and margins on the grid, each sample up to its first unstable point.

    Returns
    -------
    count : numpy.ndarray of int, shape (G, B)
        Unstable roots at each grid point (-1 past the sample's first unstable point).
    flut, div : numpy.ndarray, shape (G, B)
        The margins there (NaN past it).
    stop : numpy.ndarray of int, shape (B,)
        Index of the first unstable grid point, ``G`` where none is.
    nfev : int
        Batched evaluations.

    """
    b, g_all = system.batch, grid.size
    count = np.full((g_all, b), -1)
    flut = np.full((g_all, b), np.nan)
    div = np.full((g_all, b), np.nan)
    stop = np.full(b, g_all)
    active = np.arange(b)
    j, nfev = 0, 0
    while j < g_all and active.size:
        cap = _SINGLE_BLOCK if active.size == 1 else _BLOCK // active.size
        g = int(max(1, min(g_all - j, cap)))
        c, f, d = _evaluate(system, grid[j:j + g], method, samples=active)
        nfev += g
        c, f, d = (v.reshape(g, active.size) for v in (c, f, d))
        unstable = c > 0
        hit = unstable.any(axis=0)
        first = np.where(hit, np.argmax(unstable, axis=0), g)
        rows = np.arange(g)[:, None] <= first[None, :]  # up to and including the first
        count[j:j + g][:, active] = np.where(rows, c, -1)
        flut[j:j + g][:, active] = np.where(rows, f, np.nan)
        div[j:j + g][:, active] = np.where(rows, d, np.nan)
        stop[active[hit]] = j + first[hit]
        active = active[~hit]
        j += g
    return count, flut, div, stop, nfev


def _guard(system: AeroelasticSystem, sample: np.ndarray, xlo: np.ndarray, xhi: np.ndarray,
           f_ends: np.ndarray, d_ends: np.ndarray, method: str, level: int
           ) -> tuple[np.ndarray, np.ndarray, int]:
    """Refine the flagged cells ``[xlo, xhi]`` of samples ``sample`` (one entry per cell).

    ``f_ends``, ``d_ends`` (P, 2) are the margins at the cell ends. Each cell is split by
    :data:`REFINE_POINTS` interior points; a sub-cell whose upper end is unstable brackets a
    crossing, and stable sub-cells that the cubic guard flags again are refined in turn,
    :data:`REFINE_LEVELS` deep. Returns the brackets found, any number per sample: their
    samples and a table (K, 7) of :data:`_BRACKET` values, and the batched evaluations made.
    """
    r = REFINE_POINTS
    p = sample.size
    t = np.arange(1, r + 1) / (r + 1)
    pts = xlo[:, None] + (xhi - xlo)[:, None] * t[None, :]  # (P, r)
    c, f, d = _evaluate(system.take(np.repeat(sample, r)), pts.ravel(), method)
    nfev = 1
    c, f, d = c.reshape(p, r), f.reshape(p, r), d.reshape(p, r)
    xs = np.concatenate([xlo[:, None], pts, xhi[:, None]], axis=1)  # (P, r + 2)
    unstable = c > 0
    hit = unstable.any(axis=1)
    # index in xs of the first unstable point (r + 2, past the end, where none is)
    first = np.where(hit, np.argmax(unstable, axis=1) + 1, r + 2)
    seq_f = np.concatenate([f_ends[:, :1], f, f_ends[:, 1:]], axis=1)
    seq_d = np.concatenate([d_ends[:, :1], d, d_ends[:, 1:]], axis=1)
    h, j = np.flatnonzero(hit), first[hit]
    out = [(sample[h], np.stack([xs[h, j - 1], xs[h, j], c[h, j - 1], seq_f[h, j - 1],
                                 seq_f[h, j], seq_d[h, j - 1], seq_d[h, j]], axis=1))]
    if level < REFINE_LEVELS:
        flags = _dip_flags(np.stack([seq_f, seq_d])).any(axis=0)  # (P, r + 1) sub-cells
        flags &= np.arange(r + 1)[None, :] < (first - 1)[:, None]  # both ends stable
        kk, cc = np.nonzero(flags)
        if kk.size:
            s2, v2, nf = _guard(system, sample[kk], xs[kk, cc], xs[kk, cc + 1],
                                np.stack([seq_f[kk, cc], seq_f[kk, cc + 1]], axis=1),
                                np.stack([seq_d[kk, cc], seq_d[kk, cc + 1]], axis=1),
                                method, level + 1)
            nfev += nf
            out.append((s2, v2))
    return np.concatenate([o[0] for o in out]), np.concatenate([o[1] for o in out]), nfev


@lru_cache(maxsize=16)
def _grid(mach_min: float, mach_max: float, mach_step: float) -> np.ndarray:
    """The scan grid: ``mach_min`` in steps of ``mach_step``, the last point ``mach_max``.

    Read-only: it is shared between calls.
    """
    cells = max(1, math.ceil((mach_max - mach_min) / mach_step - 1e-9))
    grid = mach_min + mach_step * np.arange(cells + 1)
    grid[-1] = mach_max
    grid.flags.writeable = False
    return grid


def check_search_range(mach_min: float, mach_max: float, mach_step: float) -> None:
    """Refuse a search range or step that is not a flutter search (input errors).

    Raises
    ------
    DomainError
        If the range is not ``0 < mach_min < mach_max`` with finite ends, the step is not
        finite and positive, or the grid would need more than :data:`MAX_GRID_POINTS` points.

    """
    if not (math.isfinite(mach_min) and math.isfinite(mach_max) and 0 < mach_min < mach_max):
        raise DomainError(f"flutter search needs 0 < mach_min < mach_max, both finite; found "
                          f"{mach_min}, {mach_max}", quantity="flutter_mach_max")
    if not (math.isfinite(mach_step) and mach_step > 0):
        raise DomainError(f"flutter Mach step must be finite and > 0, found {mach_step}",
                          quantity="flutter_mach_step")
    points = (mach_max - mach_min) / mach_step
    if points > MAX_GRID_POINTS:
        raise DomainError(f"flutter search range [{mach_min:g}, {mach_max:g}] in steps of "
                          f"{mach_step:g} needs {points:.3g} grid points, more than "
                          f"{MAX_GRID_POINTS:,}: narrow the range (flutter_mach_max) or "
                          f"widen the step (flutter_mach_step)", quantity="flutter_mach_max")


def find_flutter(system: AeroelasticSystem, *, mach_min: float = 1.0, mach_max: float = 30.0,
                 mach_step: float = DEFAULT_MACH_STEP, method: str = "auto",
                 xtol: float = 1e-9, maxiter: int = 60) -> FlutterResult:
    """First Mach number in ``[mach_min, mach_max]`` at which the system loses stability.

    Parameters
    ----------
    system : AeroelasticSystem
        The batch of modal aeroelastic systems.
    mach_min, mach_max : float
        Search range of the Mach number [-].
    mach_step : float
        Step of the scan grid [-]; the last cell ends at ``mach_max``.
    method : {"auto", "hurwitz", "eig"}
        How the unstable roots are counted and which margins bracket the crossing:
        ``"hurwitz"`` Routh's array and the Hurwitz determinant of the characteristic
        polynomial (cheap for large batches, but ill-conditioned for many modes),
        ``"eig"`` the eigenvalues and the spectral abscissa; ``"auto"`` takes the first up
        to :data:`HURWITZ_MAX_MODES` modes.
    xtol : float
        Relative tolerance of the root.
    maxiter : int
        Iteration limit of the root finder.

    Returns
    -------
    FlutterResult
        ``mach`` is NaN where no loss of stability lies inside the range; ``status`` tells
        an instability at ``mach_min`` from stability up to ``mach_max``.

    Raises
    ------
    DomainError
        If the range or step is not finite and positive, or needs more than
        :data:`MAX_GRID_POINTS` grid points, or ``method`` is unknown.

    Notes
    -----
    The search has three stages.

    1. **Count.** At every point of the grid the unstable roots are counted (Routh's array,
       or the eigenvalues). The first grid point with a positive count brackets a loss of
       stability with the point before it, whatever happened inside the cell: two pairs
       going unstable together, one going unstable while another re-stabilizes, a
       divergence beside a flutter crossing. A sign test of one determinant cancels in
       these cases; a count does not.
    2. **Hump guard.** A root that goes unstable and back inside one cell leaves the count
       at both ends at zero. Each stable cell is tested by the cubic through the four
       nearest samples of each margin (the last Hurwitz determinant, or for ``"eig"`` the
       product of the modal damping ratios, both zero exactly when a pair of roots is on
       the imaginary axis; and ``p(0) = det K``, zero when a real root is at 0): where the
       cubic dips below :data:`DIP_FRACTION` of the smaller end value
       inside the cell, the cell is split into ``REFINE_POINTS + 1`` sub-cells whose counts
       are taken, and the test repeats on them, :data:`REFINE_LEVELS` deep. The earliest
       unstable point found brackets the crossing.
    3. **Locate.** The bracket is halved on the count until exactly one margin changes
       sign across it with the count of a single crossing (2 roots for flutter, 1 for
       divergence), then the Illinois variant of regula falsi finds that margin's root.

    Guarantee and limits: every crossing that changes the number of unstable roots between
    two grid points is found, and the first one of them is located, whatever the number of
    crossings inside the cell. A hump (a root unstable only between two grid points) is
    found when the margin's cubic model over the four nearest samples shows the dip, which
    holds when the hump is wide against the grid step relative to how the margin bends; a
    hump narrower than about a tenth of the step at the bottom of a margin that stays large
    at every sample can be missed. The margins are in floating point: a root within about
    ``1e-12`` (relative) of the axis is counted on either side.
    """
    mach_min, mach_max, mach_step = float(mach_min), float(mach_max), float(mach_step)
    check_search_range(mach_min, mach_max, mach_step)
    b, n = system.batch, system.n_modes
    if method == "auto":
        method = "hurwitz" if n <= HURWITZ_MAX_MODES else "eig"
    if method not in ("hurwitz", "eig"):
        raise DomainError(f"unknown flutter method {method!r}; available: auto, eig, hurwitz",
                          quantity="flutter_method")
    grid = _grid(mach_min, mach_max, mach_step)
    g = grid.size
    count, flut, div, stop, nfev = _scan(system, grid, method)
    unstable0 = count[0] > 0
    has = (stop < g) & ~unstable0
    # the bracket of each sample, a row of _BRACKET values
    k1 = np.minimum(stop, g - 1)
    k0 = np.maximum(k1 - 1, 0)
    cols = np.arange(b)
    brk = np.stack([grid[k0], grid[k1], count[k1, cols], flut[k0, cols], flut[k1, cols],
                    div[k0, cols], div[k1, cols]], axis=1)
    # the hump guard on each sample's stable stretch (the grid up to the last stop)
    reach = int(min(g, stop.max() + 2))
    flags = np.zeros((b, g - 1), bool)
    flags[:, :reach - 1] = _dip_flags(np.stack([flut[:reach].T, div[:reach].T])).any(axis=0)
    flags &= np.arange(g - 1)[None, :] < (stop - 1)[:, None]
    flags[unstable0] = False
    kk, cc = np.nonzero(flags)
    if kk.size:
        s, found_brk, nf = _guard(system, kk, grid[cc], grid[cc + 1],
                                  np.stack([flut[cc, kk], flut[cc + 1, kk]], axis=1),
                                  np.stack([div[cc, kk], div[cc + 1, kk]], axis=1), method, 1)
        nfev += nf
        for i in np.unique(s):  # the earliest bracket of each sample
            rows = found_brk[s == i]
            row = rows[np.argmin(rows[:, 0])]
            if not has[i] or row[0] < brk[i, 0]:
                brk[i], has[i] = row, True
    mach = np.full(b, np.nan)
    kind = np.zeros(b, int)
    idx = np.flatnonzero(has)
    if idx.size:
        root, k_idx, nf = _locate(system if idx.size == b else system.take(idx), brk[idx],
                                  method, xtol, maxiter)
        mach[idx], kind[idx] = root, k_idx
        nfev += nf
    status = np.where(unstable0, UNSTABLE_AT_START, np.where(has, FOUND, STABLE_TO_LIMIT))
    return _finish(system, mach, kind, has, status, unstable0, nfev, mach_min, mach_max)


def _locate(system: AeroelasticSystem, bracket: np.ndarray, method: str, xtol: float,
            maxiter: int) -> tuple[np.ndarray, np.ndarray, int]:
    """Root of the first crossing in each bracket (rows of :data:`_BRACKET` values).

    The bracket is stable at its lower and unstable at its upper end. It is halved on the
    count until one margin alone changes sign across it with the count of a single crossing,
    then that margin's root is found (Illinois).
    """
    b = system.batch
    lo, hi, c_hi, f_lo, f_hi, d_lo, d_hi = (bracket[:, j].copy() for j in range(7))
    nfev = 0
    for _ in range(200):
        single_f = (f_hi <= 0) & (d_hi > 0) & (c_hi == 2)
        single_d = (d_hi <= 0) & (f_hi > 0) & (c_hi == 1)
        todo = np.flatnonzero(~(single_f | single_d) & (hi - lo > xtol * hi))
        if todo.size == 0:
            break
        mid = 0.5 * (lo[todo] + hi[todo])
        c, f, d = _evaluate(system.take(todo), mid, method)
        nfev += 1
        up = c > 0
        hi[todo] = np.where(up, mid, hi[todo])
        lo[todo] = np.where(up, lo[todo], mid)
        c_hi[todo] = np.where(up, c, c_hi[todo])
        f_hi[todo], d_hi[todo] = np.where(up, f, f_hi[todo]), np.where(up, d, d_hi[todo])
        f_lo[todo], d_lo[todo] = np.where(up, f_lo[todo], f), np.where(up, d_lo[todo], d)
    root = 0.5 * (lo + hi)  # brackets narrowed to xtol without a single-crossing sign change
    kind = np.full(b, FLUTTER)
    refine = "orlando" if method == "hurwitz" and b <= ORLANDO_MAX_BATCH else method
    for k, sel, f0, f1 in ((FLUTTER, single_f, f_lo, f_hi), (DIVERGENCE, single_d, d_lo, d_hi)):
        idx = np.flatnonzero(sel)
        if idx.size == 0:
            continue
        if b == 1 and refine == "orlando":  # one system: the same steps on Python floats
            r1, nf = _illinois_one(_orlando_one(system, k), float(lo[0]), float(hi[0]),
                                   float(f0[0]), float(f1[0]), xtol, maxiter)
            root[0], kind[0] = r1, k
            nfev += nf
            continue
        sub = system.take(idx)

        def func(m: np.ndarray, i: np.ndarray, sub: AeroelasticSystem = sub, k: int = k
                 ) -> np.ndarray:
            _, f, d = _evaluate(sub if i.size == sub.batch else sub.take(i), m, refine)
            return f if k == FLUTTER else d

        r, nf = _illinois(func, lo[idx], hi[idx], f0[idx], f1[idx], xtol, maxiter)
        root[idx], kind[idx] = r, k
        nfev += nf
    return root, kind, nfev


def _finish(system: AeroelasticSystem, mach: np.ndarray, kind: np.ndarray, found: np.ndarray,
            status: np.ndarray, unstable0: np.ndarray, nfev: int, mach_min: float,
            mach_max: float) -> FlutterResult:
    """The result with the critical root's frequency and the participating modes."""
    b, n = system.omega.shape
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
    return FlutterResult(mach, freq, found, kind, modes, part, unstable0, nfev, mach_max,
                         status, mach_min)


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
    if b == 1:  # one system: LAPACK directly (the optimizers' case)
        wr, wi, _, _, info = scipy.linalg.lapack.dgeev(a[0], compute_vl=0, compute_vr=0)
        if info > 0:
            raise np.linalg.LinAlgError("eigenvalues did not converge")
        k = int(np.argmax(wr))
        out[0] = complex(wr[k], wi[k])
    elif np.any(todo):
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
                    mach_max: float = 30.0, mach_step: float = DEFAULT_MACH_STEP,
                    xtol: float = 1e-12) -> np.ndarray:
    """Lowest Mach number where ``det(K_s + K_a(M)) = 0`` (static divergence); NaN if none.

    The first sign change of the determinant on the grid, refined by Illinois.
    """
    mach_min, mach_max, mach_step = float(mach_min), float(mach_max), float(mach_step)
    check_search_range(mach_min, mach_max, mach_step)
    grid = _grid(mach_min, mach_max, mach_step)
    b = system.batch
    stiff = system._stiff_poly  # type: ignore[attr-defined]
    dets = np.stack([np.linalg.det(system._scaled(stiff, m)) for m in grid])  # (G, B)
    bad = dets[1:] <= 0
    hit = bad.any(axis=0) & (dets[0] > 0)
    t = np.argmax(bad, axis=0)
    out = np.full(b, np.nan)
    idx = np.flatnonzero(hit)
    if idx.size:
        sub = system.take(idx)

        def func(m: np.ndarray, i: np.ndarray) -> np.ndarray:
            s = sub if i.size == sub.batch else sub.take(i)
            return np.linalg.det(s._scaled(s._stiff_poly, m))  # type: ignore[attr-defined]

        ti = t[idx]
        out[idx], _ = _illinois(func, grid[ti], grid[ti + 1], dets[ti, idx],
                                dets[ti + 1, idx], xtol, 100)
    return out


def flutter_mach_by_scan(system: AeroelasticSystem, *, mach_min: float = 1.0,
                         mach_max: float = 30.0, points: int = 900) -> np.ndarray:
    """First loss of stability by a dense eigenvalue scan: an independent check of the search.

    The largest real part of the eigenvalues of the state matrix on ``points`` uniformly spaced
    Mach numbers, its first non-negative value refined by Brent's method on that largest real
    part. It shares neither the Routh count, the Hurwitz margins nor the hump guard with
    :func:`find_flutter`; it misses a hump narrower than its grid spacing. NaN where the scan
    finds no unstable point or the first point is unstable [-].
    """
    grid = np.linspace(float(mach_min), float(mach_max), int(points))
    growth = np.stack([np.linalg.eigvals(system.state_matrix(m)).real.max(axis=1)
                       for m in grid])  # (G, B)
    out = np.full(system.batch, np.nan)
    for i in range(system.batch):
        bad = np.flatnonzero(growth[:, i] >= 0)
        if bad.size == 0 or bad[0] == 0:
            continue
        one = system.take(np.array([i]))

        def largest_real(m: float, one: AeroelasticSystem = one) -> float:
            return float(np.linalg.eigvals(one.state_matrix(m)).real.max())

        out[i] = scipy.optimize.brentq(largest_real, grid[bad[0] - 1], grid[bad[0]],
                                       xtol=1e-12)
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


def flutter_system(ctx: AnalysisContext) -> AeroelasticSystem:
    """The aeroelastic system of the context's designs at the flight altitude.

    Modes ``[options].flutter_modes``, piston theory of order ``piston_order`` and modal
    damping ratio ``flutter_damping``.
    """
    opts = ctx.options
    n = opts["flutter_modes"]
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= ctx.model.n_dof:
        raise DomainError(f"flutter_modes must be a whole number from 1 to the model's "
                          f"{ctx.model.n_dof} degrees of freedom, found {n!r}",
                          quantity="flutter_modes")
    air = ctx.air()
    return AeroelasticSystem.from_model(ctx.model, ctx.modes(n),
                                        air.density, air.speed_of_sound,
                                        order=int(opts["piston_order"]), gamma=air.gamma,
                                        damping_ratio=float(opts["flutter_damping"]))


def flutter_search_options(options: Mapping[str, Any]) -> dict[str, Any]:
    """Keyword arguments of :func:`find_flutter` from a problem's ``[options]``."""
    return {"mach_min": float(options["flutter_mach_min"]),
            "mach_max": float(options["flutter_mach_max"]),
            "mach_step": float(options["flutter_mach_step"]),
            "method": str(options["flutter_method"])}


@register_analysis("flutter", requires=("modal",),
                   responses={"flutter_mach": "dimensionless", "flutter_frequency": "rad/s",
                              "flutter_found": "dimensionless",
                              "flutter_status": "dimensionless",
                              "flutter_modes": "dimensionless"})
def flutter_analysis(ctx: AnalysisContext) -> dict[str, np.ndarray]:
    """Flutter Mach number at the flight altitude of ``[flight]``.

    ``flutter_mach`` is NaN where the search found no loss of stability inside its range
    (``flutter_status``: :data:`STABLE_TO_LIMIT` or :data:`UNSTABLE_AT_START`).
    """
    system = flutter_system(ctx)
    res = find_flutter(system, **flutter_search_options(ctx.options))
    ctx.store["flutter"] = res
    return {"flutter_mach": res.mach, "flutter_frequency": res.frequency,
            "flutter_found": res.found, "flutter_status": res.status,
            "flutter_modes": res.modes}
