"""Nonlinear elements: describing functions against numerical harmonic analysis.

The first harmonic is computed by the FFT of the element's response to
``theta = A sin(w t)`` sampled at 2^14 points a period; for these piecewise-smooth
laws the quadrature error is below 1e-6 relative, so 1e-4 is a safe tolerance.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from lgdyn.components import nonlinear as nl

POINTS = 2**14


def first_harmonic(moment: np.ndarray) -> complex:
    """Complex amplitude of the fundamental: moment ~ Re(c e^{i phi})."""
    return 2.0 * np.fft.rfft(moment)[1] / moment.size


def harmonic_input(amplitude: float, frequency: float) -> tuple[np.ndarray, np.ndarray]:
    phi = 2 * math.pi * np.arange(POINTS) / POINTS
    return amplitude * np.sin(phi), amplitude * frequency * np.cos(phi)


@pytest.mark.parametrize("amplitude, frequency", [(0.01, 300.0), (0.05, 40.0)])
def test_squared_damper(amplitude: float, frequency: float) -> None:
    _theta, rate = harmonic_input(amplitude, frequency)
    moment = np.array([nl.squared_damper_moment(r, 2.5) for r in rate])
    c_eq = -first_harmonic(moment).real / (amplitude * frequency)  # cos part / rate amplitude
    assert c_eq == pytest.approx(nl.squared_damper_describing(amplitude, frequency, 2.5),
                                 rel=1e-4)


@pytest.mark.parametrize("amplitude", [0.011, 0.02, 0.1])
def test_clearance_damper(amplitude: float) -> None:
    clearance, k, frequency = 0.01, 80.0, 300.0
    theta, rate = harmonic_input(amplitude, frequency)
    moment = np.array([-k * r * nl.clearance_factor(t, clearance) for t, r in zip(theta, rate,
                                                                                   strict=True)])
    c = first_harmonic(moment)
    # A grid that resolves the switching angle to 2 pi / 2^14 gives ~1e-4 relative.
    assert -c.real / (amplitude * frequency) == pytest.approx(
        nl.clearance_damper_describing(amplitude, k, clearance), rel=2e-3)
    assert abs(c.imag) < 1e-3 * abs(c.real)
    assert nl.clearance_damper_describing(0.005, k, clearance) == 0.0


@pytest.mark.parametrize("amplitude", [0.02, 0.2])
def test_coulomb_friction(amplitude: float) -> None:
    frequency, torque = 50.0, 30.0
    _theta, rate = harmonic_input(amplitude, frequency)
    moment = np.array([nl.coulomb_moment(r, torque, 0.0) for r in rate])
    c_eq = -first_harmonic(moment).real / (amplitude * frequency)
    assert c_eq == pytest.approx(nl.coulomb_describing(amplitude, frequency, torque), rel=1e-3)
    smooth = np.array([nl.coulomb_moment(r, torque, 1e-4 * amplitude * frequency) for r in rate])
    assert np.max(np.abs(smooth - moment)) <= torque  # differs only next to theta' = 0
    assert np.mean(np.abs(smooth - moment)) < 1e-3 * torque


@pytest.mark.parametrize("amplitude", [0.0105, 0.03, 1.0])
def test_freeplay(amplitude: float) -> None:
    theta, _ = harmonic_input(amplitude, 1.0)
    moment = np.array([nl.freeplay_moment(t, 1e4, 0.01) for t in theta])
    # rfft of -k A sin(phi) has the coefficient +i k A N/2 at the fundamental.
    k_eq = first_harmonic(moment).imag / amplitude
    assert k_eq == pytest.approx(nl.freeplay_describing(amplitude, 1e4, 0.01), rel=1e-3)


def test_tire_force_laws() -> None:
    c_alpha, fz, mu = 2.0e5, 3.0e4, 0.8
    an = 2.5 * fz / c_alpha
    small = 1e-6
    assert nl.seed001_cubic_side_force(small, c_alpha, fz, mu) == pytest.approx(c_alpha * small,
                                                                                rel=1e-5)
    assert nl.seed001_cubic_side_force(an, c_alpha, fz, mu) == pytest.approx(mu * fz)
    assert nl.seed001_cubic_side_force(2 * an, c_alpha, fz, mu) == pytest.approx(mu * fz)
    assert nl.seed001_cubic_side_force(-an / 2, c_alpha, fz, mu) == pytest.approx(
        -nl.seed001_cubic_side_force(an / 2, c_alpha, fz, mu))
    h = 1e-7 * an  # slope vanishes at the saturated slip angle (eq 4)
    slope = (nl.seed001_cubic_side_force(an, c_alpha, fz, mu)
             - nl.seed001_cubic_side_force(an - h, c_alpha, fz, mu)) / h
    assert abs(slope) < 1e-3 * c_alpha
    assert nl.saturated_side_force(0.2, 1.0, math.radians(5)) == pytest.approx(math.radians(5))
    assert nl.aligning_half_sine(1e-7, 3.0, math.radians(10)) == pytest.approx(-3e-7)
    assert nl.aligning_half_sine(math.radians(10.5), 3.0, math.radians(10)) == 0.0
    g = 9.80665
    v_eps = g / 400.0
    assert nl.seed001_slip_angle(0.5, 50.0, v_eps) == pytest.approx(
        math.atan(0.01) * 0.5 / (v_eps + 0.5))
    assert nl.seed001_slip_angle(0.0, 0.0, v_eps) == 0.0


def test_magic_formula_slope_peak_and_shape() -> None:
    c_alpha, peak, shape = 2.0e5, 2.4e4, 1.3
    small = 1e-7
    assert nl.magic_formula_side_force(small, c_alpha, peak, shape, 0.0) == pytest.approx(
        c_alpha * small, rel=1e-6)
    # With E = 0 the peak D is reached where C atan(B a) = pi/2.
    b = c_alpha / (shape * peak)
    at_peak = math.tan(math.pi / (2 * shape)) / b
    assert nl.magic_formula_side_force(at_peak, c_alpha, peak, shape, 0.0) == pytest.approx(peak)
    assert nl.magic_formula_side_force(-at_peak, c_alpha, peak, shape, 0.0) == pytest.approx(-peak)


def test_relaxation_side_force_laws_in_the_time_domain() -> None:
    from lgdyn import ParameterError
    from lgdyn.simulation import simulate
    from tests.conftest import somieski

    base = somieski(torsional_damping=0.0)
    for law in ("cubic", "magic_formula"):
        model = base.with_values({"tire.normal_force": 9000.0,
                                  "tire.friction_coefficient": 0.8})
        model = type(model)(gear=model.gear, tire=type(model.tire)(
            **{**model.tire.__dict__, "side_force_law": law}), kinematics="large_angle")
        history = simulate(model, 60.0, 1.0, {"gear.yaw": math.radians(1.0)})
        # The undamped gear is unstable; the saturating law keeps the motion bounded
        # (a large castering oscillation) instead of diverging.
        assert history.status == "ok"
        steady = history.to_dict()["steady_amplitude"]["gear.yaw"]
        assert math.radians(1.0) < steady < 2 * math.pi
    with pytest.raises(ParameterError, match="normal_force"):
        type(base.tire)(**{**base.tire.__dict__, "side_force_law": "cubic"})
