"""Batched adaptive Runge-Kutta integration, compiled with numba.

The method is Dormand & Prince's embedded 5(4) pair (J. R. Dormand and
P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comput. Appl.
Math. 6, 1980), advanced with the 5th-order solution (local extrapolation),
with the error norm and step-size control of Hairer, Norsett & Wanner,
*Solving Ordinary Differential Equations I*, 2nd ed., section II.4
(``err = rms(e_i / (atol + rtol max(|x_i|, |x_new,i|)))``, factor
``0.9 err^(-1/5)`` clipped to [0.2, 5]).  Output at the requested times is
the cubic Hermite interpolant of each accepted step (error O(h^4), within
tolerance for the steps the control selects).

Each trajectory of a batch has its own parameter vector and runs in its own
thread slot.  A trajectory ends early with a status:

* ``DIVERGED`` when its state norm exceeds its ``divergence_norm``, or
  turns non-finite;
* ``FAILED`` when the step size falls below ``1e-14 (1 + |t|)`` or
  ``max_steps`` are used up.

Optional switching functions mark the discontinuities of non-smooth
elements; a switch is located by bisection on the trial step's interpolant
and the step is retried to end just past it, so no accepted step straddles
one (event location, as in Hairer, Norsett & Wanner, section II.6).

The right-hand side is a numba ``cfunc`` of :data:`RHS_SIGNATURE`,
``rhs(t, x, p, dx, n, n_p)`` with pointers to the state, the parameters and
the derivative, writing ``dx = f(t, x; p)``; :func:`rhs_cfunc` makes one
from a jitted ``f(t, x, p, dx)`` on arrays.  Passing it as a C function
pointer lets the integrator compile once and be cached on disk.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numba
import numpy as np
from numba import types

from lgdyn.core.types import FloatArray

#: C signature of a right-hand side: (t, x*, p*, dx*, n, n_p).
RHS_SIGNATURE = types.void(types.float64, types.CPointer(types.float64),
                           types.CPointer(types.float64), types.CPointer(types.float64),
                           types.intp, types.intp)
#: C signature of switching functions: (t, x*, p*, g*, n, n_p); it writes the
#: ``k`` values whose sign changes mark the right-hand side's discontinuities.
SWITCH_SIGNATURE = RHS_SIGNATURE

OK, DIVERGED, FAILED = 0, 1, 2
STATUS_NAMES = ("ok", "diverged", "failed")

# Dormand-Prince 5(4) tableau.
_C2, _C3, _C4, _C5 = 1 / 5, 3 / 10, 4 / 5, 8 / 9
_A21 = 1 / 5
_A31, _A32 = 3 / 40, 9 / 40
_A41, _A42, _A43 = 44 / 45, -56 / 15, 32 / 9
_A51, _A52, _A53, _A54 = 19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729
_A61, _A62, _A63, _A64, _A65 = 9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656
_B1, _B3, _B4, _B5, _B6 = 35 / 384, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84
_E1, _E3, _E4, _E5, _E6, _E7 = (71 / 57600, -71 / 16695, 71 / 1920, -17253 / 339200,
                                22 / 525, -1 / 40)


@numba.njit(cache=True)
def _norm(x: FloatArray) -> float:  # pragma: no cover - compiled
    total = 0.0
    for v in x:
        total += v * v
    return math.sqrt(total)


@numba.njit(cache=True)
def _hermite(theta, h, x, k1, xn, k7, out):  # pragma: no cover
    """Cubic Hermite between (t, x, k1) and (t + h, xn, k7) at t + theta h."""
    h00 = (1 + 2 * theta) * (1 - theta) ** 2
    h10 = theta * (1 - theta) ** 2
    h01 = theta * theta * (3 - 2 * theta)
    h11 = theta * theta * (theta - 1)
    for i in range(x.size):
        out[i] = h00 * x[i] + h10 * h * k1[i] + h01 * xn[i] + h11 * h * k7[i]


@numba.njit(cache=True)
def _crossed(g_old, g_new):  # pragma: no cover - compiled
    # A plain loop: numba compiles it, not a generator passed to any().
    for j in range(g_old.size):  # noqa: SIM110
        if (g_old[j] < 0.0) != (g_new[j] < 0.0):
            return True
    return False


@numba.njit(cache=True)
def _one(rhs, switch, x0, p, times, rtol, atol, max_steps, limit, out, work,
         gwork):  # pragma: no cover
    n = x0.size
    k = gwork.shape[1]
    g_old, g_new, g_mid = gwork[0], gwork[1], gwork[2]
    located = False
    k1, k2, k3, k4, k5, k6, k7 = (work[0], work[1], work[2], work[3], work[4], work[5],
                                  work[6])
    x, xs, xn = work[7], work[8], work[9]
    x[:] = x0
    t = 0.0
    rhs(t, x.ctypes, p.ctypes, k1.ctypes, n, p.size)
    if k:
        switch(t, x.ctypes, p.ctypes, g_old.ctypes, n, p.size)
    # Initial step: Hairer, Norsett & Wanner II.4, the simple estimate.
    d0 = 0.0
    d1 = 0.0
    for i in range(n):
        scale = atol + rtol * abs(x[i])
        d0 += (x[i] / scale) ** 2
        d1 += (k1[i] / scale) ** 2
    d0 = math.sqrt(d0 / n)
    d1 = math.sqrt(d1 / n)
    h = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    t_end = times[-1]
    h = min(h, t_end) if t_end > 0.0 else h
    index = 0
    while index < times.size and times[index] <= 0.0:
        out[index, :] = x0
        index += 1
    steps = 0
    events = 0
    while index < times.size:
        if t_end - t <= 1e-13 * (1.0 + abs(t_end)):
            # Within rounding of the end: the remaining output times are this instant.
            while index < times.size:
                out[index, :] = x
                index += 1
            break
        if steps >= max_steps or h < 1e-14 * (1.0 + abs(t)):
            return FAILED, index, steps, events
        if t + h > t_end:
            h = t_end - t
        for i in range(n):
            xs[i] = x[i] + h * _A21 * k1[i]
        rhs(t + _C2 * h, xs.ctypes, p.ctypes, k2.ctypes, n, p.size)
        for i in range(n):
            xs[i] = x[i] + h * (_A31 * k1[i] + _A32 * k2[i])
        rhs(t + _C3 * h, xs.ctypes, p.ctypes, k3.ctypes, n, p.size)
        for i in range(n):
            xs[i] = x[i] + h * (_A41 * k1[i] + _A42 * k2[i] + _A43 * k3[i])
        rhs(t + _C4 * h, xs.ctypes, p.ctypes, k4.ctypes, n, p.size)
        for i in range(n):
            xs[i] = x[i] + h * (_A51 * k1[i] + _A52 * k2[i] + _A53 * k3[i] + _A54 * k4[i])
        rhs(t + _C5 * h, xs.ctypes, p.ctypes, k5.ctypes, n, p.size)
        for i in range(n):
            xs[i] = x[i] + h * (_A61 * k1[i] + _A62 * k2[i] + _A63 * k3[i] + _A64 * k4[i]
                                + _A65 * k5[i])
        rhs(t + h, xs.ctypes, p.ctypes, k6.ctypes, n, p.size)
        for i in range(n):
            xn[i] = x[i] + h * (_B1 * k1[i] + _B3 * k3[i] + _B4 * k4[i] + _B5 * k5[i]
                                + _B6 * k6[i])
        rhs(t + h, xn.ctypes, p.ctypes, k7.ctypes, n, p.size)
        if k:
            switch(t + h, xn.ctypes, p.ctypes, g_new.ctypes, n, p.size)
            if not located and _crossed(g_old, g_new):
                # Event location, on every trial step (a step across a switch is also
                # one the error control would reject): bisect the step's interpolant
                # for the first switch and retry the step to end just past it.
                lo, hi = 0.0, 1.0
                for _ in range(40):
                    mid = 0.5 * (lo + hi)
                    _hermite(mid, h, x, k1, xn, k7, xs)
                    switch(t + mid * h, xs.ctypes, p.ctypes, g_mid.ctypes, n, p.size)
                    if _crossed(g_old, g_mid):
                        hi = mid
                    else:
                        lo = mid
                # A switch at the very start of the step is the one just passed (the
                # interpolant placed it a hair early): take the step as it is.
                if hi * h > 1e-12 * (1.0 + abs(t)):
                    h = hi * h * (1.0 + 1e-6)
                    located = True
                    steps += 1
                    continue
        err = 0.0
        for i in range(n):
            e = h * (_E1 * k1[i] + _E3 * k3[i] + _E4 * k4[i] + _E5 * k5[i] + _E6 * k6[i]
                     + _E7 * k7[i])
            scale = atol + rtol * max(abs(x[i]), abs(xn[i]))
            err += (e / scale) ** 2
        err = math.sqrt(err / n)
        steps += 1
        if not math.isfinite(err):
            if not math.isfinite(_norm(xn)) and h < 1e-6 * (1.0 + abs(t)):
                return DIVERGED, index, steps, events
            h *= 0.2
            continue
        if err <= 1.0:
            located = False
            t_new = t + h
            while index < times.size and times[index] <= t_new:
                _hermite((times[index] - t) / h, h, x, k1, xn, k7, out[index])
                index += 1
            t = t_new
            x[:] = xn
            k1[:] = k7
            if k:
                if _crossed(g_old, g_new):
                    events += 1  # a switch passed at the end of a located step
                g_old[:] = g_new
            size = _norm(x)
            if not (size <= limit):
                return DIVERGED, index, steps, events
            factor = 5.0 if err == 0.0 else min(5.0, max(0.2, 0.9 * err ** -0.2))
        else:
            factor = max(0.2, 0.9 * err ** -0.2)
            located = False
        h *= factor
    return OK, index, steps, events


@numba.njit(cache=True, parallel=True)
def _batch(rhs, switch, switch_count, x0, params, times, rtol, atol, max_steps, limits, out,
           status, counts):  # pragma: no cover
    count, n = x0.shape
    for b in numba.prange(count):
        work = np.empty((10, n))
        gwork = np.empty((3, switch_count))
        code, reached, steps, events = _one(rhs, switch, x0[b], params[b], times, rtol, atol,
                                            max_steps, limits[b], out[b], work, gwork)
        for j in range(reached, times.size):
            for i in range(n):
                out[b, j, i] = np.nan
        status[b] = code
        counts[b, 0] = steps
        counts[b, 1] = events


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
    """Integrate a batch of trajectories of ``x' = rhs(t, x; p)``.

    Parameters
    ----------
    rhs
        A right-hand-side cfunc of :data:`RHS_SIGNATURE` (see :func:`rhs_cfunc`).
    initial
        Initial states, ``(B, N)``.
    params
        Parameter vectors, ``(B, P)``.
    times
        Output times [s], increasing, from 0.
    rtol, atol
        Relative and absolute error tolerances per step.
    max_steps
        Step budget per trajectory.
    divergence_norm
        Per trajectory (or for all), the state norm beyond which it is
        stopped and marked ``DIVERGED``.
    switches, switch_count
        Optional switching-function cfunc of :data:`SWITCH_SIGNATURE` writing
        ``switch_count`` values.  Where one changes sign within an accepted
        step, the crossing is located by bisection on the step's interpolant
        and the step is redone to end just past it (event location).

    Returns
    -------
    states, status, counts
        ``(B, T, N)`` states, NaN after a trajectory stopped; ``(B,)`` codes
        ``OK``, ``DIVERGED`` or ``FAILED``; ``(B, 2)`` steps tried and events
        located.
    """
    x0 = np.ascontiguousarray(initial, dtype=float)
    p = np.ascontiguousarray(params, dtype=float)
    t = np.ascontiguousarray(times, dtype=float)
    if x0.ndim != 2 or p.ndim != 2 or p.shape[0] != x0.shape[0]:
        raise ValueError("initial must be (B, N) and params (B, P)")
    if t.ndim != 1 or t.size == 0 or t[0] < 0.0 or np.any(np.diff(t) <= 0.0):
        raise ValueError("times must be increasing and start at or after 0")
    out = np.empty((x0.shape[0], t.size, x0.shape[1]))
    status = np.empty(x0.shape[0], dtype=np.int64)
    limits = np.broadcast_to(np.asarray(divergence_norm, dtype=float), (x0.shape[0],)).copy()
    counts = np.zeros((x0.shape[0], 2), dtype=np.int64)
    switch = no_switches if switches is None or switch_count == 0 else switches
    _batch(rhs, switch, int(switch_count if switches is not None else 0), x0, p, t,
           float(rtol), float(atol), int(max_steps), limits, out, status, counts)
    return out, status, counts


def rhs_cfunc(function: Callable[..., None]) -> Any:
    """Wrap a jitted ``function(t, x, p, dx)`` on arrays as a right-hand-side cfunc."""

    def pointer_rhs(t, x_ptr, p_ptr, dx_ptr, n, n_p):
        function(t, numba.carray(x_ptr, (n,)), numba.carray(p_ptr, (n_p,)),
                 numba.carray(dx_ptr, (n,)))  # pragma: no cover

    return numba.cfunc(RHS_SIGNATURE)(pointer_rhs)


@numba.cfunc(SWITCH_SIGNATURE, cache=True)
def no_switches(t, x_ptr, p_ptr, g_ptr, n, n_p):  # pragma: no cover
    """No switching functions."""


@numba.njit(cache=True)
def _linear(t: float, x: FloatArray, p: FloatArray, dx: FloatArray) -> None:  # pragma: no cover
    n = x.size
    for i in range(n):
        total = 0.0
        for j in range(n):
            total += p[i * n + j] * x[j]
        dx[i] = total


@numba.cfunc(RHS_SIGNATURE, cache=True)
def linear_rhs(t, x_ptr, p_ptr, dx_ptr, n, n_p):  # pragma: no cover
    """``dx = A x`` with ``A`` stored row by row in ``p`` (``N*N`` entries)."""
    _linear(t, numba.carray(x_ptr, (n,)), numba.carray(p_ptr, (n_p,)), numba.carray(dx_ptr, (n,)))
