"""``lgdyn graph``: the block diagram as text, JSON and a figure."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from lgdyn.cli.main import main
from lgdyn.io import load_config
from lgdyn.plotting.graph import Arrow, diagram_arrows, diagram_columns

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
BLOCKS = EXAMPLES / "somieski_blocks.toml"


def test_somieski_diagram_in_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["graph", str(BLOCKS), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["evaluation_order"] == ["run", "gear", "tire"]
    assert data["blocks"]["gear"] == {"type": "torsion", "column": 1,
                                      "states": ["yaw", "yaw_rate"]}
    assert data["blocks"]["tire"]["column"] == 2
    wires = {(w["from"], w["to"]): (w["automatic"], w["flow"]) for w in data["wires"]}
    assert wires[("gear.contact.vy", "tire.contact.vy")] == (False, False)
    assert wires[("tire.contact.fy", "gear.contact.fy")] == (False, True)
    assert wires[("run.speed", "tire.speed")] == (True, False)
    assert data["written"] == [] and data["mounts"] == []


def test_the_template_form_draws_its_expansion(capsys: pytest.CaptureFixture[str]) -> None:
    """The dual-wheel gear on the fuselage: the template's blocks, the mount, and the
    tires' loads summed by the corotation element."""
    assert main(["graph", str(EXAMPLES / "dual_wheel_fuselage.toml")]) == 0
    text = capsys.readouterr().out.splitlines()
    assert "  gear mounted on fuselage" in text
    assert "   + tire_left -> dual_wheels: left.fy, left.mz" in text
    assert "  *  run -> tire_right: speed" in text
    assert text[-1] == "wrote nothing (give --out or --png)"


def test_arrows_group_wires_by_kind() -> None:
    diagram = load_config(BLOCKS).model.diagram()
    arrows = {(a.source, a.target): a for a in diagram_arrows(diagram)}
    assert arrows[("tire", "gear")] == Arrow("tire", "gear", (("contact.fy", "contact.fy"),
                                                             ("contact.mz", "contact.mz")),
                                             automatic=False, flow=True)
    assert arrows[("tire", "gear")].label == "contact.{fy, mz}"
    assert arrows[("run", "tire")].label == "speed"
    assert diagram_columns(diagram) == {"run": 0, "gear": 1, "tire": 2}
    ported = Arrow("axle", "tire_left", (("left.vy", "contact.vy"),), False, False)
    assert ported.label == "left \u2192 contact.vy"


def test_the_figure_is_written(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "diagram.png"
    assert main(["graph", str(BLOCKS), "--png", str(path)]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == f"wrote {path}"
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["graph", str(BLOCKS), "--png", str(tmp_path / "diagram.txt")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("lgdyn: error: --png: cannot write a figure")
