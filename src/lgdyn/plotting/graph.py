"""The block diagram of a model, drawn with matplotlib: ``lgdyn graph``.

Blocks are boxes in columns by their evaluation order (a block stands right
of every block whose outputs it reads, following
:attr:`~lgdyn.system.diagram.Diagram.output_order`); the wires between two
blocks are one arrow per kind, labelled with the signals they carry.
Potential inputs (kinematics, a speed) are blue, flow inputs (loads, which
sum their drivers) red; explicit connections are solid, automatic ones
(joined by a unique signal name) dashed.  A structure mounted on another is
joined by a thick grey line.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from lgdyn.system.diagram import Diagram

if TYPE_CHECKING:
    from matplotlib.axes import Axes

POTENTIAL_COLOUR = "tab:blue"
FLOW_COLOUR = "tab:red"
MOUNT_COLOUR = "0.55"
BOX_WIDTH, BOX_HEIGHT = 2.6, 1.15
COLUMN_STEP, ROW_STEP = 6.0, 2.9
LABEL_WIDTH = 26  # characters a line of an arrow's label
BROADCAST = 3  # automatic wires from one block to this many blocks are a note, not arrows


@dataclass(frozen=True)
class Arrow:
    """The wires of one kind from one block to another."""

    source: str
    target: str
    signals: tuple[tuple[str, str], ...]  # (source signal, target signal)
    automatic: bool
    flow: bool

    @property
    def label(self) -> str:
        """The signals, grouped by port: ``contact.{vy, yaw}``, ``left -> contact.{y}``."""
        groups: dict[tuple[str, str], list[str]] = {}
        for out, into in self.signals:
            head_out = out.rpartition(".")[0]
            head_in, _, tail_in = into.rpartition(".")
            key = (head_out, head_in)
            groups.setdefault(key, []).append(tail_in)
        parts = []
        for (head_out, head_in), tails in groups.items():
            names = tails[0] if len(tails) == 1 else "{" + ", ".join(tails) + "}"
            prefix = f"{head_in}." if head_in else ""
            if head_out != head_in and head_out:
                prefix = f"{head_out} \u2192 {prefix}"
            parts.append(prefix + names)
        return "\n".join(textwrap.fill(part, LABEL_WIDTH, break_on_hyphens=False)
                         for part in parts)


def diagram_arrows(diagram: Diagram) -> list[Arrow]:
    """The diagram's wires grouped into arrows: by source and target block, by automatic or
    explicit, by flow or potential input; in the order of the wires."""
    groups: dict[tuple[str, str, bool, bool], list[tuple[str, str]]] = {}
    for wire in diagram.wires:
        flow = diagram.signal(wire.target[0], wire.target[1]).flow
        key = (wire.source[0], wire.target[0], wire.automatic, flow)
        groups.setdefault(key, []).append((wire.source[1], wire.target[1]))
    return [Arrow(source, target, tuple(signals), automatic, flow)
            for (source, target, automatic, flow), signals in groups.items()]


def diagram_columns(diagram: Diagram) -> dict[str, int]:
    """Each block's column: one right of the rightmost block before it in the evaluation
    order that drives it (wires from later blocks are feedback and do not count)."""
    position = {name: i for i, name in enumerate(diagram.output_order)}
    columns: dict[str, int] = {}
    for name in diagram.output_order:
        sources = {source for signal_sources in diagram.drivers[name].values()
                   for source, _ in signal_sources if position[source] < position[name]}
        columns[name] = 1 + max((columns[s] for s in sources), default=-1)
    return columns


def _positions(diagram: Diagram) -> dict[str, tuple[float, float]]:
    columns = diagram_columns(diagram)
    rows: dict[int, int] = {}
    out = {}
    for name in diagram.output_order:
        column = columns[name]
        row = rows.get(column, 0)
        rows[column] = row + 1
        out[name] = (column * COLUMN_STEP, -row * ROW_STEP)
    for name, (x, y) in out.items():  # each column centred vertically
        out[name] = (x, y + (rows[columns[name]] - 1) * ROW_STEP / 2.0)
    return out


def _curvatures(arrows: Sequence[Arrow], positions: dict[str, tuple[float, float]]
                ) -> list[float]:
    """The ``arc3`` curvature of each arrow.

    A positive curvature bends a rightward arrow down and a leftward one (feedback) up, so
    the two directions between a pair of blocks part, and an arrow that skips columns
    clears the boxes between its ends (the arc's offset at a fraction ``s`` of the way is
    ``4 s (1 - s)`` times its offset at the middle, ``rad |d| / 2``).
    """
    rads = []
    for arrow in arrows:
        pair = {arrow.source, arrow.target}
        between = [a for a in arrows if {a.source, a.target} == pair]
        same = [a for a in between if a.source == arrow.source]
        (x0, y0), (x1, y1) = positions[arrow.source], positions[arrow.target]
        length = float(np.hypot(x1 - x0, y1 - y0))
        rad = 0.0 if len(between) == 1 else 0.3 + 0.18 * same.index(arrow)
        upward = x1 < x0
        needed = 0.0
        for name, (x, y) in positions.items():
            if name in pair or not min(x0, x1) < x < max(x0, x1):
                continue
            share = (x - x0) / (x1 - x0)
            line = y0 + share * (y1 - y0)
            gap = (y + BOX_HEIGHT - line) if upward else (line - (y - BOX_HEIGHT))
            if gap > -BOX_HEIGHT / 2:  # the box is in the way
                needed = max(needed, (gap + 0.35) / (4 * share * (1 - share)))
        if needed:
            rad = max(rad, 2 * needed / length)
        rads.append(rad)
    return rads


def _broadcasts(arrows: Sequence[Arrow]) -> dict[str, list[Arrow]]:
    """Automatic potential arrows from a source that feeds many blocks (the run's speed):
    written as a note under the source instead of an arrow to each."""
    by_source: dict[str, list[Arrow]] = {}
    for arrow in arrows:
        if arrow.automatic and not arrow.flow:
            by_source.setdefault(arrow.source, []).append(arrow)
    return {source: found for source, found in by_source.items()
            if len({a.target for a in found}) >= BROADCAST}


#: Where along its arrow a label may sit (fractions of the way), in order of preference.
LABEL_PLACES = (0.5, 0.38, 0.62, 0.28, 0.72, 0.2, 0.8)


def _place(label: Any, start: tuple[float, float], end: tuple[float, float], rad: float,
           occupied: list[Any], renderer: Any) -> Any:
    """Put ``label`` on its arrow where it overlaps no box or other label, if it can; return
    its extent.  The arrow is arc3's quadratic Bezier, with the control point at
    ``mid + rad (dy, -dx)`` (matplotlib's construction)."""
    (x0, y0), (x1, y1) = start, end
    cx, cy = (x0 + x1) / 2 + rad * (y1 - y0), (y0 + y1) / 2 - rad * (x1 - x0)
    extent = None
    for t in LABEL_PLACES:
        a, b, c = (1 - t) ** 2, 2 * t * (1 - t), t**2
        label.set_position((a * x0 + b * cx + c * x1, a * y0 + b * cy + c * y1))
        extent = label.get_window_extent(renderer)
        if not any(extent.overlaps(other) for other in occupied):
            return extent
    label.set_position(((x0 + x1) / 2 + 0.5 * rad * (y1 - y0),
                        (y0 + y1) / 2 - 0.5 * rad * (x1 - x0)))
    return label.get_window_extent(renderer)


def block_diagram_plot(diagram: Diagram, ax: Axes | None = None, *,
                       case_label: str | None = None) -> Axes:
    """Draw ``diagram``: see the module docstring."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyBboxPatch

    positions = _positions(diagram)
    arrows = diagram_arrows(diagram)
    broadcasts = _broadcasts(arrows)
    noted = {id(a) for found in broadcasts.values() for a in found}
    arrows = [a for a in arrows if id(a) not in noted]
    columns = max(diagram_columns(diagram).values()) + 1
    rows = max(1, max(sum(1 for p in positions.values() if p[0] == x)
                      for x, _ in positions.values()))
    if ax is None:
        width = max(7.0, 3.4 * columns + 1.5)
        _, ax = plt.subplots(figsize=(width, max(4.2, 2.1 * rows + 1.8)))
    patches = {}
    for name, (x, y) in positions.items():
        block = diagram.blocks[name]
        states = len(block.state_signals())
        patch = FancyBboxPatch((x - BOX_WIDTH / 2, y - BOX_HEIGHT / 2), BOX_WIDTH, BOX_HEIGHT,
                               boxstyle="round,pad=0.08", facecolor="0.95", edgecolor="0.2",
                               linewidth=1.2, zorder=3)
        ax.add_patch(patch)
        patches[name] = patch
        detail = f"{type(block).type_name}" + (f", {states} state"
                                               f"{'s' if states != 1 else ''}" if states else "")
        ax.text(x, y + 0.18, name, ha="center", va="center", fontsize=10, fontweight="bold",
                zorder=4)
        ax.text(x, y - 0.25, detail, ha="center", va="center", fontsize=8, color="0.25",
                zorder=4)
    xs = [x for x, _ in positions.values()]
    ys = [y for _, y in positions.values()]
    ax.set_xlim(min(xs) - BOX_WIDTH, max(xs) + BOX_WIDTH)
    ax.set_ylim(min(ys) - ROW_STEP * 0.75, max(ys) + ROW_STEP * 0.75)
    ax.set_aspect("equal")
    renderer = ax.figure.canvas.get_renderer()  # type: ignore[attr-defined]
    occupied = [patch.get_window_extent(renderer) for patch in patches.values()]
    for mount in diagram.mounts:
        (x0, y0), (x1, y1) = positions[mount.child], positions[mount.parent]
        ax.plot([x0, x1], [y0, y1], color=MOUNT_COLOUR, linewidth=6, alpha=0.5, zorder=1,
                solid_capstyle="round")
    for arrow, rad in zip(arrows, _curvatures(arrows, positions), strict=True):
        colour = FLOW_COLOUR if arrow.flow else POTENTIAL_COLOUR
        (x0, y0), (x1, y1) = positions[arrow.source], positions[arrow.target]
        ax.annotate("", xy=(x1, y1), xytext=(x0, y0), zorder=2,
                    arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 1.4,
                                "linestyle": "--" if arrow.automatic else "-",
                                "connectionstyle": f"arc3,rad={rad}",
                                "patchA": patches[arrow.source], "patchB": patches[arrow.target],
                                "shrinkA": 2, "shrinkB": 2, "mutation_scale": 14})
        label = ax.text(x0, y0, arrow.label, ha="center", va="center", fontsize=7,
                        color=colour, zorder=5,
                        bbox={"boxstyle": "round,pad=0.15", "facecolor": "white",
                              "edgecolor": "none", "alpha": 0.85})
        occupied.append(_place(label, (x0, y0), (x1, y1), rad, occupied, renderer))
    for source, found in broadcasts.items():
        x, y = positions[source]
        signals = list(dict.fromkeys(into for a in found for _, into in a.signals))
        targets = ", ".join(a.target for a in found)
        note = textwrap.fill(f"{', '.join(signals)} \u2192 {targets}", LABEL_WIDTH)
        ax.text(x, y - BOX_HEIGHT / 2 - 0.25, f"{note}\n(automatic)", ha="center", va="top",
                fontsize=7, color=POTENTIAL_COLOUR, zorder=5, style="italic")
    ax.axis("off")
    handles = [Line2D([], [], color=POTENTIAL_COLOUR, label="potential input (kinematics, "
                                                             "speed)"),
               Line2D([], [], color=FLOW_COLOUR, label="flow input (loads, summed)"),
               Line2D([], [], color="0.3", linestyle="--",
                      label="automatic (a unique signal name)"),
               Line2D([], [], color="0.3", label="explicit [[connection]]")]
    if diagram.mounts:
        handles.append(Line2D([], [], color=MOUNT_COLOUR, linewidth=6, alpha=0.5,
                              label="mounted on"))
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=3,
              fontsize=8, frameon=False)
    title = "Block diagram, left to right in evaluation order"
    ax.set_title(title if not case_label else f"{title}\n{case_label}", fontsize=10)
    return ax
