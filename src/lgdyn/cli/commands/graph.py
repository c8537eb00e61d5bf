"""``lgdyn graph``: the block diagram of a configuration, as text, JSON or a figure."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command


def add_arguments(parser: argparse.ArgumentParser) -> None:
    arguments.add_output(parser, "--png", arguments.FIGURE, "figure (PNG, PDF, SVG...)")


def run(args: argparse.Namespace) -> None:
    from lgdyn.plotting.graph import diagram_arrows, diagram_columns

    with arguments.outputs(args) as outputs:
        config = arguments.load(args)
        model = config.model
        # The template's diagram is built at a speed; the drawing does not depend on it.
        diagram = model.diagram(config.speed or 1.0)
        arrows = diagram_arrows(diagram)
        columns = diagram_columns(diagram)
        if "--png" in outputs:
            from lgdyn.io.papers import cite
            from lgdyn.plotting.graph import block_diagram_plot

            axes = block_diagram_plot(diagram,
                                      case_label=cite(arguments.case_label(args, config)))
            outputs.write("--png", arguments.figure_writer(axes))
        paths = outputs.commit()
    data = {"blocks": {name: {"type": type(block).type_name, "column": columns[name],
                              "states": [s.name for s in block.state_signals()]}
                       for name, block in diagram.blocks.items()},
            "evaluation_order": list(diagram.output_order),
            "wires": [{"from": ".".join(w.source), "to": ".".join(w.target),
                       "automatic": w.automatic,
                       "flow": diagram.signal(*w.target).flow} for w in diagram.wires],
            "mounts": [{"child": m.child, "parent": m.parent} for m in diagram.mounts],
            "written": paths}
    lines = ["blocks in evaluation order (column):"]
    lines += [f"  {name} ({type(diagram.blocks[name]).type_name}, column {columns[name]})"
              for name in diagram.output_order]
    lines.append("wires (* automatic, + flow: summed load):")
    for arrow in arrows:
        mark = ("*" if arrow.automatic else " ") + ("+" if arrow.flow else " ")
        signals = ", ".join(into for _, into in arrow.signals)
        lines.append(f"  {mark} {arrow.source} -> {arrow.target}: {signals}")
    lines += [f"  {m.child} mounted on {m.parent}" for m in diagram.mounts]
    lines.append(arguments.written(paths))
    arguments.emit(args, data, "\n".join(lines))


COMMAND = Command("graph", "the block diagram: blocks, wires and their signals (--png draws it)",
                  add_arguments, run)
