"""Seed 000's tire parameter list as one validated data set that every tire model reads.

Seed 000 lists what each analysis needs of the tire: for shimmy, with both
the Moreland and the von Schlippe-Dietrich models, the mass and moments of
inertia, ``K_1``, ``C_L``, ``mu_1``, ``mu_D``, the loaded and rolling radii
and ``C_W``; for Moreland ``C`` and ``c_1``; for von Schlippe-Dietrich ``L``,
``a_1`` and ``h``; for brake whirl ``K_r``, ``K_alpha``, their loss factors
and the bead mass.  :meth:`TireData.estimated` fills what a user does not
know from seed 000's published estimates and equivalences, and
:func:`tire_parameters` gives each model its parameters from the set.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

from lgdyn.components.base import Component
from lgdyn.components.parameters import Bound, optional_parameter
from lgdyn.components.tires.conversion import (
    BEAD_MASS_FRACTION,
    TIRE_LOSS_FACTOR,
    radial_stiffness_estimate,
    rolling_radius_estimate,
)
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import Value


@dataclass(frozen=True, kw_only=True)
class TireData(Component):
    """Seed 000's tire parameters; every one optional, each checked for unit and sign."""

    type_name = "tire_data"

    mass: Value | None = optional_parameter(
        "kg", "mass of the tire", "m_t")
    polar_inertia: Value | None = optional_parameter(
        "kg*m**2", "polar moment of inertia of the inflated tire", "I_pt")
    diametral_inertia: Value | None = optional_parameter(
        "kg*m**2", "diametral moment of inertia of the inflated tire", "I_dt")
    lateral_stiffness: Value | None = optional_parameter(
        "N/m", "lateral spring rate", "K_1")
    lateral_damping: Value | None = optional_parameter(
        "N*s/m", "lateral equivalent viscous damping", "C_L", Bound.NONNEGATIVE)
    torsional_stiffness: Value | None = optional_parameter(
        "N*m/rad", "rolling-tire torsional spring rate", "mu_1", Bound.NONNEGATIVE)
    torsional_damping: Value | None = optional_parameter(
        "N*m*s/rad", "rolling-tire torsional damping", "mu_D", Bound.NONNEGATIVE)
    loaded_radius: Value | None = optional_parameter(
        "m", "loaded radius", "R_g")
    rolling_radius: Value | None = optional_parameter(
        "m", "rolling radius", "R_r")
    unloaded_radius: Value | None = optional_parameter(
        "m", "undeflected radius", "R_0")
    vertical_deflection: Value | None = optional_parameter(
        "m", "vertical deflection under the load", "delta_z", Bound.NONNEGATIVE)
    slip_stiffness: Value | None = optional_parameter(
        "N", "slope of drag force against slip ratio", "C_W")
    yaw_coefficient: Value | None = optional_parameter(
        "rad/N", "Moreland's coefficient of yaw (eq 1)", "C")
    yaw_time_constant: Value | None = optional_parameter(
        "s", "Moreland's yaw time constant (eq 1)", "c_1", Bound.NONNEGATIVE)
    relaxation_length: Value | None = optional_parameter(
        "m", "von Schlippe-Dietrich relaxation length (eq 2)", "L")
    decay_constant: Value | None = optional_parameter(
        "1", "a_1 of eq 2, in (0, 1]", "a_1")
    half_contact_length: Value | None = optional_parameter(
        "m", "half length of the footprint", "h")
    fore_aft_stiffness: Value | None = optional_parameter(
        "N/m", "fore-and-aft spring rate", "K_x")
    vertical_stiffness: Value | None = optional_parameter(
        "N/m", "vertical spring rate", "K_z")
    radial_stiffness: Value | None = optional_parameter(
        "N/m", "radial spring rate, tread held fixed (brake whirl)", "K_r")
    radial_loss_factor: Value | None = optional_parameter(
        "1", "loss factor of K_r", "eta_r", Bound.NONNEGATIVE)
    diametral_stiffness: Value | None = optional_parameter(
        "N*m/rad", "diametral angular spring rate, tread held fixed", "K_alpha")
    diametral_loss_factor: Value | None = optional_parameter(
        "1", "loss factor of K_alpha", "eta_alpha", Bound.NONNEGATIVE)
    bead_mass: Value | None = optional_parameter(
        "kg", "tire mass moving with the wheel (bead area)", "M_tw")

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.decay_constant is not None and self.decay_constant > 1.0:
            raise ParameterError("decay_constant", "a_1 lies in (0, 1] (seed 000, eq 2)")

    def require(self, *names: str, model: str) -> list[float]:
        """The named values, or a :class:`ParameterError` naming the first missing one."""
        out = []
        for name in names:
            value = getattr(self, name)
            if value is None:
                raise ParameterError(f"tire_data.{name}", f"needed for the {model!r} tire "
                                     "and not given or estimable from the data")
            out.append(float(value))
        return out

    def estimated(self) -> tuple[TireData, dict[str, str]]:
        """The set with missing values estimated, and the source of each estimate.

        Seed 000: the rolling radius is the undeflected radius less a third of
        the deflection; the bead mass is about 30 % of the tire; loss factors
        are about 0.15; ``K_r`` is the mean of the fore-and-aft and vertical
        stiffnesses; eqs 20-21 relate Moreland's ``C`` and ``c_1`` to
        ``K_1``, ``C_L``, ``L``, ``a_1`` and ``h`` (either way round).
        """
        values = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
                  if "spec" in f.metadata}
        sources: dict[str, str] = {}
        for name, rule, source in _ESTIMATES:
            if values[name] is None:
                value = rule(values)
                if value is not None:
                    values[name] = value
                    sources[name] = source
        return TireData(**values), sources


def _known(values: dict[str, Value | None], *names: str) -> list[float] | None:
    picked = [values[n] for n in names]
    return None if any(v is None for v in picked) else [float(v) for v in picked]  # type: ignore[arg-type]


def _rolling(v: dict[str, Value | None]) -> Value | None:
    k = _known(v, "unloaded_radius", "vertical_deflection")
    return None if k is None else rolling_radius_estimate(*k)


def _loaded(v: dict[str, Value | None]) -> Value | None:
    k = _known(v, "unloaded_radius", "vertical_deflection")
    return None if k is None else k[0] - k[1]


def _bead(v: dict[str, Value | None]) -> Value | None:
    k = _known(v, "mass")
    return None if k is None else BEAD_MASS_FRACTION * k[0]


def _loss(v: dict[str, Value | None]) -> Value | None:
    return TIRE_LOSS_FACTOR


def _radial(v: dict[str, Value | None]) -> Value | None:
    k = _known(v, "fore_aft_stiffness", "vertical_stiffness")
    return None if k is None else radial_stiffness_estimate(*k)


def _decay(v: dict[str, Value | None]) -> Value | None:
    return 1.0  # "for type VII tires, a_1 is very close to 1"


def _yaw_coefficient(v: dict[str, Value | None]) -> Value | None:
    k = _known(v, "lateral_stiffness", "relaxation_length", "decay_constant",
               "half_contact_length")
    if k is None:
        return None
    k1, length, a1, h = k
    c_lambda = a1 / length
    return c_lambda / (k1 * (1.0 + h * c_lambda))  # eq 20


def _time_constant(v: dict[str, Value | None]) -> Value | None:
    k = _known(v, "lateral_damping", "lateral_stiffness")
    return None if k is None else k[0] / k[1]  # eq 21


def _relaxation(v: dict[str, Value | None]) -> Value | None:
    k = _known(v, "yaw_coefficient", "lateral_stiffness", "decay_constant",
               "half_contact_length")
    if k is None:
        return None
    c, k1, a1, h = k
    length = a1 * (1.0 / (c * k1) - h)  # eq 20 solved for L
    return length if length > 0.0 else None


def _damping(v: dict[str, Value | None]) -> Value | None:
    k = _known(v, "yaw_time_constant", "lateral_stiffness")
    return None if k is None else k[0] * k[1]  # eq 21 solved for C_L


#: ``(name, rule, source)`` in the order they are tried; later rules see earlier estimates.
_ESTIMATES: tuple[tuple[str, Callable[[dict[str, Value | None]], Value | None], str], ...] = (
    ("rolling_radius", _rolling, "seed 000: undeflected radius - deflection/3"),
    ("loaded_radius", _loaded, "undeflected radius - deflection"),
    ("bead_mass", _bead, "seed 000: about 30 % of the tire mass"),
    ("radial_loss_factor", _loss, "seed 000: about 0.15 for aircraft tires"),
    ("diametral_loss_factor", _loss, "seed 000: about 0.15 for aircraft tires"),
    ("radial_stiffness", _radial, "seed 000: mean of fore-aft and vertical stiffness"),
    ("decay_constant", _decay, "seed 000: a_1 close to 1 for type VII tires"),
    ("relaxation_length", _relaxation, "seed 000 eq 20 from C, K_1, a_1, h"),
    ("yaw_coefficient", _yaw_coefficient, "seed 000 eq 20 from K_1, L, a_1, h"),
    ("lateral_damping", _damping, "seed 000 eq 21 from c_1 and K_1"),
    ("yaw_time_constant", _time_constant, "seed 000 eq 21 from C_L and K_1"),
)


def _moreland(d: TireData) -> dict[str, float]:
    k1, c, c1, mu1 = d.require("lateral_stiffness", "yaw_coefficient", "yaw_time_constant",
                               "torsional_stiffness", model="moreland")
    return {"lateral_stiffness": k1, "yaw_coefficient": c, "yaw_time_constant": c1,
            "torsional_stiffness": mu1, "lateral_damping": float(d.lateral_damping or 0.0),
            "torsional_damping": float(d.torsional_damping or 0.0)}


def _schlippe(d: TireData) -> dict[str, float]:
    k1, length, a1, h = d.require("lateral_stiffness", "relaxation_length", "decay_constant",
                                  "half_contact_length", model="schlippe")
    return {"lateral_stiffness": k1, "relaxation_length": length, "decay_constant": a1,
            "half_contact_length": h, "lateral_damping": float(d.lateral_damping or 0.0),
            "torsional_stiffness": float(d.torsional_stiffness or 0.0),
            "torsional_damping": float(d.torsional_damping or 0.0)}


def _relaxation_tire(d: TireData) -> dict[str, float]:
    k1, length, a1, h = d.require("lateral_stiffness", "relaxation_length", "decay_constant",
                                  "half_contact_length", model="relaxation")
    sigma = length / a1 + h  # the straight tangent of the string: 1/C = K_1 sigma (eq 20)
    return {"cornering_stiffness": k1 * sigma, "relaxation_length": sigma,
            "half_contact_length": h, "aligning_stiffness": float(d.torsional_stiffness or 0.0)}


def _string_family(model: str) -> Callable[[TireData], dict[str, float]]:
    def build(d: TireData) -> dict[str, float]:
        k1, length, h = d.require("lateral_stiffness", "relaxation_length",
                                  "half_contact_length", model=model)
        a1 = float(d.decay_constant if d.decay_constant is not None else 1.0)
        if a1 != 1.0:
            raise ParameterError("tire_data.decay_constant", f"the {model!r} string has "
                                 "a_1 = 1; seed 000's a_1 < 1 needs the 'schlippe' tire")
        return {"foundation_stiffness": k1 / (2.0 * (length + h)), "relaxation_length": length,
                "half_contact_length": h}  # K_1 = 2 c_B (L + h) (seed 003 eqs 3.5-3.6)
    return build


#: How each tire type reads its parameters from a :class:`TireData` set.
FROM_DATA: dict[str, Callable[[TireData], dict[str, float]]] = {
    "moreland": _moreland,
    "schlippe": _schlippe,
    "relaxation": _relaxation_tire,
    "pacejka_ii": _string_family("pacejka_ii"),
    "pacejka_i": _string_family("pacejka_i"),
    "string": _string_family("string"),
}


def tire_parameters(data: TireData, type_name: str) -> dict[str, float]:
    """Parameters of the tire type ``type_name`` from the (estimated) data set [SI]."""
    builder = FROM_DATA.get(type_name)
    if builder is None:
        raise ParameterError("tire.type", f"{type_name!r} does not read [tire_data]; types "
                             f"that do: {', '.join(FROM_DATA)}")
    return builder(data.estimated()[0])
