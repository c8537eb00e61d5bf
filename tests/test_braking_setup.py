"""A braking run's set-up: its starting point is solved once (``solved_start``), then held.

``braking_run`` integrates the model that :func:`~lgdyn.analysis.braking.solved_start`
returns and reads its histories through the same model, so the operating point's Newton
iterations run once a run, not three times (``simulate`` linearises the model and takes
its start, the histories read it once more).  Checked here in NumPy, against the point
that ``before_braking(...).starting_point`` solves: the held model gives the same states
bit for bit without a Newton iteration, and the same linearisation.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lgdyn.analysis.braking import before_braking, find_roles, solved_start
from lgdyn.io import load_config

EXAMPLE = Path(__file__).parents[1] / "examples" / "braking_strut.toml"


@pytest.fixture(scope="module")
def case():  # type: ignore[no-untyped-def]
    config = load_config(EXAMPLE, [])
    speed = float(config.speed)  # type: ignore[arg-type]
    roles = find_roles(config.model, speed)  # type: ignore[arg-type]
    return config.model, roles, speed


def test_the_held_start_is_the_solved_point_without_a_newton_iteration(case) -> None:  # type: ignore[no-untyped-def]
    model, roles, speed = case
    prepared = before_braking(model, roles.antiskid, roles.wheel, speed,
                              (roles.tire, roles.brake))
    integrated, start = prepared.starting_point(speed)
    held = solved_start(model, roles, speed)
    assert held.state_names == integrated.state_names
    point = held.operating_point(speed)
    assert point.iterations == 0  # held: evaluated, not solved
    assert np.array_equal(point.states, np.asarray(start).reshape(-1))
    again, states = held.starting_point(speed)
    assert np.array_equal(states, np.asarray(start).reshape(-1))
    # the adjusted parameters (if any) are set on the held model, as on the integrated one
    assert again.blocks == integrated.blocks
    # simulate's linearisation about the held point is the one about the solved point
    assert np.array_equal(held.linearise(speed).matrix, integrated.linearise(speed).matrix)
