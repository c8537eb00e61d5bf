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
from lgdyn.core.errors import ParameterError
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
    unsprung_mass: Value | None = parameter(
        "kg", "mass of axle, wheels and sliding tube: gives the axle a heave coordinate",
        bound=Bound.POSITIVE, symbol="m_u", optional=True,
    )
    strut_stiffness: Value = parameter("N/m", "strut spring about the static stroke",
                                       symbol="k_s", default=0.0)
    strut_damping: Value = parameter("N*s/m", "strut damping about the static stroke",
                                     symbol="c_s", default=0.0)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.unsprung_mass is not None:
            for name in ("vertical_stiffness", "static_load"):
                if getattr(self, name) is None:
                    raise ParameterError(name, "the axle's heave needs the tires' "
                                               "vertical_stiffness and static_load")

    @property
    def heave(self) -> bool:
        """Whether the axle has a heave coordinate (``unsprung_mass`` given)."""
        return self.unsprung_mass is not None

    @property
    def state_names(self) -> tuple[str, ...]:
        """Spin difference and axle twist; with ``unsprung_mass``, the axle's heave."""
        return ("spin_difference", "twist", *(("heave", "heave_rate") if self.heave else ()))

    @property
    def state_units(self) -> tuple[str, ...]:
        """SI units of :attr:`state_names`."""
        return ("rad/s", "rad", *(("m", "m/s") if self.heave else ()))

    def ports(self, speed: Value) -> TirePorts:
        """Port model; see :func:`dual_wheel_ports`.

        The axle's heave, ``m_u z'' = -(k_s + 2 k_z) z - (c_s + 2 c_z) z'`` about
        the static stroke, does not couple to the lateral motion to first order
        (the side forces' load dependence multiplies a zero slip angle).
        """
        ports = dual_wheel_ports(speed, self.wheel_polar_inertia, self.wheel_separation,
                                 self.axle_stiffness, self.slip_stiffness, self.rolling_radius,
                                 self.loaded_radius)
        if not self.heave:
            return ports
        shape = ports.a.shape[:-2]
        kind = ports.a.dtype
        a = np.zeros((*shape, 4, 4), dtype=kind)
        a[..., :2, :2] = ports.a
        a[..., 2, 3] = 1.0
        mass = np.asarray(self.unsprung_mass)
        a[..., 3, 2] = -(np.asarray(self.strut_stiffness)
                         + 2.0 * np.asarray(self.vertical_stiffness)) / mass
        a[..., 3, 3] = -(np.asarray(self.strut_damping)
                         + 2.0 * np.asarray(self.vertical_damping)) / mass
        b = np.concatenate([ports.b, np.zeros((*shape, 2, 4), dtype=kind)], axis=-2)
        c = np.concatenate([ports.c, np.zeros((*shape, 2, 2), dtype=kind)], axis=-1)
        return TirePorts(a=a, b=b, c=c, d=ports.d, g=ports.g, e=ports.e)
