"""lgdyn: dynamic stability of aircraft landing gear.

The public API re-exports the pieces a user needs to build a gear model in
Python and run the linear analyses.  See ``docs/`` for the sign convention and
nomenclature.  Each name is imported on first use (PEP 562), so that
``import lgdyn`` is quick and loads only what is used.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from lgdyn._version import __version__

if TYPE_CHECKING:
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

_HOMES = {
    "CriticalDamping": "lgdyn.analysis",
    "CriticalSpeeds": "lgdyn.analysis",
    "Eigen": "lgdyn.analysis",
    "RootLocus": "lgdyn.analysis",
    "StabilityMap": "lgdyn.analysis",
    "Sweep": "lgdyn.analysis",
    "critical_damping": "lgdyn.analysis",
    "critical_speeds": "lgdyn.analysis",
    "eigen_analysis": "lgdyn.analysis",
    "root_locus": "lgdyn.analysis",
    "stability_map": "lgdyn.analysis",
    "STRUCTURES": "lgdyn.components",
    "TIRES": "lgdyn.components",
    "Swivel": "lgdyn.components.structures",
    "Torsion": "lgdyn.components.structures",
    "Moreland": "lgdyn.components.tires",
    "Relaxation": "lgdyn.components.tires",
    "Rigid": "lgdyn.components.tires",
    "ParameterError": "lgdyn.core.errors",
    "decay_criterion_damping_ratio": "lgdyn.core.modal",
    "GearModel": "lgdyn.system",
    "LinearSystem": "lgdyn.system",
}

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


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOMES[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_HOMES])
