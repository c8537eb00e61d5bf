"""Force outputs of a linear model as the solver's watched-output callback, so that their
extrema come from the dense solution: ``y = C x``, with the port model's ``C`` stored
after ``A`` in the parameter vector, a cfunc of the solver's ``OUTPUT_SIGNATURE``.

(A block gear's watched outputs are compiled with its kernels: :mod:`lgdyn.system.codegen`.)
"""

from __future__ import annotations

import functools
from typing import Any

from lgdyn.core.lazy_jit import njit as lazy_njit
from lgdyn.core.solvers import array_cfunc


@lazy_njit(cache=True)
def _linear(t, x, p, y):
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
