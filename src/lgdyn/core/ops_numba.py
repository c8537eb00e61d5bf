"""Scalar numba implementations of :mod:`lgdyn.core.ops`, registered on import.

Importing this module lets compiled code call the functions of
:mod:`lgdyn.core.ops` on float and complex scalars (and ``matvec`` on 1-D
arrays).  Each implementation mirrors its NumPy version exactly: decisions on
the real part, the imaginary part carried through the chosen branch.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba.extending import overload

from lgdyn.core import numba_cache as _numba_cache  # noqa: F401  (before the decorations)
from lgdyn.core import ops
from lgdyn.core.kernel import activate
from lgdyn.core.lazy_jit import njit as lazy_njit


@overload(ops.real)
def _real(x):
    def impl(x):
        return x.real
    return impl


@overload(ops.select)
def _select(condition, if_true, if_false):
    def impl(condition, if_true, if_false):
        return if_true if condition else if_false
    return impl


@overload(ops.absolute)
def _absolute(x):
    def impl(x):
        return -x if x.real < 0.0 else x
    return impl


@overload(ops.sign)
def _sign(x):
    def impl(x):
        r = x.real
        return 1.0 if r > 0.0 else (-1.0 if r < 0.0 else 0.0)
    return impl


@overload(ops.copysign)
def _copysign(magnitude, sign_of):
    def impl(magnitude, sign_of):
        size = -magnitude if magnitude.real < 0.0 else magnitude
        return -size if sign_of.real < 0.0 else size
    return impl


@overload(ops.maximum)
def _maximum(a, b):
    def impl(a, b):
        return a if a.real >= b.real else b
    return impl


@overload(ops.minimum)
def _minimum(a, b):
    def impl(a, b):
        return a if a.real <= b.real else b
    return impl


@overload(ops.clip)
def _clip(x, low, high):
    def impl(x, low, high):
        value = x if x.real >= low.real else low
        return value if value.real <= high.real else high
    return impl


@overload(ops.heaviside)
def _heaviside(x):
    def impl(x):
        return 1.0 if x.real > 0.0 else 0.0
    return impl


@overload(ops.nonzero)
def _nonzero(x):
    def impl(x):
        return 1.0 if x.real == 0.0 else x
    return impl


@overload(ops.arctan2)
def _arctan2(y, x):
    def impl(y, x):
        half_turn = -math.pi if y.real < 0.0 else math.pi
        if abs(x.real) < abs(y.real):
            return 0.5 * half_turn - np.arctan(x / y)
        value = np.arctan(y / x)
        return value + half_turn if x.real < 0.0 else value
    return impl


@overload(ops.matvec)
def _matvec(matrix, vector):
    def impl(matrix, vector):
        rows, cols = matrix.shape
        out = np.zeros(rows, dtype=vector.dtype)
        for i in range(rows):
            total = out[i]
            for j in range(cols):
                total += matrix[i, j] * vector[j]
            out[i] = total
        return out
    return impl


@overload(ops.lookup)
def _lookup(table, index):
    def impl(table, index):
        position = int(math.floor(index.real))  # noqa: RUF046 (numba: floor of a float is a float)
        position = min(max(position, 0), table.shape[0] - 1)
        return table[position]
    return impl


@overload(ops.dot)
def _dot(vector, state):
    def impl(vector, state):
        total = 0.0 * state[0]
        for i in range(state.size):
            total += vector[i] * state[i]
        return total
    return impl


@overload(ops.outer)
def _outer(vector, value):
    def impl(vector, value):
        return vector * value
    return impl


@lazy_njit(cache=True)
def solve_small(matrix, rhs):
    """Solve ``matrix @ x = rhs`` in place by Gaussian elimination, partial pivoting on
    the real parts' moduli; returns ``x`` (overwrites ``rhs``).  For the mass matrices of
    gear structures (a handful of coordinates, positive definite)."""
    n = rhs.size
    for k in range(n):
        pivot = k
        for i in range(k + 1, n):
            if abs(matrix[i, k].real) > abs(matrix[pivot, k].real):
                pivot = i
        if pivot != k:
            for j in range(n):
                matrix[k, j], matrix[pivot, j] = matrix[pivot, j], matrix[k, j]
            rhs[k], rhs[pivot] = rhs[pivot], rhs[k]
        for i in range(k + 1, n):
            factor = matrix[i, k] / matrix[k, k]
            for j in range(k, n):
                matrix[i, j] -= factor * matrix[k, j]
            rhs[i] -= factor * rhs[k]
    for k in range(n - 1, -1, -1):
        total = rhs[k]
        for j in range(k + 1, n):
            total -= matrix[k, j] * rhs[j]
        rhs[k] = total / matrix[k, k]
    return rhs


def compiled(function):
    """``function``, written with :mod:`lgdyn.core.ops`, compiled for scalars (numpy error
    model: a division by zero in a branch that :func:`~lgdyn.core.ops.select` discards gives
    inf or nan, as in NumPy, instead of raising)."""
    return numba.njit(cache=True, error_model="numpy")(function)


def _register(function):
    """Let compiled code call a marked function: it is its own scalar implementation."""
    overload(function, jit_options={"error_model": "numpy"}, strict=False)(
        lambda *args: function)


activate(_register)
