"""Batched integration of today's models: a thin layer over :mod:`lgdyn.core.solvers`.

:func:`integrate` keeps the interface that the system layer was built on
(a right-hand side and optional switching functions, each a cfunc of
:data:`RHS_SIGNATURE`); the switches become ``SWITCH`` events of the solver
package, located so that no step straddles one.  :func:`rhs_cfunc` makes a
right-hand side from a jitted ``f(t, x, p, dx)`` on arrays; ``linear_rhs``
and ``linear_jacobian`` are ``x' = A x`` with ``A`` stored row by row in ``p``, made
when first asked for (module ``__getattr__``), not at import.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np

from lgdyn.core.lazy_jit import njit as lazy_njit
from lgdyn.core.solvers import EITHER, SWITCH, Events, solve
from lgdyn.core.solvers.signatures import (
    DIVERGED,
    FAILED,
    OK,
    RHS_SIGNATURE,
    STATUS_NAMES,
    STOPPED,
    array_cfunc,
    callback,
    carray,
)
from lgdyn.core.types import FloatArray

#: C signature of switching functions: (t, x*, p*, g*, n, n_p); it writes the
#: ``k`` values whose sign changes mark the right-hand side's discontinuities.
SWITCH_SIGNATURE = RHS_SIGNATURE

# ``linear_rhs``, ``linear_jacobian`` and ``no_switches`` are made on first use
# (:func:`__getattr__`), so they are not module globals that ``__all__`` could list.
__all__ = ["DIVERGED", "FAILED", "OK", "RHS_SIGNATURE", "STATUS_NAMES", "STOPPED",
           "SWITCH_SIGNATURE", "integrate", "rhs_cfunc", "switch_events"]


def switch_events(switches: object, switch_count: int) -> Events | None:
    """Switching functions as the solver's ``SWITCH`` events (either direction)."""
    if switches is None or switch_count == 0:
        return None
    return Events(function=switches, directions=[EITHER] * switch_count,
                  actions=[SWITCH] * switch_count)


def integrate(
    rhs: object,
    initial: FloatArray,
    params: FloatArray,
    times: FloatArray,
    *,
    rtol: float = 1e-8,
    atol: float = 1e-12,
    max_steps: int = 2_000_000,
    divergence_norm: FloatArray | float = np.inf,
    switches: object = None,
    switch_count: int = 0,
) -> tuple[FloatArray, np.ndarray, np.ndarray]:
    """Integrate a batch of trajectories of ``x' = rhs(t, x; p)`` by DOPRI5.

    Returns
    -------
    states, status, counts
        ``(B, T, N)`` states, NaN after a trajectory stopped; ``(B,)`` codes
        ``OK``, ``DIVERGED`` or ``FAILED``; ``(B, 2)`` steps tried and events
        located.  :func:`lgdyn.core.solvers.solve` gives more (why and when a
        run ended, extrema, events, a stiff method).
    """
    solution = solve(rhs, initial, params, times, rtol=rtol, atol=atol, max_steps=max_steps,
                     divergence_norm=divergence_norm,
                     events=switch_events(switches, switch_count))
    counts = np.stack([solution.steps, solution.events], axis=-1)
    return solution.states, solution.status, counts


def rhs_cfunc(function: Callable[..., None]) -> Any:
    """Wrap a jitted ``function(t, x, p, dx)`` on arrays as a right-hand-side cfunc."""
    return array_cfunc(function)


def _no_switches(t, x_ptr, p_ptr, g_ptr, n, n_p):
    """No switching functions."""


@lazy_njit(cache=True)
def _linear(t: float, x: FloatArray, p: FloatArray, dx: FloatArray) -> None:
    n = x.size
    for i in range(n):
        total = 0.0
        for j in range(n):
            total += p[i * n + j] * x[j]
        dx[i] = total


def _linear_rhs(t, x_ptr, p_ptr, dx_ptr, n, n_p):
    """``dx = A x`` with ``A`` stored row by row in ``p`` (``N*N`` entries)."""
    _linear(t, carray(x_ptr, (n,)), carray(p_ptr, (n_p,)), carray(dx_ptr, (n,)))


def _linear_jacobian(t, x_ptr, p_ptr, j_ptr, n, n_p):
    """The Jacobian ``A`` of :data:`linear_rhs`, row by row."""
    p = carray(p_ptr, (n_p,))
    matrix = carray(j_ptr, (n * n,))
    for i in range(n * n):
        matrix[i] = p[i]


#: The callbacks of this module, by name, made on first use (:func:`__getattr__`).
_CALLBACKS = {"no_switches": _no_switches, "linear_rhs": _linear_rhs,
              "linear_jacobian": _linear_jacobian}


@functools.cache
def _callback(name: str) -> Any:
    return callback(RHS_SIGNATURE, cache=True)(_CALLBACKS[name])


def __getattr__(name: str) -> Any:
    """``no_switches``, ``linear_rhs`` and ``linear_jacobian``: cfuncs of
    :data:`RHS_SIGNATURE`, compiled (or loaded from numba's cache) when first asked for,
    not at import (PEP 562), so that a run of a block model never loads them."""
    if name in _CALLBACKS:
        return _callback(name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
