"""``lgdyn map``: a stability map over two parameters (one may be the speed)."""

from __future__ import annotations

import argparse
from typing import Any

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.cli.progress import progress_bar

VARIABLES = ("min_damping_ratio", "max_growth_rate", "least_damped_frequency_hz")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--x", required=True, metavar="PATH=START:STOP:N")
    parser.add_argument("--y", required=True, metavar="PATH=START:STOP:N")
    arguments.add_speed(parser, "speed when neither axis is the speed")
    parser.add_argument("--out", help="NetCDF file")
    parser.add_argument("--png", help="PNG figure")
    parser.add_argument("--variable", default="min_damping_ratio", choices=VARIABLES,
                        help="what the figure colours")


def run(args: argparse.Namespace) -> None:
    from lgdyn.analysis.stability_map import stability_map

    config = arguments.load(args)
    x, y = arguments.sweep(args.x, config, "--x"), arguments.sweep(args.y, config, "--y")
    speed = None if (x.is_speed or y.is_speed) else arguments.speed(args, config)
    with progress_bar("stability map", not args.json) as progress:
        result = stability_map(config.model, x, y, speed=speed, progress=progress)
    written = []
    if args.out:
        from lgdyn.io.files import save_dataset

        written.append(save_dataset(result.to_xarray(), args.out,
                                    {"config": config.as_json(), "title": config.title}))
    if args.png:
        from lgdyn.plotting import save_figure, stability_map_plot

        written.append(save_figure(stability_map_plot(result, variable=args.variable), args.png))
    data: dict[str, Any] = {
        "x": x.path, "y": y.path, "points": int(x.values.size * y.values.size),
        "unstable_fraction": result.unstable_fraction,
        "max_growth_rate": float(result.max_growth_rate.max()),
        "min_damping_ratio": float(result.min_damping_ratio.min()),
    }
    files = [str(p) for p in written]
    data["files"] = files
    text = (f"map {x.path} x {y.path}: {data['points']} points, "
            f"{100 * result.unstable_fraction:.1f} % unstable; wrote "
            + (", ".join(files) or "nothing (give --out or --png)"))
    arguments.emit(args, data, text)


COMMAND = Command("map", "stability map over two parameters", add_arguments, run)
