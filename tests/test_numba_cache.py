"""lgdyn's numba cache locators (``lgdyn.core.numba_cache``): a cached function's stamp
covers the modules it can call, so an edit of a callee's file alone is never served the
old machine code (numba keys a function by its own file only)."""

from __future__ import annotations

import importlib
import shutil
from pathlib import Path

import numba.core.caching as caching
import pytest
from numba.core.registry import CPUDispatcher

from lgdyn.core import numba_cache
from lgdyn.core.lazy_jit import LazyDispatcher

#: the modules that decorate functions with ``cache=True`` at import
CACHED_MODULES = (
    "lgdyn.core.solvers.control",
    "lgdyn.core.solvers.dopri5",
    "lgdyn.core.solvers.driver",
    "lgdyn.core.solvers.events",
    "lgdyn.core.solvers.linalg",
    "lgdyn.core.solvers.radau5",
    "lgdyn.core.integrate",
    "lgdyn.core.ops_numba",
    "lgdyn.core.small_eig",
    "lgdyn.simulation.outputs",
)


def _cached_dispatchers() -> list[tuple[str, CPUDispatcher]]:
    found = []
    for name in CACHED_MODULES:
        module = importlib.import_module(name)
        for attribute, value in vars(module).items():
            if isinstance(value, LazyDispatcher):  # made on first use: make it here
                value = value.dispatcher
            if (isinstance(value, CPUDispatcher) and value.__module__ == name
                    and isinstance(value._cache, caching.FunctionCache)):
                found.append((f"{name}.{attribute}", value))
    return found


def test_every_cached_function_of_lgdyn_uses_its_locators() -> None:
    dispatchers = _cached_dispatchers()
    # the driver's loop, the Radau IIA step, the step control, the event location...
    assert len(dispatchers) >= 15
    wrong = [name for name, dispatcher in dispatchers
             if not isinstance(dispatcher._cache._impl.locator,
                               numba_cache._KeyedByDependencies)]
    assert wrong == []


def test_the_driver_stamp_holds_the_digest_of_its_callees() -> None:
    from lgdyn.core.solvers import driver

    stamp = driver.run.dispatcher._cache._cache_file._source_stamp
    assert stamp[1] == numba_cache.dependency_digest(driver.__file__)
    assert stamp[1] != numba_cache.dependency_digest(
        Path(numba_cache.__file__).parent.parent / "simulation" / "outputs.py")


def test_a_callee_edit_changes_the_digest(tmp_path: Path) -> None:
    """Copy lgdyn/core, edit only radau5.py (which the driver inlines): the digest moves;
    restoring the text restores it; a new file moves it too."""
    core = Path(numba_cache.__file__).parent
    copy = tmp_path / "core"
    shutil.copytree(core, copy, ignore=shutil.ignore_patterns("__pycache__"))
    before = numba_cache._directory_digest.__wrapped__(copy, True)
    assert before == numba_cache._directory_digest(core, True)
    radau = copy / "solvers" / "radau5.py"
    text = radau.read_text()
    radau.write_text(text.replace("0.5", "0.25", 1))
    assert numba_cache._directory_digest.__wrapped__(copy, True) != before
    radau.write_text(text)
    assert numba_cache._directory_digest.__wrapped__(copy, True) == before
    (copy / "solvers" / "extra.py").write_text("x = 1\n")
    assert numba_cache._directory_digest.__wrapped__(copy, True) != before


@pytest.mark.parametrize("path, inside", [("core/solvers/driver.py", True),
                                          ("../numpy_like/f.py", False)])
def test_the_locators_apply_only_inside_the_package(path: str, inside: bool) -> None:
    package = Path(numba_cache.__file__).parent.parent
    assert numba_cache._inside_package(str(package / path)) is inside


def test_install_is_idempotent() -> None:
    before = list(caching.CacheImpl._locator_classes)
    numba_cache.install()
    numba_cache.install()
    assert caching.CacheImpl._locator_classes == before
    assert before[:3] == list(numba_cache._LOCATORS)
    assert len(before) == len(set(before))
