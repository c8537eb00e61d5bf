"""Compiled kernels for a block diagram, generated as a module and cached on disk.

From a :class:`~lgdyn.system.diagram.Diagram` and its
:class:`~lgdyn.system.layout.ParameterLayout` this writes the source of a
small Python module whose functions numba compiles:

* ``evaluate(t, x, p, dx)``: the right-hand side ``dx = f(t, x; p)``, the
  blocks' own equations called in the diagram's order, each reading records
  built from slots of ``x`` and ``p`` (the layout's, never a hand-written
  index), the structures' Lagrange equations unrolled;
* ``switches(t, x, p, g)``: the blocks' switching functions, for events;
* ``watched(t, x, p, y)``: sums of output signals that a run watches;
* ``pointer(name)``: the right-hand side, switches, watched outputs and the
  complex-step Jacobian as C callbacks of the solvers' signature
  (:mod:`lgdyn.core.solvers`), compiled when first asked for;
* ``jacobian(x0, p, out)``: ``df/dx`` of a batch by the complex step, in
  parallel, for linearisations too large for NumPy.

The module is written atomically into the user's cache directory
(``$LGDYN_CACHE_DIR``, else ``$XDG_CACHE_HOME/lgdyn``, else
``~/.cache/lgdyn``) under a name that hashes its source, which records the
lgdyn version and a digest of every component module it calls.  numba
caches its machine code beside it, so a diagram compiles once per machine,
not once per process, and a changed component gives a new module.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import importlib.util
import inspect
import os
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

from lgdyn.components.block import Block
from lgdyn.components.mechanics import Structure
from lgdyn.core import ops_numba  # noqa: F401  (registers the kernels with numba)
from lgdyn.core.errors import ParameterError
from lgdyn.core.kernel import kernel_modules, registered
from lgdyn.system.diagram import Diagram
from lgdyn.system.layout import ParameterLayout, parameter_layout

#: Bumped when the generated code's form changes.
GENERATOR_VERSION = 2
_LOADED: dict[str, ModuleType] = {}


def cache_directory() -> Path:
    """Where generated kernel modules are kept (see the module docstring)."""
    if os.environ.get("LGDYN_CACHE_DIR"):
        return Path(os.environ["LGDYN_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "lgdyn"


@dataclass
class _Source:
    """Accumulates the generated module's text."""

    imports: dict[tuple[str, str], str] = field(default_factory=dict)
    records: dict[tuple[str, ...], str] = field(default_factory=dict)
    lines: list[str] = field(default_factory=list)

    def function(self, function: Any) -> str:
        """The alias of a block's equation function (a :func:`~lgdyn.core.kernel.kernel`)."""
        if function not in _kernels():
            raise TypeError(f"{function.__module__}.{function.__qualname__} is not marked "
                            "@kernel: compiled code cannot call it")
        key = (function.__module__, function.__qualname__)
        if key not in self.imports:
            self.imports[key] = f"_f{len(self.imports)}"
        return self.imports[key]

    def record(self, fields: tuple[str, ...]) -> str:
        """The name of a record type with ``fields`` (``None`` for no fields)."""
        if not fields:
            return "None"
        if fields not in self.records:
            self.records[fields] = f"_R{len(self.records)}"
        return self.records[fields]

    def add(self, text: str, indent: int = 1) -> None:
        self.lines.append("    " * indent + text)


def _kernels() -> list[Any]:
    return registered()


def _name(*parts: str) -> str:
    return "_".join(p.replace(".", "_") for p in parts)


class _Writer:
    """Writes the body of ``evaluate`` and ``switches`` for one diagram."""

    def __init__(self, diagram: Diagram, layout: ParameterLayout, source: _Source) -> None:
        self.diagram = diagram
        self.layout = layout
        self.source = source
        self.offsets: dict[str, int] = {}
        offset = 0
        for name, block in diagram.blocks.items():
            self.offsets[name] = offset
            offset += sum(s.size for s in block.state_signals())
        self.size = offset
        for name, block in diagram.blocks.items():
            if type(block).multiplier_outputs:
                raise ParameterError(
                    name, "a rolling constraint has no compiled kernel; the time domain "
                          "integrates its linearisation")

    def records(self) -> None:
        """States and parameters of every block."""
        add = self.source.add
        for name, block in self.diagram.blocks.items():
            slots = self.layout.of_block(name)
            values = []
            for slot in slots:
                if slot.shape:
                    values.append(f"p[{slot.offset}:{slot.offset + slot.size}]"
                                  f".reshape({slot.shape})")
                else:
                    values.append(f"p[{slot.offset}]")
            rec = self.source.record(tuple(slot.name for slot in slots))
            add(f"{_name('p', name)} = {rec}({', '.join(values)})" if slots
                else f"{_name('p', name)} = None")
            states = block.state_signals()
            start = self.offsets[name]
            fields, entries = [], []
            for s in states:
                fields.append(s.field)
                entries.append(f"x[{start}:{start + s.size}]" if s.is_vector else f"x[{start}]")
                start += s.size
            rec = self.source.record(tuple(fields))
            add(f"{_name('x', name)} = {rec}({', '.join(entries)})" if fields
                else f"{_name('x', name)} = None")

    def _input(self, name: str, signal_name: str, default: float | None) -> str:
        sources = self.diagram.drivers[name][signal_name]
        if not sources:
            return repr(0.0 if default is None else float(default))
        return " + ".join(_name("s", *src) for src in sources)

    def _inputs(self, name: str, block: Block, only: tuple[str, ...] | None = None) -> str:
        signals = [s for s in block.input_signals() if only is None or s.name in only]
        if not signals:
            return "None"
        rec = self.source.record(tuple(s.field for s in signals))
        values = [self._input(name, s.name, s.default) for s in signals]
        return f"{rec}({', '.join(values)})"

    def outputs(self) -> None:
        """Every block's outputs, in the diagram's order."""
        add = self.source.add
        for name in self.diagram.output_order:
            block = self.diagram.blocks[name]
            if isinstance(block, Structure):
                self._structure_outputs(name, block)
                continue
            equations = block.equation_set()
            if equations.outputs is None:
                continue
            names = [_name("s", name, s.name) for s in block.output_signals()]
            u = self._inputs(name, block) if block.feedthrough else "None"
            function = self.source.function(equations.outputs)
            targets = ", ".join(names) + ("," if len(names) == 1 else "")
            add(f"{targets} = {function}(t, {_name('x', name)}, {u}, {_name('p', name)})")

    def _structure_outputs(self, name: str, block: Structure) -> None:
        add = self.source.add
        kinematic = tuple(s.name for s in block.kinematic_inputs())
        u = self._inputs(name, block, only=kinematic)
        function = self.source.function(block.mechanics.kinematics)
        ports = [_name("m", name, port) for port in block.ports()]
        targets = ", ".join(ports) + ("," if len(ports) == 1 else "")
        add(f"{targets} = {function}(t, {_name('x', name)}, {u}, {_name('p', name)})")
        n = len(block.coordinates())
        start = self.offsets[name]
        rates = [f"x[{start + n + i}]" for i in range(n)]
        for port, motion in zip(block.ports(), ports, strict=True):
            s = {key: _name("s", name, f"{port}.{key}") for key in
                 ("x", "y", "z", "vx", "vy", "vz", "yaw", "yaw_rate", "camber", "camber_rate")}
            for axis, key in enumerate(("x", "y", "z")):
                add(f"{s[key]} = {motion}.position[{axis}]")
            for axis, key in enumerate(("vx", "vy", "vz")):
                terms = " + ".join(f"{motion}.translation[{axis}][{i}] * {rates[i]}"
                                   for i in range(n))
                add(f"{s[key]} = {terms} + {motion}.drift[{axis}]")
            angular = [" + ".join(f"{motion}.rotation[{axis}][{i}] * {rates[i]}"
                                  for i in range(n)) for axis in range(3)]
            add(f"{s['yaw']} = {motion}.yaw")
            add(f"{s['yaw_rate']} = {angular[2]}")
            add(f"{s['camber']} = {motion}.camber")
            add(f"{s['camber_rate']} = ({angular[0]}) * {motion}.heading[0] + "
                f"({angular[1]}) * {motion}.heading[1]")

    def derivatives(self) -> None:
        """Every block's derivatives into ``dx``."""
        add = self.source.add
        for name, block in self.diagram.blocks.items():
            start = self.offsets[name]
            if isinstance(block, Structure):
                self._structure_derivatives(name, block)
                continue
            states = block.state_signals()
            if not states:
                continue
            function = self.source.function(block.equation_set().derivatives)
            results = [_name("d", name, s.name) for s in states]
            targets = ", ".join(results) + ("," if len(results) == 1 else "")
            add(f"{targets} = {function}(t, {_name('x', name)}, {self._inputs(name, block)}, "
                f"{_name('p', name)})")
            for s, result in zip(states, results, strict=True):
                if not s.is_vector:
                    add(f"dx[{start}] = {result}")
                else:
                    add(f"dx[{start}:{start + s.size}] = {result}")
                start += s.size

    def _structure_derivatives(self, name: str, block: Structure) -> None:
        add = self.source.add
        n = len(block.coordinates())
        start = self.offsets[name]
        mech = block.mechanics
        xs, ps = _name("x", name), _name("p", name)
        mass = _name("mass", name)
        force = _name("force", name)
        add(f"{mass} = {self.source.function(mech.mass_matrix)}({xs}, {ps})")
        add(f"{force} = {self.source.function(mech.forces)}(t, {xs}, "
            f"{self._inputs(name, block)}, {ps})")
        add(f"M = np.empty(({n}, {n}), dtype=x.dtype)")
        add(f"Q = np.empty({n}, dtype=x.dtype)")
        for i in range(n):
            add(f"Q[{i}] = {force}[{i}]")
            for j in range(n):
                add(f"M[{i}, {j}] = {mass}[{i}][{j}]")
        carried = self.diagram.carried.get(name, {})
        for port in block.ports():
            motion = _name("m", name, port)
            load = {c: self._input(name, f"{port}.{c}", None)
                    for c in ("fx", "fy", "fz", "mx", "my", "mz")}
            add(f"c, s = {motion}.heading")
            add(f"F0 = ({load['fx']}) * c - ({load['fy']}) * s")
            add(f"F1 = ({load['fx']}) * s + ({load['fy']}) * c")
            add(f"F2 = {load['fz']}")
            add(f"T0 = ({load['mx']}) * c - ({load['my']}) * s")
            add(f"T1 = ({load['mx']}) * s + ({load['my']}) * c")
            add(f"T2 = {load['mz']}")
            for i in range(n):
                add(f"Q[{i}] += " + " + ".join(
                    [f"{motion}.translation[{r}][{i}] * F{r}" for r in range(3)]
                    + [f"{motion}.rotation[{r}][{i}] * T{r}" for r in range(3)]))
            for carrier, local in carried.get(port, ()):
                inertia = _name("inertia", carrier, local)
                function = self.source.function(_carried_inertia(self.diagram, carrier, local))
                add(f"{inertia} = {function}({_name('p', carrier)})")
                for i in range(n):
                    for j in range(n):
                        add(f"M[{i}, {j}] += " + " + ".join(
                            [f"{inertia}[0] * {motion}.translation[{r}][{i}] * "
                             f"{motion}.translation[{r}][{j}]" for r in range(3)]
                            + [f"{inertia}[{r + 1}] * {motion}.rotation[{r}][{i}] * "
                               f"{motion}.rotation[{r}][{j}]" for r in range(3)]))
        for i in range(n):
            add(f"dx[{start + i}] = x[{start + n + i}]")
        if n == 1:
            add(f"dx[{start + 1}] = Q[0] / M[0, 0]")
        else:
            add("solve_small(M, Q)")
            for i in range(n):
                add(f"dx[{start + n + i}] = Q[{i}]")

    def switches(self) -> int:
        """Every block's switching functions into ``g``; returns how many."""
        add = self.source.add
        count = 0
        for name, block in self.diagram.blocks.items():
            if isinstance(block, Structure):
                function, size = block.mechanics.switches, block.mechanics.switch_count
            else:
                function = block.equation_set().switches
                size = block.equation_set().switch_count
            if function is None or not size:
                continue
            values = [_name("g", name, str(i)) for i in range(size)]
            targets = ", ".join(values) + ("," if size == 1 else "")
            u = self._inputs(name, block)
            add(f"{targets} = {self.source.function(function)}(t, {_name('x', name)}, {u}, "
                f"{_name('p', name)})")
            for i, value in enumerate(values):
                add(f"g[{count + i}] = {value}.real")
            count += size
        return count


def _carried_inertia(diagram: Diagram, block: str, port: str) -> Any:
    """The function that gives a carrier's inertia entries (``Block.carried_inertia``)."""
    return type(diagram.blocks[block]).carried_inertia[port]


def _watched(writer: _Writer, source: _Source,
             watched: tuple[tuple[tuple[str, str], ...], ...]) -> list[str]:
    """``watched(t, x, p, y)``: each entry of ``watched`` a sum of block outputs."""
    start = len(source.lines)
    source.lines.append("@numba.njit(cache=True, error_model='numpy')")
    source.lines.append("def watched(t, x, p, y):")
    writer.records()
    writer.outputs()
    for row, terms in enumerate(watched):
        value = " + ".join(_name("s", *term) for term in terms) or "0.0"
        source.add(f"y[{row}] = ({value}).real")
    if not watched:
        source.add("pass")
    lines = source.lines[start:]
    del source.lines[start:]
    return lines


def generate(diagram: Diagram, layout: ParameterLayout,
             watched: tuple[tuple[tuple[str, str], ...], ...] = ()) -> tuple[str, int]:
    """The source of the kernel module of ``diagram``, and its number of switches.

    ``watched`` lists the output signals a run watches: each a sum of
    ``(block, output)`` terms (the loads on a structure from several blocks).
    """
    source = _Source()
    writer = _Writer(diagram, layout, source)
    source.lines.append("@numba.njit(cache=True, error_model='numpy')")
    source.lines.append("def evaluate(t, x, p, dx):")
    writer.records()
    writer.outputs()
    writer.derivatives()
    source.lines.append("")
    source.lines.append("")
    source.lines.append("@numba.njit(cache=True, error_model='numpy')")
    source.lines.append("def switches(t, x, p, g):")
    start = len(source.lines)
    writer.records()
    writer.outputs()
    count = writer.switches()
    if not count:
        del source.lines[start:]
        source.add("pass")
    header = [
        f'"""Kernels of one lgdyn block diagram (generator {GENERATOR_VERSION}); generated, '
        'do not edit."""',
        "# lgdyn " + _version(),
        *(f"# {module}: {_digest(module)}" for module in kernel_modules()),
        "import numba",
        "import numpy as np",
        "from collections import namedtuple",
        "import lgdyn.core.ops_numba",
        "from lgdyn.core.ops_numba import solve_small",
        "from lgdyn.core.solvers.signatures import RHS_SIGNATURE",
    ]
    for (module, qualname), alias in source.imports.items():
        header.append(f"from {module} import {qualname} as {alias}")
    for fields, rec in source.records.items():
        header.append(f"{rec} = namedtuple({rec!r}, {list(fields)!r})")
    watched_lines = _watched(writer, source, watched)
    footer = [
        "",
        "",
        *watched_lines,
        "",
        "",
        "def _rhs_entry(t, x_ptr, p_ptr, dx_ptr, n, n_p):",
        "    evaluate(t, numba.carray(x_ptr, (n,)), numba.carray(p_ptr, (n_p,)),",
        "             numba.carray(dx_ptr, (n,)))",
        "",
        "",
        "def _switch_entry(t, x_ptr, p_ptr, g_ptr, n, n_p):",
        "    switches(t, numba.carray(x_ptr, (n,)), numba.carray(p_ptr, (n_p,)),",
        f"             numba.carray(g_ptr, ({max(count, 1)},)))",
        "",
        "",
        "def _watched_entry(t, x_ptr, p_ptr, y_ptr, n, n_p):",
        "    watched(t, numba.carray(x_ptr, (n,)), numba.carray(p_ptr, (n_p,)),",
        f"            numba.carray(y_ptr, ({max(len(watched), 1)},)))",
        "",
        "",
        "@numba.njit(cache=True, error_model='numpy')",
        "def jacobian_rows(t, x0, p, out):",
        "    n = x0.size",
        "    x = np.empty(n, dtype=np.complex128)",
        "    dx = np.empty(n, dtype=np.complex128)",
        "    for j in range(n):",
        "        for i in range(n):",
        "            x[i] = x0[i]",
        "        x[j] += 1e-20j",
        "        evaluate(t, x, p, dx)",
        "        for i in range(n):",
        "            out[i * n + j] = dx[i].imag * 1e20",
        "",
        "",
        "def _jacobian_entry(t, x_ptr, p_ptr, j_ptr, n, n_p):",
        "    jacobian_rows(t, numba.carray(x_ptr, (n,)), numba.carray(p_ptr, (n_p,)),",
        "                  numba.carray(j_ptr, (n * n,)))",
        "",
        "",
        "def pointer(name):",
        "    entry = {'rhs': _rhs_entry, 'switches': _switch_entry, 'watched': _watched_entry,",
        "             'jacobian': _jacobian_entry}[name]",
        "    return numba.cfunc(RHS_SIGNATURE, cache=True, error_model='numpy')(entry)",
        "",
        "",
        "@numba.njit(cache=True, error_model='numpy', parallel=True)",
        "def jacobian(t, x0, p, out):",
        "    count, n = x0.shape",
        "    for b in numba.prange(count):",
        "        x = np.empty(n, dtype=np.complex128)",
        "        dx = np.empty(n, dtype=np.complex128)",
        "        for j in range(n):",
        "            for i in range(n):",
        "                x[i] = x0[b, i]",
        "            x[j] += 1e-20j",
        "            evaluate(t, x, p[b], dx)",
        "            for i in range(n):",
        "                out[b, i, j] = dx[i].imag * 1e20",
    ]
    text = "\n".join([*header, "", "", *source.lines, *footer, ""])
    return text, count


def _version() -> str:
    """The installed lgdyn's version (the package metadata; no import of the top package)."""
    try:
        return importlib.metadata.version("lgdyn")
    except importlib.metadata.PackageNotFoundError:
        return "unknown"


def _digest(module: str) -> str:
    """SHA-256 of a module's source file, so that a changed component changes the key."""
    path = inspect.getsourcefile(sys.modules[module])
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16] if path else "unknown"


@dataclass(frozen=True)
class CompiledSystem:
    """The compiled kernels of one diagram; see the module docstring.

    The C callbacks compile on first use (and are cached on disk), so a run
    pays only for what it calls: the Jacobian's complex arithmetic only for
    the implicit solver.
    """

    module: ModuleType
    layout: ParameterLayout
    switch_count: int
    watched_count: int

    @property
    def evaluate(self) -> Any:
        """``evaluate(t, x, p, dx)``, compiled."""
        return self.module.evaluate

    @property
    def rhs(self) -> Any:
        """The right-hand side as the integrator's C callback."""
        return _pointer(self.module, "rhs")

    @property
    def switches(self) -> Any:
        """The switching functions as the integrator's C callback."""
        return _pointer(self.module, "switches")

    @property
    def watched(self) -> Any:
        """The watched output signals as the solver's C callback."""
        return _pointer(self.module, "watched")

    @property
    def jacobian_rows(self) -> Any:
        """``df/dx`` by the complex step, row by row, as the solver's C callback."""
        return _pointer(self.module, "jacobian")

    @property
    def jacobian(self) -> Any:
        """``jacobian(t, x0 (B, N), p (B, P), out (B, N, N))``, compiled, parallel."""
        return self.module.jacobian


def _pointer(module: ModuleType, name: str) -> Any:
    """A module's C callback ``name``, compiled once per process."""
    cache = module.__dict__.setdefault("_pointers", {})
    if name not in cache:
        cache[name] = module.pointer(name)
    return cache[name]


def compile_diagram(diagram: Diagram,
                    watched: tuple[tuple[tuple[str, str], ...], ...] = ()) -> CompiledSystem:
    """The compiled kernels of ``diagram``, generated once per machine (module docstring);
    ``watched``: output sums for the solver to watch (:func:`generate`)."""
    layout = parameter_layout(diagram.blocks)
    text, count = generate(diagram, layout, watched)
    key = hashlib.sha256(text.encode()).hexdigest()[:20]
    if key not in _LOADED:
        directory = cache_directory()
        path = directory / f"lgdyn_system_{key}.py"
        if not path.exists():
            directory.mkdir(parents=True, exist_ok=True)
            handle, temporary = tempfile.mkstemp(dir=directory, suffix=".tmp")
            with os.fdopen(handle, "w") as stream:
                stream.write(text)
            os.replace(temporary, path)
        spec = importlib.util.spec_from_file_location(f"lgdyn_system_{key}", path)
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = module
        spec.loader.exec_module(module)
        _LOADED[key] = module
    return CompiledSystem(module=_LOADED[key], layout=layout, switch_count=count,
                          watched_count=len(watched))
