"""Nonlinear elements: steering dampers, clearance, friction, freeplay, tire saturation.

Each law is a compiled scalar function (for the time-domain right-hand side)
with its describing function beside it (the first harmonic of its response to
``theta = A sin(omega t)``), tested against numerical harmonic analysis.
"""

from lgdyn.components.nonlinear.steering import (
    clearance_damper_describing,
    clearance_factor,
    coulomb_describing,
    coulomb_moment,
    freeplay_describing,
    freeplay_moment,
    smoothed_clearance_factor,
    smoothed_freeplay_moment,
    squared_damper_describing,
    squared_damper_moment,
)
from lgdyn.components.nonlinear.tire_forces import (
    aligning_half_sine,
    magic_formula_side_force,
    saturated_side_force,
    seed001_cubic_side_force,
    seed001_slip_angle,
)

__all__ = [
    "aligning_half_sine",
    "clearance_damper_describing",
    "clearance_factor",
    "coulomb_describing",
    "coulomb_moment",
    "freeplay_describing",
    "freeplay_moment",
    "magic_formula_side_force",
    "saturated_side_force",
    "seed001_cubic_side_force",
    "seed001_slip_angle",
    "smoothed_clearance_factor",
    "smoothed_freeplay_moment",
    "squared_damper_describing",
    "squared_damper_moment",
]
