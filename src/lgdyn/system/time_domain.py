"""A gear ready for the time integrator: compiled kernels, parameter vectors, outputs.

:func:`time_domain` takes the block diagram of a model with its excitations (a
:class:`~lgdyn.system.assembly.GearModel` expanded by :mod:`lgdyn.system.templates`,
or any :class:`~lgdyn.system.model.BlockModel`), compiles it
(:mod:`lgdyn.system.codegen`, the blocks' declared events with it) and fills the
parameter vectors of a batch.
The watched signals (the loads on the structure, the tires' vertical
loads) are compiled for the solver, which finds their extrema on its dense
solution; their histories on the output times are evaluated afterwards by
the same compiled kernel (:meth:`TimeDomainModel.outputs`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from lgdyn.components.mechanics import Structure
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
    watched: tuple[tuple[tuple[str, str], ...], ...]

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

    def outputs(self, times: FloatArray, states: FloatArray) -> FloatArray:
        """The watched sums (:func:`watched_loads`) along histories ``states``
        ``(*batch, T, N)``, ``(*batch, T, m)``.

        By the compiled ``watched`` kernel that the solver calls (the same block
        equations, already compiled for the run), at every output time; NaN where a
        run stopped.  NumPy's evaluation of the whole diagram on 4001 times took a
        quarter of a 1 s fuselage run.
        """
        batch, (samples, size) = states.shape[:-2], states.shape[-2:]
        vectors = np.broadcast_to(self.parameters, (*batch, self.parameters.shape[-1]))
        out = self.compiled.watched_history(
            np.asarray(times, dtype=float), states.reshape(-1, samples, size),
            vectors.reshape(-1, self.parameters.shape[-1]))
        return out.reshape(*batch, samples, len(self.watched))


def _along_time(parameters: dict[str, Any]) -> dict[str, Any]:
    """Parameter records whose batched values gain a trailing axis for the output times."""
    out = {}
    for name, rec in parameters.items():
        values = [v if isinstance(v, Constant) or np.ndim(v) == 0 else np.asarray(v)[..., None]
                  for v in rec]
        out[name] = record(rec._fields, values)
    return out


def watched_loads(diagram: Diagram, vertical: bool) -> tuple[tuple[tuple[str, str], ...], ...]:
    """The side force and yaw moment on the structure's hub (each the sum of its drivers),
    and with ``vertical`` the dual wheels' right and left vertical loads.

    The structure is the template's ``gear``, else the one structure whose ``contact``
    port takes a side force or a yaw moment; a diagram without one (a braked wheel's
    fore-aft loads only) watches no loads: ``()``.
    """
    carriers = [name for name, block in diagram.blocks.items()
                if isinstance(block, Structure) and "contact" in block.ports()
                and (diagram.drivers[name]["contact.fy"] or diagram.drivers[name]["contact.mz"])]
    structure = "gear" if "gear" in carriers else carriers[0] if len(carriers) == 1 else None
    if structure is None:
        return ()
    drivers = diagram.drivers[structure]
    terms: tuple[tuple[tuple[str, str], ...], ...] = (drivers["contact.fy"],
                                                       drivers["contact.mz"])
    if vertical:
        terms += ((("dual_wheels", "load_right"),), (("dual_wheels", "load_left"),))
    return terms


def time_domain(model: Any, speed: Any, excitation: Excitation | None = None,
                vertical: bool = False) -> TimeDomainModel:
    """The time-domain model of ``model`` at ``speed`` [m/s] with excitations: anything
    with ``diagram(speed, excitation)`` (a block gear, a
    :class:`~lgdyn.system.model.BlockModel`); its watched outputs are the loads on the
    structure (:func:`watched_loads`; with ``vertical`` the tires' vertical loads)."""
    diagram = model.diagram(speed, excitation)
    watched = watched_loads(diagram, vertical)
    compiled = compile_diagram(diagram, watched)
    return TimeDomainModel(diagram=diagram, compiled=compiled,
                           parameters=compiled.layout.vectors(diagram.blocks), watched=watched)
