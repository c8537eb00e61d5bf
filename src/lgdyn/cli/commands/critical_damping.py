"""``lgdyn critical-damping``: the critical damper coefficient against speed."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.cli.progress import progress_bar
from lgdyn.core.errors import ParameterError
from lgdyn.io.quantities import parse_option, parse_range


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--param", required=True, help="e.g. gear.torsional_damping")
    parser.add_argument("--speeds", required=True, metavar="START:STOP:N")
    parser.add_argument("--method", choices=["eigen", "decay"], default="eigen",
                        help="eigen: least-damped mode reaches the target damping ratio; "
                        "decay: seed 001's criterion on simulated responses")
    arguments.add_initial(parser, "decay: initial excitation (default gear.yaw=3deg)")
    parser.add_argument("--t-end", help="decay: duration of each run (default from the modes)")
    parser.add_argument("--criterion", choices=["decay", "quasi-stable"], default="decay",
                        help="decay: amplitude after --periods; quasi-stable: mean of the "
                        "8th-10th amplitudes (seed 001, section 3.2)")
    parser.add_argument("--periods", type=float, default=3.0,
                        help="decay criterion: periods (default 3, seed 001)")
    parser.add_argument("--amplitude-ratio", type=float, default=0.25,
                        help="decay criterion: amplitude ratio after those periods "
                        "(default 0.25)")
    parser.add_argument("--damping-ratio", type=float,
                        help="target damping ratio, overrides both")
    parser.add_argument("--upper", help="largest coefficient searched (default 1e9 SI)")
    parser.add_argument("--out", help="NetCDF file")
    parser.add_argument("--png", help="PNG figure")


def _target(args: argparse.Namespace) -> float:
    from lgdyn.core.modal import decay_criterion_damping_ratio

    if args.damping_ratio is not None:
        return float(args.damping_ratio)
    try:
        return decay_criterion_damping_ratio(args.periods, args.amplitude_ratio)
    except ValueError as error:
        raise ParameterError("--periods/--amplitude-ratio", str(error)) from None


def run(args: argparse.Namespace) -> None:
    import numpy as np

    from lgdyn.analysis.critical_damping import critical_damping
    from lgdyn.analysis.decay import critical_damping_decay

    config = arguments.load(args)
    spec = config.model.spec(args.param)
    start, stop, count = parse_range(args.speeds, "m/s", "--speeds", with_count=True)
    speeds = np.linspace(start, stop, count)
    upper = parse_option(args.upper, spec.unit, "--upper") if args.upper else 1e9
    with progress_bar("critical damping", not args.json) as progress:
        if args.method == "decay":
            if args.damping_ratio is not None:
                raise ParameterError("--damping-ratio", "the decay method takes --periods "
                                     "and --amplitude-ratio, not a damping ratio")
            if args.periods != int(args.periods):
                raise ParameterError("--periods", "the decay method counts whole periods")
            t_end = parse_option(args.t_end, "s", "--t-end") if args.t_end else None
            result = critical_damping_decay(
                config.model, args.param, speeds,
                initial=arguments.initial_state(args, config) or None,
                periods=int(args.periods), amplitude_ratio=args.amplitude_ratio, t_end=t_end,
                criterion=args.criterion.replace("-", "_"), upper_limit=upper,
                progress=progress)
        else:
            result = critical_damping(config.model, args.param, speeds,
                                      target_damping_ratio=_target(args), upper_limit=upper,
                                      progress=progress)
    if args.out:
        from lgdyn.io.files import save_dataset

        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    if args.png:
        from lgdyn.plotting import critical_damping_plot, save_figure

        save_figure(critical_damping_plot(result), args.png)
    lines = [f"critical {args.param} [{spec.unit}] for damping ratio "
             f"{result.target_damping_ratio:.5f}:"]
    for p in result.points:
        value = "unreachable" if p.critical_value is None else f"{p.critical_value:.6g}"
        lines.append(f"  {p.speed:10.4g} m/s  {value}")
    arguments.emit(args, result.to_dict(), "\n".join(lines))


COMMAND = Command("critical-damping", "critical damper coefficient against speed",
                  add_arguments, run)
