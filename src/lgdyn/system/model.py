"""A model in the general form: named blocks and their connections, for any gear.

:class:`BlockModel` is what an analysis needs of a model, for any diagram:
its states, its parameters by path (``block.parameter``), linearisation at
a forward speed, exact parameter derivatives, and the diagram itself for
simulation.  :class:`~lgdyn.system.assembly.GearModel` (the configuration's
``[gear]``/``[tire]`` slots) expands into one through
:mod:`lgdyn.system.templates`; a configuration that lists ``[[block]]`` and
``[[connection]]`` tables gives one directly.

The forward speed is whichever block drives the ``speed`` signal:

* a :class:`~lgdyn.components.motion.ConstantSpeed` block: the speed is its
  parameter, and a linearisation is about rest at that speed;
* a :class:`~lgdyn.components.motion.ForwardMotion` block (the speed a state,
  as in braking): a linearisation is about the operating point with that
  speed held (:func:`~lgdyn.system.equilibrium.equilibrium`; the other held
  states, adjusted parameters and targets of :attr:`BlockModel.operating`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from lgdyn.components.block import Block, replaced
from lgdyn.components.motion import ConstantSpeed, ForwardMotion
from lgdyn.components.parameters import Bound, ParameterSpec
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray, Value
from lgdyn.system.diagram import Diagram, Mount, interconnect
from lgdyn.system.equilibrium import OperatingPoint, continued_equilibrium, equilibrium
from lgdyn.system.evaluation import Evaluator
from lgdyn.system.linear import LinearSystem
from lgdyn.system.templates import Excitation

#: The forward speed as a sweepable parameter.
SPEED = ParameterSpec(
    name="speed", unit="m/s", bound=Bound.POSITIVE, description="forward speed", symbol="V"
)
#: Accepted spellings of the speed in parameter paths.
SPEED_PATHS = ("speed", "run.speed")


@dataclass(frozen=True)
class Operating:
    """How the operating point of a model whose speed is a state is found.

    ``hold`` states kept at their given values (the speed always), ``guess``
    starting values, ``adjust`` parameters solved for,
    one per ``targets`` entry (``block.signal`` -> value) (:mod:`lgdyn.system.equilibrium`).
    """

    hold: tuple[str, ...] = ()
    guess: Mapping[str, float] = field(default_factory=dict)
    adjust: tuple[str, ...] = ()
    targets: Mapping[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class BlockModel:
    """Blocks joined by named signals; see the module docstring.

    Attributes
    ----------
    blocks
        Block instances by name (the state prefix), in stacking order.
    connections
        ``(source, target)`` pairs (:func:`~lgdyn.system.diagram.interconnect`).
    carriers, mounts
        As :func:`~lgdyn.system.diagram.interconnect` takes them.
    operating
        The operating point's conditions, for a speed that is a state.
    """

    blocks: Mapping[str, Block]
    connections: tuple[tuple[str, str], ...] = ()
    carriers: tuple[tuple[str, str], ...] = ()
    mounts: tuple[Mount, ...] = ()
    operating: Operating = field(default_factory=Operating)
    # The evaluator of this model's diagram and its parameter records, built once (the
    # diagram is validated and its evaluation plan gathered once, not per linearisation:
    # a speed search linearises hundreds of times); ``init=False``: a copy made by
    # ``dataclasses.replace`` (``with_values``) starts with an empty cache.
    _evaluation_cache: dict[str, Any] = field(
        default_factory=dict, init=False, repr=False, compare=False, hash=False)

    def __post_init__(self) -> None:
        for name, block in self.blocks.items():
            if not isinstance(block, Block):
                raise TypeError(f"blocks[{name!r}]: expected a lgdyn Block, got "
                                f"{type(block).__name__}")
        self._evaluator()  # every connection checked at construction

    def __getstate__(self) -> dict[str, Any]:
        """Pickled without the evaluation cache (rebuilt on first use)."""
        return {**self.__dict__, "_evaluation_cache": {}}

    def _evaluator(self) -> Evaluator:
        """The (cached) evaluator of :meth:`diagram`, as given."""
        cache = self._evaluation_cache
        if "evaluator" not in cache:
            cache["evaluator"] = evaluator = Evaluator(self.diagram())
            cache["parameters"] = evaluator.parameters()
        evaluator = cache["evaluator"]
        return evaluator

    # -- the speed ------------------------------------------------------------------------
    @property
    def speed_block(self) -> str:
        """The block that drives the forward speed."""
        drivers = [name for name, block in self.blocks.items()
                   if isinstance(block, ConstantSpeed | ForwardMotion)]
        if len(drivers) != 1:
            raise ParameterError("speed", "a model needs one block that drives the forward "
                                          "speed (constant_speed or forward_motion), found "
                                          f"{len(drivers)}")
        return drivers[0]

    @property
    def speed_is_state(self) -> bool:
        """Whether the forward speed is a state (braking) rather than a parameter."""
        return isinstance(self.blocks[self.speed_block], ForwardMotion)

    def diagram(self, speed: Value | None = None,
                excitation: Excitation | None = None) -> Diagram:
        """The validated diagram, with the constant speed set to ``speed`` [m/s] if given,
        and the time-domain excitations of ``excitation``.

        Of those, the general form takes the torque pulse, as the block ``pulse``
        driving the one free ``steering_moment`` input (of the one structure that
        has it); a runway profile and the barrier are the template's (they sit
        between a named gear and its tires) and are refused here.
        """
        blocks = dict(self.blocks)
        if speed is not None and not self.speed_is_state:
            name = self.speed_block
            blocks[name] = dataclasses.replace(blocks[name], speed=speed)  # type: ignore[type-var]
        connections = self.connections
        if excitation is not None:
            connections += self._excitation(blocks, excitation)
        return interconnect(blocks, connections, carriers=self.carriers, mounts=self.mounts)

    def _excitation(self, blocks: dict[str, Block], excitation: Excitation
                    ) -> tuple[tuple[str, str], ...]:
        """Add the excitation's blocks to ``blocks``; the connections that join them."""
        for key, given in (("runway_profile", excitation.profile),
                           ("barrier", excitation.barrier)):
            if given is not None:
                raise ParameterError(key, "is an excitation of the [gear]/[tire] template "
                                          "(between its gear and tires); a model in the "
                                          "general form takes a torque pulse only")
        if excitation.pulse is None:
            return ()
        if "pulse" in blocks:
            raise ParameterError("torque_pulse", "the model already has a block named "
                                                 "'pulse'; rename it")
        free = [name for name, block in blocks.items()
                if any(s.name == "steering_moment" for s in block.input_signals())
                and not any(target == f"{name}.steering_moment"
                            for _, target in self.connections)]
        if len(free) != 1:
            raise ParameterError("torque_pulse", "needs one block with an unconnected "
                                 f"steering_moment input; found {len(free)}"
                                 + (f" ({', '.join(free)})" if free else ""))
        blocks["pulse"] = excitation.pulse
        return (("pulse.moment", f"{free[0]}.steering_moment"),)

    def starting_point(self, speed: Value) -> tuple[BlockModel, FloatArray]:
        """Where a simulation at ``speed`` [m/s] starts: the model to integrate and its
        states ``(*shape(speed), N)``.

        A constant speed: this model, at rest.  A speed that is a state: the
        operating point at each speed (:meth:`operating_point`), with its
        adjusted parameters set (arrays over the speeds).
        """
        checked = SPEED.require(speed)
        shape = np.shape(checked)
        if not self.speed_is_state:
            return self, np.zeros((*shape, len(self.state_names)))
        points = self.operating_points([float(v) for v in np.atleast_1d(checked).ravel()])
        states = np.stack([point.states for point in points]).reshape(*shape, -1)
        adjusted: dict[str, Any] = dict(points[0].parameters) if not shape else {
            path: np.array([point.parameters[path] for point in points]).reshape(shape)
            for path in points[0].parameters}
        return (self.with_values(adjusted) if adjusted else self), states

    # -- analyses' view ------------------------------------------------------------------
    @property
    def state_names(self) -> tuple[str, ...]:
        """The states, ``block.state``."""
        return self._evaluator().state_names

    @property
    def state_units(self) -> dict[str, str]:
        """SI unit of each state, by name."""
        units = {}
        for name, block in self.blocks.items():
            for s in block.state_signals():
                names = [s.name] if s.size == 1 else [f"{s.name}_{i + 1}"
                                                      for i in range(s.size)]
                units.update({f"{name}.{n}": s.unit for n in names})
        return units

    def operating_point(self, speed: float) -> OperatingPoint:
        """The steady (quasi-steady, the speed held) state at ``speed`` [m/s]."""
        return self.operating_points([speed])[0]

    def operating_points(self, speeds: Sequence[float]) -> list[OperatingPoint]:
        """The operating point at each of ``speeds`` [m/s].  Where the guess gives the
        speed it was written for, each is continued in speed from the point there
        (:func:`~lgdyn.system.equilibrium.continued_equilibrium`); otherwise each is
        solved from the guess.  Kept per list of speeds: the model cannot change
        (``with_values`` makes another, with an empty cache), and one ``lgdyn eig`` asks
        for the same point up to five times (its roots, their names, the frozen loop's
        verdict, the printed point), each a Newton solve."""
        key = tuple(float(v) for v in speeds)
        kept = self._evaluation_cache.setdefault("operating_points", {})
        if key not in kept:
            kept[key] = self._solve_operating_points(key)
        return list(kept[key])

    def _solve_operating_points(self, speeds: Sequence[float]) -> list[OperatingPoint]:
        """:meth:`operating_points`, solved."""
        speed_state = f"{self.speed_block}.speed"
        hold = tuple(dict.fromkeys((speed_state, *self.operating.hold)))
        if set(hold) >= set(self.state_names) and not self.operating.adjust:
            return [_held_point(self.diagram(), {**self.operating.guess,  # nothing to solve
                                                 speed_state: float(speed)})
                    for speed in speeds]
        adjust, targets = self.operating.adjust, self.operating.targets
        if speed_state in self.operating.guess:
            return continued_equilibrium(self.diagram(), dict(self.operating.guess),
                                         speed_state, [float(v) for v in speeds], hold=hold,
                                         adjust=adjust, targets=targets)
        return [equilibrium(self.diagram(), guess={**self.operating.guess,
                                                   speed_state: float(speed)},
                            hold=hold, adjust=adjust, targets=targets)
                for speed in speeds]

    def linearise(self, speed: Value) -> LinearSystem:
        """The exact linearisation at ``speed`` [m/s] (scalar or array).

        A constant speed: about rest.  A speed that is a state: about the operating
        point at that speed (:meth:`operating_point`), one per speed.
        """
        checked = SPEED.require(speed)
        if not self.speed_is_state:
            # the diagram at ``checked`` is this one with the speed block's parameter set:
            # the cached evaluator, that block's record replaced
            evaluator, name = self._evaluator(), self.speed_block
            parameters = dict(self._evaluation_cache["parameters"])
            # ``checked`` passed the speed's declaration (the block's own bounds): the
            # block's copy is not validated again
            at_speed = replaced(self.blocks[name], {"speed": checked}, validate=False)
            parameters[name] = evaluator.parameters({name: at_speed})[name]
            return evaluator.linearise(parameters=parameters)
        systems = []
        for point in self.operating_points([float(v) for v in np.atleast_1d(checked).ravel()]):
            evaluator = Evaluator(self._adjusted(point))
            systems.append(evaluator.linearise(point.states))
        if np.ndim(checked) == 0:
            return systems[0]
        shape = np.shape(checked)
        return LinearSystem(
            matrix=np.stack([s.matrix for s in systems]).reshape(*shape, *systems[0].matrix.shape),
            state_names=systems[0].state_names, constraint_count=systems[0].constraint_count,
            deflation_rate=np.stack([np.asarray(s.deflation_rate) for s in systems]).reshape(shape))

    def _adjusted(self, point: OperatingPoint) -> Diagram:
        """The diagram with the operating point's adjusted parameters set."""
        if not point.parameters:
            return self.diagram()
        return self.with_values(point.parameters).diagram()

    def matrix_derivative(self, path: str, speed: float) -> FloatArray:
        """Exact ``dA/dtheta`` at ``speed`` [m/s] (dual numbers on the complex step)."""
        targets = self.targets(path)
        if not self.speed_is_state:
            return Evaluator(self.diagram(float(speed))).matrix_derivative(targets)[1]
        point = self.operating_point(float(speed))
        return Evaluator(self._adjusted(point)).matrix_derivative(targets, point.states)[1]

    def targets(self, path: str) -> list[tuple[str, str]]:
        """The ``(block, field)`` pairs that the parameter ``path`` sets."""
        if path in SPEED_PATHS:
            if self.speed_is_state:
                raise ParameterError(path, "the speed is a state of this model: it is held at "
                                           "the operating point, not a parameter")
            return [(self.speed_block, "speed")]
        self.spec(path)
        block, _, name = path.partition(".")
        return [(block, name)]

    def spec(self, path: str) -> ParameterSpec:
        """The declaration of a parameter path ``block.parameter`` (or ``speed``)."""
        if path in SPEED_PATHS:
            return SPEED
        block, _, name = path.partition(".")
        if block not in self.blocks:
            raise ParameterError(path, f"no block {block!r}; blocks: {', '.join(self.blocks)}")
        specs = self.blocks[block].parameter_specs()
        if name not in specs:
            raise ParameterError(path, f"{type(self.blocks[block]).type_name!r} has no "
                                       f"parameter {name!r}; valid: {', '.join(specs) or 'none'}")
        return specs[name]

    def value(self, path: str) -> Value:
        """A parameter's current value [SI]."""
        if path in SPEED_PATHS:
            return self.blocks[self.speed_block].speed  # type: ignore[attr-defined]
        self.spec(path)
        block, _, name = path.partition(".")
        return getattr(self.blocks[block], name)

    def with_values(self, values: Mapping[str, Any]) -> BlockModel:
        """A copy with parameters replaced [SI], scalars or broadcasting arrays."""
        changes: dict[str, dict[str, Any]] = {}
        for path, value in values.items():
            if path in SPEED_PATHS:
                path = f"{self.speed_block}.speed"
            self.spec(path)
            block, _, name = path.partition(".")
            changes.setdefault(block, {})[name] = value
        blocks = dict(self.blocks)
        for block, change in changes.items():
            try:
                blocks[block] = dataclasses.replace(blocks[block], **change)  # type: ignore[type-var]
            except ParameterError as error:
                raise error.within(block) from None
        return dataclasses.replace(self, blocks=blocks)


def _held_point(diagram: Diagram, guess: Mapping[str, float]) -> OperatingPoint:
    """The operating point of a diagram whose states are all held (an aircraft whose
    only state is its speed): the held values, their derivatives evaluated there."""
    evaluator = Evaluator(diagram)
    names = evaluator.state_names
    states = np.array([float(guess.get(name, 0.0)) for name in names])
    result = evaluator.evaluate(0.0, states[:, None])
    return OperatingPoint(states=states, state_names=names, parameters={},
                          derivatives=np.real(result.derivatives[:, 0]).astype(float),
                          signals={}, residual=0.0, iterations=0)
