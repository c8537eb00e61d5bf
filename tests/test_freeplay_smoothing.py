"""The steering freeplay and clearance smoothed (issue 12 item 4): the laws against the
exact ones within their closed-form bounds (lgdyn.components.nonlinear.smoothing), the
exact laws at ``w = 0`` bit for bit (the laws, the switch functions and the assembled
gear's field), a negative width refused by name, and one cheap convergence study of a
cycle that crosses the freeplay (the full tables: ``python
tools/continuation_smoothing.py freeplay|clearance``, docs/continuation.md)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from lgdyn.analysis.continuation.branch import Bifurcation
from lgdyn.analysis.continuation.collocation import Orbit
from lgdyn.analysis.continuation.equilibria import continue_equilibria
from lgdyn.analysis.continuation.field import model_field
from lgdyn.analysis.continuation.periodic import REACHED_END, CycleOptions, continue_cycles
from lgdyn.analysis.continuation.smoothing import cycles_as_smoothing_vanishes, fixed_cycle
from lgdyn.analysis.continuation.two_parameter import Restricted
from lgdyn.components.nonlinear.steering import (
    clearance_factor,
    freeplay_moment,
    smoothed_clearance_factor,
    smoothed_freeplay_moment,
)
from lgdyn.components.structures.swivel import MainGear, main_gear_switches
from lgdyn.components.structures.torsion import Torsion, torsion_switches_block
from lgdyn.core.errors import ParameterError
from lgdyn.io.config import load_config

K = 1.0e5                      # Somieski's torsional stiffness [N m/rad]
DELTA = 0.02                   # freeplay half-width [rad]
EPSILON = 0.05                 # clearance [rad]
ANGLES = np.sort(np.concatenate([np.linspace(-0.3, 0.3, 24001),
                                 [-EPSILON, -DELTA, DELTA, EPSILON]]))
WIDTHS = (1e-2, 2e-3, 1e-4)
LN2 = math.log(2.0)
EXAMPLE = "examples/somieski_nlg_nonlinear.toml"
SETS = ["gear.torsional_damping=20.0", "tire.saturation_smoothing=0.0025"]


def sigmoid(z):
    return 0.5 * (1.0 + np.tanh(0.5 * z))


@pytest.mark.parametrize("width", WIDTHS)
def test_smoothed_freeplay_is_within_k_w_ln2_and_reaches_it_at_the_corner(width):
    error = smoothed_freeplay_moment(ANGLES, K, DELTA, width) - freeplay_moment(ANGLES, K, DELTA)
    assert np.max(np.abs(error)) <= K * width * LN2 * (1.0 + 1e-12)
    assert np.max(np.abs(error)) > 0.9 * K * width * LN2           # the bound is tight
    # the slope by the complex step: -k (sigma((x - d)/w) + sigma((-x - d)/w))
    x = np.linspace(-0.1, 0.1, 401)
    slope = np.imag(smoothed_freeplay_moment(x + 1e-30j, K, DELTA, width)) / 1e-30
    inside = sigmoid((x - DELTA) / width) + sigmoid((-x - DELTA) / width)
    np.testing.assert_allclose(slope, -K * inside, rtol=1e-12, atol=1e-9 * K)
    assert slope[200] == pytest.approx(-K * (1.0 - math.tanh(DELTA / (2 * width))),
                                       rel=1e-12, abs=1e-12 * K)


@pytest.mark.parametrize("width", WIDTHS)
def test_smoothed_clearance_is_a_smooth_step_within_its_bound(width):
    smooth = smoothed_clearance_factor(ANGLES, EPSILON, width)
    exact = clearance_factor(ANGLES, EPSILON)
    assert np.all((smooth >= 0.0) & (smooth <= 1.0))
    bound = 2.0 * np.exp(-np.abs(np.abs(ANGLES) - EPSILON) / width)
    assert np.all(np.abs(smooth - exact) <= bound * (1.0 + 1e-12) + 1e-15)
    # at the edge: 1/2 + sigma(-2 eps/w)
    edge = smoothed_clearance_factor(EPSILON, EPSILON, width)
    assert edge == pytest.approx(0.5 + sigmoid(-2.0 * EPSILON / width), rel=1e-15, abs=1e-300)
    # smooth also at theta = 0 (|theta| is not): the complex-step slope is 0 there
    assert np.imag(smoothed_clearance_factor(1e-30j, EPSILON, width)) == 0.0


def test_zero_smoothing_is_the_exact_law_bit_for_bit():
    for freeplay in (0.0, DELTA):
        assert np.array_equal(smoothed_freeplay_moment(ANGLES, K, freeplay, 0.0),
                              freeplay_moment(ANGLES, K, freeplay))
    # no freeplay: the plain spring whatever the width
    assert np.array_equal(smoothed_freeplay_moment(ANGLES, K, 0.0, 1e-3), -K * ANGLES)
    assert np.array_equal(smoothed_clearance_factor(ANGLES, EPSILON, 0.0),
                          clearance_factor(ANGLES, EPSILON))


def test_a_smoothed_law_declares_no_switch():
    x = SimpleNamespace(yaw=np.array([0.01, 0.03, 0.07]))
    p = SimpleNamespace(clearance_angle=EPSILON, freeplay=DELTA, clearance_smoothing=0.0,
                        freeplay_smoothing=0.0, torque_link_freeplay=DELTA)
    clearance, freeplay = torsion_switches_block(0.0, x, None, p)
    np.testing.assert_array_equal(clearance, np.abs(x.yaw) - EPSILON)
    np.testing.assert_array_equal(freeplay, np.abs(x.yaw) - DELTA)
    (link,) = main_gear_switches(0.0, x, None, p)
    np.testing.assert_array_equal(link, np.abs(x.yaw) - DELTA)
    smooth = SimpleNamespace(**{**vars(p), "clearance_smoothing": 1e-3,
                                "freeplay_smoothing": 1e-3})
    assert [float(np.max(s)) for s in torsion_switches_block(0.0, x, None, smooth)] == [1.0, 1.0]
    assert np.all(main_gear_switches(0.0, x, None, smooth)[0] == 1.0)


@pytest.mark.parametrize(("block", "name"), [(Torsion, "clearance_smoothing"),
                                             (Torsion, "freeplay_smoothing"),
                                             (MainGear, "freeplay_smoothing")])
def test_negative_smoothing_is_refused_by_name(block, name):
    common = {"caster": 0.1} if block is Torsion else {
        "mass": 50.0, "radius_of_gyration": 0.2, "cg_offset": 0.1, "caster": 0.1,
        "lateral_stiffness": 1e6, "yaw_stiffness": 1e5}
    extra = {"yaw_inertia": 1.0, "torsional_stiffness": K} if block is Torsion else {}
    with pytest.raises(ParameterError, match=name):
        block(**common, **extra, **{name: -1e-3})


def test_gear_field_is_bit_for_bit_at_zero_and_within_the_bound_smoothed():
    """Somieski's gear with both laws: the field at ``w = 0`` is the written model's, and
    ``gear.freeplay_smoothing = w`` moves the yaw acceleration by at most ``k w ln 2 /
    I_z`` (I_z = 1 kg m^2), and nothing else."""
    written = load_config(EXAMPLE, [*SETS, f"gear.freeplay={DELTA}",
                                    f"gear.clearance_angle={EPSILON}"]).model
    field = model_field(written, ["gear.freeplay_smoothing", "gear.clearance_smoothing"],
                        speed=40.0, values={"gear.freeplay_smoothing": 0.0,
                                            "gear.clearance_smoothing": 0.0})
    plain = model_field(written, ["speed"], values={"speed": 40.0})
    rng = np.random.default_rng(11)
    states = np.vstack([rng.uniform(-0.3, 0.3, 400), rng.uniform(-120.0, 120.0, 400),
                        0.3 * np.tan(rng.uniform(-0.2, 0.2, 400))])
    states[0, :4] = [DELTA, -DELTA, EPSILON, 0.0]
    exact = field.rhs(states, np.array([[0.0], [0.0]]))
    assert np.array_equal(exact, plain.rhs(states, np.array([[40.0]])))
    width = 1e-3
    change = np.abs(field.rhs(states, np.array([[width], [0.0]])) - exact)
    acceleration = field.state_names.index("gear.yaw_rate")
    assert 0.0 < np.max(change[acceleration]) <= K * width * LN2 * (1.0 + 1e-12)
    others = [i for i in range(len(field.state_names)) if i != acceleration]
    assert np.max(change[others]) == 0.0


def test_cycle_across_the_freeplay_converges_at_second_order():
    """The shimmy cycle at 40 m/s (damping 20 N m s/rad, the tire held smooth) with a
    0.02 rad freeplay, on 40 intervals: its period's changes as ``w`` halves from 0.004
    rad fall by about 4 (second order; 4.0 and 4.0 on 160 intervals), and the
    extrapolated period is within 1e-8 s of the 160-interval table's limit."""
    plain = load_config(EXAMPLE, SETS).model
    tire = "tire.saturation_smoothing"
    field = model_field(plain, ["speed", tire], values={"speed": 25.0, tire: 0.0025})
    (hopf,) = continue_equilibria(Restricted(field, 0, 0.0025), 25.0, 30.0).bifurcations
    start = Bifurcation("hopf", (float(hopf.parameter), 0.0025), 0, hopf.frequency_hz,
                        hopf.state)
    cycles = continue_cycles(field, start, 40.0, CycleOptions(ntst=40, step=0.3, max_step=6.0,
                                                               trivial_tolerance=1e-2))
    assert cycles.end_reason == REACHED_END
    model = load_config(EXAMPLE, [*SETS, f"gear.freeplay={DELTA}"]).model
    steering = model_field(model, ["gear.freeplay", "gear.freeplay_smoothing"], speed=40.0,
                           values={"gear.freeplay": 0.0, "gear.freeplay_smoothing": 0.004})
    orbit: Orbit | None = cycles.points[-1].orbit
    for size in np.linspace(0.0, DELTA, 6)[1:]:
        assert orbit is not None
        orbit = fixed_cycle(steering, Orbit(orbit.mesh, orbit.nodes, orbit.period,
                                            np.array([size, 0.004])))
    assert orbit is not None
    rows = cycles_as_smoothing_vanishes(steering, orbit, (0.004, 0.002, 0.001))
    assert [r.smoothing for r in rows] == [0.004, 0.002, 0.001]
    # the premise: the cycle crosses the freeplay (and its corners) four times a period
    assert rows[-1].amplitude["gear.yaw"] > 10 * DELTA
    periods = np.array([r.period for r in rows])
    steps = np.diff(periods)
    assert np.all(steps > 0.0) and steps[1] < steps[0] / 3.0
    assert abs(periods[-1] + steps[-1] / 3.0 - FREEPLAY_LIMIT) < 1e-8
    assert max(r.trivial_error for r in rows) < 1e-4


#: The period's second-order limit from the 160-interval table (docs/continuation.md) [s].
FREEPLAY_LIMIT = 0.02031501491
