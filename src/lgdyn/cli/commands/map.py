"""``lgdyn map``: a stability map over two parameters (one may be the speed)."""

from __future__ import annotations

import argparse
from typing import Any

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command

VARIABLES = ("min_damping_ratio", "max_growth_rate", "least_damped_frequency_hz")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--x", required=True, metavar="PATH=START:STOP:N",
                        help="first axis: a parameter path (or speed) and N values")
    parser.add_argument("--y", required=True, metavar="PATH=START:STOP:N",
                        help="second axis")
    arguments.add_speed(parser, "speed when neither axis is the speed")
    arguments.add_output(parser, "--out", arguments.NETCDF, "NetCDF file")
    arguments.add_output(parser, "--png", arguments.FIGURE, "figure (PNG, PDF, SVG...)")
    parser.add_argument("--variable", default="min_damping_ratio", choices=VARIABLES,
                        help="what the figure colours")
    arguments.add_progress(parser)


def run(args: argparse.Namespace) -> None:
    from lgdyn.analysis.stability_map import stability_map

    with arguments.outputs(args) as outputs:
        config = arguments.load(args)
        gear_model = arguments.batch_model(config, args)
        x, y = arguments.sweep(args.x, config, "--x"), arguments.sweep(args.y, config, "--y")
        speed = None if (x.is_speed or y.is_speed) else arguments.speed(args, config)
        with arguments.progress(args, "stability map") as progress:
            result = stability_map(gear_model, x, y, speed=speed, progress=progress)
        outputs.write("--out", arguments.netcdf_writer(result.to_xarray(), config, args))
        if "--png" in outputs:
            from lgdyn.plotting import stability_map_plot

            outputs.write("--png", arguments.figure_writer(
                stability_map_plot(result, variable=args.variable,
                                   case_label=arguments.case_label(args, config))))
        files = outputs.commit()
    data: dict[str, Any] = {
        "x": x.path, "y": y.path, "points": int(x.values.size * y.values.size),
        "unstable_fraction": result.unstable_fraction,
        "max_growth_rate": float(result.max_growth_rate.max()),
        "min_damping_ratio": float(result.min_damping_ratio.min()),
        "files": files,
    }
    text = (f"map {x.path} x {y.path}: {data['points']} points, "
            f"{100 * result.unstable_fraction:.6g} % unstable (largest growth rate "
            f"{data['max_growth_rate']:.6g} 1/s, smallest damping ratio "
            f"{data['min_damping_ratio']:.6g}); {arguments.written(files)}")
    arguments.emit(args, data, text)


COMMAND = Command("map", "stability map over two parameters", add_arguments, run)
