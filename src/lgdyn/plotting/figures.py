"""Curves against speed, the delay study, time histories and saving.

Plot functions take a result object and draw it: ``*_plot(result, ax=None,
..., case_label=None) -> Axes``, in the style of python-control.  They never
compute.  ``case_label`` (the configuration's title and overridden keys,
:func:`~lgdyn.plotting.style.format_case_label`) goes under the title.  Speed
axes carry a second scale in knots, since design reviews quote both.
"""

from __future__ import annotations

import itertools
import os
import tempfile
import textwrap
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes

from lgdyn.analysis import (
    CriterionStudy,
    CriticalDamping,
    CriticalSpeeds,
)
from lgdyn.analysis.criterion_study import ForceAmplitudeStudy
from lgdyn.analysis.delay import DelayStudy
from lgdyn.analysis.spectrum import UNSTABLE
from lgdyn.core.errors import ParameterError
from lgdyn.plotting.style import (
    MARGINAL_COLOUR,
    UNSTABLE_COLOUR,
    axis_label,
    knots,
    legend_below,
    line_style,
    new_axes,
    set_title,
)
from lgdyn.simulation import TimeHistory

#: Resolution of saved figures [dots per inch].
DPI = 150


def _axes(ax: Axes | None) -> Axes:
    return new_axes(ax)


def _curve_label(prefix: str, amplitude: float, clearance: float, clearances: np.ndarray) -> str:
    """``"<prefix> X deg"``, with the clearance where the study has several or one > 0."""
    label = f"{prefix} {np.degrees(amplitude):.3g} deg"
    if clearances.size > 1 or clearance > 0:
        label += f", clearance {np.degrees(clearance):.3g} deg"
    return label


def _mark_missing(ax: Axes, speeds: np.ndarray, values: np.ndarray, colour: str,
                  label: str | None) -> None:
    """A cross on the speed axis wherever ``values`` is NaN (no value was found there)."""
    lost = np.isnan(values)
    if lost.any():
        ax.plot(speeds[lost], np.zeros(lost.sum()), "x", color=colour, ms=8, mew=2,
                clip_on=False, zorder=4, label=label)


def critical_damping_plot(result: CriticalDamping, ax: Axes | None = None,
                          case_label: str | None = None) -> Axes:
    """Critical coefficient against speed; unreachable points are crossed on the axis."""
    ax = _axes(ax)
    method = {"eigen": "eigenvalues", "decay": "decay of simulated runs"}.get(result.method,
                                                                             result.method)
    ax.plot(result.speeds, result.values, "o-", ms=4,
            label=f"critical value ({method}): least damping ratio = "
                  f"zeta* = {result.target_damping_ratio:.4f}")
    _mark_missing(ax, result.speeds, result.values, UNSTABLE_COLOUR,
                  f"target unreachable up to {result.upper_limit:.3g} {result.unit}")
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel(axis_label(f"critical {result.parameter}", result.unit))
    ax.set_ylim(bottom=min(0.0, float(np.nanmin(result.values, initial=0.0))))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize="small")
    set_title(ax, "critical damping against speed", case_label)
    knots(ax, "x")
    return ax


def criterion_study_plot(result: CriterionStudy, ax: Axes | None = None,
                         case_label: str | None = None) -> Axes:
    """Critical coefficient against speed, one curve per amplitude and clearance."""
    ax = _axes(ax)
    index = 0
    for j, clearance in enumerate(result.clearances):
        for i, amplitude in enumerate(result.amplitudes):
            style = line_style(index)
            label = _curve_label("initial", amplitude, clearance, result.clearances)
            ax.plot(result.speeds, result.values[i, j], ms=4, lw=1.5, label=label,
                    **style.keywords())
            _mark_missing(ax, result.speeds, result.values[i, j], style.colour, None)
            index += 1
    if np.isnan(result.values).any():
        ax.plot([], [], "kx", ms=8, mew=2, label="no critical value found")
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel(axis_label(f"critical {result.parameter}", result.unit))
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize="small")
    set_title(ax, f"critical coefficient, {result.criterion.replace('_', '-')} criterion "
              "(stable above)", case_label)
    knots(ax, "x")
    return ax


def delay_study_plot(result: DelayStudy, ax: Axes | None = None,
                     case_label: str | None = None) -> Axes:
    """The jumping phenomenon: spurious series roots and Pade errors against order."""
    ax = _axes(ax)
    ds = result.to_xarray()
    orders = ds["order"].values
    ax.bar(orders - 0.2, ds["spurious_series_roots"], width=0.4, color="tab:orange",
           label="series: spurious roots")
    ax.bar(orders + 0.2, ds["unstable_spurious_series_roots"], width=0.4,
           color=UNSTABLE_COLOUR, hatch="//", label="series: unstable spurious roots")
    ax.set_xlabel("order n of the delay approximation")
    ax.set_ylabel("number of roots")
    ax.set_xticks(orders)
    twin = ax.twinx()
    twin.semilogy(orders, ds["pade_critical_root_error"], "bo-",
                  label="Pade [n/n]: relative error of the critical root (right)")
    twin.set_ylabel("relative error of the Pade root [-]")
    handles = ax.get_legend_handles_labels()[0] + twin.get_legend_handles_labels()[0]
    legend_below(ax, handles, columns=2)
    ax.grid(True, alpha=0.3)
    set_title(ax, f"von Schlippe delay at {result.speed:g} m/s: series vs Pade", case_label)
    return ax


def _unstable_at_start(result: CriticalSpeeds) -> bool:
    """Whether the gear grows at the start of the range; a marginal start is not unstable."""
    return result.status_at_start == UNSTABLE


def _unstable_intervals(result: CriticalSpeeds) -> list[tuple[float, float]]:
    """Speed intervals where the gear is unstable, from its crossings and its start state."""
    edges = [result.start, *(c.speed for c in result.crossings), result.stop]
    unstable = _unstable_at_start(result)
    intervals = []
    for k, (low, high) in enumerate(itertools.pairwise(edges)):
        if k > 0:
            unstable = result.crossings[k - 1].direction == "destabilising"
        if unstable:
            intervals.append((low, high))
    return intervals


def critical_speeds_plot(result: CriticalSpeeds, ax: Axes | None = None,
                         case_label: str | None = None) -> Axes:
    """Largest growth rate over the scan, each crossing marked, unstable speeds shaded."""
    ax = _axes(ax)
    ax.plot(result.scan_speeds, result.scan_max_growth_rate, ".-",
            label="largest growth rate (scan)")
    ax.axhline(0.0, color="k", lw=1.0)
    intervals = _unstable_intervals(result)
    for k, (low, high) in enumerate(intervals):
        ax.axvspan(low, high, color=UNSTABLE_COLOUR, alpha=0.12, lw=0,
                   label="unstable speeds" if k == 0 else None)
    for crossing in result.crossings:
        destabilising = crossing.direction == "destabilising"
        ax.axvline(crossing.speed, color=UNSTABLE_COLOUR if destabilising else "tab:green",
                   ls="--", label=f"{crossing.speed:.4g} m/s, {crossing.frequency_hz:.3g} Hz, "
                   f"{crossing.direction}")
    for k, speed in enumerate(result.marginal_speeds):
        ax.axvline(speed, color=MARGINAL_COLOUR, lw=2.0, ls=":",
                   label="marginal: a root touches zero" if k == 0 else None)
    for k, speed in enumerate(result.unresolved_speeds):
        ax.axvline(speed, color="0.4", lw=1.5, ls="-.",
                   label="not resolved by the search" if k == 0 else None)
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("largest growth rate [1/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize="small")
    if result.crossings:
        title = "critical speeds"
    else:
        title = "critical speeds: none, " + ("stable" if result.stable_at_start
                                             else "unstable") + " throughout"
    set_title(ax, f"{title} in {result.start:g}..{result.stop:g} m/s", case_label)
    knots(ax, "x")
    return ax


def _umask() -> int:
    """The process's file-mode creation mask (read by setting it and restoring it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def save_figure(ax: Axes, path: str | Path) -> Path:
    """Save the figure of ``ax`` (150 dpi, the format from the suffix) and close it.

    The file is written atomically: to a temporary file in the same folder,
    then renamed.  A missing folder or an unknown suffix is a
    :class:`~lgdyn.core.errors.ParameterError` that names the path.
    """
    path = Path(path)
    figure = ax.get_figure(root=True)
    if figure is None:
        raise ValueError("the axes belong to no figure")
    try:
        file_format = path.suffix.lstrip(".").lower()
        supported = figure.canvas.get_supported_filetypes()
        if file_format not in supported:
            raise ParameterError(str(path), f"unknown figure format {path.suffix or '(none)'!r}; "
                                 "use ." + ", .".join(sorted(supported)))
        if not path.parent.is_dir():
            raise ParameterError(str(path), f"the folder {str(path.parent)!r} does not exist")
        try:
            handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.",
                                                 suffix=".part")
            try:
                with os.fdopen(handle, "wb") as stream:
                    figure.savefig(stream, format=file_format, dpi=DPI)
                # mkstemp makes the file 0600; give the figure an ordinary file's mode
                os.chmod(temporary, 0o666 & ~_umask())
                os.replace(temporary, path)
            finally:
                if os.path.exists(temporary):
                    os.unlink(temporary)
        except OSError as error:
            raise ParameterError(str(path), f"cannot write: {error}") from None
    finally:
        plt.close(figure)
    return path


def time_history_plot(
    result: TimeHistory, states: tuple[str, ...] = ("gear.yaw",), ax: Axes | None = None,
    case_label: str | None = None,
) -> Axes:
    """States against time, one line per run (angles in degrees).

    A run that did not finish (diverged, failed or stopped) is marked where
    it ended, with a cross on its last value and a dashed vertical line, and
    the title says what happened and when.
    """
    ax = _axes(ax)
    statuses = result.status.reshape(-1)
    stops = (result.stop_time.reshape(-1) if result.stop_time is not None
             else np.full(statuses.size, np.nan))
    messages = (result.message.reshape(-1) if result.message is not None
                else np.full(statuses.size, ""))
    for state in states:
        signal = result.signal(state).reshape(-1, result.times.size)
        angle = state.endswith("yaw") or state.endswith("angle")
        scale = 180.0 / np.pi if angle else 1.0
        for run, values in enumerate(signal):
            label = f"{state} [{'deg' if angle else 'SI'}]"
            if signal.shape[0] > 1:
                label += f", run {run} ({statuses[run]})"
            ax.plot(result.times, scale * values, lw=1.0, label=label)
            if statuses[run] != "ok":
                finite = np.flatnonzero(np.isfinite(values))
                if finite.size:
                    last = finite[-1]
                    ax.plot(result.times[last], scale * values[last], marker="X", ms=10,
                            color="red", zorder=5)
                if np.isfinite(stops[run]):
                    ax.axvline(stops[run], color="red", ls="--", lw=1.0,
                               label=f"{statuses[run]} at t = {stops[run]:.4g} s")
    ax.set_xlabel("time [s]")
    title = "time history"
    unfinished = [i for i, st in enumerate(statuses) if st != "ok"]
    if len(unfinished) == 1 and statuses.size == 1:
        title = f"time history: {statuses[0].upper()} at t = {stops[0]:.4g} s"
        if messages[0]:
            title += "\n" + textwrap.fill(str(messages[0]), 90)
    elif unfinished:
        title = (f"time history: {len(unfinished)} of {statuses.size} runs did not finish "
                 f"({', '.join(sorted({str(statuses[i]) for i in unfinished}))})")
    if case_label:
        title = f"{case_label}\n{title}"
    ax.set_title(title, color="red" if unfinished else "black", fontsize="medium")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize="small")
    return ax


def force_amplitude_plot(result: ForceAmplitudeStudy, ax: Axes | None = None,
                         case_label: str | None = None) -> Axes:
    """Seed 001 Figs 17-18: stable side-force amplitude against speed, per torsion amplitude.

    One colour per torsion amplitude, one line style and marker per clearance.
    """
    ax = _axes(ax)
    for j, clearance in enumerate(result.clearances):
        for i, amplitude in enumerate(result.stable_amplitudes):
            label = _curve_label("stable torsion", amplitude, clearance, result.clearances)
            ax.plot(result.speeds, result.side_force_amplitude[j, i], ms=4,
                    color=line_style(i).colour, linestyle=line_style(j).linestyle,
                    marker=line_style(j).marker, label=label)
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("stable amplitude of the side force [N]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize="small")
    set_title(ax, "side force of the quasi-stable oscillation (seed 001 Figs 17-18)",
              case_label)
    knots(ax, "x")
    return ax


def vertical_force_plot(result: ForceAmplitudeStudy, ax: Axes | None = None,
                        case_label: str | None = None) -> Axes:
    """Seed 001 Figs 19-21: largest and smallest vertical force on the barrier's tire.

    One colour per torsion amplitude and clearance; solid with upward
    triangles the largest force, dashed with downward triangles the smallest.
    """
    ax = _axes(ax)
    if result.vertical_force_max is None or result.vertical_force_min is None:
        raise ValueError("this study ran without a barrier: no vertical forces")
    index = 0
    for j, clearance in enumerate(result.clearances):
        for i, amplitude in enumerate(result.stable_amplitudes):
            label = _curve_label("stable torsion", amplitude, clearance, result.clearances)
            colour = line_style(index).colour
            ax.plot(result.speeds, result.vertical_force_max[j, i] / 1e3, marker="^", ms=4,
                    color=colour, label=f"max, {label}")
            ax.plot(result.speeds, result.vertical_force_min[j, i] / 1e3, marker="v", ms=4,
                    color=colour, ls="--", label=f"min, {label}")
            index += 1
    ax.axhline(0.0, color="k", lw=1.0)
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("vertical force on the left tire [kN] (0: lift-off)")
    ax.grid(True, alpha=0.3)
    legend_below(ax, columns=2, fontsize="x-small")
    set_title(ax, "vertical tire force over the barrier (seed 001 Figs 19-21)", case_label)
    knots(ax, "x")
    return ax
