"""Seed 001's decay criterion in the time domain against the eigen criterion."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lgdyn import critical_damping
from lgdyn.analysis.decay import critical_damping_decay, decay_ratios
from lgdyn.simulation import simulate
from tests.conftest import somieski

DAMPER = "gear.torsional_damping"


def test_decay_and_eigen_criteria_agree_within_one_percent_on_a_linear_gear() -> None:
    # Issue 4's acceptance test.  On a linear gear, the amplitude ratio three periods
    # on is exp(-6 pi zeta / sqrt(1 - zeta^2)) of the least-damped mode, so both
    # criteria meet at the same coefficient; bisection (12 halvings) resolves 0.1 %.
    speeds = np.array([10.0, 25.0, 40.0, 60.0, 80.0])
    model = somieski()
    decay = critical_damping_decay(model, DAMPER, speeds)
    eigen = critical_damping(model, DAMPER, speeds)
    assert decay.method == "decay"
    for d, e in zip(decay.points, eigen.points, strict=True):
        assert d.status == e.status == "found"
        assert d.critical_value == pytest.approx(e.critical_value, rel=0.01)


def test_decay_ratio_at_the_eigen_critical_value_is_a_quarter() -> None:
    model = somieski()
    point = critical_damping(model, DAMPER, np.array([50.0])).points[0]
    tuned = model.with_values({DAMPER: point.critical_value})
    history = simulate(tuned, 50.0, 0.3, {"gear.yaw": math.radians(3.0)})
    # The first extremum still carries a trace of the fast real root (-250 1/s here,
    # decayed to ~1 % by then): the ratio comes out 0.2516, within 1 % of 1/4.
    assert decay_ratios(history, "gear.yaw", 3) == pytest.approx(0.25, rel=1e-2)


def test_slow_speed_needs_no_damper_and_unstable_runs_fail_the_criterion() -> None:
    model = somieski()
    result = critical_damping_decay(model, DAMPER, np.array([4.0]))
    assert result.points[0].status == "not_needed"
    unstable = simulate(somieski(torsional_damping=0.0), 60.0, 3.0,
                        {"gear.yaw": math.radians(3.0)}, growth_limit=50.0)
    assert decay_ratios(unstable, "gear.yaw", 3) == np.inf
