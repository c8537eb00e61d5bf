"""Templates: today's gear descriptions expanded into block diagrams.

A configuration's ``[gear]``, ``[tire]``, ``[dual_wheels]`` and ``[fuselage]``
tables (and :class:`~lgdyn.system.assembly.GearModel`) describe a gear by
slots.  :func:`gear_diagram` expands them into named blocks and connections,
so that every analysis runs on the one open assembly
(:mod:`lgdyn.system.diagram`):

* ``run``: the forward motion (:class:`~lgdyn.components.motion.ConstantSpeed`);
* ``gear``: the structure, its ``contact`` port joined to the tire's;
* ``tire``: the tire.

The run's kinematics (``small_angle`` or ``large_angle``) is set on every
block that has the option.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from lgdyn.components.block import Block
from lgdyn.components.mechanics import Structure
from lgdyn.components.motion import ConstantSpeed
from lgdyn.components.parameters import settings_of
from lgdyn.system.diagram import Diagram, interconnect


def with_kinematics(block: Block, kinematics: str) -> Block:
    """``block`` with its ``kinematics`` setting, where it has one."""
    if "kinematics" not in settings_of(type(block)):
        return block
    if block.kinematics == kinematics:  # type: ignore[attr-defined]
        return block
    return dataclasses.replace(block, kinematics=kinematics)  # type: ignore[type-var]


def expandable(gear: Any, tire: Any, dual: Any = None, fuselage: Any = None) -> bool:
    """Whether the template covers this gear (every part written as a block)."""
    return (isinstance(gear, Structure) and isinstance(tire, Block) and dual is None
            and fuselage is None)


def gear_diagram(gear: Structure, tire: Block, speed: Any, kinematics: str = "small_angle",
                 dual: Any = None, fuselage: Any = None) -> Diagram:
    """The block diagram of a structure on a tire at forward speed ``speed`` [m/s]."""
    blocks: dict[str, Block] = {
        "gear": with_kinematics(gear, kinematics),
        "tire": with_kinematics(tire, kinematics),
        "run": ConstantSpeed(speed=speed),
    }
    return interconnect(blocks, [("gear.contact", "tire.contact")])
