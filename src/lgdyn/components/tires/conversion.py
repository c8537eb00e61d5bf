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
