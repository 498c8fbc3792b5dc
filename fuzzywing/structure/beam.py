"""The beam wing of Example 1: a uniform clamped cantilever in bending and torsion.

The hollow symmetric double wedge (chord ``C``, thickness ``T``, semispan ``L``) has its elastic
axis, shear centre and centroid at mid-chord by symmetry, so bending and torsion are uncoupled
structurally; the only coupling is aerodynamic (piston theory, :mod:`fuzzywing.aero.piston`).

Discretisation: ``n_el`` equal elements; Euler-Bernoulli bending by cubic Hermite elements
(DOFs ``w`` [m] and ``dw/dy`` [rad] per node), St-Venant torsion by linear elements (DOF ``theta``
[rad], nose up positive per node), consistent mass matrices (Przemieniecki, *Theory of Matrix
Structural Analysis*, 1968, Ch. 5 and 11). DOF order: ``w_1, w'_1, ..., w_n, w'_n, theta_1, ...,
theta_n`` (node 0, the root, is clamped).

Because the beam is uniform, its matrices are ``K_b = EI/L^3 D Kb D`` and ``M_b = m L D Mb D``
with ``Kb``, ``Mb`` those of the unit beam and ``D = diag(1, L, 1, L, ...)``; the eigenvectors of
the unit beam serve every sample (eigenvalues scale by ``EI/(m L^4)``, resp. ``GJ/(I_p L^2)``).
That is what makes a batch of 10,000 samples cost no more than a few array operations.

The additional masses of Table 1 (fuselage, engines, fuel) are taken to sit in the fuselage, at
the clamped root: they enter the gross weight of the trim but not the wing's modes (the
uncoupled frequencies of the bare beam reproduce Table 2's omega_1, omega_2; docs/example1.md).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.linalg

from fuzzywing.exceptions import DomainError
from fuzzywing.schema import LENGTH
from fuzzywing.structure.base import (
    AeroSurface,
    ModalResult,
    StructuralModel,
    solve_with_det_sign,
)
from fuzzywing.structure.modeshares import ModeShares
from fuzzywing.structure.sections import section_properties

if TYPE_CHECKING:  # pragma: no cover
    from fuzzywing.problem import Problem

__all__ = ["DESIGN_DIMENSIONS", "SIZE_OPTION", "BeamWing", "build", "design_dimensions",
           "design_names_error", "free_dofs"]

#: Physical dimension (pint dimensionality) of each design variable of the beam, by name: the
#: maximum thickness ``T`` and the chord ``C`` of the double wedge are lengths. The loader checks
#: the ``[design.T]`` and ``[design.C]`` values against it.
DESIGN_DIMENSIONS: dict[str, str] = {"T": LENGTH, "C": LENGTH}
#: The option that sets the beam's size (:func:`free_dofs`), named in the loader's messages.
SIZE_OPTION = "beam_elements"

#: Chordwise quadrature: 2-point Gauss-Legendre on each half chord (front, rear), as chord
#: fractions. The integrands of piston theory on a beam section are polynomials of degree <= 2
#: in x on each half (the thickness slope jumps at the ridge), so this rule is exact.
_G2 = 0.5 / np.sqrt(3.0)
CHORD_POINTS = np.array([0.25 - 0.5 * _G2, 0.25 + 0.5 * _G2, 0.75 - 0.5 * _G2, 0.75 + 0.5 * _G2])
CHORD_WEIGHTS = np.full(4, 0.25)
CHORD_SIGN = np.array([1.0, 1.0, -1.0, -1.0])  # sign of the thickness slope dg/dx
#: Arm ``x_ea - x`` of the chordwise points per unit chord (elastic axis at mid-chord).
_CHORD_ARM = 0.5 - CHORD_POINTS


def _check(name: str, value: np.ndarray) -> np.ndarray:
    value = np.atleast_1d(np.asarray(value, dtype=float))
    ok = value > 0  # NaN compares false
    ok &= value < np.inf
    if not ok.all():
        found = float(value[~ok].ravel()[0])
        raise DomainError(f"{name} must be positive and finite, found {found:g} (SI)",
                          quantity=name)
    return value


def _check_all(values: Mapping[str, Any]) -> list[np.ndarray]:
    """:func:`_check` of every value by name, with one test of them all when they pass."""
    arrays = [np.asarray(v, dtype=float) for v in values.values()]
    arrays = [a if a.ndim else a.reshape(1) for a in arrays]  # np.atleast_1d
    flat = np.concatenate([a if a.ndim == 1 else a.ravel() for a in arrays])
    ok = flat > 0  # NaN compares false
    ok &= flat < np.inf
    if not ok.all():
        for name, a in zip(values, arrays, strict=True):
            _check(name, a)  # raises for the first bad value, naming it
    return arrays


@lru_cache(maxsize=16)
def _unit_beam(n_el: int, n_gauss: int) -> dict[str, np.ndarray]:
    """Matrices, eigen-solutions and interpolations of the unit cantilever (span 1)."""
    h = 1.0 / n_el
    nb, nt = 2 * n_el, n_el
    kb = np.zeros((nb + 2, nb + 2))
    mb = np.zeros((nb + 2, nb + 2))
    ke = np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                   [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]]) / h**3
    me = np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                   [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]]) * h / 420
    kt = np.zeros((nt + 1, nt + 1))
    mt = np.zeros((nt + 1, nt + 1))
    kte = np.array([[1.0, -1.0], [-1.0, 1.0]]) / h
    mte = np.array([[2.0, 1.0], [1.0, 2.0]]) * h / 6
    for e in range(n_el):
        i = slice(2 * e, 2 * e + 4)
        kb[i, i] += ke
        mb[i, i] += me
        j = slice(e, e + 2)
        kt[j, j] += kte
        mt[j, j] += mte
    # consistent load of a unit uniform line load, int N^T dy: the rigid-translation column of
    # the unclamped mass matrix, restricted to the free DOFs (the root reacts the rest)
    rigid = np.zeros(nb + 2)
    rigid[0::2] = 1.0
    line_load = (mb @ rigid)[2:]
    kb, mb, kt, mt = kb[2:, 2:], mb[2:, 2:], kt[1:, 1:], mt[1:, 1:]  # clamp the root node
    lam_b, phi_b = scipy.linalg.eigh(kb, mb)
    lam_t, phi_t = scipy.linalg.eigh(kt, mt)
    # spanwise quadrature points: n_gauss Gauss-Legendre points in each element
    gx, gw = np.polynomial.legendre.leggauss(n_gauss)
    gx, gw = 0.5 * (gx + 1.0), 0.5 * gw
    eta = ((np.arange(n_el)[:, None] + gx[None, :]) * h).ravel()
    weight = np.tile(gw * h, n_el)
    nw, nth = _interp(eta, n_el)
    return {"kb": kb, "mb": mb, "kt": kt, "mt": mt, "lam_b": lam_b, "phi_b": phi_b,
            "lam_t": lam_t, "phi_t": phi_t, "kb_inv": np.linalg.inv(kb),
            "kt_inv": np.linalg.inv(kt), "eta": eta, "weight": weight, "nw": nw, "nt": nth,
            "nw_t": np.ascontiguousarray(nw.T), "nt_t": np.ascontiguousarray(nth.T),
            # the aerodynamic points of the unit beam and unit chord, station-major
            "pt_x": np.tile(CHORD_POINTS, eta.size), "pt_eta": np.repeat(eta, CHORD_POINTS.size),
            "pt_area": np.outer(weight, CHORD_WEIGHTS).ravel(),
            "pt_sign": np.tile(CHORD_SIGN, eta.size),
            "line_load": line_load, "curvature": _curvature_rows(n_el),
            "twist_rate": _twist_rate_rows(n_el)}


def _curvature_rows(n_el: int) -> np.ndarray:
    """Rows (2 n_el, 2 n_el) giving ``w''`` of the unit beam at the element ends from its DOFs.

    The second derivative of the cubic Hermite interpolant on an element of length ``h`` with
    end values ``w0, s0, w1, s1``: ``(-6 w0 - 4h s0 + 6 w1 - 2h s1) / h^2`` at its start and
    ``(6 w0 + 2h s0 - 6 w1 + 4h s1) / h^2`` at its end (the root node is clamped). Rows
    ``0 .. n_el-1`` are the element starts, then the ends.
    """
    h = 1.0 / n_el
    start = np.array([-6.0, -4.0 * h, 6.0, -2.0 * h]) / h**2
    end = np.array([6.0, 2.0 * h, -6.0, 4.0 * h]) / h**2
    full = np.zeros((2 * n_el, 2 * n_el + 2))  # with the root node's two DOFs first
    for e in range(n_el):
        full[e, 2 * e:2 * e + 4] = start
        full[n_el + e, 2 * e:2 * e + 4] = end
    return full[:, 2:]


def _twist_rate_rows(n_el: int) -> np.ndarray:
    """Rows (2 n_el, n_el) giving ``theta'`` of the unit beam on each element, twice over.

    Linear torsion elements: ``(theta_(e+1) - theta_e) / h`` (root clamped), repeated so that
    row ``i`` belongs to the same element end as row ``i`` of :func:`_curvature_rows`.
    """
    h = 1.0 / n_el
    rate = (np.eye(n_el) - np.eye(n_el, k=-1)) / h
    return np.vstack([rate, rate])


#: Most load cases for which :meth:`BeamWing.stress` takes the unit beam's rows (one small
#: matrix product per sample); longer histories are differenced elementwise, since a large
#: product starts threaded BLAS (measured: 5x slower for one sample of 2000 time steps).
_ROW_CASES = 16


def _apply(matrix: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``matrix @ u[b]`` for every sample ``b`` of ``u`` (B, m, k), shape (B, r, k).

    A stack of small products rather than one large GEMM: a large GEMM starts threaded BLAS,
    which on a shared machine costs far more than it gains (measured: 10x slower per call
    under load); the small products stay single-threaded.
    """
    if u.shape[0] == 1:
        return (matrix @ u[0])[None]
    return np.matmul(matrix, u)


def _sample_factors(batch: int, *values: np.ndarray) -> tuple[Any, ...]:
    """Per-sample factors (B,): one sample's as Python floats, else the arrays as they are.

    A float scales an array with the same products as an array of one element, without the
    cost of array operations on one element (one design at a time, the optimizers' case);
    :func:`_per_sample_column` shapes either for the arrays it scales.
    """
    if batch == 1:
        return tuple(v.item() for v in values)
    return values


def _per_sample_column(value: Any, ndim: int) -> Any:
    """A per-sample factor for arrays of ``ndim`` axes.

    A float as it is, an array (B,) as the column (B, 1, ...) of ``ndim`` axes.
    """
    return value if isinstance(value, float) else value.reshape((-1,) + (1,) * (ndim - 1))


def _hermite(xi: np.ndarray, h: float) -> np.ndarray:
    """Cubic Hermite shape functions at local coordinates ``xi`` in [0, 1], shape (..., 4)."""
    return np.stack([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
                     3 * xi**2 - 2 * xi**3, h * (xi**3 - xi**2)], axis=-1)


def _interp(eta: np.ndarray, n_el: int) -> tuple[np.ndarray, np.ndarray]:
    """Rows interpolating bending (unit-beam DOFs) and torsion at stations ``eta`` in [0, 1]."""
    h = 1.0 / n_el
    eta = np.asarray(eta, float)
    elem = np.clip(np.floor(eta / h).astype(int), 0, n_el - 1)
    xi = eta / h - elem
    shape = _hermite(xi, h)
    nw = np.zeros(eta.shape + (2 * n_el + 2,))
    nt = np.zeros(eta.shape + (n_el + 1,))
    idx = np.indices(eta.shape)
    for a in range(4):
        nw[(*idx, 2 * elem + a)] = shape[..., a]
    nt[(*idx, elem)] = 1.0 - xi
    nt[(*idx, elem + 1)] = xi
    return nw[..., 2:], nt[..., 1:]


@lru_cache(maxsize=16)
def _mode_names(n_bending: int, n_torsion: int) -> np.ndarray:
    """Names of the candidate modes of :meth:`BeamWing.modes`: bending first, then torsion."""
    names = np.array(_mode_labels(n_bending, n_torsion))
    names.flags.writeable = False
    return names


@lru_cache(maxsize=16)
def _mode_labels(n_bending: int, n_torsion: int) -> tuple[str, ...]:
    """:func:`_mode_names` as Python strings (the labels of a batch's common order)."""
    return tuple([f"bending {i + 1}" for i in range(n_bending)] +
                 [f"torsion {i + 1}" for i in range(n_torsion)])


class BeamWing(StructuralModel):
    """Uniform clamped beam wing of double-wedge section, batched over samples.

    Parameters
    ----------
    chord, thickness : array_like, shape (B,)
        Chord ``C`` and maximum thickness ``T`` of the double wedge [m].
    semispan : array_like, shape (B,)
        Semispan ``L`` [m].
    youngs_modulus, shear_modulus : array_like, shape (B,)
        ``E`` and ``G`` [Pa].
    density : array_like, shape (B,)
        Material density [kg/m^3].
    solidity : array_like, shape (B,)
        Material area over the area of the outer diamond [-], in (0, 1].
    section_model : str
        ``"cavity"`` or ``"thin_wall"`` (:mod:`fuzzywing.structure.sections`).
    n_elements : int
        Beam elements along the span.
    n_gauss : int
        Spanwise aerodynamic points per element.

    """

    def __init__(self, chord: Any, thickness: Any, semispan: Any, youngs_modulus: Any,
                 shear_modulus: Any, density: Any, solidity: Any, *,
                 section_model: str = "cavity", n_elements: int = 20, n_gauss: int = 3) -> None:
        arrays = {"C": chord, "T": thickness, "geometry.semispan": semispan,
                  "material.youngs_modulus": youngs_modulus,
                  "material.shear_modulus": shear_modulus, "material.density": density,
                  "geometry.solidity": solidity}
        checked = _check_all(arrays)
        shapes = {v.shape for v in checked}
        b = shapes.pop() if len(shapes) == 1 else np.broadcast_shapes(*shapes)
        if len(b) != 1:
            raise DomainError(f"beam inputs must be scalars or arrays (B,), found shape {b}",
                              quantity="batch")
        c, t, span, e, g, rho, s = (v if v.shape == b else np.broadcast_to(v, b).copy()
                                    for v in checked)
        if np.count_nonzero(s > 1.0):
            raise DomainError("geometry.solidity must not exceed 1", quantity="geometry.solidity")
        if int(n_elements) < 1:
            raise DomainError("beam_elements must be >= 1", quantity="beam_elements")
        self.chord, self.thickness, self.semispan = c, t, span
        self.youngs_modulus, self.shear_modulus, self.density, self.solidity = e, g, rho, s
        self.section_model = section_model
        self.section = section_properties(section_model, c, t, s)
        self.n_elements = int(n_elements)
        self.n_gauss = int(n_gauss)
        self._ref = _unit_beam(self.n_elements, self.n_gauss)
        self.batch = int(b[0])
        self.n_dof = 3 * self.n_elements
        self._nb = 2 * self.n_elements
        self.bending_stiffness = e * self.section.inertia
        self.torsion_stiffness = g * self.section.torsion_constant
        self.mass_per_length = rho * self.section.area
        self.polar_mass_per_length = rho * self.section.polar_inertia
        self.structural_mass = self.mass_per_length * span
        self.attached_mass = np.zeros(self.batch)
        # D of the module docstring: physical DOFs -> unit-beam DOFs
        self._d = np.ones((self.batch, self._nb))
        self._d[:, 1::2] = span[:, None]
        # arm x_ea - x of the chordwise points of a station, (B, 4) [m]
        self._arm = c[:, None] * _CHORD_ARM[None, :]
        self.surface = self._surface()
        self.tip_vector = np.zeros((self.batch, self.n_dof))
        self.tip_vector[:, self._nb - 2] = 1.0

    # -- geometry -------------------------------------------------------------------------------

    def _surface(self) -> AeroSurface:
        ref = self._ref
        c, span = self.chord[:, None], self.semispan[:, None]
        chord = np.empty((self.batch, ref["pt_x"].size))
        chord[:] = c
        return AeroSurface(x=c * ref["pt_x"], y=span * ref["pt_eta"],
                           area=(span * c) * ref["pt_area"],
                           thickness_slope=(self.thickness / self.chord)[:, None] * ref["pt_sign"],
                           chord=chord, pitch_axis_x=0.5 * self.chord)

    # -- matrices ---------------------------------------------------------------------------------

    def mass_matrix(self) -> np.ndarray:
        """Consistent mass matrix, shape (B, n_dof, n_dof)."""
        out = np.zeros((self.batch, self.n_dof, self.n_dof))
        nb, span, d = self._nb, self.semispan, self._d
        out[:, :nb, :nb] = (self.mass_per_length * span)[:, None, None] * \
            d[:, :, None] * self._ref["mb"][None] * d[:, None, :]
        out[:, nb:, nb:] = (self.polar_mass_per_length * span)[:, None, None] * self._ref["mt"]
        return out

    def stiffness_matrix(self) -> np.ndarray:
        """Stiffness matrix, shape (B, n_dof, n_dof)."""
        out = np.zeros((self.batch, self.n_dof, self.n_dof))
        nb, span, d = self._nb, self.semispan, self._d
        out[:, :nb, :nb] = (self.bending_stiffness / span**3)[:, None, None] * \
            d[:, :, None] * self._ref["kb"][None] * d[:, None, :]
        out[:, nb:, nb:] = (self.torsion_stiffness / span)[:, None, None] * self._ref["kt"]
        return out

    # -- modes and statics ----------------------------------------------------------------------

    def modes(self, n: int) -> ModalResult:
        """Return the ``n`` lowest modes (bending and torsion merged by frequency per sample)."""
        ref, nb, nt = self._ref, self._nb, self.n_elements
        if n < 1 or n > self.n_dof:
            raise DomainError(f"number of modes must lie in [1, {self.n_dof}], found {n}",
                              quantity="modes")
        kb, kt = min(n, nb), min(n, nt)
        one = self.batch == 1
        ei, gj, mass, polar, span, span4 = _sample_factors(
            self.batch, self.bending_stiffness, self.torsion_stiffness, self.mass_per_length,
            self.polar_mass_per_length, self.semispan, self.semispan**4)
        sqrt = math.sqrt if one else np.sqrt
        wb = np.sqrt(ref["lam_b"][None, :kb] * _per_sample_column(ei / (mass * span4), 2))
        wt = np.sqrt(ref["lam_t"][None, :kt] * _per_sample_column(gj / (polar * (span * span)), 2))
        cand = np.zeros((self.batch, self.n_dof, kb + kt))
        cand[:, :nb, :kb] = ref["phi_b"][None, :, :kb] / self._d[:, :, None] / \
            _per_sample_column(sqrt(mass * span), 3)
        cand[:, nb:, kb:] = ref["phi_t"][None, :, :kt] / _per_sample_column(sqrt(polar * span), 3)
        omega = np.concatenate([wb, wt], axis=1)
        order = omega.argsort(axis=1, kind="stable")[:, :n]
        kinds = _mode_names(kb, kt)[order]
        same = self.batch == 1 or bool(np.all(kinds == kinds[0]))
        names = _mode_labels(kb, kt)
        labels = tuple([names[i] for i in order[0].tolist()]) if same else ()
        if self.batch == 1:  # one order: plain indexing
            return ModalResult(omega[:, order[0]], cand[:, :, order[0]], labels, kinds)
        return ModalResult(np.take_along_axis(omega, order, axis=1),
                           np.take_along_axis(cand, order[:, None, :], axis=2), labels, kinds)

    def mode_shares(self, shapes: np.ndarray) -> ModeShares:
        """Heave and twist shares of mode shapes (B, n_dof, k), exact for the beam.

        A section's mass centre lies on the elastic axis (mid-chord, by the double wedge's
        symmetry), so its kinetic energy is ``m h^2 + I_p theta^2``: the consistent-mass energy
        of the bending DOFs is the heave part, that of the torsion DOFs the twist part, and there
        is no chordwise bending (:mod:`fuzzywing.structure.modeshares`).

        Returns
        -------
        ModeShares
            ``heave`` and ``twist`` (B, k) [-]; 0 and 1 (or 1 and 0) for the beam's own modes.

        """
        ref, nb, span = self._ref, self._nb, self.semispan
        shapes = np.asarray(shapes, dtype=float)
        ub = shapes[:, :nb] * self._d[:, :, None]  # physical -> unit-beam DOFs (w, L w')
        ut = shapes[:, nb:]
        ke_b = (self.mass_per_length * span)[:, None] * np.einsum("bik,ij,bjk->bk", ub,
                                                                   ref["mb"], ub)
        ke_t = (self.polar_mass_per_length * span)[:, None] * np.einsum("bik,ij,bjk->bk", ut,
                                                                         ref["mt"], ut)
        total = ke_b + ke_t
        safe = np.where(total > 0.0, total, 1.0)
        return ModeShares(heave=np.where(total > 0.0, ke_b / safe, 0.0),
                          twist=np.where(total > 0.0, ke_t / safe, 0.0))

    def static_solve(self, F: np.ndarray) -> np.ndarray:
        """Solve ``K u = F`` exactly with the unit beam's inverse, ``F`` (B, n_dof, k)."""
        ref, nb, span, d = self._ref, self._nb, self.semispan, self._d
        u = np.empty_like(F, dtype=float)
        fb = F[:, :nb] / d[:, :, None]
        u[:, :nb] = (span**3 / self.bending_stiffness)[:, None, None] / d[:, :, None] * \
            _apply(ref["kb_inv"], fb)
        u[:, nb:] = (span / self.torsion_stiffness)[:, None, None] * \
            _apply(ref["kt_inv"], F[:, nb:])
        return u

    # -- maps to the aerodynamic points -----------------------------------------------------------

    def _stations(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Heave ``h`` (B, S, k) and twist ``theta`` (B, S, k) at the spanwise points."""
        ref, nb = self._ref, self._nb
        return (_apply(ref["nw"], u[:, :nb] * self._d[:, :, None]), _apply(ref["nt"], u[:, nb:]))

    def point_displacement(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``w = h + (x_ea - x) theta`` and ``dw/dx = -theta`` at the points, (B, P, k) each."""
        h, theta = self._stations(u)
        bsz, s, k = h.shape
        w = h[:, :, None, :] + self._arm[:, None, :, None] * theta[:, :, None, :]
        q = CHORD_POINTS.size
        return w.reshape(bsz, s * q, k), (-theta).repeat(q, axis=1)

    def point_slope(self, u: np.ndarray) -> np.ndarray:
        """``dw/dx = -theta`` at the points, (B, P, k), without the displacement."""
        theta = _apply(self._ref["nt"], u[:, self._nb:])
        q = CHORD_POINTS.size
        return (-theta).repeat(q, axis=1)

    def steady_aero_stiffness(self, coef: np.ndarray) -> np.ndarray:
        """Steady aerodynamic stiffness ``A_s`` (B, n_dof, n_dof) of point forces ``coef * dw/dx``.

        The slope is ``-theta`` at every point of a station, so only the torsion columns are
        non-zero: with ``l_s`` and ``m_s`` the station sums of ``coef`` and of ``coef`` times
        the arm ``x_ea - x``, ``A_s = [[0, D N_w^T diag(l) N_t], [0, N_t^T diag(m) N_t]]``
        (the maps of :meth:`point_slope` and :meth:`point_loads` in closed form).
        """
        nb = self._nb
        a_bt, a_tt = self._steady_aero_blocks(coef)
        out = np.zeros((self.batch, self.n_dof, self.n_dof))
        out[:, :nb, nb:] = a_bt
        out[:, nb:, nb:] = a_tt
        return out

    def _steady_aero_blocks(self, coef: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The non-zero blocks of :meth:`steady_aero_stiffness`, its torsion columns.

        Returns
        -------
        a_bt, a_tt : numpy.ndarray, shapes (B, 2 n_el, n_el) and (B, n_el, n_el)
            The bending rows [N/rad, N m/rad per the DOFs] and the torsion rows [N m/rad].

        """
        ref = self._ref
        c4 = coef.reshape(self.batch, -1, CHORD_POINTS.size)  # (B, S, 4), station-major
        lift = np.add.reduce(c4, axis=2)
        moment = np.einsum("bsq,bq->bs", c4, self._arm)
        return (self._d[:, :, None] * _apply(ref["nw_t"], lift[:, :, None] * ref["nt"]),
                _apply(ref["nt_t"], moment[:, :, None] * ref["nt"]))

    def steady_aero_solve(self, coef: np.ndarray, F: np.ndarray
                          ) -> tuple[np.ndarray, np.ndarray]:
        """Solve ``(K + A_s) u = F`` by block back-substitution; ``u`` and ``sign det`` (B,).

        ``K`` is block-diagonal (bending, torsion) and ``A_s`` acts on the twist only
        (:meth:`steady_aero_stiffness`), so ``K + A_s = [[K_b, A_bt], [0, K_t + A_tt]]``:
        the twist from the torsion block, then the bending from the unit beam's inverse of
        ``K_b``; ``det(K + A_s) = det(K_b) det(K_t + A_tt)`` with ``K_b`` positive definite.
        """
        ref, nb, span, d = self._ref, self._nb, self.semispan, self._d
        a_bt, a_tt = self._steady_aero_blocks(coef)
        gj, length, ei, span3 = _sample_factors(self.batch, self.torsion_stiffness, span,
                                                self.bending_stiffness, span**3)
        k_tt = _per_sample_column(gj / length, 3) * ref["kt"] + a_tt
        u_t, sign = solve_with_det_sign(k_tt, F[:, nb:])
        u = np.empty(F.shape)
        u[:, nb:] = u_t
        fb = (F[:, :nb] - np.matmul(a_bt, u_t)) / d[:, :, None]
        u[:, :nb] = _per_sample_column(span3 / ei, 3) / d[:, :, None] * _apply(ref["kb_inv"], fb)
        return u, sign

    def point_loads(self, f: np.ndarray) -> np.ndarray:
        """Transpose of the ``w`` map: point forces (B, P, k) -> DOF loads (B, n_dof, k)."""
        ref, nb = self._ref, self._nb
        bsz, p, k = f.shape
        q = CHORD_POINTS.size
        f4 = f.reshape(bsz, p // q, q, k)
        fh = np.add.reduce(f4, axis=2)
        ft = np.einsum("bsqk,bq->bsk", f4, self._arm)
        out = np.empty((bsz, self.n_dof, k))
        out[:, :nb] = self._d[:, :, None] * _apply(ref["nw_t"], fh)
        out[:, nb:] = _apply(ref["nt_t"], ft)
        return out

    # -- responses --------------------------------------------------------------------------------

    def stress(self, u: np.ndarray) -> np.ndarray:
        """Largest maximum principal stress magnitude over the element ends, (B, k) [Pa].

        Bending stress ``E w'' z_max`` at the ridge (top or bottom of the section, whichever is
        in tension or compression) combined with Bredt's torsional shear stress
        ``G J theta' / (2 A_e t)`` at the same point; ``w''`` of the cubic Hermite interpolant,
        ``theta'`` of the linear elements.
        """
        nb, span = self._nb, self.semispan
        if u.shape[2] <= _ROW_CASES:
            # few load cases: the unit beam's rows (two small products, few array operations)
            curv = _apply(self._ref["curvature"], u[:, :nb] * self._d[:, :, None])
            rate = _apply(self._ref["twist_rate"], u[:, nb:])
        else:  # long histories: elementwise, no large matrix product (threaded BLAS)
            curv, rate = self._end_derivatives(u)
        e, fibre, gj, shear, length = _sample_factors(
            self.batch, self.youngs_modulus, self.section.extreme_fibre, self.torsion_stiffness,
            self.section.shear_stress_per_torque(), span)
        sigma = _per_sample_column(e * fibre / (length * length), 3) * curv
        tau = _per_sample_column(gj * shear / length, 3) * rate
        principal = 0.5 * np.abs(sigma) + np.sqrt(0.25 * sigma**2 + tau**2)
        return np.maximum.reduce(principal, axis=1)

    def _end_derivatives(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``w''`` and ``theta'`` of the unit beam at the element ends, (B, 2 n_el, k) each.

        The rows of :func:`_curvature_rows` and :func:`_twist_rate_rows` written out.
        """
        nb, n_el = self._nb, self.n_elements
        h = 1.0 / n_el
        full = np.concatenate([np.zeros((u.shape[0], 2, u.shape[2])),
                               u[:, :nb] * self._d[:, :, None]], axis=1)  # with the root node
        w0, s0 = full[:, 0:-2:2], full[:, 1:-1:2]
        w1, s1 = full[:, 2::2], full[:, 3::2]
        k0 = (-6 * w0 - 4 * h * s0 + 6 * w1 - 2 * h * s1) / h**2
        k1 = (6 * w0 + 2 * h * s0 - 6 * w1 + 4 * h * s1) / h**2
        th = np.concatenate([np.zeros((u.shape[0], 1, u.shape[2])), u[:, nb:]], axis=1)
        rate = np.diff(th, axis=1) / h
        return np.concatenate([k0, k1], axis=1), np.concatenate([rate, rate], axis=1)

    def station_vector(self, y: np.ndarray | float) -> np.ndarray:
        """Selector of the vertical displacement of the elastic axis at station ``y`` [m]."""
        y = np.broadcast_to(np.asarray(y, float), (self.batch,))
        eta = y / self.semispan
        if np.any((eta < 0) | (eta > 1 + 1e-12)):
            raise DomainError("span station must lie in [0, semispan]", quantity="station")
        nw, _ = _interp(np.clip(eta, 0.0, 1.0), self.n_elements)
        r = np.zeros((self.batch, self.n_dof))
        r[:, :self._nb] = nw * self._d
        return r

    def inertia_loads(self, accel_z: np.ndarray) -> np.ndarray:
        """DOF loads of a uniform upward acceleration ``a`` (B,) [m/s^2] of the beam's mass.

        The consistent load of the line load ``-m a`` (``-M r a`` of the unclamped beam on the
        free DOFs); the additional masses sit at the root and load nothing.
        """
        a = np.broadcast_to(np.asarray(accel_z, float), (self.batch,))
        out = np.zeros((self.batch, self.n_dof))
        out[:, :self._nb] = -(a * self.mass_per_length * self.semispan)[:, None] * \
            self._d * self._ref["line_load"][None, :]
        return out


def build(problem: Problem, x: np.ndarray, params: Mapping[str, np.ndarray]) -> BeamWing:
    """Build the beam wing of ``problem`` for designs ``x`` (B, n_x) [SI] and ``params``."""
    names = problem.design.names
    x = np.atleast_2d(np.asarray(x, float))
    try:
        t, c = x[:, names.index("T")], x[:, names.index("C")]
    except ValueError as exc:
        raise DomainError(f"the beam needs design variables 'T' and 'C', found {names}",
                          quantity="design") from exc
    opts = problem.options
    return BeamWing(c, t, params["geometry.semispan"], params["material.youngs_modulus"],
                    params["material.shear_modulus"], params["material.density"],
                    params["geometry.solidity"],
                    section_model=str(opts["section_model"]),
                    n_elements=int(opts["beam_elements"]))


# --- declarations the loader checks a problem file against (no physics) ----------------------


def design_dimensions(names: Sequence[str], values: Mapping[str, Any]) -> dict[str, str]:
    """Dimension of each of ``names`` the beam knows (:data:`DESIGN_DIMENSIONS`), by name.

    ``values`` (the problem's SI data by dotted key) is not needed: the beam's variables are
    named, not placed.
    """
    return {n: DESIGN_DIMENSIONS[n] for n in names if n in DESIGN_DIMENSIONS}


def design_names_error(names: Sequence[str], values: Mapping[str, Any]) -> str | None:
    """What is wrong with the design variables ``names`` for the beam, or None."""
    if sorted(names) == sorted(DESIGN_DIMENSIONS):
        return None
    return (f"the beam's design variables are T (maximum thickness) and C (chord), one table "
            f"each; found {', '.join(names) or 'none'}")


def free_dofs(options: Mapping[str, Any], values: Mapping[str, Any]) -> int:
    """Free DOFs of the beam, the most modes it has: ``w``, ``w'`` and ``theta`` per free node."""
    return 3 * int(options["beam_elements"])
