"""numba's floor on a warm run: what loading cached machine code costs, and what could avoid it.

Each case runs in a fresh process (``--repeat`` times, the median reported), on a warm
cache, and times one step inside it with ``time.perf_counter``:

* ``import numba``: the import alone (every ``lgdyn`` command that loads a component
  pays it: the components' kernels are registered with numba at import);
* ``first cached cfunc, numba's path``: after ``import numba``, loading one small cfunc
  from numba's disk cache (``no_reset``) as numba does it (``LGDYN_NUMBA_FULL_LOAD=1``):
  it first sets up numba's compilation target (the CPU context, its codegen and every
  typing and lowering registry);
* ``second cached cfunc, numba's path``: the next load (``no_function``), the target
  already set up;
* ``first cached cfunc, light path``: the first load by lgdyn's default
  (:func:`lgdyn.core.solvers.signatures.light_cache_loads`: the CPU context, its codegen
  and numba's runtime, without the registries); the function called and its result
  checked;
* ``first cached cfunc, lgdyn's loader``: :func:`lgdyn.core.solvers.native.load_callback`
  (numba's index and key, the ELF's symbols checked, one MCJIT engine with numba's
  symbols), called and checked;
* ``llvmlite, numba's object code``: no numba target at all: the cached object code of
  ``no_reset`` read from numba's cache file, added to an llvmlite MCJIT engine, and
  called through ctypes; the result checked.

    python tools/startup_floor.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys

PRELUDE = """
import ctypes, time, json, sys
import numpy as np
start = time.perf_counter()
import numba
imported = time.perf_counter() - start
"""

CASES = {
    "import numba": "result = imported",
    "first cached cfunc, numba's path": """
import os
os.environ["LGDYN_NUMBA_FULL_LOAD"] = "1"
from lgdyn.core.solvers import signatures
start = time.perf_counter()
signatures.no_reset
result = time.perf_counter() - start
""",
    "second cached cfunc, numba's path": """
import os
os.environ["LGDYN_NUMBA_FULL_LOAD"] = "1"
from lgdyn.core.solvers import signatures
signatures.no_reset
start = time.perf_counter()
signatures.no_function
result = time.perf_counter() - start
""",
    "first cached cfunc, light path": """
import os
os.environ["LGDYN_NATIVE_LOAD"] = "0"
from lgdyn.core.solvers import signatures
start = time.perf_counter()
function = signatures.no_reset
x = np.arange(4.0); out = np.zeros(4); p = np.zeros(1)
double_p = ctypes.POINTER(ctypes.c_double)
function.ctypes(0.0, x.ctypes.data_as(double_p), p.ctypes.data_as(double_p), 0,
                out.ctypes.data_as(double_p), 4, 1)
result = time.perf_counter() - start
assert function.cache_hits == 1 and np.array_equal(out, x), (function.cache_hits, out)
""",
    "first cached cfunc, lgdyn's loader": """
from lgdyn.core.solvers import native, signatures
start = time.perf_counter()
function = native.load_callback(signatures._no_reset, signatures.RESET_SIGNATURE)
x = np.arange(4.0); out = np.zeros(4); p = np.zeros(1)
double_p = ctypes.POINTER(ctypes.c_double)
function.ctypes(0.0, x.ctypes.data_as(double_p), p.ctypes.data_as(double_p), 0,
                out.ctypes.data_as(double_p), 4, 1)
result = time.perf_counter() - start
assert np.array_equal(out, x), out
""",
    "llvmlite, numba's object code": """
import ctypes, pathlib, pickle
import llvmlite.binding as llvm
from lgdyn.core.solvers import signatures
start = time.perf_counter()
folder = pathlib.Path(signatures.__file__).parent / "__pycache__"
index = next(folder.glob("signatures._no_reset-*.nbi"))
with open(index, "rb") as stream:
    version = pickle.load(stream)
    stamp, overloads = pickle.loads(stream.read())
name = next(iter(overloads.values()))
with open(folder / name, "rb") as stream:
    libdata, fndesc = pickle.loads(stream.read())[:2]
library_name, kind, (object_code, shared_bitcode) = libdata
llvm.initialize_native_target()
llvm.initialize_native_asmprinter()
machine = llvm.Target.from_default_triple().create_target_machine()
engine = llvm.create_mcjit_compiler(llvm.parse_assembly(""), machine)
engine.add_object_file(llvm.ObjectFileRef.from_data(object_code))
engine.finalize_object()
address = engine.get_function_address(fndesc.llvm_cfunc_wrapper_name)
double_p = ctypes.POINTER(ctypes.c_double)
prototype = ctypes.CFUNCTYPE(None, ctypes.c_double, double_p, double_p, ctypes.c_ssize_t,
                             double_p, ctypes.c_ssize_t, ctypes.c_ssize_t)
function = prototype(address)
x = np.arange(4.0); out = np.zeros(4); p = np.zeros(1)
function(0.0, x.ctypes.data_as(double_p), p.ctypes.data_as(double_p), 0,
         out.ctypes.data_as(double_p), 4, 1)
result = time.perf_counter() - start
assert np.array_equal(out, x), out
""",
}


def run_case(body: str) -> float:
    code = PRELUDE + body + "\nprint(json.dumps(result))\n"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=False)
    if done.returncode:
        raise SystemExit(done.stderr[-3000:])
    return float(json.loads(done.stdout.splitlines()[-1]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    repeat = parser.parse_args().repeat
    for body in CASES.values():  # warm-up: numba's cache filled
        run_case(body)
    times: dict[str, list[float]] = {name: [] for name in CASES}
    for _ in range(repeat):
        for name, body in CASES.items():
            times[name].append(run_case(body))
    print(f"numba's floor, median of {repeat} fresh processes each (numba {_numba()})")
    print(f"{'case':34s} {'median [s]':>10s} {'min [s]':>8s}")
    for name, values in times.items():
        print(f"{name:34s} {statistics.median(values):10.3f} {min(values):8.3f}")


def _numba() -> str:
    import numba

    return str(numba.__version__)


if __name__ == "__main__":
    main()
