"""Seed 004's slip-target finding (sec. 4.2, Fig. 9) at the braking point: the spin root.

    python tools/gear_walk_slip_target.py linear [--speed 55] [--json]
    python tools/gear_walk_slip_target.py time --case NAME [--kick 0.1] [--t-end 1.5]
        [--out FILE.nc]
    python tools/gear_walk_slip_target.py figure --load A.nc B.nc --png FILE.png

Seed 004 keeps the target at 0.3 and moves the runway's peak of mu: below the target
(condition 1, the wheel on the falling slope) "instability develops"; above it
(condition 2) the stop is stable but brakes less.  The cases (:data:`CASES`) move the
example's Magic Formula peak by its stiffness ``B`` (the peak slip is ``tan(pi / 2C) /
B``), the Flex gains and the 0.3 target kept:

* ``linear``: at each case's braking point (carried over by a homotopy,
  :func:`lgdyn.analysis.loop.changed_operating_points`) the effective slip, mu and its
  slope there, the open loop's spin root (the loop broken at the brake force, so the
  pad force is held: on the falling slope the wheel's spin diverges, the wheel-lock
  mechanism) and the closed loop's least stable root;
* ``time``: from the case's braking point, the wheel's spin cut by ``--kick`` (a slip
  step of about that size), or with a negative kick from free rolling with the pilot's
  force stepping on at 0.05 s (the seed's brake application and its overshoot); the
  speed free, the compiled Radau IIA over ``--t-end``:
  the estimated and the tire's relaxed slip, the brake force; ``--out`` writes the
  history (NetCDF).  Quoted in docs/gear_walk_studies.md ("Slip target").
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from lgdyn.analysis.loop import braking_linearisation, changed_operating_points, open_loop
from lgdyn.components.tires.mu_slip import friction_coefficient
from lgdyn.io.config import load_config
from lgdyn.system.evaluation import Evaluator
from lgdyn.system.model import BlockModel, Operating

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "examples/gear_walk.toml"
#: The cases: the Magic Formula's stiffness B and shape C (peak slip tan(pi / 2C) / B;
#: the example's C = 1.6 unless given).
CASES: dict[str, tuple[float, float]] = {
    "example (peak 0.30, seed's dry asphalt)": (4.99, 1.6),
    "peak 0.45 (above the target: condition 2)": (3.326, 1.6),
    "peak 0.60 (the curve before stop 20)": (2.5, 1.6),
    "peak 0.15 (below the target: condition 1)": (9.98, 1.6),
    "peak 0.15, steep fall (C = 1.9)": (7.28, 1.9)}
#: The case ``time`` runs unless told (seed 004's condition 1).
CONDITION_1 = "peak 0.15 (below the target: condition 1)"


def _curve(case: tuple[float, float]) -> list[str]:
    return [f"tire.magic_stiffness={case[0]!r}", f"tire.magic_shape={case[1]!r}"]


def case_model(case: tuple[float, float]) -> BlockModel:
    model = load_config(CONFIG, _curve(case)).model
    assert isinstance(model, BlockModel)
    return model


def _for_kernel(model: BlockModel, brake_kernel: bool) -> BlockModel:
    """With ``brake_kernel`` (``--brake-kernel``) ``lgdyn brake``'s disturbance block added
    (seed 004's 600 N pulse at 2.5 s: it acts only in runs longer than that), so that the
    run uses the kernel ``lgdyn brake`` compiled for the example."""
    if not brake_kernel:
        return model
    from lgdyn.analysis.braking import find_roles, with_disturbance

    return with_disturbance(model, find_roles(model.with_values(
        {"antiskid.brake_onset": 10.0}), 60.0))


def braking_point(case: tuple[float, float], speed: float) -> tuple[BlockModel, Any]:
    base = load_config(CONFIG).model
    model = case_model(case)
    return model, changed_operating_points(base, model, [speed])[0]  # type: ignore[arg-type]


def spin_root(loop: Any) -> complex:
    """The open loop's real root in which the wheel's spin has the largest participation
    factor ``|l_k,w r_w,k|`` (left and right eigenvectors: independent of the states'
    units)."""
    values, right = np.linalg.eig(loop.a)
    left = np.linalg.inv(right)
    wheel = loop.state_names.index("wheel.spin_rate")
    participation = np.abs(left[:, wheel] * right[wheel, :])
    real = (np.abs(values.imag) < 1e-9) & (np.abs(values) > 1e-6)
    return complex(values[int(np.argmax(np.where(real, participation, -1.0)))])


def linear(speed: float, labels: list[str]) -> dict[str, dict[str, float]]:
    results = {}
    for label in labels:
        case = CASES[label]
        model, point = braking_point(case, speed)
        evaluator = Evaluator(model.diagram())
        signals = evaluator.evaluate(0.0, point.states[:, None]).signals
        slip = float(np.real(signals[("tire", "slip_ratio")]).ravel()[0])
        record = evaluator.parameters()["tire"]

        def mu(s: float, record: Any = record) -> float:
            return float(np.asarray(friction_coefficient(np.asarray(s), record)))

        root = spin_root(open_loop(model, speed, point=point))
        closed = np.linalg.eigvals(braking_linearisation(model, speed, point).matrix)
        worst = closed[int(np.argmax(closed.real))]
        results[label] = {
            "peak_slip": float(np.tan(np.pi / (2.0 * case[1])) / case[0]),
            "effective_slip": slip, "mu": mu(slip),
            "mu_slope": (mu(slip + 1e-6) - mu(slip - 1e-6)) / 2e-6,
            "open_loop_spin_root": root.real,
            "closed_loop_growth_rate": float(worst.real),
            "closed_loop_frequency_hz": float(abs(worst.imag) / (2 * np.pi))}
    return results


#: When the pilot's force steps on in an ``onset`` run [s].
ONSET = 0.05


def free_rolling(case: tuple[float, float], speed: float
                 ) -> tuple[BlockModel, dict[str, float]]:
    """The case's model braking from :data:`ONSET`, and its free-rolling point at
    ``speed`` (solved with the pilot's force off, the latch and integral held at zero)."""
    rolling = load_config(CONFIG, [*_curve(case), "antiskid.brake_onset=10"]).model
    assert isinstance(rolling, BlockModel)
    free = dataclasses.replace(rolling.operating, hold=("antiskid.engaged", "antiskid.integral"),
                               guess={**rolling.operating.guess, "antiskid.engaged": 0.0,
                                      "antiskid.integral": 0.0, "antiskid.brake_force": 0.0,
                                      "wheel.spin_rate": speed / 0.33,
                                      "tire.longitudinal_deflection": 0.0})
    point = dataclasses.replace(rolling, operating=free).operating_point(speed)
    model = load_config(CONFIG, [*_curve(case), f"antiskid.brake_onset={ONSET!r}"]).model
    assert isinstance(model, BlockModel)
    return model, dict(zip(point.state_names, point.states, strict=True))


def time_run(label: str, speed: float, kick: float, t_end: float, out: str | None,
             brake_kernel: bool = False) -> dict[str, Any]:
    """From the braking point with the spin cut by ``kick``; ``kick < 0``: from free
    rolling, the pilot braking from :data:`ONSET` (the seed's brake application)."""
    from lgdyn.simulation.simulate import simulate

    if kick < 0.0:
        model, states = free_rolling(CASES[label], speed)
    else:
        model, point = braking_point(CASES[label], speed)
        states = dict(zip(point.state_names, point.states, strict=True))
        states["wheel.spin_rate"] *= 1.0 - kick
    start = dataclasses.replace(_for_kernel(model, brake_kernel),
                                operating=Operating(hold=tuple(states), guess=states))
    began = time.process_time()
    history = simulate(start, speed, t_end, {}, samples=int(1000 * t_end) + 1,
                       solver="radau5", rtol=1e-7, atol=1e-9, watch=["airframe.bending"],
                       forces=not brake_kernel)
    cpu = time.process_time() - began
    names = history.state_names
    x = np.asarray(history.states).reshape(-1, len(names))
    radius = float(np.asarray(model.blocks["antiskid"].static_radius))  # type: ignore[attr-defined]
    sigma = float(np.asarray(model.blocks["tire"].relaxation_length))  # type: ignore[attr-defined]
    estimated = 1.0 - x[:, names.index("wheel.spin_rate")] * radius / x[:, names.index(
        "aircraft.speed")]
    relaxed = x[:, names.index("tire.longitudinal_deflection")] / sigma
    times = np.asarray(history.times)
    if out:
        dataset = history.to_xarray()
        dataset["estimated_slip"] = (("time",), estimated)
        dataset["relaxed_slip"] = (("time",), relaxed)
        start_of = ("brakes applied at 0.05 s from free rolling" if kick < 0.0
                    else f"from the braking point, spin cut by {kick:g}")
        dataset.attrs["case"] = f"{label}: {start_of}, {speed:g} m/s"
        dataset.attrs["magic_stiffness"], dataset.attrs["magic_shape"] = CASES[label]
        partial = Path(out).with_suffix(".partial.nc")
        dataset.to_netcdf(partial)
        partial.replace(out)
    late = times > 0.5 * t_end
    forward = x[:, names.index("aircraft.speed")]
    braked = times >= (ONSET if kick < 0.0 else 0.0)
    mean_deceleration = (forward[braked][0] - forward[-1]) / (
        9.80665 * (times[-1] - times[braked][0]))
    return {"case": label, "kick": kick, "status": str(np.asarray(history.status).ravel()[0]),
            "cpu_s": cpu, "slip_max": float(np.nanmax(relaxed)),
            "estimated_slip_max": float(np.nanmax(estimated)),
            "estimated_slip_late_range": [float(np.nanmin(estimated[late])),
                                          float(np.nanmax(estimated[late]))],
            "relaxed_slip_end": float(relaxed[-1]),
            "speed_end": float(forward[-1]), "mean_deceleration_g": float(mean_deceleration)}


def figure(files: list[str], path: str) -> None:
    """The estimated slip (eq 7), the tire's relaxed slip and the brake force of the
    time runs written by ``--out``, one colour per run."""
    import matplotlib
    import xarray as xr

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(8.5, 12.0))
    grid = fig.add_gridspec(4, 1, height_ratios=(1.1, 1.0, 1.0, 1.0))
    curves = fig.add_subplot(grid[0])
    axes = [fig.add_subplot(grid[1])]
    axes += [fig.add_subplot(grid[k], sharex=axes[0]) for k in (2, 3)]
    slips = np.linspace(0.0, 1.0, 501)
    styles = ("-", "--", "-.", ":")
    for k, name in enumerate(files):
        data = xr.open_dataset(name)
        label = str(data.attrs.get("case", Path(name).stem))
        if "magic_stiffness" in data.attrs:
            curve = Evaluator(case_model((float(data.attrs["magic_stiffness"]), float(
                data.attrs["magic_shape"]))).diagram()).parameters()["tire"]
            mu = np.asarray(friction_coefficient(slips, curve), dtype=float)
            curves.plot(slips, mu, linestyle=styles[k % 4], color=f"C{k}",
                        label=label.split(": brakes")[0].split(": from")[0])
        t = data["time"].values
        force = data["state_value"].sel(state="antiskid.brake_force").values.reshape(-1)
        axes[0].plot(t, data["estimated_slip"].values, linestyle=styles[k % 4], label=label)
        axes[1].plot(t, data["relaxed_slip"].values, linestyle=styles[k % 4], label=label)
        axes[2].plot(t, force / 1e3, linestyle=styles[k % 4], label=label)
    curves.axvline(0.23, color="black", linewidth=0.8, linestyle=":")
    curves.text(0.235, 0.05, "effective slip at the target\n(eq 7's 0.3 is about 0.23)",
                fontsize=7)
    curves.set_xlabel("effective slip ratio (eq 2)")
    curves.set_ylabel("mu (the runway's curve)")
    curves.grid(True, alpha=0.3)
    curves.legend(fontsize=7, loc="lower right")
    axes[0].axhline(0.3, color="black", linewidth=0.8)
    axes[0].text(t[-1], 0.3, " target 0.3", va="bottom", ha="right", fontsize=7)
    axes[0].set_ylabel("estimated slip (eq 7)")
    axes[1].set_ylabel("tire slip u / sigma")
    axes[2].set_ylabel("brake force [kN]")
    axes[2].set_xlabel("time [s]")
    for axis in axes:
        axis.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7)
    curves.set_title("Seed 004 Fig. 9 cases: Flex gains, target 0.3, the runway's peak of mu "
                      "moved (tools/gear_walk_slip_target.py)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mode", choices=("linear", "time", "figure"))
    parser.add_argument("--cases", nargs="*", choices=tuple(CASES),
                        help="linear: the cases (default: all)")
    parser.add_argument("--load", nargs="*", default=[], help="figure: NetCDF files of runs")
    parser.add_argument("--png", help="figure: the file to draw")
    parser.add_argument("--speed", type=float, default=55.0, help="braking point [m/s]")
    parser.add_argument("--case", choices=tuple(CASES), default=CONDITION_1)
    parser.add_argument("--kick", type=float, default=0.1,
                        help="fraction of spin cut at the braking point; negative: brake "
                             "from free rolling at 0.05 s")
    parser.add_argument("--t-end", type=float, default=1.5, help="run length [s]")
    parser.add_argument("--out", help="NetCDF file of the time run")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--brake-kernel", action="store_true",
                        help="time: run on lgdyn brake's compiled kernel (its disturbance "
                             "block added, acting at 2.5 s)")
    args = parser.parse_args()
    if args.out and not Path(args.out).parent.is_dir():
        parser.error(f"--out: no directory {Path(args.out).parent}")
    if args.mode == "figure":
        if not args.png or not args.load:
            parser.error("figure needs --load FILES and --png FILE")
        figure(args.load, args.png)
        return
    result: Any = linear(args.speed, args.cases or list(CASES)) if args.mode == "linear" \
        else time_run(
        args.case, args.speed, args.kick, args.t_end, args.out, args.brake_kernel)
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
