"""The convergence tables of docs/continuation.md ("Smoothing and its convergence").

* ``friction``: cycles and the cycle fold of examples/subcritical_nlg.toml as the torsion
  block's friction law ``-T tanh(psi'/w_s)`` tends to Coulomb friction ``-T sign(psi')``
  (``w_s -> 0``, ``T = 100 N m`` held), at 40 m/s and in speed: the branch of cycles
  from the Hopf point at ``w_s = 5 rad/s``, then the inner (unstable) and outer
  (stable) cycles at 40 m/s and the cycle fold, each carried down to ``w_s = 5/64 rad/s``.
* ``tire``: the saturating shimmy cycle of examples/somieski_nlg_nonlinear.toml
  (torsional damping 20 N m s/rad, 40 m/s, the side force saturated over most of the
  cycle) as ``tire.saturation_smoothing`` ``w`` goes from 0.01 rad to 0.01/128 rad, on
  80 intervals; then the exact law (``w = 0``) on the same mesh, and the order of
  convergence of the amplitude from each halving.

* ``freeplay`` and ``clearance``: the same gear's cycle at 40 m/s (damping 20 N m s/rad,
  the tire held smooth at ``tire.saturation_smoothing = 0.0025 rad`` so that the steering
  law is the only corner) with a freeplay of 0.02 rad in the torsional spring, or a
  clearance of 0.05 rad before the dampers act: the cycle without it is carried into it
  in five steps at the first smoothing value, then followed as ``gear.freeplay_smoothing``
  (from 0.004 rad) or ``gear.clearance_smoothing`` (from 0.01 rad) halves six times on
  160 intervals, then the exact law (``w = 0``) from the last cycle on the same mesh.

    python tools/continuation_smoothing.py [friction|tire|freeplay|clearance]
    # friction and tire by default (NumPy only)

A few minutes each on one core of the loaded machine.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from lgdyn.analysis.continuation.branch import Bifurcation
from lgdyn.analysis.continuation.collocation import Collocation, Direction, Orbit
from lgdyn.analysis.continuation.equilibria import continue_equilibria
from lgdyn.analysis.continuation.field import model_field
from lgdyn.analysis.continuation.floquet import floquet
from lgdyn.analysis.continuation.periodic import REACHED_END, CycleOptions, continue_cycles
from lgdyn.analysis.continuation.smoothing import (
    SmoothingRow,
    cycles_as_smoothing_vanishes,
    fixed_cycle,
    folds_as_smoothing_vanishes,
)
from lgdyn.analysis.continuation.two_parameter import Restricted
from lgdyn.io.config import load_config

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "subcritical_nlg.toml"
SMOOTHING = "gear.friction_smoothing_rate"
SPEED = 40.0
VALUES = tuple(5.0 / 2.0**k for k in range(7))
TIRE_EXAMPLE = EXAMPLE.parent / "somieski_nlg_nonlinear.toml"
TIRE_SMOOTHING = "tire.saturation_smoothing"
TIRE_DAMPING = "gear.torsional_damping=20.0"
TIRE_VALUES = tuple(0.01 / 2.0**k for k in range(8))
TIRE_INTERVALS = 80
STEERING_SETS = ["gear.torsional_damping=20.0", "tire.saturation_smoothing=0.0025"]
#: Each steering law's (parameter, value, smoothing parameter, first smoothing) [rad].
STEERING = {"freeplay": ("gear.freeplay", 0.02, "gear.freeplay_smoothing", 0.004),
            "clearance": ("gear.clearance_angle", 0.05, "gear.clearance_smoothing", 0.01)}
STEERING_INTERVALS = 160
#: lgdyn simulate's located peaks at 40 m/s, the exact law (tests/test_continuation_cycles_cli.py).
SIMULATED_YAW = 0.3155404656


def pinned(field, orbit: Orbit, speed: float) -> Orbit:
    """The cycle at ``speed`` by Newton from a nearby cycle."""
    parameters = orbit.parameters.copy()
    parameters[0] = speed
    guess = Orbit(orbit.mesh, orbit.nodes, orbit.period, parameters)
    pin = Direction(np.zeros_like(orbit.nodes), 0.0, 1.0)
    result = Collocation(field, orbit.mesh, 0).correct(guess, orbit.nodes, guess, pin, 0.0)
    if not result.converged:
        raise SystemExit(f"no cycle at {speed} m/s near the branch's point")
    return result.orbit


def table(name: str, rows: tuple[SmoothingRow, ...]) -> list[str]:
    lines = [f"{name}:", "  w_s [rad/s]  speed [m/s]    |yaw| [rad]     period [s]    "
             "|mu_1 - 1|   d|yaw| from the last"]
    last = rows[-1].amplitude["gear.yaw"]
    for row in rows:
        yaw = row.amplitude["gear.yaw"]
        lines.append(f"  {row.smoothing:10.6g}  {row.parameter:11.8g}  {yaw:13.9g}  "
                     f"{row.period:13.9g}  {row.trivial_error:10.2e}  {yaw - last:+.3e}")
    return lines


def tire_study() -> list[str]:
    """The saturating cycle at 40 m/s as the tire's smoothing vanishes, then the exact law."""
    model = load_config(TIRE_EXAMPLE, [TIRE_DAMPING]).model
    first = TIRE_VALUES[0]
    field = model_field(model, ["speed", TIRE_SMOOTHING],
                        values={"speed": 20.0, TIRE_SMOOTHING: first})
    (hopf,) = [b for b in continue_equilibria(Restricted(field, 0, first), 20.0, SPEED).bifurcations
               if b.type == "hopf"]
    start = Bifurcation("hopf", (float(hopf.parameter), first), 0, hopf.frequency_hz, hopf.state)
    branch = continue_cycles(field, start, SPEED, CycleOptions(
        ntst=TIRE_INTERVALS, step=0.3, max_step=6.0, trivial_tolerance=1e-2))
    if branch.end_reason != REACHED_END:
        raise SystemExit(f"the cycles did not reach {SPEED} m/s: {branch.end_reason}")
    rows = cycles_as_smoothing_vanishes(field, branch.points[-1].orbit, TIRE_VALUES)
    last = rows[-1].orbit
    exact = None if last is None else fixed_cycle(
        field, Orbit(last.mesh, last.nodes, last.period, np.array([SPEED, 0.0])))
    lines = [f"{TIRE_EXAMPLE.name} ({TIRE_DAMPING}), {SPEED:g} m/s, {TIRE_INTERVALS} intervals: "
             f"Hopf point at w = {first:g} rad: {float(hopf.parameter):.8g} m/s",
             "  w [rad]      |yaw| [rad]     period [s]      |mu_1 - 1|  d|yaw| from the "
             "previous  order"]
    previous: tuple[float, float] | None = None
    for row in rows:
        yaw = row.amplitude["gear.yaw"]
        change = "" if previous is None else f"{yaw - previous[0]:+.3e}"
        order = ("" if previous is None or previous[1] == 0.0 else
                 f"{np.log2(abs(previous[1] / (yaw - previous[0]))):.2f}")
        lines.append(f"  {row.smoothing:10.4e}  {yaw:14.10f}  {row.period:14.11f}  "
                     f"{row.trivial_error:10.2e}  {change:>12}  {order:>6}")
        previous = (yaw, 0.0 if previous is None else yaw - previous[0])
    if exact is None:
        lines.append("  exact law (w = 0): Newton failed from the last smoothed cycle")
    else:
        error = floquet(Collocation(field, exact.mesh, 0), exact).trivial_error
        yaw = exact.amplitude[field.state_names.index("gear.yaw")]
        lines.append(f"  exact law (w = 0): |yaw| {yaw:.10f} rad, period "
                     f"{exact.period:.11f} s, |mu_1 - 1| {error:.2e}")
    rows_yaw = [r.amplitude["gear.yaw"] for r in rows]
    richardson = rows_yaw[-1] + (rows_yaw[-1] - rows_yaw[-2]) / 3.0
    lines.append(f"  second-order extrapolation of the last two rows: {richardson:.10f} rad; "
                 f"simulated (exact law): {SIMULATED_YAW:.10f} rad")
    return lines


def steering_study(law: str) -> list[str]:
    """The cycle at 40 m/s with the freeplay or the clearance as its smoothing vanishes."""
    path, value, smoothing, first = STEERING[law]
    plain = load_config(TIRE_EXAMPLE, STEERING_SETS).model
    tire = "tire.saturation_smoothing"
    field = model_field(plain, ["speed", tire], values={"speed": 25.0, tire: 0.0025})
    (hopf,) = [b for b in continue_equilibria(Restricted(field, 0, 0.0025), 25.0, SPEED)
               .bifurcations if b.type == "hopf"]
    start = Bifurcation("hopf", (float(hopf.parameter), 0.0025), 0, hopf.frequency_hz,
                        hopf.state)
    branch = continue_cycles(field, start, SPEED, CycleOptions(
        ntst=STEERING_INTERVALS, step=0.3, max_step=6.0, trivial_tolerance=1e-2))
    if branch.end_reason != REACHED_END:
        raise SystemExit(f"the cycles did not reach {SPEED} m/s: {branch.end_reason}")
    model = load_config(TIRE_EXAMPLE, [*STEERING_SETS, f"{path}={value}"]).model
    steering = model_field(model, [path, smoothing], speed=SPEED, values={path: 0.0,
                                                                          smoothing: first})
    orbit: Orbit | None = branch.points[-1].orbit
    for size in np.linspace(0.0, value, 6)[1:]:
        assert orbit is not None
        orbit = fixed_cycle(steering, Orbit(orbit.mesh, orbit.nodes, orbit.period,
                                            np.array([size, first])))
    if orbit is None:
        raise SystemExit(f"no cycle with {path} = {value}")
    rows = cycles_as_smoothing_vanishes(steering, orbit, [first / 2.0**k for k in range(7)])
    last = rows[-1].orbit
    exact = None if last is None else fixed_cycle(
        steering, Orbit(last.mesh, last.nodes, last.period, np.array([value, 0.0])))
    lines = [f"{TIRE_EXAMPLE.name} ({', '.join(STEERING_SETS)}), {path} = {value:g} rad, "
             f"{SPEED:g} m/s, {STEERING_INTERVALS} intervals",
             "  w [rad]      |yaw| [rad]     period [s]      |mu_1 - 1|  d|yaw|       "
             "d period     order (period)"]
    previous: tuple[float, float, float] | None = None
    for row in rows:
        yaw = row.amplitude["gear.yaw"]
        change = "" if previous is None else f"{yaw - previous[0]:+.3e}  " \
                                            f"{row.period - previous[1]:+.3e}"
        order = ("" if previous is None or previous[2] == 0.0 else
                 f"{np.log2(abs(previous[2] / (row.period - previous[1]))):.2f}")
        lines.append(f"  {row.smoothing:10.4e}  {yaw:14.10f}  {row.period:14.11f}  "
                     f"{row.trivial_error:10.2e}  {change:>22}  {order:>6}")
        previous = (yaw, row.period, 0.0 if previous is None else row.period - previous[1])
    if exact is None:
        lines.append("  exact law (w = 0): Newton failed from the last smoothed cycle")
    else:
        error = floquet(Collocation(steering, exact.mesh, 0), exact).trivial_error
        yaw = exact.amplitude[steering.state_names.index("gear.yaw")]
        lines.append(f"  exact law (w = 0): |yaw| {yaw:.10f} rad, period "
                     f"{exact.period:.11f} s, |mu_1 - 1| {error:.2e}")
    periods = [r.period for r in rows]
    lines.append(f"  second-order extrapolation of the last two periods: "
                 f"{periods[-1] + (periods[-1] - periods[-2]) / 3.0:.11f} s")
    return lines


def main() -> int:
    study = sys.argv[1] if len(sys.argv) > 1 else "all"
    if study not in ("friction", "tire", "freeplay", "clearance", "all"):
        raise SystemExit(f"study: friction, tire, freeplay, clearance or all (got {study!r})")
    begin = time.perf_counter()
    if study in STEERING:
        lines = steering_study(study)
    else:
        lines = [] if study == "friction" else tire_study()
        if study != "tire":
            lines += friction_study()
    lines.append(f"{time.perf_counter() - begin:.0f} s")
    print("\n".join(lines))
    return 0


def friction_study() -> list[str]:
    """The friction law's table (inner and outer cycles at 40 m/s, and the cycle fold)."""
    model = load_config(EXAMPLE).model
    field = model_field(model, ["speed", SMOOTHING], values={"speed": 10.0, SMOOTHING: 5.0})
    equilibria = continue_equilibria(Restricted(field, 0, 5.0), 10.0, 70.0)
    (hopf,) = [b for b in equilibria.bifurcations if b.type == "hopf"]
    start = type(hopf)(hopf.type, (float(hopf.parameter), 5.0), 0, hopf.frequency_hz,
                       hopf.state)
    branch = continue_cycles(field, start, 70.0, CycleOptions(step=0.3, max_step=6.0,
                                                              trivial_tolerance=1e-2))
    folds = [b for b in branch.bifurcations if b.type == "cycle_fold"]
    if len(folds) != 1:
        raise SystemExit(f"expected one cycle fold, found {len(folds)}")
    after = folds[0].after
    inner_index = int(np.argmin([abs(p.parameter - SPEED) if i <= after else np.inf
                                 for i, p in enumerate(branch.points)]))
    outer_index = int(np.argmin([abs(p.parameter - SPEED) if i > after else np.inf
                                 for i, p in enumerate(branch.points)]))
    inner = pinned(field, branch.points[inner_index].orbit, SPEED)
    outer = pinned(field, branch.points[outer_index].orbit, SPEED)
    lines = [f"{EXAMPLE.name}: friction_torque 100 N m held, w_s -> 0; "
             f"Hopf point at w_s = 5: {float(hopf.parameter):.8g} m/s"]
    lines += table(f"inner (unstable) cycle at {SPEED:g} m/s",
                   cycles_as_smoothing_vanishes(field, inner, VALUES))
    lines += table(f"outer (stable) cycle at {SPEED:g} m/s",
                   cycles_as_smoothing_vanishes(field, outer, VALUES))
    lines += table("cycle fold (located in speed)",
                   folds_as_smoothing_vanishes(field, folds[0].point.orbit, VALUES))
    return lines


if __name__ == "__main__":
    sys.exit(main())
