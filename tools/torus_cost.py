"""The compiled cost of one call of the torus's volume and footprint (issue 10 item 9).

Times ``lgdyn.components.tires.torus.penetrated_volume`` and ``footprint_area`` called
from numba-compiled code (as a generated right-hand side calls them), the method of
``benchmarks/bench_braking.py --tire-rule``: a compiled loop of ``--calls`` calls at
slightly different deflections, CPU time, best of ``--repeats``, after a warm-up that
compiles.  Run it once per tree to compare two versions in the same conditions::

    PYTHONPATH=/work/main/src python tools/torus_cost.py   # the tree on the path
    python tools/torus_cost.py

Prints the microseconds per call of each function and which file it timed.
"""

from __future__ import annotations

import argparse
import math
import time

import numba

from lgdyn.components.tires import torus
from lgdyn.core import ops_numba  # noqa: F401  (registers the ops' compiled implementations)

OUTER, TUBE = 0.5, 0.15


@numba.njit
def volume_calls(count: int, deflection: float, outer_radius: float,
                 tube_radius: float) -> float:
    total = 0.0
    for i in range(count):
        total += torus.penetrated_volume(deflection + 1e-12 * i, outer_radius, tube_radius)
    return total


@numba.njit
def area_calls(count: int, deflection: float, outer_radius: float,
               tube_radius: float) -> float:
    total = 0.0
    for i in range(count):
        total += torus.footprint_area(deflection + 1e-12 * i, outer_radius, tube_radius)
    return total


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--calls", type=int, default=100_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--deflection", type=float, default=0.05)
    args = parser.parse_args()
    timed = {"penetrated_volume": volume_calls, "footprint_area": area_calls}
    best = {name: math.inf for name in timed}
    for function in timed.values():
        function(10, args.deflection, OUTER, TUBE)  # compile
    for _ in range(args.repeats):
        for name, function in timed.items():  # interleaved
            clock = time.process_time()
            function(args.calls, args.deflection, OUTER, TUBE)
            best[name] = min(best[name], (time.process_time() - clock) / args.calls)
    print(f"{torus.__file__}: " + ", ".join(
        f"{name} {1e6 * seconds:.3f} us CPU a call" for name, seconds in best.items())
        + f" (d = {args.deflection:g} m, R = {OUTER} m, r = {TUBE} m; best of "
        f"{args.repeats} x {args.calls} calls)")


if __name__ == "__main__":
    main()
