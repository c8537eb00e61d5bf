"""The compiled kernels still run uncompiled (``NUMBA_DISABLE_JIT=1``), as the coverage
measurement of docs/coverage.md (``tools/kernel_coverage.py``) needs.

One cheap part of that tool's workload, in a fresh process (numba reads the variable when
it is imported): the small-matrix eigenvalue kernel, run as Python on small stacks against
LAPACK (random of every size, structured, the cyclic shift that needs Francis'
exceptional shifts, two matrices it must report as failed), and the structures' small
linear solve against LAPACK.  A kernel whose source no longer runs as Python, or whose
Python gives other numbers, fails it.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_the_uncompiled_kernels_run_and_agree_with_lapack(tmp_path: Path) -> None:
    environment = dict(os.environ, NUMBA_DISABLE_JIT="1", LGDYN_CACHE_DIR=str(tmp_path))
    completed = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "kernel_coverage.py"), "--workload",
         "small_eig", "solve_small"],
        cwd=ROOT, env=environment, capture_output=True, text=True, timeout=600, check=False)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    lines = completed.stdout.splitlines()
    assert any(line.startswith("workload small_eig: worst eigenvalue distance") for line in lines)
    assert any(line.startswith("workload solve_small: 4x4") for line in lines)
    assert "FAILED" not in completed.stdout
