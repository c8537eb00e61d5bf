"""Critical speeds: every speed at which a root crosses the imaginary axis.

Every root branch is followed along the speed by
:func:`lgdyn.analysis.tracking.track`, with the growth rate ``Re s`` as its
margin: a geometric grid no coarser than ``resolution``, split where a
branch's growth rate bends towards zero, and Brent's method on each branch
whose growth rate changes sign.  The tracker's docstring states what this
can and cannot miss; in short, any band of changed stability wider than
the factor ``1 + resolution`` in speed is found whatever the roots do, and
narrower ones wherever the branches are smooth on the scale of the step.

A root counts as growing beyond its neutral tolerance
(:mod:`lgdyn.analysis.spectrum`): within it, its sign is not determined by
the computation and the gear is *marginal* there.

For a tire that its state space only realises (a delay, the exact string),
the roots are those of the exact characteristic equation
(:mod:`lgdyn.analysis.exact`): on the grid they are refined by Newton from
the realisation's eigenvalues, as :func:`lgdyn.analysis.eigen.eigen_analysis`
does, and between grid samples they are continued by Newton from the roots
of the neighbouring samples.  The number of growing exact roots at both
ends of the range is certified by the argument principle
(:func:`lgdyn.analysis.exact.growing_root_count`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

from lgdyn.analysis.exact import growing_root_count, refine_roots
from lgdyn.analysis.provenance import describe
from lgdyn.analysis.spectrum import (
    MARGINAL,
    STABLE,
    UNSTABLE,
    exact_tolerance,
    spectrum,
    spectrum_with_tolerance,
)
from lgdyn.analysis.tracking import RESOLUTION, RootSet, Solver, Track, track
from lgdyn.analysis.validation import require_memory, require_model, require_number
from lgdyn.core import modal
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import ComplexArray, FloatArray
from lgdyn.system import GearModel
from lgdyn.system.transfer import has_exact_transfer

DESTABILISING = "destabilising"
STABILISING = "stabilising"


@dataclass(frozen=True)
class Crossing:
    """A root crossing the imaginary axis.

    Attributes
    ----------
    speed
        Critical speed [m/s].
    frequency_hz
        Frequency of the crossing root [Hz]; 0 for a real root.
    direction
        ``"destabilising"`` if the root moves into the right half-plane as
        speed rises, else ``"stabilising"``.
    multiplicity
        2 for a conjugate pair (a flutter), 1 for a real root (a divergence).
    """

    speed: float
    frequency_hz: float
    direction: str
    multiplicity: int = 2


@dataclass(frozen=True)
class CriticalSpeeds:
    """Result of :func:`critical_speeds`.

    Attributes
    ----------
    start, stop
        Searched speed range [m/s].
    crossings
        The crossings, in order of speed.
    eigen_solves
        Number of eigenvalue problems solved (each speed once), grid, splitting
        and root location included.
    scan_speeds, scan_max_growth_rate
        The samples [m/s] and the largest growth rate there [1/s], with neutral
        roots at 0 (so that its sign is the classification).
    stable_at_start
        Whether the gear is stable (not marginal, not unstable) at ``start``.
    exact
        Whether the roots are the exact ones of a tire that its state space
        only realises (:func:`lgdyn.analysis.exact.exact_spectrum`).
    status_at_start, status_at_stop
        ``"stable"``, ``"marginal"`` or ``"unstable"`` at each end.
    marginal_speeds
        Speeds [m/s] at which a root touches the imaginary axis (within its
        neutral tolerance) and returns without crossing.
    resolution
        The search's largest relative step (:func:`lgdyn.analysis.tracking.track`).
    unresolved_speeds
        Where the search could not resolve the branches within its limits
        (empty when every interval was resolved).
    missed_growing_roots
        For exact roots: growing roots at ``start`` and ``stop`` that the
        argument principle counts beyond those tracked; ``None`` where the
        count could not be made, or for a state-space tire.
    """

    start: float
    stop: float
    crossings: tuple[Crossing, ...]
    eigen_solves: int
    scan_speeds: FloatArray = field(repr=False)
    scan_max_growth_rate: FloatArray = field(repr=False)
    stable_at_start: bool = True
    exact: bool = False
    status_at_start: str = STABLE
    status_at_stop: str = STABLE
    marginal_speeds: tuple[float, ...] = ()
    resolution: float = RESOLUTION
    unresolved_speeds: tuple[float, ...] = ()
    missed_growing_roots: tuple[int | None, int | None] | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready projection in SI."""
        return {
            "crossings": [
                {"speed": c.speed, "frequency_hz": c.frequency_hz, "direction": c.direction,
                 "multiplicity": c.multiplicity}
                for c in self.crossings
            ],
            "speed_range": [self.start, self.stop],
            "stable_at_start": self.stable_at_start,
            "eigen_solves": self.eigen_solves,
            "exact": self.exact,
            "status_at_start": self.status_at_start,
            "status_at_stop": self.status_at_stop,
            "marginal_speeds": list(self.marginal_speeds),
            "resolution": self.resolution,
            "unresolved_speeds": list(self.unresolved_speeds),
            **({} if self.missed_growing_roots is None
               else {"missed_growing_roots": list(self.missed_growing_roots)}),
        }

    def to_xarray(self) -> xr.Dataset:
        """Crossings over ``crossing`` and the samples over ``scan_speed``."""
        return describe(xr.Dataset(
            {
                "critical_speed": (
                    "crossing", [c.speed for c in self.crossings], {"units": "m/s"}
                ),
                "frequency": (
                    "crossing", [c.frequency_hz for c in self.crossings], {"units": "Hz"}
                ),
                "direction": ("crossing", [c.direction for c in self.crossings]),
                "multiplicity": ("crossing", [c.multiplicity for c in self.crossings],
                                 {"units": "1"}),
                "max_growth_rate": ("scan_speed", self.scan_max_growth_rate, {"units": "1/s"}),
            },
            coords={"scan_speed": ("scan_speed", self.scan_speeds, {"units": "m/s"})},
            attrs={"eigen_solves": self.eigen_solves, "resolution": self.resolution,
                   "status_at_start": self.status_at_start,
                   "status_at_stop": self.status_at_stop},
        ), "critical speeds")


def growth_margin(values: ComplexArray, tolerances: FloatArray
                  ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The tracker's margin for a critical speed: ``Re s``, its tolerance, and ``|s|``."""
    return values.real, tolerances, np.abs(values)


def eigen_solver(model: GearModel) -> Solver:
    """Roots of the state space at given speeds, one batched solve."""

    def solve(speeds: FloatArray, seeds: Sequence[ComplexArray]) -> list[RootSet]:
        values, tolerances = spectrum_with_tolerance(model.linearise(speeds), every=True)
        return [RootSet(v, t) for v, t in zip(values, tolerances, strict=True)]

    return solve


def exact_solver(model: GearModel) -> Solver:
    """Exact roots at given speeds: from the realisation's eigenvalues where no seeds are
    given (as :func:`lgdyn.analysis.eigen.eigen_analysis`), else continued from the seeds."""

    def solve(speeds: FloatArray, seeds: Sequence[ComplexArray]) -> list[RootSet]:
        fresh = np.array([s.size == 0 for s in seeds])
        realised = (spectrum(model.linearise(speeds[fresh])) if fresh.any()
                    else np.empty((0, 0), complex))
        rows = iter(realised)
        out = []
        for speed, seed, new in zip(speeds, seeds, fresh, strict=True):
            guesses = next(rows) if new else seed
            try:
                refined = refine_roots(model, float(speed), guesses)
            except ParameterError:
                if new:
                    raise
                guesses = np.concatenate([seed, spectrum(model.linearise(float(speed)))])
                refined = refine_roots(model, float(speed), guesses)
            out.append(RootSet(refined.roots, exact_tolerance(refined.roots, refined.errors)))
        return out

    return solve


def _status(result: Track, index: int, missed: int | None) -> str:
    if result.positive(index) > 0 or (missed or 0) > 0:
        return UNSTABLE
    return MARGINAL if result.neutral(index).size else STABLE


def _missed(model: GearModel, speed: float, result: Track, index: int) -> int | None:
    """Growing exact roots the argument principle counts beyond those tracked."""
    realised = spectrum(model.linearise(float(speed)))
    band = float(np.nanmax(result.margin_tolerances[index]))
    try:
        counted = growing_root_count(model, float(speed), 10.0 * float(np.abs(realised).max()),
                                     band)
    except ParameterError:
        return None
    return max(0, counted - result.positive(index))


def critical_speeds(
    model: GearModel,
    start: float,
    stop: float,
    *,
    resolution: float = RESOLUTION,
    rtol: float = 1e-9,
    samples: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    realisation_only: bool = False,
) -> CriticalSpeeds:
    """Every speed in ``[start, stop]`` where a root crosses the imaginary axis.

    Parameters
    ----------
    model
        The gear and tire.
    start, stop
        Speed range [m/s], ``0 < start < stop``.
    resolution
        Largest relative step between neighbouring speeds of the first grid
        (default 0.05, in ``[1e-4, 1]``).  A band of changed stability whose
        ends differ by more than the factor ``1 + resolution`` is always found;
        narrower ones where the branches are smooth on the scale of the step
        (:func:`lgdyn.analysis.tracking.track`).
    rtol
        Relative tolerance of each critical speed.
    samples
        At least this many speeds on the first grid (the finer of the two wins).
    progress
        Optional callback ``progress(done, total)``.
    realisation_only
        For a tire that its state space only realises: follow the realisation's
        eigenvalues instead of the exact roots.

    Returns
    -------
    CriticalSpeeds
        The crossings with frequency, direction and multiplicity, the
        classification at both ends, and the cost in eigen-solves.
    """
    start, stop = require_number(start, "start", "m/s"), require_number(stop, "stop", "m/s")
    if not (np.isfinite(start) and np.isfinite(stop) and 0.0 < start < stop):
        raise ParameterError(
            "speeds", f"need 0 < START < STOP [m/s] (got {start:g} to {stop:g})"
        )
    if samples is not None and samples < 3:
        raise ParameterError("samples", f"need at least 3 scan samples (got {samples})")
    if samples is not None:
        require_memory(samples, len(require_model(model).state_names), "samples")
    require_model(model)
    exact = not realisation_only and has_exact_transfer(model, float(start))
    solver = exact_solver(model) if exact else eigen_solver(model)
    result = track(solver, growth_margin, float(start), float(stop), resolution=resolution,
                   rtol=rtol, min_samples=samples or 0, progress=progress)
    missed = None
    if exact:
        missed = (_missed(model, start, result, 0),
                  _missed(model, stop, result, result.parameters.size - 1))
    crossings = tuple(
        Crossing(speed=e.parameter, frequency_hz=float(modal.frequency_hz(np.array(e.root))),
                 direction=DESTABILISING if e.direction > 0 else STABILISING,
                 multiplicity=e.multiplicity)
        for e in result.events)
    growth = np.where(np.abs(result.margins) <= result.margin_tolerances, 0.0, result.margins)
    status_at_start = _status(result, 0, None if missed is None else missed[0])
    return CriticalSpeeds(
        start=float(start),
        stop=float(stop),
        crossings=crossings,
        eigen_solves=result.solves,
        scan_speeds=result.parameters,
        scan_max_growth_rate=np.nanmax(growth, axis=-1),
        stable_at_start=status_at_start == STABLE,
        exact=exact,
        status_at_start=status_at_start,
        status_at_stop=_status(result, result.parameters.size - 1,
                               None if missed is None else missed[1]),
        marginal_speeds=result.touches,
        resolution=float(resolution),
        unresolved_speeds=result.unresolved,
        missed_growing_roots=missed,
    )
