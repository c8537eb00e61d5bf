"""lgdyn's own loader of cached machine code (core/solvers/native.py): its checks and fallbacks.

Cheap: no model is compiled here.  The objects come from LLVM itself (llvmlite's target
machine emits them from a few lines of IR), the cached callback is the solver's do-nothing
``no_function`` (which the suite compiles anyway), and the fallback is driven through a
stand-in entry.  The end-to-end check (a fresh process loads a whole ``simulate`` this way,
compiles nothing, never sets up numba's target and prints the same JSON as numba's path)
is ``tests/test_warm_start.py``.
"""

from __future__ import annotations

import ctypes

import numba
import numpy as np
import pytest

from lgdyn.core.solvers import native, signatures

pytestmark = pytest.mark.skipif(numba.config.DISABLE_JIT or not native.enabled(),
                                reason="lgdyn's loader is off here (JIT disabled, or "
                                       "another platform or numba release)")

HYPOTENUSE = """
declare double @hypot(double, double)
define double @lgdyn_test_hypotenuse(double %x) {
  %r = call double @hypot(double %x, double 4.0)
  ret double %r
}
"""
UNRESOLVED = """
declare double @lgdyn_no_such_symbol_anywhere(double)
define double @lgdyn_test_unresolved(double %x) {
  %r = call double @lgdyn_no_such_symbol_anywhere(double %x)
  ret double %r
}
"""


def _object(text: str) -> bytes:
    """The host's object code of an LLVM IR module (the engine's own target machine)."""
    engine = native._engine()
    assert engine is not None
    llvm = engine.llvm
    machine = llvm.Target.from_triple(llvm.get_process_triple()).create_target_machine(
        reloc="static", codemodel="jitdefault", jit=True)
    module = llvm.parse_assembly(text)
    module.triple = llvm.get_process_triple()
    return bytes(machine.emit_object(module))


def test_the_elf_symbol_table_names_what_an_object_needs_and_defines() -> None:
    undefined, defined, strong = native._symbols(_object(HYPOTENUSE))
    assert undefined == {"hypot"}
    assert "lgdyn_test_hypotenuse" in defined and "lgdyn_test_hypotenuse" in strong
    with pytest.raises(ValueError):
        native._symbols(b"\x7fELF\x01\x01" + bytes(64))  # 32-bit: not read


def test_an_object_is_added_only_when_every_symbol_resolves() -> None:
    engine = native._engine()
    assert engine is not None
    # an unknown symbol: refused before the engine sees it (it would abort the process)
    assert not native._add_object(engine, "unresolved", _object(UNRESOLVED))
    assert "lgdyn_test_unresolved" not in engine.defined
    # libm's hypot resolves: added, and the code runs (3-4-5)
    assert native._add_object(engine, "hypotenuse", _object(HYPOTENUSE))
    address = engine.engine.get_function_address("lgdyn_test_hypotenuse")
    function = ctypes.CFUNCTYPE(ctypes.c_double, ctypes.c_double)(address)
    assert function(3.0) == 5.0
    # another object defining the same function: refused (the engine would see it twice)
    assert not native._add_object(engine, "again", _object(HYPOTENUSE.replace("4.0", "5.0")))
    assert function(3.0) == 5.0


def test_a_cached_callback_loads_natively_and_a_foreign_host_misses(
        monkeypatch: pytest.MonkeyPatch) -> None:
    signatures.no_function  # noqa: B018  (compiled, or loaded, and so in numba's cache)
    loaded = native.load_callback(signatures._no_function, signatures.RHS_SIGNATURE)
    assert isinstance(loaded, native.NativeCallback)
    x, out, p = np.arange(3.0), np.full(3, 7.0), np.zeros(1)
    pointer = ctypes.POINTER(ctypes.c_double)
    loaded.ctypes(0.0, x.ctypes.data_as(pointer), p.ctypes.data_as(pointer),
                  out.ctypes.data_as(pointer), 3, 1)
    assert np.array_equal(out, [7.0, 7.0, 7.0])  # it writes nothing, and returns
    # numba types it as it types a cfunc of the signature (so numba's path takes it too)
    from numba.core import types

    assert numba.typeof(loaded) == types.FunctionType(signatures.RHS_SIGNATURE)
    engine = native._engine()
    assert engine is not None
    # another CPU's entry (the index key holds the CPU and its features): a miss
    monkeypatch.setattr(engine, "cpu", "a-foreign-cpu")
    assert native.load_callback(signatures._no_function, signatures.RHS_SIGNATURE) is None
    # another signature: a miss
    monkeypatch.undo()
    assert native.load_callback(signatures._no_function, signatures.RESET_SIGNATURE) is None


def test_switches_and_unchecked_releases_keep_numbas_path(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(native.NATIVE_VARIABLE, "0")
    assert not native.enabled()
    monkeypatch.delenv(native.NATIVE_VARIABLE)
    monkeypatch.setenv(signatures.FULL_LOAD_VARIABLE, "1")
    assert not native.enabled()
    monkeypatch.delenv(signatures.FULL_LOAD_VARIABLE)
    monkeypatch.setattr(signatures, "LIGHT_LOAD_RELEASES", ((0, 1),))
    assert not native.enabled()
    assert native.load_callback(signatures._no_function, signatures.RHS_SIGNATURE) is None


def test_arguments_the_entry_does_not_pass_keep_numbas_path() -> None:
    from numba.core import types

    assert native._argument_types((np.zeros(2), 1, 0.5, True)) == (
        types.Array(types.float64, 1, "C"), types.int64, types.float64, types.boolean)
    assert native._argument_types((np.float64(1.0),)) is None  # a NumPy scalar
    assert native._argument_types((signatures._no_function,)) is None  # not a callback
    assert native._entry_source((types.Array(types.float64, 2, "A"),)) is None
    assert native._entry_source((types.Array(types.float32, 1, "C"),)) is None
    text = native._entry_source((types.Array(types.float64, 2, "C", readonly=True),
                                 types.int64, types.FunctionType(signatures.RHS_SIGNATURE)))
    assert text is not None and "_readonly(v0)" in text and "_rhs_at(a[2])" in text
    for name, digest in native._digests():  # a changed loader makes another entry
        assert f"# {name}: {digest}" in text


def test_numbas_symbols_are_the_ones_numba_adds_itself(monkeypatch: pytest.MonkeyPatch) -> None:
    """The loader adds numba's symbols when an object needs them; its table must hold
    what numba's own ``_load_global_helpers`` adds, with the same addresses."""
    import llvmlite.binding as llvm
    from numba.core import base

    added: dict[str, int] = {}
    monkeypatch.setattr(llvm, "add_symbol", lambda name, address: added.update({name: address}))
    base._load_global_helpers.__wrapped__()  # numba's own, not only once (utils.runonce)
    table = native._numba_symbols()
    assert len(added) > 100
    # the math functions are bound to CPython's C runtime after (numba's externals)
    assert {name: table[name] for name in added if name in table} == {
        name: address for name, address in added.items()}
    assert table["NRT_MemInfo_call_dtor"] and table["sin"]


def test_arrays_are_typed_as_numbas_typeof_types_them_without_it() -> None:
    """numba's ``typeof`` of an array imports ``numpy.ma`` (it asks whether the array is a
    masked one); the loader types plain arrays itself, and must give numba's types: the
    dtype, the dimensions, the layout and whether it is writable."""
    frozen = np.zeros(3)
    frozen.flags.writeable = False
    grid = np.arange(12.0).reshape(3, 4)
    arrays = [np.zeros(3), np.zeros((2, 3), dtype=np.int64), frozen, grid, grid.T,
              grid[:, ::2], np.zeros((2, 2), dtype=np.complex128), np.zeros(4, dtype=bool),
              np.zeros(0), np.zeros(()), np.zeros(3, dtype=np.float32)[::2]]
    for array in arrays:
        assert native._argument_types((array,)) == (numba.typeof(array),), array
    # a subclass (a masked array, a matrix) is left to numba's own path
    assert native._argument_types((np.ma.masked_array(np.zeros(3)),)) is None
    assert native._argument_types((np.zeros(3).view(np.matrix),)) is None


def test_an_exception_in_the_loaded_code_reruns_the_batch_by_numbas_path_from_the_start() -> None:
    """The stand-in entry scribbles on the output and reports an exception (status 1):
    numba's dispatcher then runs with the outputs as they were before the call."""
    seen: list[np.ndarray] = []

    def dispatcher(values: np.ndarray, count: int, out: np.ndarray) -> None:
        seen.append(out.copy())
        out[:] = values * count

    def failing(address_pointer: int, size_pointer: int, real_pointer: int) -> int:
        addresses = np.ctypeslib.as_array(ctypes.cast(address_pointer,
                                                      ctypes.POINTER(ctypes.c_ssize_t)), (3,))
        written = np.ctypeslib.as_array(ctypes.cast(int(addresses[2]),
                                                    ctypes.POINTER(ctypes.c_double)), (3,))
        written[:] = -99.0
        return 1

    loop = native.NativeDispatcher(dispatcher)
    values, out = np.arange(3.0), np.full(3, 0.5)
    argument_types = native._argument_types((values, 2, out))
    assert argument_types is not None
    loop._entries[argument_types] = native._Entry(None, failing, 0)
    before = dict(native.COUNTS)
    loop(values, 2, out)
    assert np.array_equal(seen[0], np.full(3, 0.5))  # restored before numba's path ran
    assert np.array_equal(out, [0.0, 2.0, 4.0])
    assert native.COUNTS["fallbacks"] == before["fallbacks"] + 1
    # and an entry that succeeds is numba's path no more
    loop._entries[argument_types] = native._Entry(None, lambda *pointers: 0, 0)
    loop(values, 3, out)
    assert len(seen) == 1 and native.COUNTS["loops"] == before["loops"] + 1
