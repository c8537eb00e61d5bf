"""Modal quantities from eigenvalues, vectorised over any leading axes.

For an eigenvalue ``s = sigma + i*omega_d`` [1/s]:

* growth rate ``sigma`` [1/s]; the motion grows where it is positive;
* frequency ``|omega_d| / (2 pi)`` [Hz];
* damping ratio ``zeta = -sigma / |s|`` [-], which is 1 for a decaying real
  root, -1 for a growing real root and 0 on the imaginary axis.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from lgdyn.core.types import ComplexArray, FloatArray


def growth_rate(eigenvalues: ComplexArray) -> FloatArray:
    """Real part of each eigenvalue [1/s]."""
    return np.asarray(eigenvalues).real


def frequency_hz(eigenvalues: ComplexArray) -> FloatArray:
    """Damped natural frequency of each eigenvalue [Hz]."""
    return np.abs(np.asarray(eigenvalues).imag) / (2.0 * math.pi)


def damping_ratio(eigenvalues: ComplexArray) -> FloatArray:
    """Damping ratio ``-Re(s)/|s|`` of each eigenvalue [-]; 0 where ``s = 0``."""
    s = np.asarray(eigenvalues)
    modulus = np.abs(s)
    safe = np.where(modulus > 0.0, modulus, 1.0)
    return np.where(modulus > 0.0, -s.real / safe, 0.0)


def decay_criterion_damping_ratio(periods: float = 3.0, amplitude_ratio: float = 0.25) -> float:
    """Damping ratio equivalent to a decay criterion [-].

    A mode ``exp(sigma t) cos(omega_d t)`` with ``sigma = -zeta omega_n`` and
    ``omega_d = omega_n sqrt(1 - zeta^2)`` loses, over ``n`` periods
    ``2 pi / omega_d``, the amplitude ratio ``r = exp(-2 pi n zeta / sqrt(1 - zeta^2))``.
    With the logarithmic decrement per period ``delta = ln(1/r) / n``,

        zeta = delta / sqrt(4 pi^2 + delta^2).

    Seed 001 (section 3) calls a gear stable when the amplitude three periods
    after the excitation is a quarter of the initial one: ``n = 3``, ``r = 0.25``,
    which gives ``zeta = 0.07335``.

    Parameters
    ----------
    periods
        Number of periods ``n`` over which the decay is measured [-], > 0.
    amplitude_ratio
        Amplitude after ``n`` periods over the initial amplitude [-], in (0, 1].

    Returns
    -------
    float
        The damping ratio [-].
    """
    if not (math.isfinite(periods) and periods > 0.0):
        raise ValueError(f"periods must be a positive number (got {periods})")
    if not (math.isfinite(amplitude_ratio) and 0.0 < amplitude_ratio <= 1.0):
        raise ValueError(f"amplitude ratio must lie in (0, 1] (got {amplitude_ratio})")
    decrement = math.log(1.0 / amplitude_ratio) / periods
    return decrement / math.sqrt(4.0 * math.pi**2 + decrement**2)


def least_damped_summary(
    eigenvalues: ComplexArray,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Summarise eigenvalue sets along their last axis.

    Returns
    -------
    max_growth_rate, min_damping_ratio, least_damped_frequency_hz
        The largest real part [1/s], the smallest damping ratio [-], and the
        frequency of the mode with that damping ratio [Hz].
    """
    s = np.asarray(eigenvalues)
    zeta = damping_ratio(s)
    index = np.argmin(zeta, axis=-1)
    least = np.take_along_axis(s, index[..., None], axis=-1)[..., 0]
    return s.real.max(axis=-1), zeta.min(axis=-1), frequency_hz(least)


#: Relative tolerance on the growth rate below which a root counts as neutral.
NEUTRAL_TOLERANCE = 1e-9


def neutral_band(eigenvalues: ComplexArray) -> FloatArray:
    """Growth rate [1/s] at or below which each eigenvalue set counts as stable.

    It is ``NEUTRAL_TOLERANCE * max(1, max |s|)`` over the last axis, so that
    a root that rounding leaves at ``+1e-15`` on a neutral mode (a free
    castor, say) is not reported as an instability.
    """
    s = np.asarray(eigenvalues)
    return NEUTRAL_TOLERANCE * np.maximum(1.0, np.abs(s).max(axis=-1, initial=0.0))


def unstable_count(eigenvalues: ComplexArray) -> npt.NDArray[np.int64]:
    """Number of eigenvalues with a growth rate above the neutral band, per set."""
    s = np.asarray(eigenvalues)
    return np.count_nonzero(s.real > neutral_band(s)[..., None], axis=-1)
