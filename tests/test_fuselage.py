"""Fuselage modes and local flexibility (seed 000, eqs 22-24) coupled to a gear."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from lgdyn.analysis.spectrum import spectrum
from lgdyn.components.elements import Fuselage, FuselageMode
from lgdyn.components.tires import Relaxation
from lgdyn.core.errors import ParameterError
from lgdyn.io import load_config
from lgdyn.io.config import parse_config
from lgdyn.simulation import simulate
from lgdyn.system import GearModel

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "dual_wheel_fuselage.toml"


def _single(model: GearModel) -> GearModel:
    return dataclasses.replace(model, dual=None)


def test_coupled_roots_match_an_independent_absolute_coordinate_model() -> None:
    # The torsion fork on a force-free tire, on the example's fuselage.  Built by
    # hand in absolute coordinates X = (psi_fork, y_a, psi_a, phi_a, q_1, q_2):
    # the torsion spring and damper act on psi_fork - psi_a, the local
    # flexibility between r_a and delta^T q, and the modes on q.
    model = _single(load_config(EXAMPLE).model)
    free = Relaxation(cornering_stiffness=0.0, relaxation_length=0.3)
    model = dataclasses.replace(model, tire=free)
    gear, fus = model.gear, model.fuselage
    assert fus is not None
    inertia, k_t, c_t = gear.yaw_inertia, gear.torsional_stiffness, gear.torsional_damping  # type: ignore[attr-defined]
    delta, local = fus.shapes(), np.linalg.inv(fus.flexibility())
    m_modes = np.array([m.modal_mass for m in fus.modes])
    k_modes = np.array([m.modal_stiffness for m in fus.modes])
    size = 6
    mass = np.zeros((size, size))
    mass[0, 0] = inertia
    mass[1:4, 1:4] = fus.gear_inertia()
    mass[4:, 4:] = np.diag(m_modes)
    stiff = np.zeros((size, size))
    twist = np.array([1.0, 0.0, -1.0, 0.0, 0.0, 0.0])  # psi_fork - psi_a
    stiff += k_t * np.outer(twist, twist)
    relative = np.zeros((3, size))
    relative[:, 1:4] = np.eye(3)
    relative[:, 4:] = -delta.T  # r_a - delta^T q
    stiff += relative.T @ local @ relative
    stiff[4:, 4:] += np.diag(k_modes)
    damp = c_t * np.outer(twist, twist)
    damp[4:, 4:] += np.diag(fus.loss_factor * np.sqrt(k_modes * m_modes))
    first_order = np.block([[np.zeros((size, size)), np.eye(size)],
                            [-np.linalg.solve(mass, stiff), -np.linalg.solve(mass, damp)]])
    expected = np.sort_complex(scipy.linalg.eigvals(first_order))
    got = spectrum(model.linearise(60.0))
    got = np.sort_complex(got[np.abs(got + 60.0 / 0.3) > 1e-6])  # drop the tire's -V/sigma
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


def test_stiff_airframe_recovers_the_gear_alone() -> None:
    model = _single(load_config(EXAMPLE).model)
    fus = model.fuselage
    assert fus is not None
    stiff = dataclasses.replace(
        fus, flexibility_lateral=1e-12, flexibility_yaw=1e-12, flexibility_roll=1e-12,
        flexibility_lateral_roll=0.0,
        modes=tuple(dataclasses.replace(m, modal_stiffness=1e12, modal_mass=1.0)
                    for m in fus.modes))
    alone = spectrum(dataclasses.replace(model, fuselage=None).linearise(60.0))
    coupled = spectrum(dataclasses.replace(model, fuselage=stiff).linearise(60.0))
    for root in alone:
        assert np.min(np.abs(coupled - root)) < 1e-5 * abs(root)


def test_flexible_airframe_moves_the_shimmy_root() -> None:
    model = _single(load_config(EXAMPLE).model)
    alone = spectrum(dataclasses.replace(model, fuselage=None).linearise(60.0))
    coupled = spectrum(model.linearise(60.0))
    assert np.max(coupled.real) != pytest.approx(np.max(alone.real), rel=1e-3)


def test_fuselage_parameters_have_exact_derivatives_and_sweep() -> None:
    model = load_config(EXAMPLE).model
    exact = model.matrix_derivative("fuselage.flexibility_yaw", 60.0)
    step = 1e-4 * 5e-7
    up = model.with_values({"fuselage.flexibility_yaw": 5e-7 + step}).linearise(60.0).matrix
    down = model.with_values({"fuselage.flexibility_yaw": 5e-7 - step}).linearise(60.0).matrix
    np.testing.assert_allclose(exact, (up - down) / (2 * step), rtol=1e-5,
                               atol=1e-7 * np.abs(exact).max())
    names = model.state_names
    assert "fuselage.attachment_roll" in names and "fuselage.mode_2_rate" in names


def test_dual_wheel_gear_with_fuselage_simulates() -> None:
    model = load_config(EXAMPLE).model
    run = simulate(model, 60.0, 1.0, {"gear.yaw": 0.02}, samples=2001)
    assert run.status[()] == "ok"
    yaw = run.states[..., model.state_names.index("gear.yaw")]
    assert np.abs(yaw[-200:]).max() < 0.2 * 0.02  # stable example: the kick decays


@pytest.mark.parametrize(("edit", "key"), [
    ({"fuselage": {"attachment_height": "1 m", "flexibility_lateral": "1e-7 m/N",
                   "flexibility_yaw": "1e-7 1/(N*m)", "flexibility_roll": "1e-7 1/(N*m)",
                   "gear_mass": "100 kg", "gear_roll_inertia": "10 kg*m^2",
                   "gear_yaw_inertia": "1 kg*m^2", "colour": 1}},
     "fuselage.colour"),
    ({"fuselage": {"attachment_height": "1 m", "flexibility_lateral": "1e-7 m/N",
                   "flexibility_yaw": "1e-7 1/(N*m)", "flexibility_roll": "1e-7 1/(N*m)",
                   "flexibility_lateral_yaw": "1 1/N",
                   "gear_mass": "100 kg", "gear_roll_inertia": "10 kg*m^2",
                   "gear_yaw_inertia": "1 kg*m^2"}},
     "fuselage.flexibility_lateral_yaw"),
    ({"fuselage": {"attachment_height": "1 m", "flexibility_lateral": "1e-7 m/N",
                   "flexibility_yaw": "1e-7 1/(N*m)", "flexibility_roll": "1e-7 1/(N*m)",
                   "gear_mass": "100 kg", "gear_roll_inertia": "10 kg*m^2",
                   "gear_yaw_inertia": "1 kg*m^2",
                   "modes": [{"modal_mass": "10 kg"}]}}, "fuselage.modes[1].modal_stiffness"),
    ({"fuselage": {"attachment_height": "1 m", "flexibility_lateral": "1e-7 m/N",
                   "flexibility_yaw": "1e-7 1/(N*m)", "flexibility_roll": "1e-7 kg",
                   "gear_mass": "100 kg", "gear_roll_inertia": "10 kg*m^2",
                   "gear_yaw_inertia": "1 kg*m^2"}},
     "fuselage.flexibility_roll"),
])
def test_bad_fuselage_input_names_the_key(edit: dict[str, object], key: str) -> None:
    data = {"gear": {"type": "torsion", "yaw_inertia": "1 kg*m^2",
                     "torsional_stiffness": "1e5 N*m/rad", "caster": "0.1 m"},
            "tire": {"type": "relaxation", "cornering_stiffness": "9e4 N/rad",
                     "relaxation_length": "0.3 m"}, **edit}
    with pytest.raises(ParameterError) as error:
        parse_config(data)
    assert error.value.key == key or error.value.key.startswith(key)


def test_modes_must_be_tables() -> None:
    with pytest.raises(ParameterError, match="fuselage"):
        Fuselage(modes=(1.0,), attachment_height=1.0,  # type: ignore[arg-type]
                 flexibility_lateral=1e-7, flexibility_yaw=1e-7, flexibility_roll=1e-7,
                 gear_mass=10.0, gear_roll_inertia=1.0, gear_yaw_inertia=1.0)
    FuselageMode(modal_mass=1.0, modal_stiffness=1.0)


def test_attachment_height_derivative_is_exact() -> None:
    model = load_config(EXAMPLE).model
    exact = model.matrix_derivative("fuselage.attachment_height", 60.0)
    up = model.with_values({"fuselage.attachment_height": 1.6 + 1e-6}).linearise(60.0).matrix
    down = model.with_values({"fuselage.attachment_height": 1.6 - 1e-6}).linearise(60.0).matrix
    assert np.abs(exact).max() > 0.0
    np.testing.assert_allclose(exact, (up - down) / 2e-6, rtol=1e-5,
                               atol=1e-7 * np.abs(exact).max())


def test_state_names_are_the_matrix_order() -> None:
    # The model's state names label the rows of its matrix (with a fuselage the gear's
    # rates come before the fuselage's coordinates in the block diagram).
    model = load_config(EXAMPLE).model
    assert model.state_names == model.linearise(60.0).state_names
    assert set(model.state_units) == set(model.state_names)


def test_stacked_port_sums_equal_the_loops_bit_for_bit(monkeypatch: pytest.MonkeyPatch) -> None:
    # The mounted pair's port loads and carried inertia are summed on stacked arrays
    # (evaluation._add_port_arrays); the loops over entries are the reference: the same
    # products in the same order, so the same bits, with scalar and batched entries
    # mixed as a structure's Jacobians give them (complex: the complex step).
    from lgdyn.components.mechanics import PortMotion
    from lgdyn.system import evaluation
    from lgdyn.system.records import record

    rng = np.random.default_rng(7)
    n, shape = 4, (5, 3)

    def entry(i: int) -> object:
        return 0.0 if i % 3 == 0 else (rng.normal(size=shape) + 1j * rng.normal(size=shape))

    rows = [tuple(entry(3 * r + i) for i in range(n)) for r in range(6)]
    motion = PortMotion(position=(0.0, 0.0, 0.0), yaw=0.0, camber=0.0,
                        heading=(rng.normal(size=shape), 0.3), translation=tuple(rows[:3]),
                        rotation=tuple(rows[3:]), drift=(0.0, 0.0, 0.0))  # type: ignore[arg-type]
    loads = ("fx", "fy", "fz", "mx", "my", "mz")
    u = record(tuple(f"contact_{c}" for c in loads),
               [rng.normal(size=shape) + 1j * rng.normal(size=shape) for _ in loads])
    inertia = [(2.0, rng.normal(size=shape), 0.5, 0.7), (1.5, 0.2, 0.1, 0.3)]

    base_forces = [rng.normal(size=shape) for _ in range(n)]

    def summed() -> tuple[list[list[object]], list[object]]:
        mass: list[list[object]] = [[float(i == j) for j in range(n)] for i in range(n)]
        forces: list[object] = list(base_forces)
        evaluation._add_port(mass, forces, u, "contact", motion, inertia)
        return mass, forces

    stacked = summed()
    monkeypatch.setattr(evaluation, "ARRAY_PORT_COORDINATES", n + 1)  # the loops
    looped = summed()
    for i in range(n):
        assert np.array_equal(np.broadcast_to(stacked[1][i], shape),
                              np.broadcast_to(looped[1][i], shape))
        for j in range(n):
            assert np.array_equal(np.broadcast_to(stacked[0][i][j], shape),
                                  np.broadcast_to(looped[0][i][j], shape))
