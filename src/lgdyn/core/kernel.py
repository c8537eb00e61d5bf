"""Mark functions of block equations so that compiled code can call them too.

A function decorated with :func:`kernel` is an ordinary Python function:
called with NumPy arrays it runs vectorised.  Once the compiled path is in
use (:mod:`lgdyn.core.ops_numba` is imported, which only simulation and
large linearisations do) each marked function is also registered with
numba as its own scalar implementation, so compiled code, and other marked
functions, may call it.  numba is never imported for a NumPy-only analysis.

The registry also names the modules that hold kernel functions, whose
sources key the on-disk cache of generated kernels
(:mod:`lgdyn.system.codegen`).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])

_REGISTERED: list[Callable[..., Any]] = []
_ACTIVE: list[Callable[[Callable[..., Any]], None]] = []


def kernel(function: F) -> F:
    """Mark ``function`` (written with :mod:`lgdyn.core.ops`) as callable from compiled code."""
    _REGISTERED.append(function)
    for register in _ACTIVE:
        register(function)
    return function


def activate(register: Callable[[Callable[..., Any]], None]) -> None:
    """Register every marked function, and those marked later, with ``register``."""
    _ACTIVE.append(register)
    for function in _REGISTERED:
        register(function)


def kernel_modules() -> tuple[str, ...]:
    """The modules that hold marked functions, sorted."""
    return tuple(sorted({f.__module__ for f in _REGISTERED if f.__module__ in sys.modules}))


def registered() -> list[Callable[..., Any]]:
    """Every marked function."""
    return list(_REGISTERED)
