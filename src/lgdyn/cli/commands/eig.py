"""``lgdyn eig``: eigenvalues, frequencies, damping ratios and mode shapes at one speed."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments, operating
from lgdyn.cli.commands import Command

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
    config = operating.settled(config, speed)
    result = eigen_analysis(arguments.model(config), speed)
    data = result.to_dict()
    names = _mode_names(config.model, speed, [mode.eigenvalue for mode in result.modes])
    for entry, name in zip(data["modes"], names, strict=True):
        if name is not None:
            entry["name"] = name
    lines = []
    point = operating.point_at(config, speed)
    if point is not None:
        data["operating_point"] = point.to_dict()
        lines += operating.describe(point, config)
    kind = " (exact roots)" if result.exact else ""
    lines += [f"eigenvalues at {speed:.6g} m/s ({speed / KNOT:.6g} kn){kind}, one of each "
              "conjugate pair, least stable first:", LEGEND,
             f"{'growth rate [1/s]':>18} {'frequency [Hz]':>15} {'damping ratio [-]':>18}"]
    for mode, name in zip(result.modes, names, strict=True):
        lines.append(f"{mode.growth_rate:18.6g} {mode.frequency_hz:15.6g} "
                     f"{mode.damping_ratio:18.6g}" + (f"  {name}" if name else ""))
    if result.root_errors is not None:
        lines.append(f"Newton on the exact characteristic equation; largest relative root "
                     f"error {result.root_errors.max():.1e}")
    status = result.status
    frozen = _frozen_status(config.model, speed, result.state_names)
    if frozen is not None:
        held, frozen_status = frozen
        data["held_states"] = list(held)
        data["frozen_status"] = frozen_status
        lines.append(f"with the held states ({', '.join(held)}) frozen, as the braking loop's "
                     f"analyses take them (they are not steady at the operating point): "
                     + {"stable": "stable: every other root decays",
                        "marginal": "MARGINAL: a root on the axis",
                        "unstable": "UNSTABLE: a root grows"}[frozen_status])
        if frozen_status != "marginal" and status == "marginal":
            lines.append("the full linearisation (next) is marginal only through the held "
                         "states' own roots")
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


def _frozen_status(model: object, speed: float, state_names: tuple[str, ...]
                   ) -> tuple[tuple[str, ...], str] | None:
    """The held states of a model whose speed is a state (the speed, a latch) and the
    verdict on the linearisation with them removed, rows and columns (the loop's, as
    :func:`lgdyn.analysis.loop.braking_linearisation` takes it); ``None`` for other
    models.  A held state is kept at its value at the operating point, which it does not
    share (the decelerating speed) or which has no dynamics there (a latch), so its own
    near-zero root says nothing of the stability of the rest."""
    from lgdyn.system.model import BlockModel

    if not isinstance(model, BlockModel) or not model.speed_is_state:
        return None
    import numpy as np

    from lgdyn.analysis.loop import held_states
    from lgdyn.analysis.spectrum import spectrum_with_tolerance, status
    from lgdyn.system.linear import LinearSystem

    held = tuple(name for name in held_states(model) if name in state_names)
    system = model.linearise(speed)
    if not held or system.constraint_count:
        return None
    kept = [i for i, name in enumerate(system.state_names) if name not in held]
    frozen = LinearSystem(matrix=np.asarray(system.matrix)[np.ix_(kept, kept)],
                          state_names=tuple(system.state_names[i] for i in kept),
                          constraint_count=0, deflation_rate=np.asarray(0.0))
    return held, status(*spectrum_with_tolerance(frozen, every=True))


def _mode_names(model: object, speed: float, eigenvalues: list[complex]) -> list[str | None]:
    """Names of the modes of a braking loop (``gear_walk``, :mod:`lgdyn.analysis.loop`):
    for a general-form model whose speed is a state, with one PID controller block and a
    structure; of a truck gear's modes (:mod:`lgdyn.analysis.bogie`); none otherwise."""
    from lgdyn.system.model import BlockModel

    if not isinstance(model, BlockModel):  # a template gear: no named modes (and no
        return [None] * len(eigenvalues)   # import of the loop's and truck's analyses)
    from lgdyn.analysis.bogie import find_parts
    from lgdyn.analysis.loop import braking_loop_named

    if find_parts(model) is not None:  # a truck gear
        from lgdyn.analysis.bogie import name_modes as name_bogie_modes

        return name_bogie_modes(model, speed, eigenvalues)
    if not braking_loop_named(model):
        return [None] * len(eigenvalues)
    from lgdyn.analysis.loop import name_modes

    return name_modes(model, speed, eigenvalues)


COMMAND = Command("eig", "eigenvalues, frequencies, damping ratios and mode shapes",
                  add_arguments, run)
