"""Time-domain simulation: exactness on linear gears, error control, statuses."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.linalg import expm

from lgdyn import ParameterError
from lgdyn.core.integrate import integrate, linear_rhs
from lgdyn.simulation import extrema, simulate
from tests.conftest import somieski, swivel

YAW = math.radians(3.0)


def exact(model, speed: float, times: np.ndarray, x0: np.ndarray) -> np.ndarray:
    a = model.linearise(speed).matrix
    return np.array([expm(a * t) @ x0 for t in times])


def test_linear_gear_matches_matrix_exponential() -> None:
    # Global error of a 5(4) pair at rtol 1e-8 over ~10 periods: measured 2e-7 of the
    # amplitude; 1e-6 allows for the Hermite output between steps.
    model = somieski()
    history = simulate(model, 60.0, 0.2, {"gear.yaw": YAW})
    x0 = np.array([YAW, 0.0, 0.0])
    reference = exact(model, 60.0, history.times, x0)
    assert history.status == "ok"
    assert np.max(np.abs(history.states - reference)) < 1e-6 * np.max(np.abs(reference))


def test_error_follows_tolerance_like_a_4_5_pair() -> None:
    # Error-per-step control of the 4th-order estimate makes steps scale as tol^(1/5);
    # advancing with the 5th-order solution (local extrapolation) then gives a global
    # error of order h^5, proportional to tol, and the output comes from the order-4
    # continuous extension, whose error is of the same order.  Measured exponents
    # 1.03-1.06 per decade on this gear; 0.85-1.15 allows for the step pattern.
    model = somieski()
    a = model.linearise(60.0).matrix.reshape(1, -1)
    x0 = np.array([[YAW, 0.0, 0.0]])
    times = np.linspace(0.0, 0.2, 201)
    reference = exact(model, 60.0, times, x0[0])
    errors = []
    for rtol in (1e-5, 1e-7, 1e-9):
        out, status, _ = integrate(linear_rhs, x0, a, times, rtol=rtol, atol=rtol * 1e-4)
        assert status[0] == 0
        errors.append(np.max(np.abs(out[0] - reference)))
    for coarse, fine in itertools.pairwise(errors):
        exponent = math.log(coarse / fine) / math.log(100.0)
        assert 0.85 < exponent < 1.15


def test_simulate_and_integrate_share_one_compiled_driver() -> None:
    # numba types a read-only array apart from a writable one: when simulate passed its
    # read-only states and parameters and integrate() writable ones, the suite compiled
    # the whole solver driver twice (measured 180 s against 109 s of CPU for a cold
    # simulate and integrate in one process).  solve() now copies them.
    from lgdyn.core.solvers import driver

    model = somieski()
    simulate(model, 60.0, 0.01, {"gear.yaw": YAW})
    after_simulate = set(driver.run_batch.signatures)
    a = model.linearise(60.0).matrix.reshape(1, -1)
    out, status, _ = integrate(linear_rhs, np.array([[YAW, 0.0, 0.0]]), a,
                               np.linspace(0.0, 0.01, 3))
    assert status[0] == 0 and np.isfinite(out).all()
    assert set(driver.run_batch.signatures) == after_simulate


def test_batch_equals_single_runs() -> None:
    model = somieski()
    speeds = np.array([20.0, 50.0, 80.0])
    batch = simulate(model, speeds, 0.1, {"gear.yaw": YAW})
    assert batch.states.shape == (3, 4001, 3)
    for i, speed in enumerate(speeds):
        single = simulate(model, speed, 0.1, {"gear.yaw": YAW})
        assert np.allclose(batch.states[i], single.states, rtol=0, atol=1e-14)


def test_unstable_gear_is_reported_diverged_not_returned() -> None:
    model = somieski(torsional_damping=0.0)
    history = simulate(model, 60.0, 5.0, {"gear.yaw": YAW}, growth_limit=100.0)
    assert history.status == "diverged"
    assert np.isnan(history.states[-1]).all()
    data = history.to_dict()
    assert data["status"] == "diverged"
    assert data["steady_amplitude"]["gear.yaw"] is None


def test_exhausted_step_budget_is_reported_failed() -> None:
    a = somieski().linearise(60.0).matrix.reshape(1, -1)
    out, status, _ = integrate(linear_rhs, np.array([[YAW, 0.0, 0.0]]), a,
                            np.linspace(0, 1.0, 11), max_steps=10)
    assert status[0] == 2 and np.isnan(out[0, -1]).all()


def test_extrema_of_a_damped_sinusoid() -> None:
    # x = exp(-s t) cos(w t): extrema are pi/w apart and shrink by exp(-s pi/w) each;
    # 400 samples a period and parabolic refinement give them to ~1e-6.
    s, w = 3.0, 2 * math.pi * 10.0
    times = np.linspace(0.0, 1.0, 4001)
    peak_t, peak_x = extrema(np.exp(-s * times) * np.cos(w * times), times)
    ratios = np.abs(peak_x[1:] / peak_x[:-1])
    assert np.allclose(np.diff(peak_t), math.pi / w, rtol=1e-4)
    assert np.allclose(ratios, math.exp(-s * math.pi / w), rtol=1e-5)


def test_simulate_rejects_bad_requests() -> None:
    with pytest.raises(ParameterError, match="t_end"):
        simulate(somieski(), 50.0, -1.0, {"gear.yaw": YAW})
    with pytest.raises(ParameterError, match=r"gear\.nope"):
        simulate(somieski(), 50.0, 1.0, {"gear.nope": 1.0})
    with pytest.raises(ParameterError, match="initial"):
        simulate(somieski(), 50.0, 1.0, {"gear.yaw": 0.0})
    # The rigid wheel now runs (tests/test_rigid_time_domain.py), on its constraint.
    assert simulate(swivel(), 50.0, 0.1, {"gear.yaw": YAW}).status[()] in ("ok", "diverged")


def test_events_locate_clearance_edges_and_keep_accuracy() -> None:
    # A damper behind a 0.5 deg clearance switches on and off as |psi| passes it.
    # Located events match the crossings seen in the output, and with them no step
    # straddles a switch: at rtol 1e-6 the error against a 1e-11 reference is
    # about 2e-5 of the amplitude, against 3e-4 when the error control alone copes.
    model = somieski(torsional_damping=150.0).with_values(
        {"gear.clearance_angle": math.radians(0.5)})
    reference = simulate(model, 60.0, 0.3, {"gear.yaw": YAW}, rtol=1e-11, atol=1e-15)
    yaw = reference.signal("gear.yaw")
    crossings = int(np.sum(np.diff(np.sign(np.abs(yaw) - math.radians(0.5))) != 0))
    errors = {}
    for located in (True, False):
        run = simulate(model, 60.0, 0.3, {"gear.yaw": YAW}, rtol=1e-6, atol=1e-10,
                       events=located)
        errors[located] = np.max(np.abs(run.signal("gear.yaw") - yaw))
        if located:
            assert abs(int(run.events) - crossings) <= 1
    assert errors[True] < 1e-4 * YAW
    assert errors[True] < 0.5 * errors[False]


def test_tire_forces_of_the_history_follow_the_force_laws() -> None:
    # Linear gear: F_y = C_Falpha w / sigma, the port model; the compiled kernel and
    # the linear port outputs agree to rounding.
    history = simulate(somieski(), 60.0, 0.1, {"gear.yaw": YAW})
    w = history.signal("tire.deflection")
    assert np.allclose(history.signal("tire.side_force"), 180000.0 * w / 0.3, rtol=1e-12)
    ds = history.to_xarray()
    assert ds["side_force"].attrs["units"] == "N"
    # A batch of initial states on one parameter set: each run's forces are its own
    # (the linear gear's forces scale with the initial yaw; the batch once raised).
    pair = simulate(somieski(), 60.0, 0.1, {"gear.yaw": np.array([YAW, 2.0 * YAW])})
    first, second = pair.signal("tire.side_force")
    assert np.allclose(first, history.signal("tire.side_force"), rtol=1e-9, atol=1e-9)
    assert np.allclose(second, 2.0 * first, rtol=1e-6, atol=1e-6 * np.max(np.abs(first)))
    # Saturated tire: the side force never exceeds C_Falpha * delta.
    from pathlib import Path

    from lgdyn.io import load_config

    model = load_config(Path(__file__).resolve().parents[1] / "examples"
                        / "somieski_nlg_nonlinear.toml").model.with_values(
        {"gear.torsional_damping": 0.0})
    history = simulate(model, 60.0, 1.0, {"gear.yaw": math.radians(1.0)})
    limit = 180000.0 * math.radians(5.0)
    assert np.max(np.abs(history.signal("tire.side_force"))) <= limit * (1 + 1e-12)
    assert np.max(np.abs(history.signal("tire.side_force"))) > 0.99 * limit


def test_runway_profile_forces_the_gear_at_v_over_wavelength() -> None:
    # A lateral unevenness of wavelength 3 m run over at 30 m/s forces at 10 Hz,
    # away from the 50 Hz shimmy mode; the damped gear settles into a forced
    # oscillation at that frequency whose amplitude is linear in the unevenness.
    wavelength, speed = 3.0, 30.0
    distance = np.linspace(0.0, 60.0, 6001)
    amplitudes = []
    for depth in (1e-3, 2e-3):
        profile = (distance, depth * np.sin(2 * np.pi * distance / wavelength))
        history = simulate(somieski(), speed, 1.5, {}, runway_profile=profile)
        assert history.status == "ok"
        late = history.times > 0.5
        times, values = extrema(history.signal("gear.yaw")[late], history.times[late])
        assert 1.0 / (2 * np.mean(np.diff(times))) == pytest.approx(speed / wavelength, rel=1e-3)
        amplitudes.append(np.mean(np.abs(values)))
    assert amplitudes[1] / amplitudes[0] == pytest.approx(2.0, rel=1e-6)
    with pytest.raises(ParameterError, match="runway_profile"):
        simulate(somieski(), speed, 1.0, {}, runway_profile=(distance[::-1], distance))


def test_results_come_from_the_dense_solution_not_the_output_grid() -> None:
    # Issue 8: on the nonlinear Somieski gear at 80 m/s, 4001 samples over 100 s
    # aliased the 53.69 Hz oscillation to 13.78 Hz.  Extrema now come from the
    # solver's dense solution: every summary is identical for 51 and 100001 samples
    # (here over 20 s, 2.5 samples per period against 93), and the frequency is the
    # linearised gear's 53.69 Hz to 0.1 % (the 3 deg start runs 0.07 % slower).
    from lgdyn.io import load_config

    model = load_config("examples/somieski_nlg_nonlinear.toml").model
    coarse = simulate(model, 80.0, 20.0, {"gear.yaw": YAW}, samples=51).to_dict()
    fine = simulate(model, 80.0, 20.0, {"gear.yaw": YAW}, samples=100_001).to_dict()
    for key in ("frequency_hz", "peak_amplitudes", "steady_amplitude",
                "quasi_stable_amplitude", "status"):
        assert coarse[key] == fine[key]
    assert coarse["frequency_hz"] == pytest.approx(53.6899, rel=1e-3)
    assert len(coarse["peak_amplitudes"]["gear.yaw"]) > 2000  # 2 per period, 20 s


def test_dense_peaks_of_a_linear_gear_match_the_closed_form() -> None:
    # x = Re(c exp(s t)) on the least damped mode: successive extrema one half
    # period apart shrink by exp(Re(s) pi / Im(s)); a run from that mode's shape.
    model = somieski()
    a = model.linearise(60.0).matrix
    values, vectors = np.linalg.eig(a)
    mode = int(np.argmax(values.imag))
    x0 = (vectors[:, mode] / vectors[0, mode]).real * YAW
    history = simulate(model, 60.0, 0.5, dict(zip(model.state_names, x0, strict=True)),
                       samples=11)
    times, peaks = history.turning_points("gear.yaw")[0]
    assert np.allclose(np.diff(times), math.pi / values[mode].imag, rtol=1e-6)
    ratios = np.abs(peaks[1:] / peaks[:-1])
    assert np.allclose(ratios, math.exp(values[mode].real * math.pi / values[mode].imag),
                       rtol=1e-6)


def test_a_run_the_solver_cannot_finish_is_refused_or_failed_with_its_reason() -> None:
    # --t-end 1e9: the explicit stability bound alone needs ~1e11 steps.
    with pytest.raises(ParameterError, match=r"t_end.*steps of the explicit solver"):
        simulate(somieski(), 80.0, 1e9, {"gear.yaw": YAW})
    # A torsional stiffness of 1e12 N m/rad (a 1e6 rad/s mode) over 100 s: refused too.
    with pytest.raises(ParameterError, match="max_steps"):
        simulate(somieski().with_values({"gear.torsional_stiffness": 1e12}), 80.0, 100.0,
                 {"gear.yaw": YAW})
    # A budget used up at run time: failed, with the time and the way out.
    history = simulate(somieski(), 80.0, 1.0, {"gear.yaw": YAW}, max_steps=500)
    assert history.status == "failed" and history.reason == "step budget used up"
    assert 0.0 < float(history.stop_time) < 1.0
    data = history.to_dict()
    assert data["status"] == "failed" and "step budget of 500" in data["message"]
    assert data["frequency_hz"] is None and data["steady_amplitude"]["gear.yaw"] is None


def test_a_diverged_run_says_when_and_reports_no_stale_numbers() -> None:
    # Issue 8: the barrier at k = 1e6 (a 50 km crest) diverged, yet the JSON showed
    # the static 30 kN as the vertical force's maximum and lift_off false.
    from lgdyn.io import load_config
    from lgdyn.simulation import Barrier

    model = load_config("examples/dual_wheel_barrier.toml").model
    history = simulate(model, 20.0, 0.5, {}, barrier=Barrier(height_coefficient=1e6))
    data = history.to_dict()
    assert data["status"] == "diverged"
    assert 0.0 < data["stop_time"] < 0.5 and "diverged at t =" in data["message"]
    assert "vertical_force" not in data and data["lift_off"] is None
    assert data["frequency_hz"] is None


def test_time_history_plot_marks_a_run_that_did_not_finish(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from lgdyn.plotting import time_history_plot

    history = simulate(somieski(torsional_damping=0.0), 60.0, 5.0, {"gear.yaw": YAW},
                       growth_limit=100.0)
    ax = time_history_plot(history, case_label="Somieski, undamped")
    title = ax.get_title()
    assert "DIVERGED at t =" in title and "Somieski, undamped" in title
    stop = float(history.stop_time)
    assert any(np.allclose(line.get_xdata(), stop) for line in ax.get_lines()
               if len(line.get_xdata()) == 2)  # the vertical line where it stopped
    ax.figure.savefig(tmp_path / "diverged.png")
