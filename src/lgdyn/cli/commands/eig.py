"""``lgdyn eig``: eigenvalues, frequencies, damping ratios and mode shapes at one speed."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command

if TYPE_CHECKING:
    from lgdyn.io.config import Config
    from lgdyn.system.equilibrium import OperatingPoint

KNOT = 1852.0 / 3600.0  # m/s


def modal_hz(eigenvalue: complex) -> float:
    """The frequency of a root [Hz]."""
    import math

    return abs(eigenvalue.imag) / (2.0 * math.pi)

LEGEND = ("  growth rate: real part of the eigenvalue s; frequency: |Im s| / (2 pi); "
          "damping ratio: -Re s / |s|")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    arguments.add_speed(parser)


def run(args: argparse.Namespace) -> None:
    from lgdyn.analysis.eigen import eigen_analysis

    config = arguments.load(args)
    speed = arguments.speed(args, config)
    result = eigen_analysis(arguments.model(config), speed)
    data = result.to_dict()
    lines = []
    point = operating_point(config, speed)
    if point is not None:
        data["operating_point"] = point.to_dict()
        lines += operating_point_lines(point, config)
    kind = " (exact roots)" if result.exact else ""
    lines += [f"eigenvalues at {speed:.6g} m/s ({speed / KNOT:.6g} kn){kind}, one of each "
              "conjugate pair, least stable first:", LEGEND,
             f"{'growth rate [1/s]':>18} {'frequency [Hz]':>15} {'damping ratio [-]':>18}"]
    for mode in result.modes:
        lines.append(f"{mode.growth_rate:18.6g} {mode.frequency_hz:15.6g} "
                     f"{mode.damping_ratio:18.6g}")
    if result.root_errors is not None:
        lines.append(f"Newton on the exact characteristic equation; largest relative root "
                     f"error {result.root_errors.max():.1e}")
    status = result.status
    if status == "stable":
        lines.append("stable: every root decays")
    elif status == "marginal":
        lines.append("MARGINAL: no root grows, but these are neutral (on the imaginary axis "
                     "within their tolerance):")
        lines += [f"  {mode.multiplicity} x s = {mode.eigenvalue.real:.6g} "
                  f"{mode.eigenvalue.imag:+.6g}i 1/s ({modal_hz(mode.eigenvalue):.6g} Hz), "
                  f"states {', '.join(mode.states)}" for mode in result.neutral_modes]
    else:
        lines.append("UNSTABLE: a root grows")
    arguments.emit(args, data, "\n".join(lines))


def operating_point(config: Config, speed: float) -> OperatingPoint | None:
    """The operating point the linearisation is about, for a model whose speed is a state."""
    from lgdyn.system.model import BlockModel

    model = config.model
    if not isinstance(model, BlockModel) or not model.speed_is_state:
        return None
    return model.operating_point(speed)


def operating_point_lines(point: OperatingPoint, config: Config) -> list[str]:
    """The operating point as text: states, adjusted parameters, targeted signals, residual."""
    from lgdyn.system.model import BlockModel

    model = config.model
    assert isinstance(model, BlockModel)  # operating_point gave the point
    units = model.state_units
    held = {f"{model.speed_block}.speed", *model.operating.hold}
    diagram = model.diagram()
    lines = [f"operating point (Newton, {point.iterations} iterations, scaled residual "
             f"{point.residual:.1e}): held states kept, the others steady"]
    width = max(len(name) for name in point.state_names)
    for name, value, rate in zip(point.state_names, point.states, point.derivatives,
                                 strict=True):
        note = f"  held (its rate {rate:.6g} [SI])" if name in held else ""
        lines.append(f"  {name:<{width}} {value:14.6g} {units[name]}{note}")
    for path, value in point.parameters.items():
        lines.append(f"  adjusted {path} = {value:.6g} {model.spec(path).unit}")
    for path, value in point.signals.items():
        block, _, signal = path.partition(".")
        lines.append(f"  target {path} = {value:.6g} {diagram.signal(block, signal).unit}")
    return lines


COMMAND = Command("eig", "eigenvalues, frequencies, damping ratios and mode shapes",
                  add_arguments, run)
