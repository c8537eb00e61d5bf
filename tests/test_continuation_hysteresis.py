"""A hysteretic gear (issue 12 item 7's last bullet): examples/subcritical_nlg.toml.

Somieski's nonlinear gear with a relief-valve shimmy damper (its moment
``-T tanh(c psi'/T)``, the torsion block's friction law with ``w_s = T/c``): a
subcritical Hopf point, unstable inner cycles up to a cycle fold, stable outer ones.
Between the fold and the Hopf point straight running is stable and a stable shimmy
coexists with it; a small and a large disturbance at the same speed end differently.

NumPy continuation on 40 intervals (the command's default; on 20 the trivial multiplier
of the cycles that saturate the tire drifts past 1e-2 and the branch ends); one
compiled simulation, a batch of the two runs.
"""

from __future__ import annotations

import numpy as np
import pytest

from lgdyn.analysis.continuation.collocation import Collocation, Direction, Orbit
from lgdyn.analysis.continuation.cycle_fold import locate_cycle_fold
from lgdyn.analysis.continuation.equilibria import continue_equilibria
from lgdyn.analysis.continuation.field import model_field
from lgdyn.analysis.continuation.periodic import CycleOptions, continue_cycles
from lgdyn.analysis.critical_speed import critical_speeds
from lgdyn.io.config import load_config
from lgdyn.simulation import simulate

EXAMPLE = "examples/subcritical_nlg.toml"
SPEED = 40.0
#: The pair of disturbances (release angles of the yaw) [rad]: 1 and 5 deg.
SMALL, LARGE = np.radians(1.0), np.radians(5.0)


@pytest.fixture(scope="module")
def hysteretic():
    model = load_config(EXAMPLE).model
    field = model_field(model, ["speed"], values={"speed": 10.0})
    equilibria = continue_equilibria(field, 10.0, 70.0)
    (hopf,) = equilibria.bifurcations
    # toward 70 m/s (the branch passes any nearer speed above the fold on its way down)
    cycles = continue_cycles(field, hopf, 70.0, CycleOptions(ntst=40, step=0.3, max_step=6.0,
                                                             trivial_tolerance=1e-2))
    return model, field, equilibria, hopf, cycles


def _pinned(field, orbit: Orbit, speed: float) -> Orbit:
    """The cycle at ``speed`` by Newton at fixed parameters from a nearby one."""
    guess = Orbit(orbit.mesh, orbit.nodes, orbit.period, np.array([speed]))
    pin = Direction(np.zeros_like(orbit.nodes), 0.0, 1.0)
    result = Collocation(field, orbit.mesh, 0).correct(guess, orbit.nodes, guess, pin, 0.0)
    assert result.converged
    return result.orbit


def _cycles_at(field, cycles, after: int) -> tuple[Orbit, Orbit]:
    """The inner (before the fold) and outer (after it) cycles at SPEED."""
    speeds = cycles.parameters
    index = np.arange(len(speeds))
    inner = int(np.argmin(np.where(index <= after, np.abs(speeds - SPEED), np.inf)))
    outer = int(np.argmin(np.where(index > after, np.abs(speeds - SPEED), np.inf)))
    return (_pinned(field, cycles.points[inner].orbit, SPEED),
            _pinned(field, cycles.points[outer].orbit, SPEED))


def test_hopf_point_is_the_linear_critical_speed_of_the_damper_gain(hysteretic):
    """Straight running sees the damper's small-rate gain T/w_s = 20 beside the viscous
    20 N m s/rad: its Hopf point is the linear engine's critical speed of the linear
    Somieski gear with 40 N m s/rad, to 1e-8."""
    _, _, equilibria, hopf, _ = hysteretic
    linear = load_config("examples/somieski_nlg.toml").model.with_values(
        {"gear.torsional_damping": 40.0})
    (crossing,) = critical_speeds(linear, 10.0, 70.0, rtol=1e-13).crossings
    assert hopf.type == "hopf"
    assert hopf.parameter == pytest.approx(crossing.speed, rel=1e-8)
    assert hopf.frequency_hz == pytest.approx(crossing.frequency_hz, rel=1e-8)
    branch = equilibria.branches[0]
    assert np.array_equal(branch.stable, branch.parameters < hopf.parameter)


def test_branch_is_subcritical_with_one_cycle_fold(hysteretic):
    """Unstable cycles grow from the Hopf point toward lower speeds, fold, and return
    stable; the fold located by false position on the branch agrees with Newton on the
    minimally augmented fold system to 1e-7."""
    model, _, _, hopf, cycles = hysteretic
    assert cycles.end_reason == "reached_end"
    speeds = cycles.parameters
    stable = np.array([p.stable for p in cycles.points])
    (fold,) = [b for b in cycles.bifurcations if b.type == "cycle_fold"]
    assert not [b for b in cycles.bifurcations if b.type != "cycle_fold"]
    assert speeds[0] < hopf.parameter and not stable[0]
    assert fold.parameter < SPEED < hopf.parameter
    before, after = slice(0, fold.after + 1), slice(fold.after + 1, None)
    assert np.all(np.diff(speeds[before]) < 0) and np.all(np.diff(speeds[after]) > 0)
    assert not stable[before].any() and stable[after].all()
    located = locate_cycle_fold(model_field(model, ["speed", "gear.torsional_damping"],
                                            values={"speed": fold.parameter,
                                                    "gear.torsional_damping": 20.0}),
                                Orbit(fold.point.orbit.mesh, fold.point.orbit.nodes,
                                      fold.point.orbit.period,
                                      np.array([fold.parameter, 20.0])))
    assert located is not None
    assert located.parameters[0] == pytest.approx(fold.parameter, rel=1e-7)
    yaw = cycles.amplitudes("gear.yaw")
    assert np.all(yaw[before] <= yaw[fold.after] * 1.01)


def test_a_small_and_a_large_disturbance_end_differently(hysteretic):
    """At 40 m/s (between the fold and the Hopf point): from 1 deg (inside the unstable
    cycle) the gear returns to straight running, its peaks falling below 1 % of the
    release angle in 1.5 s (straight running decays at about 3.6 1/s there); from 5 deg
    (outside it) it settles on the stable cycle, whose amplitude the simulation's
    located peaks match to 1e-4 (8e-6 measured against the cycle on 40 intervals)."""
    model, field, _, _, cycles = hysteretic
    (fold,) = [b for b in cycles.bifurcations if b.type == "cycle_fold"]
    inner, outer = _cycles_at(field, cycles, fold.after)
    yaw = field.state_names.index("gear.yaw")
    assert SMALL < inner.amplitude[yaw] < LARGE < outer.amplitude[yaw]
    # the speed as a batch too: a batch given by the initial state alone is refused by
    # simulate today (its boundary values' batch is the parameters', 1)
    history = simulate(model, np.full(2, SPEED), 1.5, {"gear.yaw": np.array([SMALL, LARGE])},
                       samples=301)
    assert list(np.ravel(history.status)) == ["ok", "ok"]
    small, large = history.peak_amplitudes("gear.yaw")
    assert small[-1] < 1e-2 * SMALL and np.all(np.diff(small[-10:]) < 0)
    assert large[-1] == pytest.approx(outer.amplitude[yaw], rel=1e-4)
    assert np.ptp(large[-6:]) < 1e-4 * large[-1]      # settled onto the cycle
