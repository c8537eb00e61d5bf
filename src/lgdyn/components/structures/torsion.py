"""Rigid nose gear in torsion about its strut (Somieski 1997).

G. Somieski, "Shimmy analysis of a simple aircraft nose landing gear model
using different mathematical methods", Aerospace Science and Technology
1(8), 1997.  One coordinate, the yaw ``psi`` of the wheel fork about the
strut axis:

    I_z psi'' + c_psi psi' + k_psi psi = -e F_y + M_z

with ``e`` the caster (pivot to contact centre, positive aft).  The
tread-width moment ``-kappa/V psi'`` belongs to the tire.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgdyn.components.base import Structure, StructureMatrices
from lgdyn.components.catalogue import STRUCTURES
from lgdyn.components.parameters import Bound, parameter
from lgdyn.core.batch import matrix, vector
from lgdyn.core.types import Value


def torsion_matrices(
    yaw_inertia: Value, torsional_stiffness: Value, torsional_damping: Value, caster: Value
) -> StructureMatrices:
    """Linear matrices of the torsional gear, coordinate ``psi``.

    Parameters
    ----------
    yaw_inertia
        Yaw moment of inertia about the strut axis ``I_z`` [kg m^2].
    torsional_stiffness
        Torsional spring ``k_psi`` [N m/rad].
    torsional_damping
        Torsional (shimmy) damper ``c_psi`` [N m s/rad].
    caster
        Pivot to contact centre ``e``, positive aft [m].

    Returns
    -------
    StructureMatrices
        ``M = I_z``, ``C = c_psi``, ``K = k_psi``, ``J_c = -e``, ``J_psi = 1``.
    """
    return StructureMatrices(
        mass=matrix([[yaw_inertia]]),
        damping=matrix([[torsional_damping]]),
        stiffness=matrix([[torsional_stiffness]]),
        contact=vector([-np.asarray(caster, dtype=float)]),
        yaw=vector([1.0]),
    )


@STRUCTURES.register("torsion")
@dataclass(frozen=True, kw_only=True)
class Torsion(Structure):
    """Rigid pivot with yaw inertia, torsional spring and damper, and caster (Somieski 1997)."""

    coordinate_names = ("yaw",)
    coordinate_units = ("rad",)

    yaw_inertia: Value = parameter(
        "kg*m**2", "yaw inertia about the strut axis", bound=Bound.POSITIVE, symbol="I_z"
    )
    torsional_stiffness: Value = parameter("N*m/rad", "torsional spring", symbol="k_psi")
    torsional_damping: Value = parameter(
        "N*m*s/rad", "torsional (shimmy) damper", symbol="c_psi", default=0.0
    )
    caster: Value = parameter(
        "m", "strut axis to contact centre, positive aft", bound=Bound.SIGNED, symbol="e"
    )

    def matrices(self) -> StructureMatrices:
        """Linear matrices; see :func:`torsion_matrices`."""
        return torsion_matrices(
            self.yaw_inertia, self.torsional_stiffness, self.torsional_damping, self.caster
        )
