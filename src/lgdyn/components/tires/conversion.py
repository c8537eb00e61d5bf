"""Parameter conversion between tire models (seed 000, eqs 20-21).

Seed 000 shows that Moreland's cornering law (eq 1) approximates the von
Schlippe-Dietrich string at high speed, with

    C ~= C_lambda / (K_1 (1 + h C_lambda)),   C_lambda = a_1 / L    (eqs 4, 20)
    c_1 ~= C_L / K_1                                              (eq 21)

where ``L`` is the string's relaxation length, ``h`` the half footprint
length and ``a_1`` the decay constant of eq 2 (``a_1 = 1`` for the string).
The first-order relaxation model has the lateral stiffness
``K_1 = C_Falpha / sigma`` and decays over ``sigma``; read as the straight
tangent of that string, its leading point lies ``h = a`` ahead of the
centre and ``L + h = sigma``.  Then eq 20 gives ``C = 1 / C_Falpha``: both
models have the same steady cornering stiffness.
"""

from __future__ import annotations

import numpy as np

from lgdyn.core.types import Value


def moreland_from_relaxation(
    cornering_stiffness: Value,
    relaxation_length: Value,
    half_contact_length: Value,
    aligning_stiffness: Value,
    lateral_damping: Value,
) -> dict[str, Value]:
    """Moreland parameters equivalent to a relaxation tire (seed 000 eqs 20-21).

    Parameters
    ----------
    cornering_stiffness
        ``C_Falpha`` [N/rad].
    relaxation_length
        ``sigma`` [m], > ``half_contact_length``.
    half_contact_length
        ``a = h`` [m].
    aligning_stiffness
        ``C_Malpha`` [N m/rad]; becomes Moreland's ``mu_1``.
    lateral_damping
        Tire lateral damping ``C_L`` [N s/m], > 0, which sets ``c_1`` by eq 21.

    Returns
    -------
    dict
        Keyword arguments for :class:`lgdyn.components.tires.Moreland`.
    """
    k1 = cornering_stiffness / relaxation_length
    string_length = relaxation_length - half_contact_length
    c_lambda = 1.0 / string_length  # eq 4 with a_1 = 1
    return {
        "lateral_stiffness": k1,
        "lateral_damping": lateral_damping,
        "yaw_coefficient": c_lambda / (k1 * (1.0 + half_contact_length * c_lambda)),
        "yaw_time_constant": lateral_damping / k1,
        "torsional_stiffness": aligning_stiffness,
        "torsional_damping": 0.0,
    }


def moreland_from_schlippe(
    lateral_stiffness: Value, lateral_damping: Value, relaxation_length: Value,
    half_contact_length: Value, torsional_stiffness: Value, torsional_damping: Value = 0.0,
    decay_constant: Value = 1.0,
) -> dict[str, Value]:
    """Moreland parameters equivalent to seed 000's von Schlippe-Dietrich tire (eqs 20-21).

    ``C = C_lambda / (K_1 (1 + h C_lambda))`` with ``C_lambda = a_1/L`` (eq 4),
    ``c_1 = C_L / K_1``; ``K_1``, ``C_L``, ``mu_1`` and ``mu_D`` are shared
    (eqs 25-26 hold for both models).  Seed 000 derives the equivalence for
    large V, where the far right-hand term of eq 19 is small.

    Returns
    -------
    dict
        Keyword arguments for :class:`lgdyn.components.tires.Moreland`.
    """
    c_lambda = decay_constant / relaxation_length
    return {
        "lateral_stiffness": lateral_stiffness,
        "lateral_damping": lateral_damping,
        "yaw_coefficient": c_lambda / (lateral_stiffness
                                       * (1.0 + half_contact_length * c_lambda)),
        "yaw_time_constant": lateral_damping / lateral_stiffness,
        "torsional_stiffness": torsional_stiffness,
        "torsional_damping": torsional_damping,
    }


def relaxation_from_moreland(
    lateral_stiffness: Value, yaw_coefficient: Value, torsional_stiffness: Value,
    half_contact_length: Value,
) -> dict[str, Value]:
    """Relaxation parameters equivalent to a Moreland tire: the inverse of eqs 20-21.

    ``C_Falpha = 1/C``, ``sigma = C_Falpha / K_1``, ``C_Malpha = mu_1``; the
    half contact length is not part of Moreland's model and must be given.
    The yaw time constant has no counterpart (eq 21 ties it to the tire's
    lateral damping, which the relaxation model leaves out).
    """
    cornering = 1.0 / yaw_coefficient
    return {
        "cornering_stiffness": cornering,
        "relaxation_length": cornering / lateral_stiffness,
        "aligning_stiffness": torsional_stiffness,
        "half_contact_length": half_contact_length,
    }


def vsd_cornering_stiffness(lateral_stiffness: Value, relaxation_length: Value,
                            half_contact_length: Value, decay_constant: Value = 1.0) -> Value:
    """Cornering stiffness of the von Schlippe-Dietrich tire, ``1/C`` of seed 000 eq 20 [N/rad].

    With ``C_lambda = a_1/L`` (eq 4), ``1/C = K_1 (1 + h C_lambda)/C_lambda = K_1 (L/a_1 + h)``.
    """
    return lateral_stiffness * (relaxation_length / decay_constant + half_contact_length)


def vsd_cornering_coefficient(lateral_stiffness: Value, relaxation_length: Value,
                              half_contact_length: Value, decay_constant: Value = 1.0) -> Value:
    """Seed 000 eq 5, the "cornering power" ``N`` of the von Schlippe-Dietrich tire [N/rad].

    ``N = (K_1 / (2 C_lambda)) (1 + exp(2 C_lambda h))`` with ``C_lambda = a_1/L``
    (eq 4), as the text gives it (it states the result, not its derivation).
    It is the mean of ``K_1/C_lambda`` and ``K_1 exp(2 C_lambda h)/C_lambda``, which
    reads as a footprint whose deflection, ``1/C_lambda`` per radian of slip at
    the leading point, grows as ``exp(C_lambda s)`` along the footprint and is
    averaged between its two ends (a reading; the text does not say).  Eq 20's
    ``1/C = K_1 (1/C_lambda + h)`` (:func:`vsd_cornering_stiffness`) is the
    footprint of the model itself,
    eqs 11-15: the deflection grows linearly behind the leading point (the
    footprint adheres to the ground).  With ``x = C_lambda h`` the two agree to
    first order, ``N C = (1 + e^(2x)) / (2 (1 + x)) = 1 + x^2 + O(x^3)``:
    on ``examples/tire_data_nlg.toml`` (``K_1 = 6e5 N/m``, ``L = 0.2 m``,
    ``a_1 = 0.9``, ``h = 0.1 m``: ``x = 0.45``) eq 5 gives 230,640 N/rad and
    eq 20 193,333 N/rad (eq 5 is 19.3 % higher).  lgdyn's tire models use
    eq 20, which is what their own equations give in steady cornering (tested).
    """
    c_lambda = decay_constant / relaxation_length
    return lateral_stiffness / (2.0 * c_lambda) * (1.0 + np.exp(2.0 * c_lambda
                                                                 * half_contact_length))


def string_stiffnesses(foundation_stiffness: Value, relaxation_length: Value,
                       half_contact_length: Value) -> dict[str, Value]:
    """Steady stiffnesses of the stretched string on an elastic foundation (seed 003, sec. 3).

    From the soil reactions of seed 003 eqs 3.5-3.6 with ``L = sqrt(S/c_B)``:
    the transition curves carry ``c_B L`` times the end deflections, at the arm
    ``h + L`` for the moment.  For a contact line of length ``2h``:

    * pure lateral deflection ``v``: ``K_1 = 2 c_B (L + h)``;
    * steady slip ``alpha`` (no sliding, the line straight at ``alpha`` from the
      leading point, whose deflection is ``L alpha``):
      ``C_Falpha = 2 c_B (L + h)^2`` and the restoring
      ``C_Malpha = 2 c_B h (L^2 + h L + h^2/3)``;
    * pure twist ``gamma`` of the contact line about its centre: the same
      ``2 c_B h (L^2 + h L + h^2/3)`` (torsional stiffness).

    Parameters
    ----------
    foundation_stiffness
        ``c_B`` [N/m^2].
    relaxation_length
        ``L`` [m].
    half_contact_length
        ``h`` [m].
    """
    c, length, h = foundation_stiffness, relaxation_length, half_contact_length
    moment = 2.0 * c * h * (length**2 + h * length + h**2 / 3.0)
    return {
        "lateral_stiffness": 2.0 * c * (length + h),
        "cornering_stiffness": 2.0 * c * (length + h) ** 2,
        "aligning_stiffness": moment,
        "torsional_stiffness": moment,
    }


def beam_stiffnesses(foundation_stiffness: Value, relaxation_length: Value,
                     half_contact_length: Value, bending_stiffness: Value) -> dict[str, Value]:
    """Steady stiffnesses of Sperling's beam tire (:mod:`lgdyn.components.tires.beam`).

    With the free beam's lengths ``a = sqrt(L^2 + 2 l_b^2)``, ``b = l_b^2``,
    ``l_b = (EI/c_B)^(1/4)`` (:func:`lgdyn.components.tires.beam.beam_lengths`):

    * pure lateral deflection of the standing tire (contact line straight,
      the free beams leaving it level): ``K_1 = 2 c_B (a + h)``;
    * steady slip (the contact line straight along the path from the
      leading point, whose deflection is ``a alpha``):
      ``C_Falpha = 2 c_B (a + h)^2`` and the restoring
      ``C_Malpha = 2 c_B [h (a^2 + a h + h^2/3) + a b]``.

    With ``EI = 0`` these are the string's (:func:`string_stiffnesses`).
    """
    c, h = foundation_stiffness, half_contact_length
    l_b2 = np.sqrt(np.divide(bending_stiffness, c))
    a = np.sqrt(np.square(relaxation_length) + 2.0 * l_b2)
    return {
        "lateral_stiffness": 2.0 * c * (a + h),
        "cornering_stiffness": 2.0 * c * (a + h) ** 2,
        "aligning_stiffness": 2.0 * c * (h * (a**2 + a * h + h**2 / 3.0) + a * l_b2),
    }


def string_from_relaxation(cornering_stiffness: Value, relaxation_length: Value,
                           half_contact_length: Value) -> dict[str, Value]:
    """String parameters ``(c_B, L, h)`` of a first-order relaxation tire.

    The inverse of the mapping that feeds the relaxation theory from a string
    (:mod:`lgdyn.analysis.compare`: ``C_Falpha = 2 c_B (L + h)^2`` of
    :func:`string_stiffnesses`, ``sigma = L``, ``a = h``):

        L = sigma,   h = a,   c_B = C_Falpha / (2 (sigma + a)^2).

    The cornering stiffness, the relaxation length and the leading point are
    kept; the string then has its own aligning stiffness
    ``2 c_B h (L^2 + h L + h^2/3)``, which in general differs from the
    relaxation tire's ``C_Malpha`` (a string has one parameter fewer).

    Parameters
    ----------
    cornering_stiffness
        ``C_Falpha`` [N/rad], > 0.
    relaxation_length
        ``sigma`` [m], > 0.
    half_contact_length
        ``a`` [m], > 0 (the string needs a contact line).

    Returns
    -------
    dict
        ``foundation_stiffness`` [N/m^2], ``relaxation_length`` [m],
        ``half_contact_length`` [m].
    """
    sigma, a = relaxation_length, half_contact_length
    return {"foundation_stiffness": cornering_stiffness / (2.0 * (sigma + a) ** 2),
            "relaxation_length": sigma, "half_contact_length": a}


def rolling_radius_estimate(unloaded_radius: Value, vertical_deflection: Value) -> Value:
    """Seed 000 (brake whirl): the undeflected radius less a third of the deflection [m]."""
    return unloaded_radius - vertical_deflection / 3.0


def radial_stiffness_estimate(fore_aft_stiffness: Value, vertical_stiffness: Value) -> Value:
    """Seed 000 (brake whirl): ``K_r``, the average of fore-aft and vertical stiffness [N/m]."""
    return 0.5 * (fore_aft_stiffness + vertical_stiffness)


#: Seed 000 (brake whirl): loss factor of typical aircraft tires [-].
TIRE_LOSS_FACTOR = 0.15
#: Seed 000 (brake whirl): share of the tire's mass that moves with the wheel (bead area).
BEAD_MASS_FRACTION = 0.30
