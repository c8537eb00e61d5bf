"""lgdyn's own loader of its cached machine code, without numba's target context (issue 8, 6).

numba keeps each compiled function in its disk cache as object code (an ELF file of the
host's machine code) beside the data numba needs to rebuild its own objects.  Loading it
through numba first sets up numba's compilation target (the CPU context, its code
generator, its runtime's LLVM module) and parses the function's whole LLVM bitcode; for a
warm ``lgdyn simulate`` that was most of what the first run in a process cost beyond
``eig``.  This module loads the same object code into one llvmlite MCJIT engine of its own
and calls it through ctypes:

* :func:`load_callback`: a model's C callback (``cfunc``) from numba's cache, as a
  :class:`NativeCallback`, which numba's own dispatcher also accepts (the *wrapper
  address protocol*: the same first-class function type as a ``cfunc``);
* :class:`NativeDispatcher`: the driver's ``run_batch`` as :func:`~.solve.solve` calls it
  (and a model's compiled ``watched_history``).  Its
  compiled overload for the call's argument types is loaded from numba's cache and called
  through a small C entry (a ``cfunc`` of pointers and sizes, generated per argument-type
  tuple, cached like every other), which views the arrays with ``numba.carray`` and calls
  the overload by its address with numba's own calling convention.

Everything is checked before anything runs, and every doubt falls back to numba's own path
(today's path, the same numbers): a numba release other than the checked ones
(:data:`~.signatures.LIGHT_LOAD_RELEASES`), a platform other than x86-64 Linux, numba's CPU
name or features overridden, the JIT disabled, ``$LGDYN_NATIVE_LOAD`` set to ``0`` (or
``$LGDYN_NUMBA_FULL_LOAD`` set); a cache miss, a stale index (numba's own check: its
version, the source file's time stamp and size, the function's byte code), an entry for
another CPU, one that needs numba's runtime initialisers or object mode; any symbol the
object code needs that the process cannot resolve (checked in the ELF symbol table before
the code is added, so the engine never meets an unresolved symbol) or that another loaded
object already defines (a strong symbol defined twice); an argument whose numba
type is not one the entry handles; and any exception raised inside the compiled loop (the
entry catches it and the dispatcher runs the batch again from a copy of its outputs, so
that the exception, or the result, is numba's own).

The loaded code does not get numba's *environments* (the Python objects a function needs
to box values, for ``print`` or an exception message built at run time): numba's code
checks its environment before each such use and raises ``missing Environment`` where it
is unset, which the entry catches (numba's path then runs).  numba's code does not
otherwise touch them.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import pickle
import struct
import sys
import threading
from pathlib import Path
from typing import Any

from lgdyn.core.generated import cache_directory, load_source

#: Set to ``0`` to load every cached function by numba's own path.
NATIVE_VARIABLE = "LGDYN_NATIVE_LOAD"
#: Counts of this process's loads (``callbacks``, ``loops``) and fallbacks (``fallbacks``:
#: a call that took numba's path), for the tests and ``tools/startup_breakdown.py``.
COUNTS: dict[str, int] = {"callbacks": 0, "loops": 0, "fallbacks": 0}
#: The steps ``tools/startup_breakdown.py`` times.
TIMED = ("load_callback", "_engine", "_payload", "_add_object", "_entry")

_LOCK = threading.RLock()
#: The names of numba's environment globals.
ENVIRONMENT_PREFIX = "_ZN08NumbaEnv"


def enabled() -> bool:
    """Whether this process may load natively (the module docstring's conditions)."""
    import numba

    from lgdyn.core.solvers import signatures

    if os.environ.get(NATIVE_VARIABLE, "1") in ("0", ""):
        return False
    if os.environ.get(signatures.FULL_LOAD_VARIABLE, "0") not in ("", "0"):
        return False
    release = tuple(int(part) for part in numba.__version__.split(".")[:2])
    config: Any = numba.config
    return (release in signatures.LIGHT_LOAD_RELEASES and sys.platform.startswith("linux")
            and sys.byteorder == "little" and struct.calcsize("P") == 8
            and not config.DISABLE_JIT and config.CPU_NAME is None
            and config.CPU_FEATURES is None and not config.NRT_STATS
            and not config.DEBUG_NRT)


class _Engine:
    """One MCJIT engine for every natively loaded object, with numba's symbols."""

    def __init__(self) -> None:
        import llvmlite.binding as llvm
        import numba
        from numba.core import codegen
        from numba.core.runtime import nrt  # noqa: F401

        llvm.initialize_native_target()
        llvm.initialize_native_asmprinter()
        triple = llvm.get_process_triple()
        if not triple.startswith("x86_64") or "linux" not in triple:
            raise LookupError(f"not x86-64 Linux: {triple}")
        self.features = codegen.get_host_cpu_features()
        self.cpu = llvm.get_host_cpu_name()
        config: Any = numba.config
        # numba's JIT target machine (JITCPUCodegen._customize_tm_options)
        machine = llvm.Target.from_triple(triple).create_target_machine(
            cpu=self.cpu, features=self.features, opt=int(config.OPT), reloc="static",
            codemodel="jitdefault", jit=True)
        self.engine = llvm.create_mcjit_compiler(
            llvm.parse_assembly(""), machine, use_lmm=config.USE_LLVMLITE_MEMORY_MANAGER)
        self.triple = str(llvm.parse_assembly("").triple) or triple
        self.symbols = _numba_symbols()
        self.defined: set[str] = set()
        #: Symbols of the process (numba's, the C library's) found for an object already
        self.resolved: set[str] = set()
        self.strong: set[str] = set()
        self.loaded: dict[str, Any] = {}
        self.llvm = llvm

    def magic_tuple(self) -> tuple[str, str, str]:
        """numba's ``CPUCodegen.magic_tuple``: the triple, the CPU and its features."""
        return (llvm_triple(), self.cpu, self.features)


def _numba_symbols() -> dict[str, int]:
    """The symbols numba adds to LLVM's table before it links code, by name: its helpers,
    None and the built-in exceptions (``base._load_global_helpers``), its runtime's C
    functions (``rtsys.initialize``'s loop) and the C math functions bound to CPython's C
    runtime (``externals.c_math_functions``), in numba's order (a later one replaces an
    earlier one, as a later ``add_symbol`` does).

    Each is added to LLVM's table when an object first needs it (:func:`_add_object`):
    adding all of them up front took about 340 calls into LLVM (1.5-2 ms of CPU), where
    the objects of a simulation need a few dozen."""
    import builtins

    from numba import _dynfunc, _helperlib  # type: ignore[attr-defined]
    from numba.core import intrinsics
    from numba.core.runtime import _nrt_python  # type: ignore[attr-defined]

    table: dict[str, int] = {"_Py_NoneStruct": id(None)}
    for helpers in (_helperlib.c_helpers, _dynfunc.c_helpers):  # type: ignore[attr-defined]
        table.update(("numba_" + name, address) for name, address in helpers.items())
    for value in builtins.__dict__.values():
        if isinstance(value, type) and issubclass(value, BaseException):
            table["PyExc_" + value.__name__] = id(value)
    for name, address in _nrt_python.c_helpers.items():
        table[name if name.startswith("_") else "NRT_" + name] = address
    for name in intrinsics.INTR_MATH:
        table[name] = _helperlib.c_helpers[name]  # type: ignore[attr-defined]
    return table


def llvm_triple() -> str:
    """The process's triple as numba's code generator's module has it."""
    import llvmlite.binding as llvm

    return str(llvm.get_process_triple())


_ENGINE: list[_Engine | None] = []


def _engine() -> _Engine | None:
    """The process's engine, made on first use; ``None`` where it cannot be made."""
    with _LOCK:
        if not _ENGINE:
            try:
                _ENGINE.append(_Engine())
            except Exception:  # any failure: numba's path
                _ENGINE.append(None)
        return _ENGINE[0]


class _Magic:
    """What numba's ``Cache._index_key`` reads of a code generator: its magic tuple."""

    def __init__(self, engine: _Engine) -> None:
        self.engine = engine

    def magic_tuple(self) -> tuple[str, str, str]:
        return self.engine.magic_tuple()


class _Environment:
    """Stands for a numba environment in a cached payload (never given to the code)."""

    def __init__(self, *arguments: Any) -> None:
        self.arguments = arguments


class _Unpickler(pickle.Unpickler):
    """numba's payload without rebuilding its environments (which import their modules)."""

    def find_class(self, module: str, name: str) -> Any:
        if (module, name) == ("numba.core.environment", "_rebuild_env"):
            return _Environment
        return super().find_class(module, name)


def _payload(function: Any, signature: Any, engine: _Engine) -> Any:
    """numba's cached compile result of ``function`` for ``signature``, or ``None``.

    numba's own classes find the index (its locator), check it (numba's version, the source
    file's stamp) and build the key (the signature, this host's magic tuple, the hashes of
    the function's byte code and closure)."""
    from numba.core.caching import FunctionCache

    cache = FunctionCache(function)
    key = cache._index_key(signature, _Magic(engine))
    name = cache._cache_file._load_index().get(key)
    if name is None:
        return None
    with open(cache._cache_file._data_path(name), "rb") as stream:
        payload = _Unpickler(stream).load()
    libdata, fndesc, _, cached_signature, objectmode, lifted, _, reload_init, _ = payload
    _, kind, data = libdata
    if kind != "object" or objectmode or lifted or reload_init:
        return None
    return data[0], fndesc, cached_signature


def _symbols(image: bytes) -> tuple[set[str], set[str], set[str]]:
    """The undefined, the defined and the strongly defined (global, not weak) symbol names
    of an ELF64 little-endian object."""
    if image[:6] != b"\x7fELF\x02\x01":
        raise ValueError("not an ELF64 little-endian object")
    (section_offset,) = struct.unpack_from("<Q", image, 0x28)
    entry_size, count = struct.unpack_from("<HH", image, 0x3A)
    sections = [struct.unpack_from("<IIQQQQIIQQ", image, section_offset + k * entry_size)
                for k in range(count)]
    undefined: set[str] = set()
    defined: set[str] = set()
    strong: set[str] = set()
    for section in sections:
        if section[1] != 2:  # SHT_SYMTAB
            continue
        strings = sections[section[6]][4]
        for k in range(section[5] // 24):
            name, info, _, index, _, _ = struct.unpack_from("<IBBHQQ", image,
                                                            section[4] + 24 * k)
            if not name:
                continue
            text = image[strings + name:image.index(b"\0", strings + name)].decode()
            binding = info >> 4
            if index == 0:
                undefined.add(text)
            elif binding in (1, 2):  # global, weak
                defined.add(text)
                if binding == 1:
                    strong.add(text)
    return undefined, defined, strong


def _resolve(engine: _Engine, name: str) -> bool:
    """Whether the process resolves ``name``: one of numba's symbols (added to LLVM's
    table now, as numba would have added it before), else one LLVM finds already (the C
    library's, Python's, one added before)."""
    address = engine.symbols.get(name)
    if address is not None:
        engine.llvm.add_symbol(name, address)
        return True
    return bool(engine.llvm.address_of_symbol(name))


def _add_object(engine: _Engine, library: str, image: bytes) -> bool:
    """Add one object to the engine if every symbol it needs resolves; whether it is there."""
    digest = hashlib.sha256(image).hexdigest()
    if digest in engine.loaded:
        return True
    undefined, defined, strong = _symbols(image)
    llvm = engine.llvm
    missing = [name for name in undefined - engine.defined - engine.resolved
               if not _resolve(engine, name)]
    # numba's environment globals (``_ZN08NumbaEnv...``, one per function, left null here)
    # are defined again by every library that links the function: the loader treats them
    # as numba's engine does (RuntimeDyld keeps one); any other symbol defined twice, or an
    # unresolved one, refuses the object
    strong = {name for name in strong if not name.startswith(ENVIRONMENT_PREFIX)}
    if missing or strong & engine.strong:
        return False
    engine.engine.add_object_file(llvm.ObjectFileRef.from_data(image))
    engine.engine.finalize_object()
    engine.defined |= defined
    engine.strong |= strong
    engine.resolved |= undefined - engine.defined  # the process's own: resolved once each
    engine.loaded[digest] = library
    return True


def _address(function: Any, signature: Any, symbol: str) -> tuple[int, Any] | None:
    """The address of ``symbol`` (``"cfunc"``: the C wrapper; ``"jit"``: the function in
    numba's calling convention) of ``function``'s cached overload, and its signature."""
    if not enabled():
        return None
    engine = _engine()
    if engine is None:
        return None
    with _LOCK:
        try:
            payload = _payload(function, signature, engine)
            if payload is None:
                return None
            image, fndesc, cached_signature = payload
            if not _add_object(engine, fndesc.mangled_name, image):
                return None
            name = fndesc.llvm_cfunc_wrapper_name if symbol == "cfunc" \
                else fndesc.llvm_func_name
            address = int(engine.engine.get_function_address(name))
        except Exception:  # a damaged or foreign entry: numba's path
            return None
    return (address, cached_signature) if address else None


class NativeCallback:
    """A C callback loaded by this module: its address and numba signature.

    numba's dispatchers take it as they take a ``cfunc`` (the wrapper address protocol
    gives the same first-class function type), so it can go to numba's path too.
    """

    def __init__(self, function: Any, signature: Any, address: int) -> None:
        self._pyfunc = function
        self._sig = signature
        self.address = address
        self.cache_hits = 1  # loaded from the cache, as numba counts a cfunc's hits
        self.__name__ = getattr(function, "__name__", "callback")

    def __wrapper_address__(self) -> int:
        return self.address

    def signature(self) -> Any:
        return self._sig

    @property
    def ctypes(self) -> Any:
        """The callback as a ctypes function (as ``numba.cfunc(...).ctypes``)."""
        from numba.core.typing.ctypes_utils import to_ctypes

        prototype = ctypes.CFUNCTYPE(to_ctypes(self._sig.return_type),
                                     *(to_ctypes(item) for item in self._sig.args))
        return prototype(self.address)

    def __call__(self, *arguments: Any) -> Any:
        return self.ctypes(*arguments)


def _register_protocol() -> None:
    """numba's dispatchers type a :class:`NativeCallback` as a ``cfunc`` (the typing of the
    wrapper address protocol lives in ``numba.experimental.function_type``)."""
    import numba.experimental.function_type  # noqa: F401
    from numba.core.types.function_type import WrapperAddressProtocol

    WrapperAddressProtocol.register(NativeCallback)


def load_callback(function: Any, signature: Any) -> NativeCallback | None:
    """``function``'s cached ``cfunc`` of ``signature`` as a :class:`NativeCallback`; ``None``
    (numba's path) on any doubt."""
    found = _address(function, signature, "cfunc")
    if found is None or found[1] != signature:
        return None
    _register_protocol()
    COUNTS["callbacks"] += 1
    return NativeCallback(function, signature, found[0])


# --- the driver's batch loop ------------------------------------------------------------

def _type_text(numba_type: Any) -> str | None:
    """Source text of an argument type the entry handles, else ``None``."""
    from numba.core import types

    from lgdyn.core.solvers import signatures

    if isinstance(numba_type, types.FunctionType):
        for name in ("RHS_SIGNATURE", "RESET_SIGNATURE"):
            if numba_type == types.FunctionType(getattr(signatures, name)):
                return f"types.FunctionType({name})"
        return None
    if isinstance(numba_type, types.Array):
        if numba_type.layout != "C" or not numba_type.aligned or \
                numba_type.dtype not in (types.float64, types.int64):
            return None
        return (f"types.Array(types.{numba_type.dtype}, {numba_type.ndim}, 'C', "
                f"readonly={not numba_type.mutable})")
    for name in ("int64", "float64", "boolean"):
        if numba_type == getattr(types, name):
            return f"types.{name}"
    return None


def _entry_source(argument_types: tuple[Any, ...]) -> str | None:
    """The generated module of the C entry for ``argument_types``; ``None`` if one of them
    is not handled."""
    from numba.core import types

    found = [_type_text(t) for t in argument_types]
    texts = [text for text in found if text is not None]
    if len(texts) != len(found):
        return None
    call, scalars, pointers, shapes = [], 0, 1, 0
    lines = []
    for position, numba_type in enumerate(argument_types):
        if isinstance(numba_type, types.FunctionType):
            kind = "reset" if "RESET" in str(texts[position]) else "rhs"
            call.append(f"_{kind}_at(a[{pointers}])")
            pointers += 1
        elif isinstance(numba_type, types.Array):
            view = "_floats" if numba_type.dtype == types.float64 else "_ints"
            shape = ", ".join(f"s[{shapes + k}]" for k in range(numba_type.ndim))
            lines.append(f"    v{position} = numba.carray({view}(a[{pointers}]), "
                         f"({shape},))")
            argument = f"v{position}" if numba_type.mutable else f"_readonly(v{position})"
            call.append(argument)
            pointers += 1
            shapes += numba_type.ndim
        elif numba_type == types.float64:
            call.append(f"r[{scalars}]")
            scalars += 1
        elif numba_type == types.boolean:
            call.append(f"s[{shapes}] != 0")
            shapes += 1
        else:
            call.append(f"s[{shapes}]")
            shapes += 1
    # in two tuples: CPython compiles a call of more than 30 arguments to an op-code
    # (list_to_tuple) numba does not support
    half = len(call) // 2
    first = "".join(f"{text}, " for text in call[:half])
    second = "".join(f"{text}, " for text in call[half:])
    return "\n".join([
        '"""The C entry of lgdyn\'s batch loop for one tuple of argument types '
        '(generated by lgdyn.core.solvers.native; do not edit)."""',
        *(f"# {name}: {digest}" for name, digest in _digests()),
        "import numba",
        "from numba.core import types",
        "from lgdyn.core.solvers.native import _floats, _ints, _readonly, _rhs_at, _reset_at, "
        "loop_intrinsic",
        "from lgdyn.core.solvers.signatures import RESET_SIGNATURE, RHS_SIGNATURE",
        "",
        "LOOP = types.FunctionType(types.none(",
        "    " + ",\n    ".join(texts) + "))",
        f"POINTERS, SHAPES, REALS = {pointers}, {shapes}, {scalars}",
        "_loop_at = loop_intrinsic(LOOP)",
        "",
        "",
        "def entry(address_ptr, size_ptr, real_ptr):",
        f"    a = numba.carray(address_ptr, ({pointers},))",
        f"    s = numba.carray(size_ptr, ({max(shapes, 1)},))",
        f"    r = numba.carray(real_ptr, ({max(scalars, 1)},))",
        *lines,
        "    loop = _loop_at(a[0])",
        "    try:",
        f"        first = ({first})",
        f"        second = ({second})",
        "        loop(*(first + second))",
        "    except Exception:",
        "        return 1",
        "    return 0",
        "",
    ])


def _digests() -> list[tuple[str, str]]:
    """The entry's source depends on this module (its intrinsics) and on the callbacks'
    signatures: their sources' digests go into its text, so a change makes a new entry."""
    from lgdyn.core.solvers import signatures

    return [(module.__name__, hashlib.sha256(Path(str(module.__file__)).read_bytes())
             .hexdigest()[:16]) for module in (sys.modules[__name__], signatures)]


def _entry_module(text: str) -> Any:
    """The generated entry module of ``text``, written once (atomically) and imported."""
    key = hashlib.sha256(text.encode()).hexdigest()[:20]
    name = f"lgdyn_native_entry_{key}"
    if name in sys.modules:
        return sys.modules[name]
    return load_source(text, name, cache_directory() / f"{name}.py")


#: ``status(address*, size*, real*)``: the C entry's signature.
def _entry_signature() -> Any:
    from numba.core import types

    return types.int64(types.CPointer(types.intp), types.CPointer(types.int64),
                       types.CPointer(types.float64))


class _Entry:
    """The C entry and the loop's address for one tuple of argument types."""

    def __init__(self, module: Any, function: Any, loop_address: int) -> None:
        self.module = module
        self.function = function
        self.loop_address = loop_address


def _entry(dispatcher: Any, argument_types: tuple[Any, ...]) -> _Entry | None:
    """The entry for ``argument_types``: the loop's cached overload (its address) and the C
    entry (loaded natively, or compiled by numba once per machine); ``None``: numba's path."""
    loop = _address(dispatcher.py_func, argument_types, "jit")
    if loop is None or tuple(loop[1].args) != argument_types or \
            str(loop[1].return_type) != "none":
        return None
    text = _entry_source(argument_types)
    if text is None:
        return None
    module = _entry_module(text)
    signature = _entry_signature()
    found = _address(module.entry, signature, "cfunc")
    if found is None:
        import numba

        numba.cfunc(signature, cache=True)(module.entry)  # once per machine, then cached
        found = _address(module.entry, signature, "cfunc")
        if found is None:
            return None
    prototype = ctypes.CFUNCTYPE(ctypes.c_int64, ctypes.c_void_p, ctypes.c_void_p,
                                 ctypes.c_void_p)
    return _Entry(module, prototype(found[0]), loop[0])


class NativeDispatcher:
    """An njit function of lgdyn's that returns nothing, called from Python with arrays,
    numbers and C callbacks (the driver's ``run_batch``, a model's ``watched_history``).

    Through the natively loaded C entry where every check passes (module docstring), else
    numba's dispatcher ``compiled`` with the same arguments.
    """

    def __init__(self, compiled: Any) -> None:
        self.compiled = compiled
        self._entries: dict[tuple[Any, ...], _Entry | None] = {}
        self._retried: set[tuple[Any, ...]] = set()

    @property
    def signatures(self) -> Any:
        """numba's compiled signatures of the dispatcher (empty before numba loads one, and
        while numba's dispatcher is not made: :mod:`lgdyn.core.lazy_jit`)."""
        from lgdyn.core.lazy_jit import LazyDispatcher

        compiled = self.compiled
        if isinstance(compiled, LazyDispatcher):
            compiled = compiled.made
            if compiled is None:
                return []
        return compiled.signatures

    def __call__(self, *arguments: Any) -> None:
        if not self._native(arguments):
            COUNTS["fallbacks"] += 1
            self.compiled(*arguments)
            self._retry(arguments)

    def _retry(self, arguments: tuple[Any, ...]) -> None:
        """After numba's path ran: once per argument types, make the entry again (numba has
        just compiled and cached an overload that was missing: the first run on a machine
        then also compiles the entry, so that the next process finds everything)."""
        if not enabled():
            return
        try:
            argument_types = _argument_types(arguments)
            with _LOCK:
                if argument_types is None or argument_types in self._retried or \
                        self._entries.get(argument_types) is not None:
                    return
                self._retried.add(argument_types)
                self._entries[argument_types] = _entry(self.compiled, argument_types)
        except Exception:  # numba's path stays
            return

    def _native(self, arguments: tuple[Any, ...]) -> bool:
        import numpy as np

        if not enabled():
            return False
        try:
            argument_types = _argument_types(arguments)
            if argument_types is None:
                return False
            with _LOCK:
                if argument_types not in self._entries:
                    self._entries[argument_types] = _entry(self.compiled, argument_types)
            entry = self._entries[argument_types]
        except Exception:  # numba's path
            return False
        if entry is None:
            return False
        from numba.core import types

        addresses = [entry.loop_address]
        sizes: list[int] = []
        reals: list[float] = []
        written = []
        for value, numba_type in zip(arguments, argument_types, strict=True):
            if isinstance(numba_type, types.FunctionType):
                addresses.append(value.address)
            elif isinstance(numba_type, types.Array):
                addresses.append(value.ctypes.data)
                sizes.extend(value.shape)
                if numba_type.mutable:
                    written.append(value)
            elif numba_type == types.float64:
                reals.append(float(value))
            else:
                sizes.append(int(value))
        saved = [array.copy() for array in written]
        address_array = np.array(addresses, dtype=np.intp)
        size_array = np.array(sizes or [0], dtype=np.int64)
        real_array = np.array(reals or [0.0], dtype=np.float64)
        status = entry.function(address_array.ctypes.data, size_array.ctypes.data,
                                real_array.ctypes.data)
        if status == 0:
            COUNTS["loops"] += 1
            return True
        for array, copy in zip(written, saved, strict=True):  # numba's path from the start
            array[...] = copy
        return False


_WRAPPED: dict[Any, NativeDispatcher] = {}


def dispatcher(compiled: Any) -> Any:
    """``compiled`` (an njit dispatcher, or one made on first use: :mod:`lgdyn.core.lazy_jit`,
    left unmade) as a :class:`NativeDispatcher`, one per dispatcher; anything else (the JIT
    disabled: a plain function) as it is."""
    from numba.core.registry import CPUDispatcher

    from lgdyn.core.lazy_jit import LazyDispatcher

    if not isinstance(compiled, CPUDispatcher | LazyDispatcher):
        return compiled
    with _LOCK:
        if compiled not in _WRAPPED:
            _WRAPPED[compiled] = NativeDispatcher(compiled)
        return _WRAPPED[compiled]


def _argument_types(arguments: tuple[Any, ...]) -> tuple[Any, ...] | None:
    """numba's types of the loop's arguments, or ``None`` if a value is of a kind the entry
    does not pass (numba's path).  A callback, loaded here or numba's own ``cfunc``, goes
    by its C wrapper's address, as numba's dispatcher passes a ``cfunc``.

    An array (a plain ``numpy.ndarray``, no subclass) is typed as numba's ``typeof`` types
    it (``numba.core.typing.typeof._typeof_ndarray``: its dtype, dimensions, layout and
    whether it is writable), without calling it: that function first asks whether the
    array is a masked one, which imports ``numpy.ma`` (0.02-0.03 s of CPU)."""
    import numba
    import numpy as np
    from numba.core import types
    from numba.core.ccallback import CFunc
    from numba.np import numpy_support

    found: list[Any] = []
    for value in arguments:
        if isinstance(value, NativeCallback):
            found.append(types.FunctionType(value.signature()))
        elif isinstance(value, CFunc):  # numba's own: passed by its address, as numba does
            found.append(types.FunctionType(value._sig))  # type: ignore[attr-defined]
        elif type(value) is np.ndarray:
            found.append(types.Array(numpy_support.from_dtype(value.dtype), value.ndim,
                                     numpy_support.map_layout(value),
                                     readonly=not value.flags.writeable))
        elif isinstance(value, bool | int | float) and not isinstance(value, np.generic):
            found.append(numba.typeof(value))
        else:
            return None
    return tuple(found)


# --- intrinsics of the generated entries -------------------------------------------------

def _intrinsics() -> dict[str, Any]:
    from numba.core import cgutils, types
    from numba.core.imputils import impl_ret_borrowed
    from numba.extending import intrinsic

    from lgdyn.core.solvers.signatures import RESET_SIGNATURE, RHS_SIGNATURE

    def pointer_at(item: Any) -> Any:
        @intrinsic
        def at(typingctx: Any, address: Any) -> Any:
            result = types.CPointer(item)

            def codegen(context: Any, builder: Any, signature: Any, arguments: Any) -> Any:
                return builder.inttoptr(arguments[0], context.get_value_type(result))

            return result(types.intp), codegen

        return at

    def function_at(function_type: Any, member: str) -> Any:
        @intrinsic
        def at(typingctx: Any, address: Any) -> Any:
            def codegen(context: Any, builder: Any, signature: Any, arguments: Any) -> Any:
                value = cgutils.create_struct_proxy(function_type)(context, builder)
                pointer = builder.inttoptr(arguments[0],
                                           context.get_value_type(types.voidptr))
                null = cgutils.get_null_value(pointer.type)
                value.c_addr = pointer if member == "c_addr" else null
                value.py_addr = null
                value.jit_addr = pointer if member == "jit_addr" else null
                return value._getvalue()

            return function_type(types.intp), codegen

        return at

    @intrinsic
    def readonly(typingctx: Any, array: Any) -> Any:
        def codegen(context: Any, builder: Any, signature: Any, arguments: Any) -> Any:
            return impl_ret_borrowed(context, builder, signature.return_type, arguments[0])

        return array.copy(readonly=True)(array), codegen

    return {"_floats": pointer_at(types.float64), "_ints": pointer_at(types.int64),
            "_rhs_at": function_at(types.FunctionType(RHS_SIGNATURE), "c_addr"),
            "_reset_at": function_at(types.FunctionType(RESET_SIGNATURE), "c_addr"),
            "_readonly": readonly,
            "loop_intrinsic": lambda loop_type: function_at(loop_type, "jit_addr")}


def __getattr__(name: str) -> Any:
    """The generated entries' intrinsics, made when first imported (PEP 562)."""
    if name in ("_floats", "_ints", "_rhs_at", "_reset_at", "_readonly", "loop_intrinsic"):
        made = _intrinsics()
        globals().update(made)
        return made[name]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
