"""Rough runways: the polytropic torus tire on a ground profile, and a rolling gear rig."""

from lgdyn.components.runway.ground import RoughGroundTire
from lgdyn.components.runway.position import RunwayPosition
from lgdyn.components.runway.rig import RollingAxle, RollingRig

__all__ = ["RollingAxle", "RollingRig", "RoughGroundTire", "RunwayPosition"]
