"""Transfer functions of the tire ports and the exact characteristic matrix of a gear.

With the structure of :mod:`lgdyn.components.base`, harmonic or exponential
motion ``q e^(s t)`` gives ``(y_c, psi) = P^T q`` with ``P = [J_c^T, J_psi^T]``,
and the tire returns ``(F_y, M_z) = H(s) (y_c, psi)``.  The characteristic
matrix

    K(s) = M s^2 + C s + K - P H(s) P^T

is singular exactly at the gear's roots.  For a tire with a finite state
space ``H(s) = (C_t (sI - A_t)^-1 B_t + D_t) T(s)`` with
``T(s) = [[1, 0], [s, 0], [0, 1], [0, s]]``; a tire whose ports only
approximate it (a delay, a distributed contact line) gives its closed form
through :meth:`lgdyn.components.base.Tire.exact_transfer`.
"""

from __future__ import annotations

import numpy as np

from lgdyn.components.base import TirePorts
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import ComplexArray
from lgdyn.system.assembly import GearModel, port_components


def port_transfer(ports: TirePorts, s: ComplexArray) -> ComplexArray:
    """``H(s)`` of an unbatched, constraint-free port model, shape ``(*s, 2, 2)``."""
    if ports.g.shape[-2]:
        raise ParameterError("tire.type", "a rolling constraint (the rigid wheel) has no "
                                          "transfer function; use an elastic tire")
    if ports.a.ndim != 2:
        raise ParameterError("parameters", "transfer functions take one model, not a batch")
    s = np.asarray(s, dtype=complex)
    m = ports.a.shape[-1]
    inputs = np.zeros((*s.shape, 4, 2), dtype=complex)
    inputs[..., 0, 0] = 1.0
    inputs[..., 1, 0] = s
    inputs[..., 2, 1] = 1.0
    inputs[..., 3, 1] = s
    resolvent = s[..., None, None] * np.eye(m) - ports.a
    states = np.asarray(np.linalg.solve(resolvent, ports.b @ inputs) if m
                        else np.zeros((*s.shape, 0, 2)), dtype=complex)
    out: ComplexArray = ports.c @ states + ports.d @ inputs
    return out


def has_exact_transfer(model: GearModel, speed: float) -> bool:
    """Whether a port component of ``model`` is only approximated by its ports.

    A model in the general form (:class:`~lgdyn.system.model.BlockModel`, no ``tire``
    slot) is its blocks' realisation: its roots are not refined, and a block whose
    ports only realise a closed form (``delay = "exact"``, the exact string) is refused
    rather than answered by the realisation, whose extra roots the refinement drops.
    """
    probe = np.zeros(1, dtype=complex)
    if not isinstance(model, GearModel):
        for name, block in getattr(model, "blocks", {}).items():
            if (hasattr(block, "exact_transfer")
                    and block.exact_transfer(speed, probe) is not None):
                raise ParameterError(name, "its state space only realises its closed-form "
                                           "transfer (an exact delay, the exact string), "
                                           "against which the roots are refined in the "
                                           "[gear]/[tire] form only; use that form (or "
                                           "delay = 'pade', where the block has it)")
        return False
    return any(component.exact_transfer(speed, probe) is not None
               for _, component in port_components(model.tire, model.dual)
               if hasattr(component, "exact_transfer"))


def model_transfer(model: GearModel, speed: float, s: ComplexArray) -> ComplexArray:
    """Summed ``H(s)`` of the tire (both tires and the corotation element with dual wheels)."""
    s = np.asarray(s, dtype=complex)
    total = np.zeros((*s.shape, 2, 2), dtype=complex)
    for _, component in port_components(model.tire, model.dual):
        exact = (component.exact_transfer(speed, s)
                 if hasattr(component, "exact_transfer") else None)
        total += port_transfer(component.ports(speed), s) if exact is None else exact
    return total


def characteristic_matrix(model: GearModel, speed: float, s: ComplexArray) -> ComplexArray:
    """``K(s)`` of the module docstring, shape ``(*s, n, n)``, with the exact tire transfer."""
    sm = model.structure_matrices()
    if np.ndim(sm.mass) != 2:
        raise ParameterError("parameters", "the exact characteristic matrix takes one model, "
                                           "not a batch")
    s = np.asarray(s, dtype=complex)
    loads = np.stack([np.asarray(sm.contact, float), np.asarray(sm.yaw, float)], axis=-1)
    structural = (np.asarray(sm.mass, float) * s[..., None, None] ** 2
                  + np.asarray(sm.damping, float) * s[..., None, None]
                  + np.asarray(sm.stiffness, float))
    out: ComplexArray = structural - loads @ model_transfer(model, speed, s) @ loads.T
    return out
