"""``lgdyn criterion-study``: critical coefficients for several amplitudes and clearances."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.cli.progress import progress_bar
from lgdyn.io.quantities import parse_range


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--param", required=True, help="e.g. gear.squared_damping")
    parser.add_argument("--speeds", required=True, metavar="START:STOP:N")
    parser.add_argument("--amplitudes", required=True, help="e.g. '2 deg,4 deg,6 deg'")
    parser.add_argument("--clearances", help="e.g. '0,0.2 deg,0.5 deg' (default none)")
    parser.add_argument("--criterion", choices=["decay", "quasi-stable"], default="decay")
    parser.add_argument("--out", help="NetCDF file")
    parser.add_argument("--png", help="PNG figure")


def run(args: argparse.Namespace) -> None:
    import numpy as np

    from lgdyn.analysis.criterion_study import criterion_study

    config = arguments.load(args)
    start, stop, count = parse_range(args.speeds, "m/s", "--speeds", with_count=True)
    amplitudes = arguments.angles(args.amplitudes, "--amplitudes")
    clearances = (arguments.angles(args.clearances, "--clearances") if args.clearances
                  else [0.0])
    with progress_bar("criterion study", not args.json) as progress:
        result = criterion_study(config.model, args.param, np.linspace(start, stop, count),
                                 amplitudes, clearances=clearances,
                                 criterion=args.criterion.replace("-", "_"), progress=progress)
    if args.out:
        from lgdyn.io.files import save_dataset

        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    if args.png:
        from lgdyn.plotting import criterion_study_plot, save_figure

        save_figure(criterion_study_plot(result), args.png)
    values = result.values
    data = {"param": result.parameter, "criterion": result.criterion,
            "speeds": result.speeds.tolist(), "initial_amplitudes": result.amplitudes.tolist(),
            "clearances": result.clearances.tolist(),
            "critical_values": [[[None if np.isnan(v) else float(v) for v in row]
                                 for row in plane] for plane in values]}
    arguments.emit(args, data, f"criterion study: {values.size} critical values; wrote "
                   + (", ".join(str(p) for p in (args.out, args.png) if p) or "nothing"))


COMMAND = Command("criterion-study", "critical coefficient against speed for several "
                  "initial amplitudes and clearances (seed 001 Figs 11, 12, 16)",
                  add_arguments, run)
