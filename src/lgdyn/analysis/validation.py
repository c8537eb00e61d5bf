"""Checks at the entry of every analysis: argument types, and sweeps that fit in memory.

The analyses take a :class:`~lgdyn.system.GearModel` and SI floats.  A wrong
type (a string with a unit, a config instead of its model) is a
:class:`TypeError` that names the argument and says what to pass; a sweep
that cannot fit in memory is a :class:`~lgdyn.core.errors.ParameterError`
before any work, not a ``MemoryError`` after gigabytes.
"""

from __future__ import annotations

import numbers
import os
from typing import Any

import numpy as np

from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.system import GearModel

#: Bytes one solved point of an ``n``-state sweep holds at its peak, per ``n^2``:
#: the state matrix (8 bytes an entry), LAPACK's copy and workspace, and the
#: complex eigenvalues.  Measured: 246 bytes a point (27 per ``n^2``) for the
#: 3-state Somieski gear, from the peak resident memory of ``spectrum`` over
#: a million speeds; 32 leaves a margin.
BYTES_PER_POINT_PER_STATE2 = 32

#: The share of the machine's memory a sweep may plan to use.
MEMORY_SHARE = 0.5


def require_model(model: Any, name: str = "model") -> GearModel:
    """``model`` itself, if it is a :class:`GearModel`; else a :class:`TypeError`."""
    if isinstance(model, GearModel):
        return model
    hint = ""
    if hasattr(model, "model") and isinstance(model.model, GearModel):
        hint = "; pass its .model (a loaded configuration holds its GearModel there)"
    raise TypeError(f"{name}: expected a GearModel, got {type(model).__name__}{hint}")


def require_number(value: Any, name: str, unit: str) -> float:
    """``value`` as a float, if it is a real number; else a :class:`TypeError` that explains."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        return float(value)
    if isinstance(value, str):
        raise TypeError(
            f"{name}: expected a number in {unit}, got the text {value!r}; the Python API "
            f"takes SI numbers: convert with lgdyn.io.parse_quantity({value!r}, {unit!r}, "
            f"{name!r})")
    raise TypeError(f"{name}: expected a number in {unit}, got {type(value).__name__}")


def require_numbers(values: Any, name: str, unit: str) -> FloatArray:
    """``values`` as a 1-D float array, if they are real numbers; else a :class:`TypeError`."""
    if isinstance(values, str):
        require_number(values, name, unit)
    array = np.atleast_1d(np.asarray(values))
    if array.dtype.kind not in "iuf" or array.ndim != 1:
        raise TypeError(f"{name}: expected a sequence of numbers in {unit}, got "
                        f"{type(values).__name__} of {array.dtype} with shape {array.shape}")
    return array.astype(float)


def available_memory() -> int:
    """The machine's physical memory [bytes] (8 GiB where the system does not say)."""
    try:
        return int(os.sysconf("SC_PHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, OSError, ValueError):
        return 8 * 2**30


def require_memory(points: int, states: int, name: str) -> None:
    """Refuse a sweep of ``points`` solves of ``states`` states that cannot fit in memory."""
    needed = float(points) * states * states * BYTES_PER_POINT_PER_STATE2
    allowed = MEMORY_SHARE * available_memory()
    if needed > allowed:
        raise ParameterError(name, f"{points} points of a {states}-state model need about "
                                   f"{needed / 2**30:.3g} GiB, more than the "
                                   f"{allowed / 2**30:.3g} GiB (half this machine's memory) "
                                   "a sweep may use; use fewer points")
