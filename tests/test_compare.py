"""The theory list of ``lgdyn compare`` and ``lgdyn study``: what each theory is fed."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from lgdyn.analysis.compare import theory_tires
from lgdyn.analysis.studies import kinematic_shimmy, massless_roots, wheel_without_caster
from lgdyn.components.tires.conversion import string_stiffnesses
from lgdyn.io import load_config
from lgdyn.system import GearModel
from lgdyn.system.transfer import port_transfer

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
C_B, L, H = 4e5, 0.25, 0.1


def test_the_slip_theory_has_no_aligning_moment() -> None:
    # Seed 003, Figure 3.3: the slip theory's soil reactions are lambda_1 = inf . 0 and
    # M_zeta = 0.  Its moment transfer is zero at every s, its side force the string's
    # cornering stiffness times the slip angle.
    slip = theory_tires(C_B, L, H, ["slip"])["slip"]
    s = np.array([0.0, 3.0j, -2.0 + 40.0j])
    transfer = port_transfer(slip.ports(30.0), s)
    assert np.all(transfer[..., 1, :] == 0.0)
    cornering = float(string_stiffnesses(C_B, L, H)["cornering_stiffness"])
    np.testing.assert_allclose(transfer[..., 0, 1], cornering, rtol=1e-15)
    np.testing.assert_allclose(transfer[..., 0, 0], -cornering * s / 30.0, rtol=1e-15)


def test_kinematic_slip_theory_matches_its_closed_form() -> None:
    # Massless swivel on the slip theory (no aligning moment): c_y y = F, c_gamma psi =
    # -a_R F, F = C_F (psi - y_c'/V) with y_c = y - a_R psi give one root,
    #   s = -V (1/C_F + a_R/c_gamma) / (1/c_y + a_R^2/c_gamma),
    # unstable exactly when a_R < -c_gamma/C_F.  With the string's aligning stiffness (the
    # old input) the arm would be a_R + C_M/C_F and the boundary would move.
    model = load_config(EXAMPLES / "sperling_studies.toml").model
    gear = model.gear
    c_y = float(gear.lateral_stiffness)  # type: ignore[attr-defined]
    c_f = float(string_stiffnesses(C_B, L, H)["cornering_stiffness"])
    slip = theory_tires(C_B, L, H, ["slip"])["slip"]
    for caster, yaw_stiffness, speed in ((0.1, 5e4, 1.0), (-0.2, 1e3, 7.0), (-0.05, 2e4, 3.0)):
        point = dataclasses.replace(gear, caster=caster, yaw_stiffness=yaw_stiffness)
        roots = massless_roots(GearModel(gear=point, tire=slip), speed)
        expected = (-speed * (1.0 / c_f + caster / yaw_stiffness)
                    / (1.0 / c_y + caster**2 / yaw_stiffness))
        assert roots.size == 1 and abs(roots[0] - expected) < 1e-10 * abs(expected)
    # The study's grid (the CLI's default) then splits along a_R/L = -(c_gamma/(c_y L^2))
    # (c_y L / C_F): measured 86.8 % stable (90.8 % with the aligning stiffness fed in).
    caster_ratio = np.linspace(-1.0, 2.0, 31)
    stiffness_ratio = np.geomspace(0.01, 10.0, 31)
    study = kinematic_shimmy(model, caster_ratio, stiffness_ratio, ["slip"])
    boundary = -stiffness_ratio[None, :] * c_y * L / c_f
    np.testing.assert_array_equal(study.stable[0], caster_ratio[:, None] > boundary)
    assert abs(study.stable[0].mean() - 0.8678) < 1e-4


def test_without_caster_the_slip_theory_leaves_the_yaw_undamped() -> None:
    # a_R = a_M = 0 and M_zeta = 0: the side force has no arm about G and the yaw no
    # inertial coupling, so the yaw oscillates undamped: the largest growth rate is 0 at
    # every grid point (fed the aligning stiffness it was unstable on 32.5 % of the grid).
    model = load_config(EXAMPLES / "sperling_studies.toml").model
    study = wheel_without_caster(model, np.linspace(0.05, 3.0, 12), np.linspace(0.05, 5.0, 12),
                                 ["slip"])
    assert np.all(np.abs(study.growth) < 1e-12)
