"""Commands and options no test ran before (issue 8, section 8), each checked against
an independent reference or a property a wrong implementation would break."""

from __future__ import annotations

import itertools
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from lgdyn import critical_damping, critical_speeds, eigen_analysis
from lgdyn.cli.main import main
from lgdyn.io import load_config

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
NLG = str(EXAMPLES / "somieski_nlg.toml")
NONLINEAR = str(EXAMPLES / "somieski_nlg_nonlinear.toml")
STRING = str(EXAMPLES / "string_nlg.toml")
SCHLIPPE = str(EXAMPLES / "schlippe_nlg.toml")
DAMPER = "gear.torsional_damping"


def run_json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def least_damping_ratio(model, speed: float) -> float:  # type: ignore[no-untyped-def]
    return min(mode.damping_ratio for mode in eigen_analysis(model, speed).modes)


def error_line(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    try:
        code = main(argv)
    except SystemExit as exit_:
        code = exit_.code
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


# --- --version and nomenclature -------------------------------------------------------------

def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    from lgdyn import __version__

    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out == f"lgdyn {__version__}\n"
    assert re.fullmatch(r"\d+\.\d+\.\d+", __version__)


def test_nomenclature_prints_the_page_of_the_docs(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["nomenclature"]) == 0
    out = capsys.readouterr().out
    assert out == (ROOT / "docs" / "nomenclature.md").read_text()
    # Every parameter of Somieski's torsion gear is there, with its unit.
    for row in ("| `yaw_inertia` |", "| `torsional_stiffness` |", "| `caster` |"):
        assert row in out
    assert re.search(r"\| `caster` \| [^|]* \| m \|", out)


# --- critical-damping options ---------------------------------------------------------------

def test_critical_damping_meets_a_given_damping_ratio(
        capsys: pytest.CaptureFixture[str]) -> None:
    data = run_json(capsys, "critical-damping", NLG, "--param", DAMPER, "--speeds", "20:60:2",
                    "--damping-ratio", "0.1")
    assert data["target_damping_ratio"] == 0.1
    model = load_config(NLG).model
    for point in data["points"]:
        assert point["status"] == "found"
        tuned = model.with_values({DAMPER: point["critical_value"]})
        assert least_damping_ratio(tuned, point["speed"]) == pytest.approx(0.1, abs=1e-7)


def test_critical_damping_periods_and_ratio_set_the_target(
        capsys: pytest.CaptureFixture[str]) -> None:
    data = run_json(capsys, "critical-damping", NLG, "--param", DAMPER, "--speeds", "40:40.5:2",
                    "--periods", "2", "--amplitude-ratio", "0.5")
    delta = math.log(2.0) / 2.0  # logarithmic decrement per period
    assert data["target_damping_ratio"] == pytest.approx(
        delta / math.sqrt(4 * math.pi**2 + delta**2), rel=1e-12)


def test_critical_damping_upper_limit_makes_it_unreachable(
        capsys: pytest.CaptureFixture[str]) -> None:
    # The coefficient needed at 80 m/s is 102 N m s/rad (test_cli_edge): 1 is too little.
    data = run_json(capsys, "critical-damping", NLG, "--param", DAMPER, "--speeds", "60:80:2",
                    "--upper", "1 N*m*s/rad")
    assert [p["status"] for p in data["points"]] == ["unreachable", "unreachable"]
    assert [p["critical_value"] for p in data["points"]] == [None, None]
    assert main(["critical-damping", NLG, "--param", DAMPER, "--speeds", "60:80:2", "--upper",
                 "1 N*m*s/rad"]) == 0
    assert capsys.readouterr().out.count("unreachable") >= 2


def test_critical_damping_files_hold_the_printed_values(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    nc, png = tmp_path / "d.nc", tmp_path / "d.png"
    data = run_json(capsys, "critical-damping", NLG, "--param", DAMPER, "--speeds", "20:80:3",
                    "--out", str(nc), "--png", str(png))
    assert png.stat().st_size > 10_000
    with xr.open_dataset(nc, engine="scipy") as ds:
        assert ds["critical_value"].values == pytest.approx(
            [p["critical_value"] for p in data["points"]], rel=1e-15)
        assert ds["critical_value"].attrs["units"] == "N*m*s/rad"
        assert ds["status"].values.tolist() == ["found"] * 3


def test_critical_damping_eigen_rejects_decay_only_options(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert "--t-end" in error_line(capsys, ["critical-damping", NLG, "--param", DAMPER,
                                            "--speeds", "20:60:2", "--t-end", "1"])


# --- criterion-study ------------------------------------------------------------------------

def test_criterion_study_on_a_linear_damper_agrees_with_the_eigen_criterion(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # On Somieski's single-mode linear gear, the decay criterion on simulated runs and the
    # eigen criterion agree (0.3 % measured, docs/time_domain.md): two independent methods.
    out = tmp_path / "c.nc"
    study = run_json(capsys, "criterion-study", NLG, "--param", DAMPER, "--speeds", "20:60:2",
                     "--amplitudes", "3 deg", "--out", str(out))
    eigen = critical_damping(load_config(NLG).model, DAMPER, np.array([20.0, 60.0]))
    assert study["criterion"] == "decay"
    assert study["initial_amplitudes"] == pytest.approx([math.radians(3.0)])
    assert np.array(study["critical_values"])[0, 0] == pytest.approx(eigen.values, rel=1e-2)
    with xr.open_dataset(out, engine="scipy") as ds:
        assert ds["critical_value"].dims == ("initial_amplitude", "clearance_angle", "speed")
        assert ds["critical_value"].values[0, 0] == pytest.approx(
            study["critical_values"][0][0], rel=1e-15)
    assert main(["criterion-study", NLG, "--param", DAMPER, "--speeds", "20:60:2",
                 "--amplitudes", "3 deg"]) == 0
    text = capsys.readouterr().out
    assert re.search(r"^ +3 +0 +56\.\d+ +95\.\d+$", text, flags=re.M), text


# --- sensitivity ----------------------------------------------------------------------------

def test_sensitivity_of_critical_damping_matches_finite_differences(
        capsys: pytest.CaptureFixture[str]) -> None:
    data = run_json(capsys, "sensitivity", NLG, "--param", DAMPER, "--speeds", "20:80:2")
    first = data["critical_damping"][0]
    assert first["speed"] == 20.0
    model = load_config(NLG).model
    length = model.value("tire.relaxation_length")
    step = 1e-4
    values = [critical_damping(model.with_values({"tire.relaxation_length": length * f}),
                               DAMPER, np.array([20.0])).values[0]
              for f in (1 - step, 1 + step)]
    elasticity = (values[1] - values[0]) / (2 * step) / first["value"]
    assert first["elasticities"]["tire.relaxation_length"] == pytest.approx(elasticity,
                                                                            rel=1e-4)


def test_sensitivity_of_a_critical_speed_matches_finite_differences(
        capsys: pytest.CaptureFixture[str]) -> None:
    data = run_json(capsys, "sensitivity", NLG, "--speeds", "1:30", "--set",
                    f"{DAMPER}=0")
    (only,) = data["critical_speeds"]
    assert only["value"] == pytest.approx(15.2593, rel=1e-5)
    model = load_config(NLG).model.with_values({DAMPER: 0.0})
    caster, step = model.value("gear.caster"), 1e-4
    speeds = [critical_speeds(model.with_values({"gear.caster": caster * f}), 1.0, 30.0)
              .crossings[0].speed for f in (1 - step, 1 + step)]
    derivative = (speeds[1] - speeds[0]) / (2 * step * caster)
    assert only["derivatives"]["gear.caster"] == pytest.approx(derivative, rel=1e-4)


def test_sensitivity_table_ratios_are_critical_values_over_nominal(
        capsys: pytest.CaptureFixture[str]) -> None:
    data = run_json(capsys, "sensitivity", NLG, "--param", DAMPER, "--speeds", "40:41:2",
                    "--table", "tire.aligning_stiffness", "--factors", "0.8,1.2")
    model = load_config(NLG).model
    nominal = critical_damping(model, DAMPER, np.array([40.0])).values[0]
    stiffness = model.value("tire.aligning_stiffness")
    scaled = critical_damping(model.with_values({"tire.aligning_stiffness": 1.2 * stiffness}),
                              DAMPER, np.array([40.0])).values[0]
    assert data["table"]["factors"] == [0.8, 1.2]
    assert data["table"]["ratios"]["tire.aligning_stiffness"][1][0] == pytest.approx(
        scaled / nominal, rel=1e-8)


@pytest.mark.parametrize("options, key", [
    (["--speeds", "1:30", "--table", "tire.aligning_stiffness"], "--table"),
    (["--param", DAMPER, "--speeds", "20:60:2", "--factors", "0.8,-1"], "--factors"),
    (["--param", DAMPER, "--speeds", "20:60:2", "--factors", "0.8,0.8"], "--factors"),
])
def test_sensitivity_option_errors(options: list[str], key: str,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    assert key in error_line(capsys, ["sensitivity", NLG, *options])


# --- delay-study ----------------------------------------------------------------------------

def test_delay_study_pade_converges_and_counts_spurious_roots(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "j.png"
    data = run_json(capsys, "delay-study", SCHLIPPE, "--orders", "1:4", "--speed", "60",
                    "--png", str(png))
    assert data["orders"] == [1, 2, 3, 4] and data["speed"] == 60.0
    errors = data["pade_critical_root_error"]
    # The [n/n] Pade error of the delay falls by two orders of magnitude or more per order.
    assert all(later < first / 100 for first, later in itertools.pairwise(errors))
    assert errors[3] < 1e-10
    assert all(isinstance(n, int) and n >= 0 for n in data["spurious_series_roots"])
    assert all(u <= s for u, s in zip(data["unstable_spurious_series_roots"],
                                      data["spurious_series_roots"], strict=True))
    assert png.stat().st_size > 10_000
    # One order alone, and bad orders.
    assert run_json(capsys, "delay-study", SCHLIPPE, "--orders", "3")["orders"] == [3]
    for bad in ("0:3", "1.5:3", "2:1", "1:17", "a:b"):
        assert "--orders" in error_line(capsys, ["delay-study", SCHLIPPE, "--orders", bad])


# --- force-amplitude options ----------------------------------------------------------------

def test_force_amplitude_clearances_and_netcdf(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "f.nc"
    data = run_json(capsys, "force-amplitude", NONLINEAR, "--set", f"{DAMPER}=0", "--param",
                    "gear.squared_damping", "--speeds", "12:15:2", "--stable-amplitudes",
                    "0.6 deg", "--clearances", "0,0.4 deg", "--initial", "3 deg",
                    "--out", str(out))
    force = np.array(data["side_force_amplitude"], dtype=float)
    assert force.shape == (2, 1, 2)
    # Feng et al. (2014), 4.2.2.1: the clearance changes the force little (<= 7.9 %).
    assert np.all(np.abs(force[1] / force[0] - 1.0) < 0.079)
    assert np.all(np.diff(force, axis=-1) > 0)  # it grows with speed
    with xr.open_dataset(out, engine="scipy") as ds:
        assert ds["clearance_angle"].values == pytest.approx([0.0, math.radians(0.4)])
        assert ds["side_force_amplitude"].values == pytest.approx(force, rel=1e-15)
        assert ds["side_force_amplitude"].attrs["units"] == "N"


def test_force_amplitude_vertical_figure_needs_a_barrier(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    line = error_line(capsys, ["force-amplitude", NONLINEAR, "--param", "gear.squared_damping",
                               "--speeds", "15:30:2", "--stable-amplitudes", "0.6 deg",
                               "--vertical-png", str(tmp_path / "v.png")])
    assert "--vertical-png" in line and "--barrier" in line
    assert list(tmp_path.iterdir()) == []


# --- compare options ------------------------------------------------------------------------

def test_compare_a_subset_with_files(tmp_path: Path,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    out, yaw = tmp_path / "c.nc", tmp_path / "y.png"
    data = run_json(capsys, "compare", STRING, "--theories", "rigid,relaxation", "--speeds",
                    "2:100", "--out", str(out), "--yaw-response", str(yaw), "--speed", "30")
    assert [t["name"] for t in data["theories"]] == ["rigid", "relaxation"]
    assert yaw.stat().st_size > 10_000
    with xr.open_dataset(out, engine="scipy") as ds:
        assert ds["theory"].values.tolist() == ["rigid", "relaxation"]  # text, not bytes
        minima = ds["min_damping_ratio"].min(dim="speed").values
        assert minima == pytest.approx([t["min_damping_ratio"] for t in data["theories"]],
                                       rel=1e-12)


# --- the ten error paths --------------------------------------------------------------------

def test_missing_speed_is_named(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    config = tmp_path / "no_speed.toml"
    config.write_text(Path(NLG).read_text().replace('speed = "80 m/s"', ""))
    assert "speed" not in load_config(config).si["run"]
    assert "give --speed" in error_line(capsys, ["eig", str(config)])
    # A map over two parameters needs a speed too.
    assert "speed" in error_line(capsys, ["map", str(config), "--x", "gear.caster=0:0.1:3",
                                          "--y", "gear.torsional_damping=0:9:3"])


@pytest.mark.parametrize("argv, key", [
    (["map", NLG, "--x", "speed", "--y", "gear.caster=0:0.1:3"], "--x"),
    (["map", NLG, "--x", "speed=5:80:3", "--y", "speed=5:80:3"], "speed"),
    (["check", NLG], "check"),
    (["tire-data", NLG], "tire_data"),
    (["simulate", NLG, "--t-end", "0.1", "--initial", "gear.yaw"], "--initial"),
    (["simulate", NLG, "--t-end", "0.1", "--initial", "gear.bogus=1"], "gear.bogus"),
    (["simulate", NLG, "--t-end", "0.1", "--initial", "gear.yaw=1",
      "--initial", "gear.yaw=2"], "gear.yaw"),
    (["simulate", NLG, "--t-end", "1 kg"], "--t-end"),
    (["root-locus", NLG, "--speeds", "1:60:5", "--out", "/nonexistent/dir/r.nc"], "--out"),
    (["compare", str(EXAMPLES / "with_checks.toml"), "--speeds", "2:100"], "tire"),  # rigid
    (["study", NLG, "--kind", "kinematic", "--x", "1:2:3:4"], "--x"),
    (["eig", NLG, "--set", "gear.caster"], "--set"),
    (["critical-damping", NLG, "--param", DAMPER, "--speeds", "-5:80:4"], "--speeds"),
    (["delay-study", NLG], "tire.type"),
])
def test_error_paths_name_the_argument(argv: list[str], key: str,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    line = error_line(capsys, argv)
    assert key in line, line
