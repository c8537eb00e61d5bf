"""Argument types shared by the commands: configuration, speed, ranges, quantities, output.

Every reader here turns text into SI floats once and raises a
:class:`~lgdyn.core.errors.ParameterError` naming the option on bad input.
This module imports no analysis, so that every command module can import it
at start-up cheaply.
"""

from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING, Any

from lgdyn.core.errors import ParameterError
from lgdyn.io.quantities import parse_option, parse_range

if TYPE_CHECKING:
    from lgdyn.analysis.sweep import Sweep
    from lgdyn.io.config import Config


def add_config_arguments(parser: argparse.ArgumentParser) -> None:
    """The configuration file, ``--set`` overrides and ``--json``."""
    parser.add_argument("config", help="TOML configuration file")
    parser.add_argument("--set", action="append", metavar="PATH=VALUE",
                        help="override a key, e.g. --set 'gear.caster=12 cm'")
    parser.add_argument("--json", action="store_true", help="print one JSON object in SI")


def load(args: argparse.Namespace) -> Config:
    """The configuration named on the command line, with its ``--set`` overrides."""
    from lgdyn.io.config import load_config

    return load_config(args.config, args.set or ())


def add_speed(parser: argparse.ArgumentParser,
              help_text: str = "speed, e.g. 80 or '155 kn' (default: [run] speed)") -> None:
    """``--speed``: one speed, a bare number in m/s or a quantity."""
    parser.add_argument("--speed", help=help_text)


def speed(args: argparse.Namespace, config: Config) -> float:
    """``--speed`` in m/s, else the configuration's ``[run] speed``."""
    from lgdyn.system import SPEED

    if args.speed is not None:
        value = parse_option(args.speed, "m/s", "--speed")
        try:
            return float(SPEED.require(value))
        except ParameterError as error:
            raise ParameterError("--speed", error.problem) from None
    if config.speed is None:
        raise ParameterError("speed", "give --speed or set [run] speed in the configuration")
    return config.speed


def emit(args: argparse.Namespace, data: dict[str, Any], text: str) -> None:
    """Print ``data`` as one JSON object with ``--json``, else ``text``."""
    print(json.dumps(data) if args.json else text)


def sweep(text: str, config: Config, option: str) -> Sweep:
    """A ``PATH=START:STOP:N`` axis of a parameter (or ``speed``)."""
    from lgdyn.analysis.sweep import Sweep

    path, sep, bounds = text.partition("=")
    if not sep:
        raise ParameterError(option, f"expected PATH=START:STOP:N (got {text!r})")
    path = path.strip()
    spec = config.model.spec(path)
    start, stop, count = parse_range(bounds, spec.unit, path, with_count=True)
    return Sweep.linspace(path, start, stop, count)


def add_initial(parser: argparse.ArgumentParser, help_text: str) -> None:
    """``--initial STATE=VALUE``, repeatable."""
    parser.add_argument("--initial", action="append", metavar="STATE=VALUE", help=help_text)


def initial_state(args: argparse.Namespace, config: Config) -> dict[str, float]:
    """The ``--initial STATE=VALUE`` items, each in its state's SI unit."""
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


def angles(text: str, option: str) -> list[float]:
    """A comma-separated list of angles (bare numbers in rad), in rad."""
    return [parse_option(part, "rad", option) for part in text.split(",") if part.strip()]


def theory_names(text: str) -> tuple[str, ...]:
    """``all`` or a comma-separated list of tire theories."""
    from lgdyn.analysis.compare import THEORIES

    return THEORIES if text == "all" else tuple(text.split(","))
