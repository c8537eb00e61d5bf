"""Smoothing of a non-smooth law and the convergence of a cycle as it vanishes (issue 12
item 4), on examples/subcritical_nlg.toml's friction law ``-T tanh(psi'/w_s)``, which
tends to Coulomb friction ``-T sign(psi')`` as ``w_s -> 0`` (``T`` held).

The inner (unstable) cycle at 40 m/s keeps the tire inside its linear range (0.03 rad
of yaw against the 5 deg saturation), so the friction is its only non-smooth law: its
amplitude converges at second order in ``w_s`` (tools/continuation_smoothing.py: from
1.25 to 0.156 rad/s the differences fall by 4.3 to 4.9 per halving).  The trivial
multiplier measures how well the mesh resolves the narrowing switch in time (about
``w_s / |psi''|``): on the tool's 40 intervals it is 1e-12 to 1e-6 off 1, on this
test's 20 it reaches 4.1e-4 at ``w_s = 0.156 rad/s`` (held below 1e-3).
"""

from __future__ import annotations

import numpy as np
import pytest

from lgdyn.analysis.continuation.branch import Bifurcation
from lgdyn.analysis.continuation.equilibria import continue_equilibria
from lgdyn.analysis.continuation.field import model_field
from lgdyn.analysis.continuation.periodic import REACHED_END, CycleOptions, continue_cycles
from lgdyn.analysis.continuation.smoothing import cycles_as_smoothing_vanishes
from lgdyn.analysis.continuation.two_parameter import Restricted
from lgdyn.core.errors import ParameterError
from lgdyn.io.config import load_config

SMOOTHING = "gear.friction_smoothing_rate"


@pytest.fixture(scope="module")
def inner_cycle():
    """The field in (speed, w_s) and the inner cycle at 40 m/s, w_s = 5 rad/s."""
    model = load_config("examples/subcritical_nlg.toml").model
    field = model_field(model, ["speed", SMOOTHING], values={"speed": 30.0, SMOOTHING: 5.0})
    (hopf,) = continue_equilibria(Restricted(field, 0, 5.0), 30.0, 60.0).bifurcations
    start = Bifurcation("hopf", (float(hopf.parameter), 5.0), 0, hopf.frequency_hz, hopf.state)
    cycles = continue_cycles(field, start, 40.0, CycleOptions(ntst=20, step=0.3, max_step=6.0))
    assert cycles.end_reason == REACHED_END and cycles.points[-1].parameter == 40.0
    return field, cycles.points[-1].orbit


def test_cycle_converges_at_second_order_as_the_smoothing_vanishes(inner_cycle):
    field, orbit = inner_cycle
    rows = cycles_as_smoothing_vanishes(field, orbit, (1.25, 0.625, 0.3125, 0.15625))
    assert [r.smoothing for r in rows] == [1.25, 0.625, 0.3125, 0.15625]
    assert all(r.parameter == 40.0 for r in rows)
    yaw = np.array([r.amplitude["gear.yaw"] for r in rows])
    period = np.array([r.period for r in rows])
    steps = np.abs(np.diff(yaw))
    # second order: each halving of w_s cuts the change by about 4 (3 leaves room)
    assert np.all(steps[1:] < steps[:-1] / 3.0)
    assert np.all(np.diff(yaw) > 0) and np.all(np.diff(period) > 0)
    assert max(r.trivial_error for r in rows) < 1e-3
    assert yaw[-1] < np.radians(5.0)          # the tire stayed linear: the test's premise


def test_smoothing_values_are_checked(inner_cycle):
    field, orbit = inner_cycle
    with pytest.raises(ParameterError, match="positive"):
        cycles_as_smoothing_vanishes(field, orbit, (1.0, 0.0))
    with pytest.raises(ParameterError, match="two parameters"):
        cycles_as_smoothing_vanishes(Restricted(field, 0, 5.0), orbit, (1.0,))
