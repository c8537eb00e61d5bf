"""The aircraft's forward motion over the runway: a fixed speed, or a speed that is a state.

Shimmy analyses hold the forward speed as a parameter (:class:`ConstantSpeed`);
braking makes it a state (:class:`ForwardMotion`): the aircraft's mass
decelerated by the drag of its tires and brakes.  Either drives the signals
``speed`` [m/s] and ``distance`` [m] that structures and tires read.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from lgdyn.components.block import Block, Equations
from lgdyn.components.contact import DISTANCE, SPEED
from lgdyn.components.parameters import Bound, parameter
from lgdyn.core.kernel import kernel
from lgdyn.core.signals import Signal
from lgdyn.core.types import Value


@kernel
def constant_speed_outputs(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any]:
    """``(V, V t)``: the speed [m/s] and the distance run [m]."""
    return p.speed + 0.0 * t, p.speed * t


@dataclass(frozen=True, kw_only=True)
class ConstantSpeed(Block):
    """The aircraft runs at a fixed forward speed ``V``."""

    type_name = "constant_speed"
    output_declarations = (SPEED, DISTANCE)
    feedthrough = False
    equations = Equations(outputs=constant_speed_outputs)
    source = "the shimmy literature's fixed-speed assumption (seed 003, sec. 2)"

    speed: Value = parameter("m/s", "forward speed", bound=Bound.POSITIVE, symbol="V")


@kernel
def forward_motion_derivatives(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any]:
    """``(V', s')``: Newton's law along the runway, ``m V' = F_x + T``, and ``s' = V``."""
    return (u.longitudinal_force + p.thrust) / p.mass, x.speed


@kernel
def forward_motion_outputs(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any]:
    """The speed and the distance run, from the states."""
    return x.speed, x.distance


@dataclass(frozen=True, kw_only=True)
class ForwardMotion(Block):
    """The aircraft's forward speed as a state: mass, thrust and the tires' drag.

    ``m V' = sum F_x + T`` with the horizontal forces of the gears on the
    airframe, forward positive (a braking tire's ``fx`` is negative), and a
    constant thrust or reverse thrust ``T``.
    """

    type_name = "forward_motion"
    state_declarations = (Signal("speed", "m/s", "forward speed over the runway"),
                          Signal("distance", "m", "distance run from the start"))
    input_declarations = (Signal("longitudinal_force", "N",
                                 "horizontal force of the gears on the airframe, forward",
                                 flow=True),)
    output_declarations = (SPEED, DISTANCE)
    feedthrough = False
    equations = Equations(derivatives=forward_motion_derivatives,
                          outputs=forward_motion_outputs)
    source = "Newton's second law along the runway"

    mass: Value = parameter("kg", "mass of the aircraft (or its share on this gear)",
                            bound=Bound.POSITIVE, symbol="m")
    thrust: Value = parameter("N", "constant thrust, forward positive", bound=Bound.SIGNED,
                              symbol="T", default=0.0)
