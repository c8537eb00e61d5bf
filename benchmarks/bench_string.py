"""Benchmark: the exact string's shimmy root against a 1000-point contact line.

Run with ``python benchmarks/bench_string.py``.  The model is
``examples/string_exact.toml`` at 60 m/s.  lgdyn's path is what ``lgdyn eig``
does: the eigenvalues of the [8/8] Pade realisation, every one refined by
Newton on the exact characteristic equation to a relative 1e-12, and the
growing roots counted by the argument principle.  The
baseline discretises the contact line at 1000 points (first-order upwind
transport, trapezoidal soil reactions; the tire's ``memory = "grid"``) and
takes the eigenvalues of the 1003-state system with ``numpy.linalg.eigvals``.
Both are timed in this run, best of several repeats; the accuracy of each
shimmy root is measured against a reference found by Newton from the
Pade-16 roots.  Target: the exact root, converged to 1e-6 or better, costs at
least 20x less than the discretised one.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

from lgdyn.analysis.eigen import eigen_analysis
from lgdyn.analysis.exact import refine_roots
from lgdyn.analysis.spectrum import spectrum
from lgdyn.io import load_config

ROOT = Path(__file__).resolve().parents[1]
SPEED = 60.0


def shimmy(roots: np.ndarray) -> complex:
    """The oscillatory root of largest real part."""
    upper = roots[roots.imag > 1.0]
    return complex(upper[np.argmax(upper.real)])


def best_time(function, repeats: int) -> tuple[float, object]:
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1000, help="points of the baseline")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args(argv)
    model = load_config(ROOT / "examples" / "string_exact.toml").model
    grid = dataclasses.replace(model, tire=dataclasses.replace(
        model.tire, memory="grid", grid_points=float(args.points)))
    fine = dataclasses.replace(model, tire=dataclasses.replace(model.tire, pade_order=16.0))
    reference = shimmy(refine_roots(model, SPEED, spectrum(fine.linearise(SPEED))).roots)

    eigen_analysis(model, SPEED)  # warm caches (numba, imports) before timing
    exact_time, exact = best_time(lambda: eigen_analysis(model, SPEED), args.repeats)
    grid_time, grid_roots = best_time(
        lambda: np.linalg.eigvals(grid.linearise(SPEED).matrix), max(2, args.repeats // 2))
    exact_root = shimmy(exact.eigenvalues)  # type: ignore[attr-defined]
    grid_root = shimmy(np.asarray(grid_roots))
    exact_error = abs(exact_root - reference) / abs(reference)
    grid_error = abs(grid_root - reference) / abs(reference)
    ratio = grid_time / exact_time
    print(f"shimmy root (reference)     {reference.real:.10g} {reference.imag:+.10g}i")
    print(f"exact (Pade-8 + Newton)     {exact_time * 1e3:8.2f} ms   relative error "
          f"{exact_error:.1e}")
    print(f"{args.points}-point contact line    {grid_time * 1e3:8.2f} ms   relative error "
          f"{grid_error:.1e}")
    print(f"ratio {ratio:.1f}x (target >= 20x, with the exact root converged to <= 1e-6)")
    return 0 if ratio >= 20.0 and exact_error <= 1e-6 and grid_error > exact_error else 1


if __name__ == "__main__":
    sys.exit(main())
