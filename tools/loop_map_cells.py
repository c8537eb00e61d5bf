"""Cells of an ``lgdyn map`` of the braking loop against point analyses (issue 10, item 6).

    python tools/loop_map_cells.py MAP.nc --config examples/gear_walk.toml \
        [--set antiskid.gains=noflex] --speed 55 --cell X,Y [--cell X,Y ...]

For each cell (the map's two axes' values, SI; the nearest grid point is taken and must
match to 1e-9 relative) three numbers of the largest growth rate of all roots, and of the
gear-walk root:

* the map's (its NetCDF);
* an independent single solve with the speed frozen, as the map freezes it: the model
  with the cell's values set (``load_config`` with the overrides), its braking point
  carried from the model's own by the scalar homotopy and continued in speed
  (``loop.changed_operating_points``), the loop linearised (``braking_linearisation``),
  ``numpy.linalg.eigvals``;
* ``lgdyn eig CONFIG --set ... --speed V --json`` (a subprocess), which keeps the speed as
  a state: its roots differ from the frozen loop's by the speed's coupling (the drag's
  dependence on the speed), so it agrees to that, not to rounding.  Its largest growth rate
  leaves out the neutral modes it reports (the speed and the latch).  Where it fails
  (its Newton from the configuration's guess), its message is printed and its columns
  are NaN.

Prints a table; exit 1 where the map and the single frozen-speed solve differ by more
than TOLERANCE (1/s).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from lgdyn.analysis.loop import (
    braking_linearisation,
    changed_operating_points,
    controller_block,
    gear_walk_root,
    mode_shares,
    require_braking,
)
from lgdyn.io.config import load_config

#: The map against the single frozen-speed solve [1/s]: both are Newton to a scaled
#: residual of 1e-10 and one eigenvalue call on the same matrix, so they agree to the
#: solves' convergence (the previous maps: 6e-12 1/s).
TOLERANCE = 1e-8


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("map", type=Path, help="the map's NetCDF (lgdyn map --out)")
    parser.add_argument("--config", type=Path, required=True)
    parser.add_argument("--set", action="append", default=[], dest="overrides")
    parser.add_argument("--speed", type=float, required=True, help="the map's speed [m/s]")
    parser.add_argument("--cell", action="append", required=True, help="X,Y (SI)")
    args = parser.parse_args()
    data = xr.open_dataset(args.map)
    x_name, y_name = data["max_growth_rate"].dims
    base = require_braking(load_config(args.config, args.overrides).model)
    print(f"{x_name:>12s} {y_name:>12s} | {'map max':>13s} {'single max':>13s} "
          f"{'lgdyn eig max':>13s} | {'map walk':>13s} {'single walk':>13s} "
          f"{'eig walk':>13s} {'Hz':>7s}")
    worst = 0.0
    for cell in args.cell:
        x, y = (float(v) for v in cell.split(","))
        i = int(np.argmin(np.abs(data[x_name].values - x)))
        j = int(np.argmin(np.abs(data[y_name].values - y)))
        gx, gy = float(data[x_name].values[i]), float(data[y_name].values[j])
        if abs(gx - x) > 1e-9 * abs(x) or abs(gy - y) > 1e-9 * abs(y):
            sys.exit(f"--cell: {cell} is not a grid point (nearest {gx:g},{gy:g})")
        mapped = float(data["max_growth_rate"].values[i, j])
        mapped_walk = float(data["gear_walk_growth_rate"].values[i, j])
        sets = [*args.overrides, f"{x_name}={x!r}", f"{y_name}={y!r}"]
        changed = require_braking(load_config(args.config, sets).model)
        point = changed_operating_points(base, changed, [args.speed])[0]
        linear = braking_linearisation(changed, args.speed, point)
        roots = np.linalg.eigvals(linear.matrix)
        single = float(np.max(roots.real))
        walk = gear_walk_root(mode_shares(changed, linear, controller_block(changed)))
        single_walk = np.nan if walk is None else float(walk.real)
        eig = _lgdyn_eig(args.config, sets, args.speed)
        worst = max(worst, abs(mapped - single))
        print(f"{x:12.6g} {y:12.6g} | {mapped:+13.9f} {single:+13.9f} {eig[0]:+13.9f} | "
              f"{mapped_walk:+13.9f} {single_walk:+13.9f} {eig[1]:+13.9f} {eig[2]:7.3f}")
    print(f"largest |map - single| of the largest growth rate: {worst:.2e} 1/s "
          f"(tolerance {TOLERANCE:g})")
    if not worst <= TOLERANCE:
        sys.exit(1)


def _lgdyn_eig(config: Path, sets: list[str], speed: float) -> tuple[float, float, float]:
    """``lgdyn eig``'s largest growth rate (neutral modes left out), its gear-walk mode's
    growth rate and frequency."""
    command = ["lgdyn", "eig", str(config), "--speed", repr(speed), "--json"]
    for item in sets:
        command += ["--set", item]
    run = subprocess.run(command, check=False, capture_output=True, text=True)
    if run.returncode != 0:
        print(f"  lgdyn eig exit {run.returncode}: {run.stderr.strip()}")
        return np.nan, np.nan, np.nan
    result = json.loads(run.stdout)
    roots = np.array([complex(*v) for v in result["eigenvalues"]])
    neutral = np.zeros(roots.size, dtype=bool)
    for mode in result["neutral_modes"]:
        value = complex(*mode["eigenvalue"])
        near = np.flatnonzero(~neutral & (np.abs(roots - value) <= mode["tolerance"]))
        neutral[near[:mode["multiplicity"]]] = True
    walk = next(m for m in result["modes"] if m.get("name") == "gear_walk")
    return float(np.max(roots[~neutral].real)), float(walk["growth_rate"]), \
        float(walk["frequency_hz"])


if __name__ == "__main__":
    main()
