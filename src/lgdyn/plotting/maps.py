"""Maps over two parameters: the stability map and Sperling's studies, every theory overlaid."""

from __future__ import annotations

from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import BoundaryNorm, ListedColormap, Normalize
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from lgdyn.analysis import StabilityMap
from lgdyn.analysis.spectrum import MARGINAL, STATUS_CODES, UNSTABLE
from lgdyn.analysis.studies import TheoryMaps
from lgdyn.plotting.style import (
    CRITERION_DAMPING_RATIO,
    MARGINAL_COLOUR,
    axis_label,
    cell_edges,
    knots,
    legend_below,
    new_axes,
    set_title,
    stability_colourbar,
    stability_colours,
    stability_norm,
    theory_styles,
    uniform,
)

_VARIABLES = {
    "min_damping_ratio": "smallest damping ratio zeta [-]",
    "max_growth_rate": "largest growth rate [1/s]",
    "least_damped_frequency_hz": "least-damped frequency [Hz]",
}


def _draw_cells(ax: Axes, x: np.ndarray, y: np.ndarray, data: np.ndarray,
                **style: Any) -> Any:
    """``data`` ``(y, x)`` as one image where both axes are evenly spaced, else as a mesh.

    An image costs the same to save at any size; a mesh of 10^6 cells does not.
    """
    if uniform(x) and uniform(y):
        return ax.imshow(data, origin="lower", extent=(*cell_edges(x), *cell_edges(y)),
                         aspect="auto", interpolation="nearest", **style)
    return ax.pcolormesh(x, y, data, shading="auto", rasterized=True, **style)


def _marginal_cells(result: StabilityMap) -> np.ndarray | None:
    """Where the map is marginal (a neutral root and no growing one), ``(x, y)``; ``None``
    where there is no such point."""
    cells = np.asarray(result.status) == STATUS_CODES[MARGINAL]
    return cells if cells.any() else None


def stability_map_plot(
    result: StabilityMap,
    ax: Axes | None = None,
    variable: str = "min_damping_ratio",
    target_damping_ratio: float | None = CRITERION_DAMPING_RATIO,
    case_label: str | None = None,
) -> Axes:
    """Colour map of one map variable, the stability boundary and the criterion line.

    The damping ratio and growth rate are coloured red where unstable and blue
    where stable, on a scale centred on zero whose unstable half spans the
    unstable points alone: any unstable point is a clear red, the most
    unstable the deepest, however small its margin against the stable side.
    The frequency map is hatched where unstable.

    Parameters
    ----------
    result
        A :class:`~lgdyn.analysis.StabilityMap`.
    ax
        Axes to draw on; a new figure if ``None``.
    variable
        ``"min_damping_ratio"``, ``"max_growth_rate"`` or ``"least_damped_frequency_hz"``.
    target_damping_ratio
        The criterion ``zeta*`` whose contour is drawn dashed; seed 001's decay
        criterion (0.0733) unless given; ``None`` draws none.  The legend says
        where the map does not reach it.
    case_label
        The configuration's title and overridden keys, under the title.
    """
    if variable not in _VARIABLES:
        raise ValueError(f"variable must be one of {', '.join(_VARIABLES)} (got {variable!r})")
    ax = new_axes(ax, figsize=(7.5, 5.8))
    x, y = result.x.values, result.y.values
    data = np.asarray(getattr(result, variable)).T
    growth = np.asarray(result.max_growth_rate).T
    zeta = np.asarray(result.min_damping_ratio).T
    unstable = np.asarray(result.status).transpose() == STATUS_CODES[UNSTABLE]
    handles: list[Any] = []
    if variable == "least_damped_frequency_hz":
        cells = _draw_cells(ax, x, y, data, cmap="viridis")
        if unstable.any():
            ax.contourf(x, y, unstable.astype(float), levels=[0.5, 1.5], colors="none",
                        hatches=["////"])
            handles.append(Patch(facecolor="none", hatch="////", label="unstable (hatched)"))
    else:
        cells = _draw_cells(ax, x, y, data, norm=stability_norm(data),
                            cmap=stability_colours(unstable_below=variable != "max_growth_rate"))
    if variable == "least_damped_frequency_hz":
        ax.figure.colorbar(cells, ax=ax, label=_VARIABLES[variable])
    else:
        stability_colourbar(ax, cells, _VARIABLES[variable])
    marginal = _marginal_cells(result)
    if marginal is not None:
        _draw_cells(ax, x, y, np.ma.masked_where(~marginal.T, np.ones_like(data)),
                    cmap=ListedColormap([MARGINAL_COLOUR]), norm=Normalize(0.0, 2.0))
        handles.append(Patch(color=MARGINAL_COLOUR, label="marginal (neutral mode)"))
    if np.nanmin(growth) < 0.0 < np.nanmax(growth):
        ax.contour(x, y, growth, levels=[0.0], colors="k", linewidths=2.0)
        handles.append(Line2D([], [], color="k", lw=2.0, label="stability boundary (zeta = 0)"))
    if target_damping_ratio is not None:
        reached = bool(np.nanmin(zeta) < target_damping_ratio < np.nanmax(zeta))
        if reached:
            ax.contour(x, y, zeta, levels=[target_damping_ratio], colors="k",
                       linestyles="--", linewidths=1.5)
        where = "" if reached else (": all points below" if np.nanmax(zeta) <= target_damping_ratio
                                    else ": all points above")
        handles.append(Line2D([], [], color="k", ls="--", lw=1.5,
                              label=f"criterion zeta* = {target_damping_ratio:.4f}{where}"))
    legend_below(ax, handles, columns=2)
    ax.set_xlabel(axis_label(result.x.path, result.x_unit))
    ax.set_ylabel(axis_label(result.y.path, result.y_unit))
    set_title(ax, _map_title(result), case_label)
    if result.x.is_speed:
        knots(ax, "x")
    if result.y.is_speed:
        knots(ax, "y")
    return ax


def _map_title(result: StabilityMap) -> str:
    fraction = result.unstable_fraction
    worst = float(np.nanmin(result.min_damping_ratio))
    if fraction > 0.0:
        title = (f"stability map: red unstable ({100 * fraction:.3g} % of points, "
                 f"worst zeta = {worst:.3g}), blue stable")
    else:
        title = f"stability map: stable throughout (least zeta = {worst:.3g})"
    if result.speed is not None:
        title += f", at {result.speed:g} m/s"
    return title


_STUDY_LABELS = {
    "caster_ratio": "dimensionless caster a_R / L [-]",
    "stiffness_ratio": "dimensionless yaw stiffness c_gamma / (c_y L^2) [-]",
    "frequency_ratio": "frequency ratio Omega = (omega_Y / omega_y)^2 [-]",
    "speed_ratio": "dimensionless speed V / (omega_y L) [-]",
}

_STUDY_TITLES = {"kinematic": "kinematic shimmy (seed 003, 4.1)",
                 "zero_caster": "wheel without caster (seed 003, 4.2)"}


def theory_maps_plot(result: TheoryMaps, ax: Axes | None = None,
                     case_label: str | None = None) -> Axes:
    """Each theory's stability boundary over Sperling's dimensionless groups, overlaid.

    The shading counts the theories that call each point stable, from red
    (none) to blue (all), so that the stable side of every boundary is the
    bluer one; each line is one theory's boundary, in the style that theory
    has in every figure.
    """
    ax = new_axes(ax, figsize=(9.5, 6.5))
    stable = result.stable
    x, y = result.x, result.y
    count = len(result.names)
    shades = ListedColormap(plt.get_cmap("RdBu")(np.linspace(0.28, 0.72, count + 1)))
    mesh = ax.pcolormesh(x, y, stable.sum(axis=0).T, shading="auto", cmap=shades,
                         norm=BoundaryNorm(np.arange(count + 2) - 0.5, count + 1),
                         rasterized=True)
    colourbar = ax.figure.colorbar(mesh, ax=ax, location="bottom", shrink=0.8, aspect=40,
                                   label=f"theories that call the point stable (of {count})")
    colourbar.set_ticks(list(range(count + 1)))
    handles: list[Any] = []
    styles = theory_styles(result.names)
    for i, name in enumerate(result.names):
        style = styles[name]
        growth = result.growth[i].T
        if np.nanmin(growth) < 0.0 < np.nanmax(growth):
            ax.contour(x, y, growth, levels=[0.0], colors=[style.colour],
                       linestyles=[style.linestyle], linewidths=1.6)
        handles.append(Line2D([], [], color=style.colour, ls=style.linestyle, lw=1.6,
                              label=f"{name} ({100 * stable[i].mean():.0f} % stable)"))
    x_name, y_name = result.axes
    ax.set_xlabel(_STUDY_LABELS[x_name])
    ax.set_ylabel(_STUDY_LABELS[y_name])
    if result.study == "kinematic" and np.all(y > 0) and y.max() / y.min() > 20:
        ax.set_yscale("log")
    set_title(ax, f"{_STUDY_TITLES[result.study]}: each theory's stability boundary",
              case_label)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0),
              fontsize="small", frameon=False, title="boundary of (share stable)",
              title_fontsize="small")
    return ax


__all__ = ["stability_map_plot", "theory_maps_plot"]
