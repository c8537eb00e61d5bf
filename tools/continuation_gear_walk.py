"""The gear-walk limit cycles against the anti-skid's proportional gain (issue 12 item 8).

    python tools/continuation_gear_walk.py [--points 30] [--max-step 300] [--first-step 0.3]
                                           [--check 1] [--png FILE]

examples/gear_walk.toml at its steady braking point at 60 m/s (the speed and the latch
frozen, as ``lgdyn continue --param antiskid.proportional_gain`` freezes them): the Hopf
point in k_p is located on the equilibrium branch from 24000 to 25500 N, the branch of
cycles is followed from it (NumPy field, 40 intervals of degree 4, the command's first
step 0.3 in the SI norm, grown where the first cycle does not converge), and one cycle
of the branch (``--check``) is checked against a time simulation of the same frozen
field: scipy's Radau (rtol 1e-10, atol 1e-12, the field's exact Jacobian) from the
cycle's first node over one period.  The cycles are unstable (the Hopf point is
subcritical), so the check integrates one period, where the unstable multiplier
(1 + 2e-6 there) does not grow a departure beyond the integrator's error.  Prints the
Hopf point, a table of the branch (with the PID force ``F_ABS``'s range over each cycle:
the single-acting brake's ``min(0, F_ABS)`` acts where it reaches 0, and a cycle that
reaches it is not smooth), and per state the cycle's peak-to-peak against the
simulation's with the simulation's return to its start, relative to the peak-to-peak.
``--png`` draws the branch: the brake force's peak-to-peak against k_p, the equilibria
(amplitude 0) stable or unstable, the Hopf point, and each cycle stable or unstable.
Slow: about 11 s a cycle on the shared 2-core machine, 9 to 13 min for the Radau
period.  Exit status 1 where the check exceeds its tolerance (TOLERANCE).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from lgdyn.analysis.continuation.arclength import ArclengthOptions
from lgdyn.analysis.continuation.branch import Bifurcation, ContinuationResult
from lgdyn.analysis.continuation.collocation import Orbit
from lgdyn.analysis.continuation.equilibria import continue_equilibria
from lgdyn.analysis.continuation.field import VectorField, model_field
from lgdyn.analysis.continuation.periodic import (
    CycleBranch,
    CycleOptions,
    CyclePoint,
    continue_cycles,
)
from lgdyn.analysis.loop import require_braking
from lgdyn.io.config import load_config
from lgdyn.system.equilibrium import OperatingPoint
from lgdyn.system.evaluation import Evaluator
from lgdyn.system.model import BlockModel

ROOT = Path(__file__).resolve().parents[1]
GAIN = "antiskid.proportional_gain"
SPEED = 60.0                         # [m/s], the example's [run] speed
LOW, HIGH = 24000.0, 25500.0         # [N], the equilibrium range around the Hopf point
                                     # (24653.25 N since stop 20's recalibration)
#: The check's tolerance on the peak-to-peak amplitudes and the return, relative to the
#: peak-to-peak: the collocation's error on 40 intervals of this smooth cycle (the
#: integrator's, at rtol 1e-10, is far below).
TOLERANCE = 1e-5
SHOWN = ("antiskid.brake_force", "wheel.spin_rate", "antiskid.integral",
         "airframe.attachment")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=30, help="cycles on the branch")
    parser.add_argument("--max-step", type=float, default=300.0,
                        help="largest arclength step, SI norm (the command's: 0.02 of the "
                             "range 15000-30000)")
    parser.add_argument("--first-step", type=float, default=0.3,
                        help="first arclength step, SI norm (the command's: 0.3)")
    parser.add_argument("--check", type=int, default=1,
                        help="index of the cycle checked by Radau (-1: none)")
    parser.add_argument("--png", type=Path, default=None, help="draw the branch to FILE")
    args = parser.parse_args()
    started = time.perf_counter()
    model = require_braking(load_config(ROOT / "examples" / "gear_walk.toml").model)
    field = model_field(model, [GAIN], speed=SPEED, values={GAIN: LOW})
    equilibria = continue_equilibria(field, LOW, HIGH,
                                     options=ArclengthOptions(step=0.1, max_step=0.5))
    hopf = next(b for b in equilibria.bifurcations if b.type == "hopf")
    print(f"hopf at k_p = {hopf.parameter:.8f} N, {hopf.frequency_hz:.6f} Hz "
          f"({time.perf_counter() - started:.0f} s)")
    options = CycleOptions(ntst=40, step=args.first_step, max_step=args.max_step,
                           max_points=args.points, trivial_tolerance=1e-2)
    branch = continue_cycles(field, hopf, 30000.0, options)
    print(f"cycles: {len(branch.points)} points, {branch.end_reason}: {branch.message} "
          f"({time.perf_counter() - started:.0f} s)")
    names = field.state_names
    columns = [names.index(name) for name in SHOWN]
    steady = model.operating_point(SPEED)      # the frozen states' values (speed, latch)
    print("k_p [N]          period [s]     " + "  ".join(f"ptp {n:>22s}" for n in SHOWN)
          + "  stable  max|mu|      |mu_trivial-1|  F_ABS min, max [N]")
    for point in branch.points:
        ptp = point.orbit.peak_to_peak
        low, high = _pid_force(model, steady, point, names)
        print(f"{point.parameter:.6f}  {point.orbit.period:.9e}  "
              + "  ".join(f"{ptp[i]:26.6e}" for i in columns)
              + f"  {point.stable!s:6s}  {np.max(np.abs(point.floquet.multipliers)):.9f}"
              f"  {point.floquet.trivial_error:.2e}  {low:10.2f} {high:10.2f}")
    for bifurcation in branch.bifurcations:
        print(f"{bifurcation.type} at k_p = {bifurcation.parameter:.8f}")
    integral = np.concatenate([p.orbit.nodes[names.index("antiskid.integral")]
                               for p in branch.points])
    print(f"the anti-skid's integral over the branch: {integral.min():.6e} to "
          f"{integral.max():.6e} (the anti-windup switches at 0)")
    if args.png is not None:
        _draw(args.png, equilibria, hopf, branch, names.index(SHOWN[0]))
        print(f"figure: {args.png}")
    if 0 <= args.check < len(branch.points):
        worst = _check(field, branch.points[args.check].orbit, names)
        print(f"worst relative difference {worst:.2e} (tolerance {TOLERANCE:g})")
        if not worst <= TOLERANCE:
            sys.exit(1)


def _pid_force(model: BlockModel, steady: OperatingPoint, point: CyclePoint,
               names: tuple[str, ...]) -> tuple[float, float]:
    """The least and largest PID force ``F_ABS`` [N] over a cycle's nodes: the
    single-acting ``min(0, F_ABS)`` acts where it reaches 0.  The frozen states (the
    speed and the latch) at the braking point ``steady``'s values (``k_p`` does not move
    them)."""
    evaluator = Evaluator(model.with_values({GAIN: point.parameter}).diagram())
    full = np.empty((len(evaluator.state_names), point.orbit.nodes.shape[1]))
    for i, name in enumerate(evaluator.state_names):
        full[i] = point.orbit.nodes[names.index(name)] if name in names else \
            steady.states[steady.state_names.index(name)]
    signals = evaluator.evaluate(0.0, full).signals
    force = np.real(np.asarray(signals[("antiskid", "antiskid_force")]))
    return float(force.min()), float(force.max())


def _draw(path: Path, equilibria: ContinuationResult, hopf: Bifurcation,
          branch: CycleBranch, column: int) -> None:
    """The bifurcation diagram: the brake force's peak-to-peak [N] against k_p [N]."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    points = equilibria.branches[0].points
    gains = np.array([p.parameter for p in points], dtype=float)
    steady = np.array([p.stable for p in points])
    gain = float(np.ravel(hopf.parameter)[0])
    # one loss of stability, at the Hopf point: the line is drawn stable up to it and
    # unstable beyond (the branch's points are too sparse to show where it changes)
    if not (np.all(steady[gains < gain]) and not np.any(steady[gains > gain])):
        raise SystemExit("the equilibria change stability elsewhere than at the Hopf point")
    axes.plot([gains.min(), gain], [0.0, 0.0], "-", color="tab:blue", lw=2.5,
              label="straight braking, stable")
    axes.plot([gain, gains.max()], [0.0, 0.0], "--", color="tab:red", lw=2.5,
              label="straight braking, unstable (gear walk grows)")
    cycles = np.array([p.parameter for p in branch.points])
    ptp = np.array([p.orbit.peak_to_peak[column] for p in branch.points])
    stable = np.array([p.stable for p in branch.points])
    if np.any(stable):
        axes.plot(cycles[stable], ptp[stable], "o", color="tab:green", ms=5,
                  label="limit cycle, stable")
    if np.any(~stable):
        axes.plot(cycles[~stable], ptp[~stable], "o--", color="tab:red", mfc="white", ms=5,
                  label="limit cycle, unstable (one Floquet multiplier > 1)")
    axes.plot([gain], [0.0], "k*", ms=14, zorder=5,
              label=f"Hopf point, k_p = {gain:.2f} N, {hopf.frequency_hz or np.nan:.2f} Hz")
    span = max(cycles.max(), gain) - cycles.min()
    axes.set_xlim(cycles.min() - 0.3 * span, max(cycles.max(), gain) + 0.6 * span)
    axes.set_xlabel("anti-skid proportional gain k_p [N]")
    axes.set_ylabel("brake force, peak to peak [N]")
    axes.set_title("Gear walk at 60 m/s (examples/gear_walk.toml, speed frozen):\n"
                   "cycles born at the Hopf point")
    axes.grid(True, alpha=0.3)
    axes.legend(loc="best", fontsize=8)
    figure.savefig(path, dpi=130)
    plt.close(figure)


def _check(field: VectorField, orbit: Orbit, names: tuple[str, ...]) -> float:
    """One period of Radau from the cycle's first node against the cycle: the worst
    relative difference of a peak-to-peak amplitude or of the return."""
    lam = orbit.parameters[:, None]
    start = orbit.nodes[:, 0]
    period = orbit.period

    def rate(_: float, x: np.ndarray) -> np.ndarray:
        return field.rhs(x[:, None], lam)[:, 0]

    def jacobian(_: float, x: np.ndarray) -> np.ndarray:
        return field.jacobian(x[:, None], lam)[:, :, 0]

    began = time.perf_counter()
    solution = solve_ivp(rate, (0.0, period), start, method="Radau", jac=jacobian,
                         rtol=1e-10, atol=1e-12, dense_output=True)
    simulated = solution.sol(np.linspace(0.0, period, 2001))
    print(f"Radau over one period at k_p = {float(lam[0, 0]):.6f}: status {solution.status}, "
          f"{solution.nfev} evaluations, {time.perf_counter() - began:.0f} s")
    ptp = orbit.peak_to_peak
    worst = 0.0
    for i, name in enumerate(names):
        if ptp[i] <= 1e-15 * max(1.0, abs(start[i])):
            continue          # a state the cycle leaves at rest (to rounding: the bristle)
        difference = (np.ptp(simulated[i]) - ptp[i]) / ptp[i]
        returned = (solution.y[i, -1] - start[i]) / ptp[i]
        print(f"  {name:34s} ptp {ptp[i]:.6e}  simulated {np.ptp(simulated[i]):.6e}  "
              f"relative {difference: .2e}  return {returned: .2e}")
        worst = max(worst, abs(difference), abs(returned))
    return worst


if __name__ == "__main__":
    main()
