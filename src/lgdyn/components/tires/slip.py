"""Slip theory: a point contact whose side force follows its slip angle at once.

Sperling (seed 003, Figures 3.3 and 3.5, theory 1): the contact point R slides
sideways with a finite slip velocity proportional to the side force, so the
tire has no states of its own:

    alpha = psi - (dy_c/dt) / V,   F_y = C_Falpha alpha,   M_z = -C_Malpha alpha

(Sperling's slip theory has ``M_z = 0``: ``aligning_stiffness = 0``, the
default).  As ``C_Falpha -> inf`` the contact stops sliding and the model
becomes the rigid wheel of eq 2.3 (tested).

In the time domain the slip angle may be ``atan`` of the wheel-frame
velocities, or seed 001's eq 5, ``alpha = atan(|V_lat / max(V, V_eps)|)
V_lat / (V_eps + |V_lat|)`` with ``V_eps = g/400`` (its sign that of the
side force it causes); the side force may follow seed 001's cubic or the
Magic Formula, as on the relaxation tire.  Seed 001's slip angle vanishes
quadratically below ``V_eps``, "to prevent stiffness of the equations at
small lateral velocity": its linearisation about straight running has no
cornering stiffness at all, and lgdyn's linear model of it says so.

The block form (:class:`Slip`'s ``equations``) is this nonlinear model, the
one source of its linearisation and its time-domain kernel: ``v_lat`` and
``v_long`` are the wheel-frame velocities of the contact centre with
large-angle kinematics (``dy_c/dt - V psi`` and ``V`` with small angles), and
the linear slip angle is ``-v_lat / V``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from lgdyn.components.base import Tire
from lgdyn.components.block import Block, Equations
from lgdyn.components.catalogue import TIRES
from lgdyn.components.contact import SPEED, contact_inputs
from lgdyn.components.nonlinear.tire_forces import seed001_slip_angle
from lgdyn.components.parameters import option, parameter, setting
from lgdyn.components.structures.torsion import KINEMATICS
from lgdyn.components.tires._force_law import (
    SideForceLaw,
    by_law,
    cubic_side_force,
    linear_side_force,
    magic_formula_law,
)
from lgdyn.components.tires._inertia import TireInertia
from lgdyn.components.tires.moreland import LATERAL_LOADS, wheel_frame_velocities
from lgdyn.core.kernel import kernel
from lgdyn.core.ops import absolute, arctan2, select
from lgdyn.core.types import Value

#: Seed 001 eq 5: V_eps = g / 400 [m/s], "about an inch per second".
V_EPS = 9.80665 / 400.0
#: The choices of the ``slip_kinematics`` option, and their codes in the block's equations.
SLIP_KINEMATICS = ("linear", "atan", "seed001")
SLIP_ATAN, SLIP_SEED001 = (float(SLIP_KINEMATICS.index(c)) for c in ("atan", "seed001"))


@kernel
def slip_angle(u: Any, p: Any) -> Any:
    """The slip angle [rad]: ``-v_lat/V``, ``atan2(-v_lat, |v_long|)`` or seed 001's eq 5
    of ``(-v_lat, |v_long|)``, by ``slip_kinematics``."""
    lateral, forward = wheel_frame_velocities(u, p)
    rolling = absolute(forward)
    return select(p.slip_kinematics == SLIP_SEED001, seed001_slip_angle(-lateral, rolling, V_EPS),
                  select(p.slip_kinematics == SLIP_ATAN, arctan2(-lateral, rolling),
                         -lateral / u.speed))


@kernel
def slip_outputs(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any]:
    """``(F_y, M_z)``: the linear side-force law at the slip angle, and ``-C_Malpha alpha``."""
    alpha = slip_angle(u, p)
    return linear_side_force(alpha, 0.0, p), -p.aligning_stiffness * alpha


@kernel
def slip_outputs_cubic(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any]:
    """``(F_y, M_z)``: seed 001's cubic at the slip angle, and ``-C_Malpha alpha``."""
    alpha = slip_angle(u, p)
    return cubic_side_force(alpha, 0.0, p), -p.aligning_stiffness * alpha


@kernel
def slip_outputs_magic_formula(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any]:
    """``(F_y, M_z)``: the Magic Formula at the slip angle, and ``-C_Malpha alpha``."""
    alpha = slip_angle(u, p)
    return magic_formula_law(alpha, 0.0, p), -p.aligning_stiffness * alpha


#: The equations of each side-force law (:data:`~lgdyn.components.tires._force_law.
#: SIDE_FORCE_LAWS`' names): a tire evaluates its own law only.
SLIP_EQUATIONS = by_law({
    "linear": Equations(outputs=slip_outputs),
    "cubic": Equations(outputs=slip_outputs_cubic),
    "magic_formula": Equations(outputs=slip_outputs_magic_formula)})


@TIRES.register("slip")
@dataclass(frozen=True, kw_only=True)
class Slip(TireInertia, SideForceLaw, Block, Tire):
    """Slip theory (seed 003, theory 1): side force proportional to the slip angle, no lag."""

    state_names = ()
    state_units = ()
    input_declarations = (*contact_inputs("contact", ("vx", "vy", "yaw")), SPEED)
    output_declarations = LATERAL_LOADS
    #: The default law's equations; :meth:`equation_set` gives the block's own.
    equations = SLIP_EQUATIONS["linear"]
    source = "Sperling, seed 003 theory 1; seed 001 eqs 4-7 (slip angle eq 5)"
    nonlinear_settings = ("slip_kinematics", "side_force_law")

    cornering_stiffness: Value = parameter("N/rad", "side force per slip angle",
                                           symbol="C_Falpha")
    aligning_stiffness: Value = parameter(
        "N*m/rad", "aligning moment per slip angle, positive restores (0 in Sperling)",
        symbol="C_Malpha", default=0.0,
    )
    slip_kinematics: str = option(SLIP_KINEMATICS,
                                  "slip angle: -v_lat/V, atan of the velocities, or seed 001 "
                                  "eq 5 with V_eps = g/400 (time domain)")
    kinematics: str = setting(KINEMATICS, "kinematics: linearised, or large angles (the run's)")

    def __post_init__(self) -> None:
        super().__post_init__()
        self.check_law()

    def equation_set(self) -> Equations:
        """The equations of this tire's side-force law."""
        return SLIP_EQUATIONS[self.side_force_law]

