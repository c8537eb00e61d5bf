"""Templates: today's gear descriptions expanded into block diagrams.

A configuration's ``[gear]``, ``[tire]``, ``[dual_wheels]`` and ``[fuselage]``
tables (and :class:`~lgdyn.system.assembly.GearModel`) describe a gear by
slots.  :func:`gear_diagram` expands them into named blocks and connections,
so that every analysis runs on the one open assembly
(:mod:`lgdyn.system.diagram`):

* ``run``: the forward motion (:class:`~lgdyn.components.motion.ConstantSpeed`);
* ``gear``: the structure;
* one wheel: ``tire``, its ``contact`` port joined to the structure's;
* dual wheels: ``axle`` (:class:`~lgdyn.components.elements.dual_wheels.DualAxle`)
  takes the structure's hub kinematics to ``tire_right`` and ``tire_left``,
  whose loads ``dual_wheels`` (the corotation element) sums onto the
  structure;
* excitations for the time domain (:mod:`lgdyn.components.excitation`):
  ``pulse`` on the steering, ``profile`` between the structure and what it
  drives, ``barrier`` under the left tire.

The run's kinematics (``small_angle`` or ``large_angle``) is set on every
block that has the setting.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from lgdyn.components.block import Block
from lgdyn.components.elements.dual_wheels import DualAxle, DualWheels
from lgdyn.components.excitation import CosineBarrier, LateralProfile, TorquePulse
from lgdyn.components.mechanics import Structure
from lgdyn.components.motion import ConstantSpeed
from lgdyn.components.parameters import settings_of
from lgdyn.core.errors import ParameterError
from lgdyn.system.diagram import Diagram, interconnect


@dataclass(frozen=True)
class Excitation:
    """The time-domain inputs a template adds: any of a pulse, a profile and a barrier."""

    pulse: TorquePulse | None = None
    profile: LateralProfile | None = None
    barrier: CosineBarrier | None = None


def with_kinematics(block: Block, kinematics: str) -> Block:
    """``block`` with its ``kinematics`` setting, where it has one."""
    if "kinematics" not in settings_of(type(block)):
        return block
    if block.kinematics == kinematics:  # type: ignore[attr-defined]
        return block
    return dataclasses.replace(block, kinematics=kinematics)  # type: ignore[type-var]


def expandable(gear: Any, tire: Any, dual: Any = None, fuselage: Any = None) -> bool:
    """Whether the template covers this gear (every part written as a block)."""
    return (isinstance(gear, Structure) and isinstance(tire, Block) and fuselage is None
            and (dual is None or isinstance(dual, Block)))


def gear_diagram(gear: Structure, tire: Block, speed: Any, kinematics: str = "small_angle",
                 dual: DualWheels | None = None, fuselage: Any = None,
                 excitation: Excitation | None = None) -> Diagram:
    """The block diagram of a structure on a tire (or on dual wheels) at ``speed`` [m/s]."""
    if fuselage is not None:
        raise ParameterError("fuselage", "fuselage modes are coupled by the legacy assembly")
    extra = excitation or Excitation()
    blocks: dict[str, Block] = {"gear": with_kinematics(gear, kinematics)}
    connections: list[tuple[str, str]] = []
    carriers: list[tuple[str, str]] = []
    hub = "gear.contact"
    if extra.profile is not None:
        blocks["profile"] = extra.profile
        connections.append(("gear.contact", "profile.contact"))
        hub = "profile.track"
    tire = with_kinematics(tire, kinematics)
    if dual is None:
        blocks["tire"] = tire
        connections.append((hub, "tire.contact"))
        if extra.profile is not None:  # the loads go round the profile block
            connections += [("tire.contact.fy", "gear.contact.fy"),
                            ("tire.contact.mz", "gear.contact.mz")]
            carriers.append(("tire.contact", "gear.contact"))
    else:
        if type(tire).multiplier_outputs:
            raise ParameterError("dual_wheels", f"the {type(tire).type_name!r} tire's constraint "
                                 "cannot be doubled on one axle; use an elastic tire")
        blocks["tire_right"] = tire
        blocks["tire_left"] = tire
        blocks["dual_wheels"] = dual
        blocks["axle"] = DualAxle(wheel_separation=dual.wheel_separation, kinematics=kinematics)
        connections += [(hub, "axle.contact"),
                        ("axle.right", "tire_right.contact"), ("axle.left", "tire_left.contact"),
                        ("dual_wheels.contact.fy", "gear.contact.fy"),
                        ("dual_wheels.contact.mz", "gear.contact.mz")]
        for side in ("right", "left"):
            connections += [(f"tire_{side}.contact.{load}", f"dual_wheels.{side}.{load}")
                            for load in ("fy", "mz")]
            carriers.append((f"tire_{side}.contact", "gear.contact"))
        if extra.barrier is not None:
            blocks["barrier"] = extra.barrier
            connections += [(f"barrier.{name}", f"dual_wheels.ground_left.{name}")
                            for name in ("height", "height_rate", "slope")]
    if extra.barrier is not None and dual is None:
        raise ParameterError("barrier", "the barrier is crossed by the left tire of a "
                                        "dual-wheel gear: give [dual_wheels]")
    if extra.pulse is not None:
        blocks["pulse"] = extra.pulse
        connections.append(("pulse.moment", "gear.steering_moment"))
    blocks["run"] = ConstantSpeed(speed=speed)
    return interconnect(blocks, connections, carriers=carriers)
