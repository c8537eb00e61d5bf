"""The command-line contract: JSON keys, files, and exit status 2 on bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr

from lgdyn.cli.main import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
NLG = str(EXAMPLES / "somieski_nlg.toml")
SWIVEL = str(EXAMPLES / "sperling_swivel.toml")


def run_json(capsys, *argv: str) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_eig_json_contract(capsys) -> None:
    data = run_json(capsys, "eig", NLG, "--speed", "80")
    assert set(data) >= {"speed", "eigenvalues", "modes", "stable"}
    assert data["speed"] == 80.0
    assert len(data["eigenvalues"]) == 3
    mode = data["modes"][0]
    assert set(mode) >= {"frequency_hz", "damping_ratio", "growth_rate", "shape"}
    assert set(mode["shape"]) == {"gear.yaw", "gear.yaw_rate", "tire.deflection"}
    assert mode["growth_rate"] == pytest.approx(-0.678, abs=5e-4)
    assert mode["frequency_hz"] == pytest.approx(337.343 / (2 * 3.141592653589793), abs=1e-4)
    assert data["stable"] is True


def test_eig_speed_in_knots_and_overrides(capsys) -> None:
    data = run_json(capsys, "eig", NLG, "--speed", "155.5 kn", "--set",
                    "gear.torsional_damping=0")
    assert data["speed"] == pytest.approx(155.5 * 1852 / 3600)
    assert data["stable"] is False


def test_critical_speed_json_contract(capsys) -> None:
    data = run_json(capsys, "critical-speed", NLG, "--speeds", "1:100", "--set",
                    "gear.torsional_damping=0")
    assert len(data["crossings"]) == 1
    crossing = data["crossings"][0]
    assert set(crossing) >= {"speed", "frequency_hz", "direction"}
    assert crossing["direction"] == "destabilising"


def test_critical_damping_json_contract(capsys) -> None:
    data = run_json(capsys, "critical-damping", NLG, "--param", "gear.torsional_damping",
                    "--speeds", "10:80:4")
    assert data["param"] == "gear.torsional_damping"
    assert [p["speed"] for p in data["points"]] == pytest.approx([10, 100 / 3, 170 / 3, 80])
    assert all("critical_value" in p for p in data["points"])


def test_map_writes_netcdf_and_png(tmp_path: Path, capsys) -> None:
    nc, png = tmp_path / "m.nc", tmp_path / "m.png"
    assert main(["map", NLG, "--x", "speed=5:80:30", "--y", "gear.caster=2 cm:20 cm:20",
                 "--out", str(nc), "--png", str(png)]) == 0
    assert png.stat().st_size > 10_000
    with xr.open_dataset(nc, engine="scipy") as ds:
        assert ds["min_damping_ratio"].shape == (30, 20)
        assert ds["gear.caster"].values[-1] == pytest.approx(0.2)
        assert json.loads(ds.attrs["config"])["gear"]["caster"] == 0.1


def test_swivel_example_and_root_locus(tmp_path: Path, capsys) -> None:
    assert main(["eig", SWIVEL]) == 0
    assert "eigenvalues at" in capsys.readouterr().out
    assert main(["root-locus", SWIVEL, "--speeds", "1:60:20", "--png",
                 str(tmp_path / "r.png"), "--out", str(tmp_path / "r.nc")]) == 0
    assert (tmp_path / "r.png").exists() and (tmp_path / "r.nc").exists()


@pytest.mark.parametrize("argv, key", [
    (["eig", NLG, "--speed", "-3"], "--speed"),
    (["eig", NLG, "--speed", "80 kg"], "--speed"),
    (["eig", NLG, "--set", "gear.yaw_inertia=-1"], "gear.yaw_inertia"),
    (["eig", NLG, "--set", "gear.mass=3"], "gear.mass"),
    (["critical-speed", NLG, "--speeds", "80:5"], "--speeds"),
    (["critical-speed", NLG, "--speeds", "5:5"], "--speeds"),
    (["map", NLG, "--x", "speed=5:80:3", "--y", "gear.bogus=0:1:3"], "gear.bogus"),
    (["map", NLG, "--x", "speed=5:80:3", "--y", "gear.caster=1:0:3"], "gear.caster"),
    (["critical-damping", NLG, "--param", "gear.caster", "--speeds", "5:80:3"], "gear.caster"),
    (["eig", "/nonexistent.toml"], "/nonexistent.toml"),
    (["eig"], "config"),
    (["frobnicate", NLG], "frobnicate"),
])
def test_bad_input_exits_2_with_one_line(argv: list[str], key: str, capsys) -> None:
    try:
        code = main(argv)
    except SystemExit as info:  # argparse's own usage errors
        code = info.code
    assert code == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert len(err.splitlines()) == 1
    assert "Traceback" not in err
    assert key in err
    assert captured.out == ""


def test_a_long_relaxation_length_is_valid_input(capsys) -> None:
    # 3 m is long for a tire but physical: an answer, not an error, and the value is used.
    data = run_json(capsys, "eig", NLG, "--set", "tire.relaxation_length=3")
    assert capsys.readouterr().err == ""
    base = run_json(capsys, "eig", NLG)
    assert data["eigenvalues"] != base["eigenvalues"]


def test_console_script_shows_no_traceback() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "lgdyn.cli.main", "eig", NLG, "--set", "gear.caster=3 kg"],
        capture_output=True, text=True, check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().startswith("lgdyn: error: gear.caster:")
    assert "Traceback" not in proc.stderr


def test_simulate_json_contract(tmp_path: Path, capsys) -> None:
    nc, png = tmp_path / "h.nc", tmp_path / "h.png"
    data = run_json(capsys, "simulate", NLG, "--t-end", "200 ms", "--initial", "gear.yaw=3 deg",
                    "--out", str(nc), "--png", str(png))
    assert set(data) >= {"status", "frequency_hz", "peak_amplitudes", "steady_amplitude"}
    assert data["status"] == "ok"
    assert data["frequency_hz"] == pytest.approx(53.69, rel=1e-3)  # 337.34 rad/s / 2 pi
    assert set(data["peak_amplitudes"]) == {"gear.yaw", "gear.yaw_rate", "tire.deflection",
                                            "tire.side_force", "tire.aligning_moment"}
    assert 0.0 < data["steady_amplitude"]["gear.yaw"] < 3 * 3.14159 / 180
    assert nc.exists() and png.exists()


def test_critical_damping_decay_method(capsys) -> None:
    data = run_json(capsys, "critical-damping", NLG, "--param", "gear.torsional_damping",
                    "--speeds", "20:60:2", "--method", "decay")
    assert data["method"] == "decay"
    assert [p["status"] for p in data["points"]] == ["found", "found"]
    # On this linear single-mode gear the decay criterion (3 periods to a quarter) and the
    # eigen criterion meet at the same damper (tests/test_decay.py: within 1 %, measured
    # 0.3 %), an independent reference for the decay method's numbers.
    eigen = run_json(capsys, "critical-damping", NLG, "--param", "gear.torsional_damping",
                     "--speeds", "20:60:2")
    for decay_point, eigen_point in zip(data["points"], eigen["points"], strict=True):
        assert decay_point["critical_value"] == pytest.approx(eigen_point["critical_value"],
                                                              rel=0.01)
    assert main(["critical-damping", NLG, "--param", "gear.torsional_damping", "--speeds",
                 "20:60:2", "--method", "decay", "--initial", "gear.bogus=1"]) == 2


def test_every_example_loads_and_solves() -> None:
    import numpy as np

    from lgdyn import eigen_analysis
    from lgdyn.io import load_config

    for path in sorted(EXAMPLES.glob("*.toml")):
        if path.name.startswith(("drop_test", "polytropic_tire", "rough_runway")):
            continue  # a drop test's tables (`lgdyn drop`), a tire alone (`lgdyn tire-curve`),
            # a rolling gear's tables (`lgdyn runway`)
        config = load_config(path)
        speed = config.speed or 10.0
        result = eigen_analysis(config.model, speed)
        assert result.eigenvalues.size > 0, path
        assert np.all(np.isfinite(result.eigenvalues)), path
        if result.root_errors is not None:  # exact roots: certified by Newton
            assert result.root_errors.max() < 1e-8, path
            continue
        system = config.model.linearise(speed)
        if system.constraint_count:
            continue  # the shapes live on the constraint's reduced coordinates
        # Each eigenpair solves A v = s v: a check independent of how it was found.
        matrix = system.matrix
        for value, vector in zip(result.eigenvalues, result.shapes.T, strict=True):
            residual = np.linalg.norm(matrix @ vector - value * vector)
            assert residual <= 1e-9 * np.linalg.norm(matrix) * np.linalg.norm(vector), path


def test_compare_json_contract(tmp_path: Path, capsys) -> None:
    data = run_json(capsys, "compare", str(EXAMPLES / "string_nlg.toml"), "--speeds", "2:100",
                    "--png", str(tmp_path / "c.png"), "--yaw-response", str(tmp_path / "y.png"))
    assert (tmp_path / "y.png").stat().st_size > 10_000
    names = [t["name"] for t in data["theories"]]
    assert names[0] == "rigid" and "schlippe" in names and "pacejka_ii" in names
    for theory in data["theories"]:
        assert set(theory) >= {"name", "crossings", "min_damping_ratio"}
        for crossing in theory["crossings"]:
            assert set(crossing) >= {"speed", "frequency_hz", "direction"}
    by_name = {t["name"]: t for t in data["theories"]}
    # Pacejka II is the relaxation model with the string's stiffnesses (seed 003 eq 3.9),
    # and the curvature theory has the improved Moreland form (Figure 3.10).
    assert by_name["pacejka_ii"]["crossings"] == by_name["relaxation"]["crossings"]
    assert by_name["curvature"]["min_damping_ratio"] == pytest.approx(
        by_name["improved_moreland"]["min_damping_ratio"], rel=1e-9)
    assert (tmp_path / "c.png").exists()
    # A rigid wheel gives no string parameters (a relaxation tire does: tests/test_compare.py).
    assert main(["compare", str(EXAMPLES / "with_checks.toml"), "--speeds", "2:100"]) == 2
