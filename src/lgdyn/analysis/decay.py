"""Seed 001's decay criterion in the time domain (seed 001, section 3).

A gear passes at a speed when, after an initial excitation, the amplitude
``n`` periods later has fallen to a fraction ``r`` of the initial one
(``n = 3``, ``r = 1/4`` in seed 001).  Amplitudes are the absolute values of
the successive extrema of the watched state, half a period apart, so the
amplitude ``n`` periods on is extremum ``2n`` counted from the first.  The
initial amplitude is the first extremum of the response, "the initial
amplitude caused by the initial excitation" (seed 001, section 3): for a
release from an initial yaw, the first turning point after release, by when
the fast non-oscillatory roots have largely died out.  On a linear gear the
criterion then matches the eigen criterion with the damping ratio of
:func:`lgdyn.core.modal.decay_criterion_damping_ratio` (measured within
0.3 % on Somieski's gear, ``tests/test_decay.py``).

The critical coefficient of a damper is found per speed by bisection on
batched simulations: all speeds advance together, one batch per step.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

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
from lgdyn.simulation import TimeHistory, simulate
from lgdyn.system import GearModel

FAILED = "failed"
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
    signals = history.signal(state).reshape(-1, history.times.size)
    for status, amplitudes, signal in zip(history.status.reshape(-1),
                                          history.peak_amplitudes(state), signals,
                                          strict=True):
        if status == "diverged":
            ratios.append(np.inf)
        elif status != "ok" or amplitudes.size == 0:
            ratios.append(np.nan)
        elif amplitudes.size > last:
            ratios.append(np.mean(amplitudes[[2 * k for k in periods]]) / amplitudes[0])
        elif np.abs(signal[-1]) < 1e-3 * amplitudes[0]:
            ratios.append(0.0)  # it stopped oscillating and decayed: it passes
        else:
            ratios.append(np.nan)
    return np.array(ratios).reshape(history.status.shape)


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
) -> CriticalDamping:
    """Critical coefficient by seed 001's decay criterion in the time domain.

    Parameters
    ----------
    model, parameter, speeds
        As for :func:`lgdyn.analysis.critical_damping`.
    initial
        Initial excitation by state name; default ``gear.yaw`` = 3 deg, seed
        001's standard initial amplitude.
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
    watched = (periods,) if criterion == "decay" else QUASI_STABLE_PERIODS
    target = decay_criterion_damping_ratio(periods, amplitude_ratio)
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    if speeds.ndim != 1 or not np.all(np.isfinite(speeds) & (speeds > 0)):
        raise ParameterError("speeds", "need one or more finite speeds > 0 [m/s]")
    excitation = dict(initial) if initial is not None else {"gear.yaw": np.deg2rad(3.0)}
    duration = t_end if t_end is not None else _window(model, speeds, max(watched))
    samples = output_samples(model, speeds, duration)

    def ratio(values: FloatArray) -> FloatArray:
        trial = model.with_values({parameter: values})
        history = simulate(trial, speeds, duration, excitation, samples=samples, rtol=rtol,
                           atol=atol)
        return amplitude_ratios(history, state, watched)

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
    (``inf`` diverged, ``NaN`` failed or inconclusive).  Each speed passes at 0, or its upper
    bound grows fourfold from ``max(1, 1e-9 upper_limit)`` until it passes,
    then ``bisection_steps`` halvings narrow ``[lo, hi]``.

    Returns
    -------
    lo, hi, passing, unreachable, failed
        Final brackets [SI] and, per speed, whether 0 already passes, whether
        no coefficient up to ``upper_limit`` does, and whether a run failed.
    """
    zero = ratio(np.zeros(count))
    lo = np.zeros(count)
    hi = np.full(count, max(1.0, 1e-9 * upper_limit))
    passing = zero <= amplitude_ratio
    failed = np.isnan(zero)
    open_ = ~passing & ~failed
    total = bisection_steps + 40
    done = 0
    while np.any(open_) and done < 40:
        trial_ratio = ratio(np.where(open_, hi, 0.0))
        # An inconclusive run here (NaN: too few extrema, still deflected) does not
        # pass; the search goes on to larger coefficients.
        met = open_ & (trial_ratio <= amplitude_ratio)
        open_ &= ~met
        hi = np.where(open_, hi * 4.0, hi)
        open_ &= hi <= upper_limit
        done += 1
        if progress is not None:
            progress(done, total)
    unreachable = ~passing & ~failed & (hi > upper_limit)
    active = ~passing & ~unreachable & ~failed
    for step in range(bisection_steps):
        mid = 0.5 * (lo + hi)
        trial_ratio = ratio(np.where(active, mid, hi))
        meets = trial_ratio <= amplitude_ratio
        failed |= active & np.isnan(trial_ratio)
        hi = np.where(active & meets, mid, hi)
        lo = np.where(active & ~meets, mid, lo)
        if progress is not None:
            progress(total - bisection_steps + step + 1, total)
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


def output_samples(model: GearModel, speeds: FloatArray, duration: float) -> int:
    """Output points for 400 a period of the fastest oscillatory mode, at least 4001."""
    return max(4001, int(400 * duration * float(_frequencies(model, speeds).max())))
