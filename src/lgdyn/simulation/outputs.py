"""Force outputs as the solver's watched-output callbacks, so their extrema come from the
dense solution.

Three sources, each a cfunc of the solver's ``OUTPUT_SIGNATURE``:

* the compiled tire kernels of one wheel (side force, aligning moment);
* those of a dual-wheel gear (summed side force and moment, and the right
  and left vertical loads where a barrier or the heave makes them);
* a linear model, ``y = C x`` with the port model's ``C`` stored after ``A``
  in the parameter vector.
"""

from __future__ import annotations

import functools
from typing import Any

import numba
import numpy as np

from lgdyn.core.solvers import array_cfunc


@functools.cache
def single_wheel(kernel: Any) -> Any:
    """The outputs cfunc of :func:`lgdyn.system.dynamics.output_kernel`'s ``kernel``."""

    @numba.njit
    def pointwise(t, x, p, y):  # pragma: no cover - compiled
        out = np.empty((1, 1, 2))
        kernel(x.reshape((1, 1, x.size)), p.reshape((1, p.size)), out)
        y[0] = out[0, 0, 0]
        y[1] = out[0, 0, 1]

    return array_cfunc(pointwise, rows=2)


@functools.cache
def dual_wheel(kernel: Any, count: int) -> Any:
    """The first ``count`` (2 or 4) outputs of a dual-wheel ``kernel``."""

    @numba.njit
    def pointwise(t, x, p, y):  # pragma: no cover - compiled
        out = np.empty((1, 1, 4))
        times = np.empty(1)
        times[0] = t
        kernel(x.reshape((1, 1, x.size)), p.reshape((1, p.size)), times, out)
        for i in range(count):
            y[i] = out[0, 0, i]

    return array_cfunc(pointwise, rows=count)


@numba.njit(cache=True)
def _linear(t, x, p, y):  # pragma: no cover - compiled
    n = x.size
    start = n * n
    for r in range(2):
        total = 0.0
        for j in range(n):
            total += p[start + r * n + j] * x[j]
        y[r] = total


@functools.cache
def linear() -> Any:
    """``y = C x`` with ``C`` (2 x N) after the ``N x N`` matrix in ``p``."""
    return array_cfunc(_linear, rows=2)
