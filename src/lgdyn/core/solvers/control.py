"""Step-size control, apart from any method: the error norm and the next step's factor.

A method gives an error estimate ``e`` of order ``q`` (its error constant
behaves as ``h^(q+1)``); the controller turns the weighted norm

    err = sqrt(mean((e_i / (atol + rtol max(|x_i|, |x_new,i|)))^2))

(Hairer, Norsett & Wanner, *Solving ODEs I*, 2nd ed., eq II.4.11) into the
factor on the step size, ``h_new = factor h``, the step being accepted when
``err <= 1``.  With ``k = 1 / (q + 1)``:

* ``INTEGRAL``: ``factor = safety err^-k`` (ibid. eq II.4.13);
* ``PI``: ``factor = safety err^-(k - 0.75 beta) err_old^beta``, beta = 0.04,
  the stabilised controller of Hairer's DOPRI5 code (ibid. section IV.2,
  Gustafsson's PI control);
* ``PREDICTIVE``: Gustafsson's predictive controller, ``factor = safety
  min(1, (h / h_old) (err_old / err)^k) err^-k`` after an accepted step
  (Hairer & Wanner, *Solving ODEs II*, 2nd ed., eq IV.8.25), for the implicit
  method.

The factor is clipped to ``[minimum, maximum]``; after a rejection it is
at most 1.
"""

from __future__ import annotations

import math

from lgdyn.core.lazy_jit import njit as lazy_njit
from lgdyn.core.solvers.signatures import INTEGRAL, PI

PI_BETA = 0.04


@lazy_njit(cache=True)
def error_norm(error, x, x_new, rtol, atol):
    """Weighted RMS norm of the error estimate ``error``."""
    n = error.size
    total = 0.0
    for i in range(n):
        scale = atol + rtol * max(abs(x[i]), abs(x_new[i]))
        total += (error[i] / scale) ** 2
    return math.sqrt(total / n)


@lazy_njit(cache=True)
def step_factor(controller, err, err_old, h, h_old, exponent, safety, minimum,
                maximum, accepted):
    """The factor on ``h`` after a step of error norm ``err`` (see the module docstring).

    ``err_old`` and ``h_old`` are those of the last accepted step (``<= 0``:
    none yet); ``exponent`` is ``1 / (q + 1)``.
    """
    if err == 0.0:
        return maximum if accepted else 1.0
    if not accepted or controller == INTEGRAL or err_old <= 0.0 or h_old <= 0.0:
        factor = safety * err ** -exponent
    elif controller == PI:
        factor = safety * err ** -(exponent - 0.75 * PI_BETA) * err_old ** PI_BETA
    else:
        predicted = (h / h_old) * (err_old / err) ** exponent
        factor = safety * min(1.0, predicted) * err ** -exponent
    factor = min(maximum, max(minimum, factor))
    if not accepted:
        factor = min(factor, 1.0)
    return factor


@lazy_njit(cache=True)
def initial_step(x, f, rtol, atol, t_span):
    """A first step, ``0.01 |x| / |f|`` in the weighted norm (ibid. I, II.4), within the span."""
    n = x.size
    d0 = 0.0
    d1 = 0.0
    for i in range(n):
        scale = atol + rtol * abs(x[i])
        d0 += (x[i] / scale) ** 2
        d1 += (f[i] / scale) ** 2
    d0 = math.sqrt(d0 / n)
    d1 = math.sqrt(d1 / n)
    h = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    if t_span > 0.0:
        h = min(h, t_span)
    return h
