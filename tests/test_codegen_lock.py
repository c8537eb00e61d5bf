"""Processes that build the same generated kernel at once compile it once (issue 9 item 10).

:func:`lgdyn.system.codegen.build_lock` holds ``fcntl.flock`` on a lock file beside
the generated module while its C callback is compiled, so a second process waits
and loads the first one's code from numba's cache.  Here two processes, once both
are ready, ask at the same instant for the same callback of one small module; its
``pointer`` waits a second before compiling, so that without the lock both would
be compiling at once and both would miss the cache (measured: with the lock's
wait set to 0 s, ``LGDYN_LOCK_SECONDS=0``, both report 0 cache hits).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

fcntl = pytest.importorskip("fcntl")

from lgdyn.system.codegen import build_lock  # noqa: E402

MODULE = '''
import time
import numba
from lgdyn.core.solvers.signatures import RHS_SIGNATURE, callback


def _rhs_entry(t, x_ptr, p_ptr, dx_ptr, n, n_p):
    x = numba.carray(x_ptr, (n,))
    dx = numba.carray(dx_ptr, (n,))
    for i in range(n):
        dx[i] = -x[i]


def pointer(name):
    time.sleep(1.0)  # a slow compile: the other process arrives meanwhile
    return callback(RHS_SIGNATURE, cache=True)(_rhs_entry)
'''

WORKER = '''
import importlib.util, json, sys, time
from lgdyn.system.codegen import _pointer
from pathlib import Path
path, me, other = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
spec = importlib.util.spec_from_file_location("lgdyn_lock_probe", path)
module = importlib.util.module_from_spec(spec)
sys.modules[spec.name] = module  # numba's cache finds the module by name
spec.loader.exec_module(module)
me.touch()
while not other.exists():  # both imported: ask at once
    time.sleep(0.002)
function = _pointer(module, "rhs")
print(json.dumps({"cache_hits": function.cache_hits}))
'''


def _race(directory: Path, lock_seconds: str = "1800") -> list[int]:
    """Cache hits of two processes that ask for the module's callback at one instant."""
    directory.mkdir()
    path = directory / "lgdyn_lock_probe.py"
    path.write_text(MODULE)
    env = {**os.environ, "LGDYN_LOCK_SECONDS": lock_seconds}
    ready = [directory / "first.ready", directory / "second.ready"]
    workers = [subprocess.Popen([sys.executable, "-c", WORKER, str(path), str(ready[k]),
                                 str(ready[1 - k])], env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True) for k in range(2)]
    hits = []
    for worker in workers:
        out, err = worker.communicate(timeout=300)
        assert worker.returncode == 0, err[-2000:]
        hits.append(json.loads(out.strip().splitlines()[-1])["cache_hits"])
    return sorted(hits)


def test_two_processes_building_one_kernel_compile_it_once(tmp_path: Path) -> None:
    assert _race(tmp_path / "locked", "1800") == [0, 1]  # one compiled, one loaded


def test_a_lock_held_too_long_is_given_up(tmp_path: Path) -> None:
    """Past the timeout the waiting process goes on without the lock (it compiles)."""
    module = SimpleNamespace(__file__=str(tmp_path / "lgdyn_system_x.py"))
    with build_lock(module) as first:  # type: ignore[arg-type]
        assert first
        start = time.monotonic()
        with build_lock(module, timeout=0.3) as second:  # type: ignore[arg-type]
            assert not second
        assert 0.3 <= time.monotonic() - start < 5.0
    with build_lock(module, timeout=0.3) as again:  # type: ignore[arg-type]
        assert again  # released on leaving
