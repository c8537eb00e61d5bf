"""Dual numbers over NumPy arrays: exact first derivatives by forward-mode differentiation.

A :class:`Dual` carries a value ``a`` and a tangent ``b`` and stands for
``a + b eps`` with ``eps^2 = 0``; every NumPy operation on it applies the
chain rule, so ``f(x + eps)`` has the tangent ``f'(x)`` exactly (to
rounding), with no step (Griewank & Walther, *Evaluating Derivatives*, 2nd
ed., SIAM 2008, ch. 3).  Value and tangent may be complex.

lgdyn linearises by the complex step (:mod:`lgdyn.system.evaluation`); the
derivative of that Jacobian with respect to a parameter, ``dA/dtheta``, is a
mixed second derivative that a second complex step cannot give (the two
imaginary units would mix).  Evaluating the same complex-step linearisation
with the parameter as ``theta + eps`` gives ``A`` as the value and
``dA/dtheta`` as the tangent, both exact: that is the sensitivities' route.

Only what block equations and the evaluator use is implemented: arithmetic,
NumPy's elementwise functions, comparisons (on the value), ``where``,
``real``/``imag``, broadcasting and indexing, ``tensordot`` and
``multiply.outer``; anything else raises ``TypeError``, not a wrong number.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

_HANDLED_FUNCTIONS: dict[Any, Callable[..., Any]] = {}
#: NumPy, untyped: its ufuncs dispatch to :class:`Dual` through ``__array_ufunc__``.
_NP: Any = np


def _parts(x: Any) -> tuple[Any, Any]:
    """``(value, tangent)`` of a dual or a plain value (tangent zero)."""
    if isinstance(x, Dual):
        return x.value, x.tangent
    return x, 0.0


def _derivative_rules() -> dict[Any, Callable[[Any, Any], Any]]:
    """``f'(a) * b`` for the one-argument ufuncs, with ``a`` the value, ``b`` the tangent."""
    return {
        np.negative: lambda a, b: -b,
        np.positive: lambda a, b: b,
        np.sin: lambda a, b: np.cos(a) * b,
        np.cos: lambda a, b: -np.sin(a) * b,
        np.tan: lambda a, b: b / np.cos(a) ** 2,
        np.arctan: lambda a, b: b / (1.0 + a * a),
        np.arcsin: lambda a, b: b / np.sqrt(1.0 - a * a),
        np.arccos: lambda a, b: -b / np.sqrt(1.0 - a * a),
        np.sinh: lambda a, b: np.cosh(a) * b,
        np.cosh: lambda a, b: np.sinh(a) * b,
        np.tanh: lambda a, b: b / np.cosh(a) ** 2,
        np.exp: lambda a, b: np.exp(a) * b,
        np.log: lambda a, b: b / a,
        np.sqrt: lambda a, b: 0.5 * b / np.sqrt(a),
        np.square: lambda a, b: 2.0 * a * b,
        np.reciprocal: lambda a, b: -b / (a * a),
        np.conjugate: lambda a, b: np.conjugate(b),
    }


_UNARY = _derivative_rules()
#: Functions whose derivative is zero where they are defined (steps, floors).
_FLAT = {np.sign, np.floor, np.ceil, np.rint, np.trunc}
#: Functions of the values only, giving plain results (comparisons, tests).
_VALUE_ONLY = {np.less, np.less_equal, np.greater, np.greater_equal, np.equal, np.not_equal,
               np.isfinite, np.isnan, np.isinf, np.logical_and, np.logical_or, np.logical_not}


class Dual:
    """``value + tangent * eps`` with ``eps^2 = 0``, elementwise over arrays."""

    __array_priority__ = 1000

    def __init__(self, value: Any, tangent: Any) -> None:
        self.value = np.asarray(value)
        self.tangent = np.asarray(tangent)

    # -- array protocol ---------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, ...]:
        """The broadcast shape of value and tangent."""
        return np.broadcast_shapes(self.value.shape, self.tangent.shape)

    @property
    def ndim(self) -> int:
        """Number of axes."""
        return len(self.shape)

    @property
    def dtype(self) -> np.dtype:
        """The common type of value and tangent."""
        return np.result_type(self.value, self.tangent)

    @property
    def real(self) -> Dual:
        """The real parts of value and tangent."""
        return Dual(np.real(self.value), np.real(self.tangent))

    @property
    def imag(self) -> Dual:
        """The imaginary parts of value and tangent."""
        return Dual(np.imag(self.value), np.imag(self.tangent))

    def __getitem__(self, index: Any) -> Dual:
        value, tangent = np.broadcast_arrays(self.value, self.tangent)
        return Dual(value[index], tangent[index])

    def __len__(self) -> int:
        return self.shape[0]

    def __repr__(self) -> str:
        return f"Dual({self.value!r}, {self.tangent!r})"

    def __array_ufunc__(self, ufunc: Any, method: str, *inputs: Any, **kwargs: Any) -> Any:
        if kwargs.get("out") is not None:
            return NotImplemented
        if method == "outer" and ufunc is np.multiply:
            (a, da), (b, db) = (_parts(x) for x in inputs)
            return Dual(np.multiply.outer(a, b),
                        np.multiply.outer(da, b) + np.multiply.outer(a, db))
        if method != "__call__":
            return NotImplemented
        if ufunc in _VALUE_ONLY:
            return ufunc(*(_parts(x)[0] for x in inputs), **kwargs)
        if ufunc in _FLAT:
            value = ufunc(_parts(inputs[0])[0])
            return Dual(value, np.zeros_like(value))
        if ufunc in _UNARY:
            a, b = _parts(inputs[0])
            return Dual(ufunc(a), _UNARY[ufunc](a, b))
        (a, da), (b, db) = (_parts(x) for x in inputs)
        if ufunc is np.add:
            return Dual(a + b, da + db)
        if ufunc is np.subtract:
            return Dual(a - b, da - db)
        if ufunc is np.multiply:
            return Dual(a * b, da * b + a * db)
        if ufunc is np.true_divide:
            return Dual(a / b, (da * b - a * db) / (b * b))
        if ufunc is np.power:
            value = a**b
            # d(a^b) = b a^(b-1) da + a^b log(a) db; the second only where b varies.
            tangent = b * a ** (b - 1) * da
            if isinstance(inputs[1], Dual):
                tangent = tangent + value * np.log(a) * db
            return Dual(value, tangent)
        raise TypeError(f"lgdyn.core.dual: {ufunc.__name__} has no derivative rule")

    def __array_function__(self, func: Any, types: Any, args: Any, kwargs: Any) -> Any:
        if func not in _HANDLED_FUNCTIONS:
            raise TypeError(f"lgdyn.core.dual: {func.__name__} is not supported on duals")
        return _HANDLED_FUNCTIONS[func](*args, **kwargs)

    # -- operators ----------------------------------------------------------------------
    def __add__(self, other: Any) -> Dual:
        return _NP.add(self, other)

    __radd__ = __add__

    def __sub__(self, other: Any) -> Dual:
        return _NP.subtract(self, other)

    def __rsub__(self, other: Any) -> Dual:
        return _NP.subtract(other, self)

    def __mul__(self, other: Any) -> Dual:
        return _NP.multiply(self, other)

    __rmul__ = __mul__

    def __truediv__(self, other: Any) -> Dual:
        return _NP.true_divide(self, other)

    def __rtruediv__(self, other: Any) -> Dual:
        return _NP.true_divide(other, self)

    def __pow__(self, other: Any) -> Dual:
        return _NP.power(self, other)

    def __rpow__(self, other: Any) -> Dual:
        return _NP.power(other, self)

    def __neg__(self) -> Dual:
        return _NP.negative(self)

    def __pos__(self) -> Dual:
        return self

    def __lt__(self, other: Any) -> Any:
        return _NP.less(self, other)

    def __le__(self, other: Any) -> Any:
        return _NP.less_equal(self, other)

    def __gt__(self, other: Any) -> Any:
        return _NP.greater(self, other)

    def __ge__(self, other: Any) -> Any:
        return _NP.greater_equal(self, other)


def _implements(func: Any) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    def register(implementation: Callable[..., Any]) -> Callable[..., Any]:
        _HANDLED_FUNCTIONS[func] = implementation
        return implementation
    return register


@_implements(np.where)
def _where(condition: Any, if_true: Any, if_false: Any) -> Dual:
    (a, da), (b, db) = _parts(if_true), _parts(if_false)
    condition = _parts(condition)[0]
    return Dual(np.where(condition, a, b), np.where(condition, da, db))


@_implements(np.real)
def _real(x: Any) -> Any:
    return x.real if isinstance(x, Dual) else np.real(x)


@_implements(np.imag)
def _imag(x: Any) -> Any:
    return x.imag if isinstance(x, Dual) else np.imag(x)


@_implements(np.shape)
def _shape(x: Any) -> tuple[int, ...]:
    return x.shape if isinstance(x, Dual) else np.shape(x)


@_implements(np.ndim)
def _ndim(x: Any) -> int:
    return x.ndim if isinstance(x, Dual) else np.ndim(x)


@_implements(np.broadcast_to)
def _broadcast_to(x: Any, shape: Any, subok: bool = False) -> Any:
    a, da = _parts(x)
    return Dual(np.broadcast_to(a, shape), np.broadcast_to(da, shape))


@_implements(np.moveaxis)
def _moveaxis(x: Dual, source: Any, destination: Any) -> Dual:
    a, da = np.broadcast_arrays(x.value, x.tangent)
    return Dual(np.moveaxis(a, source, destination), np.moveaxis(da, source, destination))


@_implements(np.tensordot)
def _tensordot(a: Any, b: Any, axes: Any = 2) -> Dual:
    (x, dx), (y, dy) = _parts(a), _parts(b)
    tangent: Any = 0.0
    if isinstance(a, Dual):  # a tangent may be stored unbroadcast (a scalar)
        tangent = tangent + np.tensordot(np.broadcast_to(dx, np.shape(x)), y, axes)
    if isinstance(b, Dual):
        tangent = tangent + np.tensordot(x, np.broadcast_to(dy, np.shape(y)), axes)
    return Dual(np.tensordot(x, y, axes), tangent)


@_implements(np.result_type)
def _result_type(*arrays: Any) -> np.dtype:
    return np.result_type(*(np.result_type(x.value, x.tangent) if isinstance(x, Dual) else x
                            for x in arrays))


def stack(parts: list[Any], shape: tuple[int, ...]) -> Any:
    """Rows ``parts`` (duals or arrays) broadcast to ``shape`` and stacked on a new first axis."""
    if not any(isinstance(p, Dual) for p in parts):
        return np.array([np.broadcast_to(p, shape) for p in parts])
    values = [np.broadcast_to(_parts(p)[0], shape) for p in parts]
    tangents = [np.broadcast_to(_parts(p)[1], shape) for p in parts]
    return Dual(np.array(values), np.array(tangents))


def solve(matrix: Any, rhs: Any) -> Any:
    """``matrix^-1 rhs`` for stacks ``(..., n, n)``, ``(..., n, 1)``, duals included:
    ``x = A^-1 b``, ``dx = A^-1 (db - dA x)``."""
    (a, da), (b, db) = _parts(matrix), _parts(rhs)
    x = np.linalg.solve(a, b)
    if not (isinstance(matrix, Dual) or isinstance(rhs, Dual)):
        return x
    da = np.broadcast_to(da, np.shape(a))
    db = np.broadcast_to(db, np.shape(x))
    return Dual(x, np.linalg.solve(a, db - da @ x))


def value_of(x: Any) -> Any:
    """The value of a dual, or the array itself."""
    return x.value if isinstance(x, Dual) else np.asarray(x)


def tangent_of(x: Any) -> Any:
    """The tangent of a dual, or zeros of the array's shape."""
    if isinstance(x, Dual):
        return np.broadcast_to(x.tangent, x.shape)
    return np.zeros(np.shape(x))
