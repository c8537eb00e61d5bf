"""``lgdyn force-amplitude``: side-force amplitude of the quasi-stable oscillation."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.cli.progress import progress_bar
from lgdyn.core.errors import ParameterError
from lgdyn.io.quantities import parse_option, parse_range


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--param", required=True, help="damper path, e.g. gear.squared_damping")
    parser.add_argument("--speeds", required=True, metavar="START:STOP:N")
    parser.add_argument("--stable-amplitudes", required=True,
                        help="quasi-stable torsion amplitudes, e.g. '0.43 deg,0.8 deg'")
    parser.add_argument("--clearances", help="e.g. '0,0.4 deg' (default none)")
    parser.add_argument("--initial", default="3 deg", help="initial yaw (default 3 deg)")
    parser.add_argument("--barrier", metavar="K", help="excite by seed 001's barrier instead "
                        "(dual-wheel gears; height coefficient k)")
    parser.add_argument("--vertical-png", help="PNG figure of the vertical-force extremes")
    parser.add_argument("--out", help="NetCDF file")
    parser.add_argument("--png", help="PNG figure")


def run(args: argparse.Namespace) -> None:
    import numpy as np

    from lgdyn.analysis.criterion_study import force_amplitude_study
    from lgdyn.simulation import Barrier

    config = arguments.load(args)
    start, stop, count = parse_range(args.speeds, "m/s", "--speeds", with_count=True)
    amplitudes = arguments.angles(args.stable_amplitudes, "--stable-amplitudes")
    clearances = (arguments.angles(args.clearances, "--clearances") if args.clearances
                  else [0.0])
    initial = arguments.angles(args.initial, "--initial")[0]
    with progress_bar("force amplitudes", not args.json) as progress:
        barrier = None if args.barrier is None else Barrier(
            height_coefficient=parse_option(args.barrier, "1", "--barrier"))
        result = force_amplitude_study(config.model, args.param, np.linspace(start, stop, count),
                                       amplitudes, clearances=clearances,
                                       initial_amplitude=initial, barrier=barrier,
                                       progress=progress)
    if args.out:
        from lgdyn.io.files import save_dataset

        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    if args.png:
        from lgdyn.plotting import force_amplitude_plot, save_figure

        save_figure(force_amplitude_plot(result), args.png)
    if args.vertical_png:
        from lgdyn.plotting import save_figure, vertical_force_plot

        if result.vertical_force_max is None:
            raise ParameterError("--vertical-png", "vertical forces need --barrier")
        save_figure(vertical_force_plot(result), args.vertical_png)
    lines = [f"stable side-force amplitude [N] (rows: clearance, stable torsion amplitude; "
             f"columns: {', '.join(f'{v:g}' for v in result.speeds)} m/s)"]
    for j, clearance in enumerate(result.clearances):
        for i, amplitude in enumerate(result.stable_amplitudes):
            cells = " ".join("      -" if np.isnan(v) else f"{v:7.1f}"
                             for v in result.side_force_amplitude[j, i])
            lines.append(f"  {np.degrees(clearance):5.2f} deg {np.degrees(amplitude):5.2f} deg "
                         f"{cells}")
    arguments.emit(args, result.to_dict(), "\n".join(lines))


COMMAND = Command("force-amplitude", "side-force amplitude of the quasi-stable oscillation "
                  "at given torsion amplitudes (seed 001 Figs 17-18)", add_arguments, run)
