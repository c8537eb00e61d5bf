"""A gear ready for the time integrator: compiled kernels, parameter vectors, outputs.

:func:`time_domain` expands a :class:`~lgdyn.system.assembly.GearModel` with its
excitations into a block diagram (:mod:`lgdyn.system.templates`), compiles it
(:mod:`lgdyn.system.codegen`) and fills the parameter vectors of a batch.
The signals of a finished run (the loads on the structure, the tires'
vertical loads) are evaluated afterwards from the states, by the same block
equations in NumPy, at every output time at once.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from lgdyn.core.types import FloatArray
from lgdyn.system.codegen import CompiledSystem, compile_diagram
from lgdyn.system.diagram import Diagram
from lgdyn.system.evaluation import Constant, Evaluator
from lgdyn.system.records import record
from lgdyn.system.templates import Excitation


@dataclass(frozen=True)
class TimeDomainModel:
    """The compiled kernels and parameter vectors of one gear and its excitations."""

    diagram: Diagram
    compiled: CompiledSystem
    parameters: FloatArray

    @property
    def state_names(self) -> tuple[str, ...]:
        """The states, in the order of the integrator's vector."""
        return Evaluator(self.diagram).state_names

    def signals(self, times: FloatArray, states: FloatArray,
                names: tuple[tuple[str, str], ...]) -> dict[tuple[str, str], FloatArray]:
        """Signals ``(block, output)`` along histories ``states`` ``(*batch, T, N)`` [SI].

        Evaluated in NumPy from the block equations; NaN where a run stopped.
        """
        evaluator = Evaluator(self.diagram)
        x = np.moveaxis(states, -1, 0)
        result = evaluator.evaluate(np.asarray(times), x, _along_time(evaluator.parameters()))
        shape = states.shape[:-1]
        return {name: np.broadcast_to(np.real(result.signals[name]), shape).copy()
                for name in names}

    def structure_loads(self, times: FloatArray, states: FloatArray) -> FloatArray:
        """Side force [N] and yaw moment [N m] on the structure's hub, ``(*batch, T, 2)``."""
        drivers = self.diagram.drivers["gear"]
        wanted = tuple(src for signal in ("contact.fy", "contact.mz")
                       for src in drivers[signal])
        values = self.signals(times, states, wanted)
        shape = states.shape[:-1]
        loads = np.zeros((*shape, 2))
        for column, signal in enumerate(("contact.fy", "contact.mz")):
            for source in drivers[signal]:
                loads[..., column] += values[source]
        return loads


def _along_time(parameters: dict[str, Any]) -> dict[str, Any]:
    """Parameter records whose batched values gain a trailing axis for the output times."""
    out = {}
    for name, rec in parameters.items():
        values = [v if isinstance(v, Constant) or np.ndim(v) == 0 else np.asarray(v)[..., None]
                  for v in rec]
        out[name] = record(rec._fields, values)
    return out


def time_domain(model: Any, speed: Any, excitation: Excitation | None = None) -> TimeDomainModel:
    """The time-domain model of ``model`` (a block gear) at ``speed`` [m/s] with excitations."""
    diagram = model.diagram(speed, excitation)
    compiled = compile_diagram(diagram)
    return TimeDomainModel(diagram=diagram, compiled=compiled,
                           parameters=compiled.layout.vectors(diagram.blocks))
