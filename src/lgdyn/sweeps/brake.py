"""The ``brake`` analysis of a sweep: seed 004's landing and stop (``lgdyn brake``), or its
braking point's linear gear-walk root, at each point.

``options.method`` picks what a point computes:

* ``"run"`` (the default): :func:`lgdyn.analysis.braking.braking_run` from touchdown at
  ``options.speed`` to ``options.t_end`` (4 s), the compiled Radau IIA of ``lgdyn brake``,
  with seed 004's disturbance at 2.5 s where the model has none, as ``lgdyn brake`` adds
  it (:func:`~lgdyn.analysis.braking.with_disturbance`);
  its gear walk (growth rate, frequency, peak-to-peak swing, verdict), the mean
  deceleration, the stopping distance, the slip.  ``stability`` is the run's verdict:
  stable where the walk decays with a damping ratio above 1 %, unstable where it does not
  or the run diverged, ``undetermined`` where the turning points resolve no oscillation.
* ``"linear"``: the braking point at ``options.speed`` (Newton, continued in speed from
  the configuration's guess) and its frozen-speed loop's roots
  (:func:`lgdyn.analysis.loop.gear_walk_over_speed`, the roots ``lgdyn eig`` names
  ``gear_walk``): the gear-walk root's growth rate, frequency and damping ratio, and the
  least stable root.  ``stability`` is the gear-walk root's side of the imaginary axis
  (``marginal`` within ``1e-9 |s|`` of it), ``undetermined`` where no oscillatory root
  involves the controller.  No time run: a Monte Carlo of the probability of gear walk
  costs a linearisation a point (a few seconds), not a compiled run.

The roles (aircraft, anti-skid, brake, tire, wheel, axle, walk state) are found once on
the configuration, by the rule of ``lgdyn brake``, or named in ``options.roles`` (the keys
of ``lgdyn brake``'s ``[brake_study]`` table); every point uses the same blocks.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.io.quantities import parse_option
from lgdyn.sweeps.records import (
    FAILED,
    RUN_CODES,
    STABILITY_FLAGS,
    Field,
    Prepared,
    SweepAnalysis,
    check_options,
    empty_records,
    failed_field,
    model_and_speed,
    option_text,
    point_values,
    speed_option,
)
from lgdyn.sweeps.spec import Design
from lgdyn.sweeps.target import Target

#: ``stability`` of a brake point: the gear walk's verdict (``undetermined``: not resolved).
UNDETERMINED = 3
BRAKE_STABILITY = {**STABILITY_FLAGS, "undetermined": UNDETERMINED}
#: A gear-walk root within this fraction of ``|s|`` of the imaginary axis is marginal.
NEUTRAL = 1e-9
METHODS = ("run", "linear")
#: Standard gravity [m/s^2]: the run's decelerations are reported in g.
GRAVITY = 9.80665


def _stability_field(meaning: str) -> Field:
    return Field("stability", "1", meaning, dtype="int8", flags=BRAKE_STABILITY)


def _run_fields() -> tuple[Field, ...]:
    return (
        failed_field(),
        _stability_field("gear-walk verdict of the run: stable where the walk after the "
                         "disturbance decays with a damping ratio above 1 %"),
        Field("run_status", "1", "the solver's outcome of the run", dtype="int8",
              flags=RUN_CODES),
        Field("gear_walk_growth_rate", "1/s", "growth rate of the gear walk after the "
              "disturbance (its band-limited turning points)"),
        Field("gear_walk_frequency", "Hz", "frequency of the gear walk"),
        Field("gear_walk_peak_to_peak", "m", "largest peak-to-peak swing of the gear-walk "
              "coordinate after the disturbance"),
        Field("peak_axle_acceleration", "m/s**2", "largest fore-aft axle acceleration "
              "after the disturbance"),
        Field("mean_deceleration", "m/s**2", "mean deceleration from the brake onset to "
              "the run's end"),
        Field("stopping_distance", "m", "distance from the brake onset to the stop (beyond "
              "the run at its mean deceleration)"),
        Field("stopped", "1", "whether the aircraft stopped within the run", dtype="int8",
              flags={"failed": FAILED, "no": 0, "yes": 1}),
        Field("slip_mean", "1", "mean slip ratio from 0.3 s after the brake onset"),
        Field("slip_max", "1", "largest slip ratio after the brake onset"),
    )


def _linear_fields() -> tuple[Field, ...]:
    return (
        failed_field(),
        _stability_field("side of the imaginary axis of the braking point's gear-walk root"),
        Field("gear_walk_growth_rate", "1/s", "real part of the gear-walk root of the "
              "braking point's frozen-speed loop"),
        Field("gear_walk_frequency", "Hz", "frequency of the gear-walk root"),
        Field("gear_walk_damping_ratio", "1", "damping ratio of the gear-walk root"),
        Field("max_growth_rate", "1/s", "largest real part of all the loop's roots"),
        Field("max_growth_frequency", "Hz", "frequency of the least stable root"),
    )


def _prepare(options: Mapping[str, Any], target: Target, design: Design) -> Prepared:
    from lgdyn.analysis.braking import T_END, find_roles
    from lgdyn.analysis.loop import require_braking

    check_options(options, ("method", "speed", "t_end", "roles"), "brake")
    method = options.get("method", "run")
    if method not in METHODS:
        raise ParameterError("options.method", f"one of {', '.join(METHODS)} (got {method!r})")
    try:
        model = require_braking(target.config.model)
    except ParameterError:
        raise ParameterError("analysis", "brake needs a general-form model with a "
                                         "forward_motion block (the speed a state)") from None
    speed = speed_option(options, target, design)
    nominal = speed if speed is not None else float(
        design.values[0, [target.is_speed(p) for p in design.paths].index(True)])
    named = options.get("roles", {})
    if not isinstance(named, dict) or not all(isinstance(v, str) for v in named.values()):
        raise ParameterError("options.roles", "a table of role = \"BLOCK\" strings")
    try:
        roles = find_roles(model, nominal, named)
    except ParameterError as error:
        raise ParameterError(f"options.roles.{error.key.partition('.')[2] or error.key}",
                             error.problem) from None
    text = option_text(options, "t_end")
    if method == "linear":
        if text is not None:
            raise ParameterError("options.t_end", "the linear method runs no time history: "
                                                  "leave t_end out")
        return Prepared("brake", {"method": method, "speed": speed,
                                  "roles": dataclasses.asdict(roles)}, _linear_fields())
    t_end = T_END if text is None else parse_option(text, "s", "options.t_end")
    if not (np.isfinite(t_end) and t_end > 0.0):
        raise ParameterError("options.t_end", f"must be > 0 s (got {t_end:g})")
    return Prepared("brake", {"method": method, "speed": speed, "t_end": float(t_end),
                              "roles": dataclasses.asdict(roles)}, _run_fields())


def _verdict_code(stable: bool | None) -> int:
    if stable is None:
        return UNDETERMINED
    return STABILITY_FLAGS["stable"] if stable else STABILITY_FLAGS["unstable"]


def _root_code(growth: float, frequency: float) -> int:
    if not np.isfinite(growth):
        return UNDETERMINED
    size = float(np.hypot(growth, 2.0 * np.pi * frequency))
    if abs(growth) <= NEUTRAL * size:
        return STABILITY_FLAGS["marginal"]
    return STABILITY_FLAGS["unstable"] if growth > 0.0 else STABILITY_FLAGS["stable"]


def _number(value: float | None) -> float:
    return np.nan if value is None else float(value)


def _evaluate_run(prepared: Prepared, target: Target, paths: tuple[str, ...],
                  values: FloatArray) -> dict[str, np.ndarray]:
    from lgdyn.analysis.braking import BrakingRoles, braking_run, with_disturbance

    out = empty_records(prepared, values.shape[0])
    options = prepared.options
    roles = BrakingRoles(**options["roles"])
    for i, row in enumerate(values):
        try:
            model, speed = model_and_speed(target, options, point_values(paths, row))
            # as lgdyn brake: seed 004's disturbance on the axle where the model has none
            run = braking_run(with_disturbance(model, roles), roles, speed=speed,
                              t_end=options["t_end"])
        except ParameterError:
            out["failed"][i] = 1
            out["run_status"][i] = FAILED
            continue
        out["failed"][i] = 0
        out["stability"][i] = _verdict_code(run.stable)
        out["run_status"][i] = RUN_CODES[run.status]
        out["gear_walk_growth_rate"][i] = _number(run.walk.growth_rate)
        out["gear_walk_frequency"][i] = _number(run.walk.frequency_hz)
        out["gear_walk_peak_to_peak"][i] = run.walk.peak_to_peak
        out["peak_axle_acceleration"][i] = GRAVITY * run.peak_axle_acceleration_g
        out["mean_deceleration"][i] = GRAVITY * run.mean_deceleration_g
        out["stopping_distance"][i] = run.stopping_distance
        out["stopped"][i] = int(run.stopped)
        out["slip_mean"][i] = run.slip_mean
        out["slip_max"][i] = run.slip_max
    return out


def _evaluate_linear(prepared: Prepared, target: Target, paths: tuple[str, ...],
                     values: FloatArray) -> dict[str, np.ndarray]:
    from lgdyn.analysis.loop import gear_walk_over_speed

    out = empty_records(prepared, values.shape[0])
    options = prepared.options
    controller = options["roles"]["antiskid"]
    for i, row in enumerate(values):
        try:
            model, speed = model_and_speed(target, options, point_values(paths, row))
            scan = gear_walk_over_speed(model, [speed], controller)
        except ParameterError:  # a refused value, or no braking point (EquilibriumError)
            out["failed"][i] = 1
            continue
        growth = float(scan.gear_walk_growth_rate[0])
        frequency = float(scan.gear_walk_frequency_hz[0])
        out["failed"][i] = 0
        out["stability"][i] = _root_code(growth, frequency)
        out["gear_walk_growth_rate"][i] = growth
        out["gear_walk_frequency"][i] = frequency
        out["gear_walk_damping_ratio"][i] = float(scan.gear_walk_damping_ratio[0])
        out["max_growth_rate"][i] = float(scan.max_growth_rate[0])
        out["max_growth_frequency"][i] = float(scan.max_growth_frequency_hz[0])
    return out


def _evaluate(prepared: Prepared, target: Target, paths: tuple[str, ...],
              values: FloatArray) -> dict[str, np.ndarray]:
    evaluate = _evaluate_linear if prepared.options["method"] == "linear" else _evaluate_run
    return evaluate(prepared, target, paths, values)


#: The registry entry (:data:`lgdyn.sweeps.analyses.ANALYSES`).
BRAKE = SweepAnalysis("brake", "seed 004's landing and stop (lgdyn brake), or with "
                      "options.method = \"linear\" its braking point's gear-walk root", 1,
                      _prepare, _evaluate, outcome="gear walk (an unstable point)")
