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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgdyn.components.base import Tire, TirePorts
from lgdyn.components.catalogue import TIRES
from lgdyn.components.parameters import Bound, parameter
from lgdyn.components.tires._ports import empty, slip_source
from lgdyn.core.batch import batch_shape
from lgdyn.core.types import Value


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
    a = empty(shape, 1, 1)
    a[..., 0, 0] = -np.divide(speed, sigma)
    b = slip_source(np.broadcast_to(speed, shape), shape)[..., None, :]
    b[..., 0, 3] = -np.broadcast_to(half_contact_length, shape)
    c = empty(shape, 2, 1)
    c[..., 0, 0] = np.divide(cornering_stiffness, sigma)
    c[..., 1, 0] = -np.divide(aligning_stiffness, sigma)
    d = empty(shape, 2, 4)
    d[..., 1, 3] = -np.divide(tread_width_moment, speed)
    return TirePorts(a=a, b=b, c=c, d=d, g=empty(shape, 0, 4), e=empty(shape, 2, 0))


@TIRES.register("relaxation")
@dataclass(frozen=True, kw_only=True)
class Relaxation(Tire):
    """First-order stretched-string tire with leading-point kinematics."""

    state_names = ("deflection",)
    state_units = ("m",)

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

    def ports(self, speed: Value) -> TirePorts:
        """Port model; see :func:`relaxation_ports`."""
        return relaxation_ports(
            speed, self.cornering_stiffness, self.aligning_stiffness, self.relaxation_length,
            self.half_contact_length, self.tread_width_moment,
        )
