"""Figure of :func:`lgdyn.analysis.brake.tolerable_negative_damping`: never computes."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes

from lgdyn.analysis.brake import MODES, TolerableNegativeDamping
from lgdyn.plotting.style import UNSTABLE_COLOUR, legend_below, line_style, new_axes, set_title

#: Hatches of each mode's unstable region, in :data:`MODES` order.
HATCHES = ("\\\\", "//")


def tolerable_negative_damping_plot(result: TolerableNegativeDamping, ax: Axes | None = None,
                                    case_label: str | None = None) -> Axes:
    """The lining slope at which each mode loses stability, against speed.

    Below each mode's curve (a steeper fall of friction with sliding velocity)
    that mode is unstable: the region is hatched in the unstable colour.  The
    model's own slope is the dashed line; each curve's label gives the mode's
    frequency range and its tolerable negative damping ``g`` over the speeds.
    Speeds where a mode stays stable over the whole scan are marked at the
    scan's bottom.
    """
    ax = new_axes(ax, figsize=(7.5, 6.0))
    # Down to 1.6 times the steepest critical slope (or the scan's end, if higher): the
    # scan may go much further than anything of interest.
    steepest = np.nanmin(result.critical_slopes, initial=result.model_slope)
    bottom = max(float(np.min(result.slopes)), 1.6 * float(steepest))
    for j, mode in enumerate(MODES):
        style = line_style(j)
        slopes = result.critical_slopes[:, j]
        frequency = result.frequencies[:, j]
        damping = result.tolerable_damping[:, j]
        found = np.isfinite(slopes)
        label = (f"{mode} ({np.min(frequency):.4g}-{np.max(frequency):.4g} Hz): "
                 f"stability lost at g = {np.nanmin(damping, initial=np.inf):.3g}-"
                 f"{np.nanmax(damping, initial=-np.inf):.3g} N m s/rad")
        ax.plot(result.speeds[found], slopes[found], ms=5, lw=1.8, label=label,
                **style.keywords())
        if found.any():
            ax.fill_between(result.speeds[found], slopes[found], bottom, facecolor="none",
                            edgecolor=UNSTABLE_COLOUR, hatch=HATCHES[j], alpha=0.5, lw=0.0,
                            label=f"{mode} unstable")
        if (~found).any():
            ax.plot(result.speeds[~found], np.full((~found).sum(), bottom), "x",
                    color=style.colour, ms=8, mew=2,
                    label=f"{mode} stable over the whole scan")
    ax.axhline(result.model_slope, color="k", ls="--", lw=1.2,
               label=f"model's lining slope {result.model_slope:.3g} s/m")
    ax.set_ylim(bottom, 0.0)
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("lining friction slope d mu / d v [s/m]")
    ax.grid(True, alpha=0.3)
    legend_below(ax, columns=1)
    set_title(ax, "brake chatter and squeal: tolerable negative damping (unstable below each "
                  "curve)", case_label)
    return ax
