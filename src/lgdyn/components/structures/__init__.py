"""Gear structures."""

from lgdyn.components.structures.swivel import MainGear, Swivel, swivel_matrices
from lgdyn.components.structures.torsion import Torsion, torsion_matrices

__all__ = ["MainGear", "Swivel", "Torsion", "swivel_matrices", "torsion_matrices"]
