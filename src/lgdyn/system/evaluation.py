"""Vectorised evaluation of a block diagram in NumPy, and its exact linearisation.

:class:`Evaluator` runs every block's equations (:mod:`lgdyn.components.block`)
on arrays: the state ``x`` is ``(N, *batch)``, components first, and each
parameter broadcasts against ``batch``.  One call evaluates a whole stability
map, or all the complex-step directions of a linearisation at once.

:meth:`Evaluator.linearise` differentiates by the complex step: the columns
of ``A = df/dx`` are ``Im f(x0 + i h e_j) / h`` with ``h = 1e-20``, exact to
rounding (:mod:`lgdyn.core.ops`); the multipliers of rolling constraints are
perturbed the same way for ``B = df/dlambda``, and the constraints for
``L = dphi/dx``, before :func:`~lgdyn.system.linear.eliminate_constraints`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from lgdyn.components.base import StructureMatrices
from lgdyn.components.block import Block, Table
from lgdyn.components.mechanics import PortMotion, Structure
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.system.diagram import Diagram
from lgdyn.system.linear import LinearSystem, eliminate_constraints
from lgdyn.system.records import record

#: The complex step (Martins, Sturdza & Alonso 2003: any h below ~1e-8 of the scale works).
STEP = 1e-20


@dataclass(frozen=True)
class Evaluation:
    """What one evaluation returns: ``dx`` ``(N, *batch)`` and every block output.

    ``signals`` maps ``(block, output)`` to its array; ``residuals`` are the
    constraint residuals ``(k, *batch)`` (empty without constraints).
    """

    derivatives: Any
    signals: dict[tuple[str, str], Any]
    residuals: Any


class Evaluator:
    """NumPy evaluation of a :class:`~lgdyn.system.diagram.Diagram`."""

    def __init__(self, diagram: Diagram) -> None:
        self.diagram = diagram
        self.offsets: dict[str, int] = {}
        offset = 0
        for name, block in diagram.blocks.items():
            self.offsets[name] = offset
            offset += sum(s.size for s in block.state_signals())
        self.size = offset
        self.multipliers: list[tuple[str, str]] = [
            (name, output) for name, block in diagram.blocks.items()
            for output in type(block).multiplier_outputs]

    @property
    def state_names(self) -> tuple[str, ...]:
        """``block.state`` of every row of ``x`` (a vector state's components numbered)."""
        return _expanded_names(self.diagram)

    @property
    def constraint_count(self) -> int:
        """Number of rolling constraints (multipliers)."""
        return len(self.multipliers)

    def parameters(self, blocks: dict[str, Block] | None = None) -> dict[str, Any]:
        """Each block's parameter record (``parameter_values``), by block name."""
        blocks = self.diagram.blocks if blocks is None else blocks
        out = {}
        for name, block in blocks.items():
            values = block.parameter_values()
            out[name] = record(tuple(values), [_array(v) for v in values.values()])
        return out

    def _states(self, name: str, block: Block, x: Any) -> Any:
        start = self.offsets[name]
        fields, values = [], []
        for s in block.state_signals():
            fields.append(s.field)
            values.append(x[start:start + s.size] if s.is_vector else x[start])
            start += s.size
        return record(tuple(fields), values)

    def _inputs(self, name: str, block: Block, signals: dict[tuple[str, str], Any],
                only: tuple[str, ...] | None = None) -> Any:
        fields, values = [], []
        for s in block.input_signals():
            if only is not None and s.name not in only:
                continue
            sources = self.diagram.drivers[name][s.name]
            if sources:
                value = signals[sources[0]]
                for source in sources[1:]:
                    value = value + signals[source]
            else:
                value = 0.0 if s.default is None else s.default
            fields.append(s.field)
            values.append(value)
        if only is None:  # its own constraint multipliers (a state driven by its reaction)
            for output in type(block).multiplier_outputs:
                fields.append(output.replace(".", "_"))
                values.append(signals[(name, output)])
        return record(tuple(fields), values)

    def evaluate(self, t: Any, x: Any, parameters: dict[str, Any] | None = None,
                 multipliers: Any = None) -> Evaluation:
        """``dx = f(t, x)``, every output, and the constraint residuals.

        Parameters
        ----------
        t
            Time [s], scalar or broadcasting with the batch.
        x
            States ``(N, *batch)`` [SI], float or complex.
        parameters
            Records by block (default: :meth:`parameters`).
        multipliers
            Constraint multipliers ``(k, *batch)`` (default zero).
        """
        p = self.parameters() if parameters is None else parameters
        blocks = self.diagram.blocks
        signals: dict[tuple[str, str], Any] = {}
        motions: dict[str, tuple[PortMotion, ...]] = {}
        for index, key in enumerate(self.multipliers):
            signals[key] = 0.0 if multipliers is None else multipliers[index]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            for name in self.diagram.output_order:
                block = blocks[name]
                states = self._states(name, block, x)
                if isinstance(block, Structure):
                    kinematic = tuple(s.name for s in block.kinematic_inputs())
                    u = self._inputs(name, block, signals, only=kinematic)
                    motions[name] = block.mechanics.kinematics(t, states, u, p[name])
                    _port_outputs(name, block, states, motions[name], signals)
                    continue
                equations = block.equation_set()
                if equations.outputs is None:
                    continue
                u = self._inputs(name, block, signals) if block.feedthrough else None
                values = equations.outputs(t, states, u, p[name])
                names = [s.name for s in block.output_signals()
                         if s.name not in type(block).multiplier_outputs]
                if len(values) != len(names):
                    raise ValueError(f"{type(block).__name__}: outputs returned {len(values)} "
                                     f"values for {len(names)} outputs")
                for output, value in zip(names, values, strict=True):
                    signals[(name, output)] = value
            parts: list[Any] = []
            residuals: list[Any] = []
            for name, block in blocks.items():
                states = self._states(name, block, x)
                u = self._inputs(name, block, signals)
                if isinstance(block, Structure):
                    parts.extend(_structure_derivatives(block, t, states, u, p[name],
                                                        motions[name], self._inertia(name, p)))
                    continue
                equations = block.equation_set()
                if block.state_signals():
                    values = equations.derivatives(t, states, u, p[name])  # type: ignore[misc]
                    parts.extend(_rows(values, block))
                if equations.constraints is not None:
                    residuals.extend(equations.constraints(t, states, u, p[name]))
            batch = np.broadcast_shapes(np.shape(x)[1:], *(np.shape(v) for v in parts))
            kind = np.result_type(x, *parts)
            dx = np.empty((self.size, *batch), dtype=kind)
            for row, v in enumerate(parts):
                dx[row] = v
            res = np.array([np.broadcast_to(r, batch) for r in residuals]) if residuals \
                else np.zeros((0, *batch))
        return Evaluation(derivatives=dx, signals=signals, residuals=res)

    def _inertia(self, structure: str, p: dict[str, Any]) -> dict[str, list[Any]]:
        """The inertia entries other blocks carry at each port of ``structure``."""
        carried: dict[str, list[Any]] = {}
        for port, carriers in self.diagram.carried.get(structure, {}).items():
            for name, local in carriers:
                function = type(self.diagram.blocks[name]).carried_inertia[local]
                carried.setdefault(port, []).append(function(p[name]))
        return carried

    def linearise(self, x0: Any = None, t: float = 0.0,
                  parameters: dict[str, Any] | None = None) -> LinearSystem:
        """The exact Jacobian ``A = df/dx`` at ``x0`` (default: rest), constraints eliminated.

        Parameters
        ----------
        x0
            Operating point ``(N, *batch)`` [SI]; rest (zeros) by default.
        t
            Time [s] of the operating point.
        parameters
            Records by block; arrays in them give the batch.

        Returns
        -------
        LinearSystem
            ``matrix`` ``(*batch, N, N)`` with the state names; with rolling
            constraints, the deflated matrix (:mod:`lgdyn.system.linear`).
        """
        p = self.parameters() if parameters is None else parameters
        n, k = self.size, self.constraint_count
        x0 = np.zeros(n) if x0 is None else np.asarray(x0)
        batch = np.broadcast_shapes(x0.shape[1:], *_record_shapes(p))
        directions = n + k
        x = _directions(x0, directions, batch)
        x[np.arange(n), np.arange(n)] += 1j * STEP
        lam = None
        if k:
            lam0 = self._consistent_multipliers(t, x0, p, batch)
            lam = np.broadcast_to(lam0[:, None], (k, directions, *batch)).astype(complex)
            lam[np.arange(k), n + np.arange(k)] += 1j * STEP
        result = self.evaluate(t, x, p, lam)
        jac = np.moveaxis(result.derivatives.imag / STEP, (0, 1), (-2, -1))
        jac = np.broadcast_to(jac, (*batch, n, directions))
        a0 = np.ascontiguousarray(jac[..., :n])
        names = _expanded_names(self.diagram)
        if not k:
            _check_finite(a0)
            return LinearSystem(matrix=a0, state_names=names, constraint_count=0,
                                deflation_rate=np.zeros(batch))
        b = np.ascontiguousarray(jac[..., n:])
        rows = np.moveaxis(np.broadcast_to(result.residuals.imag / STEP,
                                           (k, directions, *batch)), (0, 1), (-2, -1))
        rows = np.ascontiguousarray(rows[..., :n])
        a, beta, multipliers = eliminate_constraints(a0, rows, b)
        _check_finite(a)
        return LinearSystem(matrix=a, state_names=names, constraint_count=k,
                            deflation_rate=beta, constraint_rows=rows, multipliers=multipliers)

    def structure_matrices(self, name: str = "gear", t: float = 0.0,
                           parameters: dict[str, Any] | None = None) -> StructureMatrices:
        """A structure's linear matrices at rest, exactly, from its Lagrange equations.

        ``M`` (with the inertia carried at its ports), ``K = -dQ/dq`` and
        ``C = -dQ/dq'`` of its own forces (the loads held at their values at rest),
        and the rows of the hub's lateral displacement ``J_c`` and yaw ``J_psi`` at
        its first port, batched ``(*batch, n, n)``.  For analyses that close the
        loop with an exact tire transfer function (:mod:`lgdyn.analysis.exact`).
        """
        block = self.diagram.blocks[name]
        if not isinstance(block, Structure):
            raise ParameterError(name, "is not a structure")
        p = self.parameters() if parameters is None else parameters
        n = len(block.coordinates())
        rest = self.evaluate(t, np.zeros(self.size), p)
        u = self._inputs(name, block, rest.signals)
        batch = np.broadcast_shapes(*_record_shapes(p))
        x = np.zeros((self.size, 2 * n, *batch), dtype=complex)
        start = self.offsets[name]
        x[start + np.arange(2 * n), np.arange(2 * n)] += 1j * STEP
        states = self._states(name, block, x)
        forces = block.mechanics.forces(t, states, u, p[name])
        derivative = -np.moveaxis(np.array(np.broadcast_arrays(*forces)).imag / STEP, (0, 1),
                                  (-2, -1))
        derivative = np.broadcast_to(derivative, (*batch, n, 2 * n))
        still = self._states(name, block, np.zeros(self.size))
        kinematic = tuple(s.name for s in block.kinematic_inputs())
        motion = block.mechanics.kinematics(t, still, self._inputs(name, block, rest.signals,
                                                                   only=kinematic), p[name])[0]
        mass = [list(row) for row in block.mechanics.mass_matrix(still, p[name])]
        for carried in self._inertia(name, p).get(block.ports()[0], []):
            for i in range(n):
                for j in range(n):
                    mass[i][j] = mass[i][j] + sum(
                        carried[0] * motion.translation[r][i] * motion.translation[r][j]
                        + carried[r + 1] * motion.rotation[r][i] * motion.rotation[r][j]
                        for r in range(3))

        def stack(rows: Any, width: int) -> FloatArray:
            return np.moveaxis(np.array([np.broadcast_to(np.real(v), batch) for v in rows],
                                        dtype=float).reshape(len(rows) // width, width, *batch),
                               (0, 1), (-2, -1)) if width else np.zeros(0)

        matrix = stack([v for row in mass for v in row], n)
        contact = np.moveaxis(np.array([np.broadcast_to(np.real(v), batch)
                                        for v in motion.translation[1]], dtype=float), 0, -1)
        yaw = np.moveaxis(np.array([np.broadcast_to(np.real(v), batch)
                                    for v in motion.rotation[2]], dtype=float), 0, -1)
        return StructureMatrices(mass=matrix, damping=np.ascontiguousarray(derivative[..., n:]),
                                 stiffness=np.ascontiguousarray(derivative[..., :n]),
                                 contact=contact, yaw=yaw)

    def _consistent_multipliers(self, t: float, x0: Any, p: dict[str, Any],
                                batch: tuple[int, ...]) -> Any:
        """``lambda0`` with ``L (f(x0, 0) + B lambda0) = 0`` (zero at rest)."""
        k = self.constraint_count
        if not np.any(x0):
            return np.zeros((k, *batch))
        n = self.size
        x = _directions(x0, n + k, batch)
        x[np.arange(n), np.arange(n)] += 1j * STEP
        lam = np.zeros((k, n + k, *batch), dtype=complex)
        lam[np.arange(k), n + np.arange(k)] += 1j * STEP
        result = self.evaluate(t, x, p, lam)
        jac = np.moveaxis(result.derivatives.imag / STEP, (0, 1), (-2, -1))
        rows = np.moveaxis(result.residuals.imag / STEP, (0, 1), (-2, -1))[..., :n]
        f0 = np.moveaxis(result.derivatives.real[:, 0], 0, -1)
        lb = rows @ jac[..., n:]
        return np.moveaxis(np.linalg.solve(lb, -(rows @ f0[..., None]))[..., 0], -1, 0)


def _directions(x0: Any, directions: int, batch: tuple[int, ...]) -> Any:
    """``x0`` ``(N, *b)`` copied to ``(N, directions, *batch)``, complex, for the steps."""
    n, own = x0.shape[0], x0.shape[1:]
    padded = x0.reshape(n, 1, *(1,) * (len(batch) - len(own)), *own)
    return np.broadcast_to(padded, (n, directions, *batch)).astype(complex)


def _array(value: Any) -> Any:
    if isinstance(value, Table):
        return Constant(value.values)
    return value if isinstance(value, np.ndarray | float | complex) else np.asarray(value)


class Constant(np.ndarray):
    """A :class:`~lgdyn.components.block.Table`'s array: excluded from the batch shape."""

    def __new__(cls, values: np.ndarray) -> Constant:
        return np.asarray(values).view(cls)


def _record_shapes(p: dict[str, Any]) -> list[tuple[int, ...]]:
    return [np.shape(value) for rec in p.values() for value in rec
            if not isinstance(value, Constant)]


def _expanded_names(diagram: Diagram) -> tuple[str, ...]:
    """State names with vector states written out (``tire.memory_1`` ...)."""
    names: list[str] = []
    for name, block in diagram.blocks.items():
        for s in block.state_signals():
            if not s.is_vector:
                names.append(f"{name}.{s.name}")
            else:
                names.extend(f"{name}.{s.name}_{i + 1}" for i in range(s.size))
    return tuple(names)


def _rows(values: tuple[Any, ...], block: Block) -> list[Any]:
    """Derivative values split into rows (a vector state gives several)."""
    signals = block.state_signals()
    if len(values) != len(signals):
        raise ValueError(f"{type(block).__name__}: derivatives returned {len(values)} values "
                         f"for {len(signals)} states")
    rows = []
    for value, s in zip(values, signals, strict=True):
        if not s.is_vector:
            rows.append(value)
        else:
            rows.extend(value[i] for i in range(s.size))
    return rows


def _check_finite(a: FloatArray) -> None:
    if not np.all(np.isfinite(a)):
        raise ParameterError("parameters", "the linearised system matrix is not finite; check "
                                           "for extreme values or a zero speed")


def _port_outputs(name: str, block: Structure, states: Any, motions: tuple[PortMotion, ...],
                  signals: dict[tuple[str, str], Any]) -> None:
    """The hub kinematics of each port (:mod:`lgdyn.components.mechanics`)."""
    rates = [getattr(states, f"{c.field}_rate") for c in block.coordinates()]
    for port, motion in zip(block.ports(), motions, strict=True):
        velocity = [sum((j * r for j, r in zip(row, rates, strict=True)), drift)
                    for row, drift in zip(motion.translation, motion.drift, strict=True)]
        angular = [sum((j * r for j, r in zip(row, rates, strict=True)), 0.0)
                   for row in motion.rotation]
        cos, sin = motion.heading
        values = (*motion.position, *velocity, motion.yaw, angular[2], motion.camber,
                  angular[0] * cos + angular[1] * sin)
        for field, value in zip(("x", "y", "z", "vx", "vy", "vz", "yaw", "yaw_rate", "camber",
                                 "camber_rate"), values, strict=True):
            signals[(name, f"{port}.{field}")] = value


def _structure_derivatives(block: Structure, t: Any, states: Any, u: Any, p: Any,
                           motions: tuple[PortMotion, ...],
                           inertia: dict[str, list[Any]]) -> list[Any]:
    """``(q', q'')`` by Lagrange's equations with the ports' loads by virtual work."""
    n = len(block.coordinates())
    mass = [list(row) for row in block.mechanics.mass_matrix(states, p)]
    forces = list(block.mechanics.forces(t, states, u, p))
    for port, motion in zip(block.ports(), motions, strict=True):
        cos, sin = motion.heading
        f = [getattr(u, f"{port}_{c}") for c in ("fx", "fy", "fz")]
        m = [getattr(u, f"{port}_{c}") for c in ("mx", "my", "mz")]
        ground_force = (f[0] * cos - f[1] * sin, f[0] * sin + f[1] * cos, f[2])
        ground_moment = (m[0] * cos - m[1] * sin, m[0] * sin + m[1] * cos, m[2])
        for i in range(n):
            forces[i] = forces[i] + sum(motion.translation[r][i] * ground_force[r]
                                        for r in range(3)) \
                + sum(motion.rotation[r][i] * ground_moment[r] for r in range(3))
        for carried in inertia.get(port, []):
            for i in range(n):
                for j in range(n):
                    mass[i][j] = mass[i][j] + sum(
                        carried[0] * motion.translation[r][i] * motion.translation[r][j]
                        + carried[r + 1] * motion.rotation[r][i] * motion.rotation[r][j]
                        for r in range(3))
    rates = [getattr(states, f"{c.field}_rate") for c in block.coordinates()]
    if n == 1:
        accelerations = [forces[0] / mass[0][0]]
    else:
        shape = np.broadcast_shapes(*(np.shape(v) for row in mass for v in row),
                                    *(np.shape(v) for v in forces))
        kind = np.result_type(*(v for row in mass for v in row), *forces)
        matrix = np.empty((n, n, *shape), dtype=kind)
        vector = np.empty((n, *shape), dtype=kind)
        for i in range(n):
            vector[i] = forces[i]
            for j in range(n):
                matrix[i, j] = mass[i][j]
        solved = np.moveaxis(np.linalg.solve(np.moveaxis(matrix, (0, 1), (-2, -1)),
                                             np.moveaxis(vector, 0, -1)[..., None])[..., 0],
                             -1, 0)
        accelerations = [solved[i] for i in range(n)]
    return [*rates, *accelerations]
