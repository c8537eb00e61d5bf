"""``solve``: the Python entry point of the solver package, and its ``Solution``."""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numba
import numpy as np

from lgdyn.core.solvers import driver, signatures
from lgdyn.core.solvers.signatures import (
    ACTION_NAMES,
    CONTROLLER_NAMES,
    EITHER,
    FALLING,
    INTEGRAL,
    METHOD_NAMES,
    PREDICTIVE,
    RADAU5,
    REASON_NAMES,
    RISING,
    STATUS_NAMES,
)
from lgdyn.core.types import FloatArray


@dataclass(frozen=True)
class Events:
    """Event functions ``g(t, x; p)`` (an ``EVENT_SIGNATURE`` cfunc writing ``count`` values).

    ``directions`` per event: ``RISING`` (+1), ``FALLING`` (-1) or ``EITHER`` (0);
    ``actions`` per event: ``LOCATE``, ``SWITCH``, ``RESET`` or ``TERMINATE``;
    ``reset`` a ``RESET_SIGNATURE`` cfunc, needed where an action is ``RESET``.
    """

    function: Any
    directions: Sequence[int]
    actions: Sequence[int]
    reset: Any = None

    @property
    def count(self) -> int:
        """Number of event functions."""
        return len(self.actions)


@dataclass(frozen=True)
class SampledData:
    """A sampled-data block: ``update`` (``UPDATE_SIGNATURE``) acts at ``t = k * period``, k >= 0.

    ``period`` [s] is one value or one per trajectory.  Discrete states live in
    ``x`` with zero derivative between samples.
    """

    update: Any
    period: FloatArray | float


@dataclass(frozen=True)
class TimeEvents:
    """Discontinuities at known times: ``function`` (``TIME_EVENT_SIGNATURE``) writes ``count``
    times [s] from a run's parameters, once at ``t = 0``.

    Steps end on the left of each time (the float below it) and the run
    restarts on its right (the float above), the state carried across by the
    slopes on either side; a declared event whose value changes sign across
    it occurs there.  Times outside ``(0, t_end)``, or NaN, are ignored.
    """

    function: Any
    count: int


@dataclass(frozen=True)
class Watch:
    """Signals whose extrema are found on the dense solution.

    ``states``: indices of watched states; ``outputs``: an ``OUTPUT_SIGNATURE``
    cfunc writing ``output_count`` further signals; ``capacity``: extrema kept
    per signal at first (more are kept by running again); ``stop_after``: end
    a run (``stopped``) once the first watched signal has this many extrema
    (0: never).
    """

    states: Sequence[int] = ()
    outputs: Any = None
    output_count: int = 0
    capacity: int = 256
    stop_after: int = 0

    @property
    def count(self) -> int:
        """Number of watched signals."""
        return len(self.states) + (self.output_count if self.outputs is not None else 0)


@dataclass(frozen=True)
class Solution:
    """What :func:`solve` returns, per trajectory ``b`` of a batch of ``B``.

    ``states`` ``(B, T, N)`` at the output times, NaN after a run ended;
    ``status`` codes (``STATUS_NAMES``) and ``reason`` codes (``REASON_NAMES``);
    ``stop_time`` [s], where the run ended; ``info`` the integer statistics
    (:mod:`.driver`'s ``INFO_*`` entries); ``extrema_times`` and
    ``extrema_values`` ``(B, M, X)`` with ``extrema_counts`` ``(B, M)`` valid
    entries; ``event_times``, ``event_indices`` ``(B, E)`` with
    ``event_counts`` ``(B,)``; ``trace`` ``(B, S, driver.TRACE_COLUMNS)`` the first
    ``S = trace_steps`` trial steps of each run (NaN rows beyond its last).
    """

    times: FloatArray = field(repr=False)
    states: FloatArray = field(repr=False)
    status: np.ndarray
    reason: np.ndarray
    stop_time: FloatArray
    info: np.ndarray = field(repr=False)
    extrema_times: FloatArray = field(repr=False)
    extrema_values: FloatArray = field(repr=False)
    extrema_counts: np.ndarray = field(repr=False)
    event_times: FloatArray = field(repr=False)
    event_indices: np.ndarray = field(repr=False)
    event_counts: np.ndarray = field(repr=False)
    trace: FloatArray = field(repr=False, default_factory=lambda: np.zeros((0, 0, 0)))

    @property
    def status_names(self) -> list[str]:
        """``"ok"``, ``"diverged"``, ``"failed"`` or ``"stopped"`` per run."""
        return [STATUS_NAMES[int(c)] for c in self.status]

    @property
    def reason_names(self) -> list[str]:
        """Why each run ended (``""`` for one that reached its end)."""
        return [REASON_NAMES[int(c)] for c in self.reason]

    @property
    def steps(self) -> np.ndarray:
        """Steps tried per run (accepted, rejected and cut back at events)."""
        return self.info[:, driver.INFO_STEPS]

    @property
    def events(self) -> np.ndarray:
        """Events located per run."""
        return self.info[:, driver.INFO_EVENTS]

    def extrema(self, run: int, signal: int) -> tuple[FloatArray, FloatArray]:
        """Times [s] and values of the extrema of one watched signal of one run."""
        count = int(self.extrema_counts[run, signal])
        return (self.extrema_times[run, signal, :count].copy(),
                self.extrema_values[run, signal, :count].copy())


def _codes(values: Sequence[int] | np.ndarray, allowed: tuple[int, ...], what: str) -> np.ndarray:
    codes = np.asarray(values, dtype=np.int64).reshape(-1)
    if not np.all(np.isin(codes, allowed)):
        raise ValueError(f"{what} must be among {allowed}")
    return codes


def solve(
    rhs: Any,
    initial: FloatArray,
    params: FloatArray,
    times: FloatArray,
    *,
    method: str = "dopri5",
    controller: str | None = None,
    jacobian: Any = None,
    rtol: float = 1e-8,
    atol: float = 1e-12,
    max_steps: int = 2_000_000,
    divergence_norm: FloatArray | float = np.inf,
    events: Events | None = None,
    sampled: SampledData | None = None,
    watch: Watch | None = None,
    time_events: TimeEvents | None = None,
    breakpoints: Sequence[float] | FloatArray = (),
    event_capacity: int = 256,
    subsamples: int = 8,
    threads: int | None = None,
    trace_steps: int = 0,
) -> Solution:
    """Integrate a batch of trajectories of ``x' = rhs(t, x; p)`` from ``t = 0``.

    Parameters
    ----------
    rhs
        Right-hand side cfunc (``RHS_SIGNATURE``).
    initial, params
        ``(B, N)`` initial states and ``(B, P)`` parameter vectors.
    times
        Output times [s], increasing, from 0; the last is the end.
    method
        ``"dopri5"`` (explicit, non-stiff) or ``"radau5"`` (implicit, stiff).
    controller
        ``"integral"``, ``"pi"`` or ``"predictive"``; default integral for
        DOPRI5 and predictive for Radau IIA.
    jacobian
        Jacobian cfunc (``JACOBIAN_SIGNATURE``) for Radau IIA; without one it
        differences ``rhs``.
    rtol, atol, max_steps
        Tolerances and the step budget per run.
    divergence_norm
        State norm beyond which a run ends ``diverged`` (one, or one per run).
    events, sampled, watch, time_events
        See :class:`Events`, :class:`SampledData`, :class:`Watch` and :class:`TimeEvents`.
    breakpoints
        Further times [s] of discontinuities, the same for every run, treated as
        the time events are.
    event_capacity
        Event times kept per run (all are counted).
    subsamples
        Points per step at which watched signals are sampled for turning points.
    threads
        Threads that share the batch (the compiled loop runs without the GIL);
        default numba's thread count (``NUMBA_NUM_THREADS``), at most one per run.
    trace_steps
        Trial steps recorded per run (``Solution.trace``; 0: none), for diagnosing
        what sets the step size.
    """
    no_function = signatures.no_function  # made on first use (no_reset only where needed)
    # Writable copies: numba types a read-only array apart, and would compile the whole
    # driver a second time for callers that pass one (simulate's states and parameters).
    x0 = np.array(initial, dtype=float, order="C")
    p = np.array(params, dtype=float, order="C")
    t = np.array(times, dtype=float, order="C")
    if x0.ndim != 2 or p.ndim != 2 or p.shape[0] != x0.shape[0] or x0.shape[1] == 0:
        raise ValueError("initial must be (B, N) and params (B, P)")
    if t.ndim != 1 or t.size == 0 or t[0] < 0.0 or np.any(np.diff(t) <= 0.0):
        raise ValueError("times must be increasing and start at or after 0")
    if method not in METHOD_NAMES:
        raise ValueError(f"method must be one of {', '.join(METHOD_NAMES)}")
    method_code = METHOD_NAMES.index(method)
    if controller is None:
        controller_code = PREDICTIVE if method_code == RADAU5 else INTEGRAL
    elif controller in CONTROLLER_NAMES:
        controller_code = CONTROLLER_NAMES.index(controller)
    else:
        raise ValueError(f"controller must be one of {', '.join(CONTROLLER_NAMES)}")
    if not (0.0 < rtol < 1.0 and atol > 0.0 and max_steps >= 1 and subsamples >= 2):
        raise ValueError("need 0 < rtol < 1, atol > 0, max_steps >= 1 and subsamples >= 2")
    count = x0.shape[0]
    if threads is not None and threads < 1:
        raise ValueError("threads must be >= 1")
    if events is not None and events.count:
        function = events.function
        actions = _codes(events.actions, tuple(range(len(ACTION_NAMES))), "actions")
        directions = _codes(events.directions, (EITHER, RISING, FALLING), "directions")
        if directions.size != actions.size:
            raise ValueError("give one direction and one action per event")
        reset = signatures.no_reset if events.reset is None else events.reset
        if events.reset is None and np.any(actions == ACTION_NAMES.index("reset")):
            raise ValueError("a reset event needs a reset function")
    else:
        function, actions, directions, reset = no_function, np.zeros(0, np.int64), \
            np.zeros(0, np.int64), signatures.no_reset
    if sampled is not None:
        update = sampled.update
        periods = np.broadcast_to(np.asarray(sampled.period, dtype=float), (count,)).copy()
        if not np.all(np.isfinite(periods) & (periods > 0.0)):
            raise ValueError("sample periods must be finite and > 0")
    else:
        update, periods = no_function, np.zeros(count)
    marks = np.array(breakpoints, dtype=float, order="C").reshape(-1)
    if not np.all(np.isfinite(marks)):
        raise ValueError("breakpoints must be finite")
    if time_events is not None and int(time_events.count) > 0:
        time_function, time_count = time_events.function, int(time_events.count)
    else:
        time_function, time_count = no_function, 0
    watch = watch or Watch()
    states = np.asarray(watch.states, dtype=np.int64).reshape(-1)
    if np.any((states < 0) | (states >= x0.shape[1])):
        raise ValueError("watched states must be state indices")
    outputs = watch.outputs if watch.outputs is not None else no_function
    output_count = int(watch.output_count) if watch.outputs is not None else 0
    signals = states.size + output_count
    limits = np.broadcast_to(np.asarray(divergence_norm, dtype=float), (count,)).copy()
    capacity = max(int(watch.capacity), 1)
    events_kept = max(int(event_capacity), 1)
    arguments = (method_code, controller_code, rhs,
                 jacobian if jacobian is not None else no_function, jacobian is not None,
                 function, directions, actions, reset, update)
    timing = (time_function, time_count, marks)
    while True:
        out = np.empty((count, t.size, x0.shape[1]))
        extreme_t = np.full((count, max(signals, 1), capacity), np.nan)
        extreme_y = np.full((count, max(signals, 1), capacity), np.nan)
        extreme_n = np.zeros((count, max(signals, 1)), dtype=np.int64)
        event_t = np.full((count, events_kept), np.nan)
        event_i = np.full((count, events_kept), -1, dtype=np.int64)
        info = np.zeros((count, driver.INFO_SIZE), dtype=np.int64)
        finfo = np.zeros((count, driver.FINFO_SIZE))
        trace = np.full((count, max(int(trace_steps), 0), driver.TRACE_COLUMNS), np.nan)
        _run_on_threads(arguments, periods, timing, outputs, output_count, states, x0, p, t,
                        (float(rtol), float(atol), int(max_steps)), limits,
                        (int(watch.stop_after), int(subsamples)),
                        (out, extreme_t, extreme_y, extreme_n, event_t, event_i, info, finfo,
                         trace),
                        threads)
        needed = int(extreme_n.max(initial=0))
        if needed <= capacity:
            break
        capacity = needed  # deterministic: the same run again keeps every extremum
    return Solution(times=t, states=out, status=info[:, driver.INFO_STATUS].copy(),
                    reason=info[:, driver.INFO_REASON].copy(),
                    stop_time=finfo[:, driver.FINFO_STOP_TIME].copy(), info=info,
                    extrema_times=extreme_t[:, :signals], extrema_values=extreme_y[:, :signals],
                    extrema_counts=np.minimum(extreme_n[:, :signals], capacity),
                    event_times=event_t, event_indices=event_i,
                    event_counts=np.minimum(info[:, driver.INFO_EVENT_RECORDS], events_kept),
                    trace=trace)


def _run_on_threads(arguments: tuple[Any, ...], periods: FloatArray,
                    timing: tuple[Any, int, FloatArray], outputs: Any,
                    output_count: int, states: Any, x0: FloatArray, p: FloatArray,
                    t: FloatArray, tolerances: tuple[float, float, int], limits: FloatArray,
                    watching: tuple[int, int], results: tuple[Any, ...],
                    threads: int | None) -> None:
    """The compiled batch loop over slices of the batch, on ``threads`` threads.

    Slices along the batch axis are views, so each thread writes its runs' rows of
    the result arrays in place.  Slices are small (four per thread) so that runs
    of unequal length balance.
    """
    count = x0.shape[0]
    # one run needs one thread: numba's thread count is not asked for (the first ask
    # launches numba's threading layer: 3 ms of CPU and 11 ms wall under load)
    workers = 1 if count <= 1 else \
        min(count, threads if threads is not None else _default_threads())

    def run(start: int, stop: int) -> None:
        part = slice(start, stop)
        loop: Any = driver.run_batch
        loop(*arguments, periods[part], *timing, outputs, output_count, states, x0[part],
             p[part], t,
             *tolerances, limits[part], *watching, *(array[part] for array in results))

    if workers <= 1:
        run(0, count)
        return
    size = max(1, count // (4 * workers))
    bounds = [(start, min(start + size, count)) for start in range(0, count, size)]
    with ThreadPoolExecutor(max_workers=workers) as pool:
        for future in [pool.submit(run, start, stop) for start, stop in bounds]:
            future.result()


def _default_threads() -> int:
    """numba's thread count (``NUMBA_NUM_THREADS``, default the CPU count)."""
    return int(numba.get_num_threads())
