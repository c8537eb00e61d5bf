"""Model checks: static deflection and structural frequencies against closed forms."""

from __future__ import annotations

import math
import textwrap

import pytest

from lgdyn import ParameterError
from lgdyn.analysis.model_check import (
    CheckCase,
    model_check,
    static_deflection,
    structural_frequencies,
)
from lgdyn.cli.main import main
from tests.conftest import somieski, swivel


def test_static_deflection_closed_forms() -> None:
    # Swivel: y = F/c_y and psi = -a_R F / c_psi, so y_c = y - a_R psi = F/c_y + a_R^2 F/c_psi.
    result = static_deflection(swivel(), lateral_force=1000.0)
    assert result["yaw"] == pytest.approx(-0.25 * 1000.0 / 5e3, rel=1e-12)
    assert result["contact_lateral"] == pytest.approx(1000 / 2e5 + 0.25**2 * 1000 / 5e3,
                                                      rel=1e-12)
    torsion = static_deflection(somieski(), yaw_moment=100.0)
    assert torsion["yaw"] == pytest.approx(100.0 / 1e5, rel=1e-12)
    with pytest.raises(ParameterError, match="zero stiffness"):
        static_deflection(swivel(yaw_stiffness=0.0), lateral_force=1.0)


def test_structural_frequencies_closed_forms() -> None:
    frequencies, _ = structural_frequencies(somieski())
    assert frequencies == pytest.approx([math.sqrt(1e5 / 1.0) / (2 * math.pi)], rel=1e-12)
    # Swivel with the CG at G: the modes decouple into sqrt(c_y/m) and sqrt(c_psi/(m i^2)).
    frequencies, _ = structural_frequencies(swivel(cg_offset=0.0))
    expected = sorted([math.sqrt(2e5 / 60) / (2 * math.pi),
                       math.sqrt(5e3 / (60 * 0.12**2)) / (2 * math.pi)])
    assert frequencies == pytest.approx(expected, rel=1e-12)


def test_model_check_table() -> None:
    f0 = math.sqrt(1e5) / (2 * math.pi)
    result = model_check(somieski(), [
        CheckCase(label="free", kind="modal", quantity="mode 1", test=f0 * 1.05),
        CheckCase(label="stiffer", kind="modal", quantity="mode 1", test=f0,
                  changes={"gear.torsional_stiffness": 4e5}),
        CheckCase(label="twist", kind="static", quantity="yaw", test=1e-3, yaw_moment=100.0),
    ])
    errors = [row.error_percent for row in result.rows]
    assert errors == pytest.approx([100 * (1 / 1.05 - 1), 100.0, 0.0], abs=1e-9)
    assert "error" in result.to_text()


def test_check_command(tmp_path, capsys) -> None:
    config = tmp_path / "gear.toml"
    config.write_text(textwrap.dedent("""
        [gear]
        type = "swivel"
        mass = "60 kg"
        radius_of_gyration = "0.12 m"
        cg_offset = "0.10 m"
        caster = "0.25 m"
        lateral_stiffness = "2e5 N/m"
        yaw_stiffness = "5000 N*m/rad"
        [tire]
        type = "rigid"
        [[check]]
        label = "stroke 345 mm"
        kind = "static"
        quantity = "contact_lateral"
        lateral_force = "1 kN"
        test = "17.9 mm"
        [[check]]
        label = "stroke 0 mm"
        kind = "modal"
        quantity = "mode 1"
        test = "5 Hz"
        set = { "gear.lateral_stiffness" = "1.5e5 N/m" }
    """))
    assert main(["check", str(config), "--json"]) == 0
    rows = __import__("json").loads(capsys.readouterr().out)["checks"]
    assert rows[0]["model"] == pytest.approx(1000 / 2e5 + 0.25**2 * 1000 / 5e3)
    assert rows[0]["test"] == pytest.approx(0.0179)
    assert rows[1]["unit"] == "Hz"
    bad = tmp_path / "bad.toml"
    bad.write_text(config.read_text().replace('test = "5 Hz"', 'test = "5 kg"'))
    assert main(["check", str(bad)]) == 2
