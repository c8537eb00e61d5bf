"""``lgdyn runway``: a landing gear rolling over a bump, a hole, a step or a measured profile.

The configuration (``docs/rough_runway.md``, ``examples/rough_runway.toml``):

* ``[runway]``: ``body_mass``, ``axle_mass``, ``speed`` and optionally
  ``deceleration``, ``lift_force``, ``start`` (the axle's position at t = 0),
  ``gravity``, ``fixed_airframe`` (true: the strut's attachment held at its static
  height); the run's ``t_end`` and ``samples``;
* ``[strut]``: the :class:`~lgdyn.components.strut.OleoStrut`'s keys;
* ``[tire]``: the torus tire's keys (``outer_radius``, ``section_width``,
  ``inflation_pressure``, ``gas_volume``, ``polytropic_exponent``,
  ``hysteresis_rate``, ``hysteresis_amplitude``);
* ``[ground]``: the profile, any of ``bump_start``, ``bump_length``,
  ``bump_height`` (a 1-cosine bump; negative: a hole), ``step_position``,
  ``step_height``, and ``profile``, a CSV file of distance and height [m]
  (relative to the configuration's folder);
* ``[study]`` (optional): ``footprint_fractions``, bump lengths as multiples of the
  static footprint length, for the obstacle-length study of the ``[ground]`` bump.

A general-form configuration (``[[block]]`` tables: a braking model with a
``forward_motion`` aircraft, a ``runway_position`` and a ``rough_polytropic`` tire under a
braked tire, ``examples/rough_runway_braking.toml``) is a **braked roll** over its
profile instead (:func:`lgdyn.analysis.runway.braked_roll`): from its braking point at
``--speed`` (default ``[run] speed``) for ``--t-end`` (required), sampled at
``--samples`` instants (default 3001); the profile's loads act on the gear and the
aircraft.  ``--t-end`` and ``--samples`` belong to the braked roll only (the rolling rig
reads ``[runway] t_end`` and ``samples``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.core.errors import ParameterError

#: Exit status of a run the solver could not finish.
FAILED_RUN = 1
SECTIONS = ("title", "runway", "strut", "tire", "ground", "study")
GEAR_KEYS = {"body_mass": "kg", "axle_mass": "kg", "speed": "m/s",
             "deceleration": "m/s**2", "lift_force": "N", "start": "m",
             "gravity": "m/s**2"}
RUN_KEYS = {"t_end": "s", "samples": None}
TIRE_KEYS = ("outer_radius", "section_width", "inflation_pressure", "gas_volume",
             "polytropic_exponent", "hysteresis_rate", "hysteresis_amplitude")
#: Which table a key the analysis refuses belongs to (the rest: ``[runway]``).
SECTION_OF = {"tire": "", "strut": "", "lengths": "study", "bump_height": "ground"}
GROUND_KEYS = ("bump_start", "bump_length", "bump_height", "step_position", "step_height")


#: The braked roll's default number of output instants.
BRAKED_SAMPLES = 3001


def add_arguments(parser: argparse.ArgumentParser) -> None:
    arguments.add_output(parser, "--out", arguments.NETCDF,
                         "NetCDF file of the histories and the length study")
    arguments.add_output(parser, "--png", arguments.FIGURE,
                         "figure: loads, stroke and deflection against distance; the study")
    parser.add_argument("--t-end", help="a braked roll's duration (a general-form "
                                         "configuration), e.g. 0.6 or '0.6 s'")
    parser.add_argument("--samples", help=f"a braked roll's output instants (default "
                                           f"{BRAKED_SAMPLES})")
    arguments.add_speed(parser, "a braked roll's starting speed (default: [run] speed)")


def _read(args: argparse.Namespace) -> dict[str, Any]:
    from lgdyn.io.config import read_toml

    data = read_toml(args.config)
    for item in args.set or ():
        _override(data, item)
    for key in data:
        if key not in SECTIONS:
            raise ParameterError(key, f"unknown table for a runway run; give "
                                      f"{', '.join(SECTIONS)}")
    for section in ("runway", "strut", "tire", "ground"):
        if not isinstance(data.get(section), dict):
            raise ParameterError(section, f"give a [{section}] table")
    return data


def _override(data: dict[str, Any], item: str) -> None:
    """``--set SECTION.KEY=VALUE`` on one of the runway file's tables."""
    from lgdyn.io.drop_file import override

    override(data, item, SECTIONS[1:])


def _quantity(value: Any, unit: str, key: str) -> Any:
    from lgdyn.io.quantities import parse_quantity

    return parse_quantity(value, unit, key)


def _values(table: dict[str, Any], units: dict[str, str], section: str) -> dict[str, Any]:
    out = {}
    for key, value in table.items():
        if key not in units:
            raise ParameterError(f"{section}.{key}", f"unknown key; {section} keys: "
                                                     f"{', '.join(units)}")
        out[key] = _quantity(value, units[key], f"{section}.{key}")
    return out


def _strut(table: dict[str, Any]) -> Any:
    from lgdyn.components.parameters import required_of, specs_of
    from lgdyn.components.strut import OleoStrut

    specs = specs_of(OleoStrut)
    values: dict[str, Any] = {}
    for key, value in table.items():
        path = f"strut.{key}"
        if key in specs:
            values[key] = _quantity(value, specs[key].unit, path)
        elif key in OleoStrut.table_units:
            if not isinstance(value, list):
                raise ParameterError(path, "give a list of values")
            values[key] = tuple(_quantity(v, OleoStrut.table_units[key], f"{path}[{i}]")
                                for i, v in enumerate(value))
        else:
            raise ParameterError(path, f"unknown key; strut keys: "
                                       f"{', '.join([*specs, *OleoStrut.table_units])}")
    for key in required_of(OleoStrut):
        if key not in values:
            raise ParameterError(f"strut.{key}", f"must be given in [{specs[key].unit}]")
    try:
        return OleoStrut(**values)
    except ParameterError as error:
        raise error.within("strut") from None


def _tire(tire_table: dict[str, Any], ground_table: dict[str, Any], folder: Path) -> Any:
    from lgdyn.components.parameters import specs_of
    from lgdyn.components.runway import RoughGroundTire
    from lgdyn.io.profile_csv import read_profile

    specs = specs_of(RoughGroundTire)
    values = _values(tire_table, {k: specs[k].unit for k in TIRE_KEYS}, "tire")
    ground = dict(ground_table)
    profile = ground.pop("profile", None)
    values.update(_values(ground, {k: specs[k].unit for k in GROUND_KEYS}, "ground"))
    if profile is not None:
        if not isinstance(profile, str):
            raise ParameterError("ground.profile", "give the CSV file's name (a string)")
        distance, height = read_profile(folder / profile, "ground.profile")
        values["profile_distance"], values["profile_height"] = distance, height
    for key in ("outer_radius", "section_width", "inflation_pressure", "gas_volume"):
        if key not in values:
            raise ParameterError(f"tire.{key}", f"must be given in [{specs[key].unit}]")
    try:
        return RoughGroundTire(**values)
    except ParameterError as error:
        section = "ground" if error.key in (*GROUND_KEYS, "profile_distance") else "tire"
        raise error.within(section) from None


def _gear(table: dict[str, Any]) -> tuple[Any, dict[str, Any]]:
    from lgdyn.analysis.runway import RunwayGear

    table = dict(table)
    fixed = table.pop("fixed_airframe", False)
    if not isinstance(fixed, bool):
        raise ParameterError("runway.fixed_airframe", f"must be true or false (got {fixed!r})")
    values = _values({k: v for k, v in table.items() if k not in RUN_KEYS}, GEAR_KEYS,
                     "runway")
    values["fixed_airframe"] = fixed
    run = {k: v for k, v in table.items() if k in RUN_KEYS}
    for key in ("body_mass", "axle_mass", "speed"):
        if key not in values:
            raise ParameterError(f"runway.{key}", f"must be given in [{GEAR_KEYS[key]}]")
    if "t_end" not in run:
        raise ParameterError("runway.t_end", "must be given in [s]")
    options: dict[str, Any] = {"t_end": _quantity(run["t_end"], "s", "runway.t_end")}
    if "samples" in run:
        samples = run["samples"]
        if isinstance(samples, bool) or not isinstance(samples, int) \
                or not 2 <= samples <= 100_000:
            raise ParameterError("runway.samples", f"must be a whole number from 2 to 100000 "
                                                   f"(got {samples!r})")
        options["samples"] = samples
    try:
        return RunwayGear(**values), options
    except ParameterError as error:
        raise error.within("runway") from None


def _fractions(table: dict[str, Any]) -> list[float]:
    for key in table:
        if key != "footprint_fractions":
            raise ParameterError(f"study.{key}", "unknown key; study keys: footprint_fractions")
    fractions = table.get("footprint_fractions")
    if not isinstance(fractions, list) or len(fractions) < 2 or not all(
            isinstance(f, int | float) and not isinstance(f, bool) and f > 0
            for f in fractions):
        raise ParameterError("study.footprint_fractions", "give a list of at least two bump "
                                                          "lengths over the footprint "
                                                          "length, each > 0")
    return [float(f) for f in fractions]


def _general_form(args: argparse.Namespace) -> bool:
    """Whether the configuration is a general-form model (``[[block]]`` tables)."""
    from lgdyn.io.config import read_toml

    return "block" in read_toml(args.config)


def _braked_options(args: argparse.Namespace) -> tuple[float, int]:
    """``--t-end`` [s] and ``--samples`` of a braked roll, checked."""
    from lgdyn.io.quantities import parse_option

    if args.t_end is None:
        raise ParameterError("--t-end", "a braked roll needs its duration, e.g. --t-end 0.6")
    t_end = parse_option(args.t_end, "s", "--t-end")
    if not t_end > 0.0:
        raise ParameterError("--t-end", f"must be a duration > 0 s (got {args.t_end!r})")
    samples = BRAKED_SAMPLES
    if args.samples is not None:
        text = str(args.samples).strip()
        if not text.isdigit() or not 2 <= int(text) <= 1_000_000:
            raise ParameterError("--samples", f"must be a whole number from 2 to 1000000 "
                                              f"(got {args.samples!r})")
        samples = int(text)
    return t_end, samples


def _braked(args: argparse.Namespace) -> int:
    """The braked roll of a general-form model over its profile (the module docstring)."""
    from lgdyn.analysis.runway import braked_roll
    from lgdyn.io.config import load_config
    from lgdyn.system.model import BlockModel

    t_end, samples = _braked_options(args)
    with arguments.outputs(args) as outputs:
        config = load_config(args.config, args.set or ())
        if not isinstance(config.model, BlockModel) or not config.model.speed_is_state:
            raise ParameterError("block", "a braked roll needs a general-form model with a "
                                          "forward_motion block (the speed a state)")
        speed = arguments.speed(args, config)
        result = braked_roll(config.model, speed=speed, t_end=t_end, samples=samples)
        outputs.write("--out", arguments.netcdf_writer(result.to_xarray(), config, args))
        if "--png" in outputs:
            from lgdyn.plotting.runway import braked_roll_plot

            outputs.write("--png", arguments.figure_writer(braked_roll_plot(
                result, case_label=arguments.case_label(args, config))))
        files = outputs.commit()
    summary = {**result.to_dict(), "speed": speed, "t_end": t_end, "files": files}
    if result.status != "ok":
        text = f"braked roll {result.status}: {result.message}"
    else:
        text = (f"braked roll from {speed:.6g} m/s over {t_end:.6g} s: peak vertical load "
                f"{result.peak_vertical_load:.6g} N (static {result.static_vertical_load:.6g}"
                f" N) at {result.peak_vertical_distance:.4g} m, least "
                f"{result.least_vertical_load:.6g} N; the profile's drag "
                f"{result.peak_drag_load:.6g} N rearward, {result.peak_forward_load:.6g} N "
                f"forward; {result.steps} solver steps")
    text += "; " + arguments.written(files)
    arguments.emit(args, summary, text)
    if result.status != "ok":
        print(f"\nlgdyn: error: {result.message}", file=sys.stderr)
        return FAILED_RUN
    return 0


def run(args: argparse.Namespace) -> int:
    import numpy as np

    if _general_form(args):
        return _braked(args)
    for option, value in (("--t-end", args.t_end), ("--samples", args.samples),
                          ("--speed", args.speed)):
        if value is not None:
            raise ParameterError(option, "belongs to a braked roll (a general-form "
                                         "configuration); this rolling rig reads [runway]")

    from lgdyn.analysis.runway import RunwayAnalysis, length_study, roll, static_deflection
    from lgdyn.analysis.runway import footprint_length as footprint_of

    with arguments.outputs(args) as outputs:
        data = _read(args)
        gear, options = _gear(data["runway"])
        strut = _strut(data["strut"])
        tire = _tire(data["tire"], data["ground"], Path(args.config).resolve().parent)
        fractions = _fractions(data["study"]) if isinstance(data.get("study"), dict) else None
        if fractions is not None and float(tire.bump_height) == 0.0:
            raise ParameterError("ground.bump_height", "the length study needs a bump: give "
                                                       "bump_height and bump_length")
        try:
            result = roll(strut, tire, gear, **options)
            study = None
            if fractions is not None and result.status == "ok":
                footprint = footprint_of(tire, static_deflection(tire, gear.ground_load))
                study = length_study(strut, tire, gear, footprint * np.array(fractions))
        except ParameterError as error:
            section = SECTION_OF.get(error.key, "runway")
            raise (error.within(section) if section else error) from None
        analysis = RunwayAnalysis(run=result, study=study)
        title = str(data.get("title", ""))

        def figure(label: str) -> Any:
            from lgdyn.plotting.runway import runway_plot

            return runway_plot(analysis, case_label=label)

        outputs.write_tables_result(args, data, title, "runway", analysis.to_xarray, figure)
        files = outputs.commit()
    summary = analysis.to_dict()
    if result.status != "ok":
        text = f"runway {result.status}: {result.message}"
    else:
        text = (f"peak vertical load {result.peak_vertical_load:.6g} N (n_z "
                f"{result.vertical_load_factor:.4g}) at {result.peak_vertical_distance:.4g} m; "
                f"peak drag {result.peak_drag_load:.6g} N, forward {result.peak_forward_load:.6g}"
                f" N (n_x {result.drag_load_factor:.4g}); stroke {result.peak_stroke:.4g} m of "
                f"{result.stroke_max:.4g} m (static {result.static_stroke:.4g} m), tire "
                f"deflection {result.peak_tire_deflection:.4g} m; footprint "
                f"{result.footprint_length:.4g} m"
                + ("; BOTTOMED" if result.bottomed else ""))
        if study is not None:
            text += "; length study: " + ", ".join(
                f"{f:g}x {load:.4g} N" for f, load in zip(
                    fractions or (), study.column("peak_vertical_load"), strict=True))
    if files:
        text += "; " + arguments.written(files)
    arguments.emit(args, summary, text)
    if result.status != "ok":
        print(f"\nlgdyn: error: {result.message}", file=sys.stderr)
        return FAILED_RUN
    return 0


COMMAND = Command("runway", "a gear rolling over a bump, hole, step or measured profile",
                  add_arguments, run)
