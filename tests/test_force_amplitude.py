"""Seed 001 Figs 17-18: side-force amplitude of the quasi-stable oscillation."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from lgdyn.analysis.criterion_study import force_amplitude_study
from lgdyn.cli.main import main
from lgdyn.core.errors import ParameterError
from lgdyn.io import load_config

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "somieski_nlg_nonlinear.toml"


def model():  # type: ignore[no-untyped-def]
    # The squared shimmy damper alone damps the gear, as in seed 001.
    return load_config(EXAMPLE).model.with_values({"gear.torsional_damping": 0.0})


def test_found_damper_gives_the_target_amplitude_and_seed_001_trends_hold() -> None:
    # Targets clear of the 0.4 deg clearance: at 0.43 deg and 15 m/s the runs with a
    # squared damper of 64 and more stay inconclusive (the search reports it failed).
    targets = np.deg2rad([0.6, 0.8])
    result = force_amplitude_study(model(), "gear.squared_damping", np.array([12.0, 15.0]),
                                   targets, clearances=[0.0, np.deg2rad(0.4)])
    # The bisection lands on the target stable amplitude (12 halvings: measured 1e-4).
    achieved = result.torsion_amplitude / targets[None, :, None]
    assert np.all(np.abs(achieved - 1.0) < 2e-3)
    force = result.side_force_amplitude
    # Seed 001, 4.2.2.1: the stable side-force amplitude grows with speed and with the
    # stable torsion amplitude, and changes little with the clearance (<= 7.9 % there).
    assert np.all(np.diff(force, axis=-1) > 0) and np.all(force[:, 1] > force[:, 0])
    assert np.all(np.abs(force[1] / force[0] - 1.0) < 0.079)
    assert np.all(result.side_force_peak >= force)
    assert result.to_xarray()["side_force_amplitude"].dims == (
        "clearance_angle", "stable_amplitude", "speed")


def test_unreachable_targets_are_nan_not_zero() -> None:
    # With the example's linear damper the gear settles below any target unaided.
    damped = load_config(EXAMPLE).model
    result = force_amplitude_study(damped, "gear.squared_damping", np.array([10.0]),
                                   np.deg2rad([0.43]))
    assert np.isnan(result.coefficient).all() and np.isnan(result.side_force_amplitude).all()
    with pytest.raises(ParameterError, match="stable_amplitudes"):
        force_amplitude_study(damped, "gear.squared_damping", np.array([10.0]),
                              np.deg2rad([5.0]))


def test_cli_force_amplitude(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "f.png"
    assert main(["force-amplitude", str(EXAMPLE), "--set", "gear.torsional_damping=0",
                 "--param", "gear.squared_damping", "--speeds", "15:30:2",
                 "--stable-amplitudes", "0.6 deg", "--png", str(png), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert all(v > 0 for v in data["side_force_amplitude"][0][0])
    assert png.stat().st_size > 10_000


def test_barrier_excitation_gives_vertical_force_extremes() -> None:
    # Seed 001, 4.2.2.2: over the barrier the largest vertical force grows and the
    # smallest falls with speed, and they hardly depend on the stable torsion
    # amplitude (here not at all: the heave is decoupled from the lateral motion).
    from lgdyn.simulation import Barrier

    dual = load_config(EXAMPLE.parent / "dual_wheel_barrier.toml").model.with_values(
        {"gear.torsional_damping": 0.0})
    result = force_amplitude_study(dual, "gear.squared_damping", np.array([25.0, 30.0]),
                                   np.deg2rad([0.15, 0.2]), barrier=Barrier(height_coefficient=2.0))
    top, bottom = result.vertical_force_max, result.vertical_force_min
    assert top is not None and bottom is not None
    assert np.all(np.isfinite(top)) and np.all(top[..., 1] > top[..., 0])
    assert np.all(bottom[..., 1] < bottom[..., 0])
    np.testing.assert_allclose(top[:, 0], top[:, 1], rtol=1e-9)
    assert "vertical_force_max" in result.to_xarray()
