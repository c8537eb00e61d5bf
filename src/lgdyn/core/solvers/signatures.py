"""C signatures, codes and the do-nothing callbacks of the solver package.

Every model function is a numba ``cfunc`` on raw pointers, so the
integrator compiles once for all models and is cached on disk (a numba
first-class function type is keyed by its signature only).  ``n`` is the
number of states, ``n_p`` the length of the parameter vector.

========================  ==============================================  ===========
callback                  C signature                                     writes
========================  ==============================================  ===========
right-hand side           ``rhs(t, x*, p*, dx*, n, n_p)``                  ``n``
Jacobian                  ``jac(t, x*, p*, J*, n, n_p)``                   ``n*n``, row by row
event functions           ``events(t, x*, p*, g*, n, n_p)``                ``k``
reset                     ``reset(t, x*, p*, index, x_new*, n, n_p)``      ``n``
sampled-data update       ``update(t, x*, p*, x_new*, n, n_p)``            ``n``
watched outputs           ``outputs(t, x*, p*, y*, n, n_p)``               ``m``
time events               ``times(t, x*, p*, tau*, n, n_p)``               ``k``
========================  ==============================================  ===========

With the JIT disabled (``NUMBA_DISABLE_JIT=1``, for coverage) numba still
compiles a ``cfunc``, which then cannot call the uncompiled functions of its
body.  :func:`callback` is ``numba.cfunc`` with the JIT on and, with it off,
wraps the same Python source in a :class:`PythonCallback`, which the
uncompiled driver calls with its arrays' ``ctypes`` objects.  A callback's body
views its pointers with :data:`carray`.

The do-nothing callbacks ``no_function`` and ``no_reset`` are made when first
asked for (module ``__getattr__``), never at import.
"""

from __future__ import annotations

import ctypes
import functools
import os
import sys
from collections.abc import Callable
from typing import Any

import numba
import numpy as np
from numba import types

_F = types.float64
_P = types.CPointer(types.float64)
_I = types.intp

#: ``rhs(t, x*, p*, dx*, n, n_p)``: writes ``dx = f(t, x; p)``.
RHS_SIGNATURE = types.void(_F, _P, _P, _P, _I, _I)
#: ``jac(t, x*, p*, J*, n, n_p)``: writes ``J[i, j] = d f_i / d x_j`` row by row.
JACOBIAN_SIGNATURE = RHS_SIGNATURE
#: ``events(t, x*, p*, g*, n, n_p)``: writes the ``k`` event values; an event
#: occurs where one changes sign (its sign is that of ``g < 0``).
EVENT_SIGNATURE = RHS_SIGNATURE
#: ``reset(t, x*, p*, index, x_new*, n, n_p)``: the state after event ``index``.
RESET_SIGNATURE = types.void(_F, _P, _P, _I, _P, _I, _I)
#: ``update(t, x*, p*, x_new*, n, n_p)``: the state after a sampling instant.
UPDATE_SIGNATURE = RHS_SIGNATURE
#: ``outputs(t, x*, p*, y*, n, n_p)``: the ``m`` watched output signals.
OUTPUT_SIGNATURE = RHS_SIGNATURE
#: ``times(t, x*, p*, tau*, n, n_p)``: the ``k`` times of the model's time events
#: (discontinuities at known times), called once per run at ``t = 0``.
TIME_EVENT_SIGNATURE = RHS_SIGNATURE

# Run status.
OK, DIVERGED, FAILED, STOPPED = 0, 1, 2, 3
STATUS_NAMES = ("ok", "diverged", "failed", "stopped")

# Why a run ended.
REASON_NONE = 0
REASON_STEP_UNDERFLOW = 1
REASON_STEP_BUDGET = 2
REASON_NORM_LIMIT = 3
REASON_NON_FINITE = 4
REASON_TERMINAL_EVENT = 5
REASON_EXTREMA = 6
REASON_BLOW_UP = 7
REASON_NAMES = ("", "step-size underflow", "step budget used up", "state norm beyond its limit",
                "non-finite state", "terminal event", "extremum count reached", "blow-up")

# What an event does when it occurs.
LOCATE = 0     # record its time only; the step is not cut
SWITCH = 1     # a discontinuity of the right-hand side: the step ends there
RESET = 2      # the step ends there and ``reset`` gives the new state
TERMINATE = 3  # the step ends there and the run stops (status ``stopped``)
ACTION_NAMES = ("locate", "switch", "reset", "terminate")

# Which sign changes count.
EITHER, RISING, FALLING = 0, 1, -1

# Methods and step-size controllers.
DOPRI5, RADAU5 = 0, 1
METHOD_NAMES = ("dopri5", "radau5")
INTEGRAL, PI, PREDICTIVE = 0, 1, 2
CONTROLLER_NAMES = ("integral", "pi", "predictive")


_DOUBLE_POINTER = ctypes.POINTER(ctypes.c_double)


class PythonCallback:
    """A solver callback that runs its Python source (the JIT disabled; see the module docstring).

    The uncompiled driver passes ``array.ctypes`` where the compiled one passes a
    pointer; each becomes a typed ``double*`` to the same memory, so that
    ``carray(pointer, shape)`` in the body is a view of the driver's array
    and what the body writes lands there.  Every pointer of the signatures points
    to float64.
    """

    def __init__(self, function: Callable[..., Any]) -> None:
        self.function = function
        functools.update_wrapper(self, function)

    def __call__(self, *arguments: Any) -> Any:
        return self.function(*(argument.data_as(_DOUBLE_POINTER)
                               if hasattr(argument, "data_as") else argument
                               for argument in arguments))


def _view(pointer: Any, shape: tuple[int, ...]) -> Any:
    """The array of ``shape`` at a :class:`PythonCallback`'s typed pointer (no copy)."""
    return np.ctypeslib.as_array(pointer, shape)


#: ``numba.carray`` itself (so a compiled callback is the same code); with the JIT
#: disabled, :func:`_view`, ten times faster than ``numba.carray`` run as Python.
carray: Any = _view if numba.config.DISABLE_JIT else numba.carray  # type: ignore[attr-defined]


#: Set (to anything but ``0``) to load lgdyn's cached machine code by numba's own path,
#: which first loads every one of numba's typing and lowering registries
#: (:func:`light_cache_loads`).
FULL_LOAD_VARIABLE = "LGDYN_NUMBA_FULL_LOAD"
#: The numba releases (major, minor) whose private loading path the light loads were
#: checked against (the whole test suite); any other release keeps numba's own path.
LIGHT_LOAD_RELEASES = ((0, 68),)


def _light_load(cache: Any) -> bool:
    """Whether numba's disk cache ``cache`` holds lgdyn's own serial code.

    Its Python function lives in an lgdyn module (the package's, or a generated
    kernel module ``lgdyn_system_*``) and is not compiled ``parallel=True`` (a parallel
    function's dispatcher is left to numba's own path).
    """
    function = getattr(cache, "_py_func", None)
    module = getattr(function, "__module__", None) or ""
    if not module.startswith("lgdyn"):
        return False
    compiled = sys.modules[module].__dict__.get(getattr(function, "__name__", ""), None) \
        if module in sys.modules else None
    options = getattr(compiled, "targetoptions", None) or {}
    return not options.get("parallel", False)


def light_cache_loads() -> bool:
    """Let numba load lgdyn's cached machine code without first loading all its registries.

    numba's ``Cache.load_overload`` calls ``target_context.refresh()`` before every load
    from its disk cache.  The first refresh in a process imports and installs every
    typing and lowering registry numba has (0.5-0.6 s on an idle machine, most of the
    cost of a warm ``lgdyn simulate`` beyond ``lgdyn eig``); a load itself needs none
    of them: it maps the cached object code, and the compiler, which does need them,
    refreshes them itself whenever something is compiled.  For lgdyn's own serial
    functions (:func:`_light_load`) this replaces that refresh by what loading does
    need: the NRT (numba's runtime, whose symbols the object code links to) and the
    typing of first-class function values (``numba.experimental.function_type``, by
    which the driver takes the C callbacks).  Everything else, a cache miss, a parallel
    function, any code outside lgdyn, keeps numba's own path.

    Installed once per process, when numba has the private methods this relies on
    (checked on numba 0.68, :data:`LIGHT_LOAD_RELEASES`; any other release keeps numba's own
    path); ``$LGDYN_NUMBA_FULL_LOAD`` set keeps numba's own path.
    Returns whether it is installed.
    """
    import numba.core.caching as caching

    cache_class = caching.Cache
    original = cache_class.load_overload
    if getattr(original, "lgdyn_light", False):
        return True
    if os.environ.get(FULL_LOAD_VARIABLE, "0") not in ("", "0"):
        return False
    if tuple(int(part) for part in numba.__version__.split(".")[:2]) not in LIGHT_LOAD_RELEASES:
        return False  # a release not checked: numba's own path
    if not (hasattr(cache_class, "_load_overload")
            and hasattr(cache_class, "_guard_against_spurious_io_errors")):
        return False  # another numba: its own path
    from numba.core.runtime import nrt

    def load_overload(self: Any, sig: Any, target_context: Any) -> Any:
        if not _light_load(self):
            return original(self, sig, target_context)
        import numba.experimental.function_type  # noqa: F401  (typeof of a cfunc value)

        nrt.rtsys.initialize(target_context)
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)
        return None  # an I/O error swallowed by the guard: a miss, as numba's own

    load_overload.lgdyn_light = True  # type: ignore[attr-defined]
    cache_class.load_overload = load_overload  # type: ignore[method-assign]
    return True


light_cache_loads()


def callback(signature: Any, **options: Any) -> Callable[[Callable[..., Any]], Any]:
    """``numba.cfunc(signature, **options)``; with the JIT disabled, :class:`PythonCallback`.

    A cached callback (``cache=True``) found in numba's disk cache is loaded by lgdyn's own
    loader where it can (:func:`lgdyn.core.solvers.native.load_callback`: a
    :class:`~lgdyn.core.solvers.native.NativeCallback`, which numba's dispatchers take as they
    take a ``cfunc``), without setting up numba's compilation target; else numba compiles or
    loads it.

    The choice is made once, when the callback is made (numba reads
    ``NUMBA_DISABLE_JIT`` when it is imported).
    """
    if numba.config.DISABLE_JIT:  # type: ignore[attr-defined]
        return PythonCallback
    if not options.get("cache", False):
        return numba.cfunc(signature, **options)

    def cached(function: Callable[..., Any]) -> Any:
        from lgdyn.core.solvers import native

        loaded = native.load_callback(function, signature)
        return loaded if loaded is not None else numba.cfunc(signature, **options)(function)

    return cached


def _no_function(t, x_ptr, p_ptr, out_ptr, n, n_p):
    """Writes nothing: no Jacobian, no events, no update or no outputs."""


def _no_reset(t, x_ptr, p_ptr, index, out_ptr, n, n_p):
    """Leaves the state as it is."""
    x = carray(x_ptr, (n,))
    out = carray(out_ptr, (n,))
    for i in range(n):
        out[i] = x[i]


#: The do-nothing callbacks, by name: ``no_function`` (:data:`RHS_SIGNATURE`) and
#: ``no_reset`` (:data:`RESET_SIGNATURE`), made on first use (:func:`__getattr__`).
_DO_NOTHING: dict[str, tuple[Any, Callable[..., None]]] = {
    "no_function": (RHS_SIGNATURE, _no_function), "no_reset": (RESET_SIGNATURE, _no_reset)}


@functools.cache
def _do_nothing(name: str) -> Any:
    signature, function = _DO_NOTHING[name]
    return callback(signature, cache=True)(function)


def __getattr__(name: str) -> Any:
    """``no_function`` and ``no_reset``, compiled (or loaded from numba's cache) when first
    asked for, not at import (PEP 562): a process that never solves, or solves without
    them, pays nothing for them, and the first of numba's loads, which sets up its
    compilation target (about 0.6 s), comes with the first run that needs compiled code."""
    if name in _DO_NOTHING:
        return _do_nothing(name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def array_cfunc(function: Callable[..., None], rows: int | None = None) -> Any:
    """A pointer cfunc of :data:`RHS_SIGNATURE` from a jitted ``function(t, x, p, out)``.

    ``out`` has ``n`` entries, or ``rows`` (events, outputs), or with
    ``rows=-1`` is the ``(n, n)`` Jacobian.
    """
    if rows is None:
        def pointer(t, x_ptr, p_ptr, out_ptr, n, n_p):
            function(t, carray(x_ptr, (n,)), carray(p_ptr, (n_p,)),
                     carray(out_ptr, (n,)))
    elif rows == -1:
        def pointer(t, x_ptr, p_ptr, out_ptr, n, n_p):
            function(t, carray(x_ptr, (n,)), carray(p_ptr, (n_p,)),
                     carray(out_ptr, (n, n)))
    else:
        count = int(rows)

        def pointer(t, x_ptr, p_ptr, out_ptr, n, n_p):
            function(t, carray(x_ptr, (n,)), carray(p_ptr, (n_p,)),
                     carray(out_ptr, (count,)))

    return callback(RHS_SIGNATURE)(pointer)


def reset_cfunc(function: Callable[..., None]) -> Any:
    """A reset cfunc from a jitted ``function(t, x, p, index, x_new)`` on arrays."""

    def pointer(t, x_ptr, p_ptr, index, out_ptr, n, n_p):
        function(t, carray(x_ptr, (n,)), carray(p_ptr, (n_p,)), index,
                 carray(out_ptr, (n,)))

    return callback(RESET_SIGNATURE)(pointer)
