"""Critical speeds: every speed at which a root crosses the imaginary axis.

The search scans a coarse grid, counts the roots with positive growth
rate at each sample, and refines where three samples show the nearest root
approaching the axis without crossing it (a parabola through them predicts
a crossing pair).  In each interval where the count changes, the sorted
real parts ``r_1 >= r_2 >= ...`` are continuous functions of speed: if the
count rises from ``c`` to more, ``r_(c+1)`` changes sign, and Brent's method
finds that root to the requested relative tolerance.  Intervals with more
than one change are split at each root and searched again.  For a tire
that its state space only realises (a delay, the exact string), every
solve is of the exact characteristic equation, refined from the
realisation's roots (:func:`lgdyn.analysis.exact.exact_spectrum`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

from lgdyn.analysis.exact import exact_spectrum
from lgdyn.analysis.provenance import describe
from lgdyn.analysis.spectrum import spectrum
from lgdyn.analysis.validation import require_memory, require_model, require_number
from lgdyn.core import modal
from lgdyn.core.errors import ParameterError
from lgdyn.core.roots import bracketed_root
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
    """

    speed: float
    frequency_hz: float
    direction: str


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
        Number of eigenvalue problems solved, scan and refinement included.
    scan_speeds, scan_max_growth_rate
        The scan grid [m/s] and the largest growth rate there [1/s].
    stable_at_start
        Whether the gear is stable at ``start``.
    exact
        Whether the roots are the exact ones of a tire that its state space
        only realises (:func:`lgdyn.analysis.exact.exact_spectrum`).
    """

    start: float
    stop: float
    crossings: tuple[Crossing, ...]
    eigen_solves: int
    scan_speeds: FloatArray = field(repr=False)
    scan_max_growth_rate: FloatArray = field(repr=False)
    stable_at_start: bool = True
    exact: bool = False

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready projection in SI."""
        return {
            "crossings": [
                {"speed": c.speed, "frequency_hz": c.frequency_hz, "direction": c.direction}
                for c in self.crossings
            ],
            "speed_range": [self.start, self.stop],
            "stable_at_start": self.stable_at_start,
            "eigen_solves": self.eigen_solves,
            "exact": self.exact,
        }

    def to_xarray(self) -> xr.Dataset:
        """Crossings over ``crossing`` and the scan over ``scan_speed``."""
        return describe(xr.Dataset(
            {
                "critical_speed": (
                    "crossing", [c.speed for c in self.crossings], {"units": "m/s"}
                ),
                "frequency": (
                    "crossing", [c.frequency_hz for c in self.crossings], {"units": "Hz"}
                ),
                "direction": ("crossing", [c.direction for c in self.crossings]),
                "max_growth_rate": ("scan_speed", self.scan_max_growth_rate, {"units": "1/s"}),
            },
            coords={"scan_speed": ("scan_speed", self.scan_speeds, {"units": "m/s"})},
            attrs={"eigen_solves": self.eigen_solves},
        ), "critical speeds")


class _Counter:
    """Eigen-solves at given speeds, counted."""

    def __init__(self, model: GearModel, exact: bool) -> None:
        self.model = model
        self.exact = exact
        self.solves = 0

    def __call__(self, speeds: FloatArray) -> ComplexArray:
        speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
        self.solves += speeds.size
        if self.exact:
            return exact_spectrum(self.model, speeds)
        return spectrum(self.model.linearise(speeds))


def _sorted_real(values: ComplexArray) -> FloatArray:
    return -np.sort(-values.real, axis=-1)


def _refine(speeds: FloatArray, values: ComplexArray) -> FloatArray:
    """Midpoints to add where a root nears the axis between samples; may be empty."""
    counts = modal.unstable_count(values)
    real = _sorted_real(values) - modal.neutral_band(values)[:, None]
    extra: list[float] = []
    for i in range(1, speeds.size - 1):
        c = counts[i]
        if not (counts[i - 1] == c == counts[i + 1]):
            continue
        window = speeds[i - 1 : i + 2]
        for index, sign in ((c, 1.0), (c - 1, -1.0)):
            if not 0 <= index < real.shape[1]:
                continue
            f = sign * real[i - 1 : i + 2, index]
            if f[1] >= f[0] and f[1] >= f[2] and f[1] <= 0.0:
                coeffs = np.polyfit(window - window[1], f, 2)
                if coeffs[0] < 0.0:
                    peak = coeffs[2] - coeffs[1] ** 2 / (4.0 * coeffs[0])
                    if peak > 0.0:
                        extra += [0.5 * (window[0] + window[1]), 0.5 * (window[1] + window[2])]
    return np.unique(np.array(extra))


def critical_speeds(
    model: GearModel,
    start: float,
    stop: float,
    *,
    samples: int = 41,
    rtol: float = 1e-9,
    refinements: int = 6,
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
    samples
        Points of the initial scan, >= 3.  Crossings are then located by
        root-finding, not by the grid.
    rtol
        Relative tolerance of each critical speed.
    refinements
        Rounds of local refinement of the scan near grazing roots.
    progress
        Optional callback ``progress(done, total)`` over the scan.
    realisation_only
        For a tire that its state space only realises: scan the realisation's
        eigenvalues instead of the exact roots.

    Returns
    -------
    CriticalSpeeds
        The crossings with frequency and direction, and the cost in eigen-solves.
    """
    start, stop = require_number(start, "start", "m/s"), require_number(stop, "stop", "m/s")
    require_memory(samples, len(require_model(model).state_names), "samples")
    if not (np.isfinite(start) and np.isfinite(stop) and 0.0 < start < stop):
        raise ParameterError(
            "speeds", f"need 0 < START < STOP [m/s] (got {start:g} to {stop:g})"
        )
    if samples < 3:
        raise ParameterError("samples", f"need at least 3 scan samples (got {samples})")
    solve = _Counter(model, not realisation_only and has_exact_transfer(model, float(start)))
    speeds = np.linspace(start, stop, samples)
    values = solve(speeds)
    for _ in range(refinements):
        extra = _refine(speeds, values)
        if extra.size == 0:
            break
        speeds = np.concatenate([speeds, extra])
        values = np.concatenate([values, solve(extra)])
        order = np.argsort(speeds)
        speeds, values = speeds[order], values[order]
    if progress is not None:
        progress(1, 1)
    counts = modal.unstable_count(values)
    crossings: list[Crossing] = []
    for i in range(speeds.size - 1):
        crossings += _locate(solve, speeds[i], int(counts[i]), speeds[i + 1],
                             int(counts[i + 1]), rtol, depth=0)
    return CriticalSpeeds(
        start=float(start),
        stop=float(stop),
        crossings=tuple(crossings),
        eigen_solves=solve.solves,
        scan_speeds=speeds,
        scan_max_growth_rate=values.real.max(axis=-1),
        stable_at_start=bool(counts[0] == 0),
        exact=solve.exact,
    )


def _locate(
    solve: _Counter, a: float, ca: int, b: float, cb: int, rtol: float, depth: int
) -> list[Crossing]:
    """Crossings in ``[a, b]`` given the unstable counts at its ends."""
    if ca == cb or depth > 20:
        return []
    index = min(ca, cb)

    def banded(speed: float) -> float:
        values = solve(np.array([speed]))[0]
        return float(_sorted_real(values)[index] - modal.neutral_band(values))

    def real(speed: float) -> float:
        return float(_sorted_real(solve(np.array([speed]))[0])[index])

    # The root itself is where the real part vanishes; the neutral band (which
    # grows with the largest |s|, hence with a realisation's order) only
    # counts roots, unless the real part alone does not change sign.
    raw = real(a) * real(b) < 0.0
    root = bracketed_root(real if raw else banded, a, b, rtol)
    values = solve(np.array([root]))[0]
    # Where the count changes (the banded root), within band / slope of the root: the
    # intervals either side are searched again from beyond that margin.
    margin = 0.0
    if raw:
        h = max(1e-6 * root, 1e-12 * b)
        slope = abs(real(root + h) - real(root - h)) / (2.0 * h)
        band = float(modal.neutral_band(values))
        margin = 4.0 * band / slope if slope > 0.0 else 0.0
    nearest = values[np.argmin(np.abs(values.real))]
    direction = DESTABILISING if cb > ca else STABILISING
    crossing = Crossing(
        speed=root, frequency_hz=float(modal.frequency_hz(nearest)), direction=direction
    )
    step = max(4.0 * rtol * root, 1e-12 * b) + margin
    left, right = root - step, root + step
    out: list[Crossing] = []
    if left > a:
        c_left = int(modal.unstable_count(solve(np.array([left])))[0])
        out += _locate(solve, a, ca, left, c_left, rtol, depth + 1)
    out.append(crossing)
    if right < b:
        c_right = int(modal.unstable_count(solve(np.array([right])))[0])
        out += _locate(solve, right, c_right, b, cb, rtol, depth + 1)
    return out
