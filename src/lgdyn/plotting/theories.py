"""The tire theories side by side: damping against speed, and the response to harmonic yaw.

Every theory keeps one line style (:func:`lgdyn.plotting.style.theory_styles`)
in every figure, so that a curve can be followed from one figure to the next,
and theories that coincide show as dashes over a solid line.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.ticker import NullLocator

from lgdyn.analysis.compare import TheoryComparison
from lgdyn.analysis.frequency_response import YawResponse
from lgdyn.plotting.style import (
    UNSTABLE_COLOUR,
    knots,
    new_axes,
    set_title,
    theory_styles,
)

#: Markers per curve: few enough to read the line, enough to tell the theories apart.
MARKERS_PER_CURVE = 8
#: Half-width of the linear band of the damping axis around zero; above it the axis is
#: logarithmic, so that the margins near zero and damping ratios up to 1 both show.
LINEAR_DAMPING_BAND = 0.05
#: A phase step between two frequencies larger than this [deg] is where |F_y / psi|
#: passes near zero: the frequency grid does not resolve which way the phase turns there.
UNRESOLVED_PHASE_STEP = 90.0
#: Labelled damping ratios on that axis.
DAMPING_TICKS = (-0.2, -0.1, -0.05, -0.04, -0.03, -0.02, -0.01, 0.0, 0.01, 0.02, 0.03, 0.04,
                 0.05, 0.1, 0.2, 0.5, 1.0)


def _markevery(index: int, samples: int) -> tuple[int, int]:
    step = max(1, samples // MARKERS_PER_CURVE)
    return (index * max(1, step // 7)) % step, step


def theory_comparison_plot(result: TheoryComparison, ax: Axes | None = None,
                           case_label: str | None = None) -> Axes:
    """Smallest damping ratio against speed for each theory (unstable below zero).

    The axis is linear within +/-0.05 of zero and logarithmic beyond, so that
    every theory stays in view; each critical speed found by the search is
    marked on the zero line in its theory's style.
    """
    ax = new_axes(ax, figsize=(9.0, 5.8))
    styles = theory_styles(result.names)
    samples = result.speeds.size
    for i, (name, zeta) in enumerate(zip(result.names, result.min_damping_ratio, strict=True)):
        style = styles[name]
        ax.plot(result.speeds, zeta, lw=1.5, ms=5, mfc="none", label=name,
                markevery=_markevery(i, samples), **style.keywords())
        crossings = [c.speed for c in result.results[i].crossings]
        if crossings:
            ax.plot(crossings, np.zeros(len(crossings)), ls="none", marker=style.marker,
                    color=style.colour, ms=8, zorder=4)
    ax.axhline(0.0, color="k", lw=1.0)
    values = np.asarray(result.min_damping_ratio)
    low = min(float(np.nanmin(values)), -0.1 * LINEAR_DAMPING_BAND)
    high = max(float(np.nanmax(values)), LINEAR_DAMPING_BAND)
    ax.set_yscale("symlog", linthresh=LINEAR_DAMPING_BAND, linscale=2.0)
    ax.set_ylim(low * 1.15, high * 1.3)
    ticks = [t for t in DAMPING_TICKS if low * 1.15 <= t <= high * 1.3]
    ax.set_yticks(ticks, [f"{t:g}" for t in ticks])
    ax.yaxis.set_minor_locator(NullLocator())
    ax.axhspan(low * 1.15, 0.0, color=UNSTABLE_COLOUR, alpha=0.08, lw=0)
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("smallest damping ratio [-] (linear within +/-0.05, log beyond)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small", frameon=False,
              title="theory (large marker on 0:\na critical speed)", title_fontsize="small")
    set_title(ax, "the theories side by side on one gear (seed 003): unstable below zero",
              case_label)
    knots(ax, "x")
    return ax


def _phase_curve(frequency: np.ndarray, response: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies and unwrapped phase [deg], with a gap where the grid cannot resolve its turn.

    Where the phase steps by more than :data:`UNRESOLVED_PHASE_STEP` between
    two frequencies (the magnitude passes near zero and the phase turns by
    about 180 deg), the grid cannot say which way it turned; the curve is
    drawn continuing the way the phase was going before the step, and left
    with a gap (a NaN between the two frequencies) there.
    """
    phase = np.degrees(np.unwrap(np.angle(response)))
    jumps = np.flatnonzero(np.abs(np.diff(phase)) > UNRESOLVED_PHASE_STEP)
    for j in jumps:
        step = phase[j + 1] - phase[j]
        trend = phase[j] - phase[j - 1] if j > 0 else 0.0
        if trend != 0.0 and np.sign(step) != np.sign(trend):
            phase[j + 1:] -= np.sign(step) * 360.0
    between = np.sqrt(frequency[jumps] * frequency[jumps + 1])
    return np.insert(frequency, jumps + 1, between), np.insert(phase, jumps + 1, np.nan)


def yaw_response_plot(result: YawResponse, ax: Axes | None = None,
                      phase_ax: Axes | None = None, case_label: str | None = None) -> Axes:
    """Side force per unit yaw of each theory, as a Bode plot against reduced frequency.

    ``ax`` takes the magnitude and ``phase_ax`` the unwrapped phase; without
    ``ax``, a new figure has both, one above the other; with ``ax`` alone, the
    phase goes to a twin axis.  A gap in a phase curve marks where the
    magnitude passes so near zero that the frequency grid cannot tell which
    way the phase turns.  Returns the magnitude axes.
    """
    twin = ax is not None and phase_ax is None
    if ax is None:
        _, (ax, phase_ax) = plt.subplots(2, 1, figsize=(9.0, 7.5), sharex=True,
                                         layout="constrained")
    elif phase_ax is None:
        phase_ax = ax.twinx()
    styles = theory_styles(result.names)
    samples = result.reduced_frequency.size
    unresolved = False
    for i, name in enumerate(result.names):
        style = styles[name]
        response = result.side_force[i]
        keywords = {"lw": 1.5, "ms": 5, "mfc": "none", "markevery": _markevery(i, samples),
                    **style.keywords()}
        ax.loglog(result.reduced_frequency, np.abs(response), label=name, **keywords)
        frequency, phase = _phase_curve(result.reduced_frequency, response)
        unresolved |= bool(np.isnan(phase).any())
        keywords["markevery"] = _markevery(i, phase.size)
        phase_ax.semilogx(frequency, phase, **keywords)
    ax.set_ylabel("|F_y / psi| [N/rad]")
    phase_ax.set_ylabel("phase of F_y / psi [deg], unwrapped")
    (ax if twin else phase_ax).set_xlabel("reduced frequency omega L / V [-]")
    for axes in (ax, phase_ax):
        axes.grid(True, which="both", alpha=0.3)
    if unresolved:
        phase_ax.text(0.01, 0.02, "gap: |F_y| passes near zero and the phase turns by about "
                      "180 deg between two frequencies;\nwhich way is not resolved: drawn "
                      "continuing the way it was going", transform=phase_ax.transAxes,
                      fontsize="x-small", va="bottom")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small", frameon=False)
    set_title(ax, f"harmonically yawed wheel at {result.speed:g} m/s "
              f"(reference length L = {result.length:g} m)", case_label)
    return ax
