"""A first-order stretched-string tire whose stiffnesses follow its vertical load.

The string is :mod:`lgdyn.components.tires.relaxation`'s (Pacejka, *Tyre and Vehicle
Dynamics*, 3rd ed., section 5.3, the single-contact-point model with the leading
point's kinematics, the form Somieski 1997 uses):

    w' + (V/sigma) w = V psi - (dy_c/dt + a dpsi/dt),
    F_y = C_Falpha w/sigma,    M_z = -C_Malpha w/sigma - (kappa/V) dpsi/dt,

but its coefficients are functions of the vertical load ``F_z`` (``vertical_load``),
which the tire also drives into its port's ``fz`` (so a structure with a weight term,
``raked``, takes it from here: set the structure's own ``vertical_load`` to 0):

* **cornering stiffness**, the Magic Formula's load law (Pacejka, section 4.3.2, the
  cornering stiffness ``K_ya = p_Ky1 F_z0 sin(2 arctan(F_z/(p_Ky2 F_z0)))``):

      C_Falpha(F_z) = c_Falpha F_z / (1 + (F_z/F_p)^2)  (= (c_Falpha F_p/2) sin(2 atan(F_z/F_p)))

  with ``c_Falpha`` the slope at light load (``cornering_coefficient``, 1/rad:
  Somieski's 20 /rad is ``C_Falpha/F_z``) and ``F_p`` the load at which the cornering
  stiffness peaks (``peak_load``); ``F_p`` to infinity is the load-proportional law;
* **relaxation length** ``sigma = C_Falpha/C_Fy`` with the lateral stiffness ``C_Fy``
  of the carcass (``lateral_stiffness``, held constant): the string model's steady
  side force ``C_Fy w`` equals ``C_Falpha w/sigma`` (Pacejka, section 5.3, where
  ``sigma_alpha = C_Falpha/C_Fy``);
* **contact half length** ``a`` the half chord of the deflected circle,
  ``a = sqrt(2 R delta - delta^2)``, ``delta = F_z/K_z`` (``unloaded_radius``,
  ``vertical_stiffness``; a linear vertical spring);
* **aligning stiffness** ``C_Malpha = (t/a) a C_Falpha``: the pneumatic trail ``t``
  a fixed fraction of the contact half length (``trail_ratio``; the brush model's is
  1/3 at small slip, Pacejka section 3.2; Somieski's values give 1.0);
* **tread-width moment** ``kappa = c_kappa F_z`` (``tread_width_coefficient``;
  Somieski's 270 N m^2/rad at 9000 N is 0.03 m^2/rad).

At any one load this is the ``relaxation`` tire with those values, linear side-force
law (``tests/test_raked_load.py`` checks it against that block and the closed forms).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from lgdyn.components.base import Tire
from lgdyn.components.block import Block, Equations
from lgdyn.components.catalogue import TIRES
from lgdyn.components.contact import SPEED, contact_inputs, contact_loads
from lgdyn.components.parameters import Bound, parameter, setting
from lgdyn.components.structures.torsion import KINEMATICS, LARGE_ANGLE
from lgdyn.components.tires._inertia import TireInertia
from lgdyn.core.errors import ParameterError
from lgdyn.core.kernel import kernel
from lgdyn.core.ops import absolute, select
from lgdyn.core.signals import Signal
from lgdyn.core.types import Value

#: The contact kinematics the tire reads, and the loads it drives.
LOAD_INPUTS = contact_inputs("contact", ("vx", "vy", "yaw", "yaw_rate"))
LOAD_LOADS = contact_loads("contact", ("fy", "fz", "mz"))


@kernel
def load_cornering_stiffness(load: Any, coefficient: Any, peak: Any) -> Any:
    """``C_Falpha = c_Falpha F_z / (1 + (F_z/F_p)^2)`` [N/rad]."""
    ratio = load / peak
    return coefficient * load / (1.0 + ratio * ratio)


@kernel
def load_half_contact_length(load: Any, stiffness: Any, radius: Any) -> Any:
    """``a = sqrt(2 R delta - delta^2)``, ``delta = F_z/K_z`` [m]."""
    deflection = load / stiffness
    return np.sqrt(2.0 * radius * deflection - deflection * deflection)


@kernel
def load_relaxation_derivatives(t: Any, x: Any, u: Any, p: Any) -> tuple[Any]:
    """``w' = -v_lat - (|v_long|/sigma) w`` (small angles: ``v_lat = dy_c/dt - V psi +
    a psi'``, ``v_long = V``)."""
    large = p.kinematics == LARGE_ANGLE
    cos, sin = np.cos(u.contact_yaw), np.sin(u.contact_yaw)
    rate = u.contact_yaw_rate
    half = load_half_contact_length(p.vertical_load, p.vertical_stiffness, p.unloaded_radius)
    sigma = load_cornering_stiffness(p.vertical_load, p.cornering_coefficient,
                                     p.peak_load) / p.lateral_stiffness
    lateral = select(large, u.contact_vy * cos - u.contact_vx * sin + half * rate,
                     u.contact_vy - u.speed * u.contact_yaw + half * rate)
    forward = select(large, u.contact_vx * cos + u.contact_vy * sin, u.speed)
    return (-lateral - absolute(forward) / sigma * x.deflection,)


@kernel
def load_relaxation_outputs(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any, Any]:
    """``(F_y, F_z, M_z)``: the linear law at the load's coefficients."""
    cornering = load_cornering_stiffness(p.vertical_load, p.cornering_coefficient,
                                         p.peak_load)
    alpha = x.deflection * p.lateral_stiffness / cornering
    half = load_half_contact_length(p.vertical_load, p.vertical_stiffness, p.unloaded_radius)
    aligning = p.trail_ratio * half * cornering
    moment = (-aligning * alpha
              - p.tread_width_coefficient * p.vertical_load / u.speed * u.contact_yaw_rate)
    return cornering * alpha, p.vertical_load, moment


@TIRES.register("load_relaxation")
@dataclass(frozen=True, kw_only=True)
class LoadRelaxation(TireInertia, Block, Tire):
    """Stretched-string tire whose cornering, relaxation, contact and aligning values follow
    its vertical load (module docstring)."""

    state_names = ("deflection",)
    state_units = ("m",)
    state_declarations = (Signal("deflection", "m", "lateral deflection w of the leading "
                                                     "contact point, positive left"),)
    input_declarations = (*LOAD_INPUTS, SPEED)
    output_declarations = LOAD_LOADS
    equations = Equations(derivatives=load_relaxation_derivatives,
                          outputs=load_relaxation_outputs)
    source = ("Pacejka, Tyre and Vehicle Dynamics, 3rd ed., sec. 5.3 (string, "
              "sigma = C_Falpha/C_Fy) and sec. 4.3.2 (the Magic Formula's cornering-"
              "stiffness load law); Somieski (1997) for the per-load coefficients")

    vertical_load: Value = parameter("N", "vertical load on the tire (driven into the port's "
                                          "fz)", bound=Bound.POSITIVE, symbol="F_z")
    cornering_coefficient: Value = parameter(
        "1/rad", "cornering stiffness per vertical load at light load",
        bound=Bound.POSITIVE, symbol="c_Falpha")
    peak_load: Value = parameter("N", "vertical load at which the cornering stiffness peaks",
                                 bound=Bound.POSITIVE, symbol="F_p")
    lateral_stiffness: Value = parameter("N/m", "lateral stiffness of the carcass (sets "
                                                "sigma = C_Falpha/C_Fy)",
                                         bound=Bound.POSITIVE, symbol="C_Fy")
    unloaded_radius: Value = parameter("m", "unloaded tire radius", bound=Bound.POSITIVE,
                                       symbol="R")
    vertical_stiffness: Value = parameter("N/m", "vertical stiffness (deflection F_z/K_z)",
                                          bound=Bound.POSITIVE, symbol="K_z")
    trail_ratio: Value = parameter("1", "pneumatic trail over the contact half length",
                                   bound=Bound.NONNEGATIVE, symbol="t/a", default=0.0)
    tread_width_coefficient: Value = parameter(
        "m**2/rad", "tread-width moment constant per vertical load (kappa = c_kappa F_z)",
        bound=Bound.NONNEGATIVE, symbol="c_kappa", default=0.0)
    kinematics: str = setting(KINEMATICS, "kinematics: linearised, or large angles (the run's)")

    def __post_init__(self) -> None:
        super().__post_init__()
        deflection = np.asarray(self.vertical_load, dtype=float) / np.asarray(
            self.vertical_stiffness, dtype=float)
        if np.any(deflection >= 2.0 * np.asarray(self.unloaded_radius, dtype=float)):
            raise ParameterError("vertical_load", "deflects the tire beyond its diameter "
                                 "(need vertical_load / vertical_stiffness < "
                                 "2 unloaded_radius)")

    def coefficients(self) -> dict[str, Any]:
        """The equivalent ``relaxation`` tire's values at this load: cornering and aligning
        stiffness, relaxation length, contact half length, tread-width moment [SI]."""
        f_z = np.asarray(self.vertical_load, dtype=float)
        cornering = load_cornering_stiffness(f_z, self.cornering_coefficient, self.peak_load)
        half = load_half_contact_length(f_z, self.vertical_stiffness, self.unloaded_radius)
        return {"cornering_stiffness": cornering,
                "aligning_stiffness": self.trail_ratio * half * cornering,
                "relaxation_length": cornering / self.lateral_stiffness,
                "half_contact_length": half,
                "tread_width_moment": self.tread_width_coefficient * f_z}
