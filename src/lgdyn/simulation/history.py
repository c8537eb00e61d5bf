"""Time histories and their peaks."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray


def extrema(signal: FloatArray, times: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Times [s] and values of the local extrema of a sampled signal.

    Only turning points of the response count, not the starting sample (a
    release from an initial deflection): the first extremum is the first
    amplitude the excitation causes.  Each is refined by the parabola through
    it and its two neighbours.  NaN samples (after a stopped run) end the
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
        ``"ok"``, ``"diverged"`` or ``"failed"`` per run, shape ``batch``.
    speed
        Forward speed of each run [m/s], shape ``batch``.
    steps, events
        Integration steps tried and switching events located, per run (or ``None``).
    forces
        Tire side force [N] and aligning moment [N m] on the gear, ``(*batch, T, 2)``.
    vertical_forces
        With a barrier: the right and left tires' vertical forces [N],
        ``(*batch, T, 2)``; 0 while a tire is lifted off.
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

    def signal(self, state: str) -> FloatArray:
        """History of one state or force output, ``(*batch, T)``."""
        if self.forces is not None and state in self.FORCE_NAMES:
            return self.forces[..., self.FORCE_NAMES.index(state)]
        if self.vertical_forces is not None and state in self.VERTICAL_NAMES:
            return self.vertical_forces[..., self.VERTICAL_NAMES.index(state)]
        if state not in self.state_names:
            raise ParameterError(state, f"no such state; states: {', '.join(self.state_names)}")
        return self.states[..., self.state_names.index(state)]

    def peak_amplitudes(self, state: str) -> list[FloatArray]:
        """Absolute values of the successive extrema of ``state``, one array per run."""
        signals = self.signal(state).reshape(-1, self.times.size)
        return [np.abs(extrema(s, self.times)[1]) for s in signals]

    def to_dict(self, oscillating_state: str = "gear.yaw") -> dict[str, Any]:
        """JSON projection of a single run, every value in SI.

        ``steady_amplitude`` is the largest ``|x|`` over the final tenth of the
        run; ``quasi_stable_amplitude`` seed 001's stable amplitude, the mean
        of the 8th-10th amplitudes (one period apart) after the first extremum,
        ``null`` if the run shows fewer.
        """
        if self.status.size != 1:
            raise ValueError("to_dict describes one run; index the batch first")
        tail = self.times >= 0.9 * self.times[-1]
        names = self.state_names + (self.FORCE_NAMES if self.forces is not None else ())
        peaks = {name: self.peak_amplitudes(name)[0].tolist() for name in names}
        times, _ = extrema(self.signal(oscillating_state).reshape(-1), self.times)
        frequency = None
        if times.size >= 3:
            frequency = float(1.0 / (2.0 * np.mean(np.diff(times))))
        steady = {}
        for name in names:
            values = self.signal(name).reshape(-1)[tail]
            steady[name] = float(np.max(np.abs(values))) if np.all(np.isfinite(values)) else None
        stable = {}
        for name in names:
            amplitudes = self.peak_amplitudes(name)[0]
            stable[name] = (float(np.mean(amplitudes[[16, 18, 20]])) if amplitudes.size > 20
                            else None)
        out = {
            "status": str(self.status.reshape(-1)[0]),
            "speed": float(self.speed.reshape(-1)[0]),
            "frequency_hz": frequency,
            "peak_amplitudes": peaks,
            "steady_amplitude": steady,
            "quasi_stable_amplitude": stable,
        }
        if self.vertical_forces is not None:
            vertical = self.vertical_forces.reshape(self.times.size, 2)
            out["vertical_force"] = {
                name: {"max": float(np.nanmax(vertical[:, i])),
                       "min": float(np.nanmin(vertical[:, i]))}
                for i, name in enumerate(self.VERTICAL_NAMES)}
            out["lift_off"] = bool(np.nanmin(vertical) <= 0.0)
        return out

    def to_xarray(self) -> xr.Dataset:
        """Dataset over ``run``, ``time`` and ``state``."""
        runs = self.status.size
        variables: dict[str, Any] = {
            "state_value": (("run", "time", "state"),
                            self.states.reshape(runs, self.times.size, -1)),
            "status": ("run", self.status.reshape(-1).astype(str)),
            "speed": ("run", self.speed.reshape(-1), {"units": "m/s"}),
        }
        if self.forces is not None:
            forces = self.forces.reshape(runs, self.times.size, 2)
            variables["side_force"] = (("run", "time"), forces[..., 0], {"units": "N"})
            variables["aligning_moment"] = (("run", "time"), forces[..., 1], {"units": "N*m"})
        if self.vertical_forces is not None:
            vertical = self.vertical_forces.reshape(runs, self.times.size, 2)
            for i, name in enumerate(("vertical_force_right", "vertical_force_left")):
                variables[name] = (("run", "time"), vertical[..., i], {"units": "N"})
        return xr.Dataset(
            variables,
            coords={"time": ("time", self.times, {"units": "s"}),
                    "state": list(self.state_names), "run": np.arange(runs)},
            attrs={"note": "state units: m, rad, m/s, rad/s by state name (SI)"},
        )
