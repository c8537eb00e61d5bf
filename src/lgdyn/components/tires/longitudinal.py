"""A braking tire: drag from the slip ratio, with the centre of pressure's shift (seed 000).

Seed 000's tire parameters for brake chatter and squeal: the rolling radius
``R_r``, the loaded radius ``R_g``, the slope ``C_w`` of drag against slip ratio
at small slip, the tire's mass ``M_t`` and polar moment of inertia ``I_p`` (the
wheel's spin carries it, :mod:`lgdyn.components.brakes.wheel`), and ``C_x``, "the
ratio between the shift in the center of pressure and the aft deflection of the
footprint".  On the contact interface (:mod:`lgdyn.components.contact`) the tire
reads the hub's forward velocity ``vx`` and the wheel's spin ``Omega``:

    s   = (vx - R_r Omega) / vx            slip ratio, braking positive
    D   = C_w s                            drag (or mu F_z tanh(C_w s / (mu F_z)))
    F_x = -D                               on the hub, and on the aircraft
    M   = R_g D + F_z C_x D / K_x          about the axle, on the wheel

The rolling radius sets the speed at which the wheel rolls free (``Omega =
vx / R_r``, where ``s = 0``); the loaded radius is the drag's lever about the axle.
The footprint's aft deflection under the drag is ``D / K_x`` (``K_x`` the fore-aft
spring rate of the tire, which seed 000 lists for its truck chatter model; the
3-DOF list names ``C_x`` but not the rate that turns drag into deflection), and
the vertical load ``F_z``, its centre of pressure shifted aft by ``C_x D / K_x``,
adds its moment to the drag's: the footprint carries the pressure centre aft
with it, so the moment turns the wheel forward, as the drag does (a negative
``C_x`` shifts it forward).  The tire has no states: its drag follows the slip at
once, as the seed's steady slope ``C_w`` implies.

With ``friction_limit`` ``mu`` the drag saturates at ``mu F_z`` (a smooth
``tanh`` of the same initial slope, for runs that reach large slip); without it
the linear law holds at any slip.  The tire's mass moves with the hub (its
carried inertia); its spin inertia belongs to the wheel.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from lgdyn.components.block import Block, Equations
from lgdyn.components.contact import contact_inputs, contact_loads
from lgdyn.components.parameters import Bound, parameter
from lgdyn.core.errors import ParameterError
from lgdyn.core.kernel import kernel
from lgdyn.core.ops import nonzero, real, select
from lgdyn.core.signals import Signal
from lgdyn.core.types import Value

#: The wheel's spin (:class:`~lgdyn.components.brakes.wheel.Wheel`'s output).  Not a
#: ``contact.`` input: the tire's ``contact.`` inputs name the structure port that carries
#: its mass, and a second driver among them would hide it.
WHEEL_SPIN = Signal("spin_rate", "rad/s",
                    "absolute spin of the wheel, tire and rotors, rolling forward positive")


@kernel
def slip_ratio(u: Any, p: Any) -> Any:
    """``s = (vx - R_r Omega) / vx``: 0 rolling free, 1 locked."""
    return (u.contact_vx - p.rolling_radius * u.spin_rate) / u.contact_vx


@kernel
def drag(s: Any, p: Any) -> Any:
    """``D = C_w s``, or saturating at ``mu F_z`` with the same initial slope [N]."""
    limited = real(p.friction_limit) > 0.0
    cap = nonzero(p.friction_limit * p.vertical_load)
    return select(limited, cap * np.tanh(p.slip_stiffness * s / cap), p.slip_stiffness * s)


@kernel
def longitudinal_outputs(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any, Any, Any, Any]:
    """``(F_x, F_z, F_x, M about the axle on the wheel, s)``."""
    s = slip_ratio(u, p)
    d = drag(s, p)
    shift = select(real(p.fore_aft_stiffness) > 0.0,
                   p.pressure_centre_ratio * d / nonzero(p.fore_aft_stiffness), 0.0)
    moment = p.loaded_radius * d + p.vertical_load * shift
    return -d, p.vertical_load + 0.0 * s, -d, moment, s


@kernel
def tire_mass(p: Any) -> tuple[Any, Any, Any, Any]:
    """The tire's mass at the hub; its spin inertia is the wheel's."""
    return p.mass, 0.0, 0.0, 0.0


@dataclass(frozen=True, kw_only=True)
class LongitudinalTire(Block):
    """Drag from slip ratio, rolling and loaded radii, and the centre-of-pressure shift."""

    type_name = "longitudinal_tire"
    input_declarations = (*contact_inputs("contact", ("vx",)), WHEEL_SPIN)
    output_declarations = (
        *contact_loads("contact", ("fx", "fz")),
        Signal("longitudinal_force", "N", "the tire's horizontal force on the aircraft, "
                                          "forward (F_x)"),
        Signal("spin_moment", "N*m", "the ground's moment about the axle on the wheel, "
                                     "rolling direction positive"),
        Signal("slip_ratio", "1", "longitudinal slip ratio (vx - R_r Omega)/vx, braking "
                                  "positive"))
    equations = Equations(outputs=longitudinal_outputs)
    carried_inertia: ClassVar[dict[str, Any]] = {"contact": tire_mass}
    source = "seed 000 (brake chatter and squeal: R_r, R_g, C_w, M_t, C_x; K_x of its truck model)"

    rolling_radius: Value = parameter("m", "rolling radius", bound=Bound.POSITIVE, symbol="R_r")
    loaded_radius: Value = parameter("m", "loaded radius (axle height above the ground)",
                                     bound=Bound.POSITIVE, symbol="R_g")
    slip_stiffness: Value = parameter("N", "slope of drag force against slip ratio at small "
                                           "slip", bound=Bound.POSITIVE, symbol="C_w")
    mass: Value = parameter("kg", "mass of the tire", symbol="M_t", default=0.0)
    vertical_load: Value = parameter("N", "vertical load on the tire", bound=Bound.POSITIVE,
                                     symbol="F_z")
    pressure_centre_ratio: Value = parameter(
        "1", "aft shift of the centre of pressure per unit aft deflection of the footprint",
        bound=Bound.SIGNED, symbol="C_x", default=0.0)
    fore_aft_stiffness: Value | None = parameter(
        "N/m", "fore-aft spring rate of the tire (turns the drag into the footprint's "
               "deflection)", bound=Bound.POSITIVE, symbol="K_x", optional=True)
    friction_limit: Value | None = parameter(
        "1", "peak drag over vertical load (absent: the linear law at any slip)",
        bound=Bound.POSITIVE, symbol="mu_x", optional=True)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.fore_aft_stiffness is None and np.any(np.asarray(self.pressure_centre_ratio)):
            raise ParameterError("fore_aft_stiffness", "the centre-of-pressure shift "
                                 "pressure_centre_ratio needs the tire's fore-aft spring "
                                 "rate [N/m]")
