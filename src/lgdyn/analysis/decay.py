"""Seed 001's decay criterion in the time domain (seed 001, section 3).

A gear passes at a speed when, after an initial excitation, the amplitude
``n`` periods later has fallen to a fraction ``r`` of the initial one
(``n = 3``, ``r = 1/4`` in seed 001).  Amplitudes are the absolute values of
the successive extrema of the watched state, half a period apart, so the
amplitude ``n`` periods on is extremum ``2n`` counted from the first; they
are the turning points of the solver's dense solution
(:meth:`lgdyn.simulation.TimeHistory.turning_points`), not of output samples.

The initial amplitude is "the initial amplitude caused by the initial
excitation" (seed 001, section 3): the first peak of the torsion angle
after the excitation.  By default (``amplitude="first_peak"``) the search
therefore finds, for every speed and trial coefficient, the excitation that
produces the requested first peak, and applies the 3-period,
quarter-amplitude rule to that peak.  The excitation is scaled (secant
iterations on ``log(peak)`` against ``log(scale)``, to ``1e-6`` of the
peak): a release, a kick (an initial yaw rate, an idealised
impact), a given initial state, or seed 001's barrier, whose height is
scaled; by default a release from the torsion angle.  Against a squared
damper a release cannot produce every first peak (its first peak saturates
as the release grows: at 40 m/s on Somieski's gear with 64 N m s^2/rad^2 no
release gives 2 deg), a kick can; a speed where the excitation cannot
produce the peak is reported ``failed``, never given a number.
``amplitude="release_angle"`` keeps the older variant, a release from the
given angle whatever first peak it produces (with a squared damper a 3 deg
release gives first peaks of only 1.9, 0.7 and 0.3 deg at 10, 45 and
80 m/s).  On a linear gear both variants are the same, and the criterion
matches the eigen criterion with the damping ratio of
:func:`lgdyn.core.modal.decay_criterion_damping_ratio` (within 0.3 % on
Somieski's gear, ``tests/test_decay.py``).

The critical coefficient of a damper is found per speed by bisection on
batched simulations: all speeds advance together, one batch per step.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace

import numpy as np

from lgdyn.analysis.critical_damping import (
    FOUND,
    NOT_NEEDED,
    UNREACHABLE,
    CriticalDamping,
    CriticalPoint,
)
from lgdyn.analysis.eigen import eigen_analysis
from lgdyn.components.parameters import Bound
from lgdyn.core.errors import ParameterError
from lgdyn.core.modal import decay_criterion_damping_ratio
from lgdyn.core.types import FloatArray, Value
from lgdyn.simulation import Barrier, TimeHistory, simulate
from lgdyn.system import GearModel

FAILED = "failed"
#: How the initial amplitude is defined: the first peak the excitation produces
#: (seed 001), or the release angle itself (the older variant).
AMPLITUDE_DEFINITIONS = ("first_peak", "release_angle")
#: Relative accuracy of the first peak found, and the iterations allowed.
FIRST_PEAK_TOLERANCE = 1e-6
FIRST_PEAK_ITERATIONS = 30
#: The bracket search stops growing a coefficient that changed the measured ratio by
#: less than this, relatively, over this many fourfold steps running (x 16 at least).
STALL_CHANGE, STALL_STEPS = 0.01, 2
SATURATED_SLOPE = 0.02
#: Excitations made when no initial state is given (:func:`default_excitation`).
EXCITATIONS = ("release", "kick")
#: What a time-domain criterion's ratio function returns where the excitation
#: cannot produce the requested first peak (ratios are otherwise >= 0).
NO_EXCITATION = -1.0
DEFAULT_AMPLITUDE = float(np.deg2rad(3.0))
#: Seed 001's "stable amplitude": the mean of the 8th, 9th and 10th amplitudes
#: (one period apart) after the initial one.
QUASI_STABLE_PERIODS = (8, 9, 10)
CRITERIA = ("decay", "quasi_stable")


def decay_ratios(history: TimeHistory, state: str, periods: int) -> FloatArray:
    """Amplitude ``periods`` periods after the first extremum over the first, per run.

    ``inf`` marks a diverged run; ``NaN`` a failed run, or one too short to
    show ``2 * periods`` further extrema while still oscillating above the
    first amplitude's one-thousandth.
    """
    return amplitude_ratios(history, state, (periods,))


def quasi_stable_ratios(history: TimeHistory, state: str) -> FloatArray:
    """Seed 001's stable amplitude (mean of the 8th-10th) over the initial one, per run."""
    return amplitude_ratios(history, state, QUASI_STABLE_PERIODS)


def amplitude_ratios(history: TimeHistory, state: str, periods: tuple[int, ...]) -> FloatArray:
    """Mean amplitude at the given periods after the first extremum, over the first."""
    ratios = []
    last = 2 * max(periods)
    finals = history.signal(state).reshape(-1, history.times.size)[:, -1]
    for status, amplitudes, final in zip(history.status.reshape(-1),
                                         history.peak_amplitudes(state), finals, strict=True):
        if status == "diverged":
            ratios.append(np.inf)
        elif status != "ok" or amplitudes.size == 0:
            ratios.append(np.nan)
        elif amplitudes.size > last:
            ratios.append(np.mean(amplitudes[[2 * k for k in periods]]) / amplitudes[0])
        elif np.abs(final) < 1e-3 * amplitudes[0]:
            ratios.append(0.0)  # it stopped oscillating and decayed: it passes
        else:
            ratios.append(np.nan)
    return np.array(ratios).reshape(history.status.shape)


def first_peak_scales(
    first_peaks: Callable[[FloatArray], FloatArray],
    target: float,
    count: int,
    *,
    tolerance: float = FIRST_PEAK_TOLERANCE,
    iterations: int = FIRST_PEAK_ITERATIONS,
) -> FloatArray:
    """Scale factors of an excitation whose first peak is ``target``, per run.

    ``first_peaks(scales)`` gives the first peak (absolute value) each run
    shows with its excitation scaled by ``scales`` (NaN: none).  Starting
    from 1 and the proportional guess, secant steps on ``log(peak)`` against
    ``log(scale)`` (proportional steps where the secant is not increasing)
    converge to ``|peak / target - 1| <= tolerance``.  NaN where they do not,
    or where the peak has stopped growing with the excitation below the
    target (``d log(peak) / d log(scale) < 0.02``; a release against a
    squared damper: the excitation cannot produce that peak).
    """
    scales = np.ones(count)
    peaks = first_peaks(scales)
    old_scales, old_peaks = scales.copy(), peaks.copy()
    done = np.abs(peaks / target - 1.0) <= tolerance
    hopeless = ~np.isfinite(peaks)
    for _ in range(iterations):
        if np.all(done | hopeless):
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = (np.log(peaks) - np.log(old_peaks)) / (np.log(scales) - np.log(old_scales))
        hopeless |= ~done & np.isfinite(slope) & (slope < SATURATED_SLOPE) & (peaks < target)
        usable = np.isfinite(slope) & (slope > SATURATED_SLOPE)
        step = np.log(target / peaks) / np.where(usable, slope, 1.0)
        step = np.clip(step, -3.0, 3.0)  # at most a factor 20 at a time
        new = np.where(done | hopeless, scales, scales * np.exp(step))
        old_scales, old_peaks = scales, peaks
        scales = new
        peaks = np.where(done | hopeless, old_peaks, first_peaks(scales))
        hopeless |= ~np.isfinite(peaks)
        done |= ~hopeless & (np.abs(peaks / target - 1.0) <= tolerance)
    return np.where(done, scales, np.nan)


def critical_damping_decay(
    model: GearModel,
    parameter: str,
    speeds: FloatArray,
    *,
    initial: Mapping[str, Value] | None = None,
    state: str = "gear.yaw",
    periods: int = 3,
    amplitude_ratio: float = 0.25,
    t_end: float | None = None,
    criterion: str = "decay",
    bisection_steps: int = 12,
    upper_limit: float = 1.0e9,
    rtol: float = 1e-8,
    atol: float = 1e-12,
    progress: Callable[[int, int], None] | None = None,
    amplitude: str = "first_peak",
    initial_amplitude: float | None = None,
    barrier: Barrier | None = None,
    excitation: str = "release",
) -> CriticalDamping:
    """Critical coefficient by seed 001's decay criterion in the time domain.

    Parameters
    ----------
    model, parameter, speeds
        As for :func:`lgdyn.analysis.critical_damping`.
    initial
        The excitation, an initial state by state name; with
        ``amplitude="first_peak"`` it is scaled as a whole.  Default: the
        ``excitation`` of :func:`default_excitation` of the initial amplitude.
    state
        The state whose amplitude is judged.
    periods, amplitude_ratio
        The criterion: amplitude after ``periods`` periods over the initial.
    t_end
        Duration of each run [s]; default ``2 n + 4`` periods of the slowest
        oscillatory mode of the linearised gear over the speeds, with ``n``
        the last period the criterion looks at.
    criterion
        ``"decay"``: the amplitude ``periods`` periods on; ``"quasi_stable"``:
        seed 001's stable amplitude, the mean of the 8th-10th; either must
        not exceed ``amplitude_ratio`` times the initial amplitude.
    bisection_steps
        Halvings of the bracket per speed; 12 bound the error by
        ``upper bracket / 4096``, below 0.1 % of the value.
    upper_limit
        Largest coefficient tried [SI].
    rtol, atol
        Integrator tolerances.
    progress
        Optional callback ``progress(done, total)`` over the bisection steps.
    amplitude
        ``"first_peak"`` (seed 001): the initial amplitude is the first peak
        of ``state`` after the excitation, and the excitation is scaled per
        speed and trial so that the first peak is ``initial_amplitude``;
        ``"release_angle"``: the release state is used as given.
    initial_amplitude
        The requested first peak [rad]; default ``initial[state]``, else 3 deg.
    barrier
        Excite by seed 001's barrier from rest instead of a release (a
        dual-wheel gear); its height is scaled to give the first peak.
    excitation
        Without ``initial`` or ``barrier``: ``"release"`` (from ``state``) or
        ``"kick"`` (an initial rate of ``state``), see :func:`default_excitation`.

    Returns
    -------
    CriticalDamping
        With ``method = "decay"``; ``target_damping_ratio`` holds the linear
        equivalent of the criterion for comparison.
    """
    if model.spec(parameter).bound is not Bound.NONNEGATIVE:
        raise ParameterError(parameter, "the decay criterion searches a non-negative coefficient")
    if not (isinstance(periods, int) and periods >= 1):
        raise ParameterError("periods", f"must be a whole number >= 1 (got {periods!r})")
    if criterion not in CRITERIA:
        raise ParameterError("criterion", f"must be one of {', '.join(CRITERIA)}")
    if amplitude not in AMPLITUDE_DEFINITIONS:
        raise ParameterError("amplitude", f"must be one of {', '.join(AMPLITUDE_DEFINITIONS)}")
    if barrier is not None and amplitude != "first_peak":
        raise ParameterError("amplitude", "a barrier excitation has no release angle: use "
                             "amplitude='first_peak'")
    if barrier is not None and initial:
        raise ParameterError("initial", "give a release state or a barrier, not both")
    watched = (periods,) if criterion == "decay" else QUASI_STABLE_PERIODS
    target = decay_criterion_damping_ratio(periods, amplitude_ratio)
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    if speeds.ndim != 1 or not np.all(np.isfinite(speeds) & (speeds > 0)):
        raise ParameterError("speeds", "need one or more finite speeds > 0 [m/s]")
    release: dict[str, Value] = dict(initial) if initial else {}
    peak = initial_amplitude if initial_amplitude is not None else float(
        np.abs(release.get(state, DEFAULT_AMPLITUDE)))
    if not (np.isfinite(peak) and peak > 0.0):
        raise ParameterError("initial_amplitude", f"must be an angle > 0 (got {peak!r})")
    if barrier is None and not release:
        release = dict(default_excitation(model, speeds, state, peak, excitation))
    duration = t_end if t_end is not None else _window(model, speeds, max(watched))
    excite = Excitation(release=release, barrier=barrier)

    def ratio(values: FloatArray) -> FloatArray:
        trial = model.with_values({parameter: values})

        def run(scales: FloatArray, stop: int) -> TimeHistory:
            return simulate(trial, speeds, duration, excite.release_state(scales),
                            barrier=excite.barrier_of(scales), samples=2, rtol=rtol,
                            atol=atol, watch=(state,), forces=False, stop_after_extrema=stop)

        scales = np.ones(speeds.size)
        if amplitude == "first_peak":
            scales = first_peak_scales(lambda s: first_peaks(run(s, 1), state), peak,
                                       speeds.size)
        ratios = amplitude_ratios(run(np.where(np.isfinite(scales), scales, 1.0), 0), state,
                                  watched)
        return np.where(np.isfinite(scales), ratios, NO_EXCITATION)

    lo, hi, passing, unreachable, failed = bisect_critical(
        ratio, speeds.size, amplitude_ratio, bisection_steps=bisection_steps,
        upper_limit=upper_limit, progress=progress)
    points = []
    for i, speed in enumerate(speeds):
        if failed[i]:
            points.append(CriticalPoint(speed=float(speed), critical_value=None, status=FAILED))
        elif passing[i]:
            points.append(CriticalPoint(speed=float(speed), critical_value=0.0,
                                        status=NOT_NEEDED))
        elif unreachable[i]:
            points.append(CriticalPoint(speed=float(speed), critical_value=None,
                                        status=UNREACHABLE))
        else:
            points.append(CriticalPoint(speed=float(speed),
                                        critical_value=float(0.5 * (lo[i] + hi[i])),
                                        status=FOUND))
    return CriticalDamping(parameter=parameter, unit=model.spec(parameter).unit,
                           target_damping_ratio=target, upper_limit=float(upper_limit),
                           points=tuple(points),
                           method="decay" if criterion == "decay" else "quasi_stable")


def default_excitation(model: GearModel, speeds: FloatArray, state: str, peak: float,
                       kind: str = "release") -> dict[str, FloatArray]:
    """The excitation when no initial state is given, per speed.

    ``"release"``: a release from ``state = peak``.  ``"kick"``: an initial
    rate of ``state`` (``<state>_rate``) from rest, ``peak`` times the
    least-damped oscillatory mode's angular frequency at each speed (the first
    peak of that mode alone), an idealised impact; unlike a release it can
    produce any first peak against a squared damper, but on a linear gear
    its first peak carries more of the fast real roots (the decay criterion
    then differs from the eigen criterion by up to 3 % on Somieski's gear,
    against 0.3 % after a release).
    """
    if kind not in EXCITATIONS:
        raise ParameterError("excitation", f"must be one of {', '.join(EXCITATIONS)}")
    rate = f"{state}_rate"
    if kind == "release":
        return {state: np.full(speeds.size, peak)}
    if rate not in model.state_names:
        raise ParameterError("excitation", f"a kick needs the rate state {rate!r}")
    omega = []
    for speed in speeds:
        modes = [m for m in eigen_analysis(model, float(speed)).modes if m.frequency_hz > 0.0]
        least = min(modes, key=lambda m: m.damping_ratio) if modes else None
        omega.append(2.0 * np.pi * least.frequency_hz if least is not None else 1.0)
    return {rate: peak * np.array(omega)}


@dataclass(frozen=True)
class Excitation:
    """A release state or seed 001's barrier, scaled per run."""

    release: Mapping[str, Value]
    barrier: Barrier | None = None

    def release_state(self, scales: FloatArray) -> dict[str, FloatArray]:
        """The release state with each run's scale."""
        return {name: np.asarray(value, dtype=float) * scales
                for name, value in self.release.items()}

    def barrier_of(self, scales: FloatArray) -> Barrier | None:
        """The barrier with each run's height coefficient scaled."""
        if self.barrier is None:
            return None
        return replace(self.barrier,
                       height_coefficient=self.barrier.height_coefficient * scales)


def first_peaks(history: TimeHistory, state: str) -> FloatArray:
    """``|first extremum|`` of ``state`` per run; NaN where a run shows none or failed."""
    out = []
    for status, amplitudes in zip(history.status.reshape(-1), history.peak_amplitudes(state),
                                  strict=True):
        usable = status in ("ok", "stopped", "diverged") and amplitudes.size
        out.append(float(amplitudes[0]) if usable else np.nan)
    return np.array(out).reshape(history.status.shape)


def bisect_critical(
    ratio: Callable[[FloatArray], FloatArray],
    count: int,
    amplitude_ratio: float,
    *,
    bisection_steps: int = 12,
    upper_limit: float = 1.0e9,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[FloatArray, FloatArray, np.ndarray, np.ndarray, np.ndarray]:
    """The bracket search shared by every time-domain criterion.

    ``ratio(values)`` gives, for one coefficient per speed, the measured ratio
    (``inf`` diverged, ``NaN`` failed or inconclusive, :data:`NO_EXCITATION`
    where the excitation cannot produce the requested first peak: failed).
    Each speed passes at 0, or its upper bound grows fourfold from
    ``max(1, 1e-9 upper_limit)`` until it passes (or can no longer be
    excited, or no longer changes the ratio: under :data:`STALL_CHANGE` over
    :data:`STALL_STEPS` increases running, or gives inconclusive runs that many
    times after a conclusive ratio above the criterion: then the speed is
    unreachable within the coefficients its runs can judge), then
    ``bisection_steps`` halvings narrow ``[lo, hi]``; a speed whose bracket top
    never passed, only could not be excited, is failed.

    Returns
    -------
    lo, hi, passing, unreachable, failed
        Final brackets [SI] and, per speed, whether 0 already passes, whether
        no coefficient up to ``upper_limit`` does, and whether a run failed.
    """
    zero = ratio(np.zeros(count))
    lo = np.zeros(count)
    hi = np.full(count, max(1.0, 1e-9 * upper_limit))
    failed = np.isnan(zero) | (zero == NO_EXCITATION)
    passing = ~failed & (zero <= amplitude_ratio)
    open_ = ~passing & ~failed
    verified = np.zeros(count, dtype=bool)  # hi passed (not merely unexcitable)
    total = bisection_steps + 40
    done = 0
    previous = np.where(open_, zero, np.nan)
    stalls = np.zeros(count, dtype=int)
    unclear = np.zeros(count, dtype=int)
    insensitive = np.zeros(count, dtype=bool)
    while np.any(open_) and done < 40:
        trial_ratio = ratio(np.where(open_, hi, 0.0))
        # A coefficient that no longer moves the ratio (under STALL_CHANGE over
        # STALL_STEPS fourfold increases running) cannot bring it to the criterion
        # (a clearance's limit cycle that the damper does not reach): unreachable,
        # found here instead of by runs at ever stiffer coefficients.
        with np.errstate(invalid="ignore", divide="ignore"):
            change = np.abs(trial_ratio / previous - 1.0)
        stalls = np.where(open_ & np.isfinite(change) & (change < STALL_CHANGE), stalls + 1, 0)
        # Runs that stay inconclusive as the coefficient grows (a creep with too few
        # extrema to judge) will not become conclusive at stiffer ones.  After a
        # conclusive ratio above the criterion, no coefficient up to there passed:
        # unreachable within the range the runs can judge; with none, failed.
        unclear = np.where(open_ & np.isnan(trial_ratio), unclear + 1, 0)
        gave_up = open_ & (unclear >= STALL_STEPS)
        insensitive |= gave_up & np.isfinite(previous)
        failed |= gave_up & ~np.isfinite(previous)
        open_ &= ~gave_up
        previous = np.where(open_ & np.isfinite(trial_ratio), trial_ratio, previous)
        # An inconclusive run here (NaN: too few extrema, still deflected) does not
        # pass; the search goes on to larger coefficients, :data:`STALL_STEPS` times.
        # Where the excitation cannot produce the first peak the growth stops: the
        # bisection below looks for the criterion within the coefficients it can
        # still judge.
        capped = open_ & (trial_ratio == NO_EXCITATION)
        met = open_ & ~capped & (trial_ratio <= amplitude_ratio)
        verified |= met
        lo = np.where(open_ & ~met & ~capped, hi, lo)
        open_ &= ~met & ~capped
        stalled = open_ & (stalls >= STALL_STEPS)
        insensitive |= stalled
        open_ &= ~stalled
        hi = np.where(open_, hi * 4.0, hi)
        open_ &= hi <= upper_limit
        done += 1
        if progress is not None:
            progress(done, total)
    unreachable = ~passing & ~failed & ((hi > upper_limit) | insensitive)
    active = ~passing & ~unreachable & ~failed
    for step in range(bisection_steps if active.any() else 0):
        mid = 0.5 * (lo + hi)
        trial_ratio = ratio(np.where(active, mid, 0.0))  # the others' runs are not read
        unexcitable = trial_ratio == NO_EXCITATION
        meets = (trial_ratio <= amplitude_ratio) & ~unexcitable
        failed |= active & np.isnan(trial_ratio)
        hi = np.where(active & (meets | unexcitable), mid, hi)
        verified = np.where(active & meets, True, np.where(active & unexcitable, False,
                                                            verified))
        lo = np.where(active & ~meets & ~unexcitable, mid, lo)
        if progress is not None:
            progress(total - bisection_steps + step + 1, total)
    failed |= active & ~verified  # the bracket's top never passed: undecidable there
    return lo, hi, passing, unreachable, failed


def _frequencies(model: GearModel, speeds: FloatArray) -> FloatArray:
    values = []
    for speed in (float(speeds.min()), float(speeds.max())):
        modes = [m for m in eigen_analysis(model, speed).modes if m.frequency_hz > 0.0]
        values += [m.frequency_hz for m in modes]
    return np.array(values or [1.0])


def _window(model: GearModel, speeds: FloatArray, periods: int) -> float:
    """Duration that holds ``2 periods + 4`` periods of the slowest oscillatory mode."""
    return float((2 * periods + 4) / _frequencies(model, speeds).min())
