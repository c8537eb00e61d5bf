"""Seed 001's Tables 4-5 on a nose gear built from what seed 001 gives (docs/seed001_tables.md).

Run with ``python docs/seed001_tables.py``: it prints the tables of the page
(about a minute).  ``tests/test_seed001_tables.py`` checks the numbers the
page quotes and the closed form that explains them.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from lgdyn.analysis.critical_damping import critical_damping
from lgdyn.components.structures.swivel import Swivel
from lgdyn.io import load_config
from lgdyn.system import GearModel

ROOT = Path(__file__).resolve().parents[1]
#: Seed 001's speeds of Tables 4-5 [m/s], and the speed above which no damper is needed.
SPEEDS = np.array([10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0])
ZERO_DAMPING_SPEED = 42.0
#: The factors of Tables 4-5 and seed 001's averages over the speeds.
FACTORS = (0.8, 0.9, 1.1, 1.2)
SEED_ALIGNING = (0.80, 0.90, 1.10, 1.17)
SEED_RELAXATION = (0.76, 0.90, 1.19, 1.37)
#: Seed 001, section 2.7.2: the torsion mode of the hung gear at the 350 mm stroke [Hz].
TORSION_MODE_HZ = 53.17


def castoring_gear() -> GearModel:
    """Gear B: the castoring nose wheel of ``examples/seed001_nlg.toml``."""
    return load_config(ROOT / "examples" / "seed001_nlg.toml").model


def locked_gear() -> GearModel:
    """Gear A: the same fork held by the stiffness that gives Table 2's torsion mode.

    ``k = I (2 pi 53.17 Hz)^2``, no inherent damping: the torsion mode that seed
    001 measured on the hung gear taken as the shimmy degree of freedom.
    """
    model = castoring_gear()
    inertia = float(model.value("gear.yaw_inertia"))  # type: ignore[arg-type]
    stiffness = inertia * (2.0 * math.pi * TORSION_MODE_HZ) ** 2
    return model.with_values({"gear.torsional_stiffness": stiffness,
                              "gear.torsional_damping": 0.0})


def lateral_gear(test_load: float = 1e4) -> GearModel:
    """Gear C: the castoring fork given the lateral flexibility of Tables 1-2.

    A ``swivel`` (lateral spring at the axle, yaw about the strut, CG on the
    axis) whose hung gear, with the steering locked at gear A's stiffness,
    deflects 9.3 mm under ``test_load`` [N] at the axle (Table 1; the load is
    not given, so assumed) and has its lateral mode at 47.86 Hz (Table 2);
    the strut's lateral damping 2 % of critical (assumed); on the ground the
    yaw is free (castoring) and the tire is gear B's.
    """
    castoring = castoring_gear()
    inertia = float(castoring.value("gear.yaw_inertia"))  # type: ignore[arg-type]
    trail = float(castoring.value("gear.caster"))  # type: ignore[arg-type]
    locked = inertia * (2.0 * math.pi * TORSION_MODE_HZ) ** 2
    lateral = test_load / (9.3e-3 - trail**2 * test_load / locked)
    mass = lateral / (2.0 * math.pi * 47.86) ** 2
    gear = Swivel(mass=mass, radius_of_gyration=math.sqrt(inertia / mass), cg_offset=0.0,
                  caster=trail, lateral_stiffness=lateral, yaw_stiffness=0.0,
                  lateral_damping=0.04 * math.sqrt(lateral * mass))
    return GearModel(gear=gear, tire=castoring.tire)


def damper_critical(model: GearModel, inherent: float,
                    speeds: np.ndarray = SPEEDS) -> np.ndarray:
    """The damper's critical coefficient [N m s/rad]: the gear's total less its own.

    The damper and the gear's inherent damping act in parallel on the fork's
    yaw, so the gear sees their sum; lgdyn finds the critical sum (seed 001's
    criterion, ``zeta = 0.0733``) and the damper needs the rest, at least 0.
    """
    bare = model.with_values({"gear.torsional_damping": 0.0})
    total = np.array([np.nan if p.critical_value is None else p.critical_value
                      for p in critical_damping(bare, "gear.torsional_damping", speeds).points])
    return np.maximum(total - inherent, 0.0)


def ratio_table(model: GearModel, inherent: float, path: str,
                speeds: np.ndarray = SPEEDS) -> np.ndarray:
    """Critical damper coefficient over nominal, ``(factor, speed)``, ``path`` scaled.

    ``tire.aligning_stiffness`` is seed 001's aligning-torque coefficient
    times ``C_Falpha`` (the moment is the coefficient times the side force),
    so scaling it scales the coefficient.
    """
    nominal = damper_critical(model, inherent, speeds)
    base = float(model.value(path))  # type: ignore[arg-type]
    rows = [damper_critical(model.with_values({path: base * f}), inherent, speeds) / nominal
            for f in FACTORS]
    return np.array(rows)


def neutral_damping(model: GearModel, speed: float) -> float:
    """The damping that makes the torsion fork on the relaxation tire neutral [N m s/rad].

    Hurwitz on ``(I s^2 + c s + k)(s + V/sigma) + K_t (V + (e - a) s) = 0``,
    ``K_t = (e C_Falpha + C_Malpha)/sigma`` (no tread-width moment): the
    positive root of
    ``c^2 V/sigma + c (k + K_t (e - a) + I V^2/sigma^2) - I K_t V (sigma - e + a)/sigma = 0``.
    """
    value = model.value
    inertia, k, e = (float(value(f"gear.{n}")) for n in  # type: ignore[arg-type]
                     ("yaw_inertia", "torsional_stiffness", "caster"))
    c_f, c_m, sigma, a = (float(value(f"tire.{n}")) for n in  # type: ignore[arg-type]
                          ("cornering_stiffness", "aligning_stiffness", "relaxation_length",
                           "half_contact_length"))
    k_t = (e * c_f + c_m) / sigma
    quadratic = speed / sigma
    linear = k + k_t * (e - a) + inertia * speed**2 / sigma**2
    constant = -inertia * k_t * speed * (sigma - e + a) / sigma
    return (-linear + math.sqrt(linear**2 - 4.0 * quadratic * constant)) / (2.0 * quadratic)


def regime_speed(model: GearModel) -> float:
    """``V_0 = sigma sqrt((k + K_t (e - a))/I)`` [m/s]; NaN where the root is imaginary.

    Below ``V_0`` the neutral damping rises with speed, above it falls like
    ``C_Falpha (e + t)(sigma - e + a)/V`` (``t = C_Malpha/C_Falpha``).
    """
    value = model.value
    inertia, k, e = (float(value(f"gear.{n}")) for n in  # type: ignore[arg-type]
                     ("yaw_inertia", "torsional_stiffness", "caster"))
    c_f, c_m, sigma, a = (float(value(f"tire.{n}")) for n in  # type: ignore[arg-type]
                          ("cornering_stiffness", "aligning_stiffness", "relaxation_length",
                           "half_contact_length"))
    stiffness = k + (e * c_f + c_m) / sigma * (e - a)
    return sigma * math.sqrt(stiffness / inertia) if stiffness > 0 else math.nan


def markdown(table: np.ndarray, seed: tuple[float, ...]) -> str:
    """Rows by speed, columns by factor, the averages and seed 001's averages."""
    head = "| v (m/s) | " + " | ".join(f"{100 * f:.0f} %" for f in FACTORS) + " |"
    lines = [head, "|---" * (len(FACTORS) + 1) + "|"]
    for j, speed in enumerate(SPEEDS):
        lines.append(f"| {speed:.0f} | " + " | ".join(f"{r:.2f}" for r in table[:, j]) + " |")
    lines.append("| average | " + " | ".join(f"{r:.2f}" for r in table.mean(axis=1)) + " |")
    lines.append("| seed 001 average | " + " | ".join(f"{r:.2f}" for r in seed) + " |")
    return "\n".join(lines)


def main() -> None:
    castoring, locked = castoring_gear(), locked_gear()
    inherent = float(castoring.value("gear.torsional_damping"))  # type: ignore[arg-type]
    total_at_zero = damper_critical(castoring, 0.0, np.array([ZERO_DAMPING_SPEED]))[0]
    print(f"gear B: inherent damping {inherent:.6g} N m s/rad; critical total at "
          f"{ZERO_DAMPING_SPEED:g} m/s {total_at_zero:.6g}")
    for name, model, own in (("A (locked, Table 2's torsion mode)", locked, 0.0),
                             ("B (castoring, seed001_nlg.toml)", castoring, inherent)):
        print(f"\ngear {name}: V_0 = {regime_speed(model):.4g} m/s")
        print("damper's critical coefficient [N m s/rad]: "
              + ", ".join(f"{v:.0f}: {c:.1f}" for v, c in zip(SPEEDS, damper_critical(
                  model, own), strict=True)))
        print("\naligning-torque coefficient (Table 4)")
        print(markdown(ratio_table(model, own, "tire.aligning_stiffness"), SEED_ALIGNING))
        print("\nrelaxation length (Table 5)")
        print(markdown(ratio_table(model, own, "tire.relaxation_length"), SEED_RELAXATION))
    lateral = lateral_gear()
    found = critical_damping(lateral, "gear.yaw_damping", SPEEDS).points
    print(f"\ngear C (lateral flexibility of Tables 1-2, mass "
          f"{float(lateral.value('gear.mass')):.3g} kg): critical yaw damper "  # type: ignore[arg-type]
          + ", ".join(f"{v:.0f}: " + ("unreachable" if p.critical_value is None
                                       else f"{p.critical_value:.0f}")
                      for v, p in zip(SPEEDS, found, strict=True)))
    somieski = load_config(ROOT / "examples" / "somieski_nlg.toml").model
    print(f"\nSomieski: V_0 = {regime_speed(somieski):.4g} m/s")


if __name__ == "__main__":
    main()
