"""Figure of :class:`lgdyn.analysis.runway.RunwayAnalysis`: never computes."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes

from lgdyn.analysis.runway import BrakedRoll, RunwayAnalysis
from lgdyn.plotting.style import UNSTABLE_COLOUR, line_style

KILO = 1e-3
MILLI = 1e3


def runway_plot(analysis: RunwayAnalysis, case_label: str | None = None) -> Axes:
    """The roll against distance (the ground's profile, the vertical and drag loads, the
    stroke and the tire deflection) and, with a length study, the peaks against the
    bump's length over the footprint length.  Returns the first panel."""
    run = analysis.run
    study = analysis.study
    rows = 4 if study is not None else 3
    figure, axes = plt.subplots(rows, 1, figsize=(10.0, 3.0 * rows))
    profile, loads, travels = axes[:3]
    h = run.histories
    x = h["distance"]
    first, second, third = (line_style(k) for k in range(3))

    profile.plot(x, h["ground_height"] * MILLI, lw=1.8, color=first.colour,
                 label="ground under the axle")
    profile.plot(x, (h["axle_height"] - h["axle_height"][0]) * MILLI, lw=1.4, ls="--",
                 color=second.colour, label="axle, from its static height")
    profile.plot(x, (h["body_height"] - h["body_height"][0]) * MILLI, lw=1.4, ls="-.",
                 color=third.colour, label="sprung mass, from its static height")
    profile.set_ylabel("height [mm]")
    profile.set_title("profile and motion", fontsize=10)

    loads.plot(x, h["vertical_load"] * KILO, lw=1.8, color=first.colour,
               label=f"vertical (peak {run.peak_vertical_load * KILO:.4g} kN, "
                     f"n_z {run.vertical_load_factor:.3f})")
    loads.plot(x, h["drag_load"] * KILO, lw=1.6, ls="--", color=second.colour,
               label=f"fore-aft, forward + (drag {run.peak_drag_load * KILO:.4g} kN, "
                     f"n_x {run.drag_load_factor:.3f})")
    loads.axhline(run.ground_load * KILO, lw=0.8, ls=":", color="0.4",
                  label="static ground load")
    loads.set_ylabel("ground load on the tire [kN]")
    loads.set_title("loads", fontsize=10)

    travels.plot(x, h["stroke"] * MILLI, lw=1.8, color=first.colour,
                 label=f"stroke (peak {run.peak_stroke * MILLI:.4g} mm)")
    travels.plot(x, h["tire_deflection"] * MILLI, lw=1.6, ls="--", color=second.colour,
                 label=f"tire deflection under the axle (peak "
                       f"{run.peak_tire_deflection * MILLI:.4g} mm)")
    if run.bottomed:
        travels.axhline(run.stroke_max * MILLI, lw=1.4, color=UNSTABLE_COLOUR,
                        label="full stroke: BOTTOMED")
    travels.set_ylabel("travel [mm]")
    travels.set_xlabel("axle position along the runway [m]")
    travels.set_title("strut and tire", fontsize=10)

    if study is not None:
        ratio = study.lengths / study.footprint_length
        ax = axes[3]
        ax.plot(ratio, study.column("peak_vertical_load") * KILO, "o-", lw=1.8,
                color=first.colour, label="peak vertical load, rolling gear")
        ax.plot(ratio, study.enveloping_load * KILO, "s--", lw=1.4, color=third.colour,
                label="peak vertical load, tire alone at the static axle height")
        ax.plot(ratio, study.column("peak_drag_load") * KILO, "^-.", lw=1.4,
                color=second.colour, label="peak drag load, rolling gear")
        ax.axhline(study.static_load * KILO, lw=0.8, ls=":", color="0.4",
                   label="static ground load")
        ax.axvline(1.0, lw=0.8, ls=":", color="0.6")
        ax.set_xscale("log")
        ax.set_xlabel("bump length / static footprint length")
        ax.set_ylabel("load [kN]")
        ax.set_title(f"obstacle length study (footprint {study.footprint_length:.3g} m)",
                     fontsize=10)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    title = "gear rolling over the runway profile"
    figure.suptitle(title if not case_label else f"{title}\n{case_label}", fontsize=11)
    figure.tight_layout()
    return profile


def braked_roll_plot(roll: BrakedRoll, case_label: str | None = None) -> Axes:
    """A braked gear's roll over the profile against distance, the whole run (left) and
    the obstacle's neighbourhood (right, where the ground or the profile's drag is not
    zero, 1 m before it to 3 m after): the ground and the tire's deflection (and the
    oleo's stroke), the ground's loads on the rough tire beside the braked tire's slip
    force, and the slip ratio.  Returns the first panel."""
    h = roll.histories
    x = h["distance"]
    figure, grid = plt.subplots(3, 2, figsize=(13.0, 9.0), sharex="col",
                                gridspec_kw={"width_ratios": (1.3, 1.0)})
    first, second, third = (line_style(k) for k in range(3))
    rough = np.flatnonzero((np.abs(h["ground_height"]) > 0.0) | (h["drag_load"] != 0.0))
    window = ((float(x[rough[0]]) - 1.0, float(x[rough[-1]]) + 3.0) if rough.size
              else (float(x[0]), float(x[-1])))
    for column in range(2):
        profile, loads, slip = grid[:, column]
        profile.plot(x, h["ground_height"] * MILLI, lw=1.8, color=first.colour,
                     label="ground under the axle")
        profile.plot(x, h["tire_deflection"] * MILLI, lw=1.5, ls="--", color=second.colour,
                     label="tire deflection under the axle")
        if "stroke" in h:
            profile.plot(x, (h["stroke"] - h["stroke"][0]) * MILLI, lw=1.4, ls="-.",
                         color=third.colour, label="oleo stroke, from its start")
        profile.set_ylabel("[mm]")
        loads.plot(x, h["vertical_load"] * KILO, lw=1.8, color=first.colour,
                   label=f"vertical (peak {roll.peak_vertical_load * KILO:.4g} kN, least "
                         f"{roll.least_vertical_load * KILO:.4g} kN)")
        loads.plot(x, h["drag_load"] * KILO, lw=1.6, ls="--", color=second.colour,
                   label=f"profile's fore-aft load, forward + (drag "
                         f"{roll.peak_drag_load * KILO:.4g} kN)")
        loads.plot(x, h["slip_force"] * KILO, lw=1.4, ls="-.", color=third.colour,
                   label="braked tire's slip force, forward +")
        loads.axhline(roll.static_vertical_load * KILO, lw=0.8, ls=":", color="0.4",
                      label="vertical load at the start")
        loads.set_ylabel("ground load on the tire [kN]")
        slip.plot(x, h["slip_ratio"], lw=1.6, color=first.colour, label="effective slip ratio")
        slip.set_ylabel("slip ratio [1]")
        slip.set_xlabel("distance run [m] (the aircraft's, runway_position; the hub at "
                        "its own offset)")
        for ax in grid[:, column]:
            ax.grid(True, alpha=0.3)
        if column == 1:
            slip.set_xlim(*window)
            for ax in grid[:, column]:
                ax.legend(fontsize=7, loc="best")
    grid[0, 0].set_title("the run: profile, tire and strut", fontsize=10)
    grid[0, 1].set_title("at the obstacle", fontsize=10)
    grid[1, 0].set_title("loads on the gear's axle", fontsize=10)
    grid[2, 0].set_title("braked tire", fontsize=10)
    title = "braked gear over the runway profile"
    if roll.status != "ok":
        title += f": {roll.status.upper()} ({roll.message})"
    figure.suptitle(title if not case_label else f"{title}\n{case_label}", fontsize=11)
    figure.tight_layout()
    return grid[0, 0]
