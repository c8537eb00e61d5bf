"""The files and figures of docs/main_gear_shimmy.md.

    python docs/main_gear_shimmy.py model      # examples/c5a_main_gear.npz and _full.npz
    python docs/main_gear_shimmy.py figures    # docs/main_gear_c1_roots.png, _transient.png
                                               # (or each alone: roots, transient)
    python docs/main_gear_shimmy.py linear     # docs/main_gear_c1_linear.png (no compile)

``model`` writes the representative six-wheel gear of
lgdyn.components.structures.modal_gear_frame: its Craig-Bampton reduction to 12
coordinates (examples/c5a_main_gear.npz, read by examples/c5a_main_gear.toml) and
the 48-DOF model itself (examples/c5a_main_gear_full.npz).  ``figures`` computes the
dominant root over 5-150 m/s for c_1 = 0.06 s and 0.03 s, and simulates both at
110 m/s for 5 s from a 1 cm lateral deflection of the forward axle (one compiled
batch of two runs).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy.linalg import expm

from lgdyn.analysis.main_gear_study import (
    YAW_TIME_CONSTANTS,
    c5a_model,
    yaw_time_constant_study,
)
from lgdyn.components.structures.modal_gear_frame import full_gear, gear_frame, reduced_gear
from lgdyn.io.modal_gear import write_modal_gear
from lgdyn.simulation import simulate

ROOT = Path(__file__).resolve().parent.parent
SPEED = 110.0
START = "gear.node_14_lateral"      # the forward axle's lateral deflection (coordinate 1)


def write_models() -> None:
    frame = gear_frame()
    for name, data in (("c5a_main_gear.npz", reduced_gear(frame)),
                       ("c5a_main_gear_full.npz", full_gear(frame))):
        path = write_modal_gear(ROOT / "examples" / name, data)
        print(f"{path.relative_to(ROOT)}: {data.size} coordinates, "
              f"{len(data.port_names)} ports")


def roots() -> None:
    gear = reduced_gear(gear_frame())
    speeds = np.linspace(5.0, 150.0, 146)
    cases = yaw_time_constant_study(gear, speeds)
    styles = {0.06: ("C3", "-"), 0.03: ("C0", "--")}
    fig, (growth, frequency) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for case in cases:
        colour, line = styles[case.yaw_time_constant]
        label = f"c_1 = {case.yaw_time_constant:.2f} s"
        if case.first_unstable_speed is not None:
            label += f" (unstable from {case.first_unstable_speed:.0f} m/s)"
        else:
            label += " (stable on 5-150 m/s)"
        growth.plot(speeds, case.dominant.real, color=colour, linestyle=line, label=label)
        frequency.plot(speeds, np.abs(case.dominant.imag) / (2 * np.pi), color=colour,
                       linestyle=line)
        print(f"c_1 = {case.yaw_time_constant}: first unstable grid speed "
              f"{case.first_unstable_speed}; at {SPEED} m/s the dominant root is "
              f"{case.dominant[np.argmin(np.abs(speeds - SPEED))]:.4f} 1/s")
    growth.axhline(0.0, color="k", linewidth=0.8)
    growth.axhspan(0.0, max(1.0, growth.get_ylim()[1]), color="C3", alpha=0.08)
    growth.text(75, 0.3, "unstable", color="C3")
    growth.set_ylabel("largest real part [1/s]")
    growth.legend(loc="upper left")
    growth.set_title("Six-wheel main gear (12-DOF reduced), Moreland tires: dominant root")
    frequency.set_ylabel("frequency of that root [Hz]\n(the least stable mode changes)")
    frequency.set_xlabel("forward speed [m/s]")
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "main_gear_c1_roots.png", dpi=120)
    plt.close(fig)


def transient() -> None:
    """Both c_1 at 110 m/s: lgdyn's simulate (lines) and, since the model is linear, the
    exact solution x(t) = expm(A t) x0 of its linearisation (markers)."""
    gear = reduced_gear(gear_frame())
    styles = {0.06: ("C3", "-"), 0.03: ("C0", "--")}
    model = c5a_model(gear, yaw_time_constant=0.06, speed=SPEED)
    batch = model.with_values({f"tire_{port}.yaw_time_constant": np.array(YAW_TIME_CONSTANTS)
                               for port in gear.port_names})
    history = simulate(batch, SPEED, 5.0, {START: 0.01}, samples=2001)
    time = np.asarray(history.times)
    lateral = np.asarray(history.signal(START))          # (run, T)
    yaw = np.asarray(history.signal("gear.node_14_yaw"))
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    marks = time[::40]
    worst = 0.0
    rates: list[str] = []
    for k, c1 in enumerate(YAW_TIME_CONSTANTS):
        colour, line = styles[c1]
        system = c5a_model(gear, c1, speed=SPEED).linearise(SPEED)
        start = np.zeros(len(system.state_names))
        start[system.state_names.index(START)] = 0.01
        exact = np.array([expm(system.matrix * t) @ start for t in marks])
        rows = [system.state_names.index(START), system.state_names.index("gear.node_14_yaw")]
        worst = max(worst, float(np.max(np.abs(exact[:, rows[0]] - lateral[k][::40]))))
        top.plot(time, 1e3 * lateral[k], color=colour, linestyle=line,
                 label=f"c_1 = {c1:.2f} s (simulate)")
        top.plot(marks, 1e3 * exact[:, rows[0]], "o", color=colour, markersize=3,
                 fillstyle="none", label=f"c_1 = {c1:.2f} s (exp(At) x0)")
        bottom.plot(time, np.degrees(yaw[k]), color=colour, linestyle=line)
        bottom.plot(marks, np.degrees(exact[:, rows[1]]), "o", color=colour, markersize=3,
                    fillstyle="none")
        rate, root = growth_rate(time, lateral[k]), _dominant(system.matrix)
        rates.append(f"c_1 = {c1:.2f} s: simulated growth {rate:+.3f} 1/s, eigenvalue "
                     f"{root.real:+.3f} 1/s at {abs(root.imag) / (2 * np.pi):.2f} Hz")
        print(rates[-1])
    bottom.text(0.01, 0.97, "\n".join(rates), transform=bottom.transAxes, ha="left",
                va="top", fontsize=8, bbox={"facecolor": "white", "edgecolor": "0.7"})
    top.set_ylabel("forward axle lateral [mm]")
    bottom.set_ylabel("forward axle yaw [deg]")
    bottom.set_xlabel("time [s]")
    top.legend(loc="upper left", fontsize=8)
    top.set_title(f"Transient at {SPEED:.0f} m/s from 10 mm (seed 000 Fig 7's comparison)")
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "main_gear_c1_transient.png", dpi=120)
    plt.close(fig)
    print("statuses:", history.status, f"simulate - expm: {worst:.2e} m at most")


def growth_rate(time: np.ndarray, signal: np.ndarray, after: float = 0.5,
                floor: float = 1e-6) -> float:
    """The slope of ``log`` of the successive peaks of ``|signal|`` after ``after`` [s]
    and above ``floor`` times the largest (least squares) [1/s]: the growth rate the
    transient shows, the integrator's tolerance floor left out."""
    magnitude = np.abs(signal)
    inner = (magnitude[1:-1] > magnitude[:-2]) & (magnitude[1:-1] >= magnitude[2:])
    peaks = np.flatnonzero(inner) + 1
    peaks = peaks[(time[peaks] > after) & (magnitude[peaks] > floor * magnitude.max())]
    return float(np.polyfit(time[peaks], np.log(magnitude[peaks]), 1)[0])


def _dominant(matrix: np.ndarray) -> complex:
    """The eigenvalue of largest real part (of the oscillating ones)."""
    values = np.linalg.eigvals(matrix)
    values = values[np.abs(values.imag) > 1.0]
    return complex(values[np.argmax(values.real)])


def linear_transient() -> None:
    """Both c_1 at 110 m/s from the exact solution x(t) = expm(A t) x0 of the (linear)
    model's linearisation, no compile: docs/main_gear_c1_linear.png."""
    gear = reduced_gear(gear_frame())
    styles = {0.06: ("C3", "-"), 0.03: ("C0", "--")}
    time = np.linspace(0.0, 5.0, 1001)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for c1 in YAW_TIME_CONSTANTS:
        colour, line = styles[c1]
        system = c5a_model(gear, c1, speed=SPEED).linearise(SPEED)
        start = np.zeros(len(system.state_names))
        start[system.state_names.index(START)] = 0.01
        step = expm(system.matrix * (time[1] - time[0]))
        states = [start]
        for _ in time[1:]:
            states.append(step @ states[-1])
        path = np.array(states)
        top.plot(time, 1e3 * path[:, system.state_names.index(START)], color=colour,
                 linestyle=line, label=f"c_1 = {c1:.2f} s")
        bottom.plot(time, np.degrees(path[:, system.state_names.index("gear.node_14_yaw")]),
                    color=colour, linestyle=line)
        print(f"c_1 = {c1}: forward-axle lateral peak in the last second "
              f"{1e3 * np.max(np.abs(path[time >= 4.0, system.state_names.index(START)])):.3g} mm")
    top.set_ylabel("forward axle lateral [mm]")
    bottom.set_ylabel("forward axle yaw [deg]")
    bottom.set_xlabel("time [s]")
    top.legend(loc="upper left")
    top.set_title(f"Linear transient at {SPEED:.0f} m/s from 10 mm: x(t) = exp(At) x0")
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "main_gear_c1_linear.png", dpi=120)
    plt.close(fig)


def figures() -> None:
    roots()
    transient()


if __name__ == "__main__":
    {"model": write_models, "roots": roots, "transient": transient,
     "linear": linear_transient, "figures": figures}[sys.argv[1]]()
