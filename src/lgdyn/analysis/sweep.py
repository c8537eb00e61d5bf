"""A swept parameter: a path and its values."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.system import GearModel
from lgdyn.system.assembly import SPEED_PATHS


@dataclass(frozen=True)
class Sweep:
    """Values [SI] of one parameter path (``gear.NAME``, ``tire.NAME`` or ``speed``)."""

    path: str
    values: FloatArray = field(repr=False)

    def __post_init__(self) -> None:
        values = np.asarray(self.values, dtype=float)
        if values.ndim != 1 or values.size < 2:
            raise ParameterError(self.path, "a sweep needs at least two values")
        if not np.all(np.isfinite(values)):
            raise ParameterError(self.path, "sweep values must be finite")
        object.__setattr__(self, "values", values)

    @classmethod
    def linspace(cls, path: str, start: float, stop: float, num: int) -> Sweep:
        """``num`` evenly spaced values from ``start`` to ``stop``, ``start < stop``."""
        if not (np.isfinite(start) and np.isfinite(stop) and start < stop):
            raise ParameterError(path, f"need START < STOP (got {start:g} to {stop:g})")
        if num < 2:
            raise ParameterError(path, f"need at least 2 points (got {num})")
        return cls(path, np.linspace(start, stop, num))

    @property
    def is_speed(self) -> bool:
        """Whether this sweep is over the forward speed."""
        return self.path in SPEED_PATHS

    def unit(self, model: GearModel) -> str:
        """SI unit of the swept parameter."""
        return model.spec(self.path).unit
