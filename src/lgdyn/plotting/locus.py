"""The complex plane in Hz: the root locus against speed and the roots at one speed.

Both axes are ``s / 2 pi`` [Hz]: the imaginary part is then the damped
frequency that every other figure and table quotes, and a line of constant
damping ratio keeps its angle, ``Re s / Im s = -zeta / sqrt(1 - zeta^2)``.
Only the upper half plane is drawn; the conjugate roots mirror it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import Normalize

from lgdyn.analysis import Eigen, RootLocus
from lgdyn.plotting.style import (
    CRITERION_DAMPING_RATIO,
    UNSTABLE_COLOUR,
    legend_below,
    new_axes,
    set_title,
)

TWO_PI = 2.0 * np.pi
#: Arrows drawn along each branch of the root locus.
ARROWS_PER_BRANCH = 6
#: Margin around the drawn roots, as a fraction of their extent.
MARGIN = 0.06
#: The inset is drawn where its window is narrower than this fraction of the locus.
ZOOM_FRACTION = 0.3


def _plane(ax: Axes, re_hz: np.ndarray, im_hz: np.ndarray,
           target_damping_ratio: float | None) -> None:
    """Limits around the roots, the unstable half plane shaded, the zeta* ray."""
    left, right = float(np.min(re_hz)), float(np.max(re_hz))
    top = float(np.max(im_hz))
    width = max(right - left, 1e-12)
    right = max(right, 0.0) + MARGIN * width
    left = min(left, 0.0) - MARGIN * width
    top = max(top, 1e-12) * (1.0 + 2.0 * MARGIN)
    ax.axvspan(0.0, right, color=UNSTABLE_COLOUR, alpha=0.08, lw=0,
               label="unstable half plane")
    ax.axvline(0.0, color="k", lw=1.0)
    if target_damping_ratio is not None:
        slope = target_damping_ratio / np.sqrt(1.0 - target_damping_ratio**2)
        ax.plot([0.0, -slope * top], [0.0, top], "k--", lw=1.2,
                label=f"criterion zeta* = {target_damping_ratio:.4f} (less damped to the right)")
    ax.set_xlim(left, right)
    ax.set_ylim(-MARGIN * top, top)
    ax.set_xlabel("Re(s) / 2 pi [Hz]  (growth rate / 2 pi)")
    ax.set_ylabel("Im(s) / 2 pi [Hz]  (damped frequency)")
    ax.grid(True, alpha=0.3)


def _arrow_heads(ax: Axes, roots: np.ndarray) -> None:
    """Arrow heads along each branch, pointing the way the roots move as speed increases.

    The roots of a speed are joined to the nearest roots of the next speed:
    only which way a branch runs is read from it, never a value.
    """
    count = roots.shape[0]
    if count < 2:
        return
    for k in np.unique(np.linspace(0, count - 2, ARROWS_PER_BRANCH + 2).astype(int)[1:-1]):
        here, there = roots[k], roots[k + 1]
        for s in here[here.imag >= 0.0]:
            successor = there[np.argmin(np.abs(there - s))]
            if successor == s:
                continue
            ax.annotate("", xy=(successor.real / TWO_PI, successor.imag / TWO_PI),
                        xytext=(s.real / TWO_PI, s.imag / TWO_PI),
                        arrowprops={"arrowstyle": "-|>", "color": "k", "lw": 1.0,
                                    "mutation_scale": 14, "shrinkA": 0, "shrinkB": 0})


def _zoom_window(re_hz: np.ndarray, im_hz: np.ndarray,
                 target_damping_ratio: float | None) -> tuple[float, float, float, float] | None:
    """The window around the imaginary axis where the least-damped oscillating roots are.

    Its half-width is twice the criterion's distance from the axis at the
    highest frequency; ``None`` where it would show no oscillating root, or
    where the whole locus is no wider than it.
    """
    zeta = target_damping_ratio or CRITERION_DAMPING_RATIO
    top = float(np.max(im_hz))
    width = 2.0 * zeta / np.sqrt(1.0 - zeta**2) * top
    inside = (re_hz > -width) & (im_hz > 0.0)
    extent = float(np.max(re_hz) - np.min(re_hz))
    if not inside.any() or width > ZOOM_FRACTION * extent:
        return None
    right = max(float(np.max(re_hz[inside])), 0.0)
    low, high = float(np.min(im_hz[inside])), float(np.max(im_hz[inside]))
    pad = MARGIN * max(high - low, 1e-12)
    return -width, right + MARGIN * (right + width), low - pad, high + pad


def _draw_locus(ax: Axes, roots: np.ndarray, speeds: np.ndarray, norm: Normalize,
                target_damping_ratio: float | None) -> Any:
    upper = roots.imag >= 0.0
    re_hz, im_hz = roots.real[upper] / TWO_PI, roots.imag[upper] / TWO_PI
    _plane(ax, re_hz, im_hz, target_damping_ratio)
    points = ax.scatter(re_hz, im_hz, c=speeds[upper], s=8, cmap="plasma", norm=norm,
                        zorder=3)
    _arrow_heads(ax, roots)
    return points


def root_locus_plot(
    result: RootLocus,
    ax: Axes | None = None,
    target_damping_ratio: float | None = CRITERION_DAMPING_RATIO,
    case_label: str | None = None,
) -> Axes:
    """The roots against speed in the upper half plane [Hz], coloured by speed.

    Arrows point the way of increasing speed; the dashed ray is the criterion
    ``zeta*`` (seed 001's decay criterion unless given; ``None`` draws none).
    Where the locus is much wider than the band of the least-damped roots
    along the imaginary axis, an inset shows that band enlarged.
    """
    ax = new_axes(ax, figsize=(7.5, 5.8))
    roots = np.asarray(result.eigenvalues)
    speeds = np.broadcast_to(result.speeds[:, None], roots.shape)
    norm = Normalize(float(result.speeds.min()), float(result.speeds.max()))
    points = _draw_locus(ax, roots, speeds, norm, target_damping_ratio)
    ax.figure.colorbar(points, ax=ax, label="speed [m/s]")
    upper = roots.imag >= 0.0
    window = _zoom_window(roots.real[upper] / TWO_PI, roots.imag[upper] / TWO_PI,
                          target_damping_ratio)
    if window is not None:
        inset = ax.inset_axes((0.1, 0.2, 0.5, 0.55))
        _draw_locus(inset, roots, speeds, norm, target_damping_ratio)
        inset.set_xlim(window[0], window[1])
        inset.set_ylim(window[2], window[3])
        inset.set_xlabel("")
        inset.set_ylabel("")
        inset.tick_params(labelsize="x-small")
        inset.set_title("near the imaginary axis", fontsize="small")
        ax.indicate_inset_zoom(inset, edgecolor="0.3")
    ax.plot([], [], "k", marker=r"$\rightarrow$", ls="none", ms=12, label="increasing speed")
    legend_below(ax, columns=2)
    set_title(ax, f"root locus, {result.speeds[0]:g} to {result.speeds[-1]:g} m/s",
              case_label)
    return ax


def eigen_plot(
    result: Eigen,
    ax: Axes | None = None,
    target_damping_ratio: float | None = CRITERION_DAMPING_RATIO,
    case_label: str | None = None,
) -> Axes:
    """The roots at one speed in the upper half plane [Hz], each labelled f and zeta."""
    ax = new_axes(ax)
    roots = np.asarray(result.eigenvalues)
    upper = roots[roots.imag >= 0.0]
    _plane(ax, upper.real / TWO_PI, upper.imag / TWO_PI, target_damping_ratio)
    ax.plot(upper.real / TWO_PI, upper.imag / TWO_PI, "kx", ms=9, mew=2, label="roots",
            zorder=3)
    middle = sum(ax.get_xlim()) / 2.0
    for mode in result.modes:
        s = mode.eigenvalue
        text = (f"{mode.frequency_hz:.4g} Hz, zeta {mode.damping_ratio:.3g}" if s.imag > 0.0
                else f"real root, s = {s.real:.4g} 1/s")
        left = s.real / TWO_PI > middle
        ax.annotate(text, (s.real / TWO_PI, s.imag / TWO_PI), textcoords="offset points",
                    xytext=(-8 if left else 8, 6), ha="right" if left else "left",
                    fontsize="small")
    legend_below(ax, columns=2)
    stable = "stable" if result.stable else "UNSTABLE"
    set_title(ax, f"roots at {result.speed:g} m/s: {stable}", case_label)
    return ax
