"""``lgdyn root-locus``: the eigenvalues against speed."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.io.quantities import parse_range


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--speeds", required=True, metavar="START:STOP:N")
    parser.add_argument("--out", help="NetCDF file")
    parser.add_argument("--png", help="PNG figure")


def run(args: argparse.Namespace) -> None:
    import numpy as np

    from lgdyn.analysis.root_locus import root_locus

    config = arguments.load(args)
    start, stop, count = parse_range(args.speeds, "m/s", "--speeds", with_count=True)
    result = root_locus(config.model, np.linspace(start, stop, count))
    if args.out:
        from lgdyn.io.files import save_dataset

        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    if args.png:
        from lgdyn.plotting import root_locus_plot, save_figure

        save_figure(root_locus_plot(result), args.png)
    data = {"speeds": result.speeds.tolist(),
            "eigenvalues": [[[s.real, s.imag] for s in row] for row in result.eigenvalues]}
    arguments.emit(args, data, f"root locus at {count} speeds; wrote "
                   + (", ".join(str(p) for p in (args.out, args.png) if p) or "nothing"))


COMMAND = Command("root-locus", "eigenvalues against speed", add_arguments, run)
