"""Benchmark: a 40-speed critical-damping curve by seed 001's decay criterion.

Run with ``python benchmarks/bench_decay.py``.  The model is the nonlinear
Somieski nose gear (``examples/somieski_nlg_nonlinear.toml``); the search has
12 bisection steps per speed.  lgdyn integrates all speeds of each step as one
compiled batch.  The baseline runs the same search point by point with
``scipy.integrate.solve_ivp`` (RK45) on a plain-Python right-hand side, at
the same tolerances and output times; it is timed on a subset of the speeds
and scaled to all 40 (its cost is linear in the number of speeds), and its
answers on that subset are compared with lgdyn's.  Target: >= 30x.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from lgdyn.analysis.decay import (
    _window,
    amplitude_ratios,
    bisect_critical,
    critical_damping_decay,
    output_samples,
)
from lgdyn.io import load_config
from lgdyn.simulation import TimeHistory

ROOT = Path(__file__).resolve().parents[1]
DAMPER = "gear.torsional_damping"
RTOL, ATOL = 1e-6, 1e-9


def plain_rhs(speed: float, damping: float, p: dict[str, float]):
    """The nonlinear Somieski equations as a hand-written script would have them."""
    inertia, k, e = p["yaw_inertia"], p["torsional_stiffness"], p["caster"]
    c_f, c_m, sigma, a = (p["cornering_stiffness"], p["aligning_stiffness"],
                          p["relaxation_length"], p["half_contact_length"])
    kappa, delta, alpha_g = p["tread_width_moment"], p["saturation_angle"], p["aligning_cutoff"]

    def f(t: float, x: np.ndarray) -> list[float]:
        psi, rate, w = x
        dy = -e * math.cos(psi) * rate
        dxc = speed + e * math.sin(psi) * rate
        lateral = dy * math.cos(psi) - dxc * math.sin(psi) + a * rate
        forward = dxc * math.cos(psi) + dy * math.sin(psi)
        alpha = math.atan(w / sigma)
        force = c_f * (alpha if abs(alpha) <= delta else math.copysign(delta, alpha))
        moment = (-c_m * alpha_g / math.pi * math.sin(math.pi * alpha / alpha_g)
                  if abs(alpha) <= alpha_g else 0.0) - kappa / speed * rate
        return [rate, (-k * psi - damping * rate - e * force + moment) / inertia,
                -lateral - abs(forward) / sigma * w]

    return f


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=int, default=40)
    parser.add_argument("--baseline-speeds", type=int, default=4,
                        help="speeds the solve_ivp baseline is timed on")
    args = parser.parse_args()
    model = load_config(ROOT / "examples" / "somieski_nlg_nonlinear.toml").model
    speeds = np.linspace(5.0, 80.0, args.speeds)
    excitation = {"gear.yaw": math.radians(3.0)}

    critical_damping_decay(model, DAMPER, speeds[:2], rtol=RTOL, atol=ATOL)  # compile once
    start = time.perf_counter()
    ours = critical_damping_decay(model, DAMPER, speeds, rtol=RTOL, atol=ATOL)
    t_ours = time.perf_counter() - start

    duration = _window(model, speeds, 3)
    samples = output_samples(model, speeds, duration)
    times = np.linspace(0.0, duration, samples)
    gear, tire = model.gear, model.tire
    p = {n: float(getattr(gear, n)) for n in ("yaw_inertia", "torsional_stiffness", "caster")}
    p |= {n: float(getattr(tire, n)) for n in ("cornering_stiffness", "aligning_stiffness",
                                               "relaxation_length", "half_contact_length",
                                               "tread_width_moment", "saturation_angle")}
    p["aligning_cutoff"] = float(tire.aligning_cutoff_angle)
    subset = speeds[:: max(1, args.speeds // args.baseline_speeds)][: args.baseline_speeds]

    def baseline_ratio(speed: float):
        def ratio(values: np.ndarray) -> np.ndarray:
            sol = solve_ivp(plain_rhs(speed, float(values[0]), p), (0.0, duration),
                            [excitation["gear.yaw"], 0.0, 0.0], method="RK45", t_eval=times,
                            rtol=RTOL, atol=ATOL)
            status = np.array(["ok" if sol.success else "failed"])
            history = TimeHistory(times=times, states=sol.y.T[None], state_names=(
                "gear.yaw", "gear.yaw_rate", "tire.deflection"), status=status,
                speed=np.array([speed]))
            return amplitude_ratios(history, "gear.yaw", (3,))
        return ratio

    start = time.perf_counter()
    baseline = []
    for speed in subset:
        lo, hi, *_ = bisect_critical(baseline_ratio(float(speed)), 1, 0.25)
        baseline.append(0.5 * (lo[0] + hi[0]))
    t_subset = time.perf_counter() - start
    t_baseline = t_subset * speeds.size / subset.size

    index = [int(np.argmin(np.abs(speeds - s))) for s in subset]
    agreement = max(abs(b / ours.points[i].critical_value - 1) for b, i in zip(
        baseline, index, strict=True) if ours.points[i].critical_value)
    print(f"lgdyn, {speeds.size} speeds x 12 bisection steps, batched: {t_ours:.2f} s")
    print(f"solve_ivp RK45 point by point: {t_subset:.1f} s for {subset.size} speeds, "
          f"{t_baseline:.0f} s scaled to {speeds.size}")
    print(f"speed-up {t_baseline / t_ours:.0f}x (target >= 30); largest difference of the "
          f"critical values on the subset {100 * agreement:.2f} %")
    ok = t_baseline / t_ours >= 30.0
    print("target met" if ok else "TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
