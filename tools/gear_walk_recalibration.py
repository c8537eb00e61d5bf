"""The gear-walk examples' braking point and gear-walk roots, before and after a change.

    python tools/gear_walk_recalibration.py [--set PATH=VALUE ...] [--speeds 45,50,55,60]
        [--json]

For each of seed 004's three cases (the flexible gear with Table 2's Flex gains and with
its NoFlex gains, ``examples/gear_walk.toml``; the rigid gear with NoFlex,
``examples/gear_walk_rigid.toml``), with the ``--set`` overrides applied to both files:
the braking point at each speed (the configuration's own guess continued in speed,
:meth:`lgdyn.system.model.BlockModel.operating_points`; where that fails, the file's
point carried over to the changed parameters by the homotopy of
:func:`lgdyn.analysis.loop.changed_operating_points`), and there the effective slip, mu
and its slope, the main tire's load, the deceleration, the anti-skid's brake force, the
gear-walk root and the least stable root of all (the frozen-speed linearisation,
:func:`lgdyn.analysis.loop.gear_walk_over_speed`).  docs/gear_walk.md ("The
recalibration") quotes it with and without ``--set tire.magic_stiffness=2.5
tire.magic_peak=0.9`` (the calibration before stop 20).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from lgdyn.analysis.loop import changed_operating_points, gear_walk_over_speed
from lgdyn.components.tires.mu_slip import friction_coefficient
from lgdyn.io.config import load_config
from lgdyn.system.equilibrium import EquilibriumError
from lgdyn.system.evaluation import Evaluator
from lgdyn.system.model import BlockModel

ROOT = Path(__file__).resolve().parents[1]
G = 9.80665
#: The cases: label, file, the overrides that make it.
CASES = (("flexible, Flex", "examples/gear_walk.toml", ()),
         ("flexible, NoFlex", "examples/gear_walk.toml", ("antiskid.gains=noflex",)),
         ("rigid, NoFlex", "examples/gear_walk_rigid.toml", ()))


def _model(path: str, overrides: tuple[str, ...] | list[str]) -> BlockModel:
    model = load_config(ROOT / path, list(overrides)).model
    assert isinstance(model, BlockModel)
    return model


def braking_points(path: str, case: tuple[str, ...], changes: list[str],
                   speeds: list[float]) -> tuple[BlockModel, list[Any], str]:
    """The changed model, its points at ``speeds`` and how they were found."""
    model = _model(path, [*case, *changes])
    try:
        return model, model.operating_points(speeds), "the file's guess"
    except EquilibriumError:
        base = _model(path, case)
        return model, changed_operating_points(base, model, speeds), "homotopy"


def point_summary(model: BlockModel, point: Any) -> dict[str, float]:
    """Slip, mu, its slope, the tire's load, the deceleration and the brake force."""
    evaluator = Evaluator(model.diagram())
    signals = evaluator.evaluate(0.0, point.states[:, None]).signals
    record = evaluator.parameters()["tire"]

    def signal(block: str, name: str) -> float:
        return float(np.real(signals[(block, name)]).ravel()[0])

    def mu(s: float) -> float:
        return float(np.asarray(friction_coefficient(np.asarray(s), record)))

    slip = signal("tire", "slip_ratio")
    states = dict(zip(point.state_names, point.states, strict=True))
    rates = dict(zip(point.state_names, point.derivatives, strict=True))
    return {"effective_slip": slip, "estimated_slip": signal("antiskid", "estimated_slip"),
            "mu": mu(slip), "mu_slope": (mu(slip + 1e-6) - mu(slip - 1e-6)) / 2e-6,
            "tire_load": signal("main_vertical", "vertical_load"),
            "deceleration_g": -float(rates["aircraft.speed"]) / G,
            "brake_force": float(states["antiskid.brake_force"]),
            "brake_torque": signal("brake", "torque")}


def study(changes: list[str], speeds: list[float]) -> dict[str, Any]:
    results: dict[str, Any] = {}
    for label, path, case in CASES:
        model, points, how = braking_points(path, case, changes, speeds)
        scan = gear_walk_over_speed(model, speeds, points=points)
        results[label] = {"points_from": how, "rows": [
            {"speed": speed, **point_summary(model, point),
             "walk_growth_rate": float(scan.gear_walk_growth_rate[i]),
             "walk_frequency_hz": float(scan.gear_walk_frequency_hz[i]),
             "max_growth_rate": float(scan.max_growth_rate[i]),
             "max_growth_frequency_hz": float(scan.max_growth_frequency_hz[i])}
            for i, (speed, point) in enumerate(zip(speeds, points, strict=True))]}
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--set", nargs="*", default=[], dest="changes",
                        help="PATH=VALUE overrides applied to both files")
    parser.add_argument("--speeds", default="45,50,55,60", help="speeds [m/s], comma-separated")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    speeds = [float(v) for v in args.speeds.split(",")]
    results = study(list(args.changes), speeds)
    if args.json:
        print(json.dumps(results, indent=1))
        return
    for label, result in results.items():
        print(f"{label} (points from {result['points_from']})")
        print("  V [m/s]  SR eff  SR est   mu     dmu/dSR  Fz [kN]  decel [g]  F_b [kN]"
              "  walk [1/s] at [Hz]   largest [1/s] at [Hz]")
        for row in result["rows"]:
            print(f"  {row['speed']:6.1f}  {row['effective_slip']:.4f}  "
                  f"{row['estimated_slip']:.4f}  {row['mu']:.4f}  {row['mu_slope']:+.3f}  "
                  f"{row['tire_load'] / 1e3:7.2f}  {row['deceleration_g']:.4f}   "
                  f"{row['brake_force'] / 1e3:6.3f}  {row['walk_growth_rate']:+8.3f} at "
                  f"{row['walk_frequency_hz']:6.2f}   {row['max_growth_rate']:+8.3f} at "
                  f"{row['max_growth_frequency_hz']:6.2f}")


if __name__ == "__main__":
    main()
