"""Benchmark: the truck gear's eigen-analysis over a 200-point speed sweep, and its 10 mph
stop, after compilation, against the baselines a skilled user would pick.

Run with ``python benchmarks/bench_bogie.py`` (``examples/bogie_chatter.toml``).  All
timed in this run, on one thread:

* the one-time compile of the model's equations (``system.codegen``; a numba cache hit
  where ``LGDYN_CACHE_DIR`` holds them already): the first build's time less the second's;
* **the sweep**: 200 speeds from 2 to 80 m/s at the clamp forces of the example's 4 %
  slip point at 10 mph (a stop at constant brake pressure; the stop below keeps rolling
  at them down to 0.45 m/s).  lgdyn: at each speed Newton's method on the quasi-steady
  states (the speed held) with the compiled exact Jacobian (complex step), warm-started
  from the previous speed (from 4.47 m/s up, then from 4.47 m/s down), then
  ``numpy.linalg.eigvals`` of that Jacobian.  Baseline: ``scipy.optimize.root``
  (``hybr``, its own finite-difference Jacobian) on the same compiled right-hand side,
  warm-started alike, a forward finite-difference Jacobian, and ``scipy.linalg.eigvals``.
  Accuracy: the largest relative difference of the least-damped chatter root between
  the two, and each against lgdyn's NumPy path (``BlockModel.linearise``, its operating
  point continued in speed by Newton with the exact Jacobian) at five speeds from 5.9 m/s
  (below about 4 m/s that continuation from the braking point lands on spurious
  branches, docs/bogie_chatter.md);
* **the 10 mph stop**: seed 000's Fig 11 run (docs/bogie_chatter.md: the structural
  damping halved, both linings at mu' = -0.007 s/m, the clamp forces of the 4 % slip
  point at 10 mph held, a 3 kN m brake-torque pulse at the stop's midpoint), 4.47 m/s
  to 0.45 m/s (the slip ratio is singular at rest), after the compile: lgdyn's
  ``simulate`` (compiled Dormand-Prince 5(4), and compiled Radau IIA with the exact
  compiled Jacobian) against real time, and scipy's ``solve_ivp`` (``Radau`` with the
  same compiled exact Jacobian, ``DOP853``, ``RK45``) on the same compiled right-hand
  side at the rtols bracketing lgdyn's accuracy (the largest error of the pivot's
  fore-aft deflection, against lgdyn's Dormand-Prince at rtol 1e-11).

The sweep's model and the stop's are one compiled kernel: both carry the pulse blocks
(the sweep's pulse of zero moment), so the compile is paid once.

``python benchmarks/bench_bogie.py --only stop`` is the short mode (a minute warm, for
timing on an idle machine): the compile, the sweep and its scipy baseline, and the stop
with lgdyn's Dormand-Prince only (its real-time factor, wall and CPU, the best of
:data:`REPEATS` runs, with and without the force outputs, and the solver's step count)
against scipy's ``DOP853`` and ``RK45`` at rtol 1e-8; the implicit solvers (lgdyn's
Radau IIA, whose callbacks compile at its first run, and scipy's ``Radau``, a minute)
are left to the full run.
"""

from __future__ import annotations

import argparse
import time
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import scipy.linalg
import scipy.optimize
from scipy.integrate import solve_ivp

from lgdyn.analysis.bogie import fixed_clamp, halved_damping, with_torque_pulse
from lgdyn.analysis.braking import CompiledModel
from lgdyn.io.blocks import parse_general
from lgdyn.simulation.simulate import simulate
from lgdyn.system.evaluation import Evaluator

ROOT = Path(__file__).parents[1]
EXAMPLE = ROOT / "examples" / "bogie_chatter.toml"
SPEEDS = np.linspace(2.0, 80.0, 200)
STOP_SPEED = 4.4704  # 10 mph
STOP_END = 0.45      # m/s: the slip ratio is singular at rest
HIGH_SLOPE = -0.007  # s/m: the Fig 11 run's lining slope (docs/bogie_chatter.md)
PULSE = (3.0e3, 0.02)  # N m on each axle's brakes (5 % of its brake torque), s
REPEATS = 3  # the short mode's timed runs of each solver (the best is reported)


def chatter_root(values: np.ndarray) -> complex:
    """The least-damped root between 1 and 60 Hz."""
    band = values[(values.imag > 2 * np.pi) & (values.imag < 2 * np.pi * 60)]
    return complex(band[np.argmax(band.real)])


def steady_states(compiled: CompiledModel, x: np.ndarray, speed_index: int) -> list[int]:
    """The states solved for at each speed: all but the speed and any whose rate depends
    on none of them (the distance run, whose rate is the speed)."""
    jacobian = compiled.jacobian(0.0, x)
    candidates = [k for k in range(x.size) if k != speed_index]
    return [k for k in candidates if np.any(jacobian[k, candidates] != 0.0)]


def passes(start_speed: float) -> list[list[int]]:
    """The sweep's order: from the start speed up to 80 m/s, and from it down to 2 m/s,
    each pass warm-started from the braking point's states."""
    up = [int(k) for k in np.flatnonzero(start_speed <= SPEEDS)]
    down = [int(k) for k in np.flatnonzero(start_speed > SPEEDS)[::-1]]
    return [up, down]


def predict(compiled: CompiledModel, x: np.ndarray, speed_index: int, speed: float) -> None:
    """Move ``x`` to ``speed`` in place, the wheels' spins scaled with it (the slip ratios
    kept): a step of the speed alone would leave the wheels spinning for the old speed,
    a slip far off the solution at low speeds, where Newton's method then diverges."""
    spins = [k for k, n in enumerate(compiled.names) if n.endswith(".spin_rate")]
    x[spins] *= speed / x[speed_index]
    x[speed_index] = speed


def lgdyn_sweep(compiled: CompiledModel, start: np.ndarray, speed_index: int
                ) -> list[complex]:
    others = steady_states(compiled, start, speed_index)
    roots: list[complex] = [0j] * SPEEDS.size
    for order in passes(float(start[speed_index])):
        x = start.copy()
        for k in order:
            predict(compiled, x, speed_index, float(SPEEDS[k]))
            for _ in range(30):
                residual = compiled.rhs(0.0, x)[others]
                jacobian = compiled.jacobian(0.0, x)
                step = np.linalg.solve(jacobian[np.ix_(others, others)], residual)
                x[others] -= step
                if np.max(np.abs(step) / (1.0 + np.abs(x[others]))) < 1e-13:
                    break
            else:
                raise RuntimeError(f"Newton did not converge at {SPEEDS[k]:.3f} m/s")
            roots[k] = chatter_root(np.linalg.eigvals(compiled.jacobian(0.0, x)))
            STATES[k] = x.copy()
    return roots


#: The lgdyn sweep's steady states by speed index (for the NumPy check).
STATES: dict[int, np.ndarray] = {}


def scipy_sweep(compiled: CompiledModel, start: np.ndarray, speed_index: int) -> list[complex]:
    others = steady_states(compiled, start, speed_index)
    roots: list[complex] = [0j] * SPEEDS.size
    for order in passes(float(start[speed_index])):
        x = start.copy()

        def full(z: np.ndarray, x: np.ndarray = x) -> np.ndarray:
            state = x.copy()
            state[others] = z
            return state

        for k in order:
            predict(compiled, x, speed_index, float(SPEEDS[k]))
            solution = scipy.optimize.root(lambda z: compiled.rhs(0.0, full(z))[others],
                                           x[others], method="hybr", tol=1e-13)
            if not solution.success:
                raise RuntimeError(f"scipy root failed at {SPEEDS[k]:.3f} m/s: "
                                   f"{solution.message}")
            x[others] = solution.x
            f0 = compiled.rhs(0.0, x)
            jacobian = np.empty((x.size, x.size))
            for j in range(x.size):
                h = 1e-7 * max(1.0, abs(x[j]))
                shifted = x.copy()
                shifted[j] += h
                jacobian[:, j] = (compiled.rhs(0.0, shifted) - f0) / h
            roots[k] = chatter_root(scipy.linalg.eigvals(jacobian))
    return roots


def timed(function: Any, *args: Any) -> tuple[float, Any]:
    """Wall time [s] and the result; the CPU time of the call in :data:`CPU` (on a shared,
    loaded machine the wall time is several times the CPU time)."""
    begin, cpu = time.perf_counter(), time.process_time()
    result = function(*args)
    CPU[0] = time.process_time() - cpu
    return time.perf_counter() - begin, result


#: The process CPU time of the last :func:`timed` call [s].
CPU = [0.0]


def main(only: str | None = None) -> None:
    """The whole benchmark, or with ``only="stop"`` the short mode (module docstring)."""
    short = only == "stop"
    model, speed, _ = parse_general(tomllib.loads(EXAMPLE.read_text()))
    assert speed is not None
    sweep_model = with_torque_pulse(fixed_clamp(model, STOP_SPEED), 0.0, 1.0, PULSE[1])
    first, compiled = timed(CompiledModel, sweep_model, STOP_SPEED)
    first_cpu = CPU[0]
    second, compiled = timed(CompiledModel, sweep_model, STOP_SPEED)
    print(f"compile (first build {first:.2f} s less second {second:.2f} s): "
          f"{first - second:.2f} s wall, {first_cpu - CPU[0]:.2f} s CPU")
    rhs_first, _ = timed(compiled.rhs, 0.0, compiled.start)
    rhs_cpu = CPU[0]
    rhs_second, _ = timed(compiled.rhs, 0.0, compiled.start)
    print(f"  the right-hand side's kernel (numba compiles it on its first call, or loads it "
          f"from its cache), first call less second: {rhs_first - rhs_second:.2f} s wall, "
          f"{rhs_cpu - CPU[0]:.2f} s CPU")
    jacobian_first, _ = timed(compiled.jacobian, 0.0, compiled.start)
    jacobian_cpu = CPU[0]
    jacobian_second, _ = timed(compiled.jacobian, 0.0, compiled.start)
    print(f"  the Jacobian's kernel, first call less second: "
          f"{jacobian_first - jacobian_second:.2f} s wall, {jacobian_cpu - CPU[0]:.2f} s CPU")
    speed_index = compiled.names.index("aircraft.speed")
    lgdyn_sweep(compiled, compiled.start, speed_index)  # warm the callables
    ours_time, ours = timed(lgdyn_sweep, compiled, compiled.start, speed_index)
    ours_cpu = CPU[0]
    theirs_time, theirs = timed(scipy_sweep, compiled, compiled.start, speed_index)
    theirs_cpu = CPU[0]
    gap = max(abs(a - b) / abs(a) for a, b in zip(ours, theirs, strict=True))
    # The NumPy path's own Jacobian (Evaluator, complex step) at the sweep's states.
    # BlockModel.linearise's operating-point continuation is not used: from the 4.47 m/s
    # guess it lands on a spurious branch (a wheel at -1858 rad/s) from 21.6 m/s up.
    evaluator = Evaluator(sweep_model.diagram())
    order = [evaluator.state_names.index(n) for n in compiled.names]
    checks = []
    for k in (0, 50, 100, 150, 199):
        state = np.empty(len(order))
        state[order] = STATES[k]
        reference = chatter_root(np.linalg.eigvals(evaluator.linearise(state).matrix))
        checks.append((abs(ours[k] - reference) / abs(reference),
                       abs(theirs[k] - reference) / abs(reference)))
    print(f"sweep of {SPEEDS.size} speeds: lgdyn {ours_time:.3f} s wall ({ours_cpu:.3f} s "
          f"CPU), scipy root + finite differences + eigvals {theirs_time:.3f} s wall "
          f"({theirs_cpu:.3f} s CPU): {theirs_cpu / ours_cpu:.1f}x on CPU time")
    print(f"  chatter root, lgdyn vs scipy: {gap:.1e}; against the NumPy Evaluator's "
          f"Jacobian at the sweep's states, 5 speeds: lgdyn {max(c[0] for c in checks):.1e}, "
          f"scipy {max(c[1] for c in checks):.1e}")

    fixed = fixed_clamp(halved_damping(model, HIGH_SLOPE), STOP_SPEED)
    stop = CompiledModel(fixed, STOP_SPEED)
    deceleration = abs(stop.rhs(0.0, stop.start)[speed_index])
    t_end = (STOP_SPEED - STOP_END) / deceleration
    stop_model = with_torque_pulse(fixed, PULSE[0], 0.5 * STOP_SPEED / deceleration, PULSE[1])
    stop = CompiledModel(stop_model, STOP_SPEED)
    samples = np.linspace(0.0, t_end, 401)
    column = stop.names.index("gear.fore_aft")

    def run(solver: str, rtol: float, atol: float) -> Any:
        return simulate(stop_model, STOP_SPEED, t_end, {}, samples=401, rtol=rtol, atol=atol,
                        events=False, solver=solver)

    reference = run("dopri5", 1e-11, 1e-14)
    truth = np.asarray(reference.signal("gear.fore_aft")).reshape(-1)
    scale = np.max(np.abs(truth - truth[0]))
    print(f"10 mph stop, {t_end:.3f} s simulated (reference: lgdyn dopri5 rtol 1e-11, "
          f"{reference.status}); errors: max |x - x_ref| / max |x_ref - x_ref(0)|")
    if short:
        short_stop(stop_model, stop, t_end, samples, truth, scale)
        return
    for solver in ("dopri5", "radau5"):
        warm_time, _ = timed(run, solver, 1e-8, 1e-11)  # compile and warm
        print(f"  lgdyn simulate {solver}: first run {warm_time:.2f} s wall, {CPU[0]:.2f} s "
              "CPU (with any compile of its solver's callbacks)")
        ours_time, history = timed(run, solver, 1e-8, 1e-11)
        ours_cpu = CPU[0]
        ours_error = float(np.max(np.abs(np.asarray(history.signal("gear.fore_aft"))
                                         .reshape(-1) - truth)) / scale)
        print(f"  lgdyn simulate {solver} rtol 1e-8: {ours_time:.3f} s wall, {ours_cpu:.3f} s "
              f"CPU ({t_end / ours_cpu:.2f}x real time on CPU), {int(np.sum(history.steps))} "
              f"steps, error {ours_error:.1e}")
    # scipy's solvers meet the pulse's discontinuities as they come (no breakpoints)
    for method in ("Radau", "DOP853", "RK45"):
        for rtol in (1e-6, 1e-8):
            options = {"jac": stop.jacobian} if method == "Radau" else {}
            spent, solution = timed(lambda m=method, r=rtol, o=options: solve_ivp(
                stop.rhs, (0.0, t_end), stop.start, method=m, rtol=r, atol=1e-11 * r / 1e-8,
                t_eval=samples, **o))
            error = float(np.max(np.abs(solution.y[column] - truth)) / scale) \
                if solution.success else float("inf")
            print(f"  scipy {method} rtol {rtol:.0e}: {spent:.3f} s wall, {CPU[0]:.3f} s CPU "
                  f"({t_end / CPU[0]:.2f}x real time on CPU), error {error:.1e}")


def best_of(function: Any) -> tuple[float, float, Any]:
    """The least wall and the least CPU time [s] of :data:`REPEATS` calls, and the last
    result."""
    walls, cpus = [], []
    for _ in range(REPEATS):
        wall, result = timed(function)
        walls.append(wall)
        cpus.append(CPU[0])
    return min(walls), min(cpus), result


def short_stop(stop_model: Any, stop: CompiledModel, t_end: float, samples: np.ndarray,
               truth: np.ndarray, scale: float) -> None:
    """The short mode's stop: lgdyn's Dormand-Prince (with and without the force outputs)
    and scipy's explicit solvers at rtol 1e-8, the best of :data:`REPEATS` each."""
    column = stop.names.index("gear.fore_aft")

    def error(values: np.ndarray) -> float:
        return float(np.max(np.abs(values - truth)) / scale)

    for forces in (True, False):
        def run(forces: bool = forces) -> Any:
            return simulate(stop_model, STOP_SPEED, t_end, {}, samples=samples.size,
                            rtol=1e-8, atol=1e-11, events=False, solver="dopri5",
                            forces=forces)

        first, _ = timed(run)
        wall, cpu, history = best_of(run)
        work = {k: int(np.sum(v)) for k, v in (history.statistics or {}).items()}
        print(f"  lgdyn simulate dopri5 rtol 1e-8, force outputs {'on' if forces else 'off'}: "
              f"{wall:.3f} s wall, {cpu:.3f} s CPU (best of {REPEATS}; first run "
              f"{first:.2f} s wall): {t_end / wall:.2f}x real time in wall time, "
              f"{t_end / cpu:.2f}x in CPU; error "
              f"{error(np.asarray(history.signal('gear.fore_aft')).reshape(-1)):.1e}")
        solve = history.solve_seconds or float("nan")
        print(f"    solver's work: {work.get('accepted', 0)} accepted and "
              f"{work.get('rejected', 0)} rejected steps, {work.get('rhs', 0)} right-hand "
              f"sides; its compiled loop {solve:.3f} s wall (the last run), "
              f"{1e6 * solve / max(work.get('rhs', 1), 1):.1f} us per right-hand side")
    for method in ("DOP853", "RK45"):
        wall, cpu, solution = best_of(lambda m=method: solve_ivp(
            stop.rhs, (0.0, t_end), stop.start, method=m, rtol=1e-8, atol=1e-11,
            t_eval=samples))
        failed = "" if solution.success else f" (failed: {solution.message})"
        print(f"  scipy {method} rtol 1e-8 (same compiled right-hand side): {wall:.3f} s "
              f"wall, {cpu:.3f} s CPU (best of {REPEATS}): {t_end / wall:.2f}x real time in "
              f"wall time; {solution.nfev} right-hand sides, error "
              f"{error(solution.y[column]):.1e}{failed}")


def arguments() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--only", choices=("stop",), default=None,
                        help="the short mode: the sweep and the 10 mph stop with its "
                             "explicit baselines (no implicit solvers)")
    return parser.parse_args()


if __name__ == "__main__":
    main(arguments().only)
