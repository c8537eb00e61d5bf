"""``lgdyn compare``: every tire theory on the same gear, from the string parameters."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.io.quantities import parse_range


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--theories", default="all", help="'all' or comma-separated names")
    parser.add_argument("--speeds", required=True, metavar="START:STOP")
    parser.add_argument("--png", help="PNG figure")
    parser.add_argument("--out", help="NetCDF file")
    parser.add_argument("--yaw-response", metavar="PNG",
                        help="figure of each theory's response to harmonic yaw")
    arguments.add_speed(parser, "speed of the yaw response (default: [run] speed)")


def run(args: argparse.Namespace) -> None:
    import numpy as np

    from lgdyn.analysis.compare import compare_theories, theory_tires
    from lgdyn.analysis.studies import string_parameters

    config = arguments.load(args)
    c_b, length, h = string_parameters(config.model)
    start, stop, _ = parse_range(args.speeds, "m/s", "--speeds", with_count=False)
    names = arguments.theory_names(args.theories)
    result = compare_theories(config.model.gear, c_b, length, h, start, stop, names)
    if args.png:
        from lgdyn.plotting import save_figure, theory_comparison_plot

        save_figure(theory_comparison_plot(result), args.png)
    if args.out:
        from lgdyn.io.files import save_dataset

        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    data = result.to_dict()
    if args.yaw_response:
        from lgdyn.analysis.frequency_response import compare_yaw_response
        from lgdyn.plotting import save_figure, yaw_response_plot

        speed = arguments.speed(args, config)
        tires = theory_tires(c_b, length, h, names)
        response = compare_yaw_response(tires, speed, length, np.geomspace(0.01, 10.0, 80))
        save_figure(yaw_response_plot(response), args.yaw_response)
    lines = [f"{'theory':18s} {'critical speeds [m/s] (frequency Hz, +/- direction)':52s} "
             f"{'min zeta':>8s}"]
    for entry in data["theories"]:
        crossings = ", ".join(
            f"{c['speed']:.4g} ({c['frequency_hz']:.3g}, "
            f"{'+' if c['direction'] == 'destabilising' else '-'})" for c in entry["crossings"])
        if not crossings:
            crossings = "none, " + ("stable" if entry["stable_at_start"] else "unstable") \
                + " throughout"
        lines.append(f"{entry['name']:18s} {crossings:52s} {entry['min_damping_ratio']:8.4f}")
    arguments.emit(args, data, "\n".join(lines))


COMMAND = Command("compare", "every tire theory on the same gear, from the string "
                  "parameters (Sperling's synoptic table)", add_arguments, run)
