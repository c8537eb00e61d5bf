"""Benchmarks of the linear engine, each as a ratio against a plain baseline.

Run with ``python benchmarks/bench_linear.py [--size N]``.  Machines here are
noisy, so every figure is a ratio of two timings taken in the same run, and
each timing is the best of ``--repeat`` tries.

1. A ``size x size`` stability map of the Somieski nose gear (speed x caster),
   against bare ``numpy.linalg.eigvals`` on the same matrices, stacked and
   prebuilt.  Target: map time <= 3x eigvals time.
2. The same map against a per-point Python loop that builds each 3x3 matrix
   with ``numpy.array`` and solves it (timed on a sample, scaled to the map).
   Target: >= 50x faster.
3. Eigen-solves per crossing of the critical-speed search.  Target: < 200.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from lgdyn import (
    GearModel,
    Relaxation,
    Rigid,
    Sweep,
    Swivel,
    Torsion,
    critical_speeds,
    stability_map,
)

K, C, I_Z, KAPPA = 1.0e5, 50.0, 1.0, 270.0
C_F, C_M, SIGMA, A = 180000.0, 18000.0, 0.3, 0.1


def somieski() -> GearModel:
    return GearModel(
        gear=Torsion(yaw_inertia=I_Z, torsional_stiffness=K, torsional_damping=C, caster=0.1),
        tire=Relaxation(cornering_stiffness=C_F, aligning_stiffness=C_M,
                        relaxation_length=SIGMA, half_contact_length=A,
                        tread_width_moment=KAPPA),
    )


def plain_matrix(speed: float, caster: float) -> np.ndarray:
    """What a hand-written script builds: Somieski's matrix at one point."""
    return np.array([
        [0.0, 1.0, 0.0],
        [-K / I_Z, -(C + KAPPA / speed) / I_Z, -(caster * C_F + C_M) / (SIGMA * I_Z)],
        [speed, caster - A, -speed / SIGMA],
    ])


def best(function: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=1000, help="map points per axis")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--loop-sample", type=int, default=20000,
                        help="points timed in the per-point loop")
    parser.add_argument("--json", type=Path, help="write the figures to this file")
    args = parser.parse_args()

    n = args.size
    speeds = np.linspace(1.0, 100.0, n)
    casters = np.linspace(-0.1, 0.3, n)
    model = somieski()
    x, y = Sweep("speed", speeds), Sweep("gear.caster", casters)

    stacked = model.with_values({"gear.caster": casters[None, :]}).linearise(
        speeds[:, None]).matrix.reshape(-1, 3, 3).copy()
    t_eigvals = best(lambda: np.linalg.eigvals(stacked), args.repeat)
    t_map = best(lambda: stability_map(model, x, y), args.repeat)

    sample = min(args.loop_sample, n * n)
    rng = np.random.default_rng(0)
    pv, pe = rng.choice(speeds, sample), rng.choice(casters, sample)

    def loop() -> None:
        for v, e in zip(pv, pe, strict=True):
            np.linalg.eigvals(plain_matrix(v, e))

    t_loop = best(loop, 1) * (n * n) / sample

    undamped = model.with_values({"gear.torsional_damping": 0.0})
    nlg = critical_speeds(undamped, 1.0, 100.0)
    window = GearModel(gear=Swivel(mass=60.0, radius_of_gyration=0.2, cg_offset=0.1,
                                   caster=0.25, lateral_stiffness=2e5, yaw_stiffness=5e3,
                                   lateral_damping=50.0, yaw_damping=5.0), tire=Rigid())
    swivel = critical_speeds(window, 1.0, 400.0)

    figures = {
        "map_points": n * n,
        "map_seconds": t_map,
        "eigvals_seconds": t_eigvals,
        "map_over_eigvals": t_map / t_eigvals,
        "loop_seconds_scaled": t_loop,
        "loop_over_map": t_loop / t_map,
        "somieski_crossings": len(nlg.crossings),
        "somieski_solves_per_crossing": nlg.eigen_solves / max(1, len(nlg.crossings)),
        "swivel_crossings": len(swivel.crossings),
        "swivel_solves_per_crossing": swivel.eigen_solves / max(1, len(swivel.crossings)),
    }
    print(f"map {n}x{n}: {t_map:.3f} s; bare eigvals on prebuilt stack: {t_eigvals:.3f} s; "
          f"ratio {figures['map_over_eigvals']:.2f} (target <= 3)")
    print(f"per-point Python loop, scaled from {sample} points: {t_loop:.1f} s; "
          f"map is {figures['loop_over_map']:.0f}x faster (target >= 50)")
    print(f"critical speeds: Somieski undamped {len(nlg.crossings)} crossing(s), "
          f"{figures['somieski_solves_per_crossing']:.0f} solves each; swivel "
          f"{len(swivel.crossings)} crossings, {figures['swivel_solves_per_crossing']:.0f} "
          "solves each (target < 200)")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(figures, indent=2) + "\n")
    ok = (figures["map_over_eigvals"] <= 3.0 and figures["loop_over_map"] >= 50.0
          and figures["somieski_solves_per_crossing"] < 200
          and figures["swivel_solves_per_crossing"] < 200)
    print("all targets met" if ok else "TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
