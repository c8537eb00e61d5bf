"""A lgdyn model as a smooth autonomous vector field ``x' = f(x; lam)`` for continuation.

:func:`model_field` takes a :class:`~lgdyn.system.model.BlockModel` (the general
form) or a :class:`~lgdyn.system.assembly.GearModel` (the ``[gear]``/``[tire]``
template, expanded into its block diagram) and one or two parameters by path
(``speed``/``run.speed``, ``gear.torsional_damping``, ``tire.vertical_load``...).
The field evaluates the diagram's block equations (:class:`~lgdyn.system.evaluation.Evaluator`)
on ``m`` columns at once, each column with its own parameter values, and
differentiates them by the complex step (``h = 1e-20``: exact to rounding, no
truncation error), in the states and in the parameters.

What it refuses, with the reason:

* rolling constraints (a rigid wheel's multipliers): their exact elimination is
  linear here (:mod:`lgdyn.system.linear`, about one point); for a nonlinear field
  the reduced right-hand side needs the constraint Jacobian at every state, and its
  Jacobian second derivatives that the complex step cannot give.  Use an elastic tire;
* the forward speed as the continued parameter of a model where it is a state
  (:class:`~lgdyn.components.motion.ForwardMotion`: the aircraft decelerates).  Such a
  model (the braking loop, gear walk) is continued in its other parameters at its steady
  braking point, the speed frozen at the ``speed`` given and the ``[operating_point]``'s
  held states at the point's values, as :mod:`lgdyn.analysis.loop` linearises it;
* a right-hand side that reads the time (a runway profile, a pulse, any
  excitation over the distance run): it is not autonomous.  Found by comparing the
  rates at t = 0 with those at fixed instants up to 97 s and at every time event the
  blocks declare (a pulse's corners, and the middles between them); a source that
  changes only between those instants and declares no time event is not seen;
* a parameter that reshapes the diagram rather than a block's value (the fuselage
  attachment height, which sets the gear's mount).

Non-smooth laws (saturation, a clearance, Coulomb friction) are continued as the
blocks write them: where a block has its own smoothing parameter (the torsion
gear's ``friction_smoothing_rate``) it is set by name like any other value.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from lgdyn.components.block import Block, replaced
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.system.assembly import GearModel
from lgdyn.system.diagram import Diagram
from lgdyn.system.evaluation import STEP, Evaluator
from lgdyn.system.model import SPEED_PATHS, BlockModel
from lgdyn.system.templates import parameter_targets

#: States at which the time-independence of the right-hand side is checked [SI].
_PROBE = 1e-3
#: Times [s] compared with t = 0 in that check: several, unevenly spaced, so that a pulse
#: or ramp that starts after 1 s, or a source equal at t = 0 and t = 1, is still seen.
#: A source that changes only between these instants, or beyond the last, is not.
_PROBE_TIMES = (0.0137, 0.31, 1.0, 2.9, 11.3, 97.0)


class VectorField(Protocol):
    """A smooth autonomous field ``x' = f(x; lam)`` in SI; columns are independent points."""

    @property
    def state_names(self) -> tuple[str, ...]:
        """The ``n`` state names."""
        ...

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """The ``k`` continued parameters' names."""
        ...

    def rhs(self, x: FloatArray, lam: FloatArray) -> FloatArray:
        """``f`` ``(n, m)`` at states ``(n, m)`` and parameters ``(k, m)``."""
        ...

    def jacobian(self, x: FloatArray, lam: FloatArray) -> FloatArray:
        """``df_i/dx_j`` ``(n, n, m)``."""
        ...

    def parameter_jacobian(self, x: FloatArray, lam: FloatArray) -> FloatArray:
        """``df_i/dlam_j`` ``(n, k, m)``."""
        ...


@runtime_checkable
class LinearisedField(VectorField, Protocol):
    """A :class:`VectorField` that gives ``f`` and both Jacobians from one evaluation."""

    def linearised(self, x: FloatArray, lam: FloatArray
                   ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(rhs, jacobian, parameter_jacobian)`` at the same columns."""
        ...


def linearised(field: VectorField, x: FloatArray, lam: FloatArray
               ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``f`` ``(n, m)``, ``df/dx`` ``(n, n, m)`` and ``df/dlam`` ``(n, k, m)`` of ``field``:
    in one evaluation where the field offers it (:class:`LinearisedField`), else by its
    three methods."""
    if isinstance(field, LinearisedField):
        return field.linearised(x, lam)
    return field.rhs(x, lam), field.jacobian(x, lam), field.parameter_jacobian(x, lam)


@dataclass(frozen=True, eq=False)
class ModelField:
    """The :class:`VectorField` of a lgdyn block diagram (built by :func:`model_field`).

    Attributes
    ----------
    evaluator
        The diagram's NumPy evaluator.
    parameter_names
        The continued parameters' paths.
    targets
        For each parameter, the ``(block, field)`` pairs it sets.
    values
        The parameters' values in the model as given [SI] (a starting point).
    frozen
        The diagram's states held at fixed values (a braking model's speed and its
        operating point's held states), by name, with their values [SI]; the field's
        states are the others.
    start_state
        Where an equilibrium search starts, over :attr:`state_names` [SI]: rest, or a
        braking model's operating point.
    """

    evaluator: Evaluator
    parameter_names: tuple[str, ...]
    targets: tuple[tuple[tuple[str, str], ...], ...]
    values: tuple[float, ...]
    frozen: tuple[tuple[str, float], ...] = ()
    start_state: FloatArray | None = None

    @property
    def state_names(self) -> tuple[str, ...]:
        """``block.state`` of each row of ``x`` (the frozen states left out)."""
        held = {name for name, _ in self.frozen}
        return tuple(name for name in self.evaluator.state_names if name not in held)

    def _full(self, x: Any) -> Any:
        """The diagram's state ``(N, *batch)``: ``x`` with the frozen states inserted."""
        if not self.frozen:
            return x
        names = self.evaluator.state_names
        full = np.empty((len(names), *np.shape(x)[1:]), dtype=np.result_type(x, float))
        kept = [i for i, name in enumerate(names) if name not in dict(self.frozen)]
        full[kept] = x
        for name, value in self.frozen:
            full[names.index(name)] = value
        return full

    def _kept(self, derivatives: Any) -> Any:
        if not self.frozen:
            return derivatives
        held = dict(self.frozen)
        rows = [i for i, name in enumerate(self.evaluator.state_names) if name not in held]
        return np.asarray(derivatives)[rows]

    @property
    def diagram(self) -> Diagram:
        """The diagram the field evaluates (the continued parameters at their given values)."""
        return self.evaluator.diagram

    def __post_init__(self) -> None:
        # the records of the blocks no parameter sets, built once
        object.__setattr__(self, "_base", self.evaluator.parameters())

    def _records(self, lam: Any) -> dict[str, Any]:
        """The parameter records with each continued parameter set to its row of ``lam``."""
        records = dict(self._base)  # type: ignore[attr-defined]
        changes: dict[str, dict[str, Any]] = {}
        for row, pairs in zip(lam, self.targets, strict=True):
            for block, field in pairs:
                changes.setdefault(block, {})[field] = row
        blocks: dict[str, Block] = {
            name: replaced(self.diagram.blocks[name], change, validate=False)
            for name, change in changes.items()}
        records.update(self.evaluator.parameters(blocks))
        return records

    def _derivatives(self, x: Any, lam: Any) -> Any:
        full = self._full(x)
        derivatives = self.evaluator.evaluate(0.0, full, self._records(lam)).derivatives
        return self._kept(np.broadcast_to(derivatives, np.shape(full)))

    def rhs(self, x: FloatArray, lam: FloatArray) -> FloatArray:
        """``f(x; lam)`` ``(n, m)``."""
        x, lam = self._checked(x, lam)
        f = np.broadcast_to(self._derivatives(x, lam), x.shape)
        return np.asarray(np.real(f), dtype=float)

    def jacobian(self, x: FloatArray, lam: FloatArray) -> FloatArray:
        """``df_i/dx_j`` ``(n, n, m)`` by the complex step, all directions in one evaluation."""
        x, lam = self._checked(x, lam)
        n, m = x.shape
        stepped = np.broadcast_to(x[:, None, :], (n, n, m)).astype(complex)
        stepped[np.arange(n), np.arange(n)] += 1j * STEP
        f = np.broadcast_to(self._derivatives(stepped, lam[:, None, :]), (n, n, m))
        return np.ascontiguousarray(np.imag(f) / STEP)

    def parameter_jacobian(self, x: FloatArray, lam: FloatArray) -> FloatArray:
        """``df_i/dlam_j`` ``(n, k, m)`` by the complex step in each parameter."""
        x, lam = self._checked(x, lam)
        n, m = x.shape
        k = lam.shape[0]
        stepped = np.broadcast_to(lam[:, None, :], (k, k, m)).astype(complex)
        stepped[np.arange(k), np.arange(k)] += 1j * STEP
        states = np.broadcast_to(x[:, None, :], (n, k, m))
        f = np.broadcast_to(self._derivatives(states, stepped), (n, k, m))
        return np.ascontiguousarray(np.imag(f) / STEP)

    def linearised(self, x: FloatArray, lam: FloatArray
                   ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``f``, ``df/dx`` and ``df/dlam`` from ONE evaluation of the diagram: the ``n + k``
        complex-step directions of all ``m`` columns side by side in a flat batch of
        ``(n + k) m`` columns.  The real part of a complex-step evaluation is ``f`` to
        rounding (its error is ``O(h^2) = 1e-40`` relative), so ``f`` comes free.  The
        Python walk over the blocks, most of an evaluation's cost on a few hundred
        columns, is paid once rather than three times."""
        x, lam = self._checked(x, lam)
        n, m = x.shape
        k = lam.shape[0]
        directions = n + k
        stepped_x = np.repeat(x[:, None, :], directions, axis=1).astype(complex)
        stepped_x[np.arange(n), np.arange(n)] += 1j * STEP
        stepped_lam = np.repeat(lam[:, None, :], directions, axis=1).astype(complex)
        stepped_lam[np.arange(k), n + np.arange(k)] += 1j * STEP
        f = self._derivatives(stepped_x.reshape(n, directions * m),
                              stepped_lam.reshape(k, directions * m))
        f = np.broadcast_to(f, (n, directions * m)).reshape(n, directions, m)
        derivatives = np.imag(f) / STEP
        return (np.ascontiguousarray(np.real(f[:, 0, :])),
                np.ascontiguousarray(derivatives[:, :n, :]),
                np.ascontiguousarray(derivatives[:, n:, :]))

    def _checked(self, x: FloatArray, lam: FloatArray) -> tuple[FloatArray, FloatArray]:
        x = np.asarray(x, dtype=float)
        lam = np.asarray(lam, dtype=float)
        n, k = len(self.state_names), len(self.parameter_names)
        if x.ndim != 2 or x.shape[0] != n:
            raise ValueError(f"x: expected shape ({n}, m), got {x.shape}")
        if lam.ndim != 2 or lam.shape[0] != k:
            raise ValueError(f"lam: expected shape ({k}, m), got {lam.shape}")
        m = max(x.shape[1], lam.shape[1])
        return (np.ascontiguousarray(np.broadcast_to(x, (n, m))),
                np.ascontiguousarray(np.broadcast_to(lam, (k, m))))


def model_field(model: GearModel | BlockModel, parameters: Sequence[str],
                smoothing: float | None = None, *,
                speed: float | None = None,
                values: Mapping[str, float] | None = None) -> ModelField:
    """The vector field of ``model`` over the continued ``parameters`` (paths, 1 or 2).

    Parameters
    ----------
    model
        A general-form or template model.
    parameters
        Parameter paths; the speed is ``speed`` or ``run.speed``.
    smoothing
        Reserved for a generic smoothing of the blocks' non-smooth operations;
        lgdyn's blocks carry their own smoothing parameters (set them by path), so a
        value here is refused rather than ignored.
    speed
        The forward speed [m/s] of a template model whose speed is not continued
        (a template has no speed of its own; a general-form model has its block's).
    values
        Starting values of the continued parameters [SI] (default: the model's).

    Raises
    ------
    ParameterError
        Naming the key, for a model or parameter the field cannot take (module docstring).
    """
    if smoothing is not None:
        raise ParameterError("smoothing", "lgdyn's blocks are continued as written; set a "
                                          "block's own smoothing parameter by its path "
                                          "(e.g. gear.friction_smoothing_rate) instead")
    names = tuple(parameters)
    if not 1 <= len(names) <= 2:
        raise ParameterError("parameters", f"continue in one or two parameters, got {len(names)}")
    if len(set(_canonical(name) for name in names)) != len(names):
        raise ParameterError("parameters", f"a parameter is given twice: {', '.join(names)}")
    continued_speed = any(name in SPEED_PATHS for name in names)
    if isinstance(model, GearModel):
        if speed is None and not continued_speed:
            raise ParameterError("speed", "a [gear]/[tire] model needs the forward speed "
                                          "([run] speed) when the speed is not continued")
        targets = tuple(tuple(_template_targets(model, name)) for name in names)
        diagram = model.diagram(1.0 if speed is None else float(speed))
        start = [speed if name in SPEED_PATHS else model.value(name) for name in names]
    elif isinstance(model, BlockModel) and model.speed_is_state:
        return _braking_field(model, names, speed, values)
    elif isinstance(model, BlockModel):
        targets = tuple(tuple(model.targets(name)) for name in names)
        diagram = model.diagram()
        start = [model.value(name) for name in names]
    else:
        raise TypeError(f"model: expected a GearModel or BlockModel, got {type(model).__name__}")
    starting = _starting_values(model, names, start, values)
    evaluator = Evaluator(diagram)
    _require_unconstrained(evaluator)
    field = ModelField(evaluator=evaluator, parameter_names=names, targets=targets,
                       values=tuple(starting))
    _require_autonomous(field)
    return field


def _starting_values(model: GearModel | BlockModel, names: tuple[str, ...],
                     start: list[Any], values: Mapping[str, float] | None) -> list[float]:
    """The continued parameters' starting values: ``values`` where given, else ``start``
    (the model's), each a scalar within its parameter's bounds."""
    given = dict(values or {})
    for index, name in enumerate(names):
        if name in given:
            start[index] = given.pop(name)
    if given:
        raise ParameterError(next(iter(given)), "is not one of the continued parameters")
    for name, value in zip(names, start, strict=True):
        if value is None or np.ndim(value) != 0:
            raise ParameterError(name, "needs one scalar starting value")
        model.spec(name).require(float(value))
    return [float(value) for value in start]


def _braking_field(model: BlockModel, names: tuple[str, ...], speed: float | None,
                   values: Mapping[str, float] | None) -> ModelField:
    """The field of a model whose forward speed is a state (``forward_motion``), at its
    steady braking point: the speed frozen at ``speed`` and every state its
    ``[operating_point]`` holds frozen at the point's value, as the loop analysis
    linearises it (:func:`lgdyn.analysis.loop.braking_linearisation`: the aircraft
    decelerates by a few per cent over the seconds a gear-walk cycle needs, and that
    deceleration still loads the structure through the frame acceleration).  The
    equilibrium search starts from the operating point."""
    from lgdyn.analysis.loop import held_states

    if any(name in SPEED_PATHS for name in names):
        raise ParameterError(model.speed_block, "the forward speed is a state of this model "
                             "(forward_motion: the aircraft decelerates): it is frozen at the "
                             "braking point given by speed, not continued; continue another "
                             "parameter, or use constant_speed")
    if speed is None:
        raise ParameterError("speed", "the forward speed is a state of this model "
                             "(forward_motion): give the speed of the braking point at which "
                             "it is frozen ([run] speed)")
    start = _starting_values(model, names, [model.value(name) for name in names], values)
    at_start = model.with_values(dict(zip(names, start, strict=True)))
    point = at_start.operating_point(float(speed))
    if point.parameters:
        raise ParameterError("operating_point.adjust", "adjusts parameters at the braking "
                             "point; a continued field needs the model's own values")
    state_names = point.state_names
    frozen = tuple((name, float(point.states[state_names.index(name)]))
                   for name in held_states(model))
    evaluator = Evaluator(at_start.diagram())
    _require_unconstrained(evaluator)
    held = dict(frozen)
    kept = np.array([value for name, value in zip(state_names, point.states, strict=True)
                     if name not in held])
    field = ModelField(evaluator=evaluator, parameter_names=names,
                       targets=tuple(tuple(model.targets(name)) for name in names),
                       values=tuple(float(v) for v in start), frozen=frozen,
                       start_state=kept)
    _require_autonomous(field)
    return field


def _require_unconstrained(evaluator: Evaluator) -> None:
    if evaluator.constraint_count:
        blocks = sorted({block for block, _ in evaluator.multipliers})
        raise ParameterError(", ".join(blocks), "has a rolling constraint (a rigid wheel): "
                             "its multipliers are eliminated only about a point "
                             "(lgdyn.system.linear), not along a nonlinear branch; use an "
                             "elastic tire for continuation")


def _canonical(path: str) -> str:
    return "speed" if path in SPEED_PATHS else path


def _template_targets(model: GearModel, path: str) -> list[tuple[str, str]]:
    """The template diagram's ``(block, field)`` pairs of ``path``, the path checked."""
    model.spec(path)  # an unknown path names itself
    if path == "fuselage.attachment_height":
        raise ParameterError(path, "sets the gear's mount on the fuselage (the diagram's "
                                   "shape), not a block's value: it cannot be continued")
    return parameter_targets(path, model.dual)


def _declared_times(field: ModelField, records: dict[str, Any]) -> list[float]:
    """The instants the blocks declare as their time events (a pulse's corners, a brake's
    onset), each with the middle of the interval it opens: a source that acts only between
    the fixed probe times is seen there."""
    times: list[float] = []
    for name, block in field.diagram.blocks.items():
        declared = block.equation_set().time_events
        if declared is None:
            continue
        times.extend(float(np.real(np.ravel(value)[0])) for value in declared(records[name]))
    ordered = sorted(t for t in times if np.isfinite(t) and t > 0.0)
    middles = [0.5 * (a + b) for a, b in itertools.pairwise(ordered)]
    return [*ordered, *middles]


def _require_autonomous(field: ModelField) -> None:
    """Refuse a right-hand side that changes with time (an excitation over the distance)."""
    n = len(field.state_names)
    start = np.zeros(n) if field.start_state is None else field.start_state
    x = field._full(start[:, None] + _PROBE)
    lam = np.array(field.values, dtype=float)[:, None]
    records = field._records(lam)
    at_zero = np.asarray(field.evaluator.evaluate(0.0, x, records).derivatives)
    for time in (*_PROBE_TIMES, *_declared_times(field, records)):
        later = np.asarray(field.evaluator.evaluate(time, x, records).derivatives)
        if np.allclose(at_zero, later, rtol=1e-12, atol=0.0, equal_nan=True):
            continue
        rows = np.flatnonzero(np.any(at_zero != later, axis=-1))
        which = ", ".join(field.evaluator.state_names[i] for i in rows)
        raise ParameterError("model", f"its right-hand side reads the time (the rates of "
                                      f"{which} change with t = {time:g} s: an excitation or "
                                      "a runway profile); continuation needs an autonomous model")
