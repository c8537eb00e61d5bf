"""Seed 004's controller studies on the representative gear by the frozen-speed linear
analysis (tools/gear_walk_studies.py, docs/gear_walk_linear.md "Seed 004's controller
studies, linear"): the braking point carried over to a case's parameters by a homotopy
(lgdyn.system.equilibrium.homotopy_equilibrium) and the gear-walk root of each case.

NumPy evaluation only (no compiled kernel); the speeds are the fewest that show each
finding.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from lgdyn.analysis.loop import changed_operating_points, gear_walk_over_speed, parameter_changes
from lgdyn.core.errors import ParameterError
from lgdyn.io.config import load_config
from lgdyn.system.equilibrium import EquilibriumError
from lgdyn.system.evaluation import Evaluator
from lgdyn.system.model import BlockModel

ROOT = Path(__file__).resolve().parents[1]
FLEXIBLE = ROOT / "examples" / "gear_walk.toml"
#: Seed 004 sec. 4.1: f_B = 40 Hz, f_d = 50 Hz (against Table 2's 20 and 25).
WIDE = ("antiskid.filter_frequency=40 Hz", "antiskid.derivative_cutoff=50 Hz")


@pytest.fixture(scope="module")
def noflex() -> BlockModel:
    return load_config(FLEXIBLE, ["antiskid.gains=noflex"]).model


def _steady(model: BlockModel, states: np.ndarray) -> float:
    """The largest free rate [SI/s] at ``states`` (the speed, distance and latch aside)."""
    rates = np.real(Evaluator(model.diagram()).evaluate(0.0, states[:, None]).derivatives[:, 0])
    names = model.state_names
    free = [i for i, n in enumerate(names)
            if n not in ("aircraft.speed", "aircraft.distance", "antiskid.engaged")]
    return float(np.abs(rates[free]).max())


def test_a_wider_bandwidth_keeps_the_point_and_cures_noflex_walk(noflex: BlockModel) -> None:
    """Seed 004 sec. 4.1: f_B/f_d from 20/25 to 40/50 Hz "suppresses the instability in
    NoFlex".  Newton alone from the configuration's guess does not reach the Flex gains'
    40/50 Hz point (the single-acting clamp on the way: a singular Jacobian); carried over
    by the homotopy it is the 20/25 Hz point (a steady state does not depend on the
    filters' cut-offs: to rounding).  With NoFlex gains at 60 m/s the gear-walk root grows
    at 20/25 Hz (+1.96 1/s measured on the recalibrated example, 22.32 Hz; +0.72 on the
    earlier curve) and decays at 40/50 Hz (-4.67 1/s; -6.68 before), nothing else growing
    there (least stable root -0.44 1/s)."""
    flex = load_config(FLEXIBLE).model
    wide_flex = load_config(FLEXIBLE, list(WIDE)).model
    assert parameter_changes(flex, wide_flex) == {"antiskid.filter_frequency": (20.0, 40.0),
                                                  "antiskid.derivative_cutoff": (25.0, 50.0)}
    with pytest.raises(EquilibriumError, match="singular"):
        wide_flex.operating_points([60.0])
    base = flex.operating_points([60.0])
    carried = changed_operating_points(flex, wide_flex, [60.0], start=base[0])
    assert np.allclose(carried[0].states, base[0].states, rtol=1e-9, atol=1e-12)
    assert _steady(wide_flex, carried[0].states) < 1e-6

    wide = load_config(FLEXIBLE, ["antiskid.gains=noflex", *WIDE]).model
    points = noflex.operating_points([60.0])
    narrow = gear_walk_over_speed(noflex, [60.0], points=points)
    broad = gear_walk_over_speed(wide, [60.0],
                                 points=changed_operating_points(noflex, wide, [60.0],
                                                                 start=points[0]))
    assert narrow.gear_walk_growth_rate[0] > 1.0    # the earlier curve: +0.72
    assert broad.gear_walk_growth_rate[0] < -3.0
    assert broad.max_growth_rate[0] < 0.0          # nothing else grows there either
    with pytest.raises(ParameterError, match="one operating point per speed"):
        gear_walk_over_speed(wide, [55.0, 60.0], points=points)


def test_a_changed_slip_target_moves_the_wheel_to_it() -> None:
    """The homotopy reaches a point the guess is far from: the slip target 0.30 -> 0.50
    (the flexible gear, Flex gains), the wheel then at ``V (1 - 0.5) / R`` (eq 7,
    R = 0.30 m) to 1e-9, every free rate steady.  A changed model without one of the
    blocks is refused, naming it."""
    model = load_config(FLEXIBLE).model
    target = load_config(FLEXIBLE, ["antiskid.slip_target=0.5"]).model
    point, = changed_operating_points(model, target, [60.0])
    states = dict(zip(point.state_names, point.states, strict=True))
    assert states["wheel.spin_rate"] == pytest.approx(60.0 * 0.5 / 0.30, rel=1e-9)
    assert _steady(target, point.states) < 1e-6
    other = dataclasses.replace(
        model, blocks={k: v for k, v in model.blocks.items() if k != "accelerometer"},
        connections=tuple(c for c in model.connections if "accelerometer" not in "".join(c)))
    with pytest.raises(ParameterError, match="accelerometer"):
        parameter_changes(model, other)
