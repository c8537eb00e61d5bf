"""``lgdyn study``: Sperling's computational studies for every tire theory."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.cli.progress import progress_bar
from lgdyn.io.quantities import parse_range

#: Default --x and --y ranges of each study.
DEFAULT_AXES = {"kinematic": ("-1:2:31", "0.01:10:31"),
                "zero_caster": ("0.05:3:40", "0.05:5:40")}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--kind", required=True, choices=("kinematic", "zero-caster"))
    parser.add_argument("--theories", default="all", help="'all' or comma-separated names")
    parser.add_argument("--x", metavar="START:STOP:N",
                        help="caster a_R/L (kinematic) or Omega (zero-caster)")
    parser.add_argument("--y", metavar="START:STOP:N",
                        help="stiffness c_gamma/(c_y L^2) (kinematic, log-spaced) or "
                             "V/(omega_y L) (zero-caster)")
    parser.add_argument("--png", help="PNG figure")
    parser.add_argument("--out", help="NetCDF file")


def run(args: argparse.Namespace) -> None:
    import numpy as np

    from lgdyn.analysis.studies import kinematic_shimmy, wheel_without_caster

    config = arguments.load(args)
    names = arguments.theory_names(args.theories)
    study = args.kind.replace("-", "_")
    defaults = DEFAULT_AXES[study]
    axes = []
    for option, text in (("--x", args.x or defaults[0]), ("--y", args.y or defaults[1])):
        start, stop, count = parse_range(text, "1", option, with_count=True)
        geometric = study == "kinematic" and option == "--y" and start > 0
        axes.append(np.geomspace(start, stop, count) if geometric
                    else np.linspace(start, stop, count))
    with progress_bar(f"{study} study", not args.json) as progress:
        if study == "kinematic":
            result = kinematic_shimmy(config.model, axes[0], axes[1], names, progress=progress)
        else:
            result = wheel_without_caster(config.model, axes[0], axes[1], names,
                                          progress=progress)
    if args.png:
        from lgdyn.plotting import save_figure, theory_maps_plot

        save_figure(theory_maps_plot(result), args.png)
    if args.out:
        from lgdyn.io.files import save_dataset

        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    data = result.to_dict()
    x_name, y_name = result.axes
    lines = [f"{study} study over {x_name} x {y_name}; share of the grid each theory calls "
             "stable:"]
    lines += [f"  {entry['name']:18s} {100 * entry['stable_fraction']:5.1f} %"
              for entry in data["theories"]]
    lines.append(f"all theories agree on {100 * data['unanimous_fraction']:.1f} % of the grid")
    arguments.emit(args, data, "\n".join(lines))


COMMAND = Command("study", "Sperling's computational studies for every theory: kinematic "
                  "shimmy, the wheel without caster (seed 003, chapter 4)", add_arguments, run)
