"""Plot functions: ``*_plot(result, ax=None) -> Axes``, in the style of python-control.

Speed axes carry a second scale in knots, since design reviews quote both.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import TwoSlopeNorm

from lgdyn.analysis import (
    CriterionStudy,
    CriticalDamping,
    CriticalSpeeds,
    Eigen,
    RootLocus,
    StabilityMap,
)
from lgdyn.analysis.compare import TheoryComparison
from lgdyn.analysis.criterion_study import ForceAmplitudeStudy
from lgdyn.analysis.delay import DelayStudy
from lgdyn.analysis.frequency_response import YawResponse
from lgdyn.analysis.studies import TheoryMaps
from lgdyn.simulation import TimeHistory

KNOT = 1852.0 / 3600.0  # [m/s]


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    _, new = plt.subplots(figsize=(7.0, 5.0), layout="constrained")
    return new


def _knots(ax: Axes, axis: str) -> None:
    functions = (lambda v: v / KNOT, lambda k: k * KNOT)
    if axis == "x":
        ax.secondary_xaxis("top", functions=functions).set_xlabel("speed [kn]")
    else:
        ax.secondary_yaxis("right", functions=functions).set_ylabel("speed [kn]")


def _label(path: str, unit: str) -> str:
    return f"{path} [{unit}]"


def _case_label(prefix: str, amplitude: float, clearance: float, clearances: np.ndarray) -> str:
    """``"<prefix> X deg"``, with the clearance where the study has several or one > 0."""
    label = f"{prefix} {np.degrees(amplitude):.3g} deg"
    if clearances.size > 1 or clearance > 0:
        label += f", clearance {np.degrees(clearance):.3g} deg"
    return label


def stability_map_plot(
    result: StabilityMap,
    ax: Axes | None = None,
    variable: str = "min_damping_ratio",
    target_damping_ratio: float | None = None,
) -> Axes:
    """Colour map of one map variable with the stability boundary drawn in black.

    Parameters
    ----------
    result
        A :class:`~lgdyn.analysis.StabilityMap`.
    ax
        Axes to draw on; a new figure if ``None``.
    variable
        ``"min_damping_ratio"``, ``"max_growth_rate"`` or ``"least_damped_frequency_hz"``.
    target_damping_ratio
        If given, the contour where the smallest damping ratio meets it is
        drawn dashed (seed 001's criterion is 0.0733).
    """
    ax = _axes(ax)
    data = np.asarray(getattr(result, variable)).T
    x, y = result.x.values, result.y.values
    if variable == "least_damped_frequency_hz":
        mesh = ax.pcolormesh(x, y, data, shading="auto", cmap="viridis")
    else:
        bound = float(np.max(np.abs(data))) or 1.0
        mesh = ax.pcolormesh(x, y, data, shading="auto", cmap="RdBu",
                             norm=TwoSlopeNorm(vcenter=0.0, vmin=-bound, vmax=bound))
    label = {"min_damping_ratio": "smallest damping ratio [-]",
             "max_growth_rate": "largest growth rate [1/s]",
             "least_damped_frequency_hz": "least-damped frequency [Hz]"}[variable]
    ax.figure.colorbar(mesh, ax=ax, label=label)
    growth = result.max_growth_rate.T
    if np.nanmin(growth) < 0.0 < np.nanmax(growth):
        ax.contour(x, y, growth, levels=[0.0], colors="k", linewidths=2.0)
        ax.plot([], [], "k-", lw=2.0, label="stability boundary")
    zeta = result.min_damping_ratio.T
    if target_damping_ratio is not None and np.nanmin(zeta) < target_damping_ratio < np.nanmax(
        zeta
    ):
        ax.contour(x, y, zeta, levels=[target_damping_ratio], colors="k", linestyles="--")
        ax.plot([], [], "k--", label=f"damping ratio {target_damping_ratio:.4f}")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best")
    ax.set_xlabel(_label(result.x.path, result.x_unit))
    ax.set_ylabel(_label(result.y.path, result.y_unit))
    title = "stability map: unstable where red"
    if result.speed is not None:
        title += f" (speed {result.speed:g} m/s)"
    ax.set_title(title)
    if result.x.is_speed:
        _knots(ax, "x")
    if result.y.is_speed:
        _knots(ax, "y")
    return ax


def root_locus_plot(result: RootLocus, ax: Axes | None = None) -> Axes:
    """Eigenvalues in the complex plane, coloured by speed."""
    ax = _axes(ax)
    speeds = np.broadcast_to(result.speeds[:, None], result.eigenvalues.shape)
    points = ax.scatter(result.eigenvalues.real.ravel(), result.eigenvalues.imag.ravel(),
                        c=speeds.ravel(), s=8, cmap="plasma")
    ax.figure.colorbar(points, ax=ax, label="speed [m/s]")
    ax.axvline(0.0, color="k", lw=1.0)
    ax.set_xlabel("growth rate Re(s) [1/s]")
    ax.set_ylabel("Im(s) [rad/s]")
    ax.set_title("root locus against speed")
    ax.grid(True, alpha=0.3)
    return ax


def critical_damping_plot(result: CriticalDamping, ax: Axes | None = None) -> Axes:
    """Critical coefficient against speed; unreachable points are marked on the axis."""
    ax = _axes(ax)
    ax.plot(result.speeds, result.values, "o-", label=f"{result.method}: "
            f"zeta = {result.target_damping_ratio:.4f}")
    lost = np.isnan(result.values)
    if lost.any():
        ax.plot(result.speeds[lost], np.zeros(lost.sum()), "rx", label="target unreachable")
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel(_label(f"critical {result.parameter}", result.unit))
    ax.set_title("critical damping against speed")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    _knots(ax, "x")
    return ax


def criterion_study_plot(result: CriterionStudy, ax: Axes | None = None) -> Axes:
    """Critical coefficient against speed, one curve per amplitude and clearance."""
    ax = _axes(ax)
    for j, clearance in enumerate(result.clearances):
        for i, amplitude in enumerate(result.amplitudes):
            label = _case_label("initial", amplitude, clearance, result.clearances)
            ax.plot(result.speeds, result.values[i, j], "o-", ms=3, label=label)
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel(_label(f"critical {result.parameter}", result.unit))
    ax.set_title(f"critical coefficient, {result.criterion.replace('_', '-')} criterion "
                 "(stable above)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    _knots(ax, "x")
    return ax


def delay_study_plot(result: DelayStudy, ax: Axes | None = None) -> Axes:
    """The jumping phenomenon: spurious series roots and Pade errors against order."""
    ax = _axes(ax)
    ds = result.to_xarray()
    orders = ds["order"].values
    ax.bar(orders - 0.2, ds["spurious_series_roots"], width=0.4, color="tab:orange",
           label="series: spurious roots")
    ax.bar(orders + 0.2, ds["unstable_spurious_series_roots"], width=0.4, color="tab:red",
           label="series: unstable spurious roots")
    ax.set_xlabel("order n of the delay approximation")
    ax.set_ylabel("number of roots")
    twin = ax.twinx()
    twin.semilogy(orders, ds["pade_critical_root_error"], "bo-",
                  label="Pade [n/n]: error of the critical root")
    twin.set_ylabel("relative error of the Pade root")
    ax.set_title(f"von Schlippe delay at {result.speed:g} m/s: series vs Pade")
    lines = ax.get_legend_handles_labels()
    more = twin.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], loc="upper left")
    ax.grid(True, alpha=0.3)
    return ax


def theory_comparison_plot(result: TheoryComparison, ax: Axes | None = None) -> Axes:
    """Smallest damping ratio against speed for each theory (unstable below zero)."""
    ax = _axes(ax)
    for name, zeta in zip(result.names, result.min_damping_ratio, strict=True):
        ax.plot(result.speeds, zeta, lw=1.5, label=name)
    ax.axhline(0.0, color="k", lw=1.0)
    values = result.min_damping_ratio
    top = float(min(1.02, max(0.1, 2.0 * np.percentile(values, 75))))
    ax.set_ylim(float(values.min()) - 0.1 * top, top)  # the margins near zero, legibly
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("smallest damping ratio [-]")
    ax.set_title("the theories side by side on one gear (seed 003)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    _knots(ax, "x")
    return ax


def yaw_response_plot(result: YawResponse, ax: Axes | None = None) -> Axes:
    """Side force per unit yaw of each theory: magnitude and phase lag against frequency."""
    ax = _axes(ax)
    twin = ax.twinx()
    for i, name in enumerate(result.names):
        line, = ax.semilogx(result.reduced_frequency, np.abs(result.side_force[i]), lw=1.5,
                            label=name)
        twin.semilogx(result.reduced_frequency,
                      np.degrees(np.unwrap(np.angle(result.side_force[i]))),
                      "--", lw=1.0, color=line.get_color())
    ax.set_xlabel("reduced frequency omega L / V [-]")
    ax.set_ylabel("|F_y / psi| [N/rad] (solid)")
    twin.set_ylabel("phase of F_y / psi [deg] (dashed)")
    ax.set_title(f"harmonically yawed wheel at {result.speed:g} m/s")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower left", fontsize="small")
    return ax


def critical_speeds_plot(result: CriticalSpeeds, ax: Axes | None = None) -> Axes:
    """Largest growth rate over the scan, with each crossing marked."""
    ax = _axes(ax)
    ax.plot(result.scan_speeds, result.scan_max_growth_rate, ".-", label="largest growth rate")
    ax.axhline(0.0, color="k", lw=1.0)
    for crossing in result.crossings:
        ax.axvline(crossing.speed, color="r" if crossing.direction == "destabilising" else "g",
                   ls="--", label=f"{crossing.speed:.4g} m/s, {crossing.frequency_hz:.3g} Hz, "
                   f"{crossing.direction}")
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("largest growth rate [1/s]")
    ax.set_title("critical speeds")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    _knots(ax, "x")
    return ax


def eigen_plot(result: Eigen, ax: Axes | None = None) -> Axes:
    """Eigenvalues at one speed in the complex plane."""
    ax = _axes(ax)
    ax.plot(result.eigenvalues.real, result.eigenvalues.imag, "kx", ms=9)
    ax.axvline(0.0, color="k", lw=1.0)
    ax.set_xlabel("growth rate Re(s) [1/s]")
    ax.set_ylabel("Im(s) [rad/s]")
    ax.set_title(f"eigenvalues at {result.speed:g} m/s")
    ax.grid(True, alpha=0.3)
    return ax


def save_figure(ax: Axes, path: str | Path) -> Path:
    """Save the figure of ``ax`` as PNG (150 dpi) and close it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure = ax.figure
    figure.savefig(path, dpi=150)  # type: ignore[union-attr]
    plt.close(figure)  # type: ignore[arg-type]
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
            title += "\n" + textwrap.shorten(str(messages[0]), 110)
    elif unfinished:
        title = (f"time history: {len(unfinished)} of {statuses.size} runs did not finish "
                 f"({', '.join(sorted({str(statuses[i]) for i in unfinished}))})")
    if case_label:
        title = f"{case_label}\n{title}"
    ax.set_title(title, color="red" if unfinished else "black", fontsize="medium")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize="small")
    return ax


_STUDY_LABELS = {
    "caster_ratio": "dimensionless caster a_R / L [-]",
    "stiffness_ratio": "dimensionless yaw stiffness c_gamma / (c_y L^2) [-]",
    "frequency_ratio": "frequency ratio Omega = (omega_Y / omega_y)^2 [-]",
    "speed_ratio": "dimensionless speed V / (omega_y L) [-]",
}


def theory_maps_plot(result: TheoryMaps, ax: Axes | None = None) -> Axes:
    """Each theory's stability boundary over Sperling's dimensionless groups, overlaid.

    The region every theory calls stable is shaded blue, the region every
    theory calls unstable red; each coloured line is one theory's boundary.
    """
    ax = _axes(ax)
    stable = result.stable.astype(float)
    x, y = result.x, result.y
    agree = np.where(np.all(stable == 1.0, axis=0), 1.0, np.where(np.all(stable == 0.0, axis=0),
                                                                    -1.0, 0.0))
    ax.pcolormesh(x, y, agree.T, shading="auto", cmap="RdBu", vmin=-2.0, vmax=2.0)
    colours = plt.get_cmap("tab20")(np.linspace(0.0, 1.0, len(result.names)))
    handles = []
    for i, name in enumerate(result.names):
        growth = result.growth[i].T
        if np.nanmin(growth) < 0.0 < np.nanmax(growth):
            ax.contour(x, y, growth, levels=[0.0], colors=[colours[i]], linewidths=1.5)
        handles.append(plt.Line2D([], [], color=colours[i], lw=1.5,
                                  label=f"{name} ({100 * stable[i].mean():.0f} % stable)"))
    x_name, y_name = result.axes
    ax.set_xlabel(_STUDY_LABELS[x_name])
    ax.set_ylabel(_STUDY_LABELS[y_name])
    if result.study == "kinematic" and np.all(y > 0) and y.max() / y.min() > 20:
        ax.set_yscale("log")
    title = {"kinematic": "kinematic shimmy (seed 003, 4.1)",
             "zero_caster": "wheel without caster (seed 003, 4.2)"}[result.study]
    ax.set_title(f"{title}: blue all stable, red all unstable")
    ax.legend(handles=handles, loc="best", fontsize="x-small")
    return ax


def force_amplitude_plot(result: ForceAmplitudeStudy, ax: Axes | None = None) -> Axes:
    """Seed 001 Figs 17-18: stable side-force amplitude against speed, per torsion amplitude."""
    ax = _axes(ax)
    for j, clearance in enumerate(result.clearances):
        for i, amplitude in enumerate(result.stable_amplitudes):
            label = _case_label("stable torsion", amplitude, clearance, result.clearances)
            ax.plot(result.speeds, result.side_force_amplitude[j, i], marker="o", ms=3,
                    ls="-" if j == 0 else "--", label=label)
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("stable amplitude of the side force [N]")
    ax.set_title("side force of the quasi-stable oscillation (seed 001 Figs 17-18)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    _knots(ax, "x")
    return ax


def vertical_force_plot(result: ForceAmplitudeStudy, ax: Axes | None = None) -> Axes:
    """Seed 001 Figs 19-21: largest and smallest vertical force on the barrier's tire."""
    ax = _axes(ax)
    if result.vertical_force_max is None or result.vertical_force_min is None:
        raise ValueError("this study ran without a barrier: no vertical forces")
    for j, clearance in enumerate(result.clearances):
        for i, amplitude in enumerate(result.stable_amplitudes):
            label = _case_label("stable torsion", amplitude, clearance, result.clearances)
            line = ax.plot(result.speeds, result.vertical_force_max[j, i] / 1e3, marker="^",
                           ms=3, label=f"max, {label}")[0]
            ax.plot(result.speeds, result.vertical_force_min[j, i] / 1e3, marker="v", ms=3,
                    color=line.get_color(), ls="--", label=f"min, {label}")
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("vertical force on the left tire [kN]")
    ax.set_title("vertical tire force over the barrier (seed 001 Figs 19-21)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="x-small")
    _knots(ax, "x")
    return ax
