"""The structural-model interface shared by the beam wing and the finite-element wing.

Every analysis (trim, modes, flutter, landing, taxiing, gust) is written once against
:class:`StructuralModel`; the beam of Example 1 (:mod:`fuzzywing.structure.beam`) and the
finite-element wing of Example 2 (:mod:`fuzzywing.structure.fem`) implement it.

Conventions
-----------
* Every array carries a leading batch axis ``B`` (samples of parameters or designs; ``B = 1`` for
  one design). A model vectorizes over ``B`` where it can; it may loop internally.
* SI units throughout (m, kg, s, N, Pa, rad).
* Axes: ``x`` chordwise, aft positive, measured from the root leading edge; ``y`` spanwise from
  the root (clamped); ``z`` (and every displacement called ``w``) upward.
* A displacement state ``u`` has shape ``(B, n_dof, k)``: ``k`` load cases or mode shapes side by
  side. Generalized loads ``F`` have the same shape and are work-conjugate to ``u``.
* :meth:`StructuralModel.point_loads` is the transpose of the ``w`` part of
  :meth:`StructuralModel.point_displacement`: for any ``u`` and point forces ``f``,
  ``sum(f * w(u)) == sum(u * point_loads(f))`` (virtual work). The piston-theory matrices rely on
  this.

Changes to this contract are additive only; each is noted here with its date.

* 2026-12-14: :meth:`StructuralModel.point_slope` (optional override; the default takes the
  slope from :meth:`StructuralModel.point_displacement`), used by the steady trim iteration.
* 2026-12-14: :meth:`StructuralModel.steady_aero_stiffness` (optional override; the default
  maps the ``n_dof`` unit states through :meth:`StructuralModel.point_slope` and
  :meth:`StructuralModel.point_loads`) and :meth:`StructuralModel.steady_aero_solve`
  (optional override; the default factorizes ``K + A_s`` densely), used by the direct trim.
* 2026-12-22: :meth:`StructuralModel.mode_shares` (optional override; the default raises
  ``NotImplementedError``), the heave and twist shares of mode shapes
  (:mod:`fuzzywing.structure.modeshares`), used by the modal analysis to find the bending- and
  torsion-like modes (options ``frequency_1_mode``, ``frequency_2_mode``).
"""

from __future__ import annotations

import abc
from dataclasses import dataclass

import numpy as np
import scipy.linalg.lapack

from fuzzywing.structure.modeshares import ModeShares

__all__ = ["AeroSurface", "ModalResult", "StructuralModel", "solve_with_det_sign"]


@dataclass(frozen=True)
class AeroSurface:
    """Quadrature points on the wing's mid-surface where piston-theory pressures act.

    One point stands for a patch of the planform; the pressure difference (lower minus upper)
    at the point times ``area`` is the vertical force on the patch. The section is symmetric
    about the mid-surface; ``thickness_slope`` is that of the upper surface.

    Attributes
    ----------
    x : numpy.ndarray, shape (B, P)
        Chordwise position, aft positive, from the root leading edge [m].
    y : numpy.ndarray, shape (B, P)
        Spanwise station from the root [m].
    area : numpy.ndarray, shape (B, P)
        Planform area the point represents (quadrature weight) [m^2].
    thickness_slope : numpy.ndarray, shape (B, P)
        ``dg/dx`` of the section half-thickness ``g(x)`` at the point [-]; for a double wedge of
        thickness ratio ``tau`` it is ``+tau`` ahead of the ridge and ``-tau`` behind it.
    chord : numpy.ndarray, shape (B, P)
        Local chord at the point [m].
    pitch_axis_x : numpy.ndarray, shape (B,)
        Chordwise position of the axis about which the root angle of attack is applied [m].

    """

    x: np.ndarray
    y: np.ndarray
    area: np.ndarray
    thickness_slope: np.ndarray
    chord: np.ndarray
    pitch_axis_x: np.ndarray

    @property
    def n_points(self) -> int:
        """Number of points ``P``."""
        return int(self.x.shape[-1])

    @property
    def planform_area(self) -> np.ndarray:
        """Sum of the point areas, shape (B,) [m^2]."""
        return self.area.sum(axis=-1)


@dataclass(frozen=True)
class ModalResult:
    """Natural frequencies and mass-normalized mode shapes.

    Attributes
    ----------
    omega : numpy.ndarray, shape (B, n)
        Circular natural frequencies in ascending order [rad/s].
    shapes : numpy.ndarray, shape (B, n_dof, n)
        Mode shapes normalized so that ``shapes^T M shapes = I`` (unit generalized mass);
        column ``j`` belongs to ``omega[:, j]``.
    labels : tuple of str, optional
        A short name of each mode when the model knows one for every sample (e.g. ``"bending 1"``);
        empty when the order differs between samples. Use :attr:`kinds` for per-sample names.
    kinds : numpy.ndarray of str, shape (B, n), optional
        Per-sample name of each mode (``"bending 1"``, ``"torsion 1"``, ...), or ``None``.

    """

    omega: np.ndarray
    shapes: np.ndarray
    labels: tuple[str, ...] = ()
    kinds: np.ndarray | None = None

    @property
    def n_modes(self) -> int:
        """Number of modes ``n``."""
        return int(self.omega.shape[-1])

    @property
    def frequency_hz(self) -> np.ndarray:
        """Natural frequencies [Hz], shape (B, n)."""
        return self.omega / (2.0 * np.pi)

    def truncate(self, n: int) -> ModalResult:
        """Return the first ``n`` modes."""
        if n > self.n_modes:
            raise ValueError(f"asked for {n} modes, only {self.n_modes} computed")
        if n == self.n_modes and len(self.labels) <= n:  # all of them: the result is immutable
            return self
        kinds = None if self.kinds is None else self.kinds[:, :n]
        return ModalResult(self.omega[:, :n], self.shapes[:, :, :n], self.labels[:n], kinds)


class StructuralModel(abc.ABC):
    """A linear structural model of one half wing, clamped at the root, batched over ``B``.

    Subclasses set :attr:`batch`, :attr:`n_dof`, :attr:`surface`, :attr:`tip_vector`,
    :attr:`structural_mass` (and optionally :attr:`attached_mass`) and implement the abstract
    methods. Shapes are given in the method docstrings.
    """

    #: Number of samples ``B``.
    batch: int
    #: Number of degrees of freedom (after the root clamp).
    n_dof: int
    #: Where the piston-theory pressures act.
    surface: AeroSurface
    #: Vertical tip deflection selector, shape (B, n_dof): ``tip = tip_vector @ u``; for a swept or
    #: twisted tip it is the largest-deflection tip point of the documented model.
    tip_vector: np.ndarray
    #: Mass of the half wing's structure, shape (B,) [kg].
    structural_mass: np.ndarray
    #: Non-structural mass carried by the half-wing model (engines, fuel on the wing), shape (B,)
    #: [kg]; zero when every additional mass sits at the (clamped) root.
    attached_mass: np.ndarray

    # -- matrices ------------------------------------------------------------------------------

    @abc.abstractmethod
    def mass_matrix(self) -> np.ndarray:
        """Mass matrix, shape (B, n_dof, n_dof) [kg and kg m^2 per the DOFs]."""

    @abc.abstractmethod
    def stiffness_matrix(self) -> np.ndarray:
        """Stiffness matrix, shape (B, n_dof, n_dof) [N/m, N m/rad per the DOFs]."""

    # -- modes and statics ----------------------------------------------------------------------

    @abc.abstractmethod
    def modes(self, n: int) -> ModalResult:
        """Return the ``n`` lowest natural modes (``omega`` ascending, mass-normalized)."""

    def mode_shares(self, shapes: np.ndarray) -> ModeShares:
        """Heave and twist shares of mode shapes (:mod:`fuzzywing.structure.modeshares`).

        Parameters
        ----------
        shapes : numpy.ndarray, shape (B, n_dof, k)
            Mode shapes [m, rad per the DOFs] (any scale: the shares are ratios).

        Returns
        -------
        ModeShares
            ``heave`` and ``twist``, each (B, k) [-].

        Raises
        ------
        NotImplementedError
            In this default: a model that can tell its strips and masses overrides it.

        """
        raise NotImplementedError(f"the {type(self).__name__} model does not split its modes "
                                  f"into heave and twist (StructuralModel.mode_shares)")

    @abc.abstractmethod
    def static_solve(self, F: np.ndarray) -> np.ndarray:
        """Solve ``K u = F``; ``F`` and ``u`` have shape (B, n_dof, k) [N | m]."""

    # -- the maps to the aerodynamic points --------------------------------------------------------

    @abc.abstractmethod
    def point_displacement(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Upward displacement ``w`` [m] and slope ``dw/dx`` [-] at the surface points.

        Parameters
        ----------
        u : numpy.ndarray, shape (B, n_dof, k)
            Displacement states [m, rad per the DOFs].

        Returns
        -------
        w, wx : numpy.ndarray, shape (B, P, k)

        """

    def point_slope(self, u: np.ndarray) -> np.ndarray:
        """Slope ``dw/dx`` (B, P, k) [-] at the surface points; override when cheaper."""
        return self.point_displacement(u)[1]

    def steady_aero_stiffness(self, coef: np.ndarray) -> np.ndarray:
        """Steady aerodynamic stiffness ``A_s`` (B, n_dof, n_dof) of point forces ``coef * dw/dx``.

        ``coef`` (B, P) [N] are the steady point forces per unit slope (piston theory,
        :func:`fuzzywing.aero.piston.steady_force_coefficients`); ``A_s u`` is minus the
        generalized load of the forces ``coef * point_slope(u)``, so the steady aeroelastic
        equilibrium is ``(K + A_s) u = F``. The default maps the ``n_dof`` unit states
        (work arrays of ``B x P x n_dof``); override where the maps have a closed form.
        """
        eye = np.broadcast_to(np.eye(self.n_dof), (self.batch, self.n_dof, self.n_dof))
        return -self.point_loads(coef[:, :, None] * self.point_slope(eye))

    def steady_aero_solve(self, coef: np.ndarray, F: np.ndarray
                          ) -> tuple[np.ndarray, np.ndarray]:
        """Solve the steady aeroelastic equilibrium ``(K + A_s) u = F`` exactly.

        ``coef`` (B, P) [N] as in :meth:`steady_aero_stiffness`; ``F`` and ``u`` (B, n_dof, k).
        Returns ``u`` and the sign of ``det(K + A_s)`` (B,), which tells a state beyond static
        divergence (``<= 0``). The default factorizes the dense ``K + A_s``; override where
        its structure allows a cheaper exact solve.
        """
        return solve_with_det_sign(self.stiffness_matrix() + self.steady_aero_stiffness(coef), F)

    @abc.abstractmethod
    def point_loads(self, f: np.ndarray) -> np.ndarray:
        """Generalized DOF loads of vertical point forces ``f`` (B, P, k) [N] -> (B, n_dof, k).

        The transpose of the ``w`` map of :meth:`point_displacement`.
        """

    # -- responses ---------------------------------------------------------------------------------

    @abc.abstractmethod
    def stress(self, u: np.ndarray) -> np.ndarray:
        """Largest maximum-principal-stress magnitude over the wing, shape (B, k) [Pa]."""

    @abc.abstractmethod
    def station_vector(self, y: np.ndarray | float) -> np.ndarray:
        """Selector of the vertical displacement at span station ``y`` [m], shape (B, n_dof).

        ``y`` is a float or an array (B,). The point lies on the elastic axis (beam) or at the
        documented gear/reference point of the station (FE wing). ``r @ u`` is that displacement.
        """

    @abc.abstractmethod
    def inertia_loads(self, accel_z: np.ndarray) -> np.ndarray:
        """DOF loads of a uniform upward acceleration ``accel_z`` (B,) [m/s^2], shape (B, n_dof).

        The load is ``-M r accel_z`` (d'Alembert) for the rigid upward translation ``r``,
        including the attached masses; a positive acceleration loads the wing downward.
        """


def solve_with_det_sign(kmat: np.ndarray, rhs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Solve ``kmat u = rhs`` ((B, n, n), (B, n, k)); return ``u`` and the signs of the dets (B,).

    One sample: one LU factorization (LAPACK ``gesv``: ``getrf`` then ``getrs``, in one call)
    gives both; the sign of ``det`` is that of the product of ``U``'s diagonal, flipped by
    each row interchange. Measured at ``n = 60``: 50 us against 105 us for
    ``numpy.linalg.slogdet`` and ``solve``, which factorize twice and check their input. More
    samples: numpy's stacked routines, whose loop over the samples runs in C.

    Raises
    ------
    numpy.linalg.LinAlgError
        If a matrix is exactly singular (as ``numpy.linalg.solve``).

    """
    if kmat.shape[0] != 1:
        sign, _ = np.linalg.slogdet(kmat)
        return np.linalg.solve(kmat, rhs), sign
    lu, piv, u, info = scipy.linalg.lapack.dgesv(kmat[0], rhs[0])
    if info > 0:
        raise np.linalg.LinAlgError("Singular matrix")
    swaps = np.count_nonzero(piv != np.arange(piv.size))
    sign = np.multiply.reduce(np.sign(lu.diagonal())) * (-1.0 if swaps % 2 else 1.0)
    return u[None], np.array([sign])
