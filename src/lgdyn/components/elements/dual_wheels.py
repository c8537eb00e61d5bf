"""Dual wheels on one axle and seed 000's corotation moment (eq 28).

Two wheels ``l_s`` apart share the axle, which twists with stiffness
``K_w`` between them.  When the gear yaws at ``psi'`` the right wheel's
contact runs ``l_s psi'/2`` faster than the centre and the left one as much
slower; the difference in longitudinal slip, ``(l_s psi' - R_r Omega)/V``
with ``Omega`` the difference of the wheels' spin rates, gives opposite drag
forces ``C_w`` per unit slip ratio, and so a yaw moment on the gear:

    F_diff   = (C_w / V) (l_s psi' - R_r Omega)
    M_w      = -(l_s / 2) F_diff
    I_p Omega' = R_g F_diff - 2 K_w Theta,       Theta' = Omega

with ``Theta`` the axle's twist (states ``dual_wheels.spin_difference`` [rad/s]
and ``dual_wheels.twist`` [rad]).  Eliminating ``Omega`` and ``Theta`` gives seed 000's
eq 28,

    M_w' + (C_w R_r R_g / (V I_p)) M_w + (2 K_w / I_p) int M_w dt
        = -(C_w l_s^2 / (2 V)) psi'' - (K_w C_w l_s^2 / (V I_p)) psi,

where the text extraction of the seed lost ``C_w`` in the second term and
shows a dot on the last ``psi`` that the dimensions rule out (reconstruction;
``tests/test_dual_wheels.py`` checks the transfer function).  With the axle
locked (``K_w -> inf``) the moment is a yaw damper ``C_w l_s^2 / (2 V)``;
with ``K_w = 0`` eq 28 still holds, as seed 000 notes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgdyn.components.base import Component, TirePorts
from lgdyn.components.parameters import Bound, parameter
from lgdyn.components.tires._ports import empty
from lgdyn.core.batch import batch_shape, dtype_of
from lgdyn.core.types import Value


def dual_wheel_ports(
    speed: Value, wheel_polar_inertia: Value, wheel_separation: Value, axle_stiffness: Value,
    slip_stiffness: Value, rolling_radius: Value, loaded_radius: Value,
) -> TirePorts:
    """Port model of the corotation moment: states ``(Omega, Theta)``, output ``M_w``.

    Parameters
    ----------
    speed
        ``V`` [m/s].
    wheel_polar_inertia
        ``I_p`` of one wheel and tire [kg m^2].
    wheel_separation
        ``l_s`` between the wheel centre planes [m].
    axle_stiffness
        ``K_w`` of the corotating axle [N m/rad].
    slip_stiffness
        ``C_w``, drag force per unit slip ratio at small slip [N].
    rolling_radius, loaded_radius
        ``R_r`` and ``R_g`` [m].
    """
    v, ip, ls, kw, cw, rr, rg = (speed, wheel_polar_inertia, wheel_separation, axle_stiffness,
                                 slip_stiffness, rolling_radius, loaded_radius)
    shape = batch_shape(v, ip, ls, kw, cw, rr, rg)
    kind = dtype_of(v, ip, ls, kw, cw, rr, rg)
    gain = np.divide(cw, v)  # C_w / V
    a = empty(shape, 2, 2, kind)
    a[..., 0, 0] = -np.asarray(rg) * gain * rr / ip
    a[..., 0, 1] = -2.0 * np.divide(kw, ip)
    a[..., 1, 0] = 1.0
    b = empty(shape, 2, 4, kind)
    b[..., 0, 3] = np.asarray(rg) * gain * ls / ip
    c = empty(shape, 2, 2, kind)
    c[..., 1, 0] = 0.5 * np.asarray(ls) * gain * rr
    d = empty(shape, 2, 4, kind)
    d[..., 1, 3] = -0.5 * np.square(ls) * gain
    return TirePorts(a=a, b=b, c=c, d=d, g=empty(shape, 0, 4), e=empty(shape, 2, 0))


@dataclass(frozen=True, kw_only=True)
class DualWheels(Component):
    """Two wheels on one axle, with the corotation moment of seed 000 eq 28."""

    type_name = "dual_wheels"
    state_names = ("spin_difference", "twist")
    state_units = ("rad/s", "rad")

    wheel_polar_inertia: Value = parameter(
        "kg*m**2", "polar moment of inertia of one wheel and tire", bound=Bound.POSITIVE,
        symbol="I_p",
    )
    wheel_separation: Value = parameter(
        "m", "distance between the wheel centre planes", bound=Bound.POSITIVE, symbol="l_s"
    )
    axle_stiffness: Value = parameter(
        "N*m/rad", "torsional spring rate of the corotating axle (0: independent wheels)",
        symbol="K_w", default=0.0,
    )
    slip_stiffness: Value = parameter(
        "N", "slope of drag force against slip ratio at small slip", symbol="C_w"
    )
    rolling_radius: Value = parameter("m", "tire rolling radius", bound=Bound.POSITIVE,
                                      symbol="R_r")
    loaded_radius: Value = parameter("m", "tire loaded radius", bound=Bound.POSITIVE,
                                     symbol="R_g")
    vertical_stiffness: Value | None = parameter(
        "N/m", "vertical spring rate of one tire (for a runway barrier)", bound=Bound.POSITIVE,
        symbol="k_z", optional=True,
    )
    vertical_damping: Value = parameter("N*s/m", "vertical damping of one tire", symbol="c_z",
                                        default=0.0)
    static_load: Value | None = parameter(
        "N", "static vertical load on one tire (for a runway barrier)", bound=Bound.POSITIVE,
        symbol="F_z0", optional=True,
    )

    def ports(self, speed: Value) -> TirePorts:
        """Port model; see :func:`dual_wheel_ports`."""
        return dual_wheel_ports(speed, self.wheel_polar_inertia, self.wheel_separation,
                                self.axle_stiffness, self.slip_stiffness, self.rolling_radius,
                                self.loaded_radius)
