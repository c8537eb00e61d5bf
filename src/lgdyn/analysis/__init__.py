"""Analyses: each returns a result object with ``to_xarray()``.

Their figures are drawn by :mod:`lgdyn.plotting`.
"""

from lgdyn.analysis.criterion_study import CriterionStudy, criterion_study
from lgdyn.analysis.critical_damping import CriticalDamping, CriticalPoint, critical_damping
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
