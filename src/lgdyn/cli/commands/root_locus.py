"""``lgdyn root-locus``: the eigenvalues against speed."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments, operating
from lgdyn.cli.commands import Command

DEFAULT_SPEEDS = 200


def add_arguments(parser: argparse.ArgumentParser) -> None:
    arguments.add_speeds(parser, grid=True, default_count=DEFAULT_SPEEDS)
    arguments.add_output(parser, "--out", arguments.NETCDF, "NetCDF file")
    arguments.add_output(parser, "--png", arguments.FIGURE, "figure (PNG, PDF, SVG...)")


def run(args: argparse.Namespace) -> None:
    from lgdyn.analysis.root_locus import root_locus

    with arguments.outputs(args) as outputs:
        config = arguments.load(args)
        speeds = arguments.speed_grid(args, DEFAULT_SPEEDS)
        result = root_locus(arguments.model(config), speeds)
        points = operating.points_at(config, speeds)
        dataset = result.to_xarray()
        if points is not None:  # the speed a state: the operating point at each speed
            dataset = dataset.assign(operating.dataset_variables(points, config))
        outputs.write("--out", arguments.netcdf_writer(dataset, config, args))
        if "--png" in outputs:
            from lgdyn.plotting import root_locus_plot

            outputs.write("--png", arguments.figure_writer(root_locus_plot(
                result, case_label=arguments.case_label(args, config))))
        files = outputs.commit()
    data = {"speeds": result.speeds.tolist(),
            "eigenvalues": [[[s.real, s.imag] for s in row] for row in result.eigenvalues]}
    if points is not None:
        data["operating_points"] = [point.to_dict() for point in points]
    arguments.emit(args, data, f"root locus at {speeds.size} speeds from "
                   f"{speeds[0]:.6g} to {speeds[-1]:.6g} m/s; {arguments.written(files)}")


COMMAND = Command("root-locus", "eigenvalues against speed", add_arguments, run)
