"""A gear structure on its tires: the unit every analysis works on, linearised from blocks.

:class:`GearModel` holds the configuration's slots (``[gear]``, ``[tire]``,
``[dual_wheels]``, ``[fuselage]``); the templates (:mod:`lgdyn.system.templates`)
expand them into a block diagram, and every linear matrix comes from that
diagram's one nonlinear source by exact differentiation
(:mod:`lgdyn.system.evaluation`): the system matrix by the complex step, with
rolling constraints eliminated exactly (:mod:`lgdyn.system.linear`), and its
parameter derivatives by dual numbers on the complex step.  The hand-derived
assembly that preceded the blocks is kept as the tests' oracle
(``tests/oracles/assembly.py``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, cast

import numpy as np

from lgdyn.components.base import Structure, StructureMatrices, Tire
from lgdyn.components.block import Block, replaced
from lgdyn.components.elements import DualWheels, Fuselage
from lgdyn.components.mechanics import Structure as MechanicalStructure
from lgdyn.components.parameters import Bound, ParameterSpec
from lgdyn.core import dual
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray, Value
from lgdyn.system.diagram import Diagram
from lgdyn.system.evaluation import STEP, Constant, ConstantDual, Evaluator
from lgdyn.system.linear import LinearSystem
from lgdyn.system.templates import Excitation, gear_diagram, parameter_targets

#: The forward speed as a sweepable parameter.
SPEED = ParameterSpec(
    name="speed", unit="m/s", bound=Bound.POSITIVE, description="forward speed", symbol="V"
)
#: Kinematics of the time domain: linearised, or with sin and cos of the yaw.
KINEMATICS = ("small_angle", "large_angle")
#: Accepted spellings of the speed in parameter paths.
SPEED_PATHS = ("speed", "run.speed")
#: The hub inputs of the gear structure that carry the side force and aligning moment.
HUB_LOADS = ("contact.fy", "contact.mz")


def port_outputs(model: GearModel, speed: Value, states: FloatArray) -> FloatArray:
    """Side force [N] and aligning moment [N m] on the gear's hub, linear in the states,
    ``(*batch, T, 2)``.

    ``states`` is ``(*batch, T, N)`` in the order of :attr:`GearModel.state_names`.
    The loads are what the structure's port receives (both tires and the corotation
    moment with dual wheels), differentiated exactly from the diagram at rest by the
    complex step; a rolling constraint's reaction enters through its multipliers,
    ``lambda = Lambda x`` of the eliminated system.
    """
    evaluator, parameters = model._evaluator_at(speed)
    diagram = evaluator.diagram
    n, k = evaluator.size, evaluator.constraint_count
    batch = np.broadcast_shapes(*(np.shape(v) for record in parameters.values() for v in record
                                  if not isinstance(v, Constant | ConstantDual)))
    directions = n + k
    x = np.zeros((n, directions, *batch), dtype=complex)
    x[np.arange(n), np.arange(n)] += 1j * STEP
    lam = np.zeros((k, directions, *batch), dtype=complex)
    lam[np.arange(k), n + np.arange(k)] += 1j * STEP
    signals = evaluator.evaluate(0.0, x, parameters, lam).signals
    rows = []
    for load in HUB_LOADS:
        value: Any = 0.0
        for source in diagram.drivers["gear"][load]:
            value = value + signals[source]
        rows.append(np.broadcast_to(np.imag(value) / STEP, (directions, *batch)))
    jacobian = np.moveaxis(np.array(rows), (0, 1), (-2, -1))  # (*batch, 2, N + k)
    loads = jacobian[..., :n]
    if k:
        system = evaluator.linearise(parameters=parameters)
        loads = loads + jacobian[..., n:] @ system.multipliers
    return np.asarray(states @ np.swapaxes(loads, -1, -2))


@dataclass(frozen=True, kw_only=True)
class GearModel:
    """A gear structure on a tire model: the unit every analysis works on.

    Parameters
    ----------
    gear
        The structure (registered in :data:`lgdyn.components.STRUCTURES`).
    tire
        The tire model (registered in :data:`lgdyn.components.TIRES`).
    """

    gear: Structure
    tire: Tire
    kinematics: str = "small_angle"
    dual: DualWheels | None = None
    fuselage: Fuselage | None = None
    # The evaluator of this gear's diagram and its parameter records, built once: a speed
    # search linearises the same diagram at hundreds of speeds (``init=False``: a copy
    # made by ``dataclasses.replace`` starts with an empty cache).
    _evaluation_cache: dict[str, Any] = dataclasses.field(
        default_factory=dict, init=False, repr=False, compare=False, hash=False)

    def __getstate__(self) -> dict[str, Any]:
        """Pickled without the evaluation cache (rebuilt on first use), so that a model
        travels to another process."""
        return {**self.__dict__, "_evaluation_cache": {}}

    def __post_init__(self) -> None:
        for name, value, kind, text in (
                ("gear", self.gear, MechanicalStructure, "a gear structure block"),
                ("tire", self.tire, Block, "a tire block"),
                ("dual", self.dual, (DualWheels, type(None)), "DualWheels or None"),
                ("fuselage", self.fuselage, (Fuselage, type(None)), "Fuselage or None")):
            if not isinstance(value, kind) or (name == "tire" and not isinstance(value, Tire)):
                raise TypeError(f"GearModel {name}: expected {text}, got "
                                f"{type(value).__name__}")
        if self.kinematics not in KINEMATICS:
            raise ParameterError(
                "run.kinematics",
                f"must be one of {', '.join(KINEMATICS)} (got {self.kinematics!r})",
            )

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the states, ``component.state``, in the order of :meth:`linearise`'s
        matrix (the block diagram's)."""
        return self._evaluator_at(1.0)[0].state_names

    def structure_matrices(self) -> StructureMatrices:
        """The gear's structural matrices, with the fuselage coupled in where given.

        The exact derivatives of its Lagrange equations at rest
        (:meth:`lgdyn.system.evaluation.Evaluator.structure_matrices`), with the
        inertia the tires carry at its hub, at a nominal speed of 1 m/s, which the
        structures' forces do not read.
        """
        cache = self._evaluation_cache  # built once: the exact analyses ask several times
        if "structure" not in cache:
            cache["structure"] = Evaluator(self.diagram(1.0)).structure_matrices("gear")
        structure: StructureMatrices = cache["structure"]
        return structure

    @property
    def state_units(self) -> dict[str, str]:
        """SI unit of each state, by name (the blocks' state declarations)."""
        units = {}
        for name, block in self._evaluator_at(1.0)[0].diagram.blocks.items():
            for s in block.state_signals():
                names = [s.name] if not s.is_vector else [f"{s.name}_{i + 1}"
                                                          for i in range(s.size)]
                units.update({f"{name}.{n}": s.unit for n in names})
        return {name: units[name] for name in self.state_names}

    def linearise(self, speed: Value) -> LinearSystem:
        """Linear system about straight running at ``speed`` [m/s] (scalar or array).

        Exactly, from the block equations of its diagram (:meth:`diagram`,
        :mod:`lgdyn.system.evaluation`).
        """
        checked = SPEED.require(speed)
        evaluator, parameters = self._evaluator_at(checked)
        return evaluator.linearise(parameters=parameters)

    def _evaluator_at(self, speed: Value) -> tuple[Evaluator, dict[str, Any]]:
        """The (cached) evaluator of this gear's diagram, with its parameter records at
        ``speed`` [m/s]: the diagram's structure does not depend on the speed, which is
        the ``run`` block's one parameter."""
        cache = self._evaluation_cache
        if "evaluator" not in cache:
            cache["evaluator"] = evaluator = Evaluator(self.diagram(1.0))
            cache["parameters"] = evaluator.parameters()
        evaluator = cache["evaluator"]
        parameters = dict(cache["parameters"])
        # the speed checked as the run block's parameter is (the same declaration), then
        # set on a copy of that block without validating it again: a speed search
        # linearises hundreds of times
        run = replaced(evaluator.diagram.blocks["run"], {"speed": SPEED.require(speed)},
                       validate=False)
        parameters["run"] = evaluator.parameters({"run": run})["run"]
        return evaluator, parameters

    def diagram(self, speed: Value, excitation: Excitation | None = None) -> Diagram:
        """The block diagram of this gear at ``speed`` [m/s] (:mod:`lgdyn.system.templates`),
        with the time-domain excitations given."""
        return gear_diagram(cast(MechanicalStructure, self.gear), cast(Block, self.tire), speed,
                            self.kinematics, self.dual, self.fuselage, excitation)

    def matrix_derivative(self, path: str, speed: float) -> FloatArray:
        """Exact ``dA/d theta`` of the system matrix at ``speed`` [SI].

        The complex-step linearisation evaluated on the dual number ``theta + eps``
        (:meth:`lgdyn.system.evaluation.Evaluator.matrix_derivative`).  A fuselage
        value enters through the fuselage block and, for the attachment height,
        through the gear's mount (:func:`lgdyn.system.templates.mount_influence`).
        """
        targets = parameter_targets(path, self.dual)
        fuselage = self.fuselage
        if path not in SPEED_PATHS:
            section, _, name = self._split(path)  # an unknown path names itself
            if section == "fuselage":
                # The fuselage's values also set the gear's mount (the attachment height):
                # the template builds the diagram from the dual fuselage.
                fuselage = self._dual_fuselage(name)
                targets = []
        diagram = gear_diagram(cast(MechanicalStructure, self.gear), cast(Block, self.tire),
                               float(speed), self.kinematics, self.dual, fuselage)
        return Evaluator(diagram).matrix_derivative(targets)[1]

    def _dual_fuselage(self, name: str) -> Fuselage:
        """The fuselage with ``name`` the dual number ``value + eps`` (:mod:`lgdyn.core.dual`)."""
        value = getattr(self.fuselage, name)
        if value is None or np.ndim(value) != 0:
            raise ParameterError(f"fuselage.{name}", "derivatives need a scalar value that "
                                                     "is set")
        return cast(Fuselage, replaced(cast(Fuselage, self.fuselage),
                                       {name: dual.Dual(float(value), 1.0)}, validate=False))

    def _split(self, path: str) -> tuple[str, Structure | Tire | DualWheels | Fuselage, str]:
        section, _, name = path.partition(".")
        component: Structure | Tire | DualWheels | Fuselage
        if section == "gear":
            component = self.gear
        elif section == "tire":
            component = self.tire
        elif section == "dual_wheels" and self.dual is not None:
            component = self.dual
        elif section == "fuselage" and self.fuselage is not None:
            component = self.fuselage
        else:
            raise ParameterError(
                path, "a parameter path is 'gear.NAME', 'tire.NAME', 'dual_wheels.NAME' "
                "(with [dual_wheels]), 'fuselage.NAME' (with [fuselage]) or 'speed'")
        if name not in component.parameter_specs():
            valid = ", ".join(component.parameter_specs()) or "none"
            raise ParameterError(
                path, f"{type(component).type_name!r} has no parameter {name!r}; valid: {valid}"
            )
        return section, component, name

    def spec(self, path: str) -> ParameterSpec:
        """The :class:`ParameterSpec` of a path such as ``gear.caster`` or ``speed``."""
        if path in SPEED_PATHS:
            return SPEED
        _, component, name = self._split(path)
        return component.parameter_specs()[name]

    def value(self, path: str) -> Value:
        """Current value of a parameter path [SI]."""
        _, component, name = self._split(path)
        value: Value = getattr(component, name)
        return value

    def with_values(self, values: dict[str, Any]) -> GearModel:
        """A copy with parameters replaced, scalars or broadcasting arrays [SI].

        Raises
        ------
        ParameterError
            For an unknown path or an invalid value, naming the path.
        """
        changes: dict[str, dict[str, Any]] = {"gear": {}, "tire": {}, "dual_wheels": {},
                                              "fuselage": {}}
        for path, value in values.items():
            section, _, name = self._split(path)
            changes[section][name] = value
        try:
            gear = dataclasses.replace(self.gear, **changes["gear"])  # type: ignore[type-var]
        except ParameterError as error:
            raise error.within("gear") from None
        try:
            tire = dataclasses.replace(self.tire, **changes["tire"])  # type: ignore[type-var]
        except ParameterError as error:
            raise error.within("tire") from None
        dual = self.dual
        if changes["dual_wheels"]:
            try:
                dual = dataclasses.replace(self.dual,  # type: ignore[type-var]
                                           **changes["dual_wheels"])
            except ParameterError as error:
                raise error.within("dual_wheels") from None
        fuselage = self.fuselage
        if changes["fuselage"]:
            try:
                fuselage = dataclasses.replace(self.fuselage,  # type: ignore[type-var]
                                               **changes["fuselage"])
            except ParameterError as error:
                raise error.within("fuselage") from None
        return GearModel(gear=gear, tire=tire, kinematics=self.kinematics, dual=dual,
                         fuselage=fuselage)
