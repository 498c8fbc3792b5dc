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

Every evaluation, for a batch or for one system, goes through one compiled kernel
(:mod:`~fuzzywing.analysis.flutter.hurwitz`: Horner's rule, Faddeev-LeVerrier and Routh's
array at each (sample, Mach) point), so a system alone and in a batch takes the same values.
A batch of one (one design, the optimizers' case) takes the same steps with the batch's
evaluations, brackets, tests and updates (the scan, the hump guard, the single-crossing test,
the halving step and the Illinois update are shared); the halving and the root finder run on
the sample's Python floats, calling the kernel one point at a time.
"""
from fuzzywing.analysis.flutter.analysis import (
    flutter_analysis,
    flutter_search_options,
    flutter_system,
)
from fuzzywing.analysis.flutter.checks import divergence_mach, flutter_mach_by_scan
from fuzzywing.analysis.flutter.modes import track_modes
from fuzzywing.analysis.flutter.polynomial import HURWITZ_MAX_MODES
from fuzzywing.analysis.flutter.result import (
    DIVERGENCE,
    FLUTTER,
    FOUND,
    NONE,
    STABLE_TO_LIMIT,
    UNSTABLE_AT_START,
    FlutterResult,
    describe_outcome,
)
from fuzzywing.analysis.flutter.search import (
    DEFAULT_MACH_STEP,
    MAX_GRID_POINTS,
    check_search_range,
    find_flutter,
)
from fuzzywing.analysis.flutter.system import AeroelasticSystem

__all__ = [
    "DEFAULT_MACH_STEP",
    "DIVERGENCE",
    "FLUTTER",
    "FOUND",
    "HURWITZ_MAX_MODES",
    "MAX_GRID_POINTS",
    "NONE",
    "STABLE_TO_LIMIT",
    "UNSTABLE_AT_START",
    "AeroelasticSystem",
    "FlutterResult",
    "check_search_range",
    "describe_outcome",
    "divergence_mach",
    "find_flutter",
    "flutter_analysis",
    "flutter_mach_by_scan",
    "flutter_search_options",
    "flutter_system",
    "track_modes",
]
