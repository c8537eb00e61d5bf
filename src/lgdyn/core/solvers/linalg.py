"""Dense LU factorisation with partial pivoting, for the implicit solver's Newton systems.

Small, real or complex, compiled: one factorisation serves every Newton
iteration of a step (Hairer & Wanner, *Solving Ordinary Differential
Equations II*, 2nd ed., section IV.8).  Doolittle's elimination
``P A = L U`` with the row of largest modulus as pivot (Golub & Van Loan,
*Matrix Computations*, 4th ed., algorithm 3.4.1).
"""

from __future__ import annotations

import numpy as np

from lgdyn.core.lazy_jit import njit as lazy_njit


@lazy_njit(cache=True)
def lu_factor(a, pivots):
    """Factor the square ``a`` in place into ``L`` (unit, below) and ``U``.

    ``pivots[k]`` is the row swapped with row ``k``.  Returns ``False`` where
    a pivot is exactly zero (a singular matrix).
    """
    n = a.shape[0]
    regular = True
    for k in range(n):
        best = k
        size = abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > size:
                size = abs(a[i, k])
                best = i
        pivots[k] = best
        if best != k:
            for j in range(n):
                a[k, j], a[best, j] = a[best, j], a[k, j]
        if size == 0.0:
            regular = False
            continue
        inverse = 1.0 / a[k, k]
        for i in range(k + 1, n):
            a[i, k] *= inverse
            factor = a[i, k]
            if factor != 0.0:
                for j in range(k + 1, n):
                    a[i, j] -= factor * a[k, j]
    return regular


@lazy_njit(cache=True)
def lu_solve(lu, pivots, b):
    """Solve ``A x = b`` in place in ``b`` with the factors of :func:`lu_factor`."""
    n = lu.shape[0]
    for k in range(n):
        p = pivots[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
    for i in range(n):
        total = b[i]
        for j in range(i):
            total -= lu[i, j] * b[j]
        b[i] = total
    for i in range(n - 1, -1, -1):
        total = b[i]
        for j in range(i + 1, n):
            total -= lu[i, j] * b[j]
        b[i] = total / lu[i, i]


def solve(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``matrix^-1 rhs`` by :func:`lu_factor` and :func:`lu_solve` (for tests)."""
    a = np.array(matrix, dtype=np.result_type(matrix, rhs, float), order="C")
    b = np.array(rhs, dtype=a.dtype)
    pivots = np.empty(a.shape[0], dtype=np.int64)
    if not lu_factor(a, pivots):
        raise np.linalg.LinAlgError("singular matrix")
    lu_solve(a, pivots, b)
    return b
