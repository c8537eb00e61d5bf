"""Critical damper coefficient against speed, by eigen-analysis.

At each speed, the critical value is the smallest coefficient ``c >= 0`` at
which the least-damped mode reaches the target damping ratio.  The default
target is the ratio equivalent to seed 001's decay criterion (amplitude
after three periods = a quarter of the initial one), see
:func:`lgdyn.core.modal.decay_criterion_damping_ratio`.

At each speed, every root branch is followed along the coefficient, from
``upper_limit * 1e-15`` to ``upper_limit`` on a logarithmic scale, by
:func:`lgdyn.analysis.tracking.track` with the margin ``zeta(s) - zeta*``:
each crossing of the target by any branch is found (with the guarantee
stated there), and the critical value is the first crossing after which
no root falls short of the target.  Between 0 and the bottom of the grid,
where the target is met at the bottom but not at 0, Brent's method on the
least damping ratio finds it.  The roots are the state space's, also for a
tire that it only realises.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

from lgdyn.analysis.provenance import describe
from lgdyn.analysis.spectrum import spectrum_with_tolerance
from lgdyn.analysis.tracking import RESOLUTION, Margin, RootSet, track
from lgdyn.analysis.validation import require_model, require_numbers
from lgdyn.components.parameters import Bound
from lgdyn.core import modal
from lgdyn.core.errors import ParameterError
from lgdyn.core.roots import bracketed_root
from lgdyn.core.types import ComplexArray, FloatArray
from lgdyn.system import GearModel

FOUND = "found"
NOT_NEEDED = "not_needed"
UNREACHABLE = "unreachable"
#: The search could not resolve the roots below the answer (see ``Track.unresolved``).
UNRESOLVED = "unresolved"
#: Bottom of the searched coefficients, as a fraction of the upper limit.
LOWEST = 1e-15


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
        ``"found"``, ``"not_needed"``, ``"unreachable"``, or ``"unresolved"`` where
        the search could not resolve the roots below its answer (no value given).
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


def damping_margin(target: float) -> Margin:
    """The tracker's margin for a critical damper: ``zeta(s) - target``, its band
    ``tau / |s|``, and 1.  A root within its tolerance of the origin is the origin,
    whose damping ratio is 0 (:func:`lgdyn.core.modal.damping_ratio`): rounding would
    otherwise flip it between 1 and 0."""

    def margin(values: ComplexArray, tolerances: FloatArray
               ) -> tuple[FloatArray, FloatArray, FloatArray]:
        size = np.abs(values)
        origin = size <= tolerances
        with np.errstate(all="ignore"):
            band = np.where(origin, 0.0, tolerances / size)
        zeta = np.where(origin, 0.0, modal.damping_ratio(values))
        return zeta - target, band, np.ones(values.shape)

    return margin


def critical_damping(
    model: GearModel,
    parameter: str,
    speeds: FloatArray,
    *,
    target_damping_ratio: float | None = None,
    upper_limit: float = 1.0e9,
    resolution: float = RESOLUTION,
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
    resolution
        Largest relative step between neighbouring coefficients of the search's
        first grid, from ``upper_limit * 1e-15`` (the searches' shared option,
        :func:`lgdyn.analysis.tracking.track`).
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
    margin = damping_margin(target)
    points = []
    for i, speed in enumerate(speeds):
        points.append(_critical_point(model, parameter, float(speed), margin, upper_limit,
                                      resolution, rtol))
        if progress is not None:
            progress(i + 1, speeds.size)
    return CriticalDamping(
        parameter=parameter, unit=spec.unit, target_damping_ratio=target,
        upper_limit=float(upper_limit), points=tuple(points),
    )


def _critical_point(model: GearModel, parameter: str, speed: float, margin: Margin,
                    upper_limit: float, resolution: float, rtol: float) -> CriticalPoint:
    """The smallest coefficient in ``[0, upper_limit]`` at which every root meets the target."""

    def solve(values: FloatArray, seeds: Sequence[ComplexArray]) -> list[RootSet]:
        roots, tolerances = spectrum_with_tolerance(
            model.with_values({parameter: values}).linearise(speed), every=True)
        return [RootSet(r, t) for r, t in zip(roots, tolerances, strict=True)]

    def failing(roots: RootSet) -> int:
        g, band, _ = margin(roots.values, roots.tolerances)
        return int(np.sum(g < -band))

    if failing(solve(np.zeros(1), [np.empty(0, complex)])[0]) == 0:
        return CriticalPoint(speed=speed, critical_value=0.0, status=NOT_NEEDED)
    lowest = upper_limit * LOWEST
    result = track(solve, margin, lowest, upper_limit, resolution=resolution, rtol=rtol)
    count = result.margins.shape[1] - result.positive(0) - result.neutral(0).size
    if count == 0:  # met from the bottom of the grid on: the step lies in (0, lowest]

        def least(value: float) -> float:
            g, _, _ = margin(*_one(solve, value))
            return float(g.min())

        root = bracketed_root(least, 0.0, lowest, rtol)
        return CriticalPoint(speed=speed, critical_value=float(root), status=FOUND)
    answer: float | None = None
    for event in result.events:
        count -= event.direction * event.multiplicity
        if count <= 0:
            answer = event.parameter
            break
    if result.unresolved and (answer is None or min(result.unresolved) <= answer):
        return CriticalPoint(speed=speed, critical_value=None, status=UNRESOLVED)
    if answer is None:
        return CriticalPoint(speed=speed, critical_value=None, status=UNREACHABLE)
    return CriticalPoint(speed=speed, critical_value=answer, status=FOUND)


def _one(solve: Callable[[FloatArray, Sequence[ComplexArray]], list[RootSet]], value: float
         ) -> tuple[ComplexArray, FloatArray]:
    roots = solve(np.array([value]), [np.empty(0, complex)])[0]
    return roots.values, roots.tolerances
