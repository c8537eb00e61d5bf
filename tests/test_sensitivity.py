"""Exact sensitivities (implicit function theorem) against finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from lgdyn import critical_damping, critical_speeds
from lgdyn.analysis import (
    critical_damping_derivatives,
    critical_speed_derivatives,
    sensitivity_table,
)
from tests.conftest import somieski, swivel

DAMPER = "gear.torsional_damping"


def central(f, value: float) -> float:
    h = 1e-5 * max(abs(value), 1e-3)
    return (f(value + h) - f(value - h)) / (2 * h)


def test_critical_speed_derivatives_match_finite_differences() -> None:
    # Central differences with a relative step 1e-5 on a search converged to 1e-9
    # carry errors ~1e-6 relative; the derivatives themselves are exact.
    model = somieski(torsional_damping=0.0)
    speed = critical_speeds(model, 1.0, 100.0).crossings[0].speed
    result = critical_speed_derivatives(model, speed)
    for path, derivative in result.derivatives.items():
        value = model.value(path)
        if value == 0.0 or value is None:
            continue

        def crossing(x: float, path: str = path) -> float:
            return critical_speeds(model.with_values({path: x}), 1.0, 100.0).crossings[0].speed

        assert derivative == pytest.approx(central(crossing, value), rel=1e-5, abs=1e-9)
    assert result.elasticities["gear.yaw_inertia"] == pytest.approx(-0.5, abs=0.01)


def test_critical_speed_derivatives_with_a_rolling_constraint() -> None:
    model = swivel(radius_of_gyration=0.2, lateral_damping=50.0, yaw_damping=5.0)
    speed = critical_speeds(model, 1.0, 400.0).crossings[0].speed
    result = critical_speed_derivatives(model, speed, ["gear.caster", "gear.mass"])
    for path, derivative in result.derivatives.items():

        def crossing(x: float, path: str = path) -> float:
            return critical_speeds(model.with_values({path: x}), 1.0, 400.0).crossings[0].speed

        assert derivative == pytest.approx(central(crossing, model.value(path)), rel=1e-5)


def test_critical_damping_derivatives_match_finite_differences() -> None:
    model = somieski()
    speed = 50.0
    value = critical_damping(model, DAMPER, np.array([speed])).points[0].critical_value
    result = critical_damping_derivatives(model, DAMPER, speed, value)
    # The tread-width moment kappa/V adds to the damper: d c*/d kappa = -1/V exactly.
    assert result.derivatives["tire.tread_width_moment"] == pytest.approx(-1.0 / speed,
                                                                         rel=1e-9)
    for path in ("gear.caster", "tire.relaxation_length", "tire.aligning_stiffness", "speed"):

        def critical(x: float, path: str = path) -> float:
            local = model if path == "speed" else model.with_values({path: x})
            at = x if path == "speed" else speed
            return critical_damping(local, DAMPER, np.array([at])).points[0].critical_value

        base = speed if path == "speed" else model.value(path)
        assert result.derivatives[path] == pytest.approx(central(critical, base), rel=1e-5)


def test_sensitivity_table_is_seed001_style_ratio_table() -> None:
    table = sensitivity_table(somieski(), DAMPER, np.array([20.0, 80.0]),
                              ["tire.aligning_stiffness", "tire.relaxation_length"])
    assert table.ratios.shape == (2, 4, 2)
    # On Somieski's gear more aligning stiffness needs more damper, as in seed 001's
    # Table 4 (there about proportionally; here +/-5 % for +/-20 %), and a longer
    # relaxation length needs less.  Seed 001's airliner (Table 5) shows the opposite
    # trend for the relaxation length: another gear, another tire model.
    assert np.all(np.diff(table.ratios[0], axis=0) > 0)
    assert np.all(np.diff(table.ratios[1], axis=0) < 0)
    assert "speed [m/s]" in table.to_text()
    assert table.to_xarray()["ratio"].dims == ("parameter", "factor", "speed")
