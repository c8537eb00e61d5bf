"""``lgdyn``: shimmy stability from a TOML file.

Every number printed with ``--json`` is in SI (m, s, rad; frequencies in Hz).
Bad input ends with a one-line message naming the key and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from lgdyn._version import __version__
from lgdyn.analysis import (
    Sweep,
    criterion_study,
    critical_damping,
    critical_damping_derivatives,
    critical_speed_derivatives,
    critical_speeds,
    eigen_analysis,
    root_locus,
    sensitivity_table,
    stability_map,
)
from lgdyn.analysis.compare import THEORIES, compare_theories, theory_tires
from lgdyn.analysis.criterion_study import force_amplitude_study
from lgdyn.analysis.decay import critical_damping_decay
from lgdyn.analysis.delay import delay_study
from lgdyn.analysis.frequency_response import compare_yaw_response
from lgdyn.analysis.model_check import model_check
from lgdyn.analysis.studies import kinematic_shimmy, string_parameters, wheel_without_caster
from lgdyn.cli.progress import progress_bar
from lgdyn.components.tires.data import FROM_DATA, TireData, tire_parameters
from lgdyn.core.errors import ParameterError
from lgdyn.core.modal import decay_criterion_damping_ratio
from lgdyn.io import Config, load_config, parse_option, parse_range, save_dataset
from lgdyn.io.nomenclature import nomenclature_markdown
from lgdyn.plotting import (
    criterion_study_plot,
    critical_damping_plot,
    critical_speeds_plot,
    delay_study_plot,
    force_amplitude_plot,
    root_locus_plot,
    save_figure,
    stability_map_plot,
    theory_comparison_plot,
    theory_maps_plot,
    time_history_plot,
    vertical_force_plot,
    yaw_response_plot,
)
from lgdyn.simulation import Barrier, simulate
from lgdyn.system import SPEED

USAGE_ERROR = 2


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(USAGE_ERROR, f"{self.prog}: error: {message}\n")


def _config(args: argparse.Namespace) -> Config:
    return load_config(args.config, args.set or ())


def _speed(args: argparse.Namespace, config: Config) -> float:
    if args.speed is not None:
        speed = parse_option(args.speed, "m/s", "--speed")
        try:
            return float(SPEED.require(speed))
        except ParameterError as error:
            raise ParameterError("--speed", error.problem) from None
    if config.speed is None:
        raise ParameterError("speed", "give --speed or set [run] speed in the configuration")
    return config.speed


def _emit(args: argparse.Namespace, data: dict[str, Any], text: str) -> None:
    print(json.dumps(data) if args.json else text)


def _cmd_eig(args: argparse.Namespace) -> None:
    config = _config(args)
    speed = _speed(args, config)
    result = eigen_analysis(config.model, speed)
    kind = " (exact roots)" if result.exact else ""
    lines = [f"eigenvalues at {speed:g} m/s ({speed / (1852 / 3600):.4g} kn){kind}:",
             f"{'growth [1/s]':>14} {'freq [Hz]':>11} {'damping':>9}"]
    for mode in result.modes:
        lines.append(f"{mode.growth_rate:14.6g} {mode.frequency_hz:11.6g} "
                     f"{mode.damping_ratio:9.4f}")
    if result.root_errors is not None:
        lines.append(f"Newton on the exact characteristic equation; largest relative root "
                     f"error {result.root_errors.max():.1e}")
    lines.append("stable" if result.stable else "UNSTABLE")
    _emit(args, result.to_dict(), "\n".join(lines))


def _cmd_critical_speed(args: argparse.Namespace) -> None:
    config = _config(args)
    start, stop, _ = parse_range(args.speeds, "m/s", "--speeds", with_count=False)
    with progress_bar("critical speeds", not args.json) as progress:
        result = critical_speeds(config.model, start, stop, samples=args.samples,
                                 progress=progress)
    if args.png:
        save_figure(critical_speeds_plot(result), args.png)
    lines = [f"critical speeds in {start:g}..{stop:g} m/s "
             f"({result.eigen_solves} eigen-solves):"]
    lines += [f"  {c.speed:.9g} m/s  {c.frequency_hz:.6g} Hz  {c.direction}"
              for c in result.crossings] or ["  none: the gear is "
                                             + ("stable" if result.stable_at_start
                                                else "unstable") + " throughout"]
    _emit(args, result.to_dict(), "\n".join(lines))


def _sweep(text: str, config: Config, option: str) -> Sweep:
    path, sep, rng = text.partition("=")
    if not sep:
        raise ParameterError(option, f"expected PATH=START:STOP:N (got {text!r})")
    path = path.strip()
    spec = config.model.spec(path)
    start, stop, count = parse_range(rng, spec.unit, path, with_count=True)
    return Sweep.linspace(path, start, stop, count)


def _cmd_map(args: argparse.Namespace) -> None:
    config = _config(args)
    x, y = _sweep(args.x, config, "--x"), _sweep(args.y, config, "--y")
    speed = None if (x.is_speed or y.is_speed) else _speed(args, config)
    with progress_bar("stability map", not args.json) as progress:
        result = stability_map(config.model, x, y, speed=speed, progress=progress)
    written = []
    if args.out:
        written.append(save_dataset(result.to_xarray(), args.out,
                                    {"config": config.as_json(), "title": config.title}))
    if args.png:
        written.append(save_figure(stability_map_plot(result, variable=args.variable), args.png))
    data: dict[str, Any] = {
        "x": x.path, "y": y.path, "points": int(x.values.size * y.values.size),
        "unstable_fraction": result.unstable_fraction,
        "max_growth_rate": float(result.max_growth_rate.max()),
        "min_damping_ratio": float(result.min_damping_ratio.min()),
    }
    files = [str(p) for p in written]
    data["files"] = files
    text = (f"map {x.path} x {y.path}: {data['points']} points, "
            f"{100 * result.unstable_fraction:.1f} % unstable; wrote "
            + (", ".join(files) or "nothing (give --out or --png)"))
    _emit(args, data, text)


def _target(args: argparse.Namespace) -> float:
    if args.damping_ratio is not None:
        return float(args.damping_ratio)
    try:
        return decay_criterion_damping_ratio(args.periods, args.amplitude_ratio)
    except ValueError as error:
        raise ParameterError("--periods/--amplitude-ratio", str(error)) from None


def _initial(args: argparse.Namespace, config: Config) -> dict[str, float]:
    units = config.model.state_units
    values: dict[str, float] = {}
    for item in args.initial or ():
        name, sep, raw = item.partition("=")
        name = name.strip()
        if not sep:
            raise ParameterError("--initial", f"expected STATE=VALUE (got {item!r})")
        if name not in units:
            raise ParameterError(name, f"no such state; states: {', '.join(units)}")
        values[name] = parse_option(raw, units[name], name)
    return values


def _cmd_critical_damping(args: argparse.Namespace) -> None:
    config = _config(args)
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
                config.model, args.param, speeds, initial=_initial(args, config) or None,
                periods=int(args.periods), amplitude_ratio=args.amplitude_ratio, t_end=t_end,
                criterion=args.criterion.replace("-", "_"), upper_limit=upper,
                progress=progress)
        else:
            result = critical_damping(config.model, args.param, speeds,
                                      target_damping_ratio=_target(args), upper_limit=upper,
                                      progress=progress)
    if args.out:
        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    if args.png:
        save_figure(critical_damping_plot(result), args.png)
    lines = [f"critical {args.param} [{spec.unit}] for damping ratio "
             f"{result.target_damping_ratio:.5f}:"]
    for p in result.points:
        value = "unreachable" if p.critical_value is None else f"{p.critical_value:.6g}"
        lines.append(f"  {p.speed:10.4g} m/s  {value}")
    _emit(args, result.to_dict(), "\n".join(lines))


def _cmd_simulate(args: argparse.Namespace) -> None:
    config = _config(args)
    speed = _speed(args, config)
    t_end = parse_option(args.t_end, "s", "--t-end")
    barrier = None
    if args.barrier is not None:
        barrier = Barrier(height_coefficient=parse_option(args.barrier, "1", "--barrier"),
                          start=parse_option(args.barrier_start, "m", "--barrier-start"))
    initial = _initial(args, config)
    if not initial and barrier is None:
        initial = {"gear.yaw": float(np.deg2rad(3.0))}
    result = simulate(config.model, speed, t_end, initial, samples=args.samples,
                      barrier=barrier)
    if args.out:
        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    if args.png:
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
    _emit(args, data, text)


def _angles(text: str, option: str) -> list[float]:
    return [parse_option(part, "rad", option) for part in text.split(",") if part.strip()]


def _cmd_criterion_study(args: argparse.Namespace) -> None:
    config = _config(args)
    start, stop, count = parse_range(args.speeds, "m/s", "--speeds", with_count=True)
    amplitudes = _angles(args.amplitudes, "--amplitudes")
    clearances = _angles(args.clearances, "--clearances") if args.clearances else [0.0]
    with progress_bar("criterion study", not args.json) as progress:
        result = criterion_study(config.model, args.param, np.linspace(start, stop, count),
                                 amplitudes, clearances=clearances,
                                 criterion=args.criterion.replace("-", "_"), progress=progress)
    if args.out:
        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    if args.png:
        save_figure(criterion_study_plot(result), args.png)
    values = result.values
    data = {"param": result.parameter, "criterion": result.criterion,
            "speeds": result.speeds.tolist(), "initial_amplitudes": result.amplitudes.tolist(),
            "clearances": result.clearances.tolist(),
            "critical_values": [[[None if np.isnan(v) else float(v) for v in row]
                                 for row in plane] for plane in values]}
    _emit(args, data, f"criterion study: {values.size} critical values; wrote "
          + (", ".join(str(p) for p in (args.out, args.png) if p) or "nothing"))


def _cmd_force_amplitude(args: argparse.Namespace) -> None:
    config = _config(args)
    start, stop, count = parse_range(args.speeds, "m/s", "--speeds", with_count=True)
    amplitudes = _angles(args.stable_amplitudes, "--stable-amplitudes")
    clearances = _angles(args.clearances, "--clearances") if args.clearances else [0.0]
    initial = _angles(args.initial, "--initial")[0]
    with progress_bar("force amplitudes", not args.json) as progress:
        barrier = None if args.barrier is None else Barrier(
            height_coefficient=parse_option(args.barrier, "1", "--barrier"))
        result = force_amplitude_study(config.model, args.param, np.linspace(start, stop, count),
                                       amplitudes, clearances=clearances,
                                       initial_amplitude=initial, barrier=barrier,
                                       progress=progress)
    if args.out:
        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    if args.png:
        save_figure(force_amplitude_plot(result), args.png)
    if args.vertical_png:
        if result.vertical_force_max is None:
            raise ParameterError("--vertical-png", "vertical forces need --barrier")
        save_figure(vertical_force_plot(result), args.vertical_png)
    lines = [f"stable side-force amplitude [N] (rows: clearance, stable torsion amplitude; "
             f"columns: {', '.join(f'{v:g}' for v in result.speeds)} m/s)"]
    for j, clearance in enumerate(result.clearances):
        for i, amplitude in enumerate(result.stable_amplitudes):
            cells = " ".join("      -" if np.isnan(v) else f"{v:7.1f}"
                             for v in result.side_force_amplitude[j, i])
            lines.append(f"  {np.degrees(clearance):5.2f} deg {np.degrees(amplitude):5.2f} deg "
                         f"{cells}")
    _emit(args, result.to_dict(), "\n".join(lines))


def _cmd_sensitivity(args: argparse.Namespace) -> None:
    config = _config(args)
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
    _emit(args, data, "\n".join(lines))


def _cmd_check(args: argparse.Namespace) -> None:
    config = _config(args)
    if not config.checks:
        raise ParameterError("check", "the configuration has no [[check]] tables")
    result = model_check(config.model, config.checks)
    _emit(args, result.to_dict(), result.to_text())


def _cmd_delay_study(args: argparse.Namespace) -> None:
    config = _config(args)
    speed = _speed(args, config)
    start, stop, _ = parse_range(args.orders, "1", "--orders", with_count=False)
    result = delay_study(config.model, speed, range(int(start), int(stop) + 1))
    if args.png:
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
    _emit(args, data, "\n".join(lines))


def _cmd_compare(args: argparse.Namespace) -> None:
    config = _config(args)
    c_b, length, h = string_parameters(config.model)
    start, stop, _ = parse_range(args.speeds, "m/s", "--speeds", with_count=False)
    names = THEORIES if args.theories == "all" else tuple(args.theories.split(","))
    result = compare_theories(config.model.gear, c_b, length, h, start, stop, names)
    if args.png:
        save_figure(theory_comparison_plot(result), args.png)
    if args.out:
        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    data = result.to_dict()
    if args.yaw_response:
        speed = _speed(args, config)
        tires = theory_tires(c_b, length, h, names)
        response = compare_yaw_response(tires, speed, length, np.geomspace(0.01, 10.0, 80))
        save_figure(yaw_response_plot(response), args.yaw_response)
    lines = [f"{'theory':18s} {'critical speeds [m/s] (frequency Hz, +/- direction)':52s} "
             f"{'min zeta':>8s}"]
    for entry in data["theories"]:
        crossings = ", ".join(
            f"{c['speed']:.4g} ({c['frequency_hz']:.3g}, "
            f"{'+' if c['direction'] == 'destabilising' else '-'})" for c in entry["crossings"])
        if not crossings:
            crossings = "none, " + ("stable" if entry["stable_at_start"] else "unstable") \
                + " throughout"
        lines.append(f"{entry['name']:18s} {crossings:52s} {entry['min_damping_ratio']:8.4f}")
    _emit(args, data, "\n".join(lines))


def _cmd_study(args: argparse.Namespace) -> None:
    config = _config(args)
    names = THEORIES if args.theories == "all" else tuple(args.theories.split(","))
    study = args.kind.replace("-", "_")
    defaults = {"kinematic": ("-1:2:31", "0.01:10:31"), "zero_caster": ("0.05:3:40",
                                                                         "0.05:5:40")}[study]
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
        save_figure(theory_maps_plot(result), args.png)
    if args.out:
        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    data = result.to_dict()
    x_name, y_name = result.axes
    lines = [f"{study} study over {x_name} x {y_name}; share of the grid each theory calls "
             "stable:"]
    lines += [f"  {entry['name']:18s} {100 * entry['stable_fraction']:5.1f} %"
              for entry in data["theories"]]
    lines.append(f"all theories agree on {100 * data['unanimous_fraction']:.1f} % of the grid")
    _emit(args, data, "\n".join(lines))


def _cmd_tire_data(args: argparse.Namespace) -> None:
    config = _config(args)
    section = config.si.get("tire_data")
    if section is None:
        raise ParameterError("tire_data", "this configuration has no [tire_data] section")
    given = TireData(**{k: v for k, v in section.items()
                        if k != "estimated" and k not in section["estimated"]})
    models: dict[str, Any] = {}
    for kind in FROM_DATA:
        try:
            models[kind] = tire_parameters(given, kind)
        except ParameterError as error:
            models[kind] = {"unavailable": str(error)}
    data = {"tire_data": section, "models": models}
    specs = TireData.parameter_specs()
    lines = ["seed 000 tire data (SI; * estimated):"]
    for name, value in section.items():
        if name != "estimated":
            mark = "*" if name in section["estimated"] else " "
            lines.append(f" {mark} {name:22s} {value:12.6g} {specs[name].unit}")
    lines += [f"   * {name}: {source}" for name, source in section["estimated"].items()]
    lines.append("parameters each model reads:")
    for kind, values in models.items():
        text = values.get("unavailable") or ", ".join(f"{k}={v:.6g}" for k, v in values.items())
        lines.append(f"  {kind:11s} {text}")
    _emit(args, data, "\n".join(lines))


def _cmd_root_locus(args: argparse.Namespace) -> None:
    config = _config(args)
    start, stop, count = parse_range(args.speeds, "m/s", "--speeds", with_count=True)
    result = root_locus(config.model, np.linspace(start, stop, count))
    if args.out:
        save_dataset(result.to_xarray(), args.out, {"config": config.as_json()})
    if args.png:
        save_figure(root_locus_plot(result), args.png)
    data = {"speeds": result.speeds.tolist(),
            "eigenvalues": [[[s.real, s.imag] for s in row] for row in result.eigenvalues]}
    _emit(args, data, f"root locus at {count} speeds; wrote "
          + (", ".join(str(p) for p in (args.out, args.png) if p) or "nothing"))


def _cmd_nomenclature(args: argparse.Namespace) -> None:
    print(nomenclature_markdown(), end="")


def _cmd_demo(args: argparse.Namespace) -> None:
    from lgdyn.cli.demo import run_demo

    run_demo(Path(args.out))


def build_parser() -> argparse.ArgumentParser:
    """The ``lgdyn`` argument parser."""
    parser = _Parser(prog="lgdyn", description=__doc__,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"lgdyn {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def command(name: str, help_text: str, with_config: bool = True) -> argparse.ArgumentParser:
        sub = commands.add_parser(name, help=help_text, description=help_text)
        if with_config:
            sub.add_argument("config", help="TOML configuration file")
            sub.add_argument("--set", action="append", metavar="PATH=VALUE",
                             help="override a key, e.g. --set 'gear.caster=12 cm'")
            sub.add_argument("--json", action="store_true", help="print one JSON object in SI")
        return sub

    eig = command("eig", "eigenvalues, frequencies, damping ratios and mode shapes")
    eig.add_argument("--speed", help="speed, e.g. 80 or '155 kn' (default: [run] speed)")
    eig.set_defaults(run=_cmd_eig)

    crit = command("critical-speed", "every speed where a root crosses the imaginary axis")
    crit.add_argument("--speeds", required=True, metavar="START:STOP")
    crit.add_argument("--samples", type=int, default=41, help="scan points (default 41)")
    crit.add_argument("--png", help="figure of growth rate against speed")
    crit.set_defaults(run=_cmd_critical_speed)

    smap = command("map", "stability map over two parameters")
    smap.add_argument("--x", required=True, metavar="PATH=START:STOP:N")
    smap.add_argument("--y", required=True, metavar="PATH=START:STOP:N")
    smap.add_argument("--speed", help="speed when neither axis is the speed")
    smap.add_argument("--out", help="NetCDF file")
    smap.add_argument("--png", help="PNG figure")
    smap.add_argument("--variable", default="min_damping_ratio",
                      choices=["min_damping_ratio", "max_growth_rate",
                               "least_damped_frequency_hz"], help="what the figure colours")
    smap.set_defaults(run=_cmd_map)

    damp = command("critical-damping", "critical damper coefficient against speed")
    damp.add_argument("--param", required=True, help="e.g. gear.torsional_damping")
    damp.add_argument("--speeds", required=True, metavar="START:STOP:N")
    damp.add_argument("--method", choices=["eigen", "decay"], default="eigen",
                      help="eigen: least-damped mode reaches the target damping ratio; "
                      "decay: seed 001's criterion on simulated responses")
    damp.add_argument("--initial", action="append", metavar="STATE=VALUE",
                      help="decay: initial excitation (default gear.yaw=3deg)")
    damp.add_argument("--t-end", help="decay: duration of each run (default from the modes)")
    damp.add_argument("--criterion", choices=["decay", "quasi-stable"], default="decay",
                      help="decay: amplitude after --periods; quasi-stable: mean of the "
                      "8th-10th amplitudes (seed 001, section 3.2)")
    damp.add_argument("--periods", type=float, default=3.0,
                      help="decay criterion: periods (default 3, seed 001)")
    damp.add_argument("--amplitude-ratio", type=float, default=0.25,
                      help="decay criterion: amplitude ratio after those periods (default 0.25)")
    damp.add_argument("--damping-ratio", type=float, help="target damping ratio, overrides both")
    damp.add_argument("--upper", help="largest coefficient searched (default 1e9 SI)")
    damp.add_argument("--out", help="NetCDF file")
    damp.add_argument("--png", help="PNG figure")
    damp.set_defaults(run=_cmd_critical_damping)

    sim = command("simulate", "time history from an initial state")
    sim.add_argument("--t-end", required=True, help="duration, e.g. 0.5 or '500 ms'")
    sim.add_argument("--initial", action="append", metavar="STATE=VALUE",
                     help="initial state, e.g. 'gear.yaw=3 deg' (default gear.yaw=3deg)")
    sim.add_argument("--speed", help="speed (default: [run] speed)")
    sim.add_argument("--samples", type=int, default=4001, help="output points (default 4001)")
    sim.add_argument("--out", help="NetCDF file of the time history")
    sim.add_argument("--png", help="PNG figure of gear.yaw")
    sim.add_argument("--barrier", metavar="K", help="seed 001's cosine barrier (eq 11) under "
                     "the left tire of a dual-wheel gear, height coefficient k (crest 50 k mm)")
    sim.add_argument("--barrier-start", default="1 m",
                     help="distance run when the left wheel reaches it (default 1 m)")
    sim.set_defaults(run=_cmd_simulate)

    study = command("criterion-study", "critical coefficient against speed for several "
                    "initial amplitudes and clearances (seed 001 Figs 11, 12, 16)")
    study.add_argument("--param", required=True, help="e.g. gear.squared_damping")
    study.add_argument("--speeds", required=True, metavar="START:STOP:N")
    study.add_argument("--amplitudes", required=True, help="e.g. '2 deg,4 deg,6 deg'")
    study.add_argument("--clearances", help="e.g. '0,0.2 deg,0.5 deg' (default none)")
    study.add_argument("--criterion", choices=["decay", "quasi-stable"], default="decay")
    study.add_argument("--out", help="NetCDF file")
    study.add_argument("--png", help="PNG figure")
    study.set_defaults(run=_cmd_criterion_study)

    force = command("force-amplitude", "side-force amplitude of the quasi-stable oscillation "
                    "at given torsion amplitudes (seed 001 Figs 17-18)")
    force.add_argument("--param", required=True, help="damper path, e.g. gear.squared_damping")
    force.add_argument("--speeds", required=True, metavar="START:STOP:N")
    force.add_argument("--stable-amplitudes", required=True,
                       help="quasi-stable torsion amplitudes, e.g. '0.43 deg,0.8 deg'")
    force.add_argument("--clearances", help="e.g. '0,0.4 deg' (default none)")
    force.add_argument("--initial", default="3 deg", help="initial yaw (default 3 deg)")
    force.add_argument("--barrier", metavar="K", help="excite by seed 001's barrier instead "
                       "(dual-wheel gears; height coefficient k)")
    force.add_argument("--vertical-png", help="PNG figure of the vertical-force extremes")
    force.add_argument("--out", help="NetCDF file")
    force.add_argument("--png", help="PNG figure")
    force.set_defaults(run=_cmd_force_amplitude)

    sens = command("sensitivity", "exact derivatives of critical speeds or critical damping; "
                   "seed 001's Tables 4-5")
    sens.add_argument("--param", help="damper path: derivatives of its critical value; "
                      "omit for the critical speeds")
    sens.add_argument("--speeds", required=True,
                      metavar="START:STOP[:N]", help="START:STOP:N with --param, else START:STOP")
    sens.add_argument("--table", help="comma-separated paths for the ratio table, "
                      "e.g. tire.aligning_stiffness,tire.relaxation_length")
    sens.add_argument("--factors", default="0.8,0.9,1.1,1.2", help="table factors")
    sens.set_defaults(run=_cmd_sensitivity)

    check = command("check", "static and modal model checks against ground tests "
                    "([[check]] tables; seed 001 Tables 1-2)")
    check.set_defaults(run=_cmd_check)

    delay = command("delay-study", "the von Schlippe delay: truncated series against Pade "
                    "and the exact roots (the jumping phenomenon)")
    delay.add_argument("--orders", default="1:8", metavar="FIRST:LAST")
    delay.add_argument("--speed", help="speed (default: [run] speed)")
    delay.add_argument("--png", help="PNG figure")
    delay.set_defaults(run=_cmd_delay_study)

    compare = command("compare", "every tire theory on the same gear, from the string "
                      "parameters (Sperling's synoptic table)")
    compare.add_argument("--theories", default="all", help="'all' or comma-separated names")
    compare.add_argument("--speeds", required=True, metavar="START:STOP")
    compare.add_argument("--png", help="PNG figure")
    compare.add_argument("--out", help="NetCDF file")
    compare.add_argument("--yaw-response", metavar="PNG",
                         help="figure of each theory's response to harmonic yaw")
    compare.add_argument("--speed", help="speed of the yaw response (default: [run] speed)")
    compare.set_defaults(run=_cmd_compare)

    study = command("study", "Sperling's computational studies for every theory: kinematic "
                    "shimmy, the wheel without caster (seed 003, chapter 4)")
    study.add_argument("--kind", required=True, choices=("kinematic", "zero-caster"))
    study.add_argument("--theories", default="all", help="'all' or comma-separated names")
    study.add_argument("--x", metavar="START:STOP:N",
                       help="caster a_R/L (kinematic) or Omega (zero-caster)")
    study.add_argument("--y", metavar="START:STOP:N",
                       help="stiffness c_gamma/(c_y L^2) (kinematic, log-spaced) or "
                            "V/(omega_y L) (zero-caster)")
    study.add_argument("--png", help="PNG figure")
    study.add_argument("--out", help="NetCDF file")
    study.set_defaults(run=_cmd_study)

    tire_data = command("tire-data", "seed 000's tire parameter list with its estimates, and "
                        "the parameters each tire model reads from it")
    tire_data.set_defaults(run=_cmd_tire_data)

    locus = command("root-locus", "eigenvalues against speed")
    locus.add_argument("--speeds", required=True, metavar="START:STOP:N")
    locus.add_argument("--out", help="NetCDF file")
    locus.add_argument("--png", help="PNG figure")
    locus.set_defaults(run=_cmd_root_locus)

    names = command("nomenclature", "every parameter with unit and meaning (Markdown)",
                    with_config=False)
    names.set_defaults(run=_cmd_nomenclature)

    demo = command("demo", "run the bundled nose-gear study", with_config=False)
    demo.add_argument("--out", default="lgdyn-demo", help="output folder (default lgdyn-demo)")
    demo.set_defaults(run=_cmd_demo)
    return parser


def _warning_line(message: Warning | str, category: type[Warning], filename: str,
                  lineno: int, line: str | None = None) -> str:
    return f"lgdyn: warning: {message}\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``lgdyn`` console script."""
    warnings.formatwarning = _warning_line  # one line per warning, no source echo
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        args.run(args)
    except ParameterError as error:
        print(f"lgdyn: error: {error}", file=sys.stderr)
        return USAGE_ERROR
    except KeyboardInterrupt:
        print("lgdyn: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader (e.g. `| head`) stopped early: not an error of ours
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
