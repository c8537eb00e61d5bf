"""lgdyn: dynamic stability of aircraft landing gear.

The public API re-exports the pieces a user needs to build a gear model in
Python and run the linear analyses.  See ``docs/`` for the sign convention and
nomenclature.
"""

from lgdyn._version import __version__
from lgdyn.analysis import (
    CriticalDamping,
    CriticalSpeeds,
    Eigen,
    RootLocus,
    StabilityMap,
    Sweep,
    critical_damping,
    critical_speeds,
    eigen_analysis,
    root_locus,
    stability_map,
)
from lgdyn.components import STRUCTURES, TIRES
from lgdyn.components.structures import Swivel, Torsion
from lgdyn.components.tires import Moreland, Relaxation, Rigid
from lgdyn.core.errors import ParameterError
from lgdyn.core.modal import decay_criterion_damping_ratio
from lgdyn.system import GearModel, LinearSystem

__all__ = [
    "STRUCTURES",
    "TIRES",
    "CriticalDamping",
    "CriticalSpeeds",
    "Eigen",
    "GearModel",
    "LinearSystem",
    "Moreland",
    "ParameterError",
    "Relaxation",
    "Rigid",
    "RootLocus",
    "StabilityMap",
    "Sweep",
    "Swivel",
    "Torsion",
    "__version__",
    "critical_damping",
    "critical_speeds",
    "decay_criterion_damping_ratio",
    "eigen_analysis",
    "root_locus",
    "stability_map",
]
