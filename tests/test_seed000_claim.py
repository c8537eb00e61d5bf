"""Seed 000's claim: "in many cases the Moreland model is slightly more unstable than
the von Schlippe-Dietrich model" (after eq 21), tested on Somieski's fork.

The Moreland tire is built from the von Schlippe-Dietrich one by eqs 20-21
(:func:`lgdyn.components.tires.conversion.moreland_from_schlippe`); "more
unstable" is read as "needs a larger torsional damper to be neutrally stable"
(the eigen criterion, damping ratio 0).  Measured on
``examples/schlippe_nlg.toml`` with C_L = 200 N s/m and the delay as its
[8/8] Pade approximant (its roots match the exact delay's to 1e-11):

    speed [m/s]          20      40      80     120
    VSD  [N m s/rad]    0.00    4.07   35.06   34.67
    Moreland            11.45  21.45   29.75   29.31

So the claim holds in the middle of the speed range, where Moreland is the
conservative model by a wide margin, and fails at high speed, where seed 000
derived the equivalence: there Moreland needs about 15 % less damping.  The
tests pin both findings, so a change in either model shows.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from lgdyn.analysis.critical_damping import critical_damping
from lgdyn.components.tires import Moreland, Schlippe
from lgdyn.components.tires.conversion import moreland_from_schlippe
from lgdyn.io import load_config
from lgdyn.system import GearModel

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "schlippe_nlg.toml"
SPEEDS = np.array([20.0, 40.0, 80.0, 120.0])


def _pair() -> tuple[GearModel, GearModel]:
    base = load_config(EXAMPLE).model
    vsd = dataclasses.replace(base.tire, lateral_damping=200.0, pade_order=8.0)
    assert isinstance(vsd, Schlippe)
    moreland = Moreland(**moreland_from_schlippe(  # type: ignore[arg-type]
        vsd.lateral_stiffness, vsd.lateral_damping, vsd.relaxation_length,
        vsd.half_contact_length, vsd.torsional_stiffness, vsd.torsional_damping,
        vsd.decay_constant))
    return GearModel(gear=base.gear, tire=vsd), GearModel(gear=base.gear, tire=moreland)


def test_equivalent_moreland_has_the_same_steady_cornering_stiffness() -> None:
    vsd, moreland = _pair()
    tire = vsd.tire
    assert isinstance(tire, Schlippe) and isinstance(moreland.tire, Moreland)
    cornering = tire.lateral_stiffness * (tire.relaxation_length + tire.half_contact_length)
    assert abs(1.0 / moreland.tire.yaw_coefficient - cornering) < 1e-9 * cornering


def test_moreland_is_more_unstable_at_moderate_speed_but_not_at_high_speed() -> None:
    vsd, moreland = _pair()
    need_vsd = critical_damping(vsd, "gear.torsional_damping", SPEEDS,
                                target_damping_ratio=0.0).values
    need_moreland = critical_damping(moreland, "gear.torsional_damping", SPEEDS,
                                     target_damping_ratio=0.0).values
    # 20 and 40 m/s: Moreland needs more damping (measured 11.5 vs 0, 21.5 vs 4.1).
    assert np.all(need_moreland[:2] > need_vsd[:2] + 5.0)
    # 80 and 120 m/s: it needs 10-20 % less (measured 29.8 vs 35.1, 29.3 vs 34.7).
    ratio = need_moreland[2:] / need_vsd[2:]
    assert np.all((ratio > 0.8) & (ratio < 0.9))
