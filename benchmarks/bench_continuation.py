"""Benchmark (issue 12 item 9): a branch of limit cycles over 0-150 m/s on the nonlinear
Somieski gear, by continuation, against brute-force simulation to steady state at the
same speeds, timed in the same run on one thread.

Run with ``python benchmarks/bench_continuation.py [--damping 20] [--t-end 4]``.  The
example's own torsional damping (50 N m s/rad) keeps straight running stable at every
speed, so no cycle branch starts from a Hopf point there; at 20 N m s/rad it loses
stability near 27.6 m/s and a stable shimmy cycle grows from it up to 150 m/s.

Reported:

* continuation: the field's construction (``model_field``: NumPy, no compile), the
  Hopf speed (straight running is the equilibrium by symmetry; its eigenvalues by the
  complex step), and :func:`~lgdyn.analysis.continuation.periodic.continue_cycles`
  from it to 150 m/s (40 intervals of degree 4, mesh adapted every 3 points);
* the baseline a skilled user would pick: ``lgdyn simulate``'s compiled Dormand-Prince
  (rtol 1e-8, the saturation knee and aligning cutoff located as events) from
  ``gear.yaw = 0.3`` for ``t_end`` seconds, at the speeds of the branch's points, all in
  one batched call (one thread), its steady amplitude the last located yaw peak; the
  one-time compile measured as a first short run's time less a second's;
* each side timed ``--repeats`` times (default 2), the fastest kept: on a shared machine
  a load spike during one side's run would otherwise decide the ratio;
* accuracy: the largest relative difference of the yaw amplitude between the two, and
  how settled each simulation was (the change over its last 10 peaks).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from lgdyn.analysis.continuation.branch import Bifurcation
from lgdyn.analysis.continuation.field import model_field
from lgdyn.analysis.continuation.periodic import CycleOptions, continue_cycles
from lgdyn.io import load_config
from lgdyn.simulation import simulate

ROOT = Path(__file__).parents[1]
CONFIG = ROOT / "examples" / "somieski_nlg_nonlinear.toml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--damping", type=float, default=20.0, help="N m s/rad")
    parser.add_argument("--t-end", type=float, default=4.0, help="simulated seconds")
    parser.add_argument("--ntst", type=int, default=40)
    parser.add_argument("--repeats", type=int, default=2,
                        help="each side timed this many times, the fastest kept (a loaded "
                             "machine's spikes left out of both)")
    args = parser.parse_args()
    config = load_config(CONFIG, [f"gear.torsional_damping={args.damping} N*m*s/rad"])

    started = time.perf_counter()
    field = model_field(config.model, ["run.speed"], speed=100.0,
                        values={"run.speed": 100.0})
    field_time = time.perf_counter() - started
    n = len(field.state_names)

    def growth(speed: float) -> float:
        a = field.jacobian(np.zeros((n, 1)), np.array([[speed]]))[:, :, 0]
        return float(np.max(np.linalg.eigvals(a).real))

    started = time.perf_counter()
    hopf = brentq(growth, 5.0, 150.0, xtol=1e-10)
    hopf_time = time.perf_counter() - started
    continuation_times = []
    for _ in range(args.repeats):
        started = time.perf_counter()
        branch = continue_cycles(field, Bifurcation("hopf", hopf, 0, None, np.zeros(n)), 150.0,
                                 CycleOptions(ntst=args.ntst, step=0.3, max_step=20.0,
                                              trivial_tolerance=1e-2))
        continuation_times.append(time.perf_counter() - started)
    continuation_time = min(continuation_times)
    print(f"field {field_time:.3f} s, Hopf at {hopf:.6f} m/s in {hopf_time:.3f} s")
    print(f"continuation: {len(branch.points)} cycles to {branch.points[-1].parameter:.3f} m/s "
          f"in {continuation_time:.2f} s (fastest of {[round(t, 2) for t in continuation_times]}; "
          f"{branch.end_reason}: {branch.message}); "
          f"largest |mu_trivial - 1| {max(p.floquet.trivial_error for p in branch.points):.2g}")

    speeds = np.array([p.parameter for p in branch.points if p.parameter > hopf + 1.0])
    started = time.perf_counter()
    simulate(config.model, 100.0, 0.01, {"gear.yaw": 0.3}, samples=11)
    first = time.perf_counter() - started
    started = time.perf_counter()
    simulate(config.model, 100.0, 0.01, {"gear.yaw": 0.3}, samples=11)
    second = time.perf_counter() - started
    simulation_times = []
    for _ in range(args.repeats):
        started = time.perf_counter()
        history = simulate(config.model, speeds, args.t_end, {"gear.yaw": 0.3}, samples=11)
        simulation_times.append(time.perf_counter() - started)
    simulation_time = min(simulation_times)
    print(f"simulation: compile/first call {first - second:.2f} s; {speeds.size} speeds x "
          f"{args.t_end:g} s in {simulation_time:.2f} s (fastest of "
          f"{[round(t, 2) for t in simulation_times]}; status {set(history.status.ravel())})")

    yaw = field.state_names.index("gear.yaw")
    worst, worst_speed, unsettled = 0.0, 0.0, 0.0
    for i, speed in enumerate(speeds):
        _, peaks = history.turning_points("gear.yaw")[i]
        size = np.abs(peaks)
        steady = float(size[-1])
        unsettled = max(unsettled, float(np.ptp(size[-10:]) / steady))
        point = next(p for p in branch.points if p.parameter == speed)
        difference = abs(point.orbit.amplitude[yaw] - steady) / steady
        if difference > worst:
            worst, worst_speed = difference, float(speed)
    print(f"yaw amplitude: continuation vs simulation, largest relative difference {worst:.2g} "
          f"at {worst_speed:.4g} m/s (simulations settled to {unsettled:.2g} over their last "
          f"10 peaks)")
    print(f"per speed: continuation {continuation_time / len(branch.points):.3f} s a cycle "
          f"({len(branch.points)} cycles), simulation {simulation_time / speeds.size:.3f} s "
          f"a speed")
    print(f"ratio continuation / simulation: {continuation_time / simulation_time:.3f} "
          f"(goal < 0.1; with the Hopf search and field: "
          f"{(continuation_time + hopf_time + field_time) / simulation_time:.3f})")


if __name__ == "__main__":
    main()
