"""Mathematics for block equations: one source, run two ways, differentiated exactly.

Every block of lgdyn writes its equations once, with the functions of this
module and NumPy's elementwise functions (``np.sin``, ``np.arctan``, ...).
The same Python function then runs

* **vectorised, in NumPy**: each argument is an array over a batch of
  operating points (a stability map, a sweep), or a complex array for the
  complex step; and
* **compiled, in numba**: on scalars, inside the time integrator.
  :mod:`lgdyn.core.ops_numba` registers the scalar implementations.

So block code is branch-free: a choice is :func:`select`, never ``if``.

Exact derivatives by the complex step
-------------------------------------
``f'(x) = Im f(x + i h) / h`` holds to rounding for ``h`` as small as
``1e-20`` (Squire & Trapp, SIAM Review 40, 1998; Martins, Sturdza & Alonso,
ACM TOMS 29, 2003), provided every operation is the analytic continuation
of its real counterpart.  ``abs``, ``sign``, ``min``, ``max`` and
comparisons are not; this module's versions decide on the real part and
carry the imaginary part through the chosen branch, as Martins et al.
prescribe, so a switch is differentiated on the side it is on.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = [
    "absolute",
    "arctan2",
    "clip",
    "copysign",
    "dot",
    "heaviside",
    "lookup",
    "matvec",
    "maximum",
    "minimum",
    "nonzero",
    "outer",
    "real",
    "select",
    "sign",
    "solve",
]


def real(x: Any) -> Any:
    """The real part [same unit]; on a real value, the value itself."""
    return np.real(x)


def select(condition: Any, if_true: Any, if_false: Any) -> Any:
    """``if_true`` where ``condition`` holds, else ``if_false`` (both are evaluated)."""
    return np.where(condition, if_true, if_false)


def absolute(x: Any) -> Any:
    """``|x|`` decided on the real part: ``-x`` where ``Re x < 0``, else ``x``."""
    return np.where(np.real(x) < 0.0, -x, x)


def sign(x: Any) -> Any:
    """``-1``, ``0`` or ``1`` by the sign of the real part (a step: zero derivative)."""
    return np.sign(np.real(x))


def copysign(magnitude: Any, sign_of: Any) -> Any:
    """``|magnitude|`` with the sign of ``Re sign_of`` (``+`` at zero)."""
    return np.where(np.real(sign_of) < 0.0, -absolute(magnitude), absolute(magnitude))


def maximum(a: Any, b: Any) -> Any:
    """The larger by real part, with its own imaginary part (``a`` on a tie)."""
    return np.where(np.real(a) >= np.real(b), a, b)


def minimum(a: Any, b: Any) -> Any:
    """The smaller by real part, with its own imaginary part (``a`` on a tie)."""
    return np.where(np.real(a) <= np.real(b), a, b)


def clip(x: Any, low: Any, high: Any) -> Any:
    """``x`` held within ``[low, high]``, decided on real parts."""
    return minimum(maximum(x, low), high)


def heaviside(x: Any) -> Any:
    """The unit step ``1(x)``: 1.0 where ``Re x > 0``, else 0.0."""
    return np.where(np.real(x) > 0.0, 1.0, 0.0)


def nonzero(x: Any) -> Any:
    """``x``, with 1.0 where ``Re x == 0``: a divisor for a branch that :func:`select`
    discards there, so that no division by zero is evaluated."""
    return np.where(np.real(x) == 0.0, 1.0, x)


def arctan2(y: Any, x: Any) -> Any:
    """Four-quadrant ``atan(y/x)`` [rad] that the complex step can differentiate.

    ``np.arctan2`` has no complex form.  On the half-plane ``Re x > 0`` this is
    ``atan(y/x)``; on the other side ``atan(y/x) +- pi`` (the sign of ``Re y``),
    and ``+-pi/2 - atan(x/y)`` near the imaginary axis, each analytic where it
    is used.
    """
    near_axis = np.abs(np.real(x)) < np.abs(np.real(y))
    safe_x = np.where(near_axis, 1.0, x)
    safe_y = np.where(near_axis, y, 1.0)
    half_turn = np.where(np.real(y) < 0.0, -np.pi, np.pi)
    off_axis = np.arctan(y / safe_x) + np.where(np.real(x) < 0.0, half_turn, 0.0)
    on_axis = 0.5 * half_turn - np.arctan(x / safe_y)
    return np.where(near_axis, on_axis, off_axis)


def matvec(matrix: Any, vector: Any) -> Any:
    """``matrix @ vector`` for a constant ``(m, n)`` matrix and a state vector.

    In NumPy the vector carries its components first, ``(n, *batch)``, and
    the result is ``(m, *batch)``.  A real matrix on a complex vector (the
    complex step) is two real products, half the work of one complex product,
    and the real one is skipped where the real part is zero (a linearisation
    at rest): the same values, to rounding.
    """
    if not isinstance(matrix, np.ndarray):  # a dual number's matrix (lgdyn.core.dual)
        return np.tensordot(matrix, vector, axes=(1, 0))
    m = matrix
    if np.iscomplexobj(m) or not np.iscomplexobj(vector):
        return np.tensordot(m, vector, axes=(1, 0))
    v = np.asarray(vector)
    imaginary = np.tensordot(m, v.imag, axes=(1, 0))
    out = np.zeros(imaginary.shape, dtype=np.result_type(m, v))
    out.imag = imaginary
    if np.any(v.real):
        out.real = np.tensordot(m, v.real, axes=(1, 0))
    return out


def lookup(table: Any, index: Any) -> Any:
    """``table[i]`` at the whole number ``i = floor(Re index)``, held within the table."""
    position = np.clip(np.floor(np.real(index)), 0, np.shape(table)[0] - 1).astype(np.int64)
    return np.asarray(table)[position]


def dot(vector: Any, state: Any) -> Any:
    """``vector . state`` for a constant ``(n,)`` vector and a state vector ``(n, *batch)``."""
    return np.tensordot(np.asarray(vector), state, axes=(0, 0))


def outer(vector: Any, value: Any) -> Any:
    """``vector * value`` for a constant ``(n,)`` vector and a scalar signal: ``(n, *batch)``."""
    return np.multiply.outer(np.asarray(vector), value)


def solve(matrix: Any, rhs: Any) -> Any:
    """Solve ``matrix @ x = rhs`` with components first: ``(n, n, *batch)``, ``(n, *batch)``."""
    m = np.moveaxis(np.asarray(matrix), (0, 1), (-2, -1))
    b = np.moveaxis(np.asarray(rhs), 0, -1)
    batch = np.broadcast_shapes(m.shape[:-2], b.shape[:-1])
    n = m.shape[-1]
    x = np.linalg.solve(np.broadcast_to(m, (*batch, n, n)),
                        np.broadcast_to(b, (*batch, n))[..., None])[..., 0]
    return np.moveaxis(x, -1, 0)
