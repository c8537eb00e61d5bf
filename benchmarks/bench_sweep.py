"""Benchmark: lgdyn sweep on Dask against an in-process loop, 1 against 2 workers, and a
large linear sweep streamed to zarr.

Run with ``python benchmarks/bench_sweep.py`` (``--quick`` for a smaller run;
``--idle`` for the three figures of issue 13 item 7 in about three minutes on an idle
2-core machine, the command docs/sweeps.md gives).  The model is the Somieski nose gear
(``src/lgdyn/data/nose_gear_demo.toml``).  Every part prints the machine's load average
before and after it, and the numba thread count a task runs with (pinned to one by
:func:`lgdyn.sweeps.engine.pin_threads`): a speed-up measured while other processes
share the cores is no measure of the engine.

1. **Per-task overhead.**  The same eig sweep (``--overhead-tasks`` tasks of
   one point) run as the baseline a skilled user would write, a loop in one
   process calling the same task function and writing the same zarr store
   (:func:`lgdyn.sweeps.engine.run_in_process`), and on a warm embedded
   cluster of one worker: the difference over the task count is what Dask
   costs a task (scheduling, the transfer of its points and its records, the
   client's write).
2. **1 against 2 workers.**  A compute-bound sweep (eig, ``--scaling-points``
   points, 32 a task) on a warm cluster of 1 worker and one of 2, each
   worker single-threaded (numba pinned to one thread): the ratio is the
   speed-up.  The machine's load average is printed with it: on a shared
   machine the second core is not always free.
3. **A large linear sweep.**  The batched ``map`` analysis over a grid of
   ``--large-points`` points (damping x speed), 16384 a task, on 2 workers,
   streamed to zarr; the peak resident memory of the client and of each
   worker is printed, and compared with a sweep ten times smaller: memory is
   bounded when it does not grow with the points.

4. **The brake and drop analyses** (a check, not a timing): a drop sweep's nominal
   point against ``lgdyn drop``'s own run of the file, bit for bit (compiled: minutes the
   first time, the drop kernel then comes from the cache).

Every timed sweep is preceded by a warm-up on the same cluster (worker start,
imports, kernel loading), which is timed apart as the one-time cost.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

import numpy as np

from lgdyn.sweeps.engine import cluster, pin_threads, run_distributed, run_in_process
from lgdyn.sweeps.plan import Plan, open_result, plan_sweep

ROOT = Path(__file__).resolve().parents[1]
GEAR = ROOT / "src/lgdyn/data/nose_gear_demo.toml"


def _plan(folder: Path, name: str, spec: str) -> Plan:
    path = folder / f"{name}.toml"
    path.write_text(spec)
    return plan_sweep(GEAR, (), path, folder / f"{name}.zarr", resume=False)


def _grid_spec(analysis: str, per_task: int, damping: int, speeds: int) -> str:
    return (f'analysis = "{analysis}"\npoints_per_task = {per_task}\n[grid]\n'
            f'"gear.torsional_damping" = "0:120:{damping}"\n"speed" = "5:120:{speeds}"\n')


def _in_process(plan: Plan) -> float:
    store, tasks = open_result(plan, "bench")
    start = time.perf_counter()
    run_in_process(plan.job, plan.spec.design.values, store, tasks)
    return time.perf_counter() - start


def _distributed(client: object, plan: Plan) -> float:
    store, tasks = open_result(plan, "bench")
    start = time.perf_counter()
    run_distributed(client, plan.job, plan.spec.design.values, store, tasks)
    return time.perf_counter() - start


def _peak_rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _load() -> str:
    one, five, _ = os.getloadavg()
    return f"load average {one:.2f} (1 min), {five:.2f} (5 min) on {os.cpu_count()} cores"


def _threads_in_a_task() -> tuple[int, str]:
    """What a sweep's task runs with on its worker: numba's thread count once pinned (as
    :func:`lgdyn.sweeps.engine.run_task` pins it) and the OpenMP setting Dask gives."""
    return pin_threads(1), os.environ.get("OMP_NUM_THREADS", "unset")


def _task_threads(client: object) -> str:
    seen = {client.submit(_threads_in_a_task, pure=False, key=f"threads-{i}").result()  # type: ignore[attr-defined]
            for i in range(4)}
    return "; ".join(f"numba {n} thread(s), OMP_NUM_THREADS={omp}" for n, omp in sorted(seen))


def overhead(folder: Path, tasks: int) -> None:
    warm = _plan(folder, "warm_inproc", _grid_spec("eig", 1, 2, 4))
    _in_process(warm)  # imports and kernels of this process
    base = _in_process(_plan(folder, "loop", _grid_spec("eig", 1, tasks // 10, 10)))
    start = time.perf_counter()
    with cluster(None, 1) as (client, _):
        started = time.perf_counter() - start
        first = _distributed(client, _plan(folder, "warm1", _grid_spec("eig", 1, 2, 4)))
        dask = _distributed(client, _plan(folder, "dask1", _grid_spec("eig", 1, tasks // 10,
                                                                      10)))
    count = (tasks // 10) * 10
    print(f"1. per-task overhead, {count} tasks of one eig point ({_load()}):")
    print(f"   in-process loop      {base:8.3f} s  ({1e3 * base / count:7.3f} ms a task)")
    print(f"   Dask, 1 worker       {dask:8.3f} s  ({1e3 * dask / count:7.3f} ms a task)")
    print(f"   overhead             {1e3 * (dask - base) / count:7.3f} ms a task "
          f"(ratio {dask / base:.2f}x)")
    print(f"   one-time: cluster start {started:.2f} s, first sweep (worker imports, "
          f"kernels from the cache) {first:.2f} s")


def scaling(folder: Path, points: int) -> None:
    """1 against 2 workers on one design in one run; the ratio is issue 13's item 7."""
    speeds = 20
    damping = max(1, points // speeds)
    times, threads = {}, {}
    before = _load()
    loads = os.getloadavg()
    for workers in (1, 2):
        with cluster(None, workers) as (client, _):
            _distributed(client, _plan(folder, f"warm_s{workers}", _grid_spec("eig", 1,
                                                                              2 * workers, 4)))
            threads[workers] = _task_threads(client)
            times[workers] = _distributed(client, _plan(
                folder, f"scale{workers}", _grid_spec("eig", 32, damping, speeds)))
    count = damping * speeds
    print(f"2. {count} eig points, 32 a task, single-threaded workers:")
    print(f"   before: {before}; after: {_load()}")
    for workers, seconds in times.items():
        print(f"   {workers} worker(s)          {seconds:8.3f} s  "
              f"({count / seconds:9.1f} points/s); in a task: {threads[workers]}")
    busy = max(os.getloadavg()[0], loads[0]) > (os.cpu_count() or 1)
    print(f"   speed-up 1 -> 2 workers: {times[1] / times[2]:.2f}x (issue 13's goal: 1.7x); "
          + ("NOT A MEASURE OF THE ENGINE: the load average exceeded the core count, other "
             "processes shared the cores" if busy else
             "the load average stayed below the core count"))


def large(folder: Path, points: int) -> None:
    side = round(float(np.sqrt(points)))
    results = {}
    with cluster(None, 2) as (client, _):
        _distributed(client, _plan(folder, "warm_l", _grid_spec("map", 64, 8, 16)))
        for size in (round(side / float(np.sqrt(10.0))), side):
            plan = _plan(folder, f"large{size}", _grid_spec("map", 16384, size, size))
            before = _peak_rss_mib()
            seconds = _distributed(client, plan)
            workers = client.run(lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
                                 / 1024.0)
            results[size * size] = (seconds, before, _peak_rss_mib(), sorted(workers.values()))
    print(f"3. map over a damping x speed grid, 16384 points a task, 2 workers ({_load()}):")
    for count, (seconds, before, after, workers) in results.items():
        print(f"   {count:9d} points  {seconds:8.2f} s ({count / seconds:9.0f} points/s); "
              f"peak RSS: client {after:.0f} MiB (before the sweep {before:.0f}), workers "
              + ", ".join(f"{w:.0f}" for w in workers) + " MiB")
    print("   (the designs' values are held by the client: 16 bytes a point here; a "
          "worker holds its tasks in flight only)")


def drop_check(folder: Path) -> None:
    """A drop sweep's nominal point against lgdyn drop's run of the file, bit for bit."""
    import contextlib
    import io
    import json

    from lgdyn.cli.main import main as lgdyn_main

    spec = folder / "drop.toml"
    spec.write_text('analysis = "drop"\n[grid]\n"strut.gas_pressure" = "2.2 MPa:2.7 MPa:2"\n')
    plan = plan_sweep(ROOT / "examples/drop_test.toml", (), spec, folder / "drop.zarr", False)
    start = time.perf_counter()
    store, tasks = open_result(plan, "bench")
    run_in_process(plan.job, plan.spec.design.values, store, tasks)
    seconds = time.perf_counter() - start
    from lgdyn.sweeps.store import open_dataset

    point = open_dataset(folder / "drop.zarr").sel({"strut.gas_pressure": 2.7e6})
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        lgdyn_main(["drop", str(ROOT / "examples/drop_test.toml"), "--json"])
    direct = json.loads(text.getvalue())
    pairs = {"peak_vertical_load": "peak_vertical_load", "stroke": "stroke",
             "tire_deflection": "tire_deflection", "energy_absorbed": "energy_absorbed",
             "efficiency": "efficiency", "load_factor": "load_factor"}
    same = all(float(point[k]) == direct[v] for k, v in pairs.items())
    print(f"4. drop sweep, 2 points in {seconds:.1f} s in process: the nominal point "
          + ("equals" if same else "DIFFERS FROM") + " lgdyn drop's run bit for bit ("
          + ", ".join(f"{k} {float(point[k]):.10g}" for k in pairs) + ")")
    if not same:
        raise SystemExit(1)


#: ``--idle``: the sizes that give item 7's three figures in about 3 min on 2 idle cores.
IDLE = {"overhead_tasks": 200, "scaling_points": 2000, "large_points": 1_000_000}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes")
    parser.add_argument("--idle", action="store_true",
                        help="item 7's figures (parts 1-3) at the sizes for an idle machine")
    parser.add_argument("--overhead-tasks", type=int, default=500)
    parser.add_argument("--scaling-points", type=int, default=4000)
    parser.add_argument("--large-points", type=int, default=1_000_000)
    parser.add_argument("--parts", default="1,2,3", help="which of the four to run")
    args = parser.parse_args()
    if args.quick:
        args.overhead_tasks, args.scaling_points, args.large_points = 100, 800, 100_000
    if args.idle:
        args.overhead_tasks, args.scaling_points, args.large_points = IDLE.values()
    start = time.perf_counter()
    print(f"lgdyn sweep benchmark: {_load()}")
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        parts = {part.strip() for part in args.parts.split(",")}
        if "1" in parts:
            overhead(folder, args.overhead_tasks)
        if "2" in parts:
            scaling(folder, args.scaling_points)
        if "3" in parts:
            large(folder, args.large_points)
        if "4" in parts:
            drop_check(folder)
    print(f"total {time.perf_counter() - start:.0f} s; {_load()}")


if __name__ == "__main__":
    main()
