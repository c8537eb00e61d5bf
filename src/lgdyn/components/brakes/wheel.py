"""The spin of a braked wheel: a state of its own.

The wheel, its tire and the brake's rotors (the discs keyed to the wheel)
turn together on frictionless bearings about the axle, at the absolute spin
rate ``Omega`` (rolling forward positive).  Every moment about the axle on
them sums in the flow input ``spin_moment``: the ground's, through the tire
(its drag at the loaded radius and the vertical load's shifted centre of
pressure, :mod:`lgdyn.components.tires.longitudinal`), and the brake's on its
rotors (:mod:`lgdyn.components.brakes.lining`):

    (I_p + I_w) Omega' = M_ground - T_b

Why the spin is a state (seed 000, "Brake chatter and squeal"): the seed's
three degrees of freedom are the structure's and the airplane's, but its tire
parameters include the tire's polar moment of inertia ``I_p`` and the slope
``C_w`` of drag against slip ratio.  A slip ratio needs a wheel speed that
differs from the rolling speed, and ``I_p`` has no role unless that speed has
dynamics; and the negative damping acts on the rotor-stator sliding velocity,
``r_b (Omega - beta')``, so the rotor's speed must be free to move against the
stator's.  With the spin slaved to the hub (rolling without slip) ``C_w`` and
``I_p`` would drop out.  The spin is a first-order state: the wheel's angle does
not enter any force.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from lgdyn.components.block import Block, Equations
from lgdyn.components.parameters import Bound, parameter
from lgdyn.core.kernel import kernel
from lgdyn.core.signals import Signal
from lgdyn.core.types import Value

#: The spin rate a wheel drives, rolling forward positive.
SPIN_RATE = Signal("spin_rate", "rad/s",
                   "absolute spin of the wheel, tire and rotors, rolling forward positive")


@kernel
def wheel_derivatives(t: Any, x: Any, u: Any, p: Any) -> tuple[Any]:
    """``Omega' = sum M / (I_p + I_w)`` [rad/s^2]."""
    return (u.spin_moment / (p.tire_polar_inertia + p.wheel_polar_inertia),)


@kernel
def wheel_outputs(t: Any, x: Any, u: Any, p: Any) -> tuple[Any]:
    """The spin rate, from the state."""
    return (x.spin_rate,)


@dataclass(frozen=True, kw_only=True)
class Wheel(Block):
    """A wheel, its tire and the brake's rotors spinning about the axle."""

    type_name = "wheel"
    state_declarations = (SPIN_RATE,)
    input_declarations = (Signal("spin_moment", "N*m",
                                 "moments about the axle on the wheel, rolling direction "
                                 "positive (the ground's through the tire, the brake's on "
                                 "the rotors)", flow=True),)
    output_declarations = (SPIN_RATE,)
    feedthrough = False
    equations = Equations(derivatives=wheel_derivatives, outputs=wheel_outputs)
    source = "Newton's law for the wheel's spin; I_p from seed 000 (brake chatter and squeal)"

    tire_polar_inertia: Value = parameter("kg*m**2", "polar moment of inertia of the tire",
                                          bound=Bound.POSITIVE, symbol="I_p")
    wheel_polar_inertia: Value = parameter(
        "kg*m**2", "polar moment of inertia of the wheel rim and the brake's rotors",
        symbol="I_w", default=0.0)


@kernel
def held_spin_outputs(t: Any, x: Any, u: Any, p: Any) -> tuple[Any]:
    """The held spin rate."""
    return (p.spin_rate + 0.0 * t,)


@dataclass(frozen=True, kw_only=True)
class HeldSpin(Block):
    """A wheel held at a fixed spin rate: the limit of a wheel of infinite polar inertia.

    It removes the spin's degree of freedom (and, with a fixed speed, the tire's
    slip) from the brake chatter model, leaving the strut and the brake: the
    closed-form limit of ``docs/brake_chatter.md``.
    """

    type_name = "held_spin"
    output_declarations = (SPIN_RATE,)
    feedthrough = False
    equations = Equations(outputs=held_spin_outputs)
    source = "the limit I_p -> infinity of the wheel's spin"

    spin_rate: Value = parameter("rad/s", "spin rate of the wheel, rolling forward positive",
                                 bound=Bound.SIGNED, symbol="Omega")
