"""The critical-speed curves of docs/raked_nlg.md's (speed, vertical load) plane:
``python docs/raked_nlg_load.py`` (under a minute).

examples/raked_nlg_load.toml (the raked gear on the ``load_relaxation`` tire), with
Somieski's shimmy damper and without it.  At each of 40 loads the linearisation over
600 speeds (0.2-150 m/s); each oscillatory root is named torsional or lateral by its
kinetic energy (``I_z |psi'|^2`` against ``I_phi |phi'|^2``); each sign change of a
family's largest real part is refined by Brent's method (1e-6 m/s).  A region narrower
than the speed step (0.25 m/s) can be missed.  Writes ``docs/raked_nlg_load_curves.png``
and prints the curves' points.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy.optimize import brentq

from lgdyn.io.config import load_config

HERE = Path(__file__).resolve().parent
EXAMPLE = str(HERE.parent / "examples" / "raked_nlg_load.toml")
LOADS = np.linspace(1000.0, 40000.0, 40)
SPEEDS = np.linspace(0.2, 150.0, 600)
FAMILIES = ("torsional", "lateral")


def _model(load: float, damping: float) -> Any:
    return load_config(EXAMPLE, [f"tire.vertical_load={load}",
                                 f"gear.torsional_damping={damping}"]).model


def family_growth(model: Any, speeds: np.ndarray) -> dict[str, np.ndarray]:
    """The largest real part of each family's oscillatory roots at each speed [1/s]
    (-inf where the family has no oscillatory root)."""
    system = model.linearise(np.asarray(speeds))
    matrices = np.asarray(system.matrix).reshape(-1, len(system.state_names),
                                                 len(system.state_names))
    names = system.state_names
    yaw, lateral = names.index("gear.yaw_rate"), names.index("gear.lateral_rate")
    inertia_z = float(model.value("gear.yaw_inertia"))
    inertia_phi = float(model.value("gear.lateral_inertia"))
    growth = {f: np.full(matrices.shape[0], -np.inf) for f in FAMILIES}
    for k, matrix in enumerate(matrices):
        values, vectors = np.linalg.eig(matrix)
        for value, vector in zip(values, vectors.T, strict=True):
            if value.imag <= 1e-9 * abs(value):
                continue
            torsion = inertia_z * abs(vector[yaw]) ** 2
            bending = inertia_phi * abs(vector[lateral]) ** 2
            family = "torsional" if torsion >= bending else "lateral"
            growth[family][k] = max(growth[family][k], value.real)
    return growth


def critical_speeds(load: float, damping: float
                    ) -> tuple[dict[str, list[tuple[float, str]]], dict[str, np.ndarray]]:
    """Each family's critical speeds at ``load``, with the direction of the crossing
    ("onset": unstable above it; "end": stable above it), and its growth on SPEEDS."""
    model = _model(load, damping)
    growth = family_growth(model, SPEEDS)
    found: dict[str, list[tuple[float, str]]] = {f: [] for f in FAMILIES}
    for family in FAMILIES:
        g = growth[family]
        for k in np.flatnonzero(np.isfinite(g[:-1]) & np.isfinite(g[1:])
                                & (np.sign(g[:-1]) != np.sign(g[1:]))):
            def f(v: float, family: str = family) -> float:
                return float(family_growth(model, np.array([v]))[family][0])
            speed = brentq(f, SPEEDS[k], SPEEDS[k + 1], xtol=1e-6)
            found[family].append((speed, "onset" if g[k + 1] > 0 else "end"))
    return found, growth


def describe(load: float, speed: float, damping: float) -> None:
    """Print each oscillatory root at one point with its torsional energy share."""
    model = _model(load, damping)
    system = model.linearise(np.array([speed]))
    matrix = np.asarray(system.matrix).reshape(len(system.state_names), -1)
    names = system.state_names
    yaw, lateral = names.index("gear.yaw_rate"), names.index("gear.lateral_rate")
    values, vectors = np.linalg.eig(matrix)
    for value, vector in zip(values, vectors.T, strict=True):
        if value.imag > 1e-9 * abs(value):
            torsion = float(model.value("gear.yaw_inertia")) * abs(vector[yaw]) ** 2
            bending = float(model.value("gear.lateral_inertia")) * abs(vector[lateral]) ** 2
            print(f"    {load / 1000:.0f} kN, {speed} m/s: {value.real:+.3f} 1/s, "
                  f"{value.imag / (2 * np.pi):.2f} Hz, torsional energy share "
                  f"{torsion / (torsion + bending):.3f}")


def main() -> None:
    figure, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    styles = {"torsional": ("tab:red", "o"), "lateral": ("tab:blue", "s")}
    for axis, damping, title in zip(axes, (50.0, 0.0),
                                    ("Somieski's damper, 50 N m s/rad", "no shimmy damper"),
                                    strict=True):
        print(f"torsional damping {damping} N m s/rad:")
        curves: dict[str, list[tuple[float, float]]] = {f: [] for f in FAMILIES}
        grids: dict[str, list[np.ndarray]] = {f: [] for f in FAMILIES}
        for load in LOADS:
            found, growth = critical_speeds(float(load), damping)
            for family in FAMILIES:
                grids[family].append(growth[family])
            text = "; ".join(f"{fam} " + ", ".join(f"{v:.3f} m/s ({d})" for v, d in found[fam])
                             for fam in FAMILIES if found[fam])
            print(f"  {load / 1000:5.1f} kN: {text or 'no crossing'}")
            for family in FAMILIES:
                curves[family] += [(v, float(load)) for v, _ in found[family]]
        for load, speed in ((30000.0, 1.0), (30000.0, 60.0)):
            describe(load, speed, damping)
        for family in FAMILIES:
            colour, marker = styles[family]
            unstable = (np.array(grids[family]) > 0.0).astype(float)
            axis.contourf(SPEEDS, LOADS / 1000, unstable, levels=[0.5, 1.5], colors=[colour],
                          alpha=0.25)
            if curves[family]:
                speeds, loads = np.array(curves[family]).T
                axis.plot(speeds, loads / 1000, marker, color=colour, ms=4,
                          label=f"{family} shimmy: critical speeds (shaded: unstable)")
        axis.set_xscale("log")
        axis.set_xlabel("speed [m/s] (log scale)")
        axis.set_title(title)
        axis.grid(True, which="both", alpha=0.3)
        axis.legend(loc="lower right", fontsize=8)
        axis.set_xlim(SPEEDS[0], SPEEDS[-1])
    axes[0].set_ylabel("vertical load on the tire [kN]")
    figure.suptitle("Raked nose gear on the load-dependent tire: critical speeds of the "
                    "torsional and lateral families")
    figure.tight_layout()
    figure.savefig(HERE / "raked_nlg_load_curves.png", dpi=110)


if __name__ == "__main__":
    main()
