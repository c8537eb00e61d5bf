"""The braked tire pair of a truck axle: seed 000's truck-model tire parameters.

Seed 000, "Complex combinations of chatter and shimmy": "The shimmy action uses
the simple cornering relationship equating the tire lateral force to a sideslip
angle divided by the coefficient of yaw.  This is equivalent to the modified
Moreland model with C_1 = 0."  Its tire parameters: ``K_x`` (fore-aft spring
rate), ``K_z`` (vertical spring rate), ``C`` (coefficient of yaw), ``mu_psi``
("lateral coefficient of friction ..., a function of slip ratio") and its
maximum ``mu_psi_m``, ``mu_1`` (self-aligning torque per sideslip angle),
``mu_x`` (maximum fore-aft friction coefficient), ``C_w`` (drag per slip ratio
at small slip), ``c`` (shift of the centre of pressure per aft deflection),
``M_t``, ``I_pt``, ``I_dt``, ``R_g``, ``R_r``.  ``I_pt`` is the wheel's spin inertia
(:class:`~lgdyn.components.brakes.wheel.Wheel`); the others are here.

Why a new block: :class:`~lgdyn.components.tires.moreland.Moreland` needs a
positive yaw time constant ``c_1`` (its lag state divides by it) and a lateral
spring ``K_1`` that the truck list does not give, and it has no drag;
:class:`~lgdyn.components.tires.wheel_plane.WheelPlaneTire` has drag and side
force from slips but through relaxation lengths and one isotropic mu-slip curve,
not ``C``, ``C_w``, ``mu_1`` and ``c``.  The modified Moreland law with ``c_1 = 0``
and no lateral spring is the instantaneous cornering law below, so this block has
no states.

One block is one axle's pair of tires, ``t`` apart (``tire_spacing``; 0 for tires
side by side), both spinning with one wheel spin ``Omega`` (the seed's "one of the
forward wheels"): parameters are per tire.  For tire ``i`` at ``b_i = +-t/2``
(left positive), with the hub's velocity along and across its heading
``v_long``, ``v_lat``, its yaw rate ``psi'`` and its camber ``gamma`` (the truck's
roll; the contact lies ``R_g`` below the hub in the wheel plane):

    v_i     = v_long - b_i psi'                         the tire's forward speed
    s_i     = (v_i - R_r Omega) / v_i                   slip ratio, braking positive
    F_z,i   = F_z - K_z b_i sin(gamma)                  the roll loads one, unloads the other
    D_i     = mu_x F_z,i tanh(C_w s_i / (mu_x F_z,i))   drag (slope C_w at small slip)
    alpha   = psi_0 - atan2(v_lat + R_g gamma', |v_long|)  sideslip of the contact
    mu_psi,i= mu_psi_m sqrt(1 - (D_i / (mu_x F_z,i))^2)  lateral friction left by the drag
    F_y,i   = mu_psi,i F_z,i tanh(alpha / (C mu_psi,i F_z,i))   = alpha / C at small slip
    M_z,i   = -mu_1 alpha                               restoring aligning moment

Three asymmetries, all zero by default (the seed's law; docs/bogie_chatter.md tests
each as a source of the lateral motion of seed 000's Fig 11): ``psi_0``
(``toe_angle``), the tires' heading turned left of the hub's (a toe-in, or the steady
sideslip of a crabbed crosswind roll); ``e`` (``friction_split``), both friction
coefficients of the left tire ``(1 + e)`` times and of the right ``(1 - e)`` times the
parameters' (a split-friction runway: one side wet or painted); and ``w``
(``cornering_drag_reduction``), the share of the side force given instead by the
friction ellipse in force, ``F_y = sqrt(1 - (D/(mu_x F_z))^2) F_y0(alpha)`` with
``F_y0`` the free-rolling force ``mu_psi_m F_z tanh(alpha/(C mu_psi_m F_z))``
(Pacejka sec. 4.3.2): the seed's law keeps the slope ``1/C`` at any drag, so under a
steady sideslip its side force depends on the slip ratio only through the cap
(third order in ``alpha``); with ``w > 0`` it does so at first order.

``mu_psi`` as a function of slip ratio is the friction ellipse (Pacejka, *Tire and
Vehicle Dynamics*, 3rd ed., sec. 4.3.2): the drag uses the fraction
``D / (mu_x F_z)`` of the fore-aft friction and leaves ``mu_psi_m`` times the rest
of the ellipse laterally; it changes no linearisation (the side force's slope is
``1/C`` at any drag).  The loads on the hub, in heading axes, are the ground's
forces at the contacts moved to the hub: ``F_x = -sum D_i``, ``F_y = sum F_y,i``,
``F_z = sum F_z,i``, the moment about the heading ``sum (r_y,i F_z,i - r_z,i F_y,i)``
and about the vertical ``sum (r_y,i D_i + M_z,i)`` with the contact at
``r_i = (0, b_i cos gamma + R_g sin gamma, b_i sin gamma - R_g cos gamma)``
(the roll's vertical-spring moment ``-K_z t^2/2 gamma``, the side forces' lever
``R_g``, and the tread's yaw damping from the two tires' slips).  The moment about
the axle goes into the wheel's spin (frictionless bearings), as in the 3-DOF
model's :class:`~lgdyn.components.tires.longitudinal.LongitudinalTire`:
``sum (R_g D_i + F_z,i c D_i / K_x)``.

The tires' mass ``2 M_t`` rides on the hub, with roll and yaw inertia
``2 (I_dt + M_t t^2/4)`` (carried inertia).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from lgdyn.components.block import Block, Equations
from lgdyn.components.contact import contact_inputs, contact_loads
from lgdyn.components.parameters import Bound, parameter
from lgdyn.components.tires.longitudinal import WHEEL_SPIN
from lgdyn.core.kernel import kernel
from lgdyn.core.ops import absolute, arctan2, maximum
from lgdyn.core.signals import Signal
from lgdyn.core.types import Value

#: The least share of the friction ellipse left laterally (keeps the square root smooth
#: where the drag reaches the fore-aft limit, which tanh approaches but never meets).
ELLIPSE_FLOOR = 1e-12


@kernel
def tire_side(offset: Any, split: Any, forward: Any, alpha: Any, camber: Any, u: Any, p: Any
              ) -> tuple[Any, Any, Any, Any, Any]:
    """One tire ``offset`` [m] left of the hub, its friction ``1 + split`` times the
    parameters': ``(D, F_y, F_z, M_z, s)``."""
    speed = forward - offset * u.contact_yaw_rate
    slip = (speed - p.rolling_radius * u.spin_rate) / speed
    load = p.vertical_load - p.vertical_stiffness * offset * np.sin(camber)
    surface = 1.0 + split
    cap = surface * p.friction_limit * load
    drag = cap * np.tanh(p.slip_stiffness * slip / cap)
    used = drag / cap
    share = np.sqrt(maximum(1.0 - used * used, ELLIPSE_FLOOR))
    side_cap = surface * p.lateral_friction_peak * share * load
    free_cap = surface * p.lateral_friction_peak * load
    reduction = p.cornering_drag_reduction
    side = ((1.0 - reduction) * side_cap * np.tanh(alpha / (p.yaw_coefficient * side_cap))
            + reduction * share * free_cap * np.tanh(alpha / (p.yaw_coefficient * free_cap)))
    return drag, side, load, -p.torsional_stiffness * alpha, slip


@kernel
def moreland_braking_outputs(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, ...]:
    """``(F_x, F_y, F_z, M_x, M_z, F_x, spin moment, slip ratio, slip angle)``."""
    cos, sin = np.cos(u.contact_yaw), np.sin(u.contact_yaw)
    forward = u.contact_vx * cos + u.contact_vy * sin
    across = -u.contact_vx * sin + u.contact_vy * cos
    camber = u.contact_camber
    alpha = p.toe_angle - arctan2(across + p.loaded_radius * u.contact_camber_rate,
                                  absolute(forward))
    half = 0.5 * p.tire_spacing
    split = p.friction_split
    drag_l, side_l, load_l, moment_l, slip_l = tire_side(half, split, forward, alpha, camber,
                                                         u, p)
    drag_r, side_r, load_r, moment_r, slip_r = tire_side(-half, -split, forward, alpha,
                                                         camber, u, p)
    return hub_loads(camber, half, drag_l, side_l, load_l, moment_l, slip_l,
                     drag_r, side_r, load_r, moment_r, slip_r, alpha, p)


@kernel
def hub_loads(camber: Any, half: Any, drag_l: Any, side_l: Any, load_l: Any, moment_l: Any,
              slip_l: Any, drag_r: Any, side_r: Any, load_r: Any, moment_r: Any, slip_r: Any,
              alpha: Any, p: Any) -> tuple[Any, ...]:
    """The two tires' drag, side force, load, aligning moment and slip moved to the hub
    (``half`` [m] either side), for :func:`moreland_braking_outputs` and the footprint
    variant."""
    cg, sg = np.cos(camber), np.sin(camber)
    lever = p.loaded_radius * sg
    drop = p.loaded_radius * cg
    ry_l, ry_r = half * cg + lever, -half * cg + lever
    rz_l, rz_r = half * sg - drop, -half * sg - drop
    roll = ry_l * load_l - rz_l * side_l + ry_r * load_r - rz_r * side_r
    yaw = ry_l * drag_l + moment_l + ry_r * drag_r + moment_r
    shift = p.pressure_centre_ratio / p.fore_aft_stiffness
    spin = (p.loaded_radius * (drag_l + drag_r)
            + shift * (load_l * drag_l + load_r * drag_r))
    force_x = -(drag_l + drag_r)
    return (force_x, side_l + side_r, load_l + load_r, roll, yaw, force_x, spin,
            0.5 * (slip_l + slip_r), alpha)


@kernel
def footprint_terms(x: Any, u: Any, p: Any) -> tuple[Any, Any, Any, Any]:
    """``(v_long, Delta', psi_t, F_y)`` of :class:`MorelandBrakingFootprintTire`: the
    speed along the heading, the footprint's deflection rate (seed 000 eq 27 with the
    cornering law at ``c_1 = 0``), its sideslip ``psi_t = C F_y`` and one tire's side
    force ``F_y = K_1 Delta``."""
    cos, sin = np.cos(u.contact_yaw), np.sin(u.contact_yaw)
    forward = u.contact_vx * cos + u.contact_vy * sin
    across = -u.contact_vx * sin + u.contact_vy * cos
    force = p.lateral_stiffness * x.footprint_deflection
    sideslip = p.yaw_coefficient * force
    rate = (absolute(forward) * (p.toe_angle - sideslip)
            - across - p.loaded_radius * u.contact_camber_rate)
    return forward, rate, sideslip, force


@kernel
def footprint_derivatives(t: Any, x: Any, u: Any, p: Any) -> tuple[Any]:
    """``(Delta',)``."""
    _, rate, _, _ = footprint_terms(x, u, p)
    return (rate,)


@kernel
def footprint_outputs(t: Any, x: Any, u: Any, p: Any) -> tuple[Any, ...]:
    """The outputs of :func:`moreland_braking_outputs`, each tire's side force ``K_1 Delta``
    and aligning moment ``-mu_1 psi_t`` from the footprint's deflection."""
    forward, _, sideslip, force = footprint_terms(x, u, p)
    camber = u.contact_camber
    half = 0.5 * p.tire_spacing
    split = p.friction_split
    drag_l, _, load_l, moment_l, slip_l = tire_side(half, split, forward, sideslip, camber,
                                                    u, p)
    drag_r, _, load_r, moment_r, slip_r = tire_side(-half, -split, forward, sideslip,
                                                    camber, u, p)
    return hub_loads(camber, half, drag_l, force, load_l, moment_l, slip_l,
                     drag_r, force, load_r, moment_r, slip_r, sideslip, p)


@kernel
def tire_pair_inertia(p: Any) -> tuple[Any, Any, Any, Any]:
    """``(mass, roll, pitch, yaw)`` of the pair at the hub; the spin inertia is the wheel's."""
    mass = 2.0 * p.mass
    turning = 2.0 * (p.diametral_inertia + p.mass * 0.25 * p.tire_spacing**2)
    return mass, turning, 0.0, turning


@dataclass(frozen=True, kw_only=True)
class MorelandBrakingTire(Block):
    """One axle's braked tire pair: slip-ratio drag, Moreland's cornering with c_1 = 0."""

    type_name = "moreland_braking_tire"
    input_declarations = (*contact_inputs("contact", ("vx", "vy", "yaw", "yaw_rate",
                                                      "camber", "camber_rate")),
                          WHEEL_SPIN)
    output_declarations = (
        *contact_loads("contact", ("fx", "fy", "fz", "mx", "mz")),
        Signal("longitudinal_force", "N", "the pair's horizontal force on the aircraft, "
                                          "forward (F_x)"),
        Signal("spin_moment", "N*m", "the ground's moment about the axle on the wheels, "
                                     "rolling direction positive"),
        Signal("slip_ratio", "1", "mean slip ratio of the two tires, braking positive"),
        Signal("slip_angle", "rad", "sideslip angle of the contact (heading less motion)"))
    equations = Equations(outputs=moreland_braking_outputs)
    carried_inertia: ClassVar[dict[str, Any]] = {"contact": tire_pair_inertia}
    source = ("seed 000, 'Complex combinations of chatter and shimmy' (the truck model's tire "
              "parameters; modified Moreland law with c_1 = 0); friction ellipse after "
              "Pacejka (2012) sec. 4.3.2")

    fore_aft_stiffness: Value = parameter("N/m", "fore-aft spring rate of a tire",
                                          bound=Bound.POSITIVE, symbol="K_x")
    vertical_stiffness: Value = parameter("N/m", "vertical spring rate of a tire",
                                          bound=Bound.POSITIVE, symbol="K_z")
    yaw_coefficient: Value = parameter("rad/N", "coefficient of yaw: sideslip angle per side "
                                                "force of a tire", bound=Bound.POSITIVE,
                                       symbol="C")
    lateral_friction_peak: Value = parameter("1", "maximum lateral friction coefficient "
                                                  "(mu_psi at zero drag)",
                                             bound=Bound.POSITIVE, symbol="mu_psi_m")
    torsional_stiffness: Value = parameter("N*m/rad", "self-aligning torque per sideslip "
                                                      "angle of a tire",
                                           bound=Bound.NONNEGATIVE, symbol="mu_1",
                                           default=0.0)
    friction_limit: Value = parameter("1", "maximum fore-aft friction coefficient",
                                      bound=Bound.POSITIVE, symbol="mu_x")
    slip_stiffness: Value = parameter("N", "drag per slip ratio of a tire at small slip",
                                      bound=Bound.POSITIVE, symbol="C_w")
    pressure_centre_ratio: Value = parameter(
        "1", "aft shift of the centre of pressure per aft deflection of the footprint",
        bound=Bound.SIGNED, symbol="c", default=0.0)
    mass: Value = parameter("kg", "mass of a tire", bound=Bound.NONNEGATIVE, symbol="M_t",
                            default=0.0)
    diametral_inertia: Value = parameter("kg*m**2", "diametral moment of inertia of a tire",
                                         bound=Bound.NONNEGATIVE, symbol="I_dt", default=0.0)
    loaded_radius: Value = parameter("m", "loaded radius", bound=Bound.POSITIVE, symbol="R_g")
    rolling_radius: Value = parameter("m", "rolling radius", bound=Bound.POSITIVE,
                                      symbol="R_r")
    vertical_load: Value = parameter("N", "static vertical load on a tire",
                                     bound=Bound.POSITIVE, symbol="F_z")
    tire_spacing: Value = parameter("m", "lateral distance between the axle's two tires",
                                    bound=Bound.NONNEGATIVE, symbol="t", default=0.0)
    toe_angle: Value = parameter("rad", "the tires' heading turned left of the hub's: a toe, "
                                        "or the steady sideslip of a crabbed roll",
                                 bound=Bound.SIGNED, symbol="psi_0", default=0.0)
    friction_split: Value = parameter(
        "1", "the left tire's friction coefficients (1 + e) times, the right's (1 - e) times "
             "the parameters' (a split-friction runway)",
        bound=Bound.SIGNED, symbol="e", default=0.0)
    cornering_drag_reduction: Value = parameter(
        "1", "share of the side force reduced by the friction ellipse in force "
             "(0: slope 1/C at any drag, the seed's law; 1: the free-rolling side force "
             "times sqrt(1 - (D/(mu_x F_z))^2))",
        bound=Bound.NONNEGATIVE, symbol="w", default=0.0)


@dataclass(frozen=True, kw_only=True)
class MorelandBrakingFootprintTire(MorelandBrakingTire):
    """The braked tire pair with the footprint's lateral spring ``K_1`` of Moreland's model.

    Seed 000 calls the truck's cornering law "equivalent to the modified Moreland model
    with C_1 = 0"; Moreland's model (eqs 1, 25-27) puts the law at the *footprint*, tied to
    the wheel by the lateral spring ``K_1`` of the shimmy list (not in the truck's list).
    With the yaw time constant at zero, ``C F = psi_t`` and ``F = K_1 Delta`` (lateral
    damping ``C_L`` zero), eq 27 gives one state, the pair's footprint deflection
    ``Delta`` (both tires alike; left positive):

        Delta' = |v_long| (psi_0 - C K_1 Delta) - v_lat - R_g gamma'

    a first-order lag of relaxation length ``sigma = 1/(C K_1)``.  As ``K_1 -> inf`` it
    tends to the stateless law's small-slip side force ``alpha/C``
    (:class:`MorelandBrakingTire`, ``tests/test_bogie.py``).  The side force is Moreland's
    linear one (no friction cap, no drag reduction: ``cornering_drag_reduction`` is not
    read); drag, loads and the other moments are the stateless block's.
    """

    type_name = "moreland_braking_footprint_tire"
    state_declarations = (Signal("footprint_deflection", "m",
                                 "lateral deflection Delta of the pair's footprints from "
                                 "their wheel planes, positive left"),)
    equations = Equations(derivatives=footprint_derivatives, outputs=footprint_outputs)
    source = ("seed 000, 'Complex combinations of chatter and shimmy' and eqs 1, 25-27 "
              "(Moreland's footprint with c_1 = 0 and its lateral spring K_1)")

    lateral_stiffness: Value = parameter("N/m", "lateral spring rate of a tire (footprint "
                                                "to wheel)", bound=Bound.POSITIVE,
                                         symbol="K_1")
