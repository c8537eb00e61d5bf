"""The convergence table of docs/continuation.md ("Smoothing and its convergence"):
cycles and the cycle fold of examples/subcritical_nlg.toml as the torsion block's
friction law ``-T tanh(psi'/w_s)`` tends to Coulomb friction ``-T sign(psi')``
(``w_s -> 0``, ``T = 100 N m`` held), at 40 m/s and in speed.

    python tools/continuation_smoothing.py            # prints the table (NumPy only)

About a few minutes on one core: the branch of cycles from the Hopf point at
``w_s = 5 rad/s``, then the inner (unstable) and outer (stable) cycles at 40 m/s and the
cycle fold, each carried down to ``w_s = 5/64 rad/s``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from lgdyn.analysis.continuation.collocation import Collocation, Direction, Orbit
from lgdyn.analysis.continuation.equilibria import continue_equilibria
from lgdyn.analysis.continuation.field import model_field
from lgdyn.analysis.continuation.periodic import CycleOptions, continue_cycles
from lgdyn.analysis.continuation.smoothing import (
    SmoothingRow,
    cycles_as_smoothing_vanishes,
    folds_as_smoothing_vanishes,
)
from lgdyn.analysis.continuation.two_parameter import Restricted
from lgdyn.io.config import load_config

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "subcritical_nlg.toml"
SMOOTHING = "gear.friction_smoothing_rate"
SPEED = 40.0
VALUES = tuple(5.0 / 2.0**k for k in range(7))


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


def main() -> int:
    begin = time.perf_counter()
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
    lines.append(f"{time.perf_counter() - begin:.0f} s")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
