"""Nonlinear lateral tire forces (seed 001 eqs 4-7; Somieski 1997)."""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True)
def saturated_side_force(slip: float, cornering_stiffness: float,
                         saturation_angle: float) -> float:  # pragma: no cover
    """Side force linear in slip up to ``delta``, constant beyond (Somieski 1997) [N].

    ``saturation_angle <= 0`` means no saturation.
    """
    if saturation_angle <= 0.0 or abs(slip) <= saturation_angle:
        return cornering_stiffness * slip
    return cornering_stiffness * math.copysign(saturation_angle, slip)


@numba.njit(cache=True)
def aligning_half_sine(slip: float, aligning_stiffness: float,
                       cutoff_angle: float) -> float:  # pragma: no cover
    """Restoring aligning moment, Somieski's half sine [N m].

    ``M_z = -C_Malpha (alpha_g/pi) sin(pi alpha/alpha_g)`` for ``|alpha| <= alpha_g``
    and 0 beyond; its slope at 0 is ``-C_Malpha``.  ``cutoff_angle <= 0`` gives
    the linear ``-C_Malpha alpha``.
    """
    if cutoff_angle <= 0.0:
        return -aligning_stiffness * slip
    if abs(slip) > cutoff_angle:
        return 0.0
    return -aligning_stiffness * cutoff_angle / math.pi * math.sin(math.pi * slip / cutoff_angle)


@numba.njit(cache=True)
def seed001_cubic_side_force(slip: float, cornering_stiffness: float, normal_force: float,
                             friction: float) -> float:  # pragma: no cover
    """Seed 001's cubic lateral force (eqs 4, 6, 7) [N].

    The cubic through ``F(0) = 0``, ``F'(0) = C_alpha``, ``F(alpha_n) = mu F_z``,
    ``F'(alpha_n) = 0`` with ``alpha_n = 2.5 F_z / C_alpha`` (eq 6, F_z in the
    units that make ``alpha_n`` an angle: ``C_alpha`` per radian) is
    ``F = C a + (3 mu F_z/a_n^2 - 2 C/a_n) a^2 + (C/a_n^2 - 2 mu F_z/a_n^3) a^3``
    for ``0 <= a <= a_n``, held at ``mu F_z`` beyond, odd in ``a``.
    """
    if cornering_stiffness <= 0.0 or normal_force <= 0.0:
        return 0.0
    limit = friction * normal_force
    an = 2.5 * normal_force / cornering_stiffness
    a = abs(slip)
    if a >= an:
        value = limit
    else:
        c2 = 3.0 * limit / an**2 - 2.0 * cornering_stiffness / an
        c3 = cornering_stiffness / an**2 - 2.0 * limit / an**3
        value = cornering_stiffness * a + c2 * a * a + c3 * a * a * a
    return math.copysign(value, slip)


@numba.njit(cache=True)
def seed001_slip_angle(lateral_velocity: float, forward_velocity: float,
                       v_eps: float) -> float:  # pragma: no cover
    """Seed 001 eq 5: ``alpha = atan(|V_lat / max(V, V_eps)|) V_lat / (V_eps + |V_lat|)`` [rad].

    Sign convention of the source: ``alpha`` takes the sign of ``V_lat``.
    ``V_eps = g/400`` in seed 001.
    """
    scale = lateral_velocity / (v_eps + abs(lateral_velocity))
    return math.atan(abs(lateral_velocity / max(forward_velocity, v_eps))) * scale


@numba.njit(cache=True)
def magic_formula_side_force(slip: float, cornering_stiffness: float, peak: float,
                             shape: float, curvature: float) -> float:  # pragma: no cover
    """Pacejka's Magic Formula lateral force [N].

    ``F = D sin(C atan(B a - E (B a - atan(B a))))`` with peak ``D`` [N], shape
    factor ``C`` and curvature factor ``E``; the stiffness factor
    ``B = C_Falpha / (C D)`` makes the slope at zero slip ``C_Falpha``
    (Pacejka, *Tyre and Vehicle Dynamics*, 3rd ed., section 4.3.2).
    """
    if peak <= 0.0 or shape <= 0.0:
        return cornering_stiffness * slip
    b = cornering_stiffness / (shape * peak)
    x = b * slip
    return peak * math.sin(shape * math.atan(x - curvature * (x - math.atan(x))))
