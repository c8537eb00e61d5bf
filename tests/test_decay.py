"""Seed 001's decay criterion in the time domain against the eigen criterion."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lgdyn import critical_damping, eigen_analysis
from lgdyn.analysis.decay import (
    critical_damping_decay,
    decay_ratios,
    default_excitation,
    first_peak_scales,
    first_peaks,
)
from lgdyn.simulation import simulate
from tests.conftest import somieski

DAMPER = "gear.torsional_damping"


def test_decay_and_eigen_criteria_agree_within_one_percent_on_a_linear_gear() -> None:
    # Issue 4's acceptance test.  On a linear gear, the amplitude ratio three periods
    # on is exp(-6 pi zeta / sqrt(1 - zeta^2)) of the least-damped mode, so both
    # criteria meet at the same coefficient; bisection (12 halvings) resolves 0.1 %.
    speeds = np.array([10.0, 25.0, 40.0, 60.0, 80.0])
    model = somieski()
    decay = critical_damping_decay(model, DAMPER, speeds)
    eigen = critical_damping(model, DAMPER, speeds)
    assert decay.method == "decay"
    for d, e in zip(decay.points, eigen.points, strict=True):
        assert d.status == e.status == "found"
        assert d.critical_value == pytest.approx(e.critical_value, rel=0.01)


def test_decay_ratio_at_the_eigen_critical_value_is_a_quarter() -> None:
    model = somieski()
    point = critical_damping(model, DAMPER, np.array([50.0])).points[0]
    tuned = model.with_values({DAMPER: point.critical_value})
    history = simulate(tuned, 50.0, 0.3, {"gear.yaw": math.radians(3.0)})
    # The first extremum still carries a trace of the fast real root (-250 1/s here,
    # decayed to ~1 % by then): the ratio comes out 0.2516, within 1 % of 1/4.
    assert decay_ratios(history, "gear.yaw", 3) == pytest.approx(0.25, rel=1e-2)


def test_slow_speed_needs_no_damper_and_unstable_runs_fail_the_criterion() -> None:
    model = somieski()
    result = critical_damping_decay(model, DAMPER, np.array([4.0]))
    assert result.points[0].status == "not_needed"
    unstable = simulate(somieski(torsional_damping=0.0), 60.0, 3.0,
                        {"gear.yaw": math.radians(3.0)}, growth_limit=50.0)
    assert decay_ratios(unstable, "gear.yaw", 3) == np.inf


def test_quasi_stable_criterion_on_a_squared_damper() -> None:
    # Seed 001, section 3.2: with a squared damper the oscillation settles at an
    # amplitude set by the damper, and the decay criterion's answer depends on the
    # initial amplitude (Fig. 12): a larger start needs a smaller coefficient.
    from lgdyn.analysis.decay import quasi_stable_ratios

    model = somieski(torsional_damping=0.0)
    speeds = np.array([40.0])
    small = critical_damping_decay(model, "gear.squared_damping", speeds,
                                   initial_amplitude=math.radians(2.0))
    large = critical_damping_decay(model, "gear.squared_damping", speeds,
                                   initial_amplitude=math.radians(4.0))
    assert small.points[0].critical_value > 1.5 * large.points[0].critical_value
    quasi = critical_damping_decay(model, "gear.squared_damping", speeds,
                                   criterion="quasi_stable", amplitude="release_angle")
    assert quasi.method == "quasi_stable" and quasi.points[0].status == "found"
    tuned = model.with_values({"gear.squared_damping": quasi.points[0].critical_value})
    history = simulate(tuned, 40.0, 0.6, {"gear.yaw": math.radians(3.0)})
    assert quasi_stable_ratios(history, "gear.yaw", ) == pytest.approx(0.25, rel=0.02)
    assert history.to_dict()["quasi_stable_amplitude"]["gear.yaw"] > 0


def test_criterion_study_linear_damper_curves_coincide_clearance_spreads_them() -> None:
    # Seed 001, Fig. 11: with a linear damper and no clearance the critical coefficient
    # hardly depends on the initial amplitude (here exactly: the gear is linear);
    # Fig. 16: a clearance makes it depend on the amplitude.
    from lgdyn.analysis import criterion_study

    speeds = np.array([20.0, 50.0])
    amplitudes = [math.radians(3.0), math.radians(6.0)]
    study = criterion_study(somieski(), DAMPER, speeds, amplitudes,
                            clearances=[0.0, math.radians(0.2)])
    assert study.values.shape == (2, 2, 2)
    no_clearance = study.values[:, 0, :]
    assert no_clearance[0] == pytest.approx(no_clearance[1], rel=2e-3)
    with_clearance = study.values[:, 1, :]
    assert np.all(np.isfinite(with_clearance))
    assert np.all(with_clearance[0] > 1.05 * with_clearance[1])
    # A clearance of 0.5 deg leaves a limit cycle of ~0.6 deg that no damper behind it
    # can remove: from a 2 deg start the criterion is unreachable (reported, not NaN'd).
    # With the first peak as the initial amplitude, a damper large enough that no
    # release can make a 2 deg first peak leaves the criterion undecidable there:
    # failed, not a number.
    clear = somieski().with_values({"gear.clearance_angle": math.radians(0.5)})
    wide = critical_damping_decay(clear, DAMPER, np.array([50.0]),
                                  initial={"gear.yaw": math.radians(2.0)},
                                  amplitude="release_angle")
    assert wide.points[0].status == "unreachable"
    peaked = critical_damping_decay(clear, DAMPER, np.array([50.0]),
                                    initial_amplitude=math.radians(2.0))
    assert peaked.points[0].status in ("unreachable", "failed")
    assert peaked.points[0].critical_value is None
    ds = study.to_xarray()
    assert ds["critical_value"].dims == ("initial_amplitude", "clearance_angle", "speed")


def test_first_peak_scales_find_the_excitation_and_refuse_an_unreachable_peak() -> None:
    # A saturating response, peak = 2 tanh(s): the scale for 1 is atanh(1/2); no
    # scale gives 3.
    def peaks(scales: np.ndarray) -> np.ndarray:
        return 2.0 * np.tanh(scales)

    assert first_peak_scales(peaks, 1.0, 1)[0] == pytest.approx(math.atanh(0.5), rel=1e-5)
    assert np.isnan(first_peak_scales(peaks, 3.0, 1)[0])


def test_the_criterion_is_applied_to_the_requested_first_peak() -> None:
    # Seed 001's initial amplitude is the first peak after the excitation.  At the
    # critical squared damper the found release gives a first peak of 3 deg (to 1e-6),
    # and the amplitude three periods on is a quarter of it (to the bisection's
    # resolution, 12 halvings).
    model = somieski(torsional_damping=0.0)
    speeds = np.array([10.0, 45.0, 80.0])
    peak = math.radians(3.0)
    result = critical_damping_decay(model, "gear.squared_damping", speeds,
                                    initial_amplitude=peak)
    values = np.array([p.critical_value for p in result.points])
    assert all(p.status == "found" for p in result.points)
    tuned = model.with_values({"gear.squared_damping": values})
    shape = default_excitation(model, speeds, "gear.yaw", peak)
    window = 10.0 / min(m.frequency_hz for s in speeds
                        for m in eigen_analysis(model, float(s)).modes if m.frequency_hz > 0)

    def run(scales: np.ndarray, stop: int):  # type: ignore[no-untyped-def]
        return simulate(tuned, speeds, window, {k: v * scales for k, v in shape.items()},
                        samples=2, watch=("gear.yaw",), forces=False, stop_after_extrema=stop)

    scales = first_peak_scales(lambda s: first_peaks(run(s, 1), "gear.yaw"), peak, 3)
    history = run(scales, 0)
    assert np.allclose(first_peaks(history, "gear.yaw"), peak, rtol=1e-6)
    assert np.allclose(decay_ratios(history, "gear.yaw", 3), 0.25, rtol=2e-3)
    # The older variant, a release from 3 deg, gives smaller first peaks against
    # the squared damper, and so a different critical coefficient.
    release = critical_damping_decay(model, "gear.squared_damping", speeds,
                                     amplitude="release_angle",
                                     initial={"gear.yaw": peak})
    assert all(abs(r.critical_value / v - 1) > 0.05 for r, v in
               zip(release.points, values, strict=True))


def test_a_release_that_cannot_produce_the_first_peak_is_a_failure() -> None:
    # Against a squared damper a release's first peak saturates as the release grows
    # (at 40 m/s and 64 N m s^2/rad^2 none gives 2 deg): the criterion cannot be
    # judged there, and the search says so instead of giving a number.
    model = somieski(torsional_damping=0.0)
    result = critical_damping_decay(model, "gear.squared_damping", np.array([40.0]),
                                    initial={"gear.yaw": math.radians(2.0)},
                                    upper_limit=1e4)
    point = result.points[0]
    assert point.status == "failed" and point.critical_value is None
    kicked = critical_damping_decay(model, "gear.squared_damping", np.array([40.0]),
                                    initial_amplitude=math.radians(2.0), excitation="kick",
                                    upper_limit=1e4)
    assert kicked.points[0].status == "found"
