"""Operating points: steady states of a block diagram by Newton's method with the exact Jacobian.

:func:`equilibrium` solves, for the unknown states and parameters,

    f_i(x; p) = 0      for every state i not held,
    y_k(x; p) = target_k   for every signal target,

with the Jacobian of both from the complex step (exact to rounding, as for
linearisation; :mod:`lgdyn.system.evaluation`).  Typical uses:

* the static deflection of a gear under load: every state free;
* steady braking at a slip-ratio target: the forward speed and the distance
  held (the aircraft decelerates; the other states are quasi-steady at that
  speed), the brake pressure adjusted until the tire's slip ratio is the
  target;
* steady rolling with a side load.

Newton's steps are damped by halving until the residual norm falls (Dennis &
Schnabel, *Numerical Methods for Unconstrained Optimization and Nonlinear
Equations*, SIAM 1996, sec. 6.3).  A point is returned only when the scaled
residual is below the tolerance; otherwise :class:`EquilibriumError` says how
far it got.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.system.diagram import Diagram
from lgdyn.system.evaluation import STEP, Evaluator
from lgdyn.system.records import record


class EquilibriumError(ParameterError):
    """Newton's method did not reach an operating point."""


@dataclass(frozen=True)
class OperatingPoint:
    """A steady state of a diagram.

    Attributes
    ----------
    states
        ``x0`` [SI] in the order of :attr:`state_names`.
    state_names
        The diagram's states.
    parameters
        The adjusted parameters [SI], by ``block.parameter``.
    derivatives
        ``f(x0)`` [SI/s]: zero but for the held states (the decelerating speed).
    signals
        The targeted signals' values at the point.
    residual
        The final scaled residual norm.
    iterations
        Newton iterations used.
    """

    states: FloatArray
    state_names: tuple[str, ...]
    parameters: dict[str, float]
    derivatives: FloatArray
    signals: dict[str, float]
    residual: float
    iterations: int

    def to_dict(self) -> dict[str, Any]:
        """The point in SI, for JSON."""
        return {"states": dict(zip(self.state_names, map(float, self.states), strict=True)),
                "parameters": self.parameters,
                "derivatives": dict(zip(self.state_names, map(float, self.derivatives),
                                        strict=True)),
                "signals": self.signals, "residual": self.residual,
                "iterations": self.iterations}


def equilibrium(diagram: Diagram, guess: Mapping[str, float] | None = None,
                hold: Sequence[str] = (), adjust: Sequence[str] = (),
                targets: Mapping[str, float] | None = None, t: float = 0.0,
                tolerance: float = 1e-10, max_iterations: int = 50) -> OperatingPoint:
    """Find an operating point; see the module docstring.

    Parameters
    ----------
    diagram
        The block diagram (scalar parameters).
    guess
        Starting values by state name [SI]; the others start at zero.
    hold
        States kept at their guess, whose own equations are dropped.
    adjust
        Parameters ``block.name`` that become unknowns, one per target.
    targets
        Required values of output signals, ``"block.signal"`` [SI].
    t
        Time [s] at which the equations are evaluated.
    tolerance
        On the residual, each equation scaled by the size of its terms.
    max_iterations
        Newton iterations at most.

    Raises
    ------
    EquilibriumError
        Where Newton's method does not converge.
    """
    evaluator = Evaluator(diagram)
    names = evaluator.state_names
    targets = dict(targets or {})
    if len(adjust) != len(targets):
        raise ParameterError("adjust", f"give one adjusted parameter per target "
                                       f"({len(adjust)} for {len(targets)})")
    for name in (*(guess or {}), *hold):
        if name not in names:
            raise ParameterError(name, f"no such state; states: {', '.join(names)}")
    if evaluator.constraint_count:
        raise ParameterError("tire", "operating points of constrained gears are not solved")
    x = np.zeros(len(names))
    for name, value in (guess or {}).items():
        x[names.index(name)] = value
    free = [i for i, name in enumerate(names) if name not in hold]
    base = evaluator.parameters()
    slots = [_parameter_slot(path, base) for path in adjust]
    wanted = [_signal(path, diagram) for path in targets]
    goal = np.array(list(targets.values()), dtype=float)
    unknowns = np.concatenate([x[free], [float(getattr(base[b], f)) for b, f in slots]])

    def residual(z: Any) -> tuple[Any, Any]:
        """The equations at unknowns ``z`` ``(U, *d)``, and their scale."""
        states = np.broadcast_to(x.reshape(-1, *(1,) * (z.ndim - 1)),
                                 (len(names), *z.shape[1:])).astype(z.dtype)
        states[free] = z[:len(free)]
        p = dict(base)
        for (block, field), value in zip(slots, z[len(free):], strict=True):
            rec = p[block]
            p[block] = record(rec._fields, [value if n == field else v
                                            for n, v in zip(rec._fields, rec, strict=True)])
        result = evaluator.evaluate(t, states, p)
        rows = [result.derivatives[i] for i in free]
        rows += [result.signals[w] - g for w, g in zip(wanted, goal, strict=True)]
        return np.array(np.broadcast_arrays(*rows)) if rows else np.zeros((0, *z.shape[1:])), \
            result

    size = unknowns.size
    if size == 0:
        raise ParameterError("hold", "nothing left to solve for")
    norm = np.inf
    for iteration in range(max_iterations + 1):
        directions = np.broadcast_to(unknowns[:, None], (size, size)).astype(complex)
        directions[np.arange(size), np.arange(size)] += 1j * STEP
        values, _ = residual(np.concatenate([unknowns[:, None].astype(complex), directions],
                                            axis=1))
        current = values[:, 0].real
        jacobian = values[:, 1:].imag / STEP
        scale = np.maximum(np.abs(jacobian) @ np.maximum(np.abs(unknowns), 1.0), 1e-300)
        norm = float(np.linalg.norm(current / scale, np.inf))
        if norm < tolerance:
            break
        if iteration == max_iterations:
            break
        try:
            step = np.linalg.solve(jacobian, -current)
        except np.linalg.LinAlgError:
            raise EquilibriumError("equilibrium", "the Jacobian is singular: the held states, "
                                "adjusted parameters and targets do not fix a point") from None
        length = 1.0
        for _ in range(30):
            trial = unknowns + length * step
            trial_values, _ = residual(trial[:, None])
            trial_norm = float(np.linalg.norm(trial_values[:, 0].real / scale, np.inf))
            if np.isfinite(trial_norm) and trial_norm < norm:
                break
            length *= 0.5
        unknowns = trial
    if not norm < tolerance:
        raise EquilibriumError("equilibrium", f"Newton's method stopped at scaled residual "
                                           f"{norm:.3g} after {max_iterations} iterations; "
                                           "give a better guess or hold more states")
    final = unknowns[:, None]
    _, result = residual(final)
    states = np.array(x)
    states[free] = unknowns[:len(free)]
    return OperatingPoint(
        states=states, state_names=names,
        parameters={path: float(v) for path, v in zip(adjust, unknowns[len(free):],
                                                      strict=True)},
        derivatives=np.real(result.derivatives[:, 0]).astype(float),
        signals={path: float(np.real(result.signals[w]).ravel()[0])
                 for path, w in zip(targets, wanted, strict=True)},
        residual=norm, iterations=iteration)


def _parameter_slot(path: str, base: dict[str, Any]) -> tuple[str, str]:
    block, _, name = path.partition(".")
    if block not in base or name not in base[block]._fields:
        raise ParameterError(path, "no such block parameter to adjust")
    if np.ndim(getattr(base[block], name)):
        raise ParameterError(path, "an adjusted parameter takes one value, not a sweep")
    return block, name


def _signal(path: str, diagram: Diagram) -> tuple[str, str]:
    block, _, name = path.partition(".")
    if block not in diagram.blocks or name not in {s.name for s in
                                                    diagram.blocks[block].output_signals()}:
        raise ParameterError(path, "no such output signal to target")
    return block, name
