"""Critical damper coefficient against speed, by eigen-analysis.

At each speed, the critical value is the smallest coefficient ``c >= 0`` at
which the least-damped mode reaches the target damping ratio.  The default
target is the ratio equivalent to seed 001's decay criterion (amplitude
after three periods = a quarter of the initial one), see
:func:`lgdyn.core.modal.decay_criterion_damping_ratio`.

A logarithmic grid of coefficients, solved in one batch for all speeds,
brackets the first coefficient that meets the target; Brent's method then
finds it to a relative ``rtol``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

from lgdyn.analysis.provenance import describe
from lgdyn.analysis.spectrum import spectrum
from lgdyn.analysis.validation import require_model, require_numbers
from lgdyn.components.parameters import Bound
from lgdyn.core import modal
from lgdyn.core.errors import ParameterError
from lgdyn.core.roots import bracketed_root
from lgdyn.core.types import FloatArray
from lgdyn.system import GearModel

FOUND = "found"
NOT_NEEDED = "not_needed"
UNREACHABLE = "unreachable"


@dataclass(frozen=True)
class CriticalPoint:
    """Critical coefficient at one speed.

    Attributes
    ----------
    speed
        [m/s].
    critical_value
        Smallest coefficient [SI] that meets the target; 0 if none is needed,
        ``None`` if no coefficient up to the search limit does.
    status
        ``"found"``, ``"not_needed"`` or ``"unreachable"``.
    """

    speed: float
    critical_value: float | None
    status: str


@dataclass(frozen=True)
class CriticalDamping:
    """Result of :func:`critical_damping`."""

    parameter: str
    unit: str
    target_damping_ratio: float
    upper_limit: float
    points: tuple[CriticalPoint, ...]
    method: str = field(default="eigen")

    @property
    def speeds(self) -> FloatArray:
        """Speeds [m/s]."""
        return np.array([p.speed for p in self.points])

    @property
    def values(self) -> FloatArray:
        """Critical coefficients [SI]; NaN marks an unreachable target."""
        return np.array([np.nan if p.critical_value is None else p.critical_value
                         for p in self.points])

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready projection in SI."""
        return {
            "param": self.parameter,
            "unit": self.unit,
            "method": self.method,
            "target_damping_ratio": self.target_damping_ratio,
            "points": [
                {"speed": p.speed, "critical_value": p.critical_value, "status": p.status}
                for p in self.points
            ],
        }

    def to_xarray(self) -> xr.Dataset:
        """Dataset over ``speed``; NaN marks an unreachable target (see ``status``)."""
        return describe(xr.Dataset(
            {
                "critical_value": ("speed", self.values, {
                    "units": self.unit, "long_name": f"critical {self.parameter}"}),
                "status": ("speed", [p.status for p in self.points]),
            },
            coords={"speed": ("speed", self.speeds, {"units": "m/s"})},
            attrs={
                "parameter": self.parameter,
                "target_damping_ratio": self.target_damping_ratio,
                "method": self.method,
                "upper_limit": self.upper_limit,
            },
        ), "critical damping")


def critical_damping(
    model: GearModel,
    parameter: str,
    speeds: FloatArray,
    *,
    target_damping_ratio: float | None = None,
    upper_limit: float = 1.0e9,
    grid_points: int = 91,
    rtol: float = 1e-9,
    progress: Callable[[int, int], None] | None = None,
) -> CriticalDamping:
    """Critical value of a damping-like parameter against speed.

    Parameters
    ----------
    model
        The gear and tire.
    parameter
        Path of a non-negative parameter, such as ``gear.torsional_damping``.
    speeds
        Speeds [m/s], each > 0.
    target_damping_ratio
        Damping ratio the least-damped mode must reach [-], in (-1, 1);
        default: seed 001's criterion, 0.0733.
    upper_limit
        Largest coefficient searched [SI].
    grid_points
        Points of the logarithmic bracketing grid, from ``upper_limit * 1e-15``.
    rtol
        Relative tolerance of each critical value.
    progress
        Optional callback ``progress(done, total)`` over the speeds.

    Returns
    -------
    CriticalDamping
    """
    target = (
        modal.decay_criterion_damping_ratio()
        if target_damping_ratio is None else float(target_damping_ratio)
    )
    if not (np.isfinite(target) and -1.0 < target < 1.0):
        raise ParameterError("target_damping_ratio", f"must lie in (-1, 1) (got {target:g})")
    spec = require_model(model).spec(parameter)
    if spec.bound is not Bound.NONNEGATIVE:
        raise ParameterError(
            parameter, "critical damping searches a non-negative coefficient, such as a damper"
        )
    if not (np.isfinite(upper_limit) and 0.0 < upper_limit <= 1.0e12):
        raise ParameterError("upper_limit", f"must lie in (0, 1e12] (got {upper_limit:g})")
    speeds = require_numbers(speeds, "speeds", "m/s")
    if speeds.ndim != 1 or speeds.size == 0 or not np.all(np.isfinite(speeds) & (speeds > 0)):
        raise ParameterError("speeds", "need one or more finite speeds > 0 [m/s]")
    grid = np.concatenate([[0.0], np.geomspace(upper_limit * 1e-15, upper_limit, grid_points)])

    def margin(values: FloatArray, speed: FloatArray | float) -> FloatArray:
        batch = model.with_values({parameter: values}).linearise(speed)
        return modal.damping_ratio(spectrum(batch)).min(axis=-1) - target

    table = margin(grid[None, :], speeds[:, None])
    points = []
    for i, speed in enumerate(speeds):
        meets = np.flatnonzero(table[i] >= 0.0)
        if meets.size == 0:
            points.append(CriticalPoint(speed=float(speed), critical_value=None,
                                        status=UNREACHABLE))
        elif meets[0] == 0:
            points.append(CriticalPoint(speed=float(speed), critical_value=0.0,
                                        status=NOT_NEEDED))
        else:
            lo, hi = grid[meets[0] - 1], grid[meets[0]]
            def at_speed(c: float, v: float = float(speed)) -> float:
                return float(margin(np.array(c), v))

            root = bracketed_root(at_speed, lo, hi, rtol)
            points.append(CriticalPoint(speed=float(speed), critical_value=float(root),
                                        status=FOUND))
        if progress is not None:
            progress(i + 1, speeds.size)
    return CriticalDamping(
        parameter=parameter, unit=spec.unit, target_damping_ratio=target,
        upper_limit=float(upper_limit), points=tuple(points),
    )
