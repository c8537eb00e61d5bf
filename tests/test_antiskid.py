"""Seed 004's anti-skid controller against closed forms and independent methods.

* The Butterworth filter's and the pseudo-derivative's frequency responses, and the
  whole controller's, from the block's kernels (complex-step partials) against
  ``scipy.signal.butter(analog=True)`` and ``s / (1 + s / omega_d)`` (1e-10: rounding
  of a 5-state solve).
* The anti-windup rule on a scripted slip history against its closed form.
* The sampled controller against its discrete-time closed form.
* Table 2, the gain sets, and bad input naming the key.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy import optimize, signal
from scipy.linalg import expm

from lgdyn.cli.main import main
from lgdyn.components.brakes import HeldSpin
from lgdyn.components.control import AntiSkid
from lgdyn.components.control.antiskid import GAIN_SETS, continuous_derivatives, continuous_outputs
from lgdyn.components.motion import ConstantSpeed
from lgdyn.core.errors import ParameterError
from lgdyn.io.config import parse_config
from lgdyn.system.codegen import compile_diagram
from lgdyn.system.diagram import interconnect
from tests.antiskid_support import params, partials, run, scripted_spin

SPEED, RADIUS, PILOT = 60.0, 0.5, 6.0e4
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def controller(**values: Any) -> AntiSkid:
    settings: dict[str, Any] = dict(pilot_force=PILOT, static_radius=RADIUS)
    settings.update(values)
    return AntiSkid(**settings)


def response(block: AntiSkid, omega: np.ndarray) -> np.ndarray:
    """``d brake_force / d spin_rate`` at ``s = j omega`` about the active regime (slip at
    its target, the integral negative, so that the anti-windup integrates and the
    single-acting ``min`` passes ``F_ABS``), from the kernels' complex-step partials."""
    p = params(block)
    force = 0.5 * PILOT
    integral = (force - PILOT) / float(block.integral_gain)
    states = {"integral": integral, "engaged": 1.0, "derivative_filter": 0.0,
              "brake_force": force, "brake_force_rate": 0.0}
    spin = SPEED * (1.0 - float(block.slip_target)) / RADIUS
    inputs = {"spin_rate": spin, "speed": SPEED, "slip_target_shift": 0.0}
    rates, a, b = partials(continuous_derivatives, 0.0, states, inputs, p)
    assert np.max(np.abs(rates)) < 1e-9 * PILOT
    _, c, d = partials(continuous_outputs, 0.0, states, inputs, p)
    eye = np.eye(len(states))
    return np.array([c[0] @ np.linalg.solve(1j * w * eye - a, b[:, 0]) + d[0, 0]
                     for w in omega])


OMEGA = np.logspace(-1, 4, 61)


def butterworth(frequency: float) -> np.ndarray:
    numerator, denominator = signal.butter(2, 2 * np.pi * frequency, analog=True)
    return signal.freqs(numerator, denominator, worN=OMEGA)[1]


def test_the_filter_is_scipys_analog_butterworth() -> None:
    """With ``k_p`` and a slight ``k_i`` (that holds the force in the active regime),
    ``F / Omega = (R / V) (k_p + k_i / s) H_B(s)``; ``H_B`` is scipy's second-order
    analog Butterworth at ``f_B``.  Its phase at ``f_B`` is the seed's 90 degree lag."""
    block = controller(proportional_gain=1000.0, integral_gain=1.0, derivative_gain=0.0,
                       filter_frequency=20.0, derivative_cutoff=25.0)
    measured = response(block, OMEGA) / (RADIUS / SPEED * (1000.0 + 1.0 / (1j * OMEGA)))
    np.testing.assert_allclose(measured, butterworth(20.0), rtol=1e-10)
    numerator, denominator = signal.butter(2, 2 * np.pi * 20.0, analog=True)
    at_cutoff = signal.freqs(numerator, denominator, worN=[2 * np.pi * 20.0])[1][0]
    assert np.angle(at_cutoff, deg=True) == pytest.approx(-90.0, abs=1e-9)


def test_the_pseudo_derivative() -> None:
    """With ``k_d`` (and a slight ``k_i``), ``F / Omega = (R / V) (k_d s / (1 + s /
    omega_d) + k_i / s) H_B(s)``: the pseudo-derivative against scipy's ``freqs`` of
    ``s / (1 + s / omega_d)``."""
    block = controller(proportional_gain=0.0, integral_gain=1.0, derivative_gain=100.0,
                       filter_frequency=20.0, derivative_cutoff=25.0)
    omega_d = 2 * np.pi * 25.0
    derivative = signal.freqs([1.0, 0.0], [1.0 / omega_d, 1.0], worN=OMEGA)[1]
    measured = (response(block, OMEGA) / (RADIUS / SPEED) - butterworth(20.0) / (1j * OMEGA)) \
        / 100.0
    np.testing.assert_allclose(measured, derivative * butterworth(20.0), rtol=1e-10)


@pytest.mark.parametrize("gains", ["flex", "noflex"])
def test_the_whole_controller_with_table_2(gains: str) -> None:
    """``F / Omega = (R / V) (k_p + k_i / s + k_d s / (1 + s / omega_d)) H_B(s)`` with the
    gain set's Table 2 values."""
    block = controller(gains=gains)
    table = GAIN_SETS[gains]
    s = 1j * OMEGA
    omega_d = 2 * np.pi * table["derivative_cutoff"]
    pid = table["proportional_gain"] + table["integral_gain"] / s \
        + table["derivative_gain"] * s / (1.0 + s / omega_d)
    np.testing.assert_allclose(response(block, OMEGA),
                               RADIUS / SPEED * pid * butterworth(table["filter_frequency"]),
                               rtol=1e-10)


def test_table_2() -> None:
    """Seed 004 Table 2, and a key given beside a set overrides the set's value."""
    flex, noflex = controller(gains="flex"), controller(gains="noflex")
    assert (flex.proportional_gain, flex.integral_gain, flex.derivative_gain,
            flex.filter_frequency, flex.derivative_cutoff) == (18000, 633800, 128, 20, 25)
    assert (noflex.proportional_gain, noflex.integral_gain, noflex.derivative_gain,
            noflex.filter_frequency, noflex.derivative_cutoff) == (25800, 1063900, 156, 20,
                                                                   25)
    slow = controller(gains="flex", filter_frequency=10.0, derivative_cutoff=12.5)
    assert (slow.proportional_gain, slow.filter_frequency, slow.derivative_cutoff) == \
        (18000, 10.0, 12.5)


def _integral_closed_form(times: np.ndarray, mean: float, amplitude: float,
                          target: float) -> np.ndarray:
    """``I`` for ``e(t) = mean - target + amplitude sin(2 pi t)``, ``I(0) = 0``: zero until
    ``e`` turns positive at ``t_1``; then ``-(E(t) - E(t_1))`` (``E`` the primitive of
    ``e``) until that returns to zero at ``t_2`` (the integral rising back while the slip is
    below the target); zero again until the next ``t_1`` (a mean error < 0 so that it
    does return)."""
    offset = mean - target

    def primitive(t: Any) -> Any:
        return offset * t - amplitude * np.cos(2 * np.pi * t) / (2 * np.pi)

    start = np.arcsin(-offset / amplitude) / (2 * np.pi)
    out = np.zeros_like(times)
    for cycle in range(int(np.ceil(times[-1])) + 1):
        t1 = start + cycle
        # e > 0 on (t1, 0.5 - start + cycle); the integral returns to zero after that.
        t2 = optimize.brentq(lambda t, a=t1: primitive(t) - primitive(a),
                             0.5 - start + cycle, t1 + 1.0, xtol=1e-15)
        window = (times > t1) & (times < t2)
        out[window] = -(primitive(times[window]) - primitive(t1))
    return out


def test_anti_windup_on_a_scripted_slip_history() -> None:
    """SR(t) = 0.25 + 0.2 sin(2 pi t) against a target of 0.3: the integral stays at zero
    while SR is below the target, integrates ``SR_target - SR`` (so falls) once SR is
    above it, keeps integrating (rises) while it is negative, and stops at zero: against
    the closed form, to 1e-9 (the solver's tolerance 1e-11 on states of order 0.02)."""
    diagram = interconnect(
        {"run": ConstantSpeed(speed=SPEED),
         "wheel": scripted_spin(speed=SPEED, radius=RADIUS, mean=0.25, amplitude=0.2,
                                frequency=1.0),
         "antiskid": controller(gains="flex")}, [])
    times = np.linspace(0.0, 3.0, 601)
    solution, names = run(diagram, {"antiskid.engaged": 1.0}, times, rtol=1e-11,
                          atol=1e-14)
    assert solution.status_names == ["ok"]
    integral = solution.states[0, :, names.index("antiskid.integral")]
    expected = _integral_closed_form(times, 0.25, 0.2, 0.3)
    assert expected.min() < -0.02            # the history exercises each branch
    np.testing.assert_allclose(integral, expected, rtol=0.0, atol=1e-9)
    # never above zero, to what the driver's switch location allows: a switch found
    # within AT_START (1 + t) of a step's start is recorded there and the step goes on
    # (core/solvers/driver.py), so the clamp may act that late, the integral rising at
    # |SR_target - SR| <= 0.45 meanwhile: 1.34e-12 here, against 1.8e-12
    from lgdyn.core.solvers.driver import AT_START

    assert integral.max() <= AT_START * (1.0 + times[-1]) * 0.45


def test_the_latch_starts_the_integral_when_slip_first_reaches_the_target() -> None:
    """The same history with the latch open and braking from 0.5 s: the slip's excursions
    above the target before the onset are not integrated; the event engages the latch
    where SR next rises through the target (t = 1 + asin(0.25) / 2 pi), once, with the
    integral at zero there; from then on the integral is the closed form from that
    instant (1e-9)."""
    diagram = interconnect(
        {"run": ConstantSpeed(speed=SPEED),
         "wheel": scripted_spin(speed=SPEED, radius=RADIUS, mean=0.25, amplitude=0.2,
                                frequency=1.0),
         "antiskid": controller(gains="flex", brake_onset=0.5, pilot_force=0.0)}, [])
    times = np.linspace(0.0, 3.0, 601)
    # No pilot's force: its step at the onset would need atol >= 1e-6 N (see below), and
    # neither the latch nor the integral reads it.
    solution, names = run(diagram, {}, times, rtol=1e-11, atol=1e-14)
    assert solution.status_names == ["ok"]
    compiled = compile_diagram(diagram)
    latch = compiled.switch_count + compiled.event_names.index("antiskid.latch")
    count = int(solution.event_counts[0])
    fired = solution.event_times[0, :count][solution.event_indices[0, :count] == latch]
    engage = 1.0 + np.arcsin(0.25) / (2 * np.pi)
    assert fired == pytest.approx([engage], abs=1e-9)
    integral = solution.states[0, :, names.index("antiskid.integral")]
    engaged = solution.states[0, :, names.index("antiskid.engaged")]
    expected = np.where(times < engage, 0.0, _integral_closed_form(times, 0.25, 0.2, 0.3))
    np.testing.assert_array_equal(engaged, np.where(times < engage, 0.0, 1.0))
    np.testing.assert_allclose(integral, expected, rtol=0.0, atol=1e-9)
    assert expected.min() < -0.02


def test_single_acting_below_the_target_and_the_pilot_onset() -> None:
    """Below the target ``F_ABS > 0`` and ``min(0, F_ABS)`` drops it: the command is the
    pilot's force from ``brake_onset`` on, zero before, and the filtered force is the
    Butterworth step response, ``1 - e^(-zeta w t)(cos(w_d t) + zeta/sqrt(1 - zeta^2)
    sin(w_d t))`` with ``zeta = 1/sqrt(2)``, to 1e-9 of the pilot's force."""
    onset = 0.1
    block = controller(gains="flex", brake_onset=onset)
    diagram = interconnect({"run": ConstantSpeed(speed=SPEED),
                            "wheel": HeldSpin(spin_rate=SPEED * 0.9 / RADIUS),
                            "antiskid": block}, [])
    times = np.linspace(0.0, 0.3, 121)
    # atol 1e-12 [N]: the pilot's onset (a jump of 1e9 N/s^2 in the filter's acceleration)
    # is a time event, stepped to exactly; located as a switch, the step that straddled it
    # was rejected down to underflow below atol 1e-6.
    solution, names = run(diagram, {"antiskid.engaged": 1.0,
                                    "antiskid.derivative_filter": -0.2}, times, atol=1e-12)
    assert solution.status_names == ["ok"]
    force = solution.states[0, :, names.index("antiskid.brake_force")]
    omega = 2 * np.pi * 20.0
    tau = np.clip(times - onset, 0.0, None)
    zeta = 1 / np.sqrt(2.0)
    damped = omega * np.sqrt(1 - zeta**2)
    step = 1 - np.exp(-zeta * omega * tau) * (np.cos(damped * tau)
                                               + zeta / np.sqrt(1 - zeta**2)
                                               * np.sin(damped * tau))
    np.testing.assert_allclose(force, PILOT * step, rtol=0.0, atol=1e-9 * PILOT)
    assert np.all(solution.states[0, :, names.index("antiskid.integral")] == 0.0)


def _sampled_closed_form(block: AntiSkid, slip: float, samples: int,
                         period: float) -> tuple[np.ndarray, np.ndarray]:
    """Held commands ``u_k`` and filter outputs at ``(k + 1/2) T`` for a constant slip
    ``SR >= SR_target`` from ``t = 0``: engaged at ``k = 0``, ``I_k = -k T e``,
    ``w_k = e (1 - r^(k+1))``, ``r = 1 / (1 + T omega_d)``, ``D_k = omega_d e r^(k+1)``,
    ``u_k = min(0, -k_p e + k_i I_k - k_d D_k) + F_pilot``; the filter's exact
    zero-order-hold steps ``z_(k+1) = Phi z_k + Gamma u_k``."""
    error = slip - float(block.slip_target)
    omega_d = 2 * np.pi * float(block.derivative_cutoff)
    ratio = 1.0 / (1.0 + period * omega_d)
    k = np.arange(samples)
    integral = -k * period * error
    rate = omega_d * error * ratio ** (k + 1)
    pid = -float(block.proportional_gain) * error + float(block.integral_gain) * integral \
        - float(block.derivative_gain) * rate
    command = np.minimum(pid, 0.0) + float(block.pilot_force)
    omega = 2 * np.pi * float(block.filter_frequency)
    a = np.array([[0.0, 1.0], [-omega**2, -np.sqrt(2.0) * omega]])
    b = np.array([0.0, omega**2])

    def hold(duration: float) -> tuple[np.ndarray, np.ndarray]:
        phi = expm(a * duration)
        return phi, np.linalg.solve(a, (phi - np.eye(2)) @ b)

    phi, gamma = hold(period)
    phi_half, gamma_half = hold(0.5 * period)
    z = np.zeros(2)
    middle = []
    for u in command:
        middle.append((phi_half @ z + gamma_half * u)[0])
        z = phi @ z + gamma * u
    return command, np.array(middle)


@pytest.mark.parametrize("slip", [0.3, 0.45])
def test_the_sampled_controller_is_its_discrete_closed_form(slip: float) -> None:
    """At T = 1 ms with the slip held at or above the target, the held command and the
    filtered force midway between samples against the closed form, to 1e-9 of the pilot's
    force (the solver's tolerance; the recurrences are exact)."""
    period, samples = 1e-3, 60
    block = controller(gains="flex", implementation="sampled", sample_period=period)
    diagram = interconnect({"run": ConstantSpeed(speed=SPEED),
                            "wheel": HeldSpin(spin_rate=SPEED * (1.0 - slip) / RADIUS),
                            "antiskid": block}, [])
    times = np.concatenate([[0.0], (np.arange(samples) + 0.5) * period])
    solution, names = run(diagram, {}, times, period=period, rtol=1e-12, atol=1e-12)
    assert solution.status_names == ["ok"]
    command, middle = _sampled_closed_form(block, slip, samples, period)
    held = solution.states[0, 1:, names.index("antiskid.held_command")]
    force = solution.states[0, 1:, names.index("antiskid.brake_force")]
    np.testing.assert_allclose(held, command, rtol=0.0, atol=1e-9 * PILOT)
    np.testing.assert_allclose(force, middle, rtol=0.0, atol=1e-9 * PILOT)
    assert np.all(solution.states[0, 1:, names.index("antiskid.engaged")] == 1.0)
    if slip > 0.3:
        assert command[-1] < PILOT - 1000.0   # the controller releases the brake


def test_the_sampled_latch_waits_for_the_target() -> None:
    """Below the target the sampled controller never engages: the integral stays zero and
    the command is the pilot's force."""
    period = 1e-3
    block = controller(gains="flex", implementation="sampled", sample_period=period)
    diagram = interconnect({"run": ConstantSpeed(speed=SPEED),
                            "wheel": HeldSpin(spin_rate=SPEED * 0.8 / RADIUS),
                            "antiskid": block}, [])
    times = (np.arange(20) + 0.5) * period
    solution, names = run(diagram, {}, np.concatenate([[0.0], times]), period=period,
                          atol=1e-8)
    states = solution.states[0, 1:]
    assert np.all(states[:, names.index("antiskid.engaged")] == 0.0)
    assert np.all(states[:, names.index("antiskid.integral")] == 0.0)
    assert np.all(states[:, names.index("antiskid.held_command")] == PILOT)


@pytest.mark.parametrize("values, key", [
    (dict(gains="flex", proportional_gain=-1.0), "proportional_gain"),
    (dict(gains="flex", integral_gain=-1.0), "integral_gain"),
    (dict(gains="flex", derivative_gain=-1.0), "derivative_gain"),
    (dict(gains="flex", filter_frequency=0.0), "filter_frequency"),
    (dict(gains="flex", slip_target=1.0), "slip_target"),
    (dict(gains="flex", slip_target=0.0), "slip_target"),
    (dict(gains="flex", slip_target=-0.2), "slip_target"),
    (dict(proportional_gain=1.0, integral_gain=1.0, derivative_gain=1.0,
          filter_frequency=20.0), "derivative_cutoff"),
    (dict(gains="stiff"), "gains"),
    (dict(gains="flex", implementation="sampled"), "sample_period"),
])
def test_bad_input_names_the_key(values: dict[str, Any], key: str) -> None:
    with pytest.raises(ParameterError) as error:
        controller(**values)
    assert error.value.key == key


def _with_antiskid(entry: dict[str, Any]) -> dict[str, Any]:
    data = tomllib.loads((EXAMPLES / "somieski_blocks.toml").read_text())
    data["block"].append({"name": "antiskid", "type": "antiskid", **entry})
    return data


def test_the_block_table_reads_the_keys() -> None:
    """A ``[[block]]`` of type ``antiskid``: the issue's keys in their units, a gain set."""
    with pytest.raises(ParameterError) as error:
        parse_config(_with_antiskid({"gains": "noflex", "pilot_force": "20 kN",
                                     "static_radius": "20 in", "slip_target": 1.5}))
    assert error.value.key == "antiskid.slip_target"
    with pytest.raises(ParameterError) as error:
        parse_config(_with_antiskid({"gains": "noflex", "pilot_force": "20 kN",
                                     "static_radius": "20 in", "integral_gain": "-5 N/s"}))
    assert error.value.key == "antiskid.integral_gain"


def test_a_bad_gain_is_one_line_and_exit_2(capsys: pytest.CaptureFixture[str],
                                           tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    text = (EXAMPLES / "somieski_blocks.toml").read_text()
    path.write_text(text + '\n[[block]]\nname = "antiskid"\ntype = "antiskid"\n'
                           'gains = "flex"\npilot_force = "2e4 N"\nstatic_radius = 0.5\n'
                           'proportional_gain = -3\n')
    assert main(["eig", str(path)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("lgdyn: error: antiskid.proportional_gain")
