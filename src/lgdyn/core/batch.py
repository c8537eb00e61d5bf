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
    flat = [np.asarray(entry) for row in rows for entry in row]
    shape = np.broadcast_shapes(*(entry.shape for entry in flat))
    ncols = len(rows[0]) if rows else 0
    out = np.empty((*shape, len(rows), ncols), dtype=np.result_type(float, *flat))
    for i, row in enumerate(rows):
        if len(row) != ncols:
            raise ValueError("matrix rows must have equal length")
        for j, entry in enumerate(row):
            out[..., i, j] = entry
    return out


def vector(entries: Sequence[Value]) -> FloatArray:
    """Stack broadcasting entries into an array of shape ``(*batch, n)``."""
    return matrix([list(entries)])[..., 0, :]


def dtype_of(*values: object) -> np.dtype:
    """Float, or complex where any value is complex (complex-step derivatives)."""
    return np.result_type(float, *(np.asarray(v) for v in values))


def matmul(x: FloatArray, y: FloatArray) -> FloatArray:
    """Broadcasting ``x @ y`` for stacks of small matrices.

    ``numpy.matmul`` loops over the stack one tiny product at a time; for the
    inner sizes of gear models (a handful) a sum of broadcast outer products
    over the inner index is several times faster and gives the same result.
    """
    inner = x.shape[-1]
    if inner != y.shape[-2]:
        raise ValueError("matmul: inner dimensions differ")
    if inner == 0 or inner > 8:
        return np.matmul(x, y)
    out = x[..., :, 0, None] * y[..., None, 0, :]
    for k in range(1, inner):
        out = out + x[..., :, k, None] * y[..., None, k, :]
    return out
