"""numba's on-disk cache for lgdyn's own compiled functions, keyed by what they call.

numba keys a cached function by the hash of its own source file only
(``numba.core.caching``, ``_SourceFileBackedLocatorMixin.get_source_stamp``), so a
function whose callee lives in another module keeps its old machine code when only the
callee's file changes: the solver driver (``core/solvers/driver.py``) inlines the
Radau IIA step of ``radau5.py``, the step control of ``control.py`` and the event
location of ``events.py``.  After an edit of one of those, or an upgrade that changes
only them, the cache would run the old code and give its numbers with confidence.

:func:`install` puts three locators in front of numba's own.  They apply only to
source files inside the ``lgdyn`` package, and behave as numba's
(``NUMBA_CACHE_DIR``, then the package's ``__pycache__``, then the user-wide cache
directory), except that the stamp also holds one digest of every module the function
can reach: all of ``lgdyn.core`` (the solvers, the compiled operations) and the
function's own package directory (``lgdyn.simulation.outputs`` calls into
``lgdyn.core.solvers``).  A change in any of those files makes every cached function
that could call it compile again.  Functions outside the package (the generated
kernels in the cache directory, whose names already carry the digests of the modules
they reach: ``lgdyn.system.codegen``) and user code keep numba's locators.

The generated kernels call components' functions, which are compiled inside each
kernel (``lgdyn.core.ops_numba``'s overloads) and never cached on their own, so
``lgdyn.components`` is not part of this digest.
"""

from __future__ import annotations

import hashlib
from functools import cache
from pathlib import Path
from typing import Any

from numba.core import caching

_PACKAGE = Path(__file__).resolve().parent.parent
_SHARED = _PACKAGE / "core"


@cache
def _directory_digest(directory: Path, recursive: bool) -> str:
    """SHA-256 over the relative paths and contents of the ``.py`` files of ``directory``
    (and, if ``recursive``, of its subdirectories), in sorted order."""
    digest = hashlib.sha256()
    files = directory.rglob("*.py") if recursive else directory.glob("*.py")
    for path in sorted(files):
        digest.update(str(path.relative_to(directory)).encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()


def dependency_digest(source_file: str | Path) -> str:
    """The digest of what a compiled function in ``source_file`` (inside the ``lgdyn``
    package) can reach: ``lgdyn/core``, recursively, and the file's own directory."""
    directory = Path(source_file).resolve().parent
    return _directory_digest(_SHARED, True) + _directory_digest(directory, False)


def _inside_package(source_file: str) -> bool:
    try:
        Path(source_file).resolve().relative_to(_PACKAGE)
    except (OSError, ValueError):
        return False
    return True


class _KeyedByDependencies:
    """A numba cache locator whose stamp adds :func:`dependency_digest` to numba's."""

    _py_file: str

    @classmethod
    def from_function(cls, py_func: Any, py_file: str) -> Any:
        if not _inside_package(py_file):
            return None
        return super().from_function(py_func, py_file)  # type: ignore[misc]

    def get_source_stamp(self) -> Any:
        return super().get_source_stamp(), dependency_digest(self._py_file)  # type: ignore[misc]


class _UserProvided(_KeyedByDependencies, caching.UserProvidedCacheLocator):
    """``NUMBA_CACHE_DIR``, as numba's."""


class _InTree(_KeyedByDependencies, caching.InTreeCacheLocator):
    """The package's ``__pycache__``, as numba's."""


class _UserWide(_KeyedByDependencies, caching.UserWideCacheLocator):
    """The user-wide cache directory (a read-only install), as numba's."""


_LOCATORS = (_UserProvided, _InTree, _UserWide)


def install() -> None:
    """Put lgdyn's locators first in numba's list (once; idempotent).  Must run before
    any of lgdyn's cached functions is decorated: numba picks the locator then."""
    classes = caching.CacheImpl._locator_classes
    if classes[:len(_LOCATORS)] != list(_LOCATORS):
        classes[:] = [*_LOCATORS, *(locator for locator in classes if locator not in _LOCATORS)]


install()
