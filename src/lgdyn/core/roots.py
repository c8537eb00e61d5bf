"""Root location on a bracket that was found by another evaluation."""

from __future__ import annotations

from collections.abc import Callable

from scipy.optimize import brentq


def bracketed_root(function: Callable[[float], float], low: float, high: float,
                   rtol: float) -> float:
    """Root of ``function`` in ``[low, high]`` by Brent's method.

    The bracket usually comes from a batched evaluation, and a scalar
    re-evaluation can differ from it in the last bits.  Where the two ends
    then no longer differ in sign, the sign change lay within rounding of an
    end, and that end (the one with the smaller ``|function|``) is the root.

    Parameters
    ----------
    function
        Continuous scalar function.
    low, high
        Bracket, ``low < high``.
    rtol
        Relative tolerance on the root.
    """
    f_low, f_high = function(low), function(high)
    if f_low == 0.0:
        return low
    if f_high == 0.0:
        return high
    if (f_low < 0.0) == (f_high < 0.0):
        return low if abs(f_low) <= abs(f_high) else high
    return float(brentq(function, low, high, xtol=1e-300, rtol=max(rtol, 4.5e-16)))
