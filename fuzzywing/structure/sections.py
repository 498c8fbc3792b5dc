"""Section properties of the hollow symmetric double wedge (paper Example 1, Figure 1).

The outer contour is a diamond of chord ``C`` and maximum thickness ``T`` (ridge at mid-chord).
The solidity ratio ``s`` is the material area over the area enclosed by the outer diamond,
``C T / 2`` (Table 1). Two models of the hollow section, both consistent with Table 2 to 1-2 %
(see docs/example1.md):

``"thin_wall"``
    A thin wall of constant thickness ``t = A / p`` along the outer contour (perimeter
    ``p = 2 sqrt(C^2 + T^2)``): ``I = A T^2 / 12``, ``I_z = A C^2 / 12``.
``"cavity"``
    The diamond minus a similar diamond cavity scaled by ``k = sqrt(1 - s)`` (so the material
    area is ``s C T / 2``): ``I = (1 - k^4) C T^3 / 48``, ``I_z = (1 - k^4) T C^3 / 48``.

Both use Bredt's thin-walled torsion constant on the outer contour, ``J = 4 A_e^2 t / p`` with
``A_e = C T / 2`` (Bredt-Batho; e.g. Megson, *Aircraft Structures*, Sec. 18.1), and Bredt's
shear flow for the torsional shear stress, ``tau = T_q / (2 A_e t)``. With these, the paper's
initial design gives the first torsion frequency within 0.5 % (cavity) of Table 2.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fuzzywing.exceptions import UnknownNameError

__all__ = ["SECTIONS", "SectionProperties", "cavity", "section_properties", "thin_wall"]


@dataclass(frozen=True)
class SectionProperties:
    """Geometric properties of a beam cross-section; every field is an array (B,).

    Attributes
    ----------
    area : numpy.ndarray
        Material area [m^2].
    inertia : numpy.ndarray
        Second moment of area about the chord line (flap bending) [m^4].
    inertia_inplane : numpy.ndarray
        Second moment of area about the vertical axis (chordwise bending) [m^4].
    torsion_constant : numpy.ndarray
        St-Venant torsion constant ``J`` [m^4].
    wall_thickness : numpy.ndarray
        Wall thickness used for the torsional shear stress [m].
    enclosed_area : numpy.ndarray
        Area enclosed by the contour that carries the shear flow [m^2].
    extreme_fibre : numpy.ndarray
        Distance of the farthest material from the chord line [m].

    """

    area: np.ndarray
    inertia: np.ndarray
    inertia_inplane: np.ndarray
    torsion_constant: np.ndarray
    wall_thickness: np.ndarray
    enclosed_area: np.ndarray
    extreme_fibre: np.ndarray

    @property
    def polar_inertia(self) -> np.ndarray:
        """Polar second moment of area about the centroid, ``I + I_z`` [m^4]."""
        return self.inertia + self.inertia_inplane

    def shear_stress_per_torque(self) -> np.ndarray:
        """Torsional shear stress per unit torque, Bredt ``1 / (2 A_e t)`` [Pa/(N m)]."""
        return 1.0 / (2.0 * self.enclosed_area * self.wall_thickness)


def _bredt(chord: np.ndarray, thickness: np.ndarray, area: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    sqrt = math.sqrt if isinstance(chord, float) else np.sqrt  # one section's floats, or arrays
    perimeter = 2.0 * sqrt(chord * chord + thickness * thickness)
    wall = area / perimeter
    enclosed = 0.5 * chord * thickness
    return 4.0 * (enclosed * enclosed) * wall / perimeter, wall, enclosed


def thin_wall(chord: np.ndarray, thickness: np.ndarray, solidity: np.ndarray
              ) -> SectionProperties:
    """Thin-walled diamond of chord ``chord`` [m], thickness ``thickness`` [m], solidity [-]."""
    area = 0.5 * solidity * chord * thickness
    j, wall, enclosed = _bredt(chord, thickness, area)
    return SectionProperties(area, area * (thickness * thickness) / 12.0,
                             area * (chord * chord) / 12.0, j, wall,
                             enclosed, 0.5 * thickness)


def cavity(chord: np.ndarray, thickness: np.ndarray, solidity: np.ndarray) -> SectionProperties:
    """Diamond with a similar diamond cavity (scale ``k = sqrt(1 - s)``); SI in and out."""
    k2 = 1.0 - solidity
    k4 = k2 * k2  # k^4 with k^2 = 1 - s
    area = 0.5 * solidity * chord * thickness
    j, wall, enclosed = _bredt(chord, thickness, area)
    return SectionProperties(area, (1.0 - k4) * chord * thickness**3 / 48.0,
                             (1.0 - k4) * thickness * chord**3 / 48.0, j, wall, enclosed,
                             0.5 * thickness)


#: Section models by name (``[options].section_model``).
SECTIONS: dict[str, Callable[[np.ndarray, np.ndarray, np.ndarray], SectionProperties]] = {
    "cavity": cavity,
    "thin_wall": thin_wall,
}


def section_properties(model: str, chord: np.ndarray, thickness: np.ndarray,
                       solidity: np.ndarray) -> SectionProperties:
    """Properties of section model ``model`` (a key of :data:`SECTIONS`)."""
    if model not in SECTIONS:
        raise UnknownNameError("section model", model, list(SECTIONS))
    c, t, s = (np.asarray(v, float) for v in (chord, thickness, solidity))
    if c.shape == t.shape == s.shape == (1,):
        # one section (the optimizers' case): the formulas on Python floats, whose operations
        # round as numpy's do (squares written as products: numpy's ``x**2`` is ``x * x``, but
        # Python's is the C library's pow; ``x**3`` is that pow in both),
        # without the cost of some twenty array operations on one element
        one = SECTIONS[model](c.item(), t.item(), s.item())
        return SectionProperties(*(np.array([v]) for v in vars(one).values()))
    return SECTIONS[model](c, t, s)
