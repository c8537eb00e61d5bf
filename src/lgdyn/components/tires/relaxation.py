"""First-order stretched string: Pacejka's straight-tangent relaxation model.

The lateral deflection ``w`` of the leading contact point, a distance ``a``
ahead of the contact centre, obeys (Pacejka, *Tyre and Vehicle Dynamics*,
3rd ed., section 5.3, single-contact-point model with the leading point's
kinematics; the form used by Somieski 1997)

    w' + (V/sigma) w = V psi - (dy_c/dt + a dpsi/dt),

which for a gear whose contact centre lies ``e`` aft of the pivot reads
``w' + (V/sigma) w = V psi - y' + (e - a) psi'``.  The slip angle is
``alpha = w/sigma`` and

    F_y = C_Falpha alpha,
    M_z = -C_Malpha alpha - (kappa/V) dpsi/dt,

with ``C_Malpha > 0`` restoring and the tread-width moment ``kappa/V``
damping (Somieski 1997; Pacejka, chapter 5, on the moment from the finite
tread width of a yawing tire).

In the time domain the model can be nonlinear, after Somieski (1997):

* large-angle kinematics: the source is the leading point's lateral velocity
  in the wheel frame, ``v_lat = dy_c/dt cos psi - dx_c/dt sin psi + a psi'``,
  and the string relaxes with the wheel-frame forward speed
  ``v_long = dx_c/dt cos psi + dy_c/dt sin psi``:
  ``w' = -v_lat - (|v_long|/sigma) w``;
* ``slip_kinematics = "atan"``: ``alpha = atan(w/sigma)``;
* ``side_force_law``: ``"linear"``, linear up to an optional ``saturation_angle``
  ``delta`` and constant beyond (Somieski); ``"cubic"``, seed 001's cubic
  (eqs 4, 6, 7) through ``mu F_z`` at ``alpha_n = 2.5 F_z / C_Falpha``;
  ``"magic_formula"``, Pacejka's Magic Formula with peak ``mu F_z``, shape
  factor ``C`` and curvature ``E``.  The cubic and the Magic Formula depend on
  the vertical load ``normal_force``;
* ``aligning_cutoff_angle``: the aligning moment is the half sine
  ``-C_Malpha (alpha_g/pi) sin(pi alpha/alpha_g)``, zero beyond ``alpha_g``.

All have the linear model above as their linearisation about straight running.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np

from lgdyn.components.base import Tire, TirePorts
from lgdyn.components.block import Block, Equations
from lgdyn.components.catalogue import TIRES
from lgdyn.components.contact import SPEED, contact_inputs, contact_loads
from lgdyn.components.nonlinear.tire_forces import aligning_half_sine, aligning_half_sine_compiled
from lgdyn.components.parameters import Bound, option, parameter, setting
from lgdyn.components.structures.torsion import KINEMATICS, LARGE_ANGLE
from lgdyn.components.tires._force_law import LINEAR, SideForceLaw, side_force, side_force_law
from lgdyn.components.tires._inertia import TireInertia
from lgdyn.components.tires._ports import empty, slip_source
from lgdyn.core.batch import batch_shape, dtype_of, vector
from lgdyn.core.errors import ParameterError
from lgdyn.core.kernel import kernel
from lgdyn.core.ops import absolute, real, select
from lgdyn.core.signals import Signal
from lgdyn.core.types import FloatArray, Value

#: The contact kinematics a lateral tire reads, and the loads it drives.
LATERAL_INPUTS = contact_inputs("contact", ("vx", "vy", "yaw", "yaw_rate"))
LATERAL_LOADS = contact_loads("contact", ("fy", "mz"))
#: The slip-angle codes of the ``slip_kinematics`` option.
SLIP_ATAN = 1.0


def relaxation_ports(
    speed: Value,
    cornering_stiffness: Value,
    aligning_stiffness: Value,
    relaxation_length: Value,
    half_contact_length: Value,
    tread_width_moment: Value,
) -> TirePorts:
    """Port model of the relaxation tire; one state, the deflection ``w`` [m].

    Parameters
    ----------
    speed
        Forward speed ``V`` [m/s], > 0.
    cornering_stiffness
        ``C_Falpha`` [N/rad].
    aligning_stiffness
        ``C_Malpha`` [N m/rad], positive restores.
    relaxation_length
        ``sigma`` [m], > 0.
    half_contact_length
        ``a`` [m]: the leading point lies ``a`` ahead of the contact centre.
    tread_width_moment
        ``kappa`` [N m^2/rad]; the moment ``-kappa/V dpsi/dt`` damps.

    Returns
    -------
    TirePorts
        ``A = -V/sigma``, ``B = (0, -1, V, -a)``,
        ``C = (C_Falpha, -C_Malpha)^T / sigma``, ``D`` with ``-kappa/V`` on the
        yaw rate in the moment row; no constraints.
    """
    sigma = relaxation_length
    shape = batch_shape(
        speed, cornering_stiffness, aligning_stiffness, sigma, half_contact_length,
        tread_width_moment,
    )
    kind = dtype_of(speed, cornering_stiffness, aligning_stiffness, sigma, half_contact_length,
                    tread_width_moment)
    a = empty(shape, 1, 1, kind)
    a[..., 0, 0] = -np.divide(speed, sigma)
    b = slip_source(np.broadcast_to(speed, shape), shape).astype(kind)[..., None, :]
    b[..., 0, 3] = -np.broadcast_to(half_contact_length, shape)
    c = empty(shape, 2, 1, kind)
    c[..., 0, 0] = np.divide(cornering_stiffness, sigma)
    c[..., 1, 0] = -np.divide(aligning_stiffness, sigma)
    d = empty(shape, 2, 4, kind)
    d[..., 1, 3] = -np.divide(tread_width_moment, speed)
    return TirePorts(a=a, b=b, c=c, d=d, g=empty(shape, 0, 4), e=empty(shape, 2, 0))


@kernel
def relaxation_derivatives(t: Any, x: Any, u: Any, p: Any) -> tuple[Any]:
    """``w' = -v_lat - (|v_long|/sigma) w``, the leading point's lateral velocity ``v_lat``
    in the wheel frame (small angles: ``dy_c/dt - V psi + a psi'``, ``v_long = V``)."""
    large = p.kinematics == LARGE_ANGLE
    cos, sin = np.cos(u.contact_yaw), np.sin(u.contact_yaw)
    rate = u.contact_yaw_rate
    lateral = select(large,
                     u.contact_vy * cos - u.contact_vx * sin + p.half_contact_length * rate,
                     u.contact_vy - u.speed * u.contact_yaw + p.half_contact_length * rate)
    forward = select(large, u.contact_vx * cos + u.contact_vy * sin, u.speed)
    return (-lateral - absolute(forward) / p.relaxation_length * x.deflection,)


@kernel
def relaxation_outputs(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any]:
    """``(F_y, M_z)`` from the slip angle ``w/sigma`` (or ``atan``), by the force laws."""
    ratio = x.deflection / p.relaxation_length
    alpha = select(p.slip_kinematics == SLIP_ATAN, np.arctan(ratio), ratio)
    force = side_force_law(alpha, p.cornering_stiffness, p.saturation_angle,
                           p.side_force_law, p.normal_force, p.friction_coefficient,
                           p.shape_factor, p.curvature_factor)
    moment = (aligning_half_sine(alpha, p.aligning_stiffness, p.aligning_cutoff_angle)
              - p.tread_width_moment / u.speed * u.contact_yaw_rate)
    return force, moment


@kernel
def relaxation_switches_block(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, Any]:
    """The saturation knee of the linear law and the aligning cutoff, ``|alpha| - angle``
    (1.0 where absent)."""
    ratio = x.deflection / p.relaxation_length
    size = absolute(select(p.slip_kinematics == SLIP_ATAN, np.arctan(ratio), ratio))
    knee = (real(p.saturation_angle) > 0.0) & (p.side_force_law == LINEAR)
    return (select(knee, size - p.saturation_angle, 1.0),
            select(real(p.aligning_cutoff_angle) > 0.0, size - p.aligning_cutoff_angle, 1.0))


@numba.njit(cache=True)
def relaxation_kernel(x: FloatArray, offset: int, p: FloatArray, y_c: float, dy_c: float,
                      dx_c: float, psi: float, rate: float, speed: float, large: bool,
                      dx: FloatArray) -> tuple[float, float]:  # pragma: no cover
    """Nonlinear relaxation tire: writes ``w'`` and returns ``(F_y, M_z)``.

    Parameter layout of :meth:`Relaxation.kernel_parameters`.
    """
    c_f, c_m, sigma, a, kappa, delta, alpha_g, atan_slip = (
        p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7])
    law, normal, friction, shape, curvature = p[8], p[9], p[10], p[11], p[12]
    w = x[offset]
    if large:
        lateral = dy_c * math.cos(psi) - dx_c * math.sin(psi) + a * rate
        forward = dx_c * math.cos(psi) + dy_c * math.sin(psi)
    else:
        lateral = dy_c - speed * psi + a * rate
        forward = speed
    dx[offset] = -lateral - abs(forward) / sigma * w
    alpha = math.atan(w / sigma) if atan_slip > 0.5 else w / sigma
    force = side_force(alpha, c_f, delta, law, normal, friction, shape, curvature)
    moment = aligning_half_sine_compiled(alpha, c_m, alpha_g) - kappa / speed * rate
    return force, moment


@numba.njit(cache=True)
def relaxation_switches(x: FloatArray, offset: int, p: FloatArray, g: FloatArray,
                        start: int) -> None:  # pragma: no cover
    """Switching functions: the saturation knee and the aligning cutoff (``|alpha| - angle``)."""
    w, sigma = x[offset], p[2]
    alpha = abs(math.atan(w / sigma) if p[7] > 0.5 else w / sigma)
    g[start] = alpha - p[5] if (p[5] > 0.0 and p[8] == 0.0) else 1.0
    g[start + 1] = alpha - p[6] if p[6] > 0.0 else 1.0


@TIRES.register("relaxation")
@dataclass(frozen=True, kw_only=True)
class Relaxation(TireInertia, SideForceLaw, Block, Tire):
    """First-order stretched-string tire with leading-point kinematics."""

    state_names = ("deflection",)
    state_units = ("m",)
    state_declarations = (Signal("deflection", "m", "lateral deflection w of the leading "
                                                     "contact point, positive left"),)
    input_declarations = (*LATERAL_INPUTS, SPEED)
    output_declarations = LATERAL_LOADS
    equations = Equations(derivatives=relaxation_derivatives, outputs=relaxation_outputs,
                          switches=relaxation_switches_block, switch_count=2)
    source = "Pacejka, Tyre and Vehicle Dynamics, sec. 5.3; Somieski (1997); seed 001 eqs 4-7"
    nonlinear_settings = ("saturation_angle", "aligning_cutoff_angle", "slip_kinematics",
                          "side_force_law")

    cornering_stiffness: Value = parameter(
        "N/rad", "side force per slip angle", symbol="C_Falpha"
    )
    aligning_stiffness: Value = parameter(
        "N*m/rad", "aligning moment per slip angle, positive restores",
        symbol="C_Malpha", default=0.0,
    )
    relaxation_length: Value = parameter(
        "m", "relaxation length", bound=Bound.POSITIVE, symbol="sigma"
    )
    half_contact_length: Value = parameter(
        "m", "half length of the contact patch", symbol="a", default=0.0
    )
    tread_width_moment: Value = parameter(
        "N*m**2/rad", "tread-width moment constant (moment -kappa/V dpsi/dt)",
        symbol="kappa", default=0.0,
    )
    saturation_angle: Value | None = parameter(
        "rad", "slip angle beyond which the side force saturates (time domain)",
        bound=Bound.POSITIVE, symbol="delta", optional=True,
    )
    aligning_cutoff_angle: Value | None = parameter(
        "rad", "slip angle beyond which the aligning moment vanishes, half sine (time domain)",
        bound=Bound.POSITIVE, symbol="alpha_g", optional=True,
    )
    slip_kinematics: str = option(("linear", "atan"),
                                  "slip angle w/sigma, or atan(w/sigma) (time domain)")
    kinematics: str = setting(KINEMATICS, "kinematics: linearised, or large angles (the run's)")
    def __post_init__(self) -> None:
        super().__post_init__()
        self.check_law()
        if self.side_force_law != "linear" and self.saturation_angle is not None:
            raise ParameterError("saturation_angle", "belongs to the 'linear' side-force law")

    kernel = staticmethod(relaxation_kernel)
    switch_kernel = (relaxation_switches, 2)

    def kernel_parameters(self) -> FloatArray:
        """Parameter vectors of :func:`relaxation_kernel`, shape ``(*batch, 13)``."""
        return vector([
            self.cornering_stiffness, self.aligning_stiffness, self.relaxation_length,
            self.half_contact_length, self.tread_width_moment,
            0.0 if self.saturation_angle is None else self.saturation_angle,
            0.0 if self.aligning_cutoff_angle is None else self.aligning_cutoff_angle,
            1.0 if self.slip_kinematics == "atan" else 0.0,
            *self.law_parameters(),
        ])

    def ports(self, speed: Value) -> TirePorts:
        """Port model; see :func:`relaxation_ports`."""
        return relaxation_ports(
            speed, self.cornering_stiffness, self.aligning_stiffness, self.relaxation_length,
            self.half_contact_length, self.tread_width_moment,
        )
