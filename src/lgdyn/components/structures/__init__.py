"""Gear structures."""

from lgdyn.components.structures.swivel import Swivel, swivel_matrices
from lgdyn.components.structures.torsion import Torsion, torsion_matrices

__all__ = ["Swivel", "Torsion", "swivel_matrices", "torsion_matrices"]
