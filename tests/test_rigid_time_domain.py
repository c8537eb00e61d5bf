"""The rigid wheel in the time domain: the constrained motion, against a hand reduction."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from lgdyn.io import load_config
from lgdyn.simulation import simulate

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "sperling_swivel.toml"


def test_swivel_on_the_rigid_wheel_matches_the_reduced_equations() -> None:
    # Eliminating lambda from seed 003 eqs 2.1-2.2 with y' = a_R psi' + V psi (eq 2.3)
    # leaves a third-order system in (psi, psi', y), integrated here by solve_ivp.
    config = load_config(EXAMPLE)
    model, speed = config.model, float(config.speed)  # type: ignore[arg-type]
    g = model.gear
    m, i, a_m, a_r = (float(g.mass), float(g.radius_of_gyration),  # type: ignore[attr-defined]
                      float(g.cg_offset), float(g.caster))  # type: ignore[attr-defined]
    c_y, c_p = float(g.lateral_stiffness), float(g.yaw_stiffness)  # type: ignore[attr-defined]
    d_y, d_p = float(g.lateral_damping), float(g.yaw_damping)  # type: ignore[attr-defined]
    inertia = m * (a_m**2 + i**2) - 2 * m * a_r * a_m + m * a_r**2
    damping = m * (a_r - a_m) * speed + d_p + a_r**2 * d_y
    stiffness = c_p + a_r * d_y * speed

    def reduced(t: float, x: np.ndarray) -> list[float]:
        psi, rate, y = x
        return [rate, -(damping * rate + stiffness * psi + a_r * c_y * y) / inertia,
                a_r * rate + speed * psi]

    run = simulate(model, speed, 1.0, {"gear.yaw": 0.05}, samples=501, rtol=1e-10,
                   atol=1e-13)
    assert run.status[()] == "ok"
    names = model.state_names
    states = run.states
    psi0_rate = states[0, names.index("gear.yaw_rate")]
    # The initial rates were made consistent with the constraint, smallest change.
    v = speed * 0.05
    assert abs(psi0_rate - (-a_r * v / (1 + a_r**2))) < 1e-12
    assert abs(states[0, names.index("gear.lateral_rate")] - v / (1 + a_r**2)) < 1e-12
    ref = solve_ivp(reduced, (0.0, 1.0), [0.05, psi0_rate, 0.0], t_eval=run.times,
                    rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(states[:, names.index("gear.yaw")], ref.y[0], atol=1e-8)
    np.testing.assert_allclose(states[:, names.index("gear.lateral")], ref.y[2], atol=1e-8)
    # The constraint holds throughout, and the side force is the reaction.
    y_c_rate = (states[:, names.index("gear.lateral_rate")]
                - a_r * states[:, names.index("gear.yaw_rate")])
    assert np.abs(y_c_rate - speed * states[:, names.index("gear.yaw")]).max() < 1e-9
    psi, rate, y = ref.y
    accel_p = -(damping * rate + stiffness * psi + a_r * c_y * y) / inertia  # reduced ODE
    accel_y = a_r * accel_p + speed * rate
    reaction = m * accel_y - m * a_m * accel_p + d_y * (a_r * rate + speed * psi) + c_y * y
    force = run.forces[:, 0]
    assert np.abs(force - reaction).max() < 1e-6 * np.abs(force).max()
