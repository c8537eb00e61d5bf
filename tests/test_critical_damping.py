"""Critical damper coefficient against speed (eigen criterion)."""

from __future__ import annotations

import numpy as np
import pytest

from lgdyn import (
    ParameterError,
    critical_damping,
    critical_speeds,
    decay_criterion_damping_ratio,
    eigen_analysis,
)
from tests.conftest import somieski, swivel

DAMPER = "gear.torsional_damping"


def test_found_coefficient_meets_target_exactly() -> None:
    model = somieski()
    result = critical_damping(model, DAMPER, np.array([20.0, 50.0, 80.0]))
    assert result.target_damping_ratio == pytest.approx(0.0733471, rel=1e-6)
    for point in result.points:
        assert point.status == "found"
        assert point.critical_value is not None
        tuned = model.with_values({DAMPER: point.critical_value})
        zeta = min(m.damping_ratio for m in eigen_analysis(tuned, point.speed).modes)
        assert zeta == pytest.approx(result.target_damping_ratio, abs=1e-9)
        lighter = model.with_values({DAMPER: point.critical_value * (1 - 1e-6)})
        zeta = min(m.damping_ratio for m in eigen_analysis(lighter, point.speed).modes)
        assert zeta < result.target_damping_ratio


def test_zero_target_reproduces_the_critical_speed() -> None:
    # Independent cross-check of the two searches: the damper that puts the gear
    # exactly on the boundary at V has V among its critical speeds.
    model = somieski()
    point = critical_damping(model, DAMPER, np.array([40.0]), target_damping_ratio=0.0).points[0]
    assert point.critical_value is not None
    on_boundary = model.with_values({DAMPER: point.critical_value})
    crossings = critical_speeds(on_boundary, 10.0, 60.0).crossings
    assert [c.speed for c in crossings] == pytest.approx([40.0], rel=1e-6)


def test_not_needed_and_unreachable() -> None:
    model = somieski()
    low = critical_damping(model, DAMPER, np.array([5.0])).points[0]
    assert (low.status, low.critical_value) == ("not_needed", 0.0)
    # The swivel's fast real root caps the least damping ratio: a target of 0.999 is
    # not reachable with the yaw damper alone.
    far = critical_damping(swivel(), "gear.yaw_damping", np.array([30.0]),
                           target_damping_ratio=0.999).points[0]
    assert far.status == "unreachable" and far.critical_value is None


def test_custom_criterion_and_json_projection() -> None:
    target = decay_criterion_damping_ratio(periods=5, amplitude_ratio=0.5)
    result = critical_damping(somieski(), DAMPER, np.linspace(20.0, 80.0, 4),
                              target_damping_ratio=target)
    data = result.to_dict()
    assert data["param"] == DAMPER
    assert [p["speed"] for p in data["points"]] == pytest.approx([20.0, 40.0, 60.0, 80.0])
    assert all(p["critical_value"] > 0 for p in data["points"])
    ds = result.to_xarray()
    assert ds["critical_value"].attrs["units"] == "N*m*s/rad"


@pytest.mark.parametrize("param", ["gear.caster", "gear.bogus"])
def test_rejects_parameters_that_are_not_coefficients(param: str) -> None:
    with pytest.raises(ParameterError):
        critical_damping(somieski(), param, np.array([10.0]))


@pytest.mark.parametrize("target", [1.0, -1.0, np.nan])
def test_rejects_impossible_targets(target: float) -> None:
    with pytest.raises(ParameterError, match="target_damping_ratio"):
        critical_damping(somieski(), DAMPER, np.array([10.0]), target_damping_ratio=target)
