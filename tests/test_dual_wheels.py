"""Dual wheels and the corotation moment (seed 000 eq 28, reconstructed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lgdyn import GearModel, eigen_analysis
from lgdyn.components.elements import DualWheels
from lgdyn.components.tires import Relaxation
from tests.conftest import somieski
from tests.oracles.components import hand_ports

DUAL = dict(wheel_polar_inertia=0.6, wheel_separation=0.35, axle_stiffness=2.0e4,
            slip_stiffness=1.5e5, rolling_radius=0.3, loaded_radius=0.28)


def test_corotation_transfer_function_is_eq_28() -> None:
    # Eq 28: (s + a + b/s) M = -(c s^2 + d) Psi, with a = C_w R_r R_g/(V I_p),
    # b = 2 K_w/I_p, c = C_w l_s^2/(2V), d = K_w C_w l_s^2/(V I_p).
    element = DualWheels(**DUAL)
    speed, s = 40.0, 2.0 + 55.0j
    ports = hand_ports(element, speed)
    h = ports.c @ np.linalg.solve(s * np.eye(2) - ports.a, ports.b) + ports.d
    moment_per_yaw = h[1, 2] + s * h[1, 3]  # psi and psi' = s psi
    ip, ls, kw, cw, rr, rg = (DUAL[k] for k in ("wheel_polar_inertia", "wheel_separation",
                                                "axle_stiffness", "slip_stiffness",
                                                "rolling_radius", "loaded_radius"))
    a, b = cw * rr * rg / (speed * ip), 2 * kw / ip
    c, d = cw * ls**2 / (2 * speed), kw * cw * ls**2 / (speed * ip)
    assert moment_per_yaw == pytest.approx(-(c * s**2 + d) / (s + a + b / s), rel=1e-12)
    assert np.all(h[0] == 0.0)  # no side force


def test_locked_axle_is_a_yaw_damper() -> None:
    # K_w -> inf locks the wheels together: M_w = -(C_w l_s^2 / 2V) psi'.
    base = somieski()
    speed = 60.0
    locked = GearModel(gear=base.gear, tire=base.tire,
                       dual=DualWheels(**{**DUAL, "axle_stiffness": 1e11}))
    cw, ls = DUAL["slip_stiffness"], DUAL["wheel_separation"]
    doubled = base.with_values({"tire.cornering_stiffness": 2 * 180000.0,
                                "tire.aligning_stiffness": 2 * 18000.0,
                                "tire.tread_width_moment": 2 * 270.0,
                                "gear.torsional_damping": 50.0 + cw * ls**2 / (2 * speed)})
    reference = eigen_analysis(doubled, speed).eigenvalues
    values = eigen_analysis(locked, speed).eigenvalues
    # Every root of the doubled single-wheel gear with the damper appears; the extra
    # roots are the tires' antisymmetric relaxation (-V/sigma) and the stiff axle.
    for root in reference:
        assert np.min(np.abs(values - root)) < 1e-3 * abs(root)
    assert np.min(np.abs(values + speed / 0.3)) < 1e-6 * speed / 0.3


def test_dual_wheel_states_and_config(tmp_path) -> None:
    from lgdyn.io import load_config

    text = (Path(__file__).resolve().parents[1] / "examples" / "somieski_nlg.toml").read_text()
    config = tmp_path / "dual.toml"
    config.write_text(text + """
[dual_wheels]
wheel_polar_inertia = "0.6 kg*m^2"
wheel_separation = "35 cm"
axle_stiffness = "2e4 N*m/rad"
slip_stiffness = "1.5e5 N"
rolling_radius = "0.30 m"
loaded_radius = "0.28 m"
""")
    model = load_config(config).model
    assert model.state_names == ("gear.yaw", "gear.yaw_rate", "tire_right.deflection",
                                 "tire_left.deflection", "dual_wheels.spin_difference",
                                 "dual_wheels.twist")
    # The axle's twist acts only through its stiffness: the wheels' spin difference
    # d(w_r - w_l)/dt = -2 k_a theta / I_p (the twist moment on each wheel, opposite),
    # and with k_a = 0 the twist is a free coordinate, a root at exactly 0.
    twist = model.state_names.index("dual_wheels.twist")
    spin = model.state_names.index("dual_wheels.spin_difference")
    matrix = model.linearise(50.0).matrix
    assert matrix[spin, twist] == pytest.approx(-2.0 * 2e4 / 0.6, rel=1e-12)
    assert np.count_nonzero(matrix[:, twist]) == 1
    free = model.with_values({"dual_wheels.axle_stiffness": 0.0})
    assert not np.any(free.linearise(50.0).matrix[:, twist])
    result = eigen_analysis(free, 50.0)
    assert np.min(np.abs(result.eigenvalues)) == 0.0
    assert np.min(np.abs(eigen_analysis(model, 50.0).eigenvalues)) > 1.0
    assert isinstance(model.tire, Relaxation)



def test_axle_heave_root_is_its_closed_form() -> None:
    # Issue 8, a surviving mutation: 2 k_z -> 1 k_z in the heave row moved this root
    # from -50 +/- 147.2i to -50 +/- 108.0i and no test noticed.  At straight running
    # the heave decouples: m_u z'' + (c_s + 2 c_z) z' + (k_s + 2 k_z) z = 0, both tires
    # in parallel on the strut.
    from lgdyn.io import load_config

    path = Path(__file__).resolve().parents[1] / "examples" / "dual_wheel_barrier.toml"
    model = load_config(path).model
    dual = model.dual
    mass = dual.unsprung_mass
    stiffness = dual.strut_stiffness + 2.0 * dual.vertical_stiffness
    damping = dual.strut_damping + 2.0 * dual.vertical_damping
    expected = np.roots([mass, damping, stiffness])
    assert expected[0].real == pytest.approx(-50.0) and abs(expected[0].imag) == pytest.approx(
        147.196, rel=1e-5)
    roots = np.linalg.eigvals(model.linearise(20.0).matrix)
    for root in expected:
        assert np.min(np.abs(roots - root)) < 1e-10 * abs(root)
