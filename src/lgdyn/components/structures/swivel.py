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

In the time domain (large-angle kinematics) the contact centre lies at
``(-a_R cos psi, y - a_R sin psi)`` from G's forward position and the CG at
``a_M`` behind G; Lagrange's equations with G driven forward at ``V`` give

    m y'' - m a_M cos(psi) psi''            = F_y cos(psi) - m a_M sin(psi) psi'^2 + Q_y
    -m a_M cos(psi) y'' + m (a_M^2 + i_M^2) psi'' = -a_R F_y + M_z + Q_psi

with the side force ``F_y`` normal to the wheel plane and the springs and
dampers in ``Q``; for small angles they are the equations above.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from lgdyn.components.base import Structure as LegacyStructure
from lgdyn.components.catalogue import STRUCTURES
from lgdyn.components.contact import DISTANCE, SPEED
from lgdyn.components.mechanics import MechanicalEquations, PortMotion, Structure
from lgdyn.components.nonlinear.steering import smoothed_freeplay_moment
from lgdyn.components.parameters import Bound, parameter, setting
from lgdyn.components.structures.torsion import KINEMATICS, LARGE_ANGLE, STEERING_MOMENT
from lgdyn.core.kernel import kernel
from lgdyn.core.ops import absolute, real, select
from lgdyn.core.signals import Signal
from lgdyn.core.types import FloatArray, Value


@kernel
def swivel_mass_matrix(x: Any, p: Any) -> tuple[tuple[Any, Any], tuple[Any, Any]]:
    """``M(psi)`` over ``(y, psi)``: the bar's mass ``m`` at ``a_M`` behind G [kg, kg m]."""
    cos = select(p.kinematics == LARGE_ANGLE, np.cos(x.yaw), 1.0)
    coupling = -p.mass * p.cg_offset * cos
    return ((p.mass, coupling), (coupling, p.mass * (p.cg_offset**2 + p.radius_of_gyration**2)))


@kernel
def bar_forces(x: Any, u: Any, p: Any, yaw_spring: Any) -> tuple[Any, Any]:
    """Springs and dampers at G with the yaw spring's moment ``yaw_spring`` [N m], the
    centripetal term ``-m a_M sin(psi) psi'^2`` of Lagrange's equations (large angles) and
    an applied yaw moment."""
    sin = select(p.kinematics == LARGE_ANGLE, np.sin(x.yaw), 0.0)
    lateral = (-p.mass * p.cg_offset * sin * x.yaw_rate**2 - p.lateral_stiffness * x.lateral
               - p.lateral_damping * x.lateral_rate)
    yaw = yaw_spring - p.yaw_damping * x.yaw_rate + u.steering_moment
    return lateral, yaw


@kernel
def swivel_forces(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any]:
    """The bar on its linear springs and dampers (:func:`bar_forces`)."""
    return bar_forces(x, u, p, -p.yaw_stiffness * x.yaw)


@kernel
def main_gear_forces(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any]:
    """The bar with the torque link behind its freeplay and the side brace's coupling
    ``-k_ypsi (psi, y)``."""
    spring = smoothed_freeplay_moment(x.yaw, p.yaw_stiffness, p.torque_link_freeplay,
                                      p.freeplay_smoothing)
    lateral, yaw = bar_forces(x, u, p, spring)
    return lateral - p.twist_coupling * x.yaw, yaw - p.twist_coupling * x.lateral


@kernel
def swivel_kinematics(t: Any, x: Any, u: Any, p: Any) -> tuple[PortMotion]:
    """The hub at ``a_R`` behind G: ``(-a_R cos psi, y - a_R sin psi)`` (small angles:
    ``(-a_R, y - a_R psi)``), G running at ``(distance, y)``."""
    large = p.kinematics == LARGE_ANGLE
    cos = select(large, np.cos(x.yaw), 1.0)
    sin = select(large, np.sin(x.yaw), 0.0)
    a = p.caster
    return (PortMotion(
        position=(u.distance - a * cos, x.lateral - select(large, a * sin, a * x.yaw), 0.0),
        yaw=x.yaw, camber=0.0, heading=(cos, sin),
        translation=((0.0, a * sin), (1.0, -a * cos), (0.0, 0.0)),
        rotation=((0.0, 0.0), (0.0, 0.0), (0.0, 1.0)),
        drift=(u.speed, 0.0, 0.0),
    ),)


@kernel
def main_gear_switches(t: Any, x: Any, u: Any, p: Any) -> tuple[Any]:
    """The torque link's freeplay edges, ``|psi| - delta_f`` (1.0 without freeplay, or
    rounded by ``freeplay_smoothing``: a smooth law has no switch)."""
    exact = (real(p.torque_link_freeplay) > 0.0) & (real(p.freeplay_smoothing) <= 0.0)
    return (select(exact, absolute(x.yaw) - p.torque_link_freeplay, 1.0),)


@STRUCTURES.register("swivel")
@dataclass(frozen=True, kw_only=True)
class Swivel(Structure, LegacyStructure):
    """Swivelling wheel on lateral and yaw springs (seed 003, section 2)."""

    coordinate_names = ("lateral", "yaw")
    coordinate_units = ("m", "rad")
    coordinate_declarations = (
        Signal("lateral", "m", "lateral displacement of link G, positive left"),
        Signal("yaw", "rad", "yaw of the bar about G, positive nose-left"))
    extra_inputs = (SPEED, DISTANCE, STEERING_MOMENT)
    mechanics = MechanicalEquations(mass_matrix=swivel_mass_matrix, forces=swivel_forces,
                                    kinematics=swivel_kinematics)
    source = "Sperling, seed 003 eqs 2.1-2.2, 3.1-3.2; seed 002's dampers"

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
    kinematics: str = setting(KINEMATICS, "kinematics: linearised, or large angles (the run's)")

    def attachment_influence(self, height: Value) -> tuple[FloatArray, FloatArray, FloatArray]:
        """G's springs hang from the attachment: G moves by ``y_a + H phi_a`` (taken at
        the ground, ``H`` below it) and the bar yaws by ``psi_a``."""
        return (np.array([[1.0, 0.0, height], [0.0, 1.0, 0.0]]), np.zeros(3),
                np.zeros(3))


@STRUCTURES.register("main_gear")
@dataclass(frozen=True, kw_only=True)
class MainGear(Swivel):
    """Main gear: strut bending and torque-link twist, coupled, with freeplay (seed 000).

    The swivelling-wheel equations with G at the strut's lateral flexibility
    and the yaw spring as the torque link: ``lateral_stiffness`` is the strut's
    lateral bending stiffness at the axle, ``yaw_stiffness`` the torque link's
    torsional stiffness, ``yaw_damping`` an optional torque-arm damper, and
    ``caster`` the mechanical trail (negative: forward trail, one of seed 000's
    MLG shimmy fixes).  ``twist_coupling`` ``k_ypsi`` [N/rad] couples side load
    and twist through a symmetric stiffness term, as a side brace attached to
    the forward part of the strut does (seed 000, main landing gear shimmy);
    ``torque_link_freeplay`` is a dead zone in the torque link.
    """

    twist_coupling: Value = parameter(
        "N/rad", "lateral-twist coupling stiffness of the strut and side brace",
        bound=Bound.SIGNED, symbol="k_ypsi", default=0.0,
    )
    torque_link_freeplay: Value | None = parameter(
        "rad", "half-width of the freeplay in the torque link", symbol="delta_f",
        optional=True,
    )
    freeplay_smoothing: Value = parameter(
        "rad", "yaw width over which the torque link freeplay's corners are rounded, -c_gamma "
        "(psi - clip_w(psi, delta_f)), within c_gamma w ln 2; 0: the exact dead zone",
        bound=Bound.NONNEGATIVE, symbol="w_f", default=0.0,
    )

    nonlinear_settings = ("torque_link_freeplay",)
    mechanics = MechanicalEquations(mass_matrix=swivel_mass_matrix, forces=main_gear_forces,
                                    kinematics=swivel_kinematics, switches=main_gear_switches,
                                    switch_count=1)
    source = "seed 000 (main landing gear shimmy) on Sperling's swivel, seed 003 sec. 2"

