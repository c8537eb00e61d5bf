"""Eigenvalues of many small real matrices, compiled with numba.

``numpy.linalg.eigvals`` on a stack of 3x3 matrices spends most of its ~3 us
per matrix in LAPACK's set-up, not in arithmetic.  This kernel runs the
classical EISPACK sequence on each matrix of the stack, in parallel:

1. ``balance``: diagonal similarity scaling by powers of 2 (EISPACK
   ``balanc``; Parlett & Reinsch 1969), so that rows and columns have
   comparable norms;
2. ``hessenberg``: reduction to upper Hessenberg form by stabilised
   elementary similarity transformations (EISPACK ``elmhes``);
3. ``hqr``: Francis double-shift QR iteration on the Hessenberg matrix
   (EISPACK ``hqr``; Wilkinson & Reinsch, *Handbook for Automatic
   Computation II*, 1971, contribution II/14; the same algorithm as
   Press et al., *Numerical Recipes*, 2nd ed., section 11.6).

Each matrix that fails to converge in 30 iterations per root, or gives a
non-finite root, is flagged and recomputed by ``numpy.linalg.eigvals``, so
the result never silently degrades.  Accuracy is that of LAPACK ``dhseqr``
for these sizes; ``tests/test_small_eig.py`` compares both on random and
structured stacks.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from lgdyn.core import numba_cache as _numba_cache  # noqa: F401  (before the decorations)
from lgdyn.core.types import ComplexArray, FloatArray

#: Below this many matrices, numpy's LAPACK call is as fast and needs no compilation.
MIN_BATCH = 4096
#: Largest matrix handled by the kernel; larger ones go to LAPACK.
MAX_SIZE = 16
_EPS = float(np.finfo(np.float64).eps)


@numba.njit(cache=True, nogil=True)
def _balance(a: FloatArray) -> None:  # pragma: no cover - compiled
    n = a.shape[0]
    radix, sqrdx = 2.0, 4.0
    done = False
    while not done:
        done = True
        for i in range(n):
            r = 0.0
            c = 0.0
            for j in range(n):
                if j != i:
                    c += abs(a[j, i])
                    r += abs(a[i, j])
            if c != 0.0 and r != 0.0:
                g = r / radix
                f = 1.0
                s = c + r
                while c < g:
                    f *= radix
                    c *= sqrdx
                g = r * radix
                while c > g:
                    f /= radix
                    c /= sqrdx
                if (c + r) / f < 0.95 * s:
                    done = False
                    g = 1.0 / f
                    for j in range(n):
                        a[i, j] *= g
                    for j in range(n):
                        a[j, i] *= f


@numba.njit(cache=True, nogil=True)
def _hessenberg(a: FloatArray) -> None:  # pragma: no cover - compiled
    n = a.shape[0]
    for m in range(1, n - 1):
        x = 0.0
        i = m
        for j in range(m, n):
            if abs(a[j, m - 1]) > abs(x):
                x = a[j, m - 1]
                i = j
        if i != m:
            for j in range(m - 1, n):
                a[i, j], a[m, j] = a[m, j], a[i, j]
            for j in range(n):
                a[j, i], a[j, m] = a[j, m], a[j, i]
        if x != 0.0:
            for i in range(m + 1, n):
                y = a[i, m - 1]
                if y != 0.0:
                    y /= x
                    a[i, m - 1] = y
                    for j in range(m, n):
                        a[i, j] -= y * a[m, j]
                    for j in range(n):
                        a[j, m] += y * a[j, i]
    for i in range(2, n):
        for j in range(i - 1):
            a[i, j] = 0.0


@numba.njit(cache=True, nogil=True)
def _hqr(a: FloatArray, wr: FloatArray, wi: FloatArray) -> bool:  # pragma: no cover
    n = a.shape[0]
    anorm = 0.0
    for i in range(n):
        for j in range(max(i - 1, 0), n):
            anorm += abs(a[i, j])
    nn = n - 1
    t = 0.0
    while nn >= 0:
        its = 0
        while True:
            low = nn
            while low >= 1:
                s = abs(a[low - 1, low - 1]) + abs(a[low, low])
                if s == 0.0:
                    s = anorm
                if abs(a[low, low - 1]) <= _EPS * s:
                    a[low, low - 1] = 0.0
                    break
                low -= 1
            x = a[nn, nn]
            if low == nn:
                wr[nn] = x + t
                wi[nn] = 0.0
                nn -= 1
                break
            y = a[nn - 1, nn - 1]
            w = a[nn, nn - 1] * a[nn - 1, nn]
            if low == nn - 1:
                p = 0.5 * (y - x)
                q = p * p + w
                z = math.sqrt(abs(q))
                x += t
                if q >= 0.0:
                    z = p + math.copysign(z, p)
                    wr[nn - 1] = x + z
                    wr[nn] = x + z
                    if z != 0.0:
                        wr[nn] = x - w / z
                    wi[nn - 1] = 0.0
                    wi[nn] = 0.0
                else:
                    wr[nn - 1] = x + p
                    wr[nn] = x + p
                    wi[nn - 1] = -z
                    wi[nn] = z
                nn -= 2
                break
            if its == 30:
                return False
            if its == 10 or its == 20:
                t += x
                for i in range(nn + 1):
                    a[i, i] -= x
                s = abs(a[nn, nn - 1]) + abs(a[nn - 1, nn - 2])
                x = 0.75 * s
                y = x
                w = -0.4375 * s * s
            its += 1
            m = nn - 2
            p = q = r = z = 0.0
            while m >= low:
                z = a[m, m]
                r = x - z
                s = y - z
                p = (r * s - w) / a[m + 1, m] + a[m, m + 1]
                q = a[m + 1, m + 1] - z - r - s
                r = a[m + 2, m + 1]
                s = abs(p) + abs(q) + abs(r)
                p /= s
                q /= s
                r /= s
                if m == low:
                    break
                u = abs(a[m, m - 1]) * (abs(q) + abs(r))
                v = abs(p) * (abs(a[m - 1, m - 1]) + abs(z) + abs(a[m + 1, m + 1]))
                if u <= _EPS * v:
                    break
                m -= 1
            for i in range(m + 2, nn + 1):
                a[i, i - 2] = 0.0
                if i != m + 2:
                    a[i, i - 3] = 0.0
            k = m
            while k <= nn - 1:
                if k != m:
                    p = a[k, k - 1]
                    q = a[k + 1, k - 1]
                    r = 0.0
                    if k != nn - 1:
                        r = a[k + 2, k - 1]
                    x = abs(p) + abs(q) + abs(r)
                    if x != 0.0:
                        p /= x
                        q /= x
                        r /= x
                s = math.copysign(math.sqrt(p * p + q * q + r * r), p)
                if s != 0.0:
                    if k == m:
                        if low != m:
                            a[k, k - 1] = -a[k, k - 1]
                    else:
                        a[k, k - 1] = -s * x
                    p += s
                    x = p / s
                    y = q / s
                    z = r / s
                    q /= p
                    r /= p
                    for j in range(k, nn + 1):
                        p = a[k, j] + q * a[k + 1, j]
                        if k != nn - 1:
                            p += r * a[k + 2, j]
                            a[k + 2, j] -= p * z
                        a[k + 1, j] -= p * y
                        a[k, j] -= p * x
                    mmin = nn if nn < k + 3 else k + 3
                    for i in range(low, mmin + 1):
                        p = x * a[i, k] + y * a[i, k + 1]
                        if k != nn - 1:
                            p += z * a[i, k + 2]
                            a[i, k + 2] -= p * r
                        a[i, k + 1] -= p * q
                        a[i, k] -= p
                k += 1
    return True


@numba.njit(cache=True, parallel=True)
def _batch(stack: FloatArray, out: ComplexArray, ok: np.ndarray,
           blocks: int) -> None:  # pragma: no cover
    count, n = stack.shape[0], stack.shape[1]
    for block in numba.prange(blocks):
        a = np.empty((n, n))
        wr = np.empty(n)
        wi = np.empty(n)
        for b in range(block * count // blocks, (block + 1) * count // blocks):
            a[:, :] = stack[b]
            _balance(a)
            _hessenberg(a)
            good = _hqr(a, wr, wi)
            for i in range(n):
                if not (math.isfinite(wr[i]) and math.isfinite(wi[i])):
                    good = False
                out[b, i] = complex(wr[i], wi[i])
            ok[b] = good


@numba.njit(cache=True, parallel=True)
def _summary(values: ComplexArray, growth: FloatArray, zeta: FloatArray,
             frequency: FloatArray) -> None:  # pragma: no cover
    count, n = values.shape
    for b in numba.prange(count):
        best_growth = -np.inf
        best_zeta = np.inf
        best_frequency = 0.0
        for i in range(n):
            s = values[b, i]
            modulus = abs(s)
            ratio = -s.real / modulus if modulus > 0.0 else 0.0
            best_growth = max(best_growth, s.real)
            if ratio < best_zeta:
                best_zeta = ratio
                best_frequency = abs(s.imag) / (2.0 * math.pi)
        growth[b] = best_growth
        zeta[b] = best_zeta
        frequency[b] = best_frequency


def least_damped_summary(values: ComplexArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Compiled :func:`lgdyn.core.modal.least_damped_summary` for large stacks."""
    values = np.ascontiguousarray(values, dtype=complex)
    shape = values.shape[:-1]
    flat = values.reshape(-1, values.shape[-1])
    out = [np.empty(flat.shape[0]) for _ in range(3)]
    _summary(flat, out[0], out[1], out[2])
    growth, zeta, frequency = (o.reshape(shape) for o in out)
    return growth, zeta, frequency


def eigvals(matrices: FloatArray) -> ComplexArray:
    """Eigenvalues of a stack of real square matrices, shape ``(*batch, n)``.

    Large stacks of small matrices go through the compiled kernel; anything
    else, and any matrix the kernel does not converge on, through
    ``numpy.linalg.eigvals``.  The order of the eigenvalues is unspecified.
    """
    matrices = np.asarray(matrices, dtype=float)
    shape, n = matrices.shape[:-2], matrices.shape[-1]
    count = int(np.prod(shape))
    if count < MIN_BATCH or n > MAX_SIZE or n == 0:
        return np.linalg.eigvals(matrices).astype(complex)
    flat = np.ascontiguousarray(matrices.reshape(count, n, n))
    out = np.empty((count, n), dtype=complex)
    ok = np.empty(count, dtype=np.bool_)
    _batch(flat, out, ok, min(count, 64 * numba.get_num_threads()))
    if not ok.all():
        bad = ~ok
        out[bad] = np.linalg.eigvals(flat[bad])
    return out.reshape(*shape, n)
