"""The dual-wheel gear in the nonlinear time domain (two tires and seed 000's eq 28)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
from scipy.linalg import expm

from lgdyn.analysis.decay import critical_damping_decay
from lgdyn.io import load_config
from lgdyn.simulation import simulate

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "dual_wheel_fuselage.toml"


def dual():  # type: ignore[no-untyped-def]
    return dataclasses.replace(load_config(EXAMPLE).model, fuselage=None)


def test_compiled_dual_wheel_kernel_is_the_linear_dual_model_at_small_angles() -> None:
    # The nonlinear right-hand side with linear settings against the matrix exponential
    # of the assembled (independently tested) linear dual-wheel model.
    model = dual()
    run = simulate(model, 60.0, 0.5, {"gear.yaw": 0.01}, samples=501, rtol=1e-10, atol=1e-13)
    assert run.status[()] == "ok"
    a = model.linearise(60.0).matrix
    x0 = np.zeros(a.shape[0])
    x0[model.state_names.index("gear.yaw")] = 0.01
    reference = np.array([expm(a * t) @ x0 for t in run.times])
    assert np.abs(run.states - reference).max() < 1e-7 * np.abs(reference).max()
    # Large angles differ at second order only (psi = 0.01 rad).
    large = simulate(dataclasses.replace(model, kinematics="large_angle"), 60.0, 0.5,
                     {"gear.yaw": 0.01}, samples=501, rtol=1e-10, atol=1e-13)
    gap = np.abs(large.states - reference).max() / np.abs(reference).max()
    assert 1e-7 < gap < 1e-2


def test_dual_wheels_take_the_steering_nonlinearities_and_the_decay_criterion() -> None:
    model = dual().with_values({"gear.torsional_damping": 0.0, "gear.squared_damping": 2.0,
                                "gear.clearance_angle": float(np.deg2rad(0.2))})
    run = simulate(model, 60.0, 0.5, {"gear.yaw": float(np.deg2rad(3.0))})
    assert run.status[()] == "ok" and run.events[()] > 0  # the clearance edges are located
    # The decay criterion runs on the compiled dual-wheel kernel (linear damper here).
    linear = dual().with_values({"gear.torsional_damping": 0.0})
    curve = critical_damping_decay(linear, "gear.torsional_damping", np.array([30.0, 60.0]))
    assert all(p.status == "found" for p in curve.points)
