"""Pacejka's approximation II of the string model (seed 003, theory 10).

Seed 003 (Figures 3.4-3.6): the contact line is assumed straight,
``eta = eta_1 - 2h gamma_1 + gamma_1 xi``, with the rolling constraint at the
leading point 1 and the additional equation ``gamma_1 = -eta_1 / L`` (eq 3.9):
the line is the tangent of the free string at the leading point.  The soil
reactions of eqs 3.5-3.6 on that line are

    lambda_1 = 2 c_B (L + h)^2 eta_1 / L,
    M_zeta   = -2 c_B h (L^2 + h L + h^2/3) eta_1 / L,

so the theory is the first-order stretched string with relaxation length
``L``, the leading point ``h`` ahead of the centre, and the string's cornering
and aligning stiffnesses (:func:`lgdyn.components.tires.conversion.string_stiffnesses`).
"""

from __future__ import annotations

from dataclasses import dataclass

from lgdyn.components.base import Tire, TirePorts
from lgdyn.components.catalogue import TIRES
from lgdyn.components.parameters import Bound, parameter
from lgdyn.components.tires.conversion import string_stiffnesses
from lgdyn.components.tires.relaxation import relaxation_ports
from lgdyn.core.types import Value


@TIRES.register("pacejka_ii")
@dataclass(frozen=True, kw_only=True)
class PacejkaII(Tire):
    """String model with a straight tangent contact line (seed 003, theory 10)."""

    state_names = ("deflection",)
    state_units = ("m",)

    foundation_stiffness: Value = parameter(
        "N/m**2", "lateral stiffness of the string's elastic foundation", symbol="c_B"
    )
    relaxation_length: Value = parameter("m", "relaxation length L = sqrt(S/c_B)",
                                         bound=Bound.POSITIVE, symbol="L")
    half_contact_length: Value = parameter("m", "half contact length", symbol="h")

    def ports(self, speed: Value) -> TirePorts:
        """The relaxation tire's port model with the string's stiffnesses."""
        stiff = string_stiffnesses(self.foundation_stiffness, self.relaxation_length,
                                   self.half_contact_length)
        return relaxation_ports(speed, stiff["cornering_stiffness"], stiff["aligning_stiffness"],
                                self.relaxation_length, self.half_contact_length, 0.0)
