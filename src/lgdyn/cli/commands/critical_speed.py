"""``lgdyn critical-speed``: every speed where a root crosses the imaginary axis."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.cli.progress import progress_bar
from lgdyn.io.quantities import parse_range


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--speeds", required=True, metavar="START:STOP")
    parser.add_argument("--samples", type=int, default=41, help="scan points (default 41)")
    parser.add_argument("--png", help="figure of growth rate against speed")


def run(args: argparse.Namespace) -> None:
    from lgdyn.analysis.critical_speed import critical_speeds

    config = arguments.load(args)
    start, stop, _ = parse_range(args.speeds, "m/s", "--speeds", with_count=False)
    with progress_bar("critical speeds", not args.json) as progress:
        result = critical_speeds(config.model, start, stop, samples=args.samples,
                                 progress=progress)
    if args.png:
        from lgdyn.plotting import critical_speeds_plot, save_figure

        save_figure(critical_speeds_plot(result), args.png)
    lines = [f"critical speeds in {start:g}..{stop:g} m/s "
             f"({result.eigen_solves} eigen-solves):"]
    lines += [f"  {c.speed:.9g} m/s  {c.frequency_hz:.6g} Hz  {c.direction}"
              for c in result.crossings] or ["  none: the gear is "
                                             + ("stable" if result.stable_at_start
                                                else "unstable") + " throughout"]
    arguments.emit(args, result.to_dict(), "\n".join(lines))


COMMAND = Command("critical-speed", "every speed where a root crosses the imaginary axis",
                  add_arguments, run)
