"""Helpers to build stacks of small matrices from broadcasting parameters."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from lgdyn.core.types import FloatArray, Value


def batch_shape(*values: Value | FloatArray) -> tuple[int, ...]:
    """Common broadcast shape of scalar or array parameters."""
    return np.broadcast_shapes(*(np.shape(v) for v in values))


def matrix(rows: Sequence[Sequence[Value]]) -> FloatArray:
    """Stack broadcasting entries into an array of shape ``(*batch, rows, cols)``."""
    flat = [np.asarray(entry, dtype=float) for row in rows for entry in row]
    shape = np.broadcast_shapes(*(entry.shape for entry in flat))
    ncols = len(rows[0]) if rows else 0
    out = np.empty((*shape, len(rows), ncols))
    for i, row in enumerate(rows):
        if len(row) != ncols:
            raise ValueError("matrix rows must have equal length")
        for j, entry in enumerate(row):
            out[..., i, j] = entry
    return out


def vector(entries: Sequence[Value]) -> FloatArray:
    """Stack broadcasting entries into an array of shape ``(*batch, n)``."""
    return matrix([list(entries)])[..., 0, :]


def zeros(shape: tuple[int, ...], rows: int, cols: int) -> FloatArray:
    """A stack of zero matrices of shape ``(*shape, rows, cols)``."""
    return np.zeros((*shape, rows, cols))
