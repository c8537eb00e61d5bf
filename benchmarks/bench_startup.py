"""Start-up time of ``lgdyn --help``, ``import lgdyn`` and a small ``lgdyn eig``.

The baseline is what any NumPy program pays before its first line of work,
``python -c "import numpy"``, timed in the same run, interleaved with the
commands (each repetition runs every command once, in turn), after one
warm-up round that fills the byte-code, unit-registry and numba caches.
Reported: the median wall time of each over the repetitions, and its ratio
to the baseline's median.  Goals (issue 8, section 6): ``--help`` within 4x,
the small ``eig`` within 8x.

    python benchmarks/bench_startup.py [--repeat 11]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "somieski_nlg.toml"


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
        "python -c 'import numpy' (baseline)": [sys.executable, "-c", "import numpy"],
        "lgdyn --help": [*lgdyn, "--help"],
        "python -c 'import lgdyn'": [sys.executable, "-c", "import lgdyn"],
        "lgdyn eig somieski_nlg.toml --speed 80": [*lgdyn, "eig", str(EXAMPLE), "--speed", "80"],
    }


def wall_time(command: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=11, help="repetitions (default 11)")
    repeat = parser.parse_args().repeat
    runs = commands()
    for command in runs.values():  # warm-up: byte code, pint's cache, numba's cache
        wall_time(command)
    times: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(repeat):
        for name, command in runs.items():
            times[name].append(wall_time(command))
    medians = {name: statistics.median(values) for name, values in times.items()}
    baseline = next(iter(medians.values()))
    goals = {"lgdyn --help": 4.0, "lgdyn eig somieski_nlg.toml --speed 80": 8.0}
    print(f"start-up, median of {repeat} interleaved runs each ({sys.executable})")
    print(f"{'command':42s} {'median [s]':>10s} {'min [s]':>8s} {'ratio':>6s} {'goal':>6s}")
    for name, median in medians.items():
        goal = goals.get(name)
        print(f"{name:42s} {median:10.3f} {min(times[name]):8.3f} {median / baseline:6.2f} "
              + (f"{goal:5.1f}x" if goal else ""))


if __name__ == "__main__":
    main()
