"""Critical coefficient against speed for several excitations and clearances.

The study of seed 001's Figures 11, 12 and 16: the decay (or quasi-stable)
criterion's critical coefficient at each speed, for several initial
amplitudes and steering clearances.  With a linear damper and no clearance the
curves coincide (seed 001: within 3 %); with a squared damper or a clearance
they spread, because the criterion then depends on the amplitude.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from lgdyn.analysis.critical_damping import CriticalDamping
from lgdyn.analysis.decay import critical_damping_decay
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.system import GearModel


@dataclass(frozen=True)
class CriterionStudy:
    """Critical values ``(amplitude, clearance, speed)``; NaN where none was found."""

    parameter: str
    unit: str
    criterion: str
    amplitudes: FloatArray = field(repr=False)
    clearances: FloatArray = field(repr=False)
    speeds: FloatArray = field(repr=False)
    values: FloatArray = field(repr=False)
    curves: tuple[CriticalDamping, ...] = field(repr=False)

    def to_xarray(self) -> xr.Dataset:
        """Dataset over ``initial_amplitude``, ``clearance_angle`` and ``speed``."""
        return xr.Dataset(
            {"critical_value": (("initial_amplitude", "clearance_angle", "speed"), self.values,
                                {"units": self.unit,
                                 "long_name": f"critical {self.parameter}"})},
            coords={"initial_amplitude": ("initial_amplitude", self.amplitudes,
                                          {"units": "rad"}),
                    "clearance_angle": ("clearance_angle", self.clearances, {"units": "rad"}),
                    "speed": ("speed", self.speeds, {"units": "m/s"})},
            attrs={"parameter": self.parameter, "criterion": self.criterion},
        )


def criterion_study(
    model: GearModel,
    parameter: str,
    speeds: FloatArray,
    amplitudes: Sequence[float],
    *,
    clearances: Sequence[float] = (0.0,),
    criterion: str = "decay",
    state: str = "gear.yaw",
    progress: Callable[[int, int], None] | None = None,
) -> CriterionStudy:
    """Critical coefficient by the time-domain criterion over amplitudes and clearances.

    Parameters
    ----------
    model, parameter, speeds
        As for :func:`lgdyn.analysis.decay.critical_damping_decay`.
    amplitudes
        Initial values of ``state`` [rad], each > 0.
    clearances
        Steering clearance angles [rad], >= 0 (``gear.clearance_angle``).
    criterion
        ``"decay"`` or ``"quasi_stable"``.
    """
    starts = np.asarray(amplitudes, dtype=float)
    gaps = np.asarray(clearances, dtype=float)
    if starts.ndim != 1 or starts.size == 0 or not np.all(starts > 0):
        raise ParameterError("amplitudes", "give one or more initial amplitudes > 0")
    if gaps.ndim != 1 or gaps.size == 0 or not np.all(gaps >= 0):
        raise ParameterError("clearances", "give one or more clearance angles >= 0")
    if np.any(gaps > 0) and "clearance_angle" not in model.gear.parameter_specs():
        raise ParameterError("clearances", f"gear type {model.gear.type_name!r} has no clearance")
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    values = np.full((starts.size, gaps.size, speeds.size), np.nan)
    curves = []
    total, done = starts.size * gaps.size, 0
    for j, clearance in enumerate(gaps):
        local = model
        if "clearance_angle" in model.gear.parameter_specs():
            local = model.with_values({"gear.clearance_angle": float(clearance) or None})
        for i, amplitude in enumerate(starts):
            curve = critical_damping_decay(local, parameter, speeds, initial={state: amplitude},
                                           state=state, criterion=criterion)
            values[i, j] = curve.values
            curves.append(curve)
            done += 1
            if progress is not None:
                progress(done, total)
    return CriterionStudy(parameter=parameter, unit=curves[0].unit, criterion=criterion,
                          amplitudes=starts, clearances=gaps, speeds=speeds,
                          values=values, curves=tuple(curves))
