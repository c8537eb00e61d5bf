"""Benchmark: the (k_p, f_B) stability map of the braking loop, its braking point shared
by every grid point against each point continued by Newton's method (issue 10, item 9).

    python benchmarks/bench_loop_map.py [CONFIG] [--size 16] [--rounds 3] [--speed V]

(default ``examples/gear_walk.toml`` at its ``[run]`` speed; the grid is
``benchmarks/bench_braking.py``'s: k_p from 0.5 to 2 times the model's, f_B from 10 to
50 Hz, the brake on from t = 0.)  In one run, interleaved round by round (the machine is
shared, so the best round of each is compared, CPU and wall):

* ``parameter_map`` as it is: the model's braking point checked at every grid point and
  shared (:func:`lgdyn.analysis.parameter_map.shared_point`: the map's two parameters
  do not move the steady state), one batched linearisation, one batched eigenvalue call;
* the same map with the sharing switched off (``shared_point`` replaced by one that
  returns ``None``): every point's braking point continued from a solved neighbour by
  the batched homotopy (:func:`~lgdyn.analysis.parameter_map.grid_points`), the route of
  every map before.

Equal accuracy: both maps' largest growth rates are printed against each other (their
largest difference) and their verdicts compared point by point.  The map against
deciding each point by simulation is ``python benchmarks/bench_braking.py
examples/gear_walk.toml --map-only --map 16 --map-every 8`` (docs/time_domain.md).
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np

from lgdyn.analysis import parameter_map as module
from lgdyn.analysis.parameter_map import ParameterMap, parameter_map
from lgdyn.analysis.sweep import Sweep
from lgdyn.io import load_config
from lgdyn.system.model import BlockModel

ROOT = Path(__file__).resolve().parents[1]


def timed(model: BlockModel, x: Sweep, y: Sweep, speed: float, shared: bool
          ) -> tuple[ParameterMap, float, float]:
    """One map, with or without the shared braking point: the map, CPU and wall [s]."""
    original = module.shared_point
    if not shared:
        module.shared_point = lambda *_: None
    try:
        cpu, wall = time.process_time(), time.perf_counter()
        result = parameter_map(model, x, y, speed)
        return result, time.process_time() - cpu, time.perf_counter() - wall
    finally:
        module.shared_point = original


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", nargs="?", default=str(ROOT / "examples" / "gear_walk.toml"))
    parser.add_argument("--size", type=int, default=16, help="N x N points")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--speed", type=float, default=None, help="default: [run] speed")
    args = parser.parse_args()
    config = load_config(args.config)
    model = config.model
    assert isinstance(model, BlockModel)
    speed = float(config.speed) if args.speed is None else args.speed  # type: ignore[arg-type]
    k_p = float(np.asarray(model.value("antiskid.proportional_gain")))
    x = Sweep.linspace("antiskid.proportional_gain", 0.5 * k_p, 2.0 * k_p, args.size)
    y = Sweep.linspace("antiskid.filter_frequency", 10.0, 50.0, args.size)
    braking = model.with_values({"antiskid.brake_onset": 0.0})
    timed(braking, x, y, speed, True)            # imports and first-call costs, not timed
    best: dict[bool, list[float]] = {True: [np.inf, np.inf], False: [np.inf, np.inf]}
    maps: dict[bool, ParameterMap] = {}
    for _ in range(args.rounds):
        for shared in (True, False):
            maps[shared], cpu, wall = timed(braking, x, y, speed, shared)
            best[shared] = [min(best[shared][0], cpu), min(best[shared][1], wall)]
    difference = float(np.nanmax(np.abs(maps[True].max_growth_rate
                                        - maps[False].max_growth_rate)))
    same = bool(np.array_equal(maps[True].unstable, maps[False].unstable))
    points = args.size ** 2
    print(f"(k_p, f_B) map, {args.size} x {args.size} at {speed:g} m/s, best of "
          f"{args.rounds} interleaved rounds, load average {os.getloadavg()[0]:.1f}:")
    for shared, label in ((True, "shared braking point"), (False, "each point continued")):
        cpu, wall = best[shared]
        print(f"  {label:22s} {cpu:7.3f} s CPU ({1e3 * cpu / points:.2f} ms a point), "
              f"{wall:7.3f} s wall")
    print(f"  ratio {best[False][0] / best[True][0]:.3g}x in CPU, "
          f"{best[False][1] / best[True][1]:.3g}x in wall; largest growth rates apart by "
          f"{difference:.1e} 1/s; verdicts {'identical' if same else 'DIFFER'} "
          f"({int(maps[True].unstable.sum())} of {points} unstable)")


if __name__ == "__main__":
    main()
