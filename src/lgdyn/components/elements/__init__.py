"""Port elements that act on a gear beside its tires."""

from lgdyn.components.elements.dual_wheels import DualWheels, dual_wheel_ports

__all__ = ["DualWheels", "dual_wheel_ports"]
