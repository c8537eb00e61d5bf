"""What a warm first ``simulate`` adds, span by span (issue 8, section 6).

In one fresh process per repetition (kernels cached): the eig-style work first (the
configuration loaded, ``lgdyn eig FILE`` run in the process), then ``lgdyn simulate FILE
--t-end T --json`` twice; the first simulate's time includes ``import lgdyn.simulation``
(which ``eig`` does not import), timed on its own too.  numba's and lgdyn's steps are
wrapped so that each reports its inclusive wall time (``time.perf_counter``), its CPU
time (``time.process_time``, the steadier figure on a loaded machine) and its count,
separately for the first and the second simulate; Python's garbage collections are timed
too (``gc.callbacks``), per generation.  Spans nest (each includes what it calls), so they
do not add up; ``simulate (the command)`` is the whole command, and *adds* is the first
command's time minus the second's (wall and CPU), each repetition's printed beside the
median.  The load average is printed in the header.

The spans, outermost first:

* ``pointer (C callback)``: ``codegen._pointer``, a model's C callback made (numba's
  ``cfunc``, loaded from its cache) or taken from the process's table;
* ``native loads``: lgdyn's own loader of cached machine code
  (:mod:`lgdyn.core.solvers.native`), where it is used;
* ``numba CPU context init``: ``CPUContext.__init__`` (numba's target context: its
  code generator, an LLVM target machine and an MCJIT engine);
* ``numba codegen init``: ``JITCPUCodegen.__init__`` alone;
* ``numba NRT init``: ``rtsys.initialize`` (numba's runtime: its symbols, and its atomic
  reference counts compiled by LLVM);
* ``numba cache load``: ``Cache._load_overload``, and inside it ``index read``
  (``_load_index``), ``data read + unpickle`` (``_load_data``) and ``rebuild``
  (``CompileResult._rebuild``: ``unserialize_library``, the object code added to the
  engine, and ``get_executable``);
* ``driver dispatch (run_batch)``: the call of numba's dispatcher of the driver, and
  inside it ``dispatcher type resolution`` (``_compile_for_args``: the arguments' types
  and the overload's look-up, its cache load included) and ``typeof`` (numba's
  ``typeof`` of one argument);
* ``watched history``: the compiled watched sums along the history (its dispatcher).

    python tools/startup_breakdown.py examples/somieski_nlg_nonlinear.toml [--repeat 3]
        [--baseline OTHER_CHECKOUT [--baseline-cache DIR]]

With ``--baseline``, another checkout (for example the tree before a change, exported
with ``git archive``) is probed in turn with this one (its ``src/`` first on
``PYTHONPATH``), in alternating order, so that both tables come from the same run.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys

PROBE = r'''
import contextlib, functools, io, json, sys, time
path, t_end = sys.argv[1], sys.argv[2]
SPANS = {}
PHASE = ["before"]

def record(name, wall, cpu):
    key = (PHASE[0], name)
    spent, used, count = SPANS.get(key, (0.0, 0.0, 0))
    SPANS[key] = (spent + wall, used + cpu, count + 1)

def wrap(owner, attribute, name):
    original = getattr(owner, attribute)
    @functools.wraps(original)
    def timed(*args, **kwargs):
        start, cpu = time.perf_counter(), time.process_time()
        try:
            return original(*args, **kwargs)
        finally:
            record(name, time.perf_counter() - start, time.process_time() - cpu)
    setattr(owner, attribute, timed)

import gc
COLLECTING = []
def collections(phase, info):
    if phase == "start":
        COLLECTING[:] = [time.perf_counter(), time.process_time()]
    elif COLLECTING:
        record(f"garbage collection (generation {info['generation']})",
               time.perf_counter() - COLLECTING[0], time.process_time() - COLLECTING[1])
gc.callbacks.append(collections)

import numba
import numba.core.caching as caching
import numba.core.codegen as codegen_module
import numba.core.compiler as compiler
import numba.core.cpu as cpu
import numba.core.dispatcher as dispatcher
import numba.core.typing.typeof as typeof_module
from numba.core.runtime import nrt
wrap(cpu.CPUContext, "__init__", "numba CPU context init")
wrap(codegen_module.JITCPUCodegen, "__init__", "numba codegen init")
wrap(type(nrt.rtsys), "initialize", "numba NRT init")
wrap(caching.Cache, "_load_overload", "numba cache load")
wrap(caching.IndexDataCacheFile, "_load_index", "  index read")
wrap(caching.IndexDataCacheFile, "_load_data", "  data read + unpickle")
wrap(compiler.CompileResult, "_rebuild", "  rebuild (unserialize, executable)")
wrap(codegen_module.CPUCodeLibrary, "_unserialize", "    unserialize_library")
wrap(dispatcher._DispatcherBase, "_compile_for_args", "dispatcher type resolution")
wrap(typeof_module, "typeof", "typeof (one argument)")
wrap(compiler, "compile_extra", "numba compile")
from lgdyn.cli.main import main
with contextlib.redirect_stdout(io.StringIO()):
    main(["eig", path])
PHASE[0] = "first"
start, cpu = time.perf_counter(), time.process_time()
import lgdyn.simulation  # the first simulate imports it: part of what it adds
imported = (time.perf_counter() - start, time.process_time() - cpu)
SPANS[("first", "import lgdyn.simulation")] = (imported[0], imported[1], 1)
from lgdyn.core.solvers import driver
from lgdyn.system import codegen
wrap(codegen, "_pointer", "pointer (C callback)")
wrap(driver, "run_batch", "driver dispatch (run_batch)")
try:
    from lgdyn.core.solvers import native
except ImportError:
    native = None
if native is not None:
    for name in getattr(native, "TIMED", ()):
        wrap(native, name, "native: " + name)
from lgdyn.system import codegen as _codegen
wrap(_codegen.CompiledSystem, "watched_history", "watched history")
outputs = []
for phase in ("first", "second"):
    PHASE[0] = phase
    printed = io.StringIO()
    start, cpu = time.perf_counter(), time.process_time()
    with contextlib.redirect_stdout(printed):
        main(["simulate", path, "--t-end", t_end, "--json"])
    spent, cpu = time.perf_counter() - start, time.process_time() - cpu
    if phase == "first":
        spent, cpu = spent + imported[0], cpu + imported[1]
    SPANS[(phase, "simulate (the command)")] = (spent, cpu, 1)
    outputs.append(printed.getvalue())
assert outputs[0] == outputs[1]
print(json.dumps([[phase, name, spent, used, count]
                  for (phase, name), (spent, used, count) in SPANS.items()
                  if phase != "before"]))
'''


Runs = list[dict[tuple[str, str], tuple[float, float, int]]]


def _probe(config: str, t_end: str, environment: dict[str, str]) -> dict[
        tuple[str, str], tuple[float, float, int]]:
    done = subprocess.run([sys.executable, "-c", PROBE, config, t_end], capture_output=True,
                          text=True, check=False, env=environment)
    if done.returncode:
        raise SystemExit(done.stderr[-3000:])
    rows = json.loads(done.stdout.splitlines()[-1])
    return {(phase, name): (spent, used, count) for phase, name, spent, used, count in rows}


def _table(title: str, runs: Runs) -> None:
    names = list(dict.fromkeys(name for run in runs for _, name in run))
    print(title)
    print(f"{'span':40s} {'first: wall':>11s} {'CPU [s]':>8s} {'n':>3s} "
          f"{'second: wall':>12s} {'CPU [s]':>8s} {'n':>3s}")
    for name in names:
        cells = []
        for phase in ("first", "second"):
            values = [run.get((phase, name), (0.0, 0.0, 0)) for run in runs]
            cells.append(f"{statistics.median(v[0] for v in values):{11 + len(phase) - 5}.4f} "
                         f"{statistics.median(v[1] for v in values):8.4f} "
                         f"{max(v[2] for v in values):3d}")
        print(f"{name:40s} {cells[0]} {cells[1]}")
    for column, label in ((0, "wall"), (1, "CPU")):
        adds = [run[("first", "simulate (the command)")][column]
                - run[("second", "simulate (the command)")][column] for run in runs]
        print(f"{'adds (first - second), ' + label + ' [s]':40s} {statistics.median(adds):11.4f}"
              f"   (each: {', '.join(f'{value:.4f}' for value in adds)})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config")
    parser.add_argument("--t-end", default="0.01")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--baseline", metavar="CHECKOUT",
                        help="another lgdyn checkout (its src/ goes first on PYTHONPATH), "
                             "probed in turn with this one, in the same run")
    parser.add_argument("--baseline-cache", metavar="DIR",
                        help="the baseline's LGDYN_CACHE_DIR (default: this one's)")
    options = parser.parse_args()
    variants = {"this tree": dict(os.environ)}
    if options.baseline:
        environment = dict(os.environ)
        source = os.path.join(os.path.abspath(options.baseline), "src")
        environment["PYTHONPATH"] = os.pathsep.join(
            [source, *filter(None, [os.environ.get("PYTHONPATH")])])
        if options.baseline_cache:
            environment["LGDYN_CACHE_DIR"] = options.baseline_cache
        variants = {f"baseline ({options.baseline})": environment, **variants}
    runs: dict[str, Runs] = {name: [] for name in variants}
    loads = []
    for repetition in range(options.repeat + 1):  # the first fills the caches, not counted
        order = list(variants) if repetition % 2 == 0 else list(reversed(variants))
        for name in order:  # interleaved, in alternating order
            loads.append(os.getloadavg()[0])
            runs[name].append(_probe(options.config, options.t_end, variants[name]))
    for name in variants:
        _table(f"{name}: {options.config}, --t-end {options.t_end}: medians of "
               f"{options.repeat} fresh processes (spans nest); load average "
               f"{min(loads):.2f}-{max(loads):.2f}", runs[name][1:])
        print()


if __name__ == "__main__":
    main()
