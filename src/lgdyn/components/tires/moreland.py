"""Moreland's point-contact tire with the yaw time lag (seed 000, eqs 1, 25-27).

Seed 000 writes, for wheel ``j``,

* side force (eq 25): ``F = K_1 Delta + C_L Delta'``;
* moment (eq 26): ``M = mu_1 psi_t + mu_D psi_t'``;
* kinematic constraint (eq 27): ``V (psi_s - psi_t) = -y_a' - R_g phi_B' + Delta'``;
* Moreland's cornering law (eq 1): ``C F = psi_t + c_1 psi_t'``.

``Delta`` is the lateral deflection of the footprint from the wheel plane,
``psi_t`` the footprint's slip angle and ``psi_s`` the wheel's yaw.
Reconstruction, in lgdyn's axes (y left, yaw nose-left): the footprint
lies at ``y_c + Delta`` and pulls the wheel along +y, so ``F_y = F``; the
footprint's slip angle is the wheel yaw less its direction of motion,
``psi_t = psi - (dy_c/dt + Delta')/V``, which is eq 27 with the seed's
lateral axis reversed and the strut roll ``R_g phi_B`` carried by ``y_c``;
and a positive slip angle gives a restoring moment, ``M_z = -M``, so that
``mu_1 > 0`` stabilises as every stiffness in lgdyn does.  The states are
``Delta`` [m] and ``psi_t`` [rad]:

    Delta' = V psi - dy_c/dt - V psi_t
    psi_t' = (C F_y - psi_t) / c_1
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgdyn.components.base import Tire, TirePorts
from lgdyn.components.catalogue import TIRES
from lgdyn.components.parameters import Bound, parameter
from lgdyn.components.tires._inertia import TireInertia
from lgdyn.components.tires._ports import empty, slip_source
from lgdyn.core.batch import batch_shape, dtype_of
from lgdyn.core.types import Value


def moreland_ports(
    speed: Value,
    lateral_stiffness: Value,
    lateral_damping: Value,
    yaw_coefficient: Value,
    yaw_time_constant: Value,
    torsional_stiffness: Value,
    torsional_damping: Value,
) -> TirePorts:
    """Port model of Moreland's tire; states ``(Delta, psi_t)``.

    Parameters
    ----------
    speed
        Forward speed ``V`` [m/s].
    lateral_stiffness
        ``K_1`` [N/m].
    lateral_damping
        ``C_L`` [N s/m].
    yaw_coefficient
        Coefficient of yaw ``C`` [rad/N]: steady slip angle per side force.
    yaw_time_constant
        ``c_1`` [s], > 0.
    torsional_stiffness
        Rolling-tire torsional spring rate ``mu_1`` [N m/rad].
    torsional_damping
        Rolling-tire torsional damping ``mu_D`` [N m s/rad].

    Returns
    -------
    TirePorts
        The linear state space of the module docstring; no constraints.
    """
    k1, cl, c, c1 = lateral_stiffness, lateral_damping, yaw_coefficient, yaw_time_constant
    shape = batch_shape(speed, k1, cl, c, c1, torsional_stiffness, torsional_damping)
    v = np.broadcast_to(speed, shape)
    source = slip_source(v, shape)  # V psi - dy_c/dt
    # Delta' = -V psi_t + source . u ; F = K1 Delta + C_L Delta'
    force_state = np.stack([np.broadcast_to(k1, shape), -np.multiply(cl, v)], axis=-1)
    force_input = np.multiply(np.asarray(cl)[..., None], source)
    # psi_t' = (C F - psi_t) / c1
    lag_state = (np.multiply(np.asarray(c)[..., None], force_state)
                 - np.array([0.0, 1.0])) / np.asarray(c1)[..., None]
    lag_input = np.multiply(np.divide(c, c1)[..., None], force_input)
    a = empty(shape, 2, 2, dtype_of(speed, k1, cl, c, c1))
    a[..., 0, 1] = -v
    a[..., 1, :] = lag_state
    b = np.stack([source, lag_input], axis=-2)
    mu1 = np.asarray(torsional_stiffness)[..., None]
    mud = np.asarray(torsional_damping)[..., None]
    moment_state = -mu1 * np.array([0.0, 1.0]) - mud * lag_state
    moment_input = -mud * lag_input
    cmat = np.stack([force_state, np.broadcast_to(moment_state, (*shape, 2))], axis=-2)
    d = np.stack([force_input, np.broadcast_to(moment_input, (*shape, 4))], axis=-2)
    return TirePorts(a=a, b=b, c=cmat, d=d, g=empty(shape, 0, 4), e=empty(shape, 2, 0))


@TIRES.register("moreland")
@dataclass(frozen=True, kw_only=True)
class Moreland(TireInertia, Tire):
    """Moreland's time-lag tire (seed 000 eqs 1 and 25-27)."""

    state_names = ("deflection", "slip_angle")
    state_units = ("m", "rad")

    lateral_stiffness: Value = parameter("N/m", "lateral spring rate of the tire", symbol="K_1")
    lateral_damping: Value = parameter(
        "N*s/m", "lateral equivalent viscous damping", symbol="C_L", default=0.0
    )
    yaw_coefficient: Value = parameter(
        "rad/N", "coefficient of yaw: steady slip angle per side force", symbol="C"
    )
    yaw_time_constant: Value = parameter(
        "s", "yaw time constant", bound=Bound.POSITIVE, symbol="c_1"
    )
    torsional_stiffness: Value = parameter(
        "N*m/rad", "rolling-tire torsional spring rate, positive restores",
        symbol="mu_1", default=0.0,
    )
    torsional_damping: Value = parameter(
        "N*m*s/rad", "rolling-tire torsional damping", symbol="mu_D", default=0.0
    )

    def ports(self, speed: Value) -> TirePorts:
        """Port model; see :func:`moreland_ports`."""
        return moreland_ports(
            speed, self.lateral_stiffness, self.lateral_damping, self.yaw_coefficient,
            self.yaw_time_constant, self.torsional_stiffness, self.torsional_damping,
        )
