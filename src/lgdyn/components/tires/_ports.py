"""Small builders shared by the tire port models."""

from __future__ import annotations

import numpy as np

from lgdyn.core.types import FloatArray, Value


def slip_source(speed: Value, shape: tuple[int, ...]) -> FloatArray:
    """Row ``(0, -1, V, 0)`` over the port inputs: ``V psi - dy_c/dt`` [m/s].

    It is the lateral velocity, relative to the ground and across the wheel
    plane, with which the wheel plane sweeps past a point fixed to the ground
    at the contact centre: the source of every tire's lateral deflection.
    """
    row = np.zeros((*shape, 4), dtype=np.result_type(float, np.asarray(speed)))
    row[..., 1] = -1.0
    row[..., 2] = speed
    return row


def empty(shape: tuple[int, ...], rows: int, cols: int, dtype: object = float) -> FloatArray:
    """A stack of ``rows x cols`` zero matrices (either may be 0)."""
    return np.zeros((*shape, rows, cols), dtype=dtype)  # type: ignore[call-overload]
