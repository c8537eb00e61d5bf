"""The side-force law shared by the tires with a slip angle (relaxation, slip).

One declaration of the law's fields and checks, one parameter layout, one
compiled evaluation: ``"linear"`` (``C_Falpha alpha``, saturated beyond an
optional angle where the tire offers one), seed 001's ``"cubic"`` (eqs 4, 6,
7) and Pacejka's ``"magic_formula"``, both through ``mu F_z``.  The linear law's
saturation and the cubic's knee are rounded over ``saturation_smoothing`` [rad] when it
is positive (:mod:`lgdyn.components.tires._smoothing`: the exact law at a smoothly
clipped slip angle, within ``C_Falpha w ln 2``); the Magic Formula is smooth already.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from lgdyn.components.nonlinear.tire_forces import (
    magic_formula_side_force,
    saturated_side_force,
    seed001_cubic_side_force,
)
from lgdyn.components.parameters import Bound, option, parameter
from lgdyn.components.tires._smoothing import cubic_knee, smooth_clip
from lgdyn.core.errors import ParameterError
from lgdyn.core.kernel import kernel
from lgdyn.core.ops import real, select
from lgdyn.core.types import Value

LAWS = ("linear", "cubic", "magic_formula")
#: Entries the law adds to a tire's kernel parameters, in :func:`side_force`'s order.
LAW_SIZE = 5


@dataclass(frozen=True, kw_only=True)
class SideForceLaw:
    """Fields of the side-force law (time domain); mixed into a tire dataclass."""

    side_force_law: str = option(LAWS, "side force against slip (time domain): linear, "
                                 "seed 001's cubic, or the Magic Formula")
    normal_force: Value | None = parameter(
        "N", "vertical load on the tire (cubic and Magic Formula laws)", bound=Bound.POSITIVE,
        symbol="F_z", optional=True,
    )
    friction_coefficient: Value | None = parameter(
        "1", "nominal friction coefficient, peak side force mu F_z", bound=Bound.POSITIVE,
        symbol="mu", optional=True,
    )
    shape_factor: Value = parameter(
        "1", "Magic Formula shape factor C", bound=Bound.POSITIVE, symbol="C", default=1.3
    )
    curvature_factor: Value = parameter(
        "1", "Magic Formula curvature factor E (<= 1)", bound=Bound.SIGNED, symbol="E",
        default=0.0,
    )
    saturation_smoothing: Value = parameter(
        "rad", "slip-angle width over which the side force's saturation (and the aligning "
        "cut-off) is rounded, w ln(1 + exp(z/w)); 0: the exact law (time domain, "
        "continuation)", bound=Bound.NONNEGATIVE, symbol="w_alpha", default=0.0,
    )

    def check_law(self) -> None:
        """The cubic and the Magic Formula need the vertical load and the friction."""
        if self.side_force_law != "linear":
            for name in ("normal_force", "friction_coefficient"):
                if getattr(self, name) is None:
                    raise ParameterError(
                        name, f"the {self.side_force_law!r} side-force law needs {name}")


#: Codes of the laws in a kernel's ``side_force_law`` parameter.
LINEAR, CUBIC, MAGIC_FORMULA = (float(LAWS.index(law)) for law in LAWS)


@kernel
def smoothed_slip(alpha: Any, corner: Any, smoothing: Any) -> Any:
    """``alpha`` clipped smoothly to ``[-corner, corner]`` where both are positive, else
    ``alpha`` itself (the exact law then sees the slip unchanged, bit for bit)."""
    rounds = (real(corner) > 0.0) & (real(smoothing) > 0.0)
    return select(rounds, smooth_clip(alpha, corner, smoothing), alpha)


@kernel
def side_force_law(alpha: Any, cornering_stiffness: Any, saturation: Any, law: Any,
                   normal: Any, friction: Any, shape: Any, curvature: Any,
                   smoothing: Any) -> Any:
    """Side force [N] at slip ``alpha`` [rad] by the law of code ``law`` (:data:`LAWS`),
    its corner rounded over ``smoothing`` [rad] (0: exact)."""
    knee = cubic_knee(cornering_stiffness, normal)
    cubic = seed001_cubic_side_force(smoothed_slip(alpha, knee, smoothing),
                                     cornering_stiffness, normal, friction)
    formula = magic_formula_side_force(alpha, cornering_stiffness, friction * normal, shape,
                                       curvature)
    linear = saturated_side_force(smoothed_slip(alpha, saturation, smoothing),
                                  cornering_stiffness, saturation)
    return select(law == CUBIC, cubic, select(law == MAGIC_FORMULA, formula, linear))


