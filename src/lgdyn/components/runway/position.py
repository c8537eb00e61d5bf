"""The aircraft's distance run along the runway, for a ground profile under a braked gear.

A model whose forward speed is a state (:class:`~lgdyn.components.motion.ForwardMotion`)
has no distance: the structures' ``distance`` input takes its default, and their hubs
stay at the start of the runway.  A rough runway needs the distance (the profile is read
at the hub's position along the runway).  This block integrates it,

    x' = V,

from the speed, and gives it to the structures (their ``distance`` input, joined
automatically by its name).  Its state grows through any operating point: hold it
(``[operating_point] hold = ["NAME.distance"]``) at its guess, the aircraft's position
when the run starts (the structures then place the hub there, and the ground under it is
read there).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from lgdyn.components.block import Block, Equations
from lgdyn.components.contact import DISTANCE, SPEED
from lgdyn.core.kernel import kernel
from lgdyn.core.signals import Signal


@kernel
def position_derivatives(t: Any, x: Any, u: Any, p: Any) -> tuple[Any]:
    """``x' = V``."""
    return (u.speed + 0.0 * x.distance,)


@kernel
def position_outputs(t: Any, x: Any, u: Any, p: Any) -> tuple[Any]:
    """The distance, from the state."""
    return (x.distance,)


@dataclass(frozen=True, kw_only=True)
class RunwayPosition(Block):
    """The distance run along the runway, the integral of the forward speed."""

    type_name = "runway_position"
    state_declarations = (Signal("distance", "m", "distance run along the runway"),)
    input_declarations = (SPEED,)
    output_declarations = (DISTANCE,)
    feedthrough = False
    equations = Equations(derivatives=position_derivatives, outputs=position_outputs)
    source = "kinematics: the distance is the integral of the forward speed"
