"""Somieski's nonlinear nose gear as an XPP ``.ode`` text, for the external oracle.

The text is generated from lgdyn's parameters (:func:`parameters_of`) and holds the
same equations as the assembled model of examples/somieski_nlg_nonlinear.toml
(torsion gear with large-angle kinematics, relaxation tire with ``atan`` slip, the
side force saturated beyond ``delta`` and the half-sine aligning moment cut off
beyond ``alpha_g``, both rounded by ``tire.saturation_smoothing = w > 0``):

    psi' = r
    r'   = (-k psi - c r - e F_y + M_z) / I_z
    w'   = V sin(psi) + (e - a) r - (V |cos psi| / sigma) w
    alpha = atan(w / sigma)
    F_y  = C_Falpha clip_w(alpha, delta)
    M_z  = -C_Malpha (alpha_g/pi) sin(pi clip_w(alpha, alpha_g)/alpha_g) - (kappa/V) r

with ``clip_w(x, d) = x - s(x - d) + s(-x - d)``, ``s(z) = max(z, 0) + w ln(1 +
exp(-|z|/w))`` (lgdyn.components.tires._smoothing).  Each right-hand side is one
expression string in the syntax XPP and Python share (``sin cos atan abs exp ln max``,
no powers), so :func:`python_rhs` evaluates the very strings that the ``.ode`` file
holds: the test checks them against lgdyn's field to rounding before XPP runs them.
Nothing in ``src`` imports this module, and it imports no GPL code (XPP runs in a
subprocess, ``tests/oracles/xpp_driver.py``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

#: lgdyn's parameter paths by the short names of the ``.ode`` text.
PATHS = {
    "iz": "gear.yaw_inertia",
    "k": "gear.torsional_stiffness",
    "c": "gear.torsional_damping",
    "e": "gear.caster",
    "cf": "tire.cornering_stiffness",
    "cm": "tire.aligning_stiffness",
    "sig": "tire.relaxation_length",
    "ah": "tire.half_contact_length",
    "kap": "tire.tread_width_moment",
    "d": "tire.saturation_angle",
    "ag": "tire.aligning_cutoff_angle",
    "ws": "tire.saturation_smoothing",
}
#: The state names of the text, in lgdyn's order (gear.yaw, gear.yaw_rate, tire.deflection).
STATES = ("psi", "r", "w")


def _plus(z: str) -> str:
    return f"(max({z},0)+ws*ln(1+exp(-abs({z})/ws)))"


def _clip(x: str, limit: str) -> str:
    return f"({x}-{_plus(f'{x}-{limit}')}+{_plus(f'-{x}-{limit}')})"


#: The auxiliary quantities, in order, then the three right-hand sides.
FIXED = (
    ("alpha", "atan(w/sig)"),
    ("fy", f"cf*{_clip('alpha', 'd')}"),
    ("mz", f"-cm*ag/pi*sin(pi*{_clip('alpha', 'ag')}/ag)-kap/v*r"),
)
RHS = (
    "r",
    "(-k*psi-c*r-e*fy+mz)/iz",
    "v*sin(psi)+(e-ah)*r-v*abs(cos(psi))/sig*w",
)


def parameters_of(model: Any) -> dict[str, float]:
    """The text's parameters from an lgdyn model (its ``value(path)``) [SI]."""
    return {name: float(model.value(path)) for name, path in PATHS.items()}


def ode_text(parameters: Mapping[str, float], speed: float) -> str:
    """The ``.ode`` file at ``speed`` [m/s] (the parameter ``v``), straight running."""
    lines = ["# Somieski (1997) nonlinear nose gear, generated from lgdyn's parameters"]
    lines += [f"{name}={expression}" for name, expression in FIXED]
    lines += [f"{state}'={expression}" for state, expression in zip(STATES, RHS, strict=True)]
    values = {**parameters, "v": speed}
    lines += [f"par {name}={value!r}" for name, value in values.items()]
    lines += ["init psi=0,r=0,w=0", "@ total=1,dt=1e-4,meth=qualrk,bounds=1e6", "done"]
    return "\n".join(lines) + "\n"


def python_rhs(parameters: Mapping[str, float], speed: float, states: np.ndarray) -> np.ndarray:
    """The text's right-hand sides evaluated in NumPy on ``(3, m)`` states."""
    scope: dict[str, Any] = {"sin": np.sin, "cos": np.cos, "atan": np.arctan, "abs": np.abs,
                             "exp": np.exp, "ln": np.log, "max": np.maximum, "pi": math.pi}
    scope.update(parameters)
    scope["v"] = speed
    scope.update(zip(STATES, states, strict=True))
    for name, expression in FIXED:
        scope[name] = eval(expression, {"__builtins__": {}}, scope)
    return np.array([eval(expression, {"__builtins__": {}}, scope)
                     + 0.0 * states[0] for expression in RHS])
