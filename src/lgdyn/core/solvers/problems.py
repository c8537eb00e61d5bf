"""Standard test problems of the solver package, written once for its tests and benchmarks.

Each is a jitted function on arrays, ``f(t, x, p, out)`` (or a reset's
``f(t, x, p, index, x_new)``); :func:`~.signatures.array_cfunc` and
:func:`~.signatures.reset_cfunc` make the solver's callbacks from them.  Their
known answers (closed forms, independent solvers) stay with the tests, so that
a test never checks a problem against itself.

* Van der Pol, ``x'' - mu (1 - x^2) x' + x = 0`` with ``p = (mu,)``, and its
  exact Jacobian (Hairer & Wanner, *Solving ODEs II*, 2nd ed., section IV.10:
  stiff for large ``mu``);
* exponential growth ``x' = x``;
* a ball falling under gravity ``p = (g, e)``, its height as the event
  function and its bounce (the speed reversed and scaled by the restitution
  ``e``) as the reset;
* a first-order plant ``x' = -a x + b u`` with the input ``u`` held by a
  sampled PI controller, ``p = (a, b, T, r, kp, ki)``; states: the plant, the
  controller's integral and the held input, the last two discrete;
* finite-time blow-up ``x' = x^2`` (``x = 1 / (1 - t)`` from ``x(0) = 1``);
* a harmonic oscillator ``x'' = -w^2 x``, ``p = (w,)``, with its position as an
  event function and the product ``x x'`` as a watched output;
* the same oscillator pushed by a step force ``F`` from ``t_s``,
  ``p = (w, F, t_s)``, with ``t - t_s`` as the event function of the switch;
* a decay whose rate rises steeply, ``x' = -(a + b tanh((t - t_0) / w)) x``,
  ``p = (a, b, t_0, w)``;
* a square root that ends with an infinite slope, ``x' = -1 / (2 x)``
  (``x = sqrt(1 - t)`` from ``x(0) = 1``);
* a ramp ``x' = 1`` whose slope overflows to ``inf`` from ``x = 1`` on;
* a ``2 x 2`` Jacobian of zeros: a wrong Jacobian, for the implicit method's
  Newton iterations to fail on;
* an oscillator's error ``x0 - c`` integrated with seed 004's anti-windup (sec. 2.4): the
  integral held at zero while the error is negative, a state on its own switch.
"""

from __future__ import annotations

import math

import numba


@numba.njit
def van_der_pol(t, x, p, dx):
    """``x0' = x1``, ``x1' = mu (1 - x0^2) x1 - x0``."""
    dx[0] = x[1]
    dx[1] = p[0] * (1.0 - x[0] * x[0]) * x[1] - x[0]


@numba.njit
def van_der_pol_jacobian(t, x, p, jac):
    """The ``2 x 2`` Jacobian of :func:`van_der_pol`."""
    jac[0, 0] = 0.0
    jac[0, 1] = 1.0
    jac[1, 0] = -2.0 * p[0] * x[0] * x[1] - 1.0
    jac[1, 1] = p[0] * (1.0 - x[0] * x[0])


@numba.njit
def exponential(t, x, p, dx):
    """``x' = x``."""
    dx[0] = x[0]


@numba.njit
def falling_ball(t, x, p, dx):
    """Height and vertical speed under gravity ``p[0]``."""
    dx[0] = x[1]
    dx[1] = -p[0]


@numba.njit
def ground(t, x, p, g):
    """The event function: the ball's height."""
    g[0] = x[0]


@numba.njit
def bounce(t, x, p, index, x_new):
    """The reset at the ground: the speed reversed and scaled by the restitution ``p[1]``."""
    x_new[0] = x[0]
    x_new[1] = -p[1] * x[1]


@numba.njit
def held_plant(t, x, p, dx):
    """The plant driven by the held input ``x[2]``; the controller's states do not move."""
    dx[0] = -p[0] * x[0] + p[1] * x[2]
    dx[1] = 0.0
    dx[2] = 0.0


@numba.njit
def pi_update(t, x, p, x_new):
    """The PI law at a sampling instant: ``z += T e``, ``u = kp e + ki z``, ``e = r - x``."""
    period, reference, kp, ki = p[2], p[3], p[4], p[5]
    error = reference - x[0]
    x_new[0] = x[0]
    x_new[1] = x[1] + period * error
    x_new[2] = kp * error + ki * x_new[1]


@numba.njit
def blow_up(t, x, p, dx):
    """``x' = x^2``."""
    dx[0] = x[0] * x[0]


@numba.njit
def oscillator(t, x, p, dx):
    """``x0' = x1``, ``x1' = -w^2 x0``."""
    dx[0] = x[1]
    dx[1] = -p[0] * p[0] * x[0]


@numba.njit
def position(t, x, p, g):
    """The event function: the oscillator's position."""
    g[0] = x[0]


@numba.njit
def position_times_rate(t, x, p, y):
    """The watched output ``x0 x1``."""
    y[0] = x[0] * x[1]


@numba.njit
def pushed_oscillator(t, x, p, dx):
    """:func:`oscillator` with the force ``p[1]`` from ``t = p[2]`` on."""
    dx[0] = x[1]
    dx[1] = -p[0] * p[0] * x[0] + (p[1] if t >= p[2] else 0.0)


@numba.njit
def push_time(t, x, p, g):
    """The switch of :func:`pushed_oscillator`: ``t - t_s``."""
    g[0] = t - p[2]


@numba.njit
def steepening_decay(t, x, p, dx):
    """``x' = -(a + b tanh((t - t_0) / w)) x``."""
    dx[0] = -(p[0] + p[1] * math.tanh((t - p[2]) / p[3])) * x[0]


@numba.njit(error_model="numpy")
def square_root(t, x, p, dx):
    """``x' = -1 / (2 x)``."""
    dx[0] = -0.5 / x[0]


@numba.njit
def overflowing_ramp(t, x, p, dx):
    """``x' = 1`` below ``x = 1``, ``inf`` from there on."""
    dx[0] = 1.0 if x[0] < 1.0 else math.inf


@numba.njit
def zero_jacobian(t, x, p, jac):
    """A ``2 x 2`` Jacobian of zeros."""
    for i in range(2):
        for j in range(2):
            jac[i, j] = 0.0


@numba.njit
def clamped_integral(t, x, p, dx):
    """An oscillator ``x0'' = -w^2 x0`` and the anti-windup integral of seed 004 sec. 2.4 on
    the error ``e = x0 - c``: ``x2' = -e`` while ``e > 0`` or ``x2 < 0``, else 0 (the
    integral rises to zero while ``e < 0`` and is held there), ``p = (w, c)``."""
    dx[0] = x[1]
    dx[1] = -p[0] * p[0] * x[0]
    error = x[0] - p[1]
    dx[2] = -error if (error > 0.0 or x[2] < 0.0) else 0.0


@numba.njit
def clamped_integral_switches(t, x, p, g):
    """The switches of :func:`clamped_integral`: the error and the integral."""
    g[0] = x[0] - p[1]
    g[1] = x[2]


@numba.njit
def clamped_integral_jacobian(t, x, p, jac):
    """:func:`clamped_integral`'s Jacobian on the integrating side (``x2' = -e``) wherever
    the state is: the Jacobian a solver keeps across the clamp, where the held side's row
    of ``x2`` is zero."""
    for i in range(3):
        for j in range(3):
            jac[i, j] = 0.0
    jac[0, 1] = 1.0
    jac[1, 0] = -p[0] * p[0]
    jac[2, 0] = -1.0
