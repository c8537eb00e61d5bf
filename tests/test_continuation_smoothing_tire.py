"""The saturating shimmy cycle of Somieski's nonlinear gear as the tire's smoothing
vanishes (issue 12 item 4): ``tire.saturation_smoothing`` ``w`` rounds the side
force's saturation (5 deg) and the aligning cut-off (10 deg) within ``C w ln 2``
(lgdyn.components.tires._smoothing), and the cycle converges to the exact law's at
second order in ``w``.

On 80 intervals (``python tools/continuation_smoothing.py tire``, docs/continuation.md)
the changes of the yaw amplitude fall by 3.9 to 4.5 per halving of ``w`` from 0.01 to
0.01/128 rad, the trivial multiplier stays within 1.3e-7 of 1 (the exact law's: 3.4e-4)
and the second-order extrapolation lands 6.5e-8 rad from ``lgdyn simulate``'s located
peaks of the exact law.  This test does the first four values on 20 intervals, after
checking the smoothed field against the exact one within the closed-form bound.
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
from lgdyn.io.config import load_config

SMOOTHING = "tire.saturation_smoothing"
SPEED = 40.0
#: lgdyn simulate's located yaw peaks at 40 m/s, exact law, torsional damping 20 N m s/rad
#: (docs/continuation.md, "Worked example"; tests/test_continuation_cycles_cli.py).
SIMULATED_YAW = 0.3155404656
VALUES = (0.01, 0.005, 0.0025, 0.00125)


EXAMPLE = "examples/somieski_nlg_nonlinear.toml"
DAMPING = "gear.torsional_damping=20.0"
C_FALPHA, C_MALPHA = 180000.0, 18000.0     # the example's [N/rad], [N m/rad]
DELTA, ALPHA_G = np.radians(5.0), np.radians(10.0)


@pytest.fixture(scope="module")
def field():
    """The gear (damping 20 N m s/rad) in (speed, tire.saturation_smoothing)."""
    model = load_config(EXAMPLE, [DAMPING]).model
    return model_field(model, ["speed", SMOOTHING], values={"speed": 25.0, SMOOTHING: 0.01})


def test_model_field_rounds_the_tire_within_the_bound(field):
    """On the assembled gear (yaw, yaw rate, deflection): the yaw acceleration moves by at
    most ``(e C_Falpha + C_Malpha) w ln 2 / I_z`` (caster 0.1 m, I_z = 1 kg m^2), and not
    at all at ``w = 0`` (the example as written, bit for bit)."""
    rng = np.random.default_rng(7)
    states = np.vstack([rng.uniform(-0.4, 0.4, 400), rng.uniform(-150.0, 150.0, 400),
                        0.3 * np.tan(rng.uniform(-0.4, 0.4, 400))])
    states[:, :5] = [[0.0] * 5, [0.0] * 5, 0.3 * np.tan([DELTA, -DELTA, ALPHA_G, 0.3, 0.0])]
    written = model_field(load_config(EXAMPLE, [DAMPING]).model, ["speed"],
                          values={"speed": 40.0})
    exact = field.rhs(states, np.array([[40.0], [0.0]]))
    assert np.array_equal(exact, written.rhs(states, np.array([[40.0]])))
    width = 1e-3
    smooth = field.rhs(states, np.array([[40.0], [width]]))
    yaw_index = field.state_names.index("gear.yaw_rate")
    change = np.abs(smooth - exact)
    bound = (0.1 * C_FALPHA + C_MALPHA) * width * np.log(2.0) / 1.0
    assert 0.0 < np.max(change[yaw_index]) <= bound * (1.0 + 1e-12)
    others = [i for i in range(len(field.state_names)) if i != yaw_index]
    assert np.max(change[others]) == 0.0       # the kinematics are not smoothed


@pytest.fixture(scope="module")
def rows(field):
    (hopf,) = continue_equilibria(Restricted(field, 0, 0.01), 25.0, 30.0).bifurcations
    start = Bifurcation("hopf", (float(hopf.parameter), 0.01), 0, hopf.frequency_hz, hopf.state)
    cycles = continue_cycles(field, start, SPEED, CycleOptions(ntst=20, step=0.3, max_step=6.0,
                                                                trivial_tolerance=1e-2))
    assert cycles.end_reason == REACHED_END and cycles.points[-1].parameter == SPEED
    return cycles_as_smoothing_vanishes(field, cycles.points[-1].orbit, VALUES)


def test_saturating_cycle_converges_at_second_order_to_the_simulated_exact_law(rows):
    assert [r.smoothing for r in rows] == list(VALUES)
    yaw = np.array([r.amplitude["gear.yaw"] for r in rows])
    # the premise: the cycle's slip angle goes well past the 5 deg saturation
    slip = np.arctan(rows[-1].amplitude["tire.deflection"] / 0.3)
    assert slip > np.radians(6.0)
    steps = np.diff(yaw)
    assert np.all(steps > 0.0)
    # second order: each halving of w cuts the change by about 4 (first order: 2)
    assert np.all(steps[1:] < steps[:-1] / 3.0)
    # Richardson's second-order limit against the simulated exact law (4e-6 here)
    assert abs(yaw[-1] + steps[-1] / 3.0 - SIMULATED_YAW) < 2e-5
    # the smoothed field is smooth: the trivial multiplier is 1 where the mesh resolves w
    assert rows[0].trivial_error < 1e-6
    assert max(r.trivial_error for r in rows) < 1e-3
