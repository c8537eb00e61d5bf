"""Seed 001's cosine barrier (eq 11) under the left tire of a dual-wheel gear."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from lgdyn.cli.main import main
from lgdyn.core.errors import ParameterError
from lgdyn.io import load_config
from lgdyn.simulation import Barrier, simulate

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "dual_wheel_barrier.toml"
K_Z, C_Z, F_Z0 = 1.2e6, 2000.0, 3.0e4


def model():  # type: ignore[no-untyped-def]
    """The example with a rigid strut (no axle heave)."""
    return load_config(EXAMPLE).model.with_values({"dual_wheels.unsprung_mass": None})


def test_left_vertical_force_follows_the_barrier_in_closed_form() -> None:
    speed, k = 20.0, 0.4
    run = simulate(model(), speed, 0.5, {}, barrier=Barrier(height_coefficient=k, start=1.0),
                   samples=2001)
    assert run.status[()] == "ok" and run.vertical_forces is not None
    x = (speed * run.times - 1.0) * np.sqrt(0.5)
    inside = (x >= 0) & (x <= 2 * np.pi * 0.15)
    a = 0.025 * k
    h = np.where(inside, a * (1 - np.cos(x / 0.15)), 0.0)
    rate = np.where(inside, a * np.sin(x / 0.15) / 0.15 * np.sqrt(0.5), 0.0) * speed
    np.testing.assert_allclose(run.vertical_forces[:, 1], F_Z0 + K_Z * h + C_Z * rate,
                               rtol=1e-12)
    assert np.all(run.vertical_forces[:, 0] == F_Z0)  # the right tire never meets it
    summary = run.to_dict()
    assert summary["lift_off"] is False
    # The largest force, between output times: with theta = x / lambda the load is
    # F_z0 + A (1 - cos theta) + B sin theta, A = k_z a, B = c_z V a sqrt(1/2) / lambda,
    # whose maximum is F_z0 + A + sqrt(A^2 + B^2), read from the dense solution
    # whatever the output grid (seen at 2001 samples and at 11).
    big_a, big_b = K_Z * a, C_Z * speed * a * np.sqrt(0.5) / 0.15
    expected = F_Z0 + big_a + np.hypot(big_a, big_b)
    assert summary["vertical_force"]["tire_left.vertical_force"]["max"] == pytest.approx(
        expected, rel=1e-9)
    coarse = simulate(model(), speed, 0.5, {}, barrier=Barrier(height_coefficient=k, start=1.0),
                      samples=11).to_dict()
    assert coarse["vertical_force"]["tire_left.vertical_force"]["max"] == pytest.approx(
        expected, rel=1e-9)


def test_barrier_excites_the_yaw_in_proportion_at_small_heights() -> None:
    # First order in k: the push F_z dh/dy and the drag moment; their second-order part,
    # k_z h / F_z0, is 2 % of them at k = 0.01 (the tolerance).
    peaks = []
    for k in (0.005, 0.01):
        run = simulate(model(), 20.0, 0.4, {}, barrier=Barrier(height_coefficient=k),
                       samples=2001)
        peaks.append(np.abs(run.signal("gear.yaw")).max())
    assert peaks[0] > 1e-6 and peaks[1] / peaks[0] == pytest.approx(2.0, rel=0.01)


def test_lift_off_is_located_and_reported() -> None:
    wet = model().with_values({"dual_wheels.vertical_damping": 8000.0})
    run = simulate(wet, 60.0, 0.3, {}, barrier=Barrier(height_coefficient=2.0), samples=4001)
    assert run.status[()] == "ok" and run.events[()] >= 2  # off and back on
    summary = run.to_dict()
    assert summary["lift_off"] is True
    assert summary["vertical_force"]["tire_left.vertical_force"]["min"] == 0.0


def test_barrier_needs_a_dual_wheel_gear_with_vertical_data(
        capsys: pytest.CaptureFixture[str]) -> None:
    single = dataclasses.replace(model(), dual=None)
    with pytest.raises(ParameterError, match="barrier"):
        simulate(single, 20.0, 0.2, {}, barrier=Barrier(height_coefficient=0.4))
    bare = model().with_values({"dual_wheels.vertical_stiffness": None})
    with pytest.raises(ParameterError, match=r"vertical_stiffness"):
        simulate(bare, 20.0, 0.2, {}, barrier=Barrier(height_coefficient=0.4))
    with pytest.raises(ParameterError, match=r"barrier\.height_coefficient"):
        Barrier(height_coefficient=-1.0)
    assert main(["simulate", str(EXAMPLE), "--t-end", "0.3", "--speed", "20",
                 "--barrier", "0.4", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["vertical_force"]["tire_left.vertical_force"]["max"] > F_Z0


def test_axle_heave_rides_the_barrier_like_its_own_ode() -> None:
    # m_u z'' = -k_s z - c_s z' + (F_zL - F_z0) + (F_zR - F_z0), integrated by solve_ivp.
    from scipy.integrate import solve_ivp

    heaving = load_config(EXAMPLE).model
    dual = heaving.dual
    m_u, k_s, c_s = (float(dual.unsprung_mass), float(dual.strut_stiffness),
                     float(dual.strut_damping))
    speed, k = 20.0, 0.4
    run = simulate(heaving, speed, 0.4, {}, barrier=Barrier(height_coefficient=k, start=1.0),
                   samples=2001, rtol=1e-10, atol=1e-13)
    a, lam = 0.025 * k, 0.15

    def road(t: float) -> tuple[float, float]:
        x = (speed * t - 1.0) * np.sqrt(0.5)
        if 0.0 <= x <= 2 * np.pi * lam:
            return a * (1 - np.cos(x / lam)), a * np.sin(x / lam) / lam * np.sqrt(0.5) * speed
        return 0.0, 0.0

    def axle(t: float, y: np.ndarray) -> list[float]:
        h, h_rate = road(t)
        left = K_Z * (h - y[0]) + C_Z * (h_rate - y[1])
        right = -K_Z * y[0] - C_Z * y[1]
        return [y[1], (-k_s * y[0] - c_s * y[1] + left + right) / m_u]

    ref = solve_ivp(axle, (0.0, 0.4), [0.0, 0.0], t_eval=run.times, rtol=1e-11, atol=1e-14,
                    max_step=1e-3)
    z = run.signal("dual_wheels.heave")
    assert np.abs(z - ref.y[0]).max() < 1e-6 * np.abs(ref.y[0]).max()
    assert np.abs(z).max() > 1e-4  # the axle moves: a real heave, not a rigid strut
    right = run.vertical_forces[:, 0]
    np.testing.assert_allclose(right, F_Z0 - K_Z * ref.y[0] - C_Z * ref.y[1], rtol=1e-5)
