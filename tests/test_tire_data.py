"""Seed 000's tire parameter list: validation, estimates, and every model reading it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from lgdyn.analysis.eigen import eigen_analysis
from lgdyn.cli.main import main
from lgdyn.components.tires import Moreland, Schlippe
from lgdyn.components.tires.conversion import vsd_cornering_stiffness
from lgdyn.components.tires.data import FROM_DATA, TireData, tire_parameters
from lgdyn.core.errors import ParameterError
from lgdyn.io import load_config
from lgdyn.io.config import parse_config

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "tire_data_nlg.toml"


def test_seed_000_estimates() -> None:
    data = TireData(mass=45.0, unloaded_radius=0.42, vertical_deflection=0.06,
                    fore_aft_stiffness=8e5, vertical_stiffness=1.2e6)
    full, sources = data.estimated()
    assert full.rolling_radius == pytest.approx(0.42 - 0.02, rel=1e-15)
    assert full.loaded_radius == pytest.approx(0.36, rel=1e-15)
    assert full.bead_mass == pytest.approx(13.5, rel=1e-15)
    assert full.radial_loss_factor == full.diametral_loss_factor == 0.15
    assert full.radial_stiffness == pytest.approx(1e6, rel=1e-15)
    assert set(sources) >= {"rolling_radius", "bead_mass", "radial_stiffness"}
    assert full.lateral_stiffness is None  # nothing to estimate it from


def test_eqs_20_21_run_both_ways() -> None:
    vsd = TireData(lateral_stiffness=6e5, lateral_damping=200.0, relaxation_length=0.2,
                   decay_constant=0.9, half_contact_length=0.1)
    full, _ = vsd.estimated()
    assert 1.0 / full.yaw_coefficient == pytest.approx(  # type: ignore[operator]
        vsd_cornering_stiffness(6e5, 0.2, 0.1, 0.9), rel=1e-13)
    assert full.yaw_time_constant == pytest.approx(200.0 / 6e5, rel=1e-15)
    moreland = TireData(lateral_stiffness=6e5, yaw_coefficient=full.yaw_coefficient,
                        yaw_time_constant=full.yaw_time_constant, decay_constant=0.9,
                        half_contact_length=0.1)
    back, sources = moreland.estimated()
    assert back.relaxation_length == pytest.approx(0.2, rel=1e-12)
    assert back.lateral_damping == pytest.approx(200.0, rel=1e-12)
    assert "relaxation_length" in sources


def test_every_model_reads_the_set_with_the_same_steady_cornering() -> None:
    data = TireData(lateral_stiffness=6e5, lateral_damping=200.0, torsional_stiffness=1.8e4,
                    relaxation_length=0.2, half_contact_length=0.1)
    cornering = 6e5 * (0.2 + 0.1)  # eq 20 with a_1 = 1 (estimated)
    for kind in FROM_DATA:
        values = tire_parameters(data, kind)
        if kind == "moreland":
            assert 1.0 / values["yaw_coefficient"] == pytest.approx(cornering, rel=1e-12)
        elif kind == "relaxation":
            assert values["cornering_stiffness"] == pytest.approx(cornering, rel=1e-12)
        elif kind == "schlippe":
            assert Schlippe(**values).lateral_stiffness == 6e5
        else:  # the string family: K_1 = 2 c_B (L + h), C_Falpha = 2 c_B (L + h)^2
            c_b = values["foundation_stiffness"]
            assert 2 * c_b * (0.2 + 0.1) ** 2 == pytest.approx(cornering, rel=1e-12)
    assert Moreland(**tire_parameters(data, "moreland")).torsional_stiffness == 1.8e4


def test_config_fills_the_tire_from_the_data_and_explicit_keys_win() -> None:
    config = load_config(EXAMPLE)
    tire = config.model.tire
    assert isinstance(tire, Schlippe) and tire.decay_constant == 0.9 and tire.pade_order == 6
    assert config.si["tire_data"]["estimated"]["yaw_coefficient"].startswith("seed 000 eq 20")
    assert eigen_analysis(config.model, 60.0).stable


def test_missing_data_and_bad_keys_name_the_key() -> None:
    base = {"gear": {"type": "torsion", "yaw_inertia": "1 kg*m^2",
                     "torsional_stiffness": "1e5 N*m/rad", "caster": "0.1 m"},
            "tire": {"type": "moreland"}}
    with pytest.raises(ParameterError, match=r"tire_data\.lateral_stiffness"):
        parse_config({**base, "tire_data": {"mass": "40 kg"}})
    with pytest.raises(ParameterError, match=r"tire_data\.colour"):
        parse_config({**base, "tire_data": {"colour": 1}})
    with pytest.raises(ParameterError, match=r"tire_data\.mass"):
        parse_config({**base, "tire_data": {"mass": "-4 kg"}})
    with pytest.raises(ParameterError, match=r"tire\.type"):
        tire_parameters(TireData(), "rigid")


def test_cli_tire_data(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tire-data", str(EXAMPLE), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["models"]["moreland"]["yaw_coefficient"] > 0
    assert "unavailable" in out["models"]["string"]  # a_1 = 0.9 is not a string


def test_a_complete_tire_table_does_not_need_the_data() -> None:
    base = {"gear": {"type": "torsion", "yaw_inertia": "1 kg*m^2",
                     "torsional_stiffness": "1e5 N*m/rad", "caster": "0.1 m"},
            "tire": {"type": "moreland", "lateral_stiffness": "6e5 N/m",
                     "yaw_coefficient": "5e-6 rad/N", "yaw_time_constant": "3e-4 s",
                     "torsional_stiffness": "1.8e4 N*m/rad"},
            "tire_data": {"mass": "40 kg"}}
    tire = parse_config(base).model.tire
    assert isinstance(tire, Moreland) and tire.lateral_stiffness == 6e5
