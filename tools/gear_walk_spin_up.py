"""Spin-up peaks of seed 004's representative gear against the touchdown's sink speed.

    python tools/gear_walk_spin_up.py [--sinks 1,2,3] [--t-end 0.3] [--json]
    python tools/gear_walk_spin_up.py --table1 [--t-end 0.3] [--json]

Seed 004 sec. 3: the axle's fore-aft acceleration during the wheel's spin-up, +/-7 g at 34
Hz with a rigid gear-fuselage attachment and +/-21 g at 23 Hz with the flexible one.  On
the recalibrated example (stop 20) the model gives 21.2 and 28.1 g at a 1 m/s sink speed
(docs/gear_walk.md, "Spin-up").  The seed does not give its touchdown conditions; this tool
runs the touchdown of ``tests/test_gear_walk.py`` (the main tire just touching, oleo
extended, level, the wheel at rest, brakes off, 60 m/s) at each sink speed, for the
flexible attachment and for its stiff limit (the attachment 1000x stiffer: the rigid case,
as the test runs it), and prints the frequency and the largest |reading| of the
accelerometer (its extrema located on the solver's dense solution) and the time the wheel
takes to spin up (its speed at the 0.33 m rolling radius first above 0.9 of the forward
speed).  Quoted in docs/gear_walk.md ("Spin-up: the sink speed").  ``--table1``: seed 004's
Table 1 on the flexible gear at a 1 m/s sink, the change [%] of the peak reading and of the
peak axle displacement in the aircraft's frame (:func:`axle_displacement`, during the
spin-up: to two ringing periods after the wheel has spun up) for +/-5 % of each stiffness
(:data:`TABLE_1`; the tire's longitudinal stiffness ``C_s / sigma`` through the relaxation
length).  Seed 004 runs 0.5 s after touchdown: ``--t-end 0.5``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path
from types import SimpleNamespace
from typing import TYPE_CHECKING, Any

import numpy as np

from lgdyn.io.config import load_config
from lgdyn.simulation.simulate import simulate
from lgdyn.system.model import Operating

if TYPE_CHECKING:
    from types import ModuleType

ROOT = Path(__file__).resolve().parents[1]
GRAVITY = 9.80665
RIGID_LIMIT = "airframe.attachment_stiffness=3.9e9"


def example_model(overrides: tuple[str, ...], brake_kernel: bool = False) -> Any:
    """``examples/gear_walk.toml`` with ``overrides``; with ``brake_kernel`` (``--brake-kernel``)
    ``lgdyn brake``'s disturbance block added (seed 004's 600 N pulse at 2.5 s, after any
    spin-up run ends: it never acts), so that the runs use the kernel ``lgdyn brake`` has
    already compiled for the example: one compile fewer on a loaded machine."""
    model = load_config(ROOT / "examples/gear_walk.toml", list(overrides)).model
    if not brake_kernel:
        return model
    from lgdyn.analysis.braking import find_roles, with_disturbance
    from lgdyn.system.model import BlockModel

    assert isinstance(model, BlockModel)
    return with_disturbance(model, find_roles(model.with_values(
        {"antiskid.brake_onset": 10.0}), 60.0))


#: The axle's port on the structure (seed 004's displacement is the axle's).
AXLE = ("airframe", "contact")


def axle_displacement(model: Any, times: np.ndarray, states: np.ndarray,
                      names: tuple[str, ...]) -> np.ndarray:
    """The axle's fore-aft displacement in the aircraft's frame (the CG's: the port's
    ``x`` less the distance run), from its value at touchdown [m], at ``times``: seed 004
    Table 1's ``x``, from the block equations on the run's sampled states."""
    from lgdyn.system.evaluation import Evaluator

    evaluator = Evaluator(model.diagram())
    order = [names.index(name) for name in evaluator.state_names]
    signals = evaluator.evaluate(times, states[:, order].T).signals
    distance = signals.get((AXLE[0], "distance"))   # as lgdyn.analysis.braking reads it
    relative = (np.real(np.asarray(signals[(AXLE[0], f"{AXLE[1]}.x")], dtype=complex))
                - (0.0 if distance is None else np.real(np.asarray(distance, dtype=complex))))
    return np.broadcast_to(relative, times.shape) - float(np.ravel(relative)[0])


def touchdown(sink: float, overrides: tuple[str, ...], t_end: float,
              brake_kernel: bool = False) -> dict[str, float]:
    """The spin-up at ``sink`` [m/s]: frequency [Hz], peak readings [g], spin-up time [s]."""
    model = example_model(("antiskid.brake_onset=10", *overrides), brake_kernel)
    free = dataclasses.replace(model.operating, hold=("antiskid.engaged", "antiskid.integral"),
                               guess={**model.operating.guess, "antiskid.engaged": 0.0,
                                      "antiskid.integral": 0.0, "antiskid.brake_force": 0.0,
                                      "wheel.spin_rate": 180.0,
                                      "tire.longitudinal_deflection": 0.0})
    point = dataclasses.replace(model, operating=free).operating_point(60.0)
    states = dict(zip(point.state_names, point.states, strict=True))
    states.update({"wheel.spin_rate": 0.0, "tire.longitudinal_deflection": 0.0,
                   "airframe.heave": 0.34 + 0.3 + 1.2, "airframe.pitch": 0.0,
                   "airframe.stroke": 0.0, "airframe.bending": 0.0,
                   "airframe.nose_stroke": 0.0, "airframe.heave_rate": -sink})
    if "airframe.attachment" in states:
        states["airframe.attachment"] = 0.0
    start = dataclasses.replace(model, operating=Operating(hold=tuple(states), guess=states))
    history = simulate(start, 60.0, t_end, {}, samples=int(5000 * t_end) + 1,
                       solver="radau5", rtol=1e-7, atol=1e-9, watch=["accelerometer.reading"],
                       forces=not brake_kernel)
    status = str(np.asarray(history.status).reshape(-1)[0])
    if status != "ok":
        raise RuntimeError(f"sink {sink} m/s: the run ended {status}")
    times, values = history.turning_points("accelerometer.reading")[0]
    large = times[np.abs(values) > 0.2 * np.abs(values).max()]
    t = np.asarray(history.times, dtype=float)
    spin = np.asarray(history.signal("wheel.spin_rate"), dtype=float).reshape(-1)
    speed = np.asarray(history.signal("aircraft.speed"), dtype=float).reshape(-1)
    spun = np.flatnonzero(spin * 0.33 > 0.9 * speed)
    displacement = axle_displacement(start, t, np.asarray(history.states, dtype=float)
                                     .reshape(t.size, -1), tuple(history.state_names))
    frequency = 0.5 / float(np.mean(np.diff(large[:8])))
    spun_at = float(t[spun[0]]) if spun.size else float("nan")
    # Table 1's displacement "during spin-up": to two ringing periods after the wheel has
    # spun up (later the body's heave and pitch move the axle against the CG more slowly).
    window = t <= spun_at + 2.0 / frequency
    return {"frequency_hz": frequency,
            "peak_displacement_mm": 1e3 * float(np.abs(displacement[window]).max()),
            "peak_displacement_time": float(t[window][int(np.argmax(np.abs(
                displacement[window])))]),
            "run_peak_displacement_mm": 1e3 * float(np.abs(displacement).max()),
            "run_peak_displacement_time": float(t[int(np.argmax(np.abs(displacement)))]),
            "peak_g": float(np.abs(values).max()) / GRAVITY,
            "positive_g": float(values.max()) / GRAVITY,
            "negative_g": float(values.min()) / GRAVITY,
            "spin_up_time": spun_at}


#: The structure's coordinates (flexible attachment) and the two the axle moves by.
COORDINATES = ("heave", "pitch", "stroke", "bending", "attachment", "nose_stroke")
AXLE_COORDINATES = ("bending", "attachment")
#: The complex step of the stiffness's derivative.
STEP = 1e-30


def _structure() -> ModuleType:
    from lgdyn.components.structures.derived import gear_walk_flexible

    return gear_walk_flexible


def _state(values: dict[str, Any]) -> SimpleNamespace:
    return SimpleNamespace(**values, **{f"{k}_rate": 0.0 for k in values})


def axle_modes(stroke: float = 0.0, overrides: tuple[str, ...] = ()
               ) -> tuple[np.ndarray, np.ndarray, float]:
    """The flexible gear's fore-aft modes with the body held level (the leg's bending and
    the attachment's rotation free; gravity's terms included), at oleo ``stroke`` [m]:
    ``(frequencies [Hz], participations, sum)``.  A mode's participation at the axle is
    ``m_a x_j^2 / m_j`` (``x_j`` the axle's fore-aft displacement ``bending - (L_m - s)
    attachment`` in the mode, ``m_j`` its modal mass); they sum to ``m_a c^T M^-1 c = 1``
    (the axle is a point mass ``m_a`` on springs, so a step force ``F`` on it starts
    at ``F / m_a`` whatever the stiffnesses), and a step's first acceleration is
    ``F / m_a`` on either gear."""
    import scipy.linalg

    module = _structure()
    block = load_config(ROOT / "examples/gear_walk.toml", list(overrides)).model.blocks[
        "airframe"]
    p = SimpleNamespace(**block.parameter_values())  # type: ignore[attr-defined]
    at = {"heave": 1.6, "pitch": 0.0, "stroke": stroke, "bending": 0.0, "attachment": 0.0,
          "nose_stroke": 0.1}
    keep = [COORDINATES.index(n) for n in AXLE_COORDINATES]
    mass = np.array(module.gear_walk_flexible_mass_matrix(_state(at), p), dtype=float)
    u = SimpleNamespace(brake_moment=0.0, speed=60.0, distance=0.0)
    stiffness = np.zeros((len(COORDINATES), len(COORDINATES)))
    for j, name in enumerate(COORDINATES):
        shifted = {**at, name: at[name] + STEP * 1j}
        forces = np.array(module.gear_walk_flexible_forces(0.0, _state(shifted), u, p),
                          dtype=complex)
        stiffness[:, j] = -forces.imag / STEP
    m, k = mass[np.ix_(keep, keep)], stiffness[np.ix_(keep, keep)]
    axle = np.array([1.0, -(p.main_extended_length - stroke)])
    values, vectors = scipy.linalg.eig(k, m)
    order = np.argsort(values.real)
    frequencies = np.sqrt(values.real[order]) / (2.0 * np.pi)
    shares = np.array([p.axle_mass * (axle @ v) ** 2 / (v @ m @ v)
                       for v in vectors.real.T[order]])
    return frequencies, shares, float(p.axle_mass * axle @ np.linalg.solve(m, axle))


def collapse_peak(tau: float, frequency_hz: float, participation: float = 1.0) -> float:
    """The free acceleration amplitude, over ``Delta F / m_a``, that a mode of
    ``frequency_hz`` and axle ``participation`` keeps after a drag ``Delta F`` (applied
    long before, quasi-statically) collapses as ``Delta F exp(-t / tau)``:
    ``participation / sqrt(1 + (omega tau)^2)`` (``x'' + omega^2 x = F / m`` solved in
    closed form; ``tau = 0`` is the step)."""
    omega = 2.0 * np.pi * frequency_hz
    return participation / float(np.sqrt(1.0 + (omega * tau) ** 2))


def collapse_ratio(tau: float, rigid: tuple[float, float], flexible: tuple[float, float]
                   ) -> float:
    """The flexible/rigid ratio of :func:`collapse_peak` (each a ``(frequency [Hz],
    participation)``): from ``p_f / p_r`` (a step) up to ``p_f f_r / (p_r f_f)`` (a slow
    collapse, ``omega tau >> 1``), increasing in ``tau``."""
    return collapse_peak(tau, *flexible) / collapse_peak(tau, *rigid)


#: Table 1's rows: (label, key, its value in examples/gear_walk.toml, whether the
#: stiffness goes as the value's reciprocal).
TABLE_1 = (("tire longitudinal (C_s / sigma)", "tire.relaxation_length", 0.2, True),
           ("MLG structural (k_x)", "airframe.bending_stiffness", 4.6e6, False),
           ("MLG-fuselage attachment (k_phi)", "airframe.attachment_stiffness", 3.9e6, False))


def table_1(t_end: float, brake_kernel: bool = False) -> dict[str, Any]:
    """The flexible gear's 1 m/s spin-up, and each stiffness of :data:`TABLE_1` at +5 %
    and -5 %: the peak reading [g] and its change [%]."""
    base = touchdown(1.0, (), t_end, brake_kernel)
    rows: dict[str, Any] = {"base": base}
    for label, key, value, reciprocal in TABLE_1:
        for change in (0.05, -0.05):
            factor = 1.0 / (1.0 + change) if reciprocal else 1.0 + change
            run = touchdown(1.0, (f"{key}={value * factor!r}",), t_end, brake_kernel)
            rows[f"{label} {change:+.0%}"] = {
                **run, "peak_change_percent": 100.0 * (run["peak_g"] / base["peak_g"] - 1.0),
                "displacement_change_percent": 100.0 * (
                    run["peak_displacement_mm"] / base["peak_displacement_mm"] - 1.0)}
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sinks", default="1,2,3", help="sink speeds [m/s], comma-separated")
    parser.add_argument("--t-end", type=float, default=0.3, help="run length [s]")
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.add_argument("--table1", action="store_true",
                        help="seed 004's Table 1: +/-5 %% of each stiffness, 1 m/s sink")
    parser.add_argument("--brake-kernel", action="store_true",
                        help="run on lgdyn brake's compiled kernel (its disturbance block "
                             "added, acting at 2.5 s)")
    args = parser.parse_args()
    if args.table1:
        rows = table_1(args.t_end, args.brake_kernel)
        if args.json:
            print(json.dumps(rows, indent=1))
            return
        for label, r in rows.items():
            change = r.get("peak_change_percent")
            moved = r.get("displacement_change_percent")
            print(f"{label:40s} {r['frequency_hz']:6.2f} Hz, peak {r['peak_g']:7.3f} g"
                  + ("" if change is None else f" ({change:+.2f} %)")
                  + f", peak axle displacement {r['peak_displacement_mm']:7.3f} mm"
                  + ("" if moved is None else f" ({moved:+.2f} %)"), flush=True)
        return
    results = {}
    for sink in (float(s) for s in args.sinks.split(",")):
        for label, overrides in (("rigid limit", (RIGID_LIMIT,)), ("flexible", ())):
            results[f"{label}, sink {sink:g} m/s"] = touchdown(sink, overrides, args.t_end,
                                                               args.brake_kernel)
            if not args.json:
                r = results[f"{label}, sink {sink:g} m/s"]
                print(f"{label:12s} sink {sink:4.2f} m/s: {r['frequency_hz']:6.2f} Hz, peak "
                      f"{r['peak_g']:6.2f} g (+{r['positive_g']:.2f} / {r['negative_g']:.2f}), "
                      f"spun up (V r_0.33 / V > 0.9) at {r['spin_up_time'] * 1e3:.1f} ms",
                      flush=True)
    if args.json:
        print(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
