"""Sperling's computational studies: kinematic shimmy and the wheel without caster."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from lgdyn.analysis.spectrum import spectrum
from lgdyn.analysis.studies import kinematic_shimmy, massless_roots, wheel_without_caster
from lgdyn.cli.main import main
from lgdyn.components.tires import Relaxation, Rigid
from lgdyn.core.errors import ParameterError
from lgdyn.io import load_config
from lgdyn.system import GearModel

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "sperling_studies.toml"


def test_massless_rigid_wheel_has_the_closed_form_root() -> None:
    # Massless swivel on the rigid wheel: c_y y = lambda, c_gamma psi = -a_R lambda and
    # y' - a_R psi' - V psi = 0 give s = -V a_R c_y / (c_gamma + a_R^2 c_y).
    gear = load_config(EXAMPLE).model.gear
    for caster, yaw_stiffness, speed in ((0.1, 5e4, 1.0), (-0.2, 1e3, 7.0), (0.3, 2e5, 30.0)):
        point = dataclasses.replace(gear, caster=caster, yaw_stiffness=yaw_stiffness)
        roots = massless_roots(GearModel(gear=point, tire=Rigid()), speed)
        c_y = float(gear.lateral_stiffness)  # type: ignore[attr-defined]
        expected = -speed * caster * c_y / (yaw_stiffness + caster**2 * c_y)
        assert roots.size == 1 and abs(roots[0] - expected) < 1e-12 * abs(expected)


def test_massless_roots_are_the_limit_of_vanishing_mass() -> None:
    gear = dataclasses.replace(load_config(EXAMPLE).model.gear, lateral_damping=200.0)
    tire = Relaxation(cornering_stiffness=9.8e4, aligning_stiffness=7e3, relaxation_length=0.25,
                      half_contact_length=0.1)
    kinematic = massless_roots(GearModel(gear=gear, tire=tire), 5.0)
    gaps = []
    for scale in (1e-4, 1e-6):
        light = dataclasses.replace(gear, mass=float(gear.mass) * scale)  # type: ignore[attr-defined]
        roots = spectrum(GearModel(gear=light, tire=tire).linearise(5.0))
        gaps.append(max(np.min(np.abs(roots - r)) / abs(r) for r in kinematic))
    # The slow roots converge, about like the mass (measured 0.26, then 1.6e-3); the
    # mass's own fast roots leave for infinity (and here stay unstable: docs/analyses.md).
    assert gaps[1] < 0.02 * gaps[0] and gaps[1] < 5e-3


def test_wheel_without_caster_is_dimensionally_consistent() -> None:
    # Four times the mass and inertia halve omega_y; at the same Omega and V/(omega_y L)
    # every theory's s/omega_y is unchanged.
    model = load_config(EXAMPLE).model
    heavy = dataclasses.replace(model, gear=dataclasses.replace(
        model.gear, mass=4.0 * float(model.gear.mass)))  # type: ignore[attr-defined]
    omega, speed = np.array([0.3, 1.0, 2.5]), np.array([0.2, 1.0, 3.0])
    a = wheel_without_caster(model, omega, speed)
    b = wheel_without_caster(heavy, omega, speed)
    np.testing.assert_allclose(a.growth, b.growth, rtol=1e-7, atol=1e-9)
    # The rigid wheel without caster is neutral: its yaw does not couple to the path.
    rigid = a.growth[a.names.index("rigid")]
    assert np.all(np.abs(rigid) < 1e-6)


def test_kinematic_study_is_speed_independent_and_rigid_matches_its_sign_rule() -> None:
    model = load_config(EXAMPLE).model
    caster, stiffness = np.array([-0.4, 0.2, 1.0]), np.array([0.05, 1.0])
    slow = kinematic_shimmy(model, caster, stiffness, speed=1.0)
    fast = kinematic_shimmy(model, caster, stiffness, speed=40.0)
    np.testing.assert_allclose(slow.growth, fast.growth, rtol=1e-6, atol=1e-9)
    rigid = slow.stable[slow.names.index("rigid")]
    assert np.array_equal(rigid, np.broadcast_to((caster > 0)[:, None], rigid.shape))
    data = slow.to_xarray()
    assert data["growth_rate"].dims == ("theory", "caster_ratio", "stiffness_ratio")


def test_cli_study_writes_figure_and_netcdf(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    png, out = tmp_path / "z.png", tmp_path / "z.nc"
    assert main(["study", str(EXAMPLE), "--kind", "zero-caster", "--x", "0.2:2:6",
                 "--y", "0.2:3:6", "--theories", "rigid,relaxation,string", "--png", str(png),
                 "--out", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [t["name"] for t in data["theories"]] == ["rigid", "relaxation", "string"]
    assert png.stat().st_size > 10_000 and out.stat().st_size > 0


def test_studies_need_the_swivel_and_string_parameters() -> None:
    model = load_config(EXAMPLE).model
    with pytest.raises(ParameterError, match=r"tire\.type"):
        wheel_without_caster(dataclasses.replace(model, tire=Rigid()), np.ones(2), np.ones(2))
    nose = load_config(EXAMPLE.parent / "string_nlg.toml").model
    with pytest.raises(ParameterError, match=r"gear\.type"):
        kinematic_shimmy(nose, np.ones(2), np.ones(2))


def test_an_undetermined_massless_gear_is_reported_not_called_stable() -> None:
    # A massless swivel without springs on the rigid wheel: its equations read
    # 0 = lambda and 0 = -a_R lambda, and the rolling constraint alone cannot fix
    # both coordinates, so det(A - s E) vanishes for every s.
    config = load_config(EXAMPLE)
    gear = dataclasses.replace(config.model.gear, yaw_stiffness=0.0, lateral_stiffness=0.0)
    with pytest.raises(ParameterError, match="undetermined"):
        massless_roots(GearModel(gear=gear, tire=Rigid()), 5.0)
