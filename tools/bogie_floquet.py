"""A parametric (Mathieu) resonance of the truck's sideways modes, driven by the chatter
(issue 11 item 1, Fig 11's lateral mix; docs/bogie_chatter.md, "A parametric resonance?").

``python tools/bogie_floquet.py chart`` (NumPy, a few minutes): the Floquet multipliers
of the linearisation about the near-neutral chatter orbit at the stop's midpoint (Fig
11's conditions, the speed held), for the symmetric truck (``bending_coupling = 0``),
against the tires' footprint spring ``K_1`` and, to bring the sideways mode toward the
principal tongue (it stops at 5.9 Hz), the strut's lateral stiffness; the orbit's
fore-aft amplitude from 0 to 40 mm (the Fig 11 run's is 2.92 mm).  Writes
``docs/bogie_floquet.png``.

``check``: the monodromy's step convergence, and against scipy's Radau on the
variational equation (slow: unfinished after 16 minutes on the loaded machine).

``runs`` (compiled; the first run compiles the footprint model, several minutes): the
nonlinear Fig 11 stop with ``K_1`` over its plausible range, the truck symmetric and
seeded with 1 um of lateral deflection, and a long run at the stop's midpoint speed
(the aircraft made heavy) from the chatter orbit, against the Floquet growth rates.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scipy.integrate

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
import bogie_chatter as page  # the page's model builders and Fig 11 settings

from lgdyn.analysis.bogie import (
    ChatterOrbit,
    chatter_orbit,
    fixed_clamp,
    halved_damping,
    magnus_monodromy,
    orbit_floquet,
    with_torque_pulse,
)
from lgdyn.system.model import BlockModel

DOCS = Path(page.__file__).resolve().parent
#: The Fig 11 run's chatter after the pulse: fore-aft half peak-to-peak [m]
#: (docs/bogie_chatter.md, the pulse response table).
MEASURED_AMPLITUDE = 2.92e-3
AMPLITUDES = (0.0, 1e-3, 2.92e-3, 1e-2, 2e-2, 4e-2)
#: Footprint springs [N/m]: the plausible 0.7-2.0 MN/m and below.
FOOTPRINTS = (3.0e6, 2.5e6, 2.0e6, 1.75e6, 1.5e6, 1.25e6, 1.0e6, 8.5e5, 7.0e5, 5.0e5,
              3.5e5, 2.5e5, 1.8e5, 1.5e5, 1.2e5)
#: The strut's lateral and roll stiffness scaled down (K_1 = 1.5 MN/m) to bring the
#: sideways mode through half the chatter's frequency (the principal tongue).
SOFTENING = (0.5, 0.3, 0.2, 0.12, 0.08, 0.05, 0.035, 0.025, 0.018, 0.012, 0.006, 0.003)
STEPS = 64


def fig11(lateral_stiffness: float | None, softening: float = 1.0,
          symmetric: bool = True) -> BlockModel:
    """Fig 11's conditions with Moreland's footprint spring ``K_1`` (``None``: the
    stateless law), the strut's lateral and roll stiffness times ``softening``, the
    bending axes square (``symmetric``) or the example's."""
    model = (page.load()[0] if lateral_stiffness is None
             else page.with_footprints(lateral_stiffness))
    values = {}
    if symmetric:
        values["gear.bending_coupling"] = 0.0
    if softening != 1.0:
        for key in ("lateral_stiffness", "roll_stiffness"):
            values[f"gear.{key}"] = softening * float(model.value(f"gear.{key}"))
    return halved_damping(model.with_values(values), page.HIGH_SLOPE)


def sideways_root(orbit: ChatterOrbit) -> complex:
    """The lowest-frequency oscillatory sideways root of the frozen linearisation (its
    eigenvector's lateral, roll and yaw rates larger than its fore-aft ones): the truck's
    lowest sideways mode, the one the hypothesis would put in a tongue."""
    values, vectors = np.linalg.eig(orbit.matrix)
    names = orbit.state_names
    sideways = [names.index(f"gear.{c}_rate") for c in ("lateral", "roll", "yaw")]
    forward = [names.index(f"gear.{c}_rate") for c in ("fore_aft", "end_bending",
                                                       "forward_wind_up", "aft_wind_up")]
    chosen = [v for v, vector in zip(values, vectors.T, strict=True)
              if 1e-6 * abs(v) < v.imag < 2 * np.pi * 60.0
              and np.sum(np.abs(vector[sideways]) ** 2) > np.sum(np.abs(vector[forward]) ** 2)]
    if not chosen:
        raise ValueError("no oscillatory sideways root under 60 Hz")
    return complex(min(chosen, key=lambda v: v.imag))


@dataclass(frozen=True)
class ChartRow:
    """One model of the chart: its lowest sideways root, the chatter's period, and by
    amplitude the growth rate [1/s] of the Floquet multiplier nearest that root's
    ``exp(s T)`` (the lateral mode's), of the least stable sideways multiplier, and the
    largest change of any sideways multiplier's growth rate from the frozen one."""

    root: complex
    period: float
    lateral: np.ndarray
    least: np.ndarray
    change: np.ndarray
    depth: np.ndarray
    chatter: np.ndarray

    @property
    def ratio(self) -> float:
        """The lowest sideways mode's frequency over the chatter's."""
        return float(self.root.imag * self.period / (2 * np.pi))


def chart_row(model: BlockModel) -> ChartRow:
    orbit = chatter_orbit(model, page.PULSE_SPEED)
    root = sideways_root(orbit)
    results = [orbit_floquet(orbit, a, STEPS) for a in AMPLITUDES]
    frozen = results[0]
    frozen_side = frozen.multipliers[frozen.sideways > 0.5]
    target = np.exp(root * orbit.period)
    lateral, least, change, chatter = [], [], [], []
    for result in results:
        side = result.multipliers[result.sideways > 0.5]
        rates = np.log(np.abs(side)) / result.period
        lateral.append(rates[np.argmin(np.abs(side - target))])
        least.append(result.growth_rates[result.least_stable(True)])
        chatter.append(result.growth_rates[result.least_stable(False)])
        big = np.abs(side) > 1e-3
        nearest = np.array([np.argmin(np.abs(frozen_side - m)) for m in side[big]])
        change.append(np.max(np.abs(rates[big] - np.log(np.abs(frozen_side[nearest]))
                                    / result.period)))
    return ChartRow(root=root, period=orbit.period, lateral=np.array(lateral),
                    least=np.array(least), change=np.array(change),
                    depth=np.array([r.depth for r in results]), chatter=np.array(chatter))


def _print_row(label: str, row: ChartRow) -> None:
    frequency = row.root.imag / (2 * np.pi)
    print(f"  {label:24s} lowest sideways mode {frequency:6.2f} Hz (zeta "
          f"{-row.root.real / abs(row.root):.3f}, f_L/f_c {row.ratio:.3f}); by amplitude, "
          f"its Floquet rate [1/s] {' '.join(f'{v:+.5f}' for v in row.lateral)}; least stable "
          f"sideways {' '.join(f'{v:+.5f}' for v in row.least)}; largest change of a sideways "
          f"rate {' '.join(f'{v:.1e}' for v in row.change)}; chatter "
          f"{' '.join(f'{v:+.5f}' for v in row.chatter)}", flush=True)


def chart() -> None:
    """The Floquet chart (docs/bogie_floquet.png)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    started = time.process_time()
    print(f"Floquet multipliers about the chatter orbit at {page.PULSE_SPEED:.4g} m/s, "
          f"Fig 11's conditions, the truck symmetric; amplitudes [mm] "
          f"{', '.join(f'{1e3 * a:g}' for a in AMPLITUDES)}; {STEPS} Magnus steps")
    sweeps: dict[str, list[tuple[ChartRow, float]]] = {"K_1": [], "softening": []}
    for k_1 in FOOTPRINTS:
        row = chart_row(fig11(k_1))
        _print_row(f"K_1 = {k_1 / 1e6:.3g} MN/m", row)
        sweeps["K_1"].append((row, k_1))
    for scale in SOFTENING:
        row = chart_row(fig11(1.5e6, softening=scale))
        _print_row(f"strut sideways x {scale:g}", row)
        sweeps["softening"].append((row, scale))
    depth = sweeps["K_1"][0][0].depth
    print(f"modulation depth (peak fore-aft pivot velocity / speed) by amplitude: "
          f"{', '.join(f'{d:.3f}' for d in depth)}")
    print(f"chart: {time.process_time() - started:.0f} s of CPU")

    figure, axes = plt.subplots(1, 2, figsize=(12, 5.2))
    amplitudes_mm = 1e3 * np.array(AMPLITUDES)
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(AMPLITUDES) - 1))
    for label, marker in (("K_1", "o"), ("softening", "s")):
        rows = [r for r, _ in sweeps[label]]
        ratio = np.array([r.ratio for r in rows])
        order = np.argsort(ratio)
        style = "-" if label == "K_1" else "--"
        for column in range(1, len(AMPLITUDES)):
            change = np.array([abs(r.lateral[column] - r.lateral[0]) for r in rows])
            axes[0].plot(ratio[order], np.maximum(change[order], 1e-9), marker=marker, ms=3,
                         color=colours[column - 1], ls=style,
                         label=(f"A = {amplitudes_mm[column]:g} mm (eps {depth[column]:.2f})"
                                if label == "K_1" else None))
        for column, colour in ((0, "k"), (len(AMPLITUDES) - 1, "tab:red")):
            for values, kind, width in (([r.lateral[column] for r in rows], "lowest mode", 1.6),
                                        ([r.least[column] for r in rows], "least stable", 0.8)):
                axes[1].plot(ratio[order], np.array(values)[order], marker=marker, ms=3,
                             color=colour, ls=style, lw=width,
                             label=f"{kind}, A = {amplitudes_mm[column]:g} mm, "
                                   + ("K_1 swept" if label == "K_1" else "strut swept"))
    plausible = [r.ratio for r, k_1 in sweeps["K_1"] if 0.7e6 <= k_1 <= 2.0e6]
    for axis in axes:
        for n in (1, 2, 3, 4):
            axis.axvline(0.5 * n, color="tab:orange", lw=0.8, ls=":")
        axis.axvspan(min(plausible), max(plausible), color="0.88", zorder=0)
        axis.set_xlabel("sideways mode's frequency / chatter's frequency (f_L / f_c)")
    for n, name in ((1, "principal\n(n=1)"), (2, "n=2"), (3, "n=3"), (4, "n=4")):
        axes[0].text(0.5 * n + 0.02, 3e-1, name, color="tab:orange", fontsize=8, va="top")
    axes[0].text(min(plausible) + 0.02, 2e-9, "plausible K_1", color="0.35", fontsize=8)
    axes[0].set_yscale("log")
    axes[0].set_ylim(1e-9, 1.0)
    axes[0].set_ylabel("|change of its Floquet growth rate| [1/s] (1e-9: below)")
    axes[0].set_title("the lowest sideways mode: what the chatter's modulation does")
    axes[0].legend(fontsize=7, loc="lower right", title="solid: K_1 swept; dashed: strut",
                   title_fontsize=7)
    axes[1].axhline(0.0, color="k", lw=0.8)
    axes[1].axhspan(0.0, 1.0, color="tab:red", alpha=0.08)
    axes[1].text(0.52, 0.5, "unstable (tongue)", color="tab:red", fontsize=8)
    axes[1].set_ylim(-5.0, 1.0)
    axes[1].set_ylabel("sideways Floquet growth rate [1/s]")
    axes[1].set_title("a tongue needs a rate above 0 (A = 0 and 40 mm coincide)")
    axes[1].legend(fontsize=7, loc="lower left")
    figure.suptitle(f"Floquet analysis about the chatter orbit (f_c = 7.2 Hz) at "
                    f"{page.PULSE_SPEED:.2f} m/s, Fig 11's conditions, the symmetric truck, "
                    "the speed held\nthe tongues of a modulation at f_c lie at f_L/f_c = n/2 "
                    "(dotted); grey: plausible K_1; the Fig 11 run's chatter: A = 2.92 mm",
                    fontsize=9)
    figure.tight_layout()
    figure.savefig(DOCS / "bogie_floquet.png", dpi=110)


def _radau_monodromy(orbit: ChatterOrbit, amplitude: float) -> tuple[np.ndarray, int]:
    """The monodromy by scipy's Radau IIA on the variational equation ``Y' = J(t) Y``
    (rtol 1e-8, its exact Jacobian ``kron(J, I)``), and how many right-hand sides."""
    n = orbit.matrix.shape[0]

    def variational(t: float, y: np.ndarray) -> np.ndarray:
        return (orbit.jacobians(amplitude, np.array([t]))[0] @ y.reshape(n, n)).ravel()

    def jacobian(t: float, y: np.ndarray) -> np.ndarray:
        # d(J Y)/dY for Y stored by rows
        return np.kron(orbit.jacobians(amplitude, np.array([t]))[0], np.eye(n))

    solution = scipy.integrate.solve_ivp(variational, (0.0, orbit.period), np.eye(n).ravel(),
                                         method="Radau", rtol=1e-8, atol=1e-11, jac=jacobian)
    return solution.y[:, -1].reshape(n, n), int(solution.nfev)


def check() -> None:
    """The Magnus monodromy's step convergence, and against scipy's Radau on the
    variational equation (the Jacobian along the orbit evaluated at each of its stages),
    at K_1 = 2 MN/m and the Fig 11 run's amplitude."""
    orbit = chatter_orbit(fig11(2.0e6), page.PULSE_SPEED)
    amplitude = MEASURED_AMPLITUDE

    def jacobians(times: np.ndarray) -> np.ndarray:
        return orbit.jacobians(amplitude, times)

    def leading(phi: np.ndarray) -> np.ndarray:
        values = np.linalg.eigvals(phi)
        return np.sort_complex(values[np.abs(values) > 1e-3])

    reference = None
    for steps in (48, 96, 192, 384):
        phi = magnus_monodromy(jacobians, orbit.period, steps)
        if reference is not None:
            print(f"  {steps} steps against {steps // 2}: entries "
                  f"{np.max(np.abs(phi - reference)):.2e} (largest {np.max(np.abs(phi)):.2e});"
                  " multipliers above 1e-3 "
                  f"{np.max(np.abs(leading(phi) - leading(reference))):.2e}", flush=True)
        reference = phi
    assert reference is not None
    started = time.process_time()
    radau, evaluations = _radau_monodromy(orbit, amplitude)
    print(f"  Radau (rtol 1e-8, {evaluations} right-hand sides, {time.process_time() - started:.0f}"
          f" s of CPU) against Magnus (384 steps): entries {np.max(np.abs(radau - reference)):.2e}"
          f"; multipliers above 1e-3 {np.max(np.abs(leading(radau) - leading(reference))):.2e}",
          flush=True)


def _steps(history: Any) -> int:
    return int(np.sum(history.steps)) if history.steps is not None else -1


def _half_range(values: np.ndarray) -> float:
    return 0.5 * float(np.ptp(values))


def _signals(histories: dict[str, Any]) -> Callable[[str, str], np.ndarray]:
    def signal(label: str, name: str) -> np.ndarray:
        return np.asarray(histories[label].signal(name)).reshape(-1)

    return signal


def runs() -> None:
    """The nonlinear runs (compiled)."""
    from lgdyn.simulation.simulate import simulate

    seed = {"gear.lateral": 1e-6}
    print("Fig 11 stop, the truck symmetric, seeded with 1 um lateral:")
    for k_1 in (2.0e6, 1.5e6, 1.0e6, 7.0e5, 2.5e5):
        fixed = fixed_clamp(fig11(k_1), page.STOP_SPEED)
        point = fixed.operating_point(page.STOP_SPEED)
        deceleration = -point.derivatives[point.state_names.index("aircraft.speed")]
        start = 0.5 * page.STOP_SPEED / deceleration
        t_end = 0.9 * page.STOP_SPEED / deceleration
        histories = {}
        for label, moment, initial in (("pulsed", page.PULSE[0], seed),
                                       ("unpulsed", 0.0, seed), ("unseeded", page.PULSE[0], {})):
            started = time.process_time()
            model = with_torque_pulse(fixed, moment, start, page.PULSE[1])
            histories[label] = simulate(model, page.STOP_SPEED, t_end, initial, samples=8001,
                                        rtol=1e-9, atol=1e-13)
            print(f"  K_1 {k_1 / 1e6:g} MN/m {label}: {histories[label].status}, "
                  f"{_steps(histories[label])} steps, "
                  f"{time.process_time() - started:.1f} s CPU", flush=True)
        t = histories["pulsed"].times
        signal = _signals(histories)

        early = (t > start + 0.05) & (t < start + 0.2)
        late = t > t_end - 0.15
        before = (t > 0.1) & (t < start)
        aft = signal("pulsed", "gear.fore_aft") - signal("unpulsed", "gear.fore_aft")
        for window, name in ((before, "before the pulse"), (early, "just after"),
                             (late, "at the end")):
            reference = _half_range(aft[window]) if name != "before the pulse" else np.nan
            parts = []
            for coordinate in ("lateral", "roll", "yaw"):
                value = _half_range(signal("pulsed", f"gear.{coordinate}")[window])
                unseeded = np.max(np.abs(signal("unseeded", f"gear.{coordinate}")[window]))
                parts.append(f"{coordinate} {value:.3e} (/aft {value / reference:.2e}; "
                             f"unseeded max {unseeded:.1e})")
            print(f"    {name}: aft (pulse response) {reference:.3e} m; " + "; ".join(parts))
        after = t > start + 0.05
        for coordinate in ("lateral", "roll", "yaw"):
            pulsed = signal("pulsed", f"gear.{coordinate}")
            quiet = signal("unpulsed", f"gear.{coordinate}")
            print(f"    {coordinate}: the pulse's change of the seeded motion after it, "
                  f"{np.max(np.abs(pulsed - quiet)[after]):.2e}, against the seeded motion's "
                  f"{np.max(np.abs(quiet[after])):.2e} (ratio "
                  f"{np.max(np.abs(pulsed - quiet)[after]) / np.max(np.abs(quiet[after])):.3f})")
        lateral = signal("pulsed", "gear.lateral")
        for window, name in ((before, "before"), (t > start + 0.05, "after")):
            growth, count = page._envelope(t[window], lateral[window], float(t[window][0]))
            print(f"    lateral peaks' growth rate {name} the pulse: {growth:+.3f} 1/s "
                  f"({count} peaks)", flush=True)
    steady()


def steady() -> None:
    """A long run at the stop's midpoint speed from the chatter orbit (the aircraft 1e4
    times heavier: the speed held within 0.03 %), the truck symmetric, 1 um lateral
    seed, against the Floquet growth rates about the same orbit."""
    from lgdyn.simulation.simulate import simulate

    duration = 4.0
    print(f"from the chatter orbit at {page.PULSE_SPEED:.4g} m/s, {duration} s, the aircraft "
          "1e4 times heavier, the truck symmetric, 1 um lateral seed:")
    for k_1 in (2.0e6, 1.0e6):
        model = fig11(k_1)
        heavy = model.with_values({"aircraft.mass": 1e4 * float(model.value("aircraft.mass"))})
        fixed = fixed_clamp(heavy, page.PULSE_SPEED)
        orbit = chatter_orbit(fixed, page.PULSE_SPEED)
        for amplitude in (MEASURED_AMPLITUDE, 3e-2):
            floquet = orbit_floquet(orbit, amplitude, STEPS)
            side, chatter = floquet.least_stable(True), floquet.least_stable(False)
            start = orbit.orbit(amplitude, np.array([0.0]))[:, 0]
            names = orbit.evaluator.state_names
            initial = {n: float(v) for n, v in zip(names, start, strict=True)
                       if n != "aircraft.speed"}
            initial["gear.lateral"] += 1e-6
            started = time.process_time()
            history = with_torque_pulse(fixed, 0.0, 0.0, page.PULSE[1])
            run = simulate(history, page.PULSE_SPEED, duration, initial, samples=20001,
                           rtol=1e-9, atol=1e-14)
            t = run.times
            rates = {}
            for coordinate in ("fore_aft", "lateral", "roll", "yaw"):
                values = np.asarray(run.signal(f"gear.{coordinate}")).reshape(-1)
                values = values - (orbit.states[names.index(f"gear.{coordinate}")])
                rates[coordinate] = page._envelope(t, values, 1.0)
            speed = np.asarray(run.signal("aircraft.speed")).reshape(-1)
            print(f"  K_1 {k_1 / 1e6:g} MN/m, A {1e3 * amplitude:g} mm: {run.status}, "
                  f"{_steps(run)} steps, {time.process_time() - started:.1f} s CPU;"
                  f" speed {speed[0]:.4f} to {speed[-1]:.4f} m/s", flush=True)
            print("    peaks' growth rate after 1 s [1/s]: " + ", ".join(
                f"{c} {r:+.3f} ({n} peaks)" for c, (r, n) in rates.items()))
            print(f"    Floquet: chatter {floquet.growth_rates[chatter]:+.4f} 1/s, least stable "
                  f"sideways {floquet.growth_rates[side]:+.4f} 1/s ({floquet.names[side]}, "
                  f"multiplier {floquet.multipliers[side]:.5f}); the sideways multipliers "
                  f"above 0.05: " + ", ".join(
                      f"{abs(m):.5f}/{np.degrees(np.angle(m)):.0f}deg"
                      for m, w in zip(floquet.multipliers, floquet.sideways, strict=True)
                      if w > 0.5 and abs(m) > 0.05), flush=True)


def main(parts: list[str]) -> None:
    """``python tools/bogie_floquet.py [chart] [check] [runs]`` (the chart by default)."""
    chosen = set(parts) or {"chart"}
    if "check" in chosen:
        check()
    if "chart" in chosen:
        chart()
    if "runs" in chosen:
        runs()


if __name__ == "__main__":
    main(sys.argv[1:])
