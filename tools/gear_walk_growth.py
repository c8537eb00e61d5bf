"""Eigen-analysis against the time domain on seed 004's representative gear (issue 10,
item 6): the gear walk's growth rate and frequency, Flex and NoFlex gains.

    python tools/gear_walk_growth.py [--t-end 2.4] [--nudge 0.005] [--json]

Each gain set on the flexible gear (examples/gear_walk.toml): the nonlinear model
integrated from its steady braking point at 60 m/s (the example's [run] speed; the speed
free, so the aircraft decelerates) with the axle's bending rate nudged by ``--nudge``
m/s (a walk of about 0.04 mm: small beside the limit cycle's 35 mm, so the growth is the
linear one until NoFlex, at +2.5 to +4.7 1/s, saturates after about 1.7 s), by lgdyn's
compiled Radau IIA
(rtol 1e-8, atol 1e-10).  The walk coordinate (the leg's bending) is read band-limited
above 5 Hz (:func:`lgdyn.analysis.braking.band_limited_walk`, as ``lgdyn brake`` reads
it) in 0.5 s windows; each window's growth rate and frequency are set against the
frozen-speed loop's gear-walk root at the speed the aircraft has in the window's middle
(:func:`lgdyn.analysis.loop.gear_walk_over_speed`), and against its least stable root
(the one a nudged run's growth follows where it is the walk: NoFlex's loop has a second
root near 22 Hz, the controller's, which the gear-walk naming picks below 60 m/s;
docs/gear_walk_studies.md section 5).  A window where the walk has grown to the
saturation of the single-acting brake (millimetres) measures the limit cycle, not the
linear root.

The model integrated is the one ``lgdyn brake`` integrates (seed 004's disturbance block
on the axle, here after the run's end; the walk coordinate watched, no force outputs),
so the compiled kernel of ``lgdyn brake examples/gear_walk.toml`` serves.  Quoted in
docs/gear_walk_studies.md (section 5, "Eigen-analysis against the time domain").
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from lgdyn.analysis.braking import RATE, band_limited_walk, find_roles, with_disturbance
from lgdyn.analysis.loop import gear_walk_over_speed
from lgdyn.io.config import load_config
from lgdyn.simulation.simulate import simulate

ROOT = Path(__file__).resolve().parents[1]
SPEED = 60.0
WINDOW = 0.5


def growth_table(gains: str, t_end: float, nudge: float) -> list[dict[str, float]]:
    """Per window: its span, mid speed, the time domain's and the eigenvalue's growth
    rate [1/s] and frequency [Hz]."""
    model = load_config(ROOT / "examples/gear_walk.toml", [f"antiskid.gains={gains}"]).model
    # The roles from the roll before braking (an onset after the start: the free-rolling
    # point; the example brakes from 0 s, so its own start would be a braked one).
    roles = find_roles(model.with_values({"antiskid.brake_onset": 1.0}), SPEED)
    prepared = with_disturbance(model, roles)
    history = simulate(prepared, SPEED, t_end, {"airframe.bending_rate": nudge},
                       samples=int(RATE * t_end) + 1, rtol=1e-8, atol=1e-10,
                       solver="radau5", watch=[roles.walk_state], forces=False)
    status = str(np.asarray(history.status).reshape(-1)[0])
    if status != "ok":
        raise RuntimeError(f"{gains}: the run ended {status}")
    times = np.asarray(history.times, dtype=float)
    walk = np.asarray(history.signal(roles.walk_state), dtype=float).reshape(-1)
    speed = np.asarray(history.signal("aircraft.speed"), dtype=float).reshape(-1)
    starts = np.arange(0.2, t_end - 0.2 - WINDOW + 1e-9, WINDOW)
    mids = [float(np.interp(s + 0.5 * WINDOW, times, speed)) for s in starts]
    scan = gear_walk_over_speed(model, mids)
    rows = []
    for i, start in enumerate(starts):
        measured = band_limited_walk(times, walk, float(start), float(start + WINDOW))
        rows.append({"start": float(start), "stop": float(start + WINDOW), "speed": mids[i],
                     "time_growth": float("nan") if measured.growth_rate is None
                     else measured.growth_rate,
                     "time_frequency_hz": float("nan") if measured.frequency_hz is None
                     else measured.frequency_hz,
                     "eigen_growth": float(scan.gear_walk_growth_rate[i]),
                     "eigen_frequency_hz": float(scan.gear_walk_frequency_hz[i]),
                     "least_stable_growth": float(scan.max_growth_rate[i]),
                     "least_stable_frequency_hz": float(scan.max_growth_frequency_hz[i]),
                     "peak_to_peak": measured.peak_to_peak})
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t-end", type=float, default=2.4, help="run length [s] (< 2.5)")
    parser.add_argument("--nudge", type=float, default=0.005, help="bending rate [m/s]")
    parser.add_argument("--json", action="store_true", help="print JSON")
    args = parser.parse_args()
    tables = {gains: growth_table(gains, args.t_end, args.nudge) for gains in ("flex", "noflex")}
    if args.json:
        print(json.dumps(tables, indent=1))
        return
    for gains, rows in tables.items():
        print(gains)
        print("  window [s]   speed [m/s]  time: growth [1/s], f [Hz]   gear-walk root: "
              "growth, f   difference   least stable root: growth, f   difference   "
              "p-p [mm]")
        for r in rows:
            difference = (r["time_growth"] - r["eigen_growth"]) / abs(r["eigen_growth"])
            least = ((r["time_growth"] - r["least_stable_growth"])
                     / abs(r["least_stable_growth"]))
            print(f"  {r['start']:.1f}-{r['stop']:.1f}    {r['speed']:8.2f}     "
                  f"{r['time_growth']:9.4f}, {r['time_frequency_hz']:8.4f}      "
                  f"{r['eigen_growth']:9.4f}, {r['eigen_frequency_hz']:8.4f}   "
                  f"{100 * difference:+8.2f} %   "
                  f"{r['least_stable_growth']:9.4f}, {r['least_stable_frequency_hz']:8.4f}   "
                  f"{100 * least:+8.2f} %   {1e3 * r['peak_to_peak']:.4f}")


if __name__ == "__main__":
    main()
