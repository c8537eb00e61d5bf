"""The main gear structure and the swivel family in the time domain."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import expm

from lgdyn import GearModel, Relaxation, eigen_analysis
from lgdyn.analysis.model_check import static_deflection
from lgdyn.io import load_config
from lgdyn.simulation import simulate
from tests.conftest import swivel
from tests.oracles.dynamics import array_right_hand_side, parameter_vectors

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "main_gear.toml"


def test_twist_coupling_static_closed_form() -> None:
    model = load_config(EXAMPLE).model.with_values({"gear.torque_link_freeplay": None})
    g = model.gear
    k = np.array([[g.lateral_stiffness, g.twist_coupling], [g.twist_coupling, g.yaw_stiffness]])
    force = 1e4
    q = np.linalg.solve(k, np.array([force, -g.caster * force]))
    result = static_deflection(model, lateral_force=force)
    assert result["yaw"] == pytest.approx(q[1], rel=1e-12)
    assert result["contact_lateral"] == pytest.approx(q[0] - g.caster * q[1], rel=1e-12)


def test_freeplay_leaves_no_torque_link_stiffness_at_rest() -> None:
    model = load_config(EXAMPLE).model
    assert model.structure_matrices().stiffness[1, 1] == 0.0
    assert model.gear.nonlinear_in_use() == ["torque_link_freeplay"]
    assert np.all(np.isfinite(eigen_analysis(model, 70.0).eigenvalues))


@pytest.mark.parametrize("large", [False, True])
def test_swivel_kernel_jacobian_is_the_linear_model(large: bool) -> None:
    model = load_config(EXAMPLE).model.with_values({"gear.torque_link_freeplay": None})
    rhs = array_right_hand_side(model.gear, model.tire)
    p = parameter_vectors(model.gear, model.tire, 70.0, large, (0.0, 0.0, 0.0))
    n = 5
    jac = np.empty((n, n))
    for j in range(n):
        h = 1e-8
        plus, minus = np.zeros(n), np.zeros(n)
        plus[j], minus[j] = h, -h
        a, b = np.empty(n), np.empty(n)
        rhs(0.0, plus, p, a)
        rhs(0.0, minus, p, b)
        jac[:, j] = (a - b) / (2 * h)
    linear = model.linearise(70.0).matrix
    assert np.allclose(jac, linear, rtol=1e-6, atol=1e-7 * np.abs(linear).max())


def test_swivel_on_relaxation_tire_simulates_its_linear_model() -> None:
    model = GearModel(gear=swivel().gear, tire=Relaxation(
        cornering_stiffness=2e5, relaxation_length=0.3, aligning_stiffness=1e4,
        half_contact_length=0.05))
    yaw = math.radians(0.5)
    history = simulate(model, 30.0, 0.3, {"gear.yaw": yaw})
    a = model.linearise(30.0).matrix
    x0 = np.zeros(5)
    x0[1] = yaw
    reference = np.array([expm(a * t) @ x0 for t in history.times[::50]])
    assert np.max(np.abs(history.states[::50] - reference)) < 1e-6 * np.abs(reference).max()


def test_main_gear_freeplay_limit_cycle_is_bounded() -> None:
    """Without the torque-arm damper the gear is stable at the torque link's full
    stiffness and unstable at low effective stiffness, so the 0.1 deg freeplay makes a
    limit cycle.  Runs from inside (0.02 deg) and outside it (0.5 deg) settle on one
    amplitude, which the describing function of a spring behind freeplay predicts:
    k_eq(A) = k [1 - (2/pi)(asin(d/A) + (d/A) sqrt(1 - (d/A)^2))] equal to the stiffness
    at which the freeplay-free gear's root is neutral.  Measured: 0.2017 deg simulated,
    0.1921 deg by the describing function (its one-harmonic approximation: 5 %)."""
    from scipy.optimize import brentq

    model = load_config(EXAMPLE).model.with_values({"gear.yaw_damping": 0.0})
    history = simulate(model, 70.0, 4.0, {"gear.yaw": np.radians([0.02, 0.5])},
                       samples=2001)
    assert list(history.status) == ["ok", "ok"]
    assert history.events is not None and np.all(np.asarray(history.events) > 0)
    small, large = (np.asarray(peaks) for peaks in history.peak_amplitudes("gear.yaw"))
    assert small[0] < small[-1] and large[0] > large[-1]       # grows in, decays onto it
    assert np.ptp(small[-6:]) < 1e-6 * small[-1]                 # settled
    assert small[-1] == pytest.approx(large[-1], rel=1e-6)       # one cycle from both sides
    linear = model.with_values({"gear.torque_link_freeplay": None})

    def growth(stiffness: float) -> float:
        matrix = linear.with_values({"gear.yaw_stiffness": stiffness}).linearise(70.0).matrix
        return float(np.max(np.linalg.eigvals(matrix).real))

    stiffness, freeplay = 1.5e6, math.radians(0.1)
    neutral = brentq(growth, 5e5, 1e6, xtol=1e-3)

    def equivalent(amplitude: float) -> float:
        r = freeplay / amplitude
        return stiffness * (1.0 - (2.0 / math.pi) * (math.asin(r) + r * math.sqrt(1 - r * r)))

    predicted = brentq(lambda a: equivalent(a) - neutral, freeplay * (1 + 1e-9), 100 * freeplay)
    assert large[-1] == pytest.approx(predicted, rel=0.10)
