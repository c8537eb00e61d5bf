"""``lgdyn simulate``: a time history from an initial state or over a barrier."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.io.quantities import parse_option


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--t-end", required=True, help="duration, e.g. 0.5 or '500 ms'")
    arguments.add_initial(parser, "initial state, e.g. 'gear.yaw=3 deg' "
                                  "(default gear.yaw=3deg)")
    arguments.add_speed(parser, "speed (default: [run] speed)")
    parser.add_argument("--samples", type=int, default=4001,
                        help="output points (default 4001)")
    parser.add_argument("--out", help="NetCDF file of the time history")
    parser.add_argument("--png", help="PNG figure of gear.yaw")
    parser.add_argument("--barrier", metavar="K", help="seed 001's cosine barrier (eq 11) "
                        "under the left tire of a dual-wheel gear, height coefficient k "
                        "(crest 50 k mm)")
    parser.add_argument("--barrier-start", default="1 m",
                        help="distance run when the left wheel reaches it (default 1 m)")


def run(args: argparse.Namespace) -> None:
    import numpy as np

    from lgdyn.simulation import Barrier, simulate

    config = arguments.load(args)
    speed = arguments.speed(args, config)
    t_end = parse_option(args.t_end, "s", "--t-end")
    barrier = None
    if args.barrier is not None:
        barrier = Barrier(height_coefficient=parse_option(args.barrier, "1", "--barrier"),
                          start=parse_option(args.barrier_start, "m", "--barrier-start"))
    initial = arguments.initial_state(args, config)
    if not initial and barrier is None:
        initial = {"gear.yaw": float(np.deg2rad(3.0))}
    result = simulate(config.model, speed, t_end, initial, samples=args.samples,
                      barrier=barrier)
    if args.out:
        from lgdyn.io.files import save_dataset

        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    if args.png:
        from lgdyn.plotting import save_figure, time_history_plot

        save_figure(time_history_plot(result), args.png)
    data = result.to_dict()
    peaks = data["peak_amplitudes"].get("gear.yaw", [])
    text = (f"{data['status']}: {len(peaks)} extrema of gear.yaw, "
            f"frequency {data['frequency_hz'] or 0.0:.4g} Hz, final-tenth amplitude "
            f"{data['steady_amplitude'].get('gear.yaw')} rad")
    if "vertical_force" in data:
        left = data["vertical_force"]["tire_left.vertical_force"]
        text += (f"; left tire vertical force {left['min']:.6g} to {left['max']:.6g} N"
                 + (", LIFT-OFF" if data["lift_off"] else ""))
    arguments.emit(args, data, text)


COMMAND = Command("simulate", "time history from an initial state", add_arguments, run)
