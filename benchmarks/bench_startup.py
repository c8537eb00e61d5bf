"""Start-up time: ``lgdyn --help``, ``import lgdyn``, a small ``eig``, and a warm ``simulate``.

Three parts, each with its baseline timed in the same run:

1. **Commands**, wall time of a fresh process each: ``python -c "import numpy"`` (the
   baseline: what any NumPy program pays before its first line of work), ``lgdyn
   --help``, ``import lgdyn``, ``lgdyn eig somieski_nlg.toml --speed 80``, and on the
   nonlinear Somieski gear ``lgdyn eig`` against ``lgdyn simulate --t-end 0.01`` on
   the same file.  Interleaved (each repetition runs every command once, in turn),
   after one warm-up round that fills the byte-code, unit-registry and kernel caches.
   Goals (issue 8, section 6): ``--help`` within 4x the baseline, the small ``eig``
   within 8x.
2. **What a warm first simulate adds**, in one fresh process per repetition: first the
   eig-style work (``lgdyn eig FILE``, run in the process: imports, the configuration,
   pint's registry, the linearisation and its eigenvalues), then ``lgdyn simulate FILE
   --t-end 0.01`` twice.  *Adds* is the first simulate's wall time (the simulation
   package's imports, its kernels loaded from the cache, the run, its output) minus
   the second's (the same run with everything loaded): the cost of being the first
   simulate in a process.  Goal (issue 8, section 6): under 0.1 s.  Wall and CPU time
   (``time.process_time``, steadier on a loaded machine), for lgdyn's loader of its cached
   machine code (the default, :mod:`lgdyn.core.solvers.native`) and for numba's path
   with the light loads (``LGDYN_NATIVE_LOAD=0``), interleaved.
3. **The one-time compile**: ``lgdyn simulate FILE --t-end 0.01`` with empty kernel
   caches (a new ``LGDYN_CACHE_DIR`` and ``NUMBA_CACHE_DIR``: the generated model's
   kernels and the solver both compile), once per ``--compile-runs``, beside the warm
   median of part 1.

Medians over the repetitions; the machine's load shows in the spread (min and max are
printed too).

    python benchmarks/bench_startup.py [--repeat 11] [--compile-runs 1]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "somieski_nlg.toml"
NONLINEAR = ROOT / "examples" / "somieski_nlg_nonlinear.toml"
T_END = "0.01"
BASELINE = "python -c 'import numpy' (baseline)"
EIG = "lgdyn eig somieski_nlg_nonlinear.toml"
SIMULATE = f"lgdyn simulate somieski_nlg_nonlinear.toml --t-end {T_END}"

#: Part 2: the eig-style work, then two simulates, in one process; prints three times.
IN_PROCESS = """
import contextlib, io, sys, time
from lgdyn.cli.main import main
path, t_end = sys.argv[1], sys.argv[2]
spans = []
for argv in (["eig", path], ["simulate", path, "--t-end", t_end],
             ["simulate", path, "--t-end", t_end]):
    start, cpu = time.perf_counter(), time.process_time()
    with contextlib.redirect_stdout(io.StringIO()):
        status = main(argv)
    spans += [time.perf_counter() - start, time.process_time() - cpu]
    assert status == 0, argv
print(*spans)
"""
#: Part 2's variants, each in its own processes, interleaved: lgdyn's loader of its cached
#: machine code (the default, core/solvers/native.py) and numba's path with the light loads.
PATHS = {"lgdyn's loader (default)": {},
         "numba's path, light loads (LGDYN_NATIVE_LOAD=0)": {"LGDYN_NATIVE_LOAD": "0"}}


def lgdyn_command() -> list[str]:
    """The installed console script, as a user runs it (else ``python -m``)."""
    script = Path(sys.executable).with_name("lgdyn")
    if script.exists():
        return [str(script)]
    found = shutil.which("lgdyn")
    return [found] if found else [sys.executable, "-m", "lgdyn.cli.main"]


def commands() -> dict[str, list[str]]:
    lgdyn = lgdyn_command()
    return {
        BASELINE: [sys.executable, "-c", "import numpy"],
        "lgdyn --help": [*lgdyn, "--help"],
        "python -c 'import lgdyn'": [sys.executable, "-c", "import lgdyn"],
        "lgdyn eig somieski_nlg.toml --speed 80": [*lgdyn, "eig", str(EXAMPLE), "--speed", "80"],
        EIG: [*lgdyn, "eig", str(NONLINEAR)],
        SIMULATE: [*lgdyn, "simulate", str(NONLINEAR), "--t-end", T_END],
    }


def wall_time(command: list[str], environment: dict[str, str] | None = None) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env=environment)
    return time.perf_counter() - start


def in_process(variables: dict[str, str] | None = None) -> list[float]:
    """Part 2: wall and CPU times of the eig, the first and the second simulate in one
    process (six numbers: wall, CPU of each in turn)."""
    done = subprocess.run([sys.executable, "-c", IN_PROCESS, str(NONLINEAR), T_END],
                          check=True, capture_output=True, text=True,
                          env=dict(os.environ, **(variables or {})))
    return [float(value) for value in done.stdout.split()]


def one_time_compile() -> float:
    """Part 3: a simulate with empty kernel caches (the model's and the solver's)."""
    with tempfile.TemporaryDirectory() as lgdyn_cache, \
            tempfile.TemporaryDirectory() as numba_cache:
        environment = dict(os.environ, LGDYN_CACHE_DIR=lgdyn_cache, NUMBA_CACHE_DIR=numba_cache)
        return wall_time(commands()[SIMULATE], environment)


def _row(name: str, values: list[float], baseline: float, goal: float | None = None) -> str:
    median = statistics.median(values)
    return (f"{name:48s} {median:10.3f} {min(values):8.3f} {max(values):8.3f} "
            f"{median / baseline:7.2f} " + (f"{goal:5.1f}x" if goal else ""))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=11, help="repetitions (default 11)")
    parser.add_argument("--compile-runs", type=int, default=1,
                        help="runs with empty caches (default 1; 0 to skip)")
    options = parser.parse_args()
    repeat = options.repeat
    runs = commands()
    for command in runs.values():  # warm-up: byte code, pint's cache, kernel caches
        wall_time(command)
    for variables in PATHS.values():
        in_process(variables)
    print(f"load average at the start: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    times: dict[str, list[float]] = {name: [] for name in runs}
    spans: dict[str, list[list[float]]] = {name: [] for name in PATHS}
    for _ in range(repeat):
        for name, command in runs.items():
            times[name].append(wall_time(command))
        for name, variables in PATHS.items():
            spans[name].append(in_process(variables))
    baseline = statistics.median(times[BASELINE])
    goals = {"lgdyn --help": 4.0, "lgdyn eig somieski_nlg.toml --speed 80": 8.0}
    print(f"1. commands, median of {repeat} interleaved runs each ({sys.executable})")
    print(f"{'command':48s} {'median [s]':>10s} {'min [s]':>8s} {'max [s]':>8s} "
          f"{'x base':>7s} {'goal':>6s}")
    for name, values in times.items():
        print(_row(name, values, baseline, goals.get(name)))
    differences = [s - e for s, e in zip(times[SIMULATE], times[EIG], strict=True)]
    print(f"{'simulate - eig (same file, same repetition)':48s} "
          f"{statistics.median(differences):10.3f} {min(differences):8.3f} "
          f"{max(differences):8.3f}")
    print(f"\n2. a warm first simulate in a process that ran the eig-style work first "
          f"(median of {repeat} processes each; wall, then CPU time)")
    for path, rows in spans.items():
        print(f"  {path}")
        for clock, offset in (("wall", 0), ("CPU", 1)):
            eig, first, second = ([row[2 * k + offset] for row in rows] for k in range(3))
            adds = [f - s for f, s in zip(first, second, strict=True)]
            for name, values in ((f"eig-style work (lgdyn eig, in the process), {clock}", eig),
                                 (f"first simulate, {clock}", first),
                                 (f"second simulate, {clock}", second),
                                 (f"adds: first - second, {clock} (goal < 0.1 s)", adds)):
                print(f"{name:48s} {statistics.median(values):10.3f} {min(values):8.3f} "
                      f"{max(values):8.3f}")
    print(f"load average at the end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    if options.compile_runs > 0:
        compiles = [one_time_compile() for _ in range(options.compile_runs)]
        warm = statistics.median(times[SIMULATE])
        print(f"\n3. one-time compile: {SIMULATE} with empty kernel caches "
              f"({options.compile_runs} run(s))")
        print(f"{'empty caches':48s} {statistics.median(compiles):10.3f} "
              f"{min(compiles):8.3f} {max(compiles):8.3f}")
        print(f"{'warm (part 1 median)':48s} {warm:10.3f}")
        print(f"{'one-time compile: empty - warm':48s} {statistics.median(compiles) - warm:10.3f}")


if __name__ == "__main__":
    main()
