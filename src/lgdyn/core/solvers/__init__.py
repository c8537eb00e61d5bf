"""Compiled, batched ODE solvers with separate step control and events (unit-free).

Pieces (as in diffrax, each its own module):

* methods: :mod:`.dopri5`, the explicit Dormand-Prince 5(4) pair for
  non-stiff models; :mod:`.radau5`, the implicit Radau IIA method of order 5
  for stiff ones, with the model's exact Jacobian;
* :mod:`.control`: the error norm and the step-size controllers (integral,
  PI, predictive);
* :mod:`.events`: crossings and extrema on a step's dense output;
* :mod:`.driver`: the loop that joins them, compiled once for every model
  compiled once for every model; :func:`solve` is its Python face and runs
  slices of a batch on threads (the loop holds no GIL).

Model interface (C signatures in :mod:`.signatures`; ``n`` states, ``n_p``
parameters; pointers to float64):

* right-hand side ``rhs(t, x*, p*, dx*, n, n_p)`` writes ``dx = f(t, x; p)``;
* Jacobian ``jac(t, x*, p*, J*, n, n_p)`` writes the ``n x n``
  ``J[i, j] = d f_i / d x_j`` row by row (for Radau IIA; without one it
  differences ``rhs``);
* event functions ``events(t, x*, p*, g*, n, n_p)`` write ``k`` values; an
  event occurs where one changes sign, in the direction given per event
  (``RISING``, ``FALLING``, ``EITHER``), and then acts as given per event:
  ``LOCATE`` (record its time), ``SWITCH`` (a discontinuity of ``rhs``: the
  step ends there), ``RESET`` (the state becomes ``reset``'s) or
  ``TERMINATE`` (the run ends, status ``stopped``);
* reset ``reset(t, x*, p*, index, x_new*, n, n_p)`` writes the state after
  event ``index``;
* sampled-data update ``update(t, x*, p*, x_new*, n, n_p)`` writes the state
  after each sampling instant ``t = k T`` (``k = 0, 1, ...``); discrete states
  live in ``x`` with zero derivative in ``rhs``;
* watched outputs ``outputs(t, x*, p*, y*, n, n_p)`` write ``m`` signals whose
  extrema (like those of chosen states) are found on the dense solution;
* time events ``times(t, x*, p*, tau*, n, n_p)`` write ``k`` times of
  discontinuities (a brake's onset, a pulse's corners), read once per run:
  steps end just before each and the run restarts just after it.

:func:`~.signatures.array_cfunc` and :func:`~.signatures.reset_cfunc` make
these from jitted functions on arrays.
"""

# first: numba must know lgdyn's cache locators before any cached function is decorated
from lgdyn.core import numba_cache as _numba_cache  # noqa: F401
from lgdyn.core.solvers.signatures import (
    ACTION_NAMES,
    DIVERGED,
    EITHER,
    EVENT_SIGNATURE,
    FAILED,
    FALLING,
    JACOBIAN_SIGNATURE,
    LOCATE,
    OK,
    OUTPUT_SIGNATURE,
    REASON_NAMES,
    RESET,
    RESET_SIGNATURE,
    RHS_SIGNATURE,
    RISING,
    STATUS_NAMES,
    STOPPED,
    SWITCH,
    TERMINATE,
    TIME_EVENT_SIGNATURE,
    UPDATE_SIGNATURE,
    array_cfunc,
    reset_cfunc,
)
from lgdyn.core.solvers.solve import Events, SampledData, Solution, TimeEvents, Watch, solve

__all__ = [
    "ACTION_NAMES", "DIVERGED", "EITHER", "EVENT_SIGNATURE", "FAILED", "FALLING",
    "JACOBIAN_SIGNATURE", "LOCATE", "OK", "OUTPUT_SIGNATURE", "REASON_NAMES", "RESET",
    "RESET_SIGNATURE", "RHS_SIGNATURE", "RISING", "STATUS_NAMES", "STOPPED", "SWITCH",
    "TERMINATE", "TIME_EVENT_SIGNATURE", "UPDATE_SIGNATURE", "Events", "SampledData",
    "Solution", "TimeEvents", "Watch",
    "array_cfunc", "reset_cfunc", "solve",
]
