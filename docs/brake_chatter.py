"""Brake chatter and squeal (docs/brake_chatter.md): the numbers and figures of the page.

Run with ``python docs/brake_chatter.py`` from the repository root: it prints the
modes at the example's braking point, the tolerable negative damping against speed
and the onset run's growth rates, and writes ``docs/brake_tolerable_damping.png``
and ``docs/brake_onset.png`` (about half a minute, and the one-time compile of the
diagram).  ``tests/test_brake_chatter.py`` and ``tests/test_brake_onset.py`` check
what the page quotes.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.brake_example import load_example  # noqa: E402
from tests.brake_onset import growth_rate, onset  # noqa: E402

from lgdyn.analysis.brake import brake_modes, tolerable_negative_damping  # noqa: E402
from lgdyn.plotting.brake import tolerable_negative_damping_plot  # noqa: E402
from lgdyn.plotting.figures import save_figure  # noqa: E402
from lgdyn.plotting.style import UNSTABLE_COLOUR  # noqa: E402

SPEEDS = np.array([10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0])


def main() -> None:
    model, speed, title = load_example()
    point = model.operating_point(speed)
    modes = brake_modes(model.linearise(speed), model)
    print(f"{title}\nat {speed:g} m/s: clamp force {point.parameters['brake.clamp_force']:.1f} N")
    for name in ("chatter", "squeal"):
        root = modes.root(name)
        print(f"  {name}: {root.imag / (2 * np.pi):.3f} Hz, damping ratio "
              f"{-root.real / abs(root):.4f}, root {root:.4f}")
    result = tolerable_negative_damping(model, SPEEDS)
    print("speed  chatter: slope, g      squeal: slope, g")
    for i, v in enumerate(SPEEDS):
        c, s = result.critical_slopes[i], result.tolerable_damping[i]
        print(f"{v:5.0f}  {c[0]:.5f} {s[0]:7.2f}   {c[1]:.5f} {s[1]:7.2f}")
    save_figure(tolerable_negative_damping_plot(result, case_label=title),
                ROOT / "docs" / "brake_tolerable_damping.png")

    run = onset()
    _, axes = plt.subplots(2, 1, figsize=(8.0, 6.5), layout="constrained", sharex=True)
    column = run.state_names.index("strut.wind_up_rate")
    for k, (ax, slope) in enumerate(zip(axes, run.slopes, strict=True)):
        root = run.modes[k].squeal
        stable = root.real < 0.0
        colour = "tab:blue" if stable else UNSTABLE_COLOUR
        ax.plot(run.solution.times, run.solution.states[k, :, column], lw=0.6, color=colour,
                label=f"wind-up rate, lining slope {slope:g} s/m")
        times, values = run.solution.extrema(k, 0)
        peaks = values > 0.0
        envelope = values[peaks][0] * np.exp(root.real * (times[peaks] - times[peaks][0]))
        ax.plot(times[peaks], envelope, "k--", lw=1.2,
                label=f"linear theory: squeal root real part {root.real:+.2f} 1/s; "
                      f"fitted {growth_rate(run, k):+.2f} 1/s")
        ax.set_ylabel("stator wind-up rate [rad/s]")
        ax.set_title(("squeal stable" if stable else "squeal unstable: the onset")
                     + f" (mu' = {slope:g} s/m)", fontsize="medium")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize="small")
    axes[-1].set_xlabel("time [s]")
    axes[0].figure.suptitle(f"{title}\nfrom steady braking at 50 m/s, wind-up rate nudged by "
                            "0.01 rad/s", fontsize="medium")
    save_figure(axes[0], ROOT / "docs" / "brake_onset.png")
    for k in range(2):
        print(f"onset run {k}: slope {run.slopes[k]:g}, squeal root real part "
              f"{run.modes[k].squeal.real:+.3f}, fitted {growth_rate(run, k):+.3f} 1/s")


if __name__ == "__main__":
    main()
