"""numba dispatchers made on first use, not at import (issue 8, section 6: start-up).

``@njit(cache=True)`` here stands for ``@numba.njit(cache=True)``: it returns a
:class:`LazyDispatcher`, which makes numba's dispatcher the first time anything needs
it (a call from Python, numba typing a jitted caller that names it, or any of the
dispatcher's attributes) and hands everything to it from then on.  Making a cached
dispatcher is cheap but not free: numba's ``Dispatcher``, two ``inspect.signature`` calls
and its cache's locator (which creates a temporary file in the cache directory to check
that it is writable) took 8-9 ms of CPU and 24-31 ms wall for 32 functions on this
2-core machine under load.  The solver package alone has 32 of them, and a generated model
module 11 more; ``import lgdyn.simulation`` took 18 ms of CPU after ``eig`` before this,
12 ms after (``tools/startup_breakdown.py``).  A process that runs the solver through
lgdyn's own loader of its cached machine code (:mod:`lgdyn.core.solvers.native`) never
needs numba's dispatchers at all, so it never makes them.

numba's typing asks a global for its type through ``_numba_type_`` before anything else
(``numba.core.typing.typeof.typeof``), so a jitted caller that names a
:class:`LazyDispatcher` is compiled exactly as if it named the dispatcher: the
callee's type is ``types.Dispatcher`` of the real dispatcher, and its code is linked
in the same way.  A lazy callee does not enter its caller's cache key (numba keys a
function by its own byte code, closure and source file, not by the globals it calls).
With the JIT disabled (``NUMBA_DISABLE_JIT=1``), ``njit`` returns the Python function
itself, as ``numba.njit`` does.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

import numba

# lgdyn's cache locators (keyed by what a function can reach) are known to numba before
# any dispatcher is made: numba picks a function's locator when its dispatcher is made
from lgdyn.core import numba_cache as _numba_cache  # noqa: F401

#: Serialises making the dispatchers (making one compiles nothing).
_LOCK = threading.Lock()


class LazyDispatcher:
    """``numba.njit(**options)(py_func)``, made on first use (module docstring)."""

    #: numba's marker of an object that wraps a Python function (``bytecode.py``).
    __numba__ = "py_func"

    def __init__(self, py_func: Callable[..., Any], options: dict[str, Any]) -> None:
        self.py_func = py_func
        self.options = dict(options)
        self._made: Any = None
        self.__name__ = py_func.__name__
        self.__qualname__ = py_func.__qualname__
        self.__module__ = py_func.__module__
        self.__doc__ = py_func.__doc__
        self.__wrapped__ = py_func

    @property
    def made(self) -> Any:
        """numba's dispatcher if it has been made, else ``None`` (makes nothing)."""
        return self._made

    @property
    def dispatcher(self) -> Any:
        """numba's dispatcher, made now if it was not yet."""
        made = self._made
        if made is None:
            with _LOCK:
                if self._made is None:
                    self._made = numba.njit(**self.options)(self.py_func)
                made = self._made
        return made

    @property
    def _numba_type_(self) -> Any:
        """The type numba's typing gives the dispatcher (``types.Dispatcher``)."""
        return self.dispatcher._numba_type_

    def __call__(self, *arguments: Any, **keywords: Any) -> Any:
        # a call from Python costs 0.3-0.5 us more than numba's dispatcher's own (0.5-0.8
        # us); compiled callers never come here
        made = self._made
        if made is None:
            made = self.dispatcher
        return made(*arguments, **keywords)

    def __getattr__(self, name: str) -> Any:
        # only for what this object lacks: numba's dispatcher's public attributes
        # (signatures, overloads, stats, targetoptions, inspect_types, ...).  A private
        # name is not forwarded, so that a tool that probes every global for its own
        # marker (pytest's fixture collection asks for ``_pytestfixturefunction``) does
        # not make the dispatcher; numba itself reaches the dispatcher by its type
        # (``_numba_type_``)
        if name.startswith("_") or name in ("py_func", "options"):
            raise AttributeError(name)
        return getattr(self.dispatcher, name)

    def __reduce__(self) -> str:
        # pickled by reference, as the module-level global it is (as a function is)
        return self.__qualname__

    def __repr__(self) -> str:
        state = "made" if self._made is not None else "not made yet"
        return f"<LazyDispatcher {self.__module__}.{self.__qualname__} ({state})>"


def njit(**options: Any) -> Callable[[Callable[..., Any]], Any]:
    """``numba.njit(**options)``, made on first use (:class:`LazyDispatcher`); with the JIT
    disabled, the function itself."""
    def decorate(function: Callable[..., Any]) -> Any:
        if numba.config.DISABLE_JIT:  # type: ignore[attr-defined]
            return function
        return LazyDispatcher(function, options)

    return decorate
