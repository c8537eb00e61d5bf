"""``lgdyn demo``: the bundled nose-gear study, end to end.

It takes Somieski's (1997) nose gear, shipped as ``lgdyn/data/nose_gear_demo.toml``,
and writes to the output folder:

* ``stability_map.nc`` / ``.png``: speed x shimmy-damper coefficient;
* ``critical_damping.nc`` / ``.png`` / ``.json``: the damper coefficient that
  meets seed 001's decay criterion, against speed;
* ``root_locus.nc`` / ``.png``: the eigenvalues against speed;
* ``critical_speeds.png``: crossings of the undamped gear;
* ``summary.txt``: the table printed at the end.
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path

import numpy as np
from tqdm import tqdm

from lgdyn.analysis import (
    Sweep,
    critical_damping,
    critical_speeds,
    eigen_analysis,
    root_locus,
    stability_map,
)
from lgdyn.core.modal import decay_criterion_damping_ratio
from lgdyn.io import load_config, save_dataset
from lgdyn.io.files import write_json
from lgdyn.plotting import (
    critical_damping_plot,
    critical_speeds_plot,
    root_locus_plot,
    save_figure,
    stability_map_plot,
)

DAMPER = "gear.torsional_damping"
KNOT = 1852.0 / 3600.0


def run_demo(out: Path) -> str:
    """Run the study, write its files into ``out`` and return the summary table."""
    source = importlib.resources.files("lgdyn") / "data" / "nose_gear_demo.toml"
    with importlib.resources.as_file(source) as path:
        config = load_config(path)
    model = config.model
    attrs = {"config": config.as_json(), "title": config.title}
    out.mkdir(parents=True, exist_ok=True)
    steps = tqdm(total=5, desc="lgdyn demo", unit="step")

    steps.set_postfix_str("stability map")
    speed_sweep = Sweep.linspace("speed", 2.0, 100.0, 197)
    damper_sweep = Sweep.linspace(DAMPER, 0.0, 200.0, 201)
    smap = stability_map(model, speed_sweep, damper_sweep)
    save_dataset(smap.to_xarray(), out / "stability_map.nc", attrs)
    target = decay_criterion_damping_ratio()
    save_figure(stability_map_plot(smap, target_damping_ratio=target), out / "stability_map.png")
    steps.update()

    steps.set_postfix_str("critical damping")
    speeds = np.linspace(2.0, 100.0, 50)
    damping = critical_damping(model, DAMPER, speeds)
    save_dataset(damping.to_xarray(), out / "critical_damping.nc", attrs)
    save_figure(critical_damping_plot(damping), out / "critical_damping.png")
    write_json(damping.to_dict(), out / "critical_damping.json")
    steps.update()

    steps.set_postfix_str("root locus")
    locus = root_locus(model, np.linspace(2.0, 100.0, 300))
    save_dataset(locus.to_xarray(), out / "root_locus.nc", attrs)
    save_figure(root_locus_plot(locus), out / "root_locus.png")
    steps.update()

    steps.set_postfix_str("critical speeds")
    undamped = model.with_values({DAMPER: 0.0})
    crossings = critical_speeds(undamped, 2.0, 100.0)
    save_figure(critical_speeds_plot(crossings), out / "critical_speeds.png")
    steps.update()

    steps.set_postfix_str("summary")
    nominal = float(model.value(DAMPER))
    lines = [
        f"lgdyn demo: {config.title}",
        f"shimmy damper {DAMPER} = {nominal:g} N*m*s/rad; target damping ratio "
        f"{damping.target_damping_ratio:.4f} (seed 001: 1/4 amplitude after 3 periods)",
        "",
        f"{'speed':>8} {'speed':>7} {'freq':>8} {'damping':>8} {'critical':>10} {'margin':>7}",
        f"{'[m/s]':>8} {'[kn]':>7} {'[Hz]':>8} {'ratio':>8} {'[N m s]':>10} {'[-]':>7}",
    ]
    for speed in (10.0, 20.0, 40.0, 60.0, 80.0, 100.0):
        eig = eigen_analysis(model, speed)
        least = min(eig.modes, key=lambda mode: mode.damping_ratio)
        critical = critical_damping(model, DAMPER, np.array([speed])).points[0]
        value = critical.critical_value
        margin = "inf" if not value else f"{nominal / value:.2f}"
        shown = "unreach." if value is None else f"{value:.4g}"
        lines.append(
            f"{speed:8.1f} {speed / KNOT:7.1f} {least.frequency_hz:8.2f} "
            f"{least.damping_ratio:8.4f} {shown:>10} {margin:>7}"
        )
    lines += ["", "undamped gear (no shimmy damper), critical speeds in 2..100 m/s:"]
    lines += [f"  {c.speed:.6f} m/s ({c.speed / KNOT:.2f} kn), {c.frequency_hz:.2f} Hz, "
              f"{c.direction}" for c in crossings.crossings] or ["  none"]
    lines += ["", f"map: {100 * smap.unstable_fraction:.1f} % of {smap.max_growth_rate.size} "
              "points unstable", f"files in {out}/"]
    table = "\n".join(lines)
    (out / "summary.txt").write_text(table + "\n", encoding="utf-8")
    steps.update()
    steps.close()
    print(table)
    return table
