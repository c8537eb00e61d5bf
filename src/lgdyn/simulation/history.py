"""Time histories, their turning points and how each run ended."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray

if TYPE_CHECKING:
    import xarray as xr


def extrema(signal: FloatArray, times: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Times [s] and values of the local extrema of a *sampled* signal.

    For signals that lgdyn did not integrate itself (a baseline's output);
    :meth:`TimeHistory.turning_points` gives those of a simulation from the
    solver's dense solution instead.  Only turning points count, not the
    starting sample; each is refined by the parabola through it and its two
    neighbours, so the result depends on the sampling.  NaN samples end the
    search.
    """
    x = np.asarray(signal, dtype=float)
    t = np.asarray(times, dtype=float)
    finite = np.isfinite(x)
    if not finite.all():
        stop = int(np.argmin(finite))
        x, t = x[:stop], t[:stop]
    if x.size < 3:
        return np.empty(0), np.empty(0)
    dx = np.diff(x)
    turns = np.flatnonzero(np.sign(dx[1:]) * np.sign(dx[:-1]) < 0) + 1
    peak_t, peak_x = [], []
    for i in turns:
        y0, y1, y2 = x[i - 1], x[i], x[i + 1]
        denominator = y0 - 2.0 * y1 + y2
        shift = 0.5 * (y0 - y2) / denominator if denominator != 0.0 else 0.0
        shift = float(np.clip(shift, -1.0, 1.0))
        step = t[i + 1] - t[i]
        peak_t.append(t[i] + shift * step)
        peak_x.append(y1 - 0.25 * (y0 - y2) * shift)
    return np.array(peak_t), np.array(peak_x)


@dataclass(frozen=True)
class TimeHistory:
    """Result of :func:`lgdyn.simulation.simulate`.

    Attributes
    ----------
    times
        Output times [s], ``(T,)``.
    states
        States [SI], ``(*batch, T, N)``; NaN after a run stopped.
    state_names
        Names of the N states.
    status
        ``"ok"``, ``"diverged"``, ``"failed"`` or ``"stopped"`` per run, shape ``batch``.
    speed
        Forward speed of each run [m/s], shape ``batch``.
    steps, events
        Integration steps tried and events located, per run (or ``None``).
    forces
        Tire side force [N] and aligning moment [N m] on the gear, ``(*batch, T, 2)``.
    vertical_forces
        With a barrier: the right and left tires' vertical forces [N],
        ``(*batch, T, 2)``; 0 while a tire is lifted off.
    stop_time
        Time [s] at which each run ended (``t_end`` for a run that finished).
    reason
        Why a run ended early (``""`` where it finished), shape ``batch``.
    message
        One line per run that did not finish: what happened, when, and what to do.
    extrema_names
        The watched signals, whose turning points the solver located on its
        dense solution (independent of the output times).
    extrema_times, extrema_values
        ``(*batch, M, X)``, NaN beyond ``extrema_counts`` ``(*batch, M)``.
    boundary_values
        Watched signals at ``0``, ``0.9 t_end`` and ``t_end``, ``(*batch, M, 3)``
        (NaN where a run had stopped).
    atol
        The integrator's absolute tolerance [SI]: state amplitudes below about
        100 times it are not resolved.
    event_names
        The blocks' declared events (``block.event``,
        :class:`~lgdyn.components.block.Event`).
    event_times, event_indices
        ``(*batch, E)``: when each run met a declared event [s] and which (an index
        into ``event_names``), in order; NaN and -1 beyond the events it met.
    statistics
        The solver's work per run, each of shape ``batch``: ``accepted`` and
        ``rejected`` steps, right-hand-side evaluations (``rhs``), ``jacobians``,
        LU ``factorisations`` (Radau IIA; each a real and a complex one) and
        ``events`` located (:data:`STATISTICS`).
    solve_seconds
        Wall time [s] of the compiled integration of the whole batch (the solver's
        loop alone: no operating point, compilation or output evaluation).
    """

    #: Names of the two force outputs, by their index in ``forces``.
    FORCE_NAMES = ("tire.side_force", "tire.aligning_moment")
    #: Names of the vertical forces, by their index in ``vertical_forces``.
    VERTICAL_NAMES = ("tire_right.vertical_force", "tire_left.vertical_force")

    times: FloatArray = field(repr=False)
    states: FloatArray = field(repr=False)
    state_names: tuple[str, ...]
    status: np.ndarray = field(repr=False)
    speed: FloatArray = field(repr=False)
    steps: np.ndarray | None = field(default=None, repr=False)
    events: np.ndarray | None = field(default=None, repr=False)
    forces: FloatArray | None = field(default=None, repr=False)
    vertical_forces: FloatArray | None = field(default=None, repr=False)
    stop_time: FloatArray | None = field(default=None, repr=False)
    reason: np.ndarray | None = field(default=None, repr=False)
    message: np.ndarray | None = field(default=None, repr=False)
    extrema_names: tuple[str, ...] = ()
    extrema_times: FloatArray | None = field(default=None, repr=False)
    extrema_values: FloatArray | None = field(default=None, repr=False)
    extrema_counts: np.ndarray | None = field(default=None, repr=False)
    boundary_values: FloatArray | None = field(default=None, repr=False)
    atol: float = 0.0
    event_names: tuple[str, ...] = ()
    event_times: FloatArray | None = field(default=None, repr=False)
    event_indices: np.ndarray | None = field(default=None, repr=False)
    statistics: dict[str, np.ndarray] | None = field(default=None, repr=False)
    solve_seconds: float | None = field(default=None, repr=False)

    def occurred(self) -> list[list[tuple[str, float]]]:
        """The declared events each run met, ``(name, time [s])`` in order, one list per run."""
        if self.event_times is None or self.event_indices is None:
            return [[] for _ in range(self.status.size)]
        width = self.event_times.shape[-1]
        times = self.event_times.reshape(-1, width)
        indices = self.event_indices.reshape(-1, width)
        return [[(self.event_names[int(i)], float(t)) for t, i in zip(row_t, row_i, strict=True)
                 if i >= 0] for row_t, row_i in zip(times, indices, strict=True)]

    def signal(self, state: str) -> FloatArray:
        """History of one state or force output on the output times, ``(*batch, T)``."""
        if self.forces is not None and state in self.FORCE_NAMES:
            return self.forces[..., self.FORCE_NAMES.index(state)]
        if self.vertical_forces is not None and state in self.VERTICAL_NAMES:
            return self.vertical_forces[..., self.VERTICAL_NAMES.index(state)]
        if state not in self.state_names:
            raise ParameterError(state, f"no such state; states: {', '.join(self.state_names)}")
        return self.states[..., self.state_names.index(state)]

    def _watched(self, name: str) -> int:
        if name not in self.extrema_names:
            raise ParameterError(name, "its extrema were not located in this simulation; "
                                 f"watched: {', '.join(self.extrema_names) or 'none'} "
                                 "(simulate(..., watch=...))")
        return self.extrema_names.index(name)

    def turning_points(self, name: str) -> list[tuple[FloatArray, FloatArray]]:
        """Times [s] and values of the extrema of a watched signal, one pair per run.

        From the solver's dense solution: turning points of the response, not
        the starting point, up to where the run ended.  A history made
        without a solver (``extrema_names`` empty) falls back to the sampled
        :func:`extrema`.
        """
        if not self.extrema_names:
            signals = self.signal(name).reshape(-1, self.times.size)
            return [extrema(s, self.times) for s in signals]
        m = self._watched(name)
        assert self.extrema_times is not None and self.extrema_values is not None
        assert self.extrema_counts is not None
        size = self.extrema_times.shape[-1]
        times = self.extrema_times.reshape(-1, len(self.extrema_names), size)[:, m]
        values = self.extrema_values.reshape(-1, len(self.extrema_names), size)[:, m]
        counts = self.extrema_counts.reshape(-1, len(self.extrema_names))[:, m]
        return [(t[:c].copy(), v[:c].copy()) for t, v, c in zip(times, values, counts,
                                                                 strict=True)]

    def peak_amplitudes(self, state: str) -> list[FloatArray]:
        """Absolute values of the successive extrema of ``state``, one array per run."""
        return [np.abs(v) for _, v in self.turning_points(state)]

    def value_range(self, name: str) -> tuple[FloatArray, FloatArray]:
        """Smallest and largest value of a watched signal over each run, shape ``batch``.

        From its turning points and its values at the start, ``0.9 t_end`` and
        the end, so between output times too; NaN for a run that did not finish.
        """
        m = self._watched(name)
        assert self.boundary_values is not None
        ends = self.boundary_values.reshape(-1, len(self.extrema_names), 3)[:, m]
        low, high = [], []
        for status, (_, values), edge in zip(self.status.reshape(-1),
                                             self.turning_points(name), ends, strict=True):
            everything = np.concatenate([values, edge])
            finished = status == "ok"
            low.append(float(np.min(everything)) if finished else np.nan)
            high.append(float(np.max(everything)) if finished else np.nan)
        shape = self.status.shape
        return np.array(low).reshape(shape), np.array(high).reshape(shape)

    def to_dict(self, oscillating_state: str = "gear.yaw") -> dict[str, Any]:
        """JSON projection of a single run, every value in SI.

        Extrema and frequencies come from the solver's dense solution, so no
        value depends on the output times.  ``frequency_hz`` is half the
        reciprocal of the mean spacing of the extrema of ``oscillating_state``
        that stand above 100 ``atol`` (below, the integrator does not resolve them);
        ``steady_amplitude`` the largest ``|x|`` over the final tenth of the
        run; ``quasi_stable_amplitude`` seed 001's stable amplitude, the mean of
        the 8th-10th amplitudes (one period apart) after the first extremum,
        ``null`` if the run shows fewer.  A run that did not finish reports its
        status, ``stop_time``, ``reason`` and ``message``, the extrema it
        passed, and ``null`` for every summary that needs the whole run.
        """
        if self.status.size != 1:
            raise ValueError("to_dict describes one run; index the batch first")
        status = str(self.status.reshape(-1)[0])
        finished = status == "ok"
        names = self.state_names + (self.FORCE_NAMES if self.forces is not None else ())
        names = tuple(n for n in names if not self.extrema_names or n in self.extrema_names)
        peaks = {name: self.peak_amplitudes(name)[0].tolist() for name in names}
        frequency = None
        if finished and (not self.extrema_names or oscillating_state in self.extrema_names):
            times, values = self.turning_points(oscillating_state)[0]
            resolved = np.abs(values) > 100.0 * self.atol
            times = times[: int(np.argmin(resolved)) if not resolved.all() else times.size]
            if times.size >= 3:
                frequency = float(1.0 / (2.0 * np.mean(np.diff(times))))
        steady: dict[str, float | None] = {}
        stable: dict[str, float | None] = {}
        for name in names:
            amplitudes = self.peak_amplitudes(name)[0]
            stable[name] = (float(np.mean(amplitudes[[16, 18, 20]]))
                            if finished and amplitudes.size > 20 else None)
            steady[name] = self._steady(name) if finished else None
        out: dict[str, Any] = {
            "status": status,
            "speed": float(self.speed.reshape(-1)[0]),
            "t_end": float(self.times[-1]),
            "stop_time": (float(self.stop_time.reshape(-1)[0]) if self.stop_time is not None
                          else None),
            "reason": str(self.reason.reshape(-1)[0]) if self.reason is not None else "",
            "message": str(self.message.reshape(-1)[0]) if self.message is not None else "",
            "frequency_hz": frequency,
            "peak_amplitudes": peaks,
            "steady_amplitude": steady,
            "quasi_stable_amplitude": stable,
        }
        if self.event_names:
            out["events"] = [{"name": name, "time": time} for name, time in self.occurred()[0]]
        if self.vertical_forces is not None:
            if finished:
                ranges = {name: tuple(float(v.reshape(-1)[0]) for v in self.value_range(name))
                          for name in self.VERTICAL_NAMES}
                out["vertical_force"] = {name: {"max": high, "min": low}
                                         for name, (low, high) in ranges.items()}
                out["lift_off"] = bool(min(low for low, _ in ranges.values()) <= 0.0)
            else:
                out["lift_off"] = None  # unknown: the run did not reach its end
        return out

    def _steady(self, name: str) -> float | None:
        if not self.extrema_names:
            tail = self.times >= 0.9 * self.times[-1]
            values = self.signal(name).reshape(-1)[tail]
            return float(np.max(np.abs(values))) if np.all(np.isfinite(values)) else None
        times, values = self.turning_points(name)[0]
        assert self.boundary_values is not None
        ends = self.boundary_values.reshape(-1, len(self.extrema_names), 3)[
            0, self._watched(name), 1:]
        tail = values[times >= 0.9 * self.times[-1]]
        return float(np.max(np.abs(np.concatenate([tail, ends]))))

    def to_xarray(self) -> xr.Dataset:
        """Dataset over ``run``, ``time`` and ``state``."""
        import xarray as xr  # here, not at import: a run without a file needs no xarray

        runs = self.status.size
        variables: dict[str, Any] = {
            "state_value": (("run", "time", "state"),
                            self.states.reshape(runs, self.times.size, -1)),
            "status": ("run", self.status.reshape(-1).astype(str)),
            "speed": ("run", self.speed.reshape(-1), {"units": "m/s"}),
        }
        if self.stop_time is not None:
            variables["stop_time"] = ("run", self.stop_time.reshape(-1),
                                      {"units": "s", "long_name": "time the run ended"})
        if self.message is not None:
            variables["message"] = ("run", self.message.reshape(-1).astype(str))
        if self.forces is not None:
            forces = self.forces.reshape(runs, self.times.size, 2)
            variables["side_force"] = (("run", "time"), forces[..., 0], {"units": "N"})
            variables["aligning_moment"] = (("run", "time"), forces[..., 1], {"units": "N*m"})
        if self.event_names and self.event_times is not None and self.event_indices is not None:
            width = self.event_times.shape[-1]
            variables["event_time"] = (("run", "event"), self.event_times.reshape(runs, width),
                                       {"units": "s", "long_name": "when the run met the event"})
            variables["event_index"] = (
                ("run", "event"), self.event_indices.reshape(runs, width),
                {"long_name": "which event (an index into event_names; -1: none)"})
        if self.vertical_forces is not None:
            vertical = self.vertical_forces.reshape(runs, self.times.size, 2)
            for i, name in enumerate(("vertical_force_right", "vertical_force_left")):
                variables[name] = (("run", "time"), vertical[..., i], {"units": "N"})
        return xr.Dataset(
            variables,
            coords={"time": ("time", self.times, {"units": "s"}),
                    "state": list(self.state_names), "run": np.arange(runs)},
            attrs={"note": "state units: m, rad, m/s, rad/s by state name (SI)",
                   **({"event_names": ", ".join(self.event_names)} if self.event_names
                      else {})},
        )
