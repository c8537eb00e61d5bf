"""The harmonically yawed wheel: closed forms and the theories compared."""

from __future__ import annotations

import numpy as np
import pytest

from lgdyn import ParameterError
from lgdyn.analysis.compare import theory_tires
from lgdyn.analysis.frequency_response import compare_yaw_response, yaw_response
from lgdyn.components.tires import Relaxation, Rigid


def test_relaxation_closed_form() -> None:
    # w' + (V/sigma) w = V psi - a psi' with y_c = 0: F/psi = C (V - i w a) / (i w sigma + V).
    c_f, c_m, sigma, a, speed = 1.8e5, 1.8e4, 0.3, 0.1, 40.0
    tire = Relaxation(cornering_stiffness=c_f, aligning_stiffness=c_m, relaxation_length=sigma,
                      half_contact_length=a)
    omega = np.array([0.0, 50.0, 300.0])
    response = yaw_response(tire, speed, omega)
    expected = c_f * (speed - 1j * omega * a) / (1j * omega * sigma + speed)
    assert response[:, 0] == pytest.approx(expected, rel=1e-12)
    assert response[:, 1] == pytest.approx(-c_m / c_f * expected, rel=1e-12)


def test_theories_share_the_steady_stiffnesses_and_differ_in_phase() -> None:
    tires = theory_tires(4e5, 0.25, 0.1)
    result = compare_yaw_response(tires, 40.0, 0.25, [1e-6, 0.5, 2.0])
    assert "rigid" not in result.names
    steady = result.side_force[:, 0]
    # Every theory fed from the same string has the string's cornering stiffness.
    assert np.allclose(steady.real, steady.real[0], rtol=1e-4)
    lag = np.angle(result.side_force[:, 1])
    assert np.ptp(lag) > 0.05  # the theories disagree on the phase lag at omega L/V = 0.5
    assert result.to_xarray()["side_force_magnitude"].dims == ("theory", "reduced_frequency")
    with pytest.raises(ParameterError):
        yaw_response(Rigid(), 40.0, np.array([1.0]))
