"""Benchmark: a 40-speed critical-damping curve by seed 001's decay criterion.

Run with ``python benchmarks/bench_decay.py``.  The model is the nonlinear
Somieski nose gear (``examples/somieski_nlg_nonlinear.toml``); the search has
12 bisection steps per speed, and at every trial the release angle is found
that gives a first peak of 3 deg (seed 001's initial amplitude), then the
3-period, quarter-amplitude rule is applied to it.

lgdyn integrates all speeds of each step as one compiled batch and reads the
extrema from its dense solution.  The baseline runs the same search
(:func:`lgdyn.analysis.decay.first_peak_scales` and ``bisect_critical``)
speed by speed with ``scipy.integrate.solve_ivp`` (RK45) on a plain-Python
right-hand side, at the same tolerances, its extrema located as a skilled
user would, by events on the yaw rate's zero crossings (``solve_ivp``'s
root finding on its dense output).  Both are timed on all the speeds, in the
same run, lgdyn on one thread like the baseline (and on all for reference);
the one-time compilation is timed apart, and the critical values of the two
are compared.  Target: >= 30x.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numba
import numpy as np
from scipy.integrate import solve_ivp

from lgdyn.analysis.decay import (
    _window,
    bisect_critical,
    critical_damping_decay,
    first_peak_scales,
)
from lgdyn.io import load_config

ROOT = Path(__file__).resolve().parents[1]
DAMPER = "gear.torsional_damping"
RTOL, ATOL = 1e-6, 1e-9
PEAK = math.radians(3.0)
PERIODS = 3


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


def baseline_curve(speeds: np.ndarray, duration: float, p: dict[str, float]) -> list[float]:
    """The same search, speed by speed, with solve_ivp."""

    def rate_zero(t: float, x: np.ndarray) -> float:
        return x[1]

    values = []
    for speed in speeds:
        def amplitudes(damping: float, release: float, first_only: bool,
                       speed: float = float(speed)) -> np.ndarray:
            sol = solve_ivp(plain_rhs(speed, damping, p), (0.0, duration), [release, 0.0, 0.0],
                            method="RK45", rtol=RTOL, atol=ATOL, events=rate_zero)
            if sol.status < 0:
                return np.array([np.nan])
            turns = sol.y_events[0][:, 0]
            turns = turns[sol.t_events[0] > 0.0]  # the release itself is no turning point
            return np.abs(turns[:1] if first_only else turns)

        def ratio(trial: np.ndarray) -> np.ndarray:
            damping = float(trial[0])

            def first(scales: np.ndarray) -> np.ndarray:
                peaks = amplitudes(damping, PEAK * float(scales[0]), True)
                return np.array([peaks[0] if peaks.size else np.nan])

            scale = first_peak_scales(first, PEAK, 1)[0]
            if not np.isfinite(scale):
                return np.array([np.nan])
            peaks = amplitudes(damping, PEAK * scale, False)
            if peaks.size > 2 * PERIODS:
                return np.array([peaks[2 * PERIODS] / peaks[0]])
            return np.array([0.0 if peaks.size else np.nan])

        lo, hi, *_ = bisect_critical(ratio, 1, 0.25)
        values.append(float(0.5 * (lo[0] + hi[0])))
    return values


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=int, default=40)
    args = parser.parse_args()
    model = load_config(ROOT / "examples" / "somieski_nlg_nonlinear.toml").model
    speeds = np.linspace(5.0, 80.0, args.speeds)

    start = time.perf_counter()
    critical_damping_decay(model, DAMPER, speeds[:1], rtol=RTOL, atol=ATOL)
    t_first = time.perf_counter() - start
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    start = time.perf_counter()
    ours = critical_damping_decay(model, DAMPER, speeds, rtol=RTOL, atol=ATOL)
    t_ours = time.perf_counter() - start
    numba.set_num_threads(threads)
    start = time.perf_counter()
    critical_damping_decay(model, DAMPER, speeds, rtol=RTOL, atol=ATOL)
    t_threads = time.perf_counter() - start

    gear, tire = model.gear, model.tire
    p = {n: float(getattr(gear, n)) for n in ("yaw_inertia", "torsional_stiffness", "caster")}
    p |= {n: float(getattr(tire, n)) for n in ("cornering_stiffness", "aligning_stiffness",
                                               "relaxation_length", "half_contact_length",
                                               "tread_width_moment", "saturation_angle")}
    p["aligning_cutoff"] = float(tire.aligning_cutoff_angle)
    start = time.perf_counter()
    baseline = baseline_curve(speeds, _window(model, speeds, PERIODS), p)
    t_baseline = time.perf_counter() - start

    pairs = [(b, q.critical_value) for b, q in zip(baseline, ours.points, strict=True)
             if q.critical_value and np.isfinite(b) and b > 0]
    agreement = max(abs(b / v - 1) for b, v in pairs) if pairs else float("nan")
    ratio = t_baseline / t_ours
    print(f"{speeds.size} speeds x 12 bisection steps, first peak {math.degrees(PEAK):g} deg, "
          f"rtol {RTOL:g}")
    print(f"lgdyn, batched, 1 thread: {t_ours:.2f} s; {threads} threads: {t_threads:.2f} s; "
          f"first call in this process (compiling or loading the cache): {t_first:.1f} s")
    print(f"solve_ivp RK45 with rate events, speed by speed (1 thread), all {speeds.size} "
          f"speeds: {t_baseline:.1f} s")
    print(f"speed-up at equal thread count {ratio:.1f}x (target >= 30); "
          f"with {threads} threads {t_baseline / t_threads:.1f}x; largest difference of the "
          f"critical values {100 * agreement:.3f} % over {len(pairs)} speeds")
    ok = ratio >= 30.0
    print("target met" if ok else "TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
