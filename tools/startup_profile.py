"""Where a warm ``lgdyn simulate`` spends its time: spans of one run, in this process.

Runs ``lgdyn simulate CONFIG --t-end T`` (or, with ``--eig``, ``lgdyn eig CONFIG``)
through :func:`lgdyn.cli.main.main` in this process, after wrapping the steps it
goes through so that each reports its wall time (``time.perf_counter``), inclusive
of what it calls, and how often it ran.  The spans:

* ``import lgdyn.cli.main``, ``load config`` (the TOML file and pint's registry),
  ``import lgdyn.simulation``, ``simulate``, ``history to JSON/text``;
* inside ``simulate``: ``time_domain`` (the diagram and its compiled kernels'
  module: ``generate`` the source, ``load module``), the C callbacks
  (``pointer``), ``solve``, and in it the driver's first call (``run_batch``);
* numba's one-time set-up of its compilation target (``numba target init``: the
  first ``BaseContext.refresh`` of the CPU target and of its typing context; absent
  where lgdyn's lighter loading skips it: :func:`lgdyn.core.solvers.signatures.light_cache_loads`,
  ``LGDYN_NUMBA_FULL_LOAD=1`` to compare), the loads from its disk cache
  (``numba cache load``, hits and misses counted), and
  any compilation (``numba compile``, ``compile_extra``).

Spans nest, so they do not add up; ``total`` is the whole run from the first
import.  Use a warm cache (run it once first) to see a warm run.

    python tools/startup_profile.py examples/somieski_nlg_nonlinear.toml [--t-end 0.01]

Measured 2026-12-17 on the shared 2-core machine (load average 13-16, so every wall
time is 3-5x an idle machine's; the proportions are what matter), warm caches,
``--t-end 0.01``, before (03cf577) and after this tool's branch:

=================================  ==========  ==========
span [s]                           before      after
=================================  ==========  ==========
import numba (``eig`` pays it too)  2.4-2.6     2.2-2.9
import lgdyn.simulation            6.3-7.4     1.9-2.9
numba target init (registries)     2.3         0 (light loads)
numba cache loads (count)          11          8
simulate (the call)                0.5-0.6     1.5 (the loads moved here)
to_xarray without ``--out``        ~2 (dask)   0
=================================  ==========  ==========

The steadier comparison, interleaved in one run (``benchmarks/bench_startup.py``'s part
2, medians of 3): the first ``simulate`` command in a process that ran ``eig`` first took
9.49 s before, 5.13 s with the lazy loads alone (``LGDYN_NUMBA_FULL_LOAD=1``) and 2.47 s
with the light loads; the second took 0.16-0.18 s in each.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import sys
import time
from collections.abc import Callable
from typing import Any

SPANS: dict[str, list[float]] = {}
COUNTS: dict[str, int] = {}


def _record(name: str, seconds: float) -> None:
    SPANS.setdefault(name, []).append(seconds)


def _wrap(owner: Any, attribute: str, name: str,
          after: Callable[[Any], None] | None = None) -> None:
    """Replace ``owner.attribute`` by a wrapper that records its wall time under ``name``."""
    original = getattr(owner, attribute)

    @functools.wraps(original)
    def timed(*args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        try:
            result = original(*args, **kwargs)
        finally:
            _record(name, time.perf_counter() - start)
        if after is not None:
            after(result)
        return result

    setattr(owner, attribute, timed)


def _count_hits(result: Any) -> None:
    key = "numba cache hits" if result is not None else "numba cache misses"
    COUNTS[key] = COUNTS.get(key, 0) + 1


def _first_refresh(owner: Any, name: str) -> None:
    """Time the first ``refresh`` of ``owner`` (numba's target or typing context class)."""
    original = owner.refresh
    done: set[int] = set()

    def timed(self: Any) -> Any:
        if id(self) in done:
            return original(self)
        start = time.perf_counter()
        try:
            return original(self)
        finally:
            done.add(id(self))
            _record(name, time.perf_counter() - start)

    owner.refresh = timed


def instrument() -> None:
    """Wrap numba's set-up, cache and compiler, and lgdyn's steps (imported here)."""
    import numba.core.base
    import numba.core.caching
    import numba.core.compiler
    import numba.core.typing.context

    _first_refresh(numba.core.typing.context.BaseContext, "numba typing context init")
    _first_refresh(numba.core.base.BaseContext, "numba target init")
    # the load itself, by numba's path or lgdyn's lighter one (signatures.light_cache_loads)
    _wrap(numba.core.caching.Cache, "_load_overload", "numba cache load", _count_hits)
    _wrap(numba.core.compiler, "compile_extra", "numba compile")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config")
    parser.add_argument("--t-end", default="0.01")
    parser.add_argument("--eig", action="store_true", help="profile `lgdyn eig` instead")
    options = parser.parse_args()
    begin = time.perf_counter()
    start = time.perf_counter()
    import numba  # noqa: F401  (its import is a span of its own)
    _record("import numba", time.perf_counter() - start)
    instrument()
    start = time.perf_counter()
    from lgdyn.cli.main import main as lgdyn_main
    _record("import lgdyn.cli.main", time.perf_counter() - start)
    from lgdyn.cli import arguments
    _wrap(arguments, "load", "load config")
    if options.eig:
        argv = ["eig", options.config]
    else:
        argv = ["simulate", options.config, "--t-end", options.t_end]
        # the command imports lgdyn.simulation itself: time that import here, first
        start = time.perf_counter()
        importlib.import_module("lgdyn.simulation")
        _record("import lgdyn.simulation", time.perf_counter() - start)
        from lgdyn.core.solvers import driver
        from lgdyn.system import codegen
        simulation = importlib.import_module("lgdyn.simulation.simulate")
        _wrap(simulation, "simulate", "simulate")
        import lgdyn.simulation as package
        package.simulate = simulation.simulate
        _wrap(simulation, "time_domain", "time_domain")
        _wrap(simulation, "solve", "solve")
        _wrap(codegen, "generate", "generate source")
        _wrap(codegen, "_load", "load module")
        _wrap(codegen, "_pointer", "pointer (C callback)")
        _wrap(driver, "run_batch", "run_batch (driver)")
    start = time.perf_counter()
    status = lgdyn_main(argv)
    _record("command (lgdyn.cli.main.main)", time.perf_counter() - start)
    total = time.perf_counter() - begin
    print(f"\n{'span':34s} {'calls':>5s} {'wall [s]':>9s}", file=sys.stderr)
    for name, values in SPANS.items():
        print(f"{name:34s} {len(values):5d} {sum(values):9.3f}", file=sys.stderr)
    for name, count in COUNTS.items():
        print(f"{name:34s} {count:5d}", file=sys.stderr)
    print(f"{'total (from import numba)':34s} {'':5s} {total:9.3f}", file=sys.stderr)
    sys.exit(status)


if __name__ == "__main__":
    main()
