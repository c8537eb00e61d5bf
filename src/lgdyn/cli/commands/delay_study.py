"""``lgdyn delay-study``: the von Schlippe delay, truncated series against Pade."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.io.quantities import parse_range


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--orders", default="1:8", metavar="FIRST:LAST")
    arguments.add_speed(parser, "speed (default: [run] speed)")
    parser.add_argument("--png", help="PNG figure")


def run(args: argparse.Namespace) -> None:
    from lgdyn.analysis.delay import delay_study

    config = arguments.load(args)
    speed = arguments.speed(args, config)
    start, stop, _ = parse_range(args.orders, "1", "--orders", with_count=False)
    result = delay_study(config.model, speed, range(int(start), int(stop) + 1))
    if args.png:
        from lgdyn.plotting import delay_study_plot, save_figure

        save_figure(delay_study_plot(result), args.png)
    ds = result.to_xarray()
    data = {"speed": speed, "orders": list(result.orders),
            "spurious_series_roots": ds["spurious_series_roots"].values.tolist(),
            "unstable_spurious_series_roots":
                ds["unstable_spurious_series_roots"].values.tolist(),
            "pade_critical_root_error": ds["pade_critical_root_error"].values.tolist(),
            "exact_roots": [[s.real, s.imag] for s in result.exact]}
    lines = [f"{'order':>5} {'spurious':>9} {'unstable':>9} {'Pade error':>11}"]
    for i, n in enumerate(result.orders):
        lines.append(f"{n:5d} {data['spurious_series_roots'][i]:9d} "
                     f"{data['unstable_spurious_series_roots'][i]:9d} "
                     f"{data['pade_critical_root_error'][i]:11.2e}")
    arguments.emit(args, data, "\n".join(lines))


COMMAND = Command("delay-study", "the von Schlippe delay: truncated series against Pade "
                  "and the exact roots (the jumping phenomenon)", add_arguments, run)
