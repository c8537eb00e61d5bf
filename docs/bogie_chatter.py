"""The numbers and figures of docs/bogie_chatter.md: ``python docs/bogie_chatter.py``.

Prints the modes at the example's braking point, the tolerable lining negative
damping of the chatter and squeal bands against speed, and the seed's Fig 11
experiment (a brake-torque pulse halfway through a 10 mph stop, the lining's
negative damping high, the structural damping halved), and the chatter mode's sideways
content for each first-order coupling tested (``asymmetries``); writes
``docs/bogie_margins.png``, ``docs/bogie_stop.png`` and ``docs/bogie_lateral_mix.png``.  A few minutes (the first
run compiles the model's equations, several minutes more).
"""

from __future__ import annotations

import dataclasses
import sys
import tomllib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from lgdyn.analysis.bogie import (
    CHATTER_BAND,
    SQUEAL_BAND,
    BogieMode,
    bogie_modes,
    fixed_clamp,
    halved_damping,
    modes_at,
    tolerable_negative_damping,
    with_torque_pulse,
)
from lgdyn.io.blocks import parse_general
from lgdyn.simulation.history import TimeHistory
from lgdyn.simulation.simulate import simulate
from lgdyn.system.evaluation import Evaluator
from lgdyn.system.model import BlockModel

HERE = Path(__file__).resolve().parent
EXAMPLE = HERE.parent / "examples" / "bogie_chatter.toml"
STOP_SPEED = 4.4704       # 10 mph [m/s]
HIGH_SLOPE = -0.007       # s/m: "negative damping ... relatively high" (the text)
PULSE = (3.0e3, 0.02)     # N m on each axle's brakes (5 % of its brake torque), s
PULSE_SPEED = 0.5 * STOP_SPEED  # m/s: the stop's midpoint, where the pulse comes
#: The tires' lateral spring rates judged plausible for the example's tire [N/m]
#: (docs/bogie_chatter.md).
PLAUSIBLE_FOOTPRINT = (0.7e6, 2.0e6)


def load() -> tuple[BlockModel, float]:
    model, speed, _ = parse_general(tomllib.loads(EXAMPLE.read_text()))
    assert speed is not None
    return model, speed


def print_modes(model: BlockModel, speed: float,
                modes: tuple[BogieMode, ...] | None = None) -> None:
    print(f"modes at {speed:.4g} m/s:")
    for mode in modes_at(model, speed) if modes is None else modes:
        shape = ", ".join(f"{k} {abs(v):.3g}/{np.degrees(np.angle(v)):.0f}deg"
                          for k, v in mode.shape.items() if abs(v) > 1e-3)
        print(f"  {mode.frequency_hz:8.3f} Hz  zeta {mode.damping_ratio:.4f}  "
              f"root {mode.eigenvalue.real:.3f}{mode.eigenvalue.imag:+.3f}i  "
              f"{mode.name:18s} {shape}")


def margins(model: BlockModel) -> None:
    speeds = np.array([10.0, 50.0])
    rows = []
    for speed in speeds:
        chatter = tolerable_negative_damping(model, float(speed), CHATTER_BAND,
                                             slope_count=9)
        squeal = tolerable_negative_damping(model, float(speed), SQUEAL_BAND,
                                            slope_count=9)
        rows.append((chatter, squeal))
        print(f"  {speed:5.1f} m/s  chatter {chatter.status} mu'* {chatter.critical_slope:.5f}"
              f" s/m g* {chatter.tolerable_damping:.1f} N m s/rad "
              f"({chatter.mode.name if chatter.mode else '-'}, "
              f"{chatter.mode.frequency_hz if chatter.mode else np.nan:.2f} Hz); "
              f"squeal {squeal.status} mu'* {squeal.critical_slope:.5f} s/m "
              f"g* {squeal.tolerable_damping:.1f} N m s/rad "
              f"({squeal.mode.name if squeal.mode else '-'}, "
              f"{squeal.mode.frequency_hz if squeal.mode else np.nan:.1f} Hz)")
    figure, axes = plt.subplots(1, 2, figsize=(10, 4))
    for (chatter, squeal), speed in zip(rows, speeds, strict=True):
        axes[0].plot(-chatter.slopes, chatter.growth_rates, marker="o",
                     label=f"{speed:.0f} m/s")
        axes[1].plot(-squeal.slopes, squeal.growth_rates, marker="o",
                     label=f"{speed:.0f} m/s")
    for axis, title in zip(axes, ("chatter band (< 60 Hz)", "squeal band (> 150 Hz)"),
                           strict=True):
        axis.axhline(0.0, color="k", lw=0.8)
        axis.axhspan(0.0, axis.get_ylim()[1], color="tab:red", alpha=0.08)
        axis.text(0.02, 0.95, "unstable", transform=axis.transAxes, va="top", color="tab:red")
        axis.set_xlabel("lining friction slope -mu' [s/m] (both brakes)")
        axis.set_ylabel("real part of the least stable root [1/s]")
        axis.set_title(title)
        axis.legend()
    figure.suptitle("Truck gear: least stable root of each band against the lining's slope")
    figure.tight_layout()
    figure.savefig(HERE / "bogie_margins.png", dpi=110)


def principal_axes(model: BlockModel) -> tuple[float, float, float]:
    """The strut's principal bending stiffnesses ``k_1 >= k_2`` [N/m] and the angle ``g``
    [rad] of the first from x, from the example's ``k_x``, ``k_y``, ``k_xy``."""
    k_x, k_y, k_xy = (float(model.value(f"gear.{k}")) for k in
                      ("fore_aft_stiffness", "lateral_stiffness", "bending_coupling"))
    mean, half, radius = 0.5 * (k_x + k_y), 0.5 * (k_x - k_y), np.hypot(0.5 * (k_x - k_y), k_xy)
    return mean + radius, mean - radius, 0.5 * np.arctan2(k_xy, half)


def turned(model: BlockModel, angle: float) -> BlockModel:
    """The strut's principal bending axes turned by ``angle`` [rad] from x, the principal
    stiffnesses kept: ``K = R diag(k_1, k_2) R^T``."""
    k_1, k_2, _ = principal_axes(model)
    c, s = np.cos(angle), np.sin(angle)
    return model.with_values({"gear.fore_aft_stiffness": k_1 * c**2 + k_2 * s**2,
                              "gear.lateral_stiffness": k_1 * s**2 + k_2 * c**2,
                              "gear.bending_coupling": (k_1 - k_2) * s * c})


def coupling(model: BlockModel) -> None:
    """The fore-aft chatter mode's lateral, roll and yaw content against the angle of the
    strut's principal bending axes (the one coupling of the two planes the model has)."""
    k_1, k_2, angle = principal_axes(model)
    print(f"principal bending stiffnesses {k_1:.4g}, {k_2:.4g} N/m, axes at "
          f"{np.degrees(angle):.2f} deg")
    for speed in (STOP_SPEED, 50.0):
        for degrees in (0.0, 15.0, np.degrees(angle), 30.0, 45.0, 60.0):
            varied = turned(halved_damping(model, HIGH_SLOPE), np.radians(degrees))
            modes = [m for m in modes_at(varied, speed) if 5.0 < m.frequency_hz < 10.0
                     and m.name == "fore-aft"]
            for mode in modes:
                x = mode.shape["fore_aft"]
                print(f"  {speed:5.2f} m/s  axes {degrees:5.1f} deg  {mode.frequency_hz:6.3f} Hz "
                      f"zeta {mode.damping_ratio:.4f}  |y/x| {abs(mode.shape['lateral'] / x):.4f}"
                      f"  |phi/x| {abs(mode.shape['roll'] / x):.4f} rad/m"
                      f"  |psi/x| {abs(mode.shape['yaw'] / x):.4f} rad/m")


#: The tires' K_1 values of the footprint study [N/m] (a 49x17 tire's 1.5e6 is the C5A
#: example's; the example's C gives relaxation lengths 1/(C K_1) of 0.36 to 2.9 m).
FOOTPRINT_STIFFNESSES = (2.0e6, 1.5e6, 1.0e6, 7.0e5, 5.0e5, 3.5e5, 2.5e5)
TIRES = ("forward_tire", "aft_tire")


def _both(key: str, value: float) -> dict[str, float]:
    return {f"{tire}.{key}": value for tire in TIRES}


def with_footprints(lateral_stiffness: float, **gear: float) -> BlockModel:
    """The example with Moreland's footprint spring ``K_1`` on both tire pairs
    (``moreland_braking_footprint_tire``) and any gear values changed."""
    data = tomllib.loads(EXAMPLE.read_text())
    for table in data["block"]:
        if table["name"] in TIRES:
            table["type"] = "moreland_braking_footprint_tire"
            table["lateral_stiffness"] = lateral_stiffness
        if table["name"] == "gear":
            table.update(gear)
    model, _, _ = parse_general(data)
    return model


def chatter_mix(model: BlockModel, speed: float) -> tuple[BogieMode, BogieMode | None]:
    """The fore-aft chatter mode (5-10 Hz) at ``speed`` under the Fig 11 conditions, and the
    lowest mode named lateral, roll or yaw."""
    modes = modes_at(halved_damping(model, HIGH_SLOPE), speed)
    chatter = [m for m in modes if 5.0 < m.frequency_hz < 10.0 and m.name == "fore-aft"]
    sideways = [m for m in modes if m.name in ("lateral", "roll", "yaw")]
    return chatter[0], (sideways[0] if sideways else None)


def _row(label: str, model: BlockModel, speed: float = PULSE_SPEED) -> tuple[float, ...]:
    chatter, side = chatter_mix(model, speed)
    x = chatter.shape["fore_aft"]
    ratios = tuple(abs(chatter.shape[k] / x) for k in ("lateral", "roll", "yaw"))
    side_text = (f"{side.frequency_hz:6.2f} Hz zeta {side.damping_ratio:.3f} ({side.name})"
                 if side else "-")
    print(f"  {label:44s} chatter {chatter.frequency_hz:5.2f} Hz zeta "
          f"{chatter.damping_ratio:.4f}  |y/x| {ratios[0]:.4f}  |phi/x| {ratios[1]:.4f} rad/m"
          f"  |psi/x| {ratios[2]:.4f} rad/m; lowest sideways mode {side_text}")
    return (*ratios, side.frequency_hz if side else np.nan)


def asymmetries(model: BlockModel) -> None:
    """The fore-aft chatter mode's lateral, roll and yaw content at the stop's midpoint
    (2.24 m/s, braking at 4 % slip, Fig 11's conditions) for each first-order coupling a
    braked truck can have (docs/bogie_chatter.md), and against the tires' lateral spring
    K_1 (the figure)."""
    print(f"the chatter mode's sideways content at {PULSE_SPEED:.4g} m/s, Fig 11's "
          "conditions:")
    _row("the example", model)
    _row("bending axes square (k_xy = 0)", model.with_values({"gear.bending_coupling": 0.0}))
    for degrees in (0.5, 1.0, 2.0):
        toe = _both("toe_angle", np.radians(degrees))
        _row(f"steady sideslip {degrees} deg (seed's law)", model.with_values(toe))
        _row(f"steady sideslip {degrees} deg, ellipse in force",
             model.with_values(toe | _both("cornering_drag_reduction", 1.0)))
    for split in (0.1, 0.25, 0.5):
        _row(f"split friction e = {split}", model.with_values(_both("friction_split", split)))
    for forward, aft in ((0.06, 0.02), (0.02, 0.06)):
        unequal = dataclasses.replace(model, operating=dataclasses.replace(
            model.operating, targets={"forward_tire.slip_ratio": forward,
                                      "aft_tire.slip_ratio": aft}))
        _row(f"fore/aft braking unequal, slip {forward}/{aft}", unequal)
    _row("footprint spring K_1 = 1e12 N/m (the limit)", with_footprints(1e12))
    rows = {}
    for degrees in (None, 45.0):
        label = "bending axes as the example (16.9 deg)" if degrees is None \
            else f"bending axes at {degrees:.0f} deg"
        rows[label] = []
        for k_1 in FOOTPRINT_STIFFNESSES:
            varied = with_footprints(k_1)
            if degrees is not None:
                varied = turned(varied, np.radians(degrees))
            rows[label].append(_row(f"K_1 = {k_1:.3g} N/m, {label}", varied))
    figure, axes = plt.subplots(1, 2, figsize=(11, 5.6))
    stiffness = np.array(FOOTPRINT_STIFFNESSES) / 1e6
    for (label, values), marker in zip(rows.items(), ("o", "s"), strict=True):
        data = np.array(values)
        for column, (name, colour) in enumerate((("|y/x| lateral", "tab:blue"),
                                                 ("|phi/x| roll [rad/m]", "tab:green"),
                                                 ("|psi/x| yaw [rad/m]", "tab:red"))):
            axes[0].plot(stiffness, data[:, column], marker=marker, color=colour,
                         ls="-" if marker == "o" else "--", label=f"{name}, {label}")
        axes[1].plot(stiffness, data[:, 3], marker=marker, color="k",
                     ls="-" if marker == "o" else "--", label=label)
    axes[0].axhline(1.0, color="0.5", lw=0.8)
    axes[0].text(0.26, 0.75, "seed: lateral of the order of the aft motion", color="0.4",
                 fontsize=8)
    axes[0].set_yscale("log")
    axes[0].set_ylim(1e-3, 2.0)
    axes[0].set_ylabel("chatter mode's content per fore-aft [1, rad/m]")
    axes[0].set_title("the fore-aft chatter (6.5-7.2 Hz): its sideways content")
    handles, labels = axes[0].get_legend_handles_labels()
    figure.legend(handles, labels, fontsize=7, loc="lower center", ncol=2)
    axes[1].axhspan(6.45, 7.2, color="tab:orange", alpha=0.25)
    axes[1].text(0.26, 6.6, "fore-aft chatter 6.5-7.2 Hz", color="tab:orange", fontsize=8)
    axes[1].set_ylabel("lowest lateral/roll/yaw mode [Hz]")
    axes[1].set_title("the truck's lowest sideways mode")
    axes[1].legend(fontsize=7, loc="upper left")
    axes[1].set_ylim(top=16.5)
    axes[1].text(1.0, 0.97, "plausible K_1 (grey)", transform=axes[1].get_xaxis_transform(),
                 fontsize=8, color="0.35", va="top")
    for axis in axes:
        axis.axvspan(PLAUSIBLE_FOOTPRINT[0] / 1e6, PLAUSIBLE_FOOTPRINT[1] / 1e6, color="0.88",
                     zorder=0)
        axis.set_xlabel("tire lateral spring K_1 [MN/m] (Moreland's footprint, c_1 = 0)")
        axis.set_xscale("log")
        axis.set_xticks([0.25, 0.35, 0.5, 0.7, 1.0, 1.5, 2.0])
        axis.set_xticklabels(["0.25", "0.35", "0.5", "0.7", "1", "1.5", "2"])
        axis.minorticks_off()
    figure.suptitle(f"Truck at the stop's midpoint ({PULSE_SPEED:.2f} m/s), Fig 11's conditions "
                    "(mu' = -0.007 s/m, structural damping halved); grey: plausible K_1\n"
                    "without K_1 (the seed's stated law): |y/x| 0.006, the lowest sideways "
                    "mode at 36 Hz", fontsize=9)
    figure.subplots_adjust(left=0.07, right=0.98, top=0.86, bottom=0.27, wspace=0.22)
    figure.savefig(HERE / "bogie_lateral_mix.png", dpi=110)


def trajectory_modes(model: BlockModel, history: TimeHistory, time: float
                     ) -> tuple[float, tuple[BogieMode, ...]]:
    """The speed and the modes of the linearisation about the run's own state at ``time``
    (frozen: the slow deceleration's drift left aside).  The stop's fixed-clamp operating
    point solved at a lower speed is not used: from the braking point's states Newton's
    method lands on spurious branches below 4 m/s (a wheel spinning at 1053 rad/s)."""
    evaluator = Evaluator(model.diagram())
    k = int(np.argmin(np.abs(history.times - time)))
    state = np.array([float(np.asarray(history.signal(n)).reshape(-1)[k])
                      for n in evaluator.state_names])
    system = evaluator.linearise(state, t=float(history.times[k]))
    return float(state[evaluator.state_names.index("aircraft.speed")]), bogie_modes(system,
                                                                                   model)


def _envelope(t: np.ndarray, values: np.ndarray, after: float) -> tuple[float, int]:
    """The growth rate [1/s] of the peaks of ``|values|`` after ``after`` (a least-squares
    line through their logarithms) and how many peaks it used."""
    late = np.flatnonzero(t > after)[1:-1]
    size = np.abs(values)
    peaks = [k for k in late if size[k] > size[k - 1] and size[k] >= size[k + 1]]
    if len(peaks) < 3:
        return float("nan"), len(peaks)
    return float(np.polyfit(t[peaks], np.log(size[peaks]), 1)[0]), len(peaks)


def stop(model: BlockModel) -> None:
    """The Fig 11 run, and the same run without the pulse (the same compiled kernel): their
    difference is the pulse's response."""
    fixed = fixed_clamp(halved_damping(model, HIGH_SLOPE), STOP_SPEED)
    point = fixed.operating_point(STOP_SPEED)
    deceleration = -point.derivatives[point.state_names.index("aircraft.speed")]
    duration = STOP_SPEED / deceleration
    start = 0.5 * duration
    t_end = 0.9 * duration
    print(f"10 mph stop: deceleration {deceleration:.3f} m/s^2, stop in {duration:.3f} s; "
          f"pulse {PULSE[0]:.0f} N m for {PULSE[1]} s at {start:.3f} s; run to {t_end:.3f} s")
    print_modes(fixed, STOP_SPEED)
    runs = {}
    for label, moment in (("pulsed", PULSE[0]), ("unpulsed", 0.0)):
        pulsed = with_torque_pulse(fixed, moment, start, PULSE[1])
        runs[label] = simulate(pulsed, STOP_SPEED, t_end, {}, samples=8001, rtol=1e-9,
                               atol=1e-12)
        print(f"  {label} run: {runs[label].status}, {int(np.sum(runs[label].steps))} steps")
    history, quiet = runs["pulsed"], runs["unpulsed"]
    for time in (0.5 * start, 0.99 * start, start + 0.1, start + 0.3, 0.99 * t_end):
        speed, modes = trajectory_modes(pulsed, history, time)
        print(f"linearised about the run at {time:.3f} s:")
        print_modes(pulsed, speed, tuple(m for m in modes if m.frequency_hz < 60.0))
    t = history.times

    def signal(run: TimeHistory, name: str) -> np.ndarray:
        return np.asarray(run.signal(name)).reshape(-1)

    names = ("gear.fore_aft", "gear.lateral", "gear.roll", "gear.yaw", "gear.end_bending")
    response = {n: signal(history, n) - signal(quiet, n) for n in names}
    drift = {n: signal(quiet, n) - signal(quiet, n)[0] for n in names}
    before = t < start
    early = (t > start + 0.05) & (t < start + 0.2)
    late = t > t_end - 0.15
    reference = 0.5 * np.ptp(response["gear.fore_aft"][early])
    for n in names:
        growth, count = _envelope(t, response[n], start + 0.1)
        first, last = 0.5 * np.ptp(response[n][early]), 0.5 * np.ptp(response[n][late])
        print(f"  {n}: the unpulsed run's change before the pulse {np.ptp(drift[n][before]):.3e}"
              f", over the stop {np.ptp(drift[n]):.3e}; the pulse response: before it "
              f"{np.max(np.abs(response[n][before])):.0e}, half peak-to-peak"
              f" {first:.3e} just after it ({first / reference:.4f} of the fore-aft's), "
              f"{last:.3e} at the end; |peaks| envelope {growth:.3f} 1/s ({count} peaks)")
    figure, axes = plt.subplots(5, 1, figsize=(9, 11), sharex=True)
    axes[0].plot(t, signal(history, "aircraft.speed"), color="k")
    axes[0].set_ylabel("speed [m/s]")
    labels = {"gear.fore_aft": ("pivot fore-aft [mm]", 1e3),
              "gear.lateral": ("pivot lateral [mm]", 1e3),
              "gear.roll": ("truck roll [mrad]", 1e3),
              "gear.yaw": ("truck yaw [mrad]", 1e3)}
    for axis, (n, (label, scale)) in zip(axes[1:], labels.items(), strict=True):
        axis.plot(t, scale * drift[n], color="0.6", lw=1.0,
                  label="no pulse: change from the start (the stop's slow drift)")
        axis.plot(t, scale * response[n], color="tab:blue", lw=0.8,
                  label="pulse response: pulsed run minus unpulsed run")
        axis.set_ylabel(label)
    axes[1].legend(loc="lower left", fontsize=8)
    for axis in axes:
        axis.axvspan(start, start + PULSE[1], color="tab:orange", alpha=0.4)
    axes[0].text(start + 0.03, axes[0].get_ylim()[1] * 0.9,
                 f"torque pulse {PULSE[0] / 1e3:.0f} kN m, {PULSE[1] * 1e3:.0f} ms",
                 va="top", color="tab:orange")
    axes[-1].set_xlabel("time [s]")
    figure.suptitle("Fig 11 experiment: a brake-torque pulse halfway through a 10 mph stop\n"
                    f"(both linings mu' = {HIGH_SLOPE} s/m, the gear's structural damping "
                    "halved)")
    figure.tight_layout()
    figure.savefig(HERE / "bogie_stop.png", dpi=110)


def main(parts: list[str]) -> None:
    """``python docs/bogie_chatter.py [modes] [margins] [coupling] [asymmetries] [stop]``
    (all by default)."""
    model, speed = load()
    chosen = set(parts) or {"modes", "margins", "coupling", "asymmetries", "stop"}
    if "modes" in chosen:
        print_modes(model, speed)
    if "margins" in chosen:
        print("tolerable negative damping:")
        margins(model)
    if "coupling" in chosen:
        coupling(model)
    if "asymmetries" in chosen:
        asymmetries(model)
    if "stop" in chosen:
        stop(model)


if __name__ == "__main__":
    main(sys.argv[1:])
