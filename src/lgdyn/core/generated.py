"""Generated Python modules kept on disk: where, and how one is written and imported.

lgdyn writes the source of compiled kernels (a block diagram's equations,
``lgdyn.system.codegen``; its compiled linearisation, ``lgdyn.system.linearise_kernel``;
the solver's C entries, ``lgdyn.core.solvers.native``) into one cache directory, so
that numba's own cache, keyed by each file, keeps their machine code across processes.
The same directory holds the kept unit conversions (``lgdyn.io.quantities``).
"""

from __future__ import annotations

import importlib.util
import os
import sys
import tempfile
from pathlib import Path
from types import ModuleType


def cache_directory() -> Path:
    """``$LGDYN_CACHE_DIR``, else ``$XDG_CACHE_HOME/lgdyn``, else ``~/.cache/lgdyn``."""
    if os.environ.get("LGDYN_CACHE_DIR"):
        return Path(os.environ["LGDYN_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "lgdyn"


def load_source(text: str, name: str, path: Path) -> ModuleType:
    """The module ``name`` of source ``text`` kept at ``path``: written once (atomically:
    a temporary file, then a rename, so another process never reads half of it),
    imported and registered in ``sys.modules``.  ``name`` must identify ``text`` (its
    hash), so an existing file is that text."""
    if not path.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(handle, "w") as stream:
            stream.write(text)
        os.replace(temporary, path)
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module
