"""``lgdyn sensitivity``: exact derivatives of critical speeds or critical damping."""

from __future__ import annotations

import argparse
from typing import Any

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.core.errors import ParameterError
from lgdyn.io.papers import FENG_2014

DEFAULT_SPEEDS = 4
ELASTICITY = "elasticity: % change of it per % change of the parameter"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--param", help="damper path: derivatives of its critical value; "
                        "omit for the critical speeds")
    parser.add_argument("--speeds", required=True, metavar="START:STOP[:N]",
                        help=f"with --param: N speeds (default {DEFAULT_SPEEDS}); without: "
                             "the range searched for critical speeds, START:STOP")
    parser.add_argument("--table", help="comma-separated paths for the ratio table, "
                        "e.g. tire.aligning_stiffness,tire.relaxation_length (needs --param)")
    parser.add_argument("--factors", default="0.8,0.9,1.1,1.2",
                        help="table factors on each parameter (default 0.8,0.9,1.1,1.2)")
    arguments.add_progress(parser)


def _factors(text: str) -> list[float]:
    from lgdyn.io.quantities import parse_number

    factors = [parse_number(item, "--factors") for item in arguments.items(text, "--factors")]
    if not all(f > 0.0 for f in factors):
        raise ParameterError("--factors", f"each factor must be > 0 (got {text!r})")
    return factors


def _block(title: str, elasticities: dict[str, float]) -> list[str]:
    # + 0.0 shows a zero elasticity as +0, not -0.
    return [title, *(f"  {path:32s} {value + 0.0:+.6g}" for path, value in elasticities.items())]


def run(args: argparse.Namespace) -> None:
    from lgdyn.analysis.critical_damping import critical_damping
    from lgdyn.analysis.critical_speed import critical_speeds
    from lgdyn.analysis.sensitivity import (
        critical_damping_derivatives,
        critical_speed_derivatives,
        sensitivity_table,
    )

    if args.table and args.param is None:
        raise ParameterError("--table", "the ratio table is of a critical coefficient: "
                                        "give --param")
    factors = _factors(args.factors)
    config = arguments.load(args)
    model = arguments.batch_model(config, args)
    lines: list[str] = []
    data: dict[str, Any] = {}
    if args.param is None:
        start, stop = arguments.speed_range(args, "give --param for derivatives at N speeds")
        with arguments.progress(args, "critical speeds") as progress:
            crossings = critical_speeds(model, start, stop, progress=progress).crossings
        results = [critical_speed_derivatives(model, c.speed) for c in crossings]
        data["critical_speeds"] = [r.to_dict() for r in results]
        if not results:
            lines.append(f"no critical speed in {start:.6g}..{stop:.6g} m/s")
        for result in results:
            lines += _block(f"critical speed {result.value:.6g} m/s; {ELASTICITY}:",
                            result.elasticities)
    else:
        unit = model.spec(args.param).unit
        speeds = arguments.speed_grid(args, DEFAULT_SPEEDS)
        with arguments.progress(args, "critical damping") as progress:
            points = critical_damping(model, args.param, speeds, progress=progress).points
        found = [p for p in points if p.status == "found" and p.critical_value]
        results = [critical_damping_derivatives(model, args.param, p.speed, p.critical_value)
                   for p in found if p.critical_value is not None]
        data["critical_damping"] = [dict(r.to_dict(), speed=p.speed)
                                    for r, p in zip(results, found, strict=True)]
        for result, point in zip(results, found, strict=True):
            lines += _block(f"at {point.speed:.6g} m/s: {result.quantity} = {result.value:.6g} "
                            f"{unit}; {ELASTICITY}:", result.elasticities)
        for point in points:
            if point not in found:
                lines.append(f"at {point.speed:.6g} m/s: no derivatives, the critical value is "
                             f"{point.status.replace('_', ' ')}")
        if args.table:
            paths = arguments.items(args.table, "--table")
            table = sensitivity_table(model, args.param, speeds, paths, factors)
            data["table"] = {"factors": factors, "speeds": speeds.tolist(),
                             "ratios": {p: table.ratios[i].tolist()
                                        for i, p in enumerate(table.parameters)}}
            for i, path in enumerate(table.parameters):
                lines += [f"{path} times each factor: critical {args.param} over its nominal "
                          "value", f"  {'speed [m/s]':>12} "
                          + " ".join(f"{'x' + format(f, '.6g'):>10}" for f in factors)]
                lines += [f"  {speed:12.6g} " + " ".join(f"{r:10.6g}" for r in
                                                          table.ratios[i, :, j])
                          for j, speed in enumerate(table.speeds)]
    arguments.emit(args, data, "\n".join(lines))


COMMAND = Command("sensitivity", "exact derivatives of critical speeds or critical damping; "
                  f"{FENG_2014}'s Tables 4-5", add_arguments, run)
