"""Elements that act on a gear beside its tires and structure."""

from lgdyn.components.elements.dual_wheels import DualWheels, dual_wheel_ports
from lgdyn.components.elements.fuselage import Fuselage, FuselageMode, couple

__all__ = ["DualWheels", "Fuselage", "FuselageMode", "couple", "dual_wheel_ports"]
