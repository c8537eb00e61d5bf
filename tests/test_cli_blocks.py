"""``lgdyn blocks``: every block type with its signals, parameters and source."""

from __future__ import annotations

import json

import pytest

from lgdyn.cli.main import main
from lgdyn.components import block_types


def run_json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:
    assert main(["blocks", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_every_block_type_is_listed(capsys: pytest.CaptureFixture[str]) -> None:
    data = run_json(capsys)
    assert list(data) == list(block_types())
    assert {"torsion", "relaxation", "constant_speed", "forward_motion", "schlippe"} <= set(data)
    assert all(entry["source"] for entry in data.values())
    assert main(["blocks"]) == 0
    text = capsys.readouterr().out
    assert text.count("  source: ") == len(block_types())
    assert "seed 00" not in text.lower()  # the papers by name, not by file
    assert "  source: Somieski (1997); steering laws Feng et al. (2014) eqs 8-10" in text


def test_one_type_in_json(capsys: pytest.CaptureFixture[str]) -> None:
    torsion = run_json(capsys, "torsion")
    assert [s["name"] for s in torsion["states"]] == ["yaw", "yaw_rate"]
    assert torsion["states"][0]["unit"] == "rad"
    inputs = {s["name"]: s for s in torsion["inputs"]}
    assert inputs["contact.fy"]["kind"] == "flow" and inputs["contact.fy"]["default"] is None
    assert inputs["speed"] == {"name": "speed", "unit": "m/s", "kind": "potential",
                               "default": None, "description": "forward speed over the runway"}
    assert inputs["distance"]["default"] == 0.0
    assert "contact.vy" in [s["name"] for s in torsion["outputs"]]
    assert torsion["parameters"]["caster"] == {
        "unit": "m", "bound": "of either sign", "description":
        "strut axis to contact centre, positive aft", "symbol": "e", "optional": False,
        "default": None, "required": True}
    assert torsion["parameters"]["friction_smoothing_rate"]["default"] == 0.001
    assert torsion["settings"]["kinematics"]["choices"] == ["small_angle", "large_angle"]
    relaxation = run_json(capsys, "relaxation")
    assert relaxation["options"]["side_force_law"]["default"] == "linear"


def test_instance_dependent_signals_are_the_default_instance(
        capsys: pytest.CaptureFixture[str]) -> None:
    """Schlippe's Pade filter has pade_order states: 4 by default."""
    schlippe = run_json(capsys, "schlippe")
    assert schlippe["parameters"]["pade_order"]["default"] == 4
    assert schlippe["states"][1] == {
        "name": "delay", "unit": "m", "size": 4,
        "description": "states of the footprint delay's Pade filter"}
    assert schlippe["signals_from"] == "the default instance"
    assert main(["blocks", "schlippe"]) == 0
    assert "    delay [m] vector of 4: " in capsys.readouterr().out


def test_an_unknown_type_is_one_line_and_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["blocks", "tyre"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0] == ("lgdyn: error: TYPE: unknown block type 'tyre'; choose one of "
                      + ", ".join(block_types()))


def test_a_fuselage_lists_its_mode_tables(capsys: pytest.CaptureFixture[str]) -> None:
    fuselage = run_json(capsys, "fuselage")
    modes = fuselage["nested"]["modes"]
    assert modes["type"] == "fuselage_mode"
    assert modes["parameters"]["modal_mass"]["unit"] == "kg"
    assert modes["parameters"]["shape_yaw"]["default"] == 0.0
    assert run_json(capsys, "torsion")["nested"] == {}
