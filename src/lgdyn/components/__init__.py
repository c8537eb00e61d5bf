"""Components: gear structures and tire models, each registered by type name."""

from lgdyn.components.base import (
    PORT_INPUTS,
    PORT_OUTPUTS,
    Component,
    Structure,
    StructureMatrices,
    Tire,
    TirePorts,
)
from lgdyn.components.catalogue import STRUCTURES, TIRES
from lgdyn.components.parameters import Bound, ParameterSpec, parameter

# Importing the packages registers their components.
from lgdyn.components import structures as _structures  # noqa: F401  isort: skip
from lgdyn.components import tires as _tires  # noqa: F401  isort: skip

__all__ = [
    "PORT_INPUTS",
    "PORT_OUTPUTS",
    "STRUCTURES",
    "TIRES",
    "Bound",
    "Component",
    "ParameterSpec",
    "Structure",
    "StructureMatrices",
    "Tire",
    "TirePorts",
    "parameter",
]
