"""Events and extrema on a step's dense output, apart from any method.

An event ``j`` occurs where ``g_j(t, x)`` changes sign, ``g < 0`` counting
as negative; its ``direction`` admits rising (``-`` to ``+``), falling or
either crossings.  A crossing is seen by the signs at the two ends of a
step and located by bisection of the step's dense output to within
``2^-50`` of the step (a pair of crossings within one step is not seen:
steps are limited by the error control, and non-smooth models give every
kink its own event).

Extrema of watched signals (states or model outputs) are the turning points
of the dense solution: each accepted step is sampled at ``S`` equally
spaced points, a change of the sign of the difference between samples
(differences within ``1e-13`` of the value count as none) brackets a
turning point, and golden-section search on the dense output (over the
two last steps' records) refines it to the rounding of the time.
No result depends on the output grid.
"""

from __future__ import annotations

import math

from lgdyn.core.lazy_jit import njit as lazy_njit
from lgdyn.core.solvers import dopri5, radau5
from lgdyn.core.solvers.signatures import DOPRI5, FALLING, LOCATE, RISING

#: Halvings of the step in locating an event.
BISECTIONS = 50
#: Golden-section iterations in refining an extremum.
GOLDEN_ITERATIONS = 60
_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0
#: Relative change of a watched signal below which it counts as unchanged.
ROUNDING = 1e-13


@lazy_njit(cache=True)
def dense(method, record, theta, out):
    """The method's dense output of a step at fraction ``theta``."""
    if method == DOPRI5:
        dopri5.dense(record, theta, out)
    else:
        radau5.dense(record, theta, out)


@lazy_njit(cache=True)
def crossed(before, after, direction):
    """Whether an event value went from ``before`` to ``after`` across zero in ``direction``."""
    if direction == RISING:
        return before < 0.0 <= after
    if direction == FALLING:
        return after < 0.0 <= before
    return (before < 0.0) != (after < 0.0)


@lazy_njit(cache=True)
def any_crossed(before, after, directions, actions, acting):
    """Whether an event crossed: among those that act (``acting``) or only locate."""
    for j in range(before.size):
        if (actions[j] != LOCATE) == acting and crossed(before[j], after[j], directions[j]):
            return True
    return False


@lazy_njit(cache=True)
def locate(method, events, record, t, h, theta_end, p, before, directions, actions, acting,
           only, xs, g):
    """The fraction of the step, in ``(0, theta_end]``, just past the first crossing.

    Of the events that act (``acting``) or of event ``only`` (``>= 0``).
    Returns the upper end of the final bisection bracket, so that the
    crossing has happened there.
    """
    n = xs.size
    lo, hi = 0.0, theta_end
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        dense(method, record, mid, xs)
        events(t + mid * h, xs.ctypes, p.ctypes, g.ctypes, n, p.size)
        found = False
        for j in range(before.size):
            chosen = j == only if only >= 0 else (actions[j] != LOCATE) == acting
            if chosen and crossed(before[j], g[j], directions[j]):
                found = True
                break
        if found:
            hi = mid
        else:
            lo = mid
    return hi


@lazy_njit(cache=True)
def watched(method, outputs, records, slot_t0, slot_h, slots, time, p, watch_states, signal,
            xs, ys):
    """Value of watched signal ``signal`` at ``time`` from the two last records, or NaN.

    ``slot_t0[s]``, ``slot_h[s]`` and ``slot_h[s + 3]`` are the start, the
    length and the used end of the step in record ``s``; ``slots`` lists the
    records to look in, newest first (``-1``: none).
    """
    for k in range(slots.size):
        slot = slots[k]
        if slot < 0:
            continue
        t0, h, end = slot_t0[slot], slot_h[slot], slot_h[slot + 3]
        if h > 0.0 and t0 <= time <= end:
            dense(method, records[slot], (time - t0) / h, xs)
            if signal < watch_states.size:
                return xs[watch_states[signal]]
            outputs(time, xs.ctypes, p.ctypes, ys.ctypes, xs.size, p.size)
            return ys[signal - watch_states.size]
    return math.nan


@lazy_njit(cache=True)
def refine(method, outputs, records, slot_t0, slot_h, slots, lo, hi, sense, p, watch_states,
           signal, xs, ys):
    """Golden-section search for the largest ``sense * y`` on ``[lo, hi]``: ``(t, y)``."""
    a, b = lo, hi
    c = b - _GOLDEN * (b - a)
    d = a + _GOLDEN * (b - a)
    fc = sense * watched(method, outputs, records, slot_t0, slot_h, slots, c, p, watch_states,
                         signal, xs, ys)
    fd = sense * watched(method, outputs, records, slot_t0, slot_h, slots, d, p, watch_states,
                         signal, xs, ys)
    if not (math.isfinite(fc) and math.isfinite(fd)):
        return math.nan, math.nan
    for _ in range(GOLDEN_ITERATIONS):
        if b - a <= 4e-16 * (1.0 + abs(a)):
            break
        if fc >= fd:
            b, d, fd = d, c, fc
            c = b - _GOLDEN * (b - a)
            fc = sense * watched(method, outputs, records, slot_t0, slot_h, slots, c, p,
                                 watch_states, signal, xs, ys)
        else:
            a, c, fc = c, d, fd
            d = a + _GOLDEN * (b - a)
            fd = sense * watched(method, outputs, records, slot_t0, slot_h, slots, d, p,
                                 watch_states, signal, xs, ys)
    if fc >= fd:
        return c, sense * fc
    return d, sense * fd


@lazy_njit(cache=True)
def observe(method, outputs, records, slot_t0, slot_h, slots, time, values, p, watch_states,
            last_t, before_t, last_y, last_sign, extreme_t, extreme_y, counts, xs,
            ys):
    """Take one sample ``values`` of the watched signals at ``time``; record turning points."""
    for m in range(values.size):
        y = values[m]
        difference = y - last_y[m]
        # A change at the rounding level (one step's end against the next's start)
        # is no change: it would make turning points of nothing.
        level = ROUNDING * max(abs(y), abs(last_y[m]))
        sign = 1.0 if difference > level else (-1.0 if difference < -level else 0.0)
        if sign != 0.0 and last_sign[m] != 0.0 and sign != last_sign[m]:
            sense = last_sign[m]
            t_found, y_found = refine(method, outputs, records, slot_t0, slot_h, slots,
                                      before_t[m], time, sense, p, watch_states, m, xs, ys)
            if not (math.isfinite(y_found) and sense * y_found >= sense * last_y[m]):
                t_found, y_found = last_t[m], last_y[m]
            index = counts[m]
            if index < extreme_t.shape[1]:
                extreme_t[m, index] = t_found
                extreme_y[m, index] = y_found
            counts[m] = index + 1
        if sign != 0.0:
            last_sign[m] = sign
        before_t[m] = last_t[m]
        last_t[m] = time
        last_y[m] = y
