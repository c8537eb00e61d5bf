"""A braked gear on a rough runway: the profile's loads act on the gear and the aircraft.

``examples/rough_runway_braking.toml`` is ``examples/gear_walk.toml`` with its main tire's
vertical model on a ground profile (``rough_polytropic``) and the distance run integrated
(``runway_position``).  References: on level ground the model is the gear-walk model to
round-off (the rough tire is the polytropic one there, ``tests/test_runway_ground.py``);
on a long gentle bump (quasi-static) the profile's drag is the vertical load times the
ground's slope, and it reaches the aircraft's forward motion and the gear's fore-aft port
in full.  NumPy evaluation of the block equations only (no compile).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lgdyn.components.runway import RoughGroundTire, RunwayPosition
from lgdyn.io import load_config
from lgdyn.system.evaluation import Evaluator

EXAMPLES = Path(__file__).parents[1] / "examples"
SPEED = 60.0
#: A state of the braked gear near its operating point (docs/gear_walk.md), the wheel
#: sliding, the leg bent and moving: not an equilibrium, any state does.
STATE = {"aircraft.speed": 58.0, "airframe.heave": 1.633, "airframe.pitch": 0.0297,
         "airframe.stroke": 0.1629, "airframe.bending": -0.0080, "airframe.attachment": 0.0092,
         "airframe.nose_stroke": 0.1008, "airframe.heave_rate": 0.02,
         "airframe.stroke_rate": -0.05, "airframe.bending_rate": 0.1,
         "tire.longitudinal_deflection": 0.046, "wheel.spin_rate": 139.0,
         "brake.bristle": 3e-6, "antiskid.integral": -0.004, "antiskid.engaged": 1.0,
         "antiskid.brake_force": 2469.0}


@pytest.fixture(scope="module")
def models() -> tuple[Evaluator, Evaluator]:
    rough = load_config(EXAMPLES / "rough_runway_braking.toml", []).model
    level = load_config(EXAMPLES / "gear_walk.toml", []).model
    return Evaluator(rough.diagram(SPEED, None)), Evaluator(level.diagram(SPEED, None))


def _states(evaluator: Evaluator, distance: float) -> np.ndarray:
    values = {**STATE, "runway.distance": distance}
    return np.array([[values.get(name, 0.0)] for name in evaluator.state_names])


def test_the_blocks_are_wired_into_the_gear_and_the_aircraft(
        models: tuple[Evaluator, Evaluator]) -> None:
    rough, _ = models
    diagram = rough.diagram
    assert isinstance(diagram.blocks["main_vertical"], RoughGroundTire)
    assert isinstance(diagram.blocks["runway"], RunwayPosition)
    assert diagram.drivers["airframe"]["distance"] == (("runway", "distance"),)
    assert ("main_vertical", "contact.fx") in diagram.drivers["airframe"]["contact.fx"]
    assert set(diagram.drivers["aircraft"]["longitudinal_force"]) == {
        ("tire", "longitudinal_force"), ("main_vertical", "drag_load")}


def test_on_level_ground_it_is_the_gear_walk_model_to_round_off(
        models: tuple[Evaluator, Evaluator]) -> None:
    rough, level = models
    # Far before the bump (15 m): level ground under the whole window.
    result = rough.evaluate(0.0, _states(rough, 3.0))
    reference = level.evaluate(0.0, _states(level, 0.0))
    for index, name in enumerate(level.state_names):
        got = np.real(result.derivatives[rough.state_names.index(name)])
        want = np.real(reference.derivatives[index])
        assert abs(got - want) <= 1e-12 * max(abs(want), 1.0), name
    assert np.real(result.derivatives[rough.state_names.index("runway.distance")]) == \
        pytest.approx(STATE["aircraft.speed"], rel=1e-15)
    assert np.real(result.signals[("main_vertical", "drag_load")]) == 0.0
    for name in ("vertical_load", "rolling_radius", "loaded_radius"):
        assert np.real(result.signals[("main_vertical", name)]) == pytest.approx(
            np.real(reference.signals[("main_vertical", name)]), rel=1e-13), name


def test_a_long_gentle_bump_drags_the_aircraft_and_the_axle(
        models: tuple[Evaluator, Evaluator]) -> None:
    rough, _ = models
    tire = rough.diagram.blocks["main_vertical"]
    # A 40 m, 50 mm 1-cosine bump (slope up to 3.9e-3) starting 15 m ahead.
    long = RoughGroundTire(**{**{k: getattr(tire, k) for k in (
        "outer_radius", "section_width", "inflation_pressure", "gas_volume",
        "polytropic_exponent", "hysteresis_rate", "hysteresis_amplitude")},
        "bump_start": 15.0, "bump_length": 40.0, "bump_height": 0.05})
    diagram = rough.diagram
    bumped = Evaluator(type(diagram)(**{**diagram.__dict__,
                                        "blocks": {**diagram.blocks, "main_vertical": long}}))
    ramp = 15.0 + 10.0 - 0.45   # the axle (0.45 m aft of the CG) on the steepest slope
    result = bumped.evaluate(0.0, _states(bumped, ramp))
    signals = {key: float(np.real(np.asarray(value)).ravel()[0])
               for key, value in result.signals.items()}
    x_axle = signals[("airframe", "contact.x")]
    slope = 0.05 * np.pi / 40.0 * np.sin(2.0 * np.pi * (x_axle - 15.0) / 40.0)
    assert slope > 3.5e-3
    vertical = signals[("main_vertical", "vertical_load")]
    drag = signals[("main_vertical", "drag_load")]
    # Quasi-static: the gas pressure on the tilted ground, F_x = -F_z h' (to the
    # quadrature's 2e-4 of the load, tests/test_runway_ground.py).
    assert abs(drag + vertical * slope) < 2e-4 * vertical
    # ... into the forward motion in full, beside the braked tire's slip force ...
    mass = float(diagram.blocks["aircraft"].mass)
    speed_rate = float(np.real(result.derivatives[bumped.state_names.index(
        "aircraft.speed")]).ravel()[0])
    slip = signals[("tire", "longitudinal_force")]
    assert speed_rate * mass == pytest.approx(slip + drag, rel=1e-13)
    # ... and onto the gear's axle port, where the fore-aft bending takes it.
    assert signals[("main_vertical", "contact.fx")] == drag
