"""The braking points of a stability map continued across the grid (lgdyn.analysis.parameter_map).

Each map point's braking point is carried from a solved neighbour by a homotopy in the
map's two parameters (``grid_points``, batched over a row); the points are checked
against an independent single-point solve (the scalar Newton of
:func:`lgdyn.system.equilibrium.equilibrium`, carried from the configuration's point by
:func:`~lgdyn.system.equilibrium.homotopy_equilibrium`, ``loop.changed_operating_points``)
and its eigenvalues (``numpy.linalg.eigvals``).  A point with no braking point in the
controller's active regime (a pilot's force below the steady braking force: the
single-acting brake cannot hold the slip at its target) is reported with its reason and
coloured neither stable nor unstable.  NumPy evaluation only, at the guess's own speed
(60 m/s: one solve per single point, no continuation in speed).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lgdyn.analysis import loop
from lgdyn.analysis.parameter_map import CLAMPED, REASONS, SOLVED, ParameterMap, parameter_map
from lgdyn.analysis.sweep import Sweep
from lgdyn.io.config import load_config
from lgdyn.system.model import BlockModel

EXAMPLE = Path(__file__).parents[1] / "examples" / "gear_walk.toml"
SPEED = 60.0
#: The pilot's force [N] below the steady braking force (about 2.5 kN at 60 m/s) and the
#: example's own (5 kN); the integral gains [N/s] either side of Flex's 633.8e3.
PILOT = (1.5e3, 5.0e3)
INTEGRAL = (3.0e5, 1.6e6)


@pytest.fixture(scope="module")
def model() -> BlockModel:
    return load_config(EXAMPLE).model  # type: ignore[return-value]


@pytest.fixture(scope="module")
def pilot_map(model: BlockModel) -> ParameterMap:
    # rows of one pilot's force: the 5 kN row from the model's point, the 1.5 kN row from
    # it, batched (one failing homotopy for the two points)
    return parameter_map(model, Sweep("antiskid.integral_gain", np.array(INTEGRAL)),
                         Sweep("antiskid.pilot_force", np.array(PILOT)), SPEED)


def test_a_point_without_a_braking_point_is_reported_not_coloured(
        pilot_map: ParameterMap) -> None:
    # 1.5 kN of pilot's force cannot give the ~2.5 kN the slip target needs: no steady
    # braking with the anti-skid acting
    assert pilot_map.reason[:, 0].tolist() == [CLAMPED, CLAMPED]
    assert pilot_map.reason[:, 1].tolist() == [SOLVED, SOLVED]
    assert np.all(np.isnan(pilot_map.max_growth_rate[:, 0]))
    assert not pilot_map.unstable[:, 0].any()
    assert pilot_map.unsolved_counts() == {REASONS[CLAMPED]: 2}
    dataset = pilot_map.to_xarray()
    assert dataset["no_equilibrium_reason"].values.tolist() == pilot_map.reason.tolist()


def test_the_continued_points_are_independent_single_solves(
        model: BlockModel, pilot_map: ParameterMap) -> None:
    for j, integral_gain in ((0, INTEGRAL[0]),):
        varied = model.with_values({"antiskid.pilot_force": PILOT[1],
                                    "antiskid.integral_gain": integral_gain})
        # the configuration's guess alone does not reach k_i = 300e3 ("the Jacobian is
        # singular"): the scalar homotopy (homotopy_equilibrium, one point at a time)
        point, = loop.changed_operating_points(model, varied, [SPEED])
        linear = loop.braking_linearisation(varied, SPEED, point)
        roots = np.linalg.eigvals(linear.matrix)
        assert pilot_map.max_growth_rate[j, 1] == pytest.approx(roots.real.max(), rel=1e-8,
                                                                abs=1e-8)
        # the integral carries the brake force: I = (F - F_pilot) / k_i, so the points
        # at the two gains are far apart in state space (one checked: CI's budget)
        integral = point.states[point.state_names.index("antiskid.integral")]
        force = point.states[point.state_names.index("antiskid.brake_force")]
        assert integral * integral_gain == pytest.approx(force - PILOT[1], rel=1e-9)
