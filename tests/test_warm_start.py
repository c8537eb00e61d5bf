"""A warm ``lgdyn simulate`` compiles nothing and loads its machine code without numba's target
(issue 8, 6).

A fresh process runs ``lgdyn simulate examples/somieski_nlg.toml --t-end 0.01 --json``
on the same kernel cache (the suite's; ``tests/test_simulate_general.py`` simulates the
same file and ``examples/somieski_blocks.toml``, the same diagram, so the suite compiles
this kernel once).  It counts, by wrapping numba's own functions, its loads from
numba's disk cache (hits and misses), its compilations
(``numba.core.compiler.compile_extra``) and the refreshes of numba's target context
(the one-time set-up of its typing and lowering registries that dominated a warm run).

First this process runs the same command (compiling the kernel if the cache lacks it,
else loading it, as the suite's other simulates of the file do).  The fresh process,
warm, must then load every function from the cache (hits, no miss), compile nothing,
never refresh numba's registries (:func:`lgdyn.core.solvers.signatures.light_cache_loads`),
and print the same JSON to the last bit, on numba's path (``LGDYN_NATIVE_LOAD=0``); by
default (:mod:`lgdyn.core.solvers.native`) it must also never set up numba's runtime,
load nothing by numba's path, run the loops through lgdyn's loader (no fallback), make
none of numba's dispatchers (:mod:`lgdyn.core.lazy_jit`), never import ``numpy.ma`` and
print the same JSON.  A kernel whose generated source or cache key
changed between processes, a callback made anew in every process, a load that falls back
to numba's path, or loaded code that computes something else, each fails it.  (The
light path against numba's own, ``LGDYN_NUMBA_FULL_LOAD=1``: the same JSON, checked by
hand on this file and on ``somieski_nlg_nonlinear.toml``; ``tools/startup_floor.py``.)
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from lgdyn.cli.main import main

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "somieski_nlg.toml"

PROBE = """
import contextlib, io, json, sys
import numba.core.base as base
import numba.core.caching as caching
import numba.core.compiler as compiler

counts = {"hits": 0, "misses": 0, "compiles": 0, "refreshes": 0}
load, compile_extra, refresh = (caching.Cache._load_overload, compiler.compile_extra,
                                base.BaseContext.refresh)

def counted_load(self, sig, target_context):
    result = load(self, sig, target_context)
    counts["hits" if result is not None else "misses"] += 1
    return result

def counted_compile(*args, **kwargs):
    counts["compiles"] += 1
    return compile_extra(*args, **kwargs)

def counted_refresh(self):
    counts["refreshes"] += 1
    return refresh(self)

from numba.core.runtime import nrt
runtimes, runtime_init = [0], type(nrt.rtsys).initialize

def counted_runtime(self, *args, **kwargs):
    runtimes[0] += 1
    return runtime_init(self, *args, **kwargs)

caching.Cache._load_overload = counted_load
compiler.compile_extra = counted_compile
base.BaseContext.refresh = counted_refresh
type(nrt.rtsys).initialize = counted_runtime
from lgdyn.cli.main import main
from lgdyn.core.solvers import native
printed = io.StringIO()
with contextlib.redirect_stdout(printed):
    status = main(["simulate", sys.argv[1], "--t-end", "0.01", "--json"])
counts["runtime inits"] = runtimes[0]
counts.update({"native " + key: value for key, value in native.COUNTS.items()})
# the solver's and the model's numba dispatchers made (lgdyn.core.lazy_jit), and numpy.ma
from lgdyn.core.lazy_jit import LazyDispatcher
counts["dispatchers made"] = sum(
    1 for name, module in list(sys.modules.items()) if name.startswith("lgdyn")
    for value in list(vars(module).values())
    if isinstance(value, LazyDispatcher) and value.made is not None)
counts["numpy.ma imported"] = int("numpy.ma" in sys.modules)
print(json.dumps({"status": status, "counts": counts, "printed": printed.getvalue()}))
"""


def _warm_process(**variables: str) -> dict[str, object]:
    environment = dict(os.environ)
    environment.pop("LGDYN_NUMBA_FULL_LOAD", None)
    environment.pop("LGDYN_NATIVE_LOAD", None)
    environment.update(variables)
    done = subprocess.run([sys.executable, "-c", PROBE, str(EXAMPLE)], capture_output=True,
                          text=True, check=False, env=environment, timeout=1200)
    assert done.returncode == 0, done.stderr[-3000:]
    return dict(json.loads(done.stdout.splitlines()[-1]))


def test_a_warm_second_process_loads_everything_from_the_cache_and_compiles_nothing(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", str(EXAMPLE), "--t-end", "0.01", "--json"]) == 0
    here = capsys.readouterr().out
    assert json.loads(here)["status"] == "ok"
    # numba's own path (lgdyn's loader off): every function a hit, no registry refreshed
    light = _warm_process(LGDYN_NATIVE_LOAD="0")
    counts = light["counts"]
    assert isinstance(counts, dict)
    assert light["status"] == 0
    assert counts["misses"] == 0 and counts["compiles"] == 0, counts
    # the model's C callbacks, the watched history and the driver at least
    assert counts["hits"] >= 4, counts
    assert counts["refreshes"] == 0, counts  # numba's registries never loaded
    assert counts["native callbacks"] == counts["native loops"] == 0, counts
    assert counts["dispatchers made"] >= 2, counts  # numba's path makes the ones it calls
    assert light["printed"] == here  # the same numbers, to the last bit
    # the default, lgdyn's loader (core/solvers/native.py): numba's cache loads skipped
    # (the first run of the suite on this kernel compiles the loop's C entry, once; the
    # probe, after it, must find everything cached)
    native = _warm_process()
    counts = native["counts"]
    assert isinstance(counts, dict)
    assert native["status"] == 0
    # numba's runtime never set up (its LLVM module compiled), nothing compiled
    assert counts["compiles"] == 0 and counts["runtime inits"] == 0, counts
    assert counts["hits"] == counts["misses"] == 0, counts  # nothing by numba's path
    # the model's callbacks, the do-nothing callbacks and the loops (driver, watched sums)
    assert counts["native callbacks"] >= 4 and counts["native loops"] >= 2, counts
    assert counts["native fallbacks"] == 0, counts
    # start-up: no numba dispatcher made (the loaded code needs none), numpy.ma never
    # imported (numba's typeof of an array imports it; the loader types arrays itself)
    assert counts["dispatchers made"] == 0, counts
    assert counts["numpy.ma imported"] == 0, counts
    assert native["printed"] == here  # the same numbers, to the last bit
