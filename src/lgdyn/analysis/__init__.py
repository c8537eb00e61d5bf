"""Analyses: each returns a result object with ``to_xarray()``.

Their figures are drawn by :mod:`lgdyn.plotting`.  The names below are
imported on first use (PEP 562): ``import lgdyn.analysis`` loads none of
the analyses, and using one loads only its module.
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from lgdyn.analysis.criterion_study import CriterionStudy, criterion_study
    from lgdyn.analysis.critical_damping import (
        CriticalDamping,
        CriticalPoint,
        critical_damping,
    )
    from lgdyn.analysis.critical_speed import CriticalSpeeds, Crossing, critical_speeds
    from lgdyn.analysis.decay import critical_damping_decay
    from lgdyn.analysis.eigen import Eigen, Mode, eigen_analysis
    from lgdyn.analysis.root_locus import RootLocus, root_locus
    from lgdyn.analysis.sensitivity import (
        Derivatives,
        SensitivityTable,
        critical_damping_derivatives,
        critical_speed_derivatives,
        sensitivity_table,
    )
    from lgdyn.analysis.spectrum import spectrum
    from lgdyn.analysis.stability_map import StabilityMap, stability_map
    from lgdyn.analysis.sweep import Sweep

_HOMES = {
    "CriterionStudy": "criterion_study",
    "criterion_study": "criterion_study",
    "CriticalDamping": "critical_damping",
    "CriticalPoint": "critical_damping",
    "critical_damping": "critical_damping",
    "CriticalSpeeds": "critical_speed",
    "Crossing": "critical_speed",
    "critical_speeds": "critical_speed",
    "critical_damping_decay": "decay",
    "Eigen": "eigen",
    "Mode": "eigen",
    "eigen_analysis": "eigen",
    "RootLocus": "root_locus",
    "root_locus": "root_locus",
    "Derivatives": "sensitivity",
    "SensitivityTable": "sensitivity",
    "critical_damping_derivatives": "sensitivity",
    "critical_speed_derivatives": "sensitivity",
    "sensitivity_table": "sensitivity",
    "spectrum": "spectrum",
    "StabilityMap": "stability_map",
    "stability_map": "stability_map",
    "Sweep": "sweep",
}

__all__ = [
    "CriterionStudy",
    "CriticalDamping",
    "CriticalPoint",
    "CriticalSpeeds",
    "Crossing",
    "Derivatives",
    "Eigen",
    "Mode",
    "RootLocus",
    "SensitivityTable",
    "StabilityMap",
    "Sweep",
    "criterion_study",
    "critical_damping",
    "critical_damping_decay",
    "critical_damping_derivatives",
    "critical_speed_derivatives",
    "critical_speeds",
    "eigen_analysis",
    "root_locus",
    "sensitivity_table",
    "spectrum",
    "stability_map",
]


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{_HOMES[name]}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_HOMES])


class _Package(types.ModuleType):
    """This package, whose function names win over its submodules of the same name.

    Importing the submodule ``stability_map`` makes Python set the package's
    attribute ``stability_map`` to that module; an eager ``from ... import``
    in this file used to set it back to the function.  Here that one
    assignment is skipped, so ``lgdyn.analysis.stability_map`` stays the
    function, as before; the module is in ``sys.modules`` as always.
    """

    def __setattr__(self, name: str, value: Any) -> None:
        if (isinstance(value, types.ModuleType) and _HOMES.get(name) == name
                and value.__name__ == f"{__name__}.{name}"):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
