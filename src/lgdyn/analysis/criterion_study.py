"""Critical coefficient against speed for several excitations and clearances.

The study of seed 001's Figures 11, 12 and 16: the decay (or quasi-stable)
criterion's critical coefficient at each speed, for several initial
amplitudes and steering clearances.  An initial amplitude is, as in seed
001, the first peak of the torsion angle that the excitation produces
(:mod:`lgdyn.analysis.decay`), unless ``amplitude="release_angle"``.  With
a linear damper and no clearance the curves coincide (seed 001: within
3 %); with a squared damper or a clearance they spread, because the
criterion then depends on the amplitude.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import xarray as xr

from lgdyn.analysis.critical_damping import CriticalDamping
from lgdyn.analysis.decay import (
    AMPLITUDE_DEFINITIONS,
    QUASI_STABLE_PERIODS,
    Excitation,
    _window,
    bisect_critical,
    critical_damping_decay,
    default_excitation,
    first_peak_scales,
    first_peaks,
)
from lgdyn.analysis.provenance import describe
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.simulation import Barrier, TimeHistory, simulate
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
    #: How the initial amplitudes are defined (:data:`AMPLITUDE_DEFINITIONS`).
    amplitude: str = "first_peak"

    def to_xarray(self) -> xr.Dataset:
        """Dataset over ``initial_amplitude``, ``clearance_angle`` and ``speed``."""
        return describe(xr.Dataset(
            {"critical_value": (("initial_amplitude", "clearance_angle", "speed"), self.values,
                                {"units": self.unit,
                                 "long_name": f"critical {self.parameter}"})},
            coords={"initial_amplitude": ("initial_amplitude", self.amplitudes,
                                          {"units": "rad"}),
                    "clearance_angle": ("clearance_angle", self.clearances, {"units": "rad"}),
                    "speed": ("speed", self.speeds, {"units": "m/s"})},
            attrs={"parameter": self.parameter, "criterion": self.criterion,
                   "initial_amplitude": self.amplitude},
        ), "criterion study")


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
    amplitude: str = "first_peak",
    excitation: str = "release",
) -> CriterionStudy:
    """Critical coefficient by the time-domain criterion over amplitudes and clearances.

    Parameters
    ----------
    model, parameter, speeds
        As for :func:`lgdyn.analysis.decay.critical_damping_decay`.
    amplitudes
        Initial amplitudes of ``state`` [rad], each > 0: first peaks after the
        release, or with ``amplitude="release_angle"`` the release angles.
    clearances
        Steering clearance angles [rad], >= 0 (``gear.clearance_angle``).
    criterion
        ``"decay"`` or ``"quasi_stable"``.
    amplitude, excitation
        As for :func:`lgdyn.analysis.decay.critical_damping_decay`.
    """
    if amplitude not in AMPLITUDE_DEFINITIONS:
        raise ParameterError("amplitude", f"must be one of {', '.join(AMPLITUDE_DEFINITIONS)}")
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
        for i, start in enumerate(starts):
            release = {state: start} if amplitude == "release_angle" else None
            curve = critical_damping_decay(local, parameter, speeds, initial=release,
                                           initial_amplitude=float(start), state=state,
                                           criterion=criterion, amplitude=amplitude,
                                           excitation=excitation)
            values[i, j] = curve.values
            curves.append(curve)
            done += 1
            if progress is not None:
                progress(done, total)
    return CriterionStudy(parameter=parameter, unit=curves[0].unit, criterion=criterion,
                          amplitudes=starts, clearances=gaps, speeds=speeds,
                          values=values, curves=tuple(curves), amplitude=amplitude)


@dataclass(frozen=True)
class ForceAmplitudeStudy:
    """Side-force amplitudes of the quasi-stable oscillation, ``(clearance, amplitude, speed)``.

    ``coefficient`` is the damper value that gives each quasi-stable torsion
    amplitude, ``torsion_amplitude`` the one it gives (a check on the
    bisection), ``side_force_amplitude`` seed 001's stable amplitude of the
    side force [N], and ``side_force_peak`` the largest ``|F_y|`` of the run;
    with a barrier, ``vertical_force_max`` and ``_min`` of the left tire [N].
    NaN where no coefficient gives the amplitude: where the gear without the
    damper already settles below it, or none up to the search limit reaches it.
    """

    parameter: str
    unit: str
    initial_amplitude: float
    stable_amplitudes: FloatArray = field(repr=False)
    clearances: FloatArray = field(repr=False)
    speeds: FloatArray = field(repr=False)
    coefficient: FloatArray = field(repr=False)
    torsion_amplitude: FloatArray = field(repr=False)
    side_force_amplitude: FloatArray = field(repr=False)
    side_force_peak: FloatArray = field(repr=False)
    vertical_force_max: FloatArray | None = field(default=None, repr=False)
    vertical_force_min: FloatArray | None = field(default=None, repr=False)

    def to_xarray(self) -> xr.Dataset:
        """Dataset over ``clearance_angle``, ``stable_amplitude`` and ``speed``."""
        dims = ("clearance_angle", "stable_amplitude", "speed")
        return describe(xr.Dataset(
            {"coefficient": (dims, self.coefficient, {"units": self.unit,
                                                      "long_name": self.parameter}),
             "torsion_amplitude": (dims, self.torsion_amplitude, {"units": "rad"}),
             "side_force_amplitude": (dims, self.side_force_amplitude, {"units": "N"}),
             "side_force_peak": (dims, self.side_force_peak, {"units": "N"}),
             **({} if self.vertical_force_max is None or self.vertical_force_min is None else {
                 "vertical_force_max": (dims, self.vertical_force_max, {"units": "N"}),
                 "vertical_force_min": (dims, self.vertical_force_min, {"units": "N"})})},
            coords={"clearance_angle": ("clearance_angle", self.clearances, {"units": "rad"}),
                    "stable_amplitude": ("stable_amplitude", self.stable_amplitudes,
                                         {"units": "rad"}),
                    "speed": ("speed", self.speeds, {"units": "m/s"})},
            attrs={"parameter": self.parameter, "initial_amplitude": self.initial_amplitude},
        ), "side-force amplitude study")

    def to_dict(self) -> dict[str, object]:
        """JSON projection in SI; ``null`` where NaN."""
        def clean(a: FloatArray) -> list[object]:
            out: list[object] = np.asarray(a, dtype=object).tolist()

            def scrub(x: object) -> object:
                if isinstance(x, list):
                    return [scrub(v) for v in x]
                return None if isinstance(x, float) and np.isnan(x) else x

            return [scrub(v) for v in out]

        return {"param": self.parameter, "initial_amplitude": self.initial_amplitude,
                "speeds": self.speeds.tolist(), "clearances": self.clearances.tolist(),
                "stable_amplitudes": self.stable_amplitudes.tolist(),
                "coefficient": clean(self.coefficient),
                "torsion_amplitude": clean(self.torsion_amplitude),
                "side_force_amplitude": clean(self.side_force_amplitude),
                "side_force_peak": clean(self.side_force_peak),
                **({} if self.vertical_force_max is None or self.vertical_force_min is None
                   else {"vertical_force_max": clean(self.vertical_force_max),
                         "vertical_force_min": clean(self.vertical_force_min)})}


def stable_amplitude(history: TimeHistory, signal: str) -> FloatArray:
    """Seed 001's stable amplitude of ``signal``: the mean of its 8th-10th amplitudes.

    The amplitudes are one period apart after the first extremum; NaN where a
    run shows fewer or did not end ``"ok"``.
    """
    out = []
    for status, peaks in zip(history.status.reshape(-1), history.peak_amplitudes(signal),
                             strict=True):
        last = 2 * max(QUASI_STABLE_PERIODS)
        ok = status == "ok" and peaks.size > last
        out.append(np.mean(peaks[[2 * k for k in QUASI_STABLE_PERIODS]]) if ok else np.nan)
    return np.array(out).reshape(history.status.shape)


def force_amplitude_study(
    model: GearModel,
    parameter: str,
    speeds: FloatArray,
    stable_amplitudes: Sequence[float],
    *,
    clearances: Sequence[float] = (0.0,),
    initial_amplitude: float = float(np.deg2rad(3.0)),
    state: str = "gear.yaw",
    barrier: Barrier | None = None,
    progress: Callable[[int, int], None] | None = None,
    amplitude: str = "first_peak",
    excitation: str = "release",
) -> ForceAmplitudeStudy:
    """Seed 001 Figs 17-18: side-force amplitude at given quasi-stable torsion amplitudes.

    For each clearance and target stable amplitude ``A`` of ``state``, the
    bisection of the decay criterion (:func:`lgdyn.analysis.decay.bisect_critical`,
    batched over the speeds) finds the damper value whose stable amplitude,
    after an excitation of ``initial_amplitude`` (the first peak of the
    ``excitation`` of :func:`lgdyn.analysis.decay.default_excitation` scaled
    to produce it, or with ``amplitude="release_angle"`` a release from that
    angle), is ``A``; one
    batched run at those values then gives the side force's stable
    amplitude.  With a ``barrier`` (a dual-wheel gear) the excitation is
    seed 001's, as given: the left tire crosses it from rest, and the study
    also gives the largest and smallest vertical force on that tire (Figs
    19-21).  Every amplitude and extreme comes from the solver's dense
    solution.
    """
    targets = np.asarray(stable_amplitudes, dtype=float)
    gaps = np.asarray(clearances, dtype=float)
    if amplitude not in AMPLITUDE_DEFINITIONS:
        raise ParameterError("amplitude", f"must be one of {', '.join(AMPLITUDE_DEFINITIONS)}")
    if targets.ndim != 1 or targets.size == 0 or not np.all(
            (targets > 0) & ((targets < initial_amplitude) | (barrier is not None))):
        raise ParameterError("stable_amplitudes", "give amplitudes > 0 and below the initial "
                                                  "amplitude")
    if gaps.ndim != 1 or gaps.size == 0 or not np.all(gaps >= 0):
        raise ParameterError("clearances", "give one or more clearance angles >= 0")
    if np.any(gaps > 0) and "clearance_angle" not in model.gear.parameter_specs():
        raise ParameterError("clearances", f"gear type {model.gear.type_name!r} has no clearance")
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    shape = (gaps.size, targets.size, speeds.size)
    coefficient, torsion, force, peak, vertical_max, vertical_min = (
        np.full(shape, np.nan) for _ in range(6))
    signals = (state, "tire.side_force") + (("tire_left.vertical_force",) if barrier else ())
    excite = Excitation(release={} if barrier is not None else default_excitation(
        model, speeds, state, initial_amplitude, excitation))
    total, done = gaps.size * targets.size, 0
    for j, clearance in enumerate(gaps):
        local = model
        if "clearance_angle" in model.gear.parameter_specs():
            local = model.with_values({"gear.clearance_angle": float(clearance) or None})
        duration = _window(local, speeds, max(QUASI_STABLE_PERIODS))

        def run(values: FloatArray, local: GearModel = local, duration: float = duration,
                watch: tuple[str, ...] = (state,)) -> TimeHistory:
            trial = local.with_values({parameter: values})

            def simulate_scaled(scales: FloatArray, stop: int) -> TimeHistory:
                return simulate(trial, speeds, duration, excite.release_state(scales),
                                samples=2, barrier=barrier, watch=watch, forces=False,
                                stop_after_extrema=stop)

            scales = np.ones(speeds.size)
            if amplitude == "first_peak" and barrier is None:
                scales = first_peak_scales(lambda s: first_peaks(simulate_scaled(s, 1), state),
                                           initial_amplitude, speeds.size)
            history = simulate_scaled(np.where(np.isfinite(scales), scales, 1.0), 0)
            failed = ~np.isfinite(scales)
            if failed.any():  # no excitation gave the initial amplitude: not a result
                history = replace(history, status=np.where(failed, "failed", history.status))
            return history

        for i, target in enumerate(targets):
            def ratio(values: FloatArray, target: float = float(target)) -> FloatArray:
                history = run(values)
                amplitude_found = stable_amplitude(history, state)
                return np.where(history.status == "diverged", np.inf, amplitude_found / target)

            lo, hi, passing, unreachable, failed = bisect_critical(ratio, speeds.size, 1.0)
            found = ~passing & ~unreachable & ~failed
            values = np.where(found, 0.5 * (lo + hi), np.nan)
            coefficient[j, i] = values
            if found.any():
                history = run(np.where(found, values, 0.0), watch=signals)
                achieved = stable_amplitude(history, state)
                found &= np.isfinite(achieved)  # the final run must show the amplitude too
                coefficient[j, i] = np.where(found, values, np.nan)
                torsion[j, i] = np.where(found, achieved, np.nan)
                force[j, i] = np.where(found, stable_amplitude(history, "tire.side_force"),
                                       np.nan)
                low, high = history.value_range("tire.side_force")
                peak[j, i] = np.where(found, np.maximum(np.abs(low), np.abs(high)), np.nan)
                if barrier is not None:
                    low, high = history.value_range("tire_left.vertical_force")
                    vertical_max[j, i] = np.where(found, high, np.nan)
                    vertical_min[j, i] = np.where(found, low, np.nan)
            done += 1
            if progress is not None:
                progress(done, total)
    return ForceAmplitudeStudy(parameter=parameter, unit=model.spec(parameter).unit,
                               initial_amplitude=float(initial_amplitude),
                               stable_amplitudes=targets, clearances=gaps, speeds=speeds,
                               coefficient=coefficient, torsion_amplitude=torsion,
                               side_force_amplitude=force, side_force_peak=peak,
                               vertical_force_max=vertical_max if barrier else None,
                               vertical_force_min=vertical_min if barrier else None)
