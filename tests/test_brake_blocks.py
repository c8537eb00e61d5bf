"""The brake chatter model's blocks one at a time, against their equations by hand.

Each kernel is evaluated on records (as the assembly calls it) and compared with the
formula of its docstring, written out here: rounding only, 1e-12 relative.
"""

from __future__ import annotations

import numpy as np
import pytest

from lgdyn.components.brakes import BrakeLining, LongitudinalTire
from lgdyn.components.brakes.lining import lining_outputs
from lgdyn.components.tires.longitudinal import longitudinal_outputs
from lgdyn.core.errors import ParameterError
from lgdyn.system.records import record


def _p(block: object) -> object:
    values = block.parameter_values()  # type: ignore[attr-defined]
    return record(tuple(values), tuple(values.values()))


def _tire(**changes: float) -> LongitudinalTire:
    values = dict(rolling_radius=0.537, loaded_radius=0.48, slip_stiffness=1.1e6,
                  mass=50.0, vertical_load=1.5e5, pressure_centre_ratio=0.3,
                  fore_aft_stiffness=1.5e6)
    values.update(changes)
    return LongitudinalTire(**values)


def test_tire_drag_and_moment() -> None:
    """``s = (v - R_r Omega)/v``, ``D = C_w s``, ``M = R_g D + F_z C_x D/K_x``, at slips
    from free rolling to locked; the saturating law keeps the slope ``C_w`` at zero slip
    and tends to ``mu F_z``."""
    vx, spin = np.array([50.0, 50.0, 20.0, 5.0]), np.array([93.1, 80.0, 10.0, 0.0])
    u = record(("contact_vx", "spin_rate"), (vx, spin))
    tire = _tire()
    fx, fz, force, moment, slip = longitudinal_outputs(0.0, None, u, _p(tire))
    s = (vx - 0.537 * spin) / vx
    drag = 1.1e6 * s
    np.testing.assert_allclose(slip, s, rtol=1e-12)
    np.testing.assert_allclose(fx, -drag, rtol=1e-12)
    np.testing.assert_allclose(force, -drag, rtol=1e-12)
    np.testing.assert_allclose(moment, 0.48 * drag + 1.5e5 * 0.3 * drag / 1.5e6, rtol=1e-12)
    np.testing.assert_allclose(fz, 1.5e5, rtol=1e-12)
    limited = _p(_tire(friction_limit=0.8))
    tiny = record(("contact_vx", "spin_rate"), (np.array([50.0]), np.array([50.0 / 0.537])
                                                 * (1.0 - 1e-9)))
    assert longitudinal_outputs(0.0, None, tiny, limited)[0][0] == pytest.approx(
        -1.1e6 * 1e-9, rel=1e-6)
    locked = record(("contact_vx", "spin_rate"), (np.array([50.0]), np.array([0.0])))
    assert longitudinal_outputs(0.0, None, locked, limited)[0][0] == pytest.approx(
        -0.8 * 1.5e5, rel=1e-6)


def test_tire_centre_of_pressure_needs_the_spring_rate() -> None:
    with pytest.raises(ParameterError, match="fore_aft_stiffness"):
        LongitudinalTire(rolling_radius=0.537, loaded_radius=0.48, slip_stiffness=1.1e6,
                         vertical_load=1.5e5, pressure_centre_ratio=0.3)


def test_lining_torque_and_its_reading_of_the_stators() -> None:
    """The stators' rate from two points' motions at a large angle, the falling friction,
    and Coulomb's reversal when the stators outrun the rotors."""
    lining = BrakeLining(clamp_force=6.0e4, friction_faces=8, friction_radius=0.16,
                         friction_coefficient=0.35, friction_slope=-0.004)
    beta, rate, arm = 1.2, np.array([3.0, 200.0]), 0.2
    names = ("spin_rate", "axle_x", "axle_z", "axle_vx", "axle_vz", "stator_x", "stator_z",
             "stator_vx", "stator_vz")
    axle_vx = 7.0
    u = record(names, (np.array([90.0, 90.0]), 1.0, 0.0, axle_vx, 0.0,
                       1.0 + arm * np.sin(beta), arm * np.cos(beta),
                       axle_vx + arm * np.cos(beta) * rate, -arm * np.sin(beta) * rate))
    on_stator, on_rotor, torque, sliding = lining_outputs(0.0, None, u, _p(lining))
    v = 0.16 * (90.0 - rate)
    expected = 8 * 0.16 * 6.0e4 * (0.35 - 0.004 * np.abs(v)) * np.sign(v)
    np.testing.assert_allclose(sliding, v, rtol=1e-12)
    np.testing.assert_allclose(torque, expected, rtol=1e-12)
    np.testing.assert_allclose(on_stator, expected, rtol=1e-12)
    np.testing.assert_allclose(on_rotor, -expected, rtol=1e-12)
    assert torque[0] > 0.0 > torque[1]
    assert float(lining.negative_damping()) == pytest.approx(8 * 6.0e4 * 0.16**2 * 0.004,
                                                             rel=1e-12)
