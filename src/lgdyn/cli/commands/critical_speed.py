"""``lgdyn critical-speed``: every speed where a root crosses the imaginary axis."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command

#: Largest --samples: a scan of this many speeds fits any gear in memory.
MAX_SAMPLES = 100_000
NO_COUNT = "the search places its own speeds (see --samples)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    arguments.add_speeds(parser, grid=False)
    parser.add_argument("--samples", type=arguments.count(MAX_SAMPLES, minimum=3), default=41,
                        help=f"scan points, 3 to {MAX_SAMPLES} (default 41)")
    arguments.add_output(parser, "--png", arguments.FIGURE,
                         "figure of growth rate against speed")
    arguments.add_progress(parser)


def run(args: argparse.Namespace) -> None:
    from lgdyn.analysis.critical_speed import critical_speeds

    with arguments.outputs(args) as outputs:
        config = arguments.load(args)
        start, stop = arguments.speed_range(args, NO_COUNT)
        with arguments.progress(args, "critical speeds") as progress:
            result = critical_speeds(arguments.model(config), start, stop, samples=args.samples,
                                     progress=progress)
        if "--png" in outputs:
            from lgdyn.plotting import critical_speeds_plot

            outputs.write("--png", arguments.figure_writer(critical_speeds_plot(
                result, case_label=arguments.case_label(args, config))))
        files = outputs.commit()
    lines = [f"critical speeds in {start:.6g}..{stop:.6g} m/s "
             f"({result.eigen_solves} eigen-solves):"]
    if result.crossings:
        lines.append(f"  {'speed [m/s]':>12} {'frequency [Hz]':>15}  direction as speed "
                     "rises (destabilising: a root enters the right half-plane)")
        lines += [f"  {c.speed:12.6g} {c.frequency_hz:15.6g}  {c.direction}"
                  for c in result.crossings]
    else:
        lines.append(f"  none: the gear is {result.status_at_start} throughout")
    if result.marginal_speeds:
        lines.append("  a root touches the imaginary axis without crossing at "
                     + ", ".join(f"{v:.6g}" for v in result.marginal_speeds) + " m/s")
    if result.status_at_start != result.status_at_stop or result.crossings:
        lines.append(f"  {result.status_at_start} at {start:.6g} m/s, "
                     f"{result.status_at_stop} at {stop:.6g} m/s")
    if files:
        lines.append(arguments.written(files))
    arguments.emit(args, result.to_dict(), "\n".join(lines))


COMMAND = Command("critical-speed", "every speed where a root crosses the imaginary axis",
                  add_arguments, run)
