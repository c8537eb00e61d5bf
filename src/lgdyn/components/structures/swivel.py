"""Swivelling wheel on a lateral and a yaw spring (Sperling, seed 003, section 2).

A rigid bar carrying the wheel hangs from the frictionless link G.  G moves
sideways on a spring and the bar yaws about G on a second spring.  Seed 003
eqs 2.1-2.2 and 3.1-3.2 (reading ``c_y*gamma_dot`` in 2.1 as ``c_y*y``, as
the seed README says) give, with ``y`` the lateral displacement of G and
``psi`` (Sperling's ``gamma``) the yaw,

    m y'' - m a_M psi''                 + d_y y'   + c_y y   = F_y
    m (a_M^2 + i_M^2) psi'' - m a_M y'' + d_psi psi' + c_psi psi = -a_R F_y + M_z

where ``a_M`` is the distance G -> CG and ``a_R`` the distance G -> contact
centre, both positive aft; ``i_M`` is the radius of gyration about the CG.
The viscous dampers ``d_y`` and ``d_psi`` are the optional additions that
make this also seed 002's model (Esmailzadeh & Farzaneh 1999: strut spring
and damper, trail, CG at a/b, rotational shimmy damper); see
``docs/models.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgdyn.components.base import Structure, StructureMatrices
from lgdyn.components.catalogue import STRUCTURES
from lgdyn.components.parameters import Bound, parameter
from lgdyn.core.batch import matrix, vector
from lgdyn.core.types import Value


def swivel_matrices(
    mass: Value,
    radius_of_gyration: Value,
    cg_offset: Value,
    caster: Value,
    lateral_stiffness: Value,
    yaw_stiffness: Value,
    lateral_damping: Value,
    yaw_damping: Value,
) -> StructureMatrices:
    """Linear matrices of the swivelling wheel, coordinates ``(y, psi)``.

    Parameters
    ----------
    mass
        Mass of bar and wheel ``m`` [kg].
    radius_of_gyration
        Yaw radius of gyration about the CG ``i_M`` [m].
    cg_offset
        Distance from G to the CG ``a_M``, positive aft [m].
    caster
        Distance from G to the contact centre ``a_R``, positive aft [m].
    lateral_stiffness, yaw_stiffness
        Springs ``c_y`` [N/m] and ``c_psi`` [N m/rad].
    lateral_damping, yaw_damping
        Viscous dampers ``d_y`` [N s/m] and ``d_psi`` [N m s/rad].

    Returns
    -------
    StructureMatrices
        ``M``, ``C``, ``K`` of seed 003 eqs 3.1-3.2, with ``J_c = (1, -a_R)``
        and ``J_psi = (0, 1)``.
    """
    m, a_m, i_m = mass, cg_offset, radius_of_gyration
    zero = np.zeros(np.shape(m))
    return StructureMatrices(
        mass=matrix([[m, -np.multiply(m, a_m)], [-np.multiply(m, a_m),
                     np.multiply(m, np.square(a_m) + np.square(i_m))]]),
        damping=matrix([[lateral_damping, zero], [zero, yaw_damping]]),
        stiffness=matrix([[lateral_stiffness, zero], [zero, yaw_stiffness]]),
        contact=vector([1.0, -np.asarray(caster)]),
        yaw=vector([0.0, 1.0]),
    )


@STRUCTURES.register("swivel")
@dataclass(frozen=True, kw_only=True)
class Swivel(Structure):
    """Swivelling wheel on lateral and yaw springs (seed 003, section 2)."""

    coordinate_names = ("lateral", "yaw")
    coordinate_units = ("m", "rad")

    mass: Value = parameter("kg", "mass of bar and wheel", bound=Bound.POSITIVE, symbol="m")
    radius_of_gyration: Value = parameter(
        "m", "yaw radius of gyration about the CG", bound=Bound.POSITIVE, symbol="i_M"
    )
    cg_offset: Value = parameter(
        "m", "distance from link G to the CG, positive aft", bound=Bound.SIGNED, symbol="a_M"
    )
    caster: Value = parameter(
        "m", "distance from link G to the contact centre, positive aft",
        bound=Bound.SIGNED, symbol="a_R",
    )
    lateral_stiffness: Value = parameter("N/m", "lateral spring at G", symbol="c_y")
    yaw_stiffness: Value = parameter("N*m/rad", "yaw spring about G", symbol="c_gamma")
    lateral_damping: Value = parameter(
        "N*s/m", "lateral viscous damper at G (strut damping)", symbol="d_y", default=0.0
    )
    yaw_damping: Value = parameter(
        "N*m*s/rad", "yaw viscous damper about G (shimmy damper)", symbol="d_gamma", default=0.0
    )

    def matrices(self) -> StructureMatrices:
        """Linear matrices; see :func:`swivel_matrices`."""
        return swivel_matrices(
            self.mass, self.radius_of_gyration, self.cg_offset, self.caster,
            self.lateral_stiffness, self.yaw_stiffness, self.lateral_damping, self.yaw_damping,
        )
