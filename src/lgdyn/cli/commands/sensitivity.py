"""``lgdyn sensitivity``: exact derivatives of critical speeds or critical damping."""

from __future__ import annotations

import argparse
from typing import Any

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.io.quantities import parse_range


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--param", help="damper path: derivatives of its critical value; "
                        "omit for the critical speeds")
    parser.add_argument("--speeds", required=True, metavar="START:STOP[:N]",
                        help="START:STOP:N with --param, else START:STOP")
    parser.add_argument("--table", help="comma-separated paths for the ratio table, "
                        "e.g. tire.aligning_stiffness,tire.relaxation_length")
    parser.add_argument("--factors", default="0.8,0.9,1.1,1.2", help="table factors")


def run(args: argparse.Namespace) -> None:
    import numpy as np

    from lgdyn.analysis.critical_damping import critical_damping
    from lgdyn.analysis.critical_speed import critical_speeds
    from lgdyn.analysis.sensitivity import (
        critical_damping_derivatives,
        critical_speed_derivatives,
        sensitivity_table,
    )

    config = arguments.load(args)
    model = config.model
    lines: list[str] = []
    data: dict[str, Any] = {}
    if args.param is None:
        start, stop, _ = parse_range(args.speeds, "m/s", "--speeds", with_count=False)
        crossings = critical_speeds(model, start, stop).crossings
        results = [critical_speed_derivatives(model, c.speed) for c in crossings]
        data["critical_speeds"] = [r.to_dict() for r in results]
        if not results:
            lines.append(f"no critical speed in {start:g}..{stop:g} m/s")
    else:
        start, stop, count = parse_range(args.speeds, "m/s", "--speeds", with_count=True)
        speeds = np.linspace(start, stop, count)
        points = critical_damping(model, args.param, speeds).points
        results = [critical_damping_derivatives(model, args.param, p.speed, p.critical_value)
                   for p in points if p.status == "found" and p.critical_value]
        data["critical_damping"] = [dict(r.to_dict(), speed=p.speed) for r, p in
                                    zip(results, [p for p in points if p.status == "found"
                                                  and p.critical_value], strict=True)]
        if args.table:
            factors = [float(f) for f in args.factors.split(",")]
            table = sensitivity_table(model, args.param, speeds, args.table.split(","),
                                      factors)
            data["table"] = {"factors": factors, "speeds": speeds.tolist(),
                             "ratios": {p: table.ratios[i].tolist()
                                        for i, p in enumerate(table.parameters)}}
            lines.append(table.to_text())
    for result in results:
        lines.append(f"{result.quantity} = {result.value:.6g}: elasticities (% per %)")
        lines += [f"  {path:32s} {value:+.4f}" for path, value in result.elasticities.items()]
    arguments.emit(args, data, "\n".join(lines))


COMMAND = Command("sensitivity", "exact derivatives of critical speeds or critical damping; "
                  "seed 001's Tables 4-5", add_arguments, run)
