"""numba dispatchers made on first use (lgdyn.core.lazy_jit, issue 8 section 6: start-up).

A jitted caller that names a lazy function must compile as if it named numba's dispatcher
(numba types the global through ``_numba_type_``), and give the same numbers; nothing is
made before something needs it.  Cheap: two small uncached functions compile here.  That
a warm ``simulate`` by lgdyn's loader makes none of the solver's dispatchers is checked in
a fresh process by ``tests/test_warm_start.py``.
"""

from __future__ import annotations

import pickle

import numba
import numpy as np
import pytest

from lgdyn.core import lazy_jit
from lgdyn.core.lazy_jit import LazyDispatcher

pytestmark = pytest.mark.skipif(numba.config.DISABLE_JIT,
                                reason="with the JIT disabled, njit returns the function")


@lazy_jit.njit()
def _weighted(x, weights):
    total = 0.0
    for i in range(x.size):
        total += weights[i] * x[i] * x[i]
    return total


@numba.njit
def _caller(x, weights):
    # names the lazy function: numba must type it as the dispatcher and link its code
    return _weighted(x, weights) + 1.0


@lazy_jit.njit()
def _unused(x):
    return x


def test_a_jitted_caller_compiles_against_a_lazy_function_and_makes_it_then() -> None:
    x, weights = np.array([1.0, 2.0, 3.0]), np.array([0.5, 0.25, 2.0])
    assert isinstance(_weighted, LazyDispatcher)
    assert _unused.made is None  # never needed: never made
    assert _caller(x, weights) == pytest.approx(0.5 + 1.0 + 18.0 + 1.0, rel=0, abs=0)
    assert _weighted.made is not None  # numba's typing of the caller made it
    assert _weighted.made.py_func is _weighted.py_func
    # called from Python: numba's dispatcher, the same number as the plain function
    assert _weighted(x, weights) == _weighted.py_func(x, weights) == 19.5
    # numba's own attributes come from the dispatcher
    assert len(_weighted.signatures) >= 1
    assert _unused.made is None
    assert "not made yet" in repr(_unused) and "made" in repr(_weighted)


def test_a_lazy_function_keeps_its_name_and_pickles_by_reference() -> None:
    assert _unused.__name__ == "_unused" and _unused.__module__ == __name__
    assert _unused.__wrapped__ is _unused.py_func
    assert pickle.loads(pickle.dumps(_unused)) is _unused
    assert _unused.made is None  # neither made it
    # a private name is never forwarded (pytest asks every global for its fixture marker)
    with pytest.raises(AttributeError):
        _unused._pytestfixturefunction  # noqa: B018
    with pytest.raises(AttributeError):
        _unused.__no_such_dunder__  # noqa: B018
    assert _unused.made is None


def test_with_the_jit_disabled_the_function_is_returned_as_it_is(
        monkeypatch: pytest.MonkeyPatch) -> None:
    def plain(x):
        return x + 1

    monkeypatch.setattr(numba.config, "DISABLE_JIT", True)
    assert lazy_jit.njit(cache=True)(plain) is plain
