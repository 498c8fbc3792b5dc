"""Aerodynamics on the structural models' surface points (piston theory for supersonic flow)."""

from fuzzywing.aero.piston import (
    PISTON_ORDERS,
    PistonMatrices,
    generalized_matrices,
    point_forces,
    thickness_factor,
)

__all__ = ["PISTON_ORDERS", "PistonMatrices", "generalized_matrices", "point_forces",
           "thickness_factor"]
