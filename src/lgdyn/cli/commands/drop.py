"""``lgdyn drop``: a landing-gear drop test in the CS/FAR 23.725 and 25.473 conditions.

The configuration holds three tables (``docs/drop_test.md``,
``examples/drop_test.toml``; read by :mod:`lgdyn.io.drop_file`):

* ``[drop]``: ``condition`` (``cs25_limit``, ``cs25_takeoff``, ``cs25_reserve``,
  ``cs23_limit`` or ``custom``), ``mass`` (the static weight on the unit over g),
  ``unsprung_mass``, and where the condition does not set them or to override it
  ``sink_speed``, ``lift_ratio``, ``lift_method`` (``force`` or ``effective_mass``),
  ``wing_loading`` (``cs23_limit``), ``gravity``; the run's ``t_end``, ``samples``
  and ``solver``;
* ``[strut]``: the :class:`~lgdyn.components.strut.OleoStrut`'s keys;
* ``[tire]``: ``type`` (a block type on the contact interface with an
  ``outer_radius``: ``vertical_table``) and its keys.

Quantities are SI numbers or strings with units; table keys (``metering_pin_stroke``,
``loads``, ...) are lists of them.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.core.errors import ParameterError

#: Exit status of a drop the solver could not finish.
FAILED_RUN = 1


def add_arguments(parser: argparse.ArgumentParser) -> None:
    arguments.add_output(parser, "--out", arguments.NETCDF,
                         "NetCDF file of the histories and figures of merit")
    arguments.add_output(parser, "--png", arguments.FIGURE,
                         "figure: load-stroke curves, loads, travels and energies")


def _read(args: argparse.Namespace) -> dict[str, Any]:
    """The TOML file with its ``--set`` overrides; a ParameterError for bad text."""
    from lgdyn.io.config import read_toml
    from lgdyn.io.drop_file import check_sections, override

    data = read_toml(args.config)
    for item in args.set or ():
        override(data, item)
    check_sections(data)
    return data


def run(args: argparse.Namespace) -> int:
    from lgdyn.analysis.drop import drop_test
    from lgdyn.io.drop_file import drop_case

    with arguments.outputs(args) as outputs:
        data = _read(args)
        case = drop_case(data)
        condition = case.condition
        try:
            result = drop_test(case.strut, case.tire, condition, **case.run_options)
        except ParameterError as error:
            raise error.within("drop") from None
        title = case.title

        def figure(label: str) -> Any:
            from lgdyn.plotting.drop import drop_test_plot

            return drop_test_plot(result, case_label=label)

        outputs.write_tables_result(args, data, title, "drop", result.to_xarray, figure)
        files = outputs.commit()
    summary = result.to_dict()
    if result.status != "ok":
        text = f"drop {result.status}: {result.message}"
    else:
        text = (f"{condition.clause}: sink {condition.sink_speed:.4g} m/s; peak vertical load "
                f"{result.peak_vertical_load:.6g} N at {result.peak_vertical_load_time:.4g} s, "
                f"load factor {result.load_factor:.4g}; stroke {result.max_stroke:.4g} m of "
                f"{result.stroke_max:.4g} m, tire deflection {result.max_tire_deflection:.4g} m; "
                f"energy absorbed {result.energy_absorbed:.6g} J, efficiency "
                f"{result.efficiency:.4g} (strut {result.strut_efficiency:.4g})"
                + ("; BOTTOMED at " + ", ".join(f"{e.time:.4g} s" for e in result.events
                                                 if e.name == "bottoming")
                   if result.bottomed else ""))
    if files:
        text += "; " + arguments.written(files)
    arguments.emit(args, summary, text)
    if result.status != "ok":
        print(f"\nlgdyn: error: {result.message}", file=sys.stderr)
        return FAILED_RUN
    return 0


COMMAND = Command("drop", "landing-gear drop test (CS/FAR 23.725, 25.473)", add_arguments, run)
