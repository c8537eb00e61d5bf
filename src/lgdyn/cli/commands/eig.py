"""``lgdyn eig``: eigenvalues, frequencies, damping ratios and mode shapes at one speed."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command

KNOT = 1852.0 / 3600.0  # m/s


def add_arguments(parser: argparse.ArgumentParser) -> None:
    arguments.add_speed(parser)


def run(args: argparse.Namespace) -> None:
    from lgdyn.analysis.eigen import eigen_analysis

    config = arguments.load(args)
    speed = arguments.speed(args, config)
    result = eigen_analysis(config.model, speed)
    kind = " (exact roots)" if result.exact else ""
    lines = [f"eigenvalues at {speed:g} m/s ({speed / KNOT:.4g} kn){kind}:",
             f"{'growth [1/s]':>14} {'freq [Hz]':>11} {'damping':>9}"]
    for mode in result.modes:
        lines.append(f"{mode.growth_rate:14.6g} {mode.frequency_hz:11.6g} "
                     f"{mode.damping_ratio:9.4f}")
    if result.root_errors is not None:
        lines.append(f"Newton on the exact characteristic equation; largest relative root "
                     f"error {result.root_errors.max():.1e}")
    lines.append("stable" if result.stable else "UNSTABLE")
    arguments.emit(args, result.to_dict(), "\n".join(lines))


COMMAND = Command("eig", "eigenvalues, frequencies, damping ratios and mode shapes",
                  add_arguments, run)
