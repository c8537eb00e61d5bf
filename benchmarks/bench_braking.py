"""Benchmark: seed 004's 4 s landing and stop, after compilation, against real time and
against scipy's stiff methods on the same compiled right-hand side, at equal accuracy.

Run with ``python benchmarks/bench_braking.py [CONFIG] [--t-end 4]`` (default
``examples/braking_strut.toml``; ``examples/gear_walk.toml`` is the representative gear,
whose first compile takes minutes).  Reported, all timed in this run on one thread:

* the one-time compile of the model's equations (``system.codegen``; a numba cache hit
  where ``LGDYN_CACHE_DIR`` holds them already), measured as the first run's time less
  the second's;
* ``lgdyn brake``'s integrator (:func:`lgdyn.analysis.braking.integrate`): lgdyn's
  compiled Radau IIA (``core.solvers``) with the breakpoints as time events, at
  rtol 1e-7, its wall time against ``t_end`` (the goal: 50x faster than real time);
* the baseline a skilled user would write (:func:`~lgdyn.analysis.braking.integrate_scipy`):
  scipy's ``Radau``, ``BDF`` and ``LSODA`` (``solve_ivp``) on the same compiled
  right-hand side and compiled exact Jacobian, in segments between the breakpoints, at
  several rtols; each one's time at the accuracy lgdyn reaches is read off its
  work-precision line (log-log interpolation between the two runs that bracket it; the
  goal: lgdyn 10x faster).

Accuracy: the largest error over the run of the gear-walk coordinate and of the aircraft's
speed (each relative to its largest value), against lgdyn's Radau IIA at rtol 1e-11.

Also printed: where lgdyn's work goes (accepted and rejected steps, right-hand sides,
Jacobians, LU factorisations, events; the integrator's loop alone, ``solve_seconds``,
beside the whole run with its operating point), and with ``--map N`` the (k_p, f_B)
stability map by batched linear analysis (:func:`lgdyn.analysis.parameter_map.parameter_map`,
N x N points) against deciding the same points by simulation (one braked run of
``--map-t-end`` seconds from each point's braking operating point, kicked by the
leg's bending rate, the walk's growth read from the located turning points).
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from lgdyn.analysis.braking import (
    BrakingRoles,
    CompiledModel,
    Integration,
    before_braking,
    breakpoints,
    find_roles,
    integrate,
    integrate_scipy,
    with_disturbance,
)
from lgdyn.io import load_config
from lgdyn.simulation import simulate
from lgdyn.system.model import BlockModel

ROOT = Path(__file__).parents[1]
MATCH_RTOL = 1e-7
REFERENCE_RTOL = 1e-11


def error(run: Integration, reference: Integration, columns: list[int]) -> float:
    """Largest error of the chosen states over the output times, relative to each one's
    largest magnitude; infinite for a run that did not finish."""
    a, b = run.states, reference.states
    if not np.all(np.isfinite(a)):
        return math.inf
    return max(float(np.max(np.abs(a[:, c] - b[:, c])) / np.max(np.abs(b[:, c])))
               for c in columns)


def work(model: BlockModel, roles: BrakingRoles, speed: float, t_end: float,
         samples: int) -> float:
    """Where lgdyn's run spends its work (``simulate`` as :func:`integrate` calls it):
    returns the integrator loop's best time of three [s]."""
    prepared = before_braking(model, roles.antiskid, roles.wheel, speed,
                              (roles.tire, roles.brake))
    best, history = math.inf, None
    for _ in range(3):
        history = simulate(prepared, speed, t_end, {f"{roles.wheel}.spin_rate": 0.0},
                           samples=samples, rtol=MATCH_RTOL, atol=MATCH_RTOL * 1e-2,
                           solver="radau5", watch=[roles.walk_state], forces=False,
                           breakpoints=breakpoints(model, roles, t_end))
        best = min(best, float(history.solve_seconds or math.inf))
    assert history is not None and history.statistics is not None
    counts = {name: int(np.asarray(value).reshape(-1)[0])
              for name, value in history.statistics.items()}
    steps = counts["accepted"] + counts["rejected"]
    print(f"  the integrator's loop alone: {best:.3f} s (best of 3), {t_end / best:.3g}x "
          f"real time; {counts['accepted']} accepted and {counts['rejected']} rejected "
          f"steps, {counts['rhs']} right-hand sides ({counts['rhs'] / max(steps, 1):.2f} a "
          f"step), {counts['jacobians']} Jacobians, {counts['factorisations']} LU "
          f"factorisations, {counts['events']} events; {1e6 * best / max(steps, 1):.1f} us "
          "a step")
    return best


def stability_map(model: BlockModel, roles: BrakingRoles, speed: float, size: int,
                  t_end: float) -> None:
    """The (k_p, f_B) map by batched linear analysis against simulating each point."""
    from lgdyn.analysis.parameter_map import parameter_map
    from lgdyn.analysis.sweep import Sweep

    gain = f"{roles.antiskid}.proportional_gain"
    bandwidth = f"{roles.antiskid}.filter_frequency"
    base = model.blocks[roles.antiskid]
    k_p = float(np.asarray(base.proportional_gain))  # type: ignore[attr-defined]
    x = Sweep.linspace(gain, 0.5 * k_p, 2.0 * k_p, size)
    y = Sweep.linspace(bandwidth, 10.0, 50.0, size)
    braking = model.with_values({f"{roles.antiskid}.brake_onset": 0.0})
    start = time.perf_counter()
    linear = parameter_map(braking, x, y, speed)
    linear_seconds = time.perf_counter() - start
    start = time.perf_counter()
    verdicts = []
    for gx in x.values:
        for gy in y.values:
            point = braking.with_values({gain: float(gx), bandwidth: float(gy)})
            history = simulate(point, speed, t_end, {f"{roles.structure}.bending_rate": 0.05},
                               samples=int(1000 * t_end) + 1, rtol=MATCH_RTOL,
                               atol=MATCH_RTOL * 1e-2, solver="radau5",
                               watch=[roles.walk_state], forces=False)
            _, ext_y = history.turning_points(roles.walk_state)[0]
            swings = np.abs(np.diff(np.asarray(ext_y)))
            late = swings[len(swings) // 2:]
            early = swings[:len(swings) // 2]
            verdicts.append(bool(late.size and early.size and late.mean() > early.mean()))
    simulated_seconds = time.perf_counter() - start
    agree = float(np.mean(np.array(verdicts).reshape(size, size) == linear.unstable))
    print(f"(k_p, f_B) map, {size} x {size} points at {speed:g} m/s: batched linear analysis "
          f"{linear_seconds:.2f} s, one {t_end:g} s simulation per point {simulated_seconds:.2f}"
          f" s: {simulated_seconds / linear_seconds:.3g}x; verdicts agree on {100 * agree:.0f} "
          f"% of the points (growing swings against a root in the right half-plane)")


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("config", nargs="?", default=str(ROOT / "examples" /
                                                         "braking_strut.toml"))
    parser.add_argument("--t-end", type=float, default=4.0)
    parser.add_argument("--set", action="append", default=[])
    parser.add_argument("--rtols", default="1e-5,1e-6,1e-7",
                        help="scipy's rtols, comma-separated (atol = rtol / 100)")
    parser.add_argument("--methods", default="Radau,BDF,LSODA")
    parser.add_argument("--map", type=int, default=0,
                        help="also time the (k_p, f_B) stability map on N x N points")
    parser.add_argument("--map-t-end", type=float, default=1.0)
    parser.add_argument("--skip-scipy", action="store_true")
    args = parser.parse_args()
    config = load_config(args.config, args.set)
    speed = float(config.speed)  # type: ignore[arg-type]
    roles = find_roles(config.model, speed)  # type: ignore[arg-type]
    model = with_disturbance(config.model, roles)  # type: ignore[arg-type]
    samples = int(1000 * args.t_end) + 1

    def ours(rtol: float) -> tuple[float, Integration]:
        start = time.perf_counter()
        result = integrate(model, roles, speed=speed, t_end=args.t_end, samples=samples,
                           rtol=rtol, atol=rtol * 1e-2)
        return time.perf_counter() - start, result

    first, _ = ours(MATCH_RTOL)
    best = math.inf
    for _ in range(3):
        seconds, run = ours(MATCH_RTOL)
        best = min(best, seconds)
    print(f"{args.config}: {len(run.state_names)} states, t_end {args.t_end:g} s, "
          f"status {run.status}")
    print(f"first run (compile or numba-cache load, and the run): {first:.2f} s; "
          f"one-time cost {first - best:.2f} s")
    work(model, roles, speed, args.t_end, samples)
    _, reference = ours(REFERENCE_RTOL)
    columns = [run.state_names.index(roles.walk_state),
               run.state_names.index(f"{roles.aircraft}.speed")]
    ours_error = error(run, reference, columns)
    print(f"lgdyn brake (compiled Radau IIA, rtol {MATCH_RTOL:g}): {best:.3f} s (best of 3), "
          f"{run.steps} steps, error {ours_error:.2e}, {args.t_end / best:.3g}x real time")

    if args.map:
        stability_map(model, roles, speed, args.map, args.map_t_end)
    if args.skip_scipy:
        return
    compiled = CompiledModel(before_braking(model, roles.antiskid, roles.wheel, speed,
                                            (roles.tire, roles.brake)), speed)
    for method in args.methods.split(","):
        points = []
        for rtol in (float(r) for r in args.rtols.split(",")):
            compiled.rhs_calls = 0
            start = time.perf_counter()
            result = integrate_scipy(model, roles, speed=speed, t_end=args.t_end,
                                     samples=samples, rtol=rtol, atol=rtol * 1e-2,
                                     compiled=compiled, method=method)
            seconds = time.perf_counter() - start
            err = error(result, reference, columns)
            points.append((err, seconds))
            print(f"  scipy {method} rtol {rtol:g}: {seconds:.2f} s, error {err:.2e}, "
                  f"{result.status}, {result.steps} f evaluations")
        finite = sorted(p for p in points if math.isfinite(p[0]) and p[0] > 0.0)
        below = [p for p in finite if p[0] <= ours_error]
        above = [p for p in finite if p[0] > ours_error]
        if below and above:
            (e1, t1), (e2, t2) = above[0], below[-1]
            w = (math.log(ours_error) - math.log(e1)) / (math.log(e2) - math.log(e1))
            matched = math.exp(math.log(t1) + w * (math.log(t2) - math.log(t1)))
            print(f"scipy {method} at equal accuracy: {matched:.2f} s, "
                  f"{matched / best:.3g}x lgdyn's time")
        elif below:
            slowest = min(t for _, t in below)
            print(f"scipy {method}: every run is at least as accurate as lgdyn's; the fastest "
                  f"takes {slowest:.2f} s, {slowest / best:.3g}x lgdyn's time")
        else:
            fastest = min(t for _, t in finite) if finite else math.nan
            print(f"scipy {method}: no run reaches lgdyn's accuracy {ours_error:.2e}; its "
                  f"fastest less accurate run takes {fastest:.2f} s "
                  f"({fastest / best:.3g}x lgdyn's time, a lower bound)")


if __name__ == "__main__":
    main()
