"""lgdyn sweep: the spec, its designs and the refusal of bad input before any work.

No cluster is started here: every refusal must come before the first task,
and the designs are checked against their defining properties.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from lgdyn.cli.main import main
from lgdyn.core.errors import ParameterError
from lgdyn.sweeps.analyses import ANALYSES
from lgdyn.sweeps.spec import parse_spec, spec_analysis
from lgdyn.sweeps.target import Target

ROOT = Path(__file__).resolve().parents[1]
GEAR = (ROOT / "src/lgdyn/data/nose_gear_demo.toml").read_text()
TIRE_DATA = (ROOT / "examples/tire_data_nlg.toml").read_text()


def spec(text: str, config: str = GEAR):
    return parse_spec(text, Target(config), tuple(ANALYSES))


def test_grid_is_the_full_product_last_axis_fastest() -> None:
    result = spec('analysis = "eig"\n[grid]\n"gear.caster" = "2 cm:20 cm:4"\n'
                  '"speed" = "10:30:3"\n"tire.relaxation_length" = "0.2:0.4:2"\n').design
    assert result.shape == (4, 3, 2) and result.points == 24
    assert result.units == ("m", "m/s", "m")
    caster, speed, length = result.values.T
    np.testing.assert_allclose(np.unique(caster), np.linspace(0.02, 0.2, 4))
    # point (i, j, k) sits at i*6 + j*2 + k, as numpy's C order of the grid
    assert caster[9] == pytest.approx(0.08) and speed[9] == 20.0 and length[9] == 0.4
    assert len({tuple(row) for row in result.values}) == 24


def test_latin_hypercube_has_one_point_in_each_stratum_of_each_key() -> None:
    design = spec('analysis = "eig"\n[design]\nkind = "latin_hypercube"\npoints = 50\n'
                  'seed = 7\n[design.ranges]\n"gear.caster" = "0.05:0.15"\n'
                  '"speed" = "20:80"\n').design
    assert design.values.shape == (50, 2)
    for j, (low, high) in enumerate([(0.05, 0.15), (20.0, 80.0)]):
        strata = np.floor((design.values[:, j] - low) / (high - low) * 50).astype(int)
        assert sorted(strata) == list(range(50))
    again = spec('analysis = "eig"\n[design]\nkind = "latin_hypercube"\npoints = 50\n'
                 'seed = 7\n[design.ranges]\n"gear.caster" = "0.05:0.15"\n'
                 '"speed" = "20:80"\n').design
    assert np.array_equal(design.values, again.values)  # a pure function of the spec


def test_sobol_design_is_balanced_and_takes_powers_of_two() -> None:
    design = spec('analysis = "eig"\n[design]\nkind = "sobol"\npoints = 64\n[design.ranges]\n'
                  '"gear.caster" = "0:1"\n"speed" = "10:20"\n').design
    # a (t, m, s)-net in base 2: each half of each axis holds exactly half the points
    assert np.sum(design.values[:, 0] < 0.5) == 32
    assert np.sum(design.values[:, 1] < 15.0) == 32
    with pytest.raises(ParameterError, match="power of 2") as error:
        spec('analysis = "eig"\n[design]\nkind = "sobol"\npoints = 60\n[design.ranges]\n'
             '"gear.caster" = "0:1"\n')
    assert error.value.key == "design.points"


def test_monte_carlo_draws_about_the_nominal_value() -> None:
    design = spec('analysis = "eig"\n[monte_carlo]\nsamples = 4000\nseed = 3\n'
                  '[monte_carlo.parameters."tire.relaxation_length"]\n'
                  'distribution = "normal"\nrelative_std = 0.05\n'
                  '[monte_carlo.parameters."gear.caster"]\n'
                  'distribution = "uniform"\ntolerance = "1 cm"\nnominal = "12 cm"\n').design
    length, caster = design.values.T
    # nominal 0.3 m from the configuration, std 0.015 m: the mean within 5 standard errors
    assert abs(length.mean() - 0.3) < 5 * 0.015 / np.sqrt(4000)
    assert length.std() == pytest.approx(0.015, rel=0.05)
    assert caster.min() >= 0.11 and caster.max() <= 0.13
    assert caster.mean() == pytest.approx(0.12, abs=5 * 0.01 / np.sqrt(3 * 4000))


def test_monte_carlo_over_tire_data_keys() -> None:
    target = Target(TIRE_DATA)
    design = parse_spec('analysis = "eig"\n[monte_carlo]\nsamples = 8\n'
                        '[monte_carlo.parameters."tire_data.relaxation_length"]\n'
                        'distribution = "lognormal"\nrelative_std = 0.1\n', target,
                        tuple(ANALYSES)).design
    assert design.units == ("m",)
    lengths = design.values[:, 0]
    # the estimated tire follows the data: its relaxation length is the drawn one
    model = target.model({"tire_data.relaxation_length": float(lengths[0])})
    assert float(model.tire.relaxation_length) == lengths[0]
    assert float(target.config.model.tire.relaxation_length) == 0.2


@pytest.mark.parametrize(("text", "key", "message"), [
    ('analysis = "eig"\n[grid]\n"gear.wobble" = "0:1:3"\n', "gear.wobble", "no parameter"),
    ('analysis = "eig"\n[grid]\n"gear.caster" = "0:1"\n', "gear.caster", "START:STOP:N"),
    ('analysis = "eig"\n[grid]\n"gear.caster" = "1:0:3"\n', "gear.caster", "inverted"),
    ('analysis = "eig"\n[grid]\n"gear.caster" = "0 s:1 s:3"\n', "gear.caster", "unit"),
    ('analysis = "eigs"\n[grid]\n"gear.caster" = "0:1:3"\n', "analysis", "unknown analysis"),
    ('[grid]\n"gear.caster" = "0:1:3"\n', "analysis", "missing"),
    ('analysis = "eig"\n', "grid", "exactly one"),
    ('analysis = "eig"\nspeed = 3\n[grid]\n"gear.caster" = "0:1:3"\n', "speed", "unknown key"),
    ('analysis = "eig"\n[monte_carlo]\nsamples = 10\n[monte_carlo.parameters."gear.caster"]\n'
     'distribution = "gamma"\nstd = 0.1\n', "monte_carlo.parameters.gear.caster.distribution",
     "choose one of"),
    ('analysis = "eig"\n[monte_carlo]\nsamples = 10\n[monte_carlo.parameters."gear.caster"]\n'
     'distribution = "normal"\n', "monte_carlo.parameters.gear.caster", "one spread"),
    ('analysis = "eig"\n[grid]\n"tire_data.mass" = "1:2:3"\n', "tire_data.mass",
     "no .tire_data. table"),
])
def test_bad_spec_names_the_key(text: str, key: str, message: str) -> None:
    with pytest.raises(ParameterError, match=message) as error:
        spec(text)
    assert error.value.key == key


def test_tire_data_key_of_a_block_configuration_is_refused() -> None:
    blocks = (ROOT / "examples/somieski_blocks.toml").read_text()
    with pytest.raises(ParameterError, match="form") as error:
        spec('analysis = "eig"\n[grid]\n"tire_data.mass" = "1:2:3"\n', blocks)
    assert error.value.key == "tire_data.mass"


@pytest.mark.parametrize(("options", "key"), [
    ('[options]\nspeeds = "10:100:4"\n', "options.speeds"),
    ('[options]\nwobble = 1\nspeeds = "10:100"\n', "options.wobble"),
    ("[options]\n", "options.speeds"),
])
def test_bad_analysis_option_names_the_key(options: str, key: str) -> None:
    parsed = spec(f'analysis = "critical-speed"\n{options}[grid]\n"gear.caster" = "0:1:3"\n')
    with pytest.raises(ParameterError) as error:
        ANALYSES["critical-speed"].prepare(parsed.options, Target(GEAR), parsed.design)
    assert error.value.key == key


def _write(tmp_path: Path, spec_text: str) -> tuple[str, str]:
    config, sweep = tmp_path / "gear.toml", tmp_path / "sweep.toml"
    config.write_text(GEAR)
    sweep.write_text(spec_text)
    return str(config), str(sweep)


@pytest.mark.parametrize(("spec_text", "key"), [
    ('analysis = "eig"\n[grid]\n"gear.wobble" = "0:1:3"\n', "gear.wobble"),
    ('analysis = "eig"\n[grid]\n"gear.caster" = "0:1:x"\n', "gear.caster N"),
    ('analysis = "wobble"\n[grid]\n"gear.caster" = "0:1:3"\n', "analysis"),
    ('analysis = "critical-speed"\n[grid]\n"speed" = "10:20:3"\n', "speed"),
])
def test_cli_refuses_bad_spec_with_exit_2_and_no_store(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], spec_text: str, key: str) -> None:
    config, sweep = _write(tmp_path, spec_text)
    out = tmp_path / "r.zarr"
    assert main(["sweep", config, "--spec", sweep, "--out", str(out)]) == 2
    line = capsys.readouterr().err.strip().splitlines()[-1]
    assert line.startswith(f"lgdyn: error: {key}:"), line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gear.toml", "sweep.toml"]


def test_cli_refuses_existing_out_without_resume(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    config, sweep = _write(tmp_path, 'analysis = "eig"\n[grid]\n"gear.caster" = "0:1:3"\n')
    out = tmp_path / "r.zarr"
    out.mkdir()
    (out / "zarr.json").write_text("{}")
    assert main(["sweep", config, "--spec", sweep, "--out", str(out)]) == 2
    assert "--out" in capsys.readouterr().err
    assert main(["sweep", config, "--spec", sweep, "--out", str(tmp_path / "r.nc")]) == 2
    assert "*.zarr" in capsys.readouterr().err
    assert main(["sweep", config, "--spec", sweep, "--out", str(tmp_path / "no/r.zarr")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["sweep", config, "--spec", sweep, "--out", str(tmp_path / "s.zarr"),
                 "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert "--workers" in capsys.readouterr().err


def sweep_blocks() -> list[str]:
    text = (ROOT / "docs/sweeps.md").read_text()
    return re.findall(r"```toml sweep\n(.*?)```", text, flags=re.S)


def test_docs_have_sweep_examples() -> None:
    assert len(sweep_blocks()) == 5


@pytest.mark.parametrize("block", sweep_blocks())
def test_sweep_examples_in_docs_are_read(block: str) -> None:
    block = "\n".join(line.strip() for line in block.splitlines())
    config = re.match(r"# config: (\S+)", block)
    assert config is not None
    # the analysis says what kind of file the configuration is (a drop file for drop)
    target = ANALYSES[spec_analysis(block, tuple(ANALYSES))].target(
        (ROOT / config.group(1)).read_text(), ())
    result = parse_spec(block, target, tuple(ANALYSES))
    ANALYSES[result.analysis].prepare(result.options, target, result.design)
    assert result.design.points >= 2


def example_specs() -> list[Path]:
    return sorted([*ROOT.glob("examples/*sweep*.toml"), *ROOT.glob("examples/*monte_carlo*.toml")])


@pytest.mark.parametrize("path", example_specs(), ids=lambda p: p.name)
def test_example_specs_are_read_against_the_configuration_they_name(path: Path) -> None:
    """Each example spec's header gives its command; the spec is read and its analysis
    prepared against that configuration, with that command's --set overrides."""
    text = path.read_text()
    command = re.search(r"lgdyn sweep (\S+) --spec (\S+)(.*?)--out", text, flags=re.S)
    assert command is not None and command.group(2) == f"examples/{path.name}"
    overrides = tuple(re.findall(r"--set (\S+)", command.group(3)))
    name = spec_analysis(text, tuple(ANALYSES))
    target = ANALYSES[name].target((ROOT / command.group(1)).read_text(), overrides)
    result = parse_spec(text, target, tuple(ANALYSES))
    ANALYSES[name].prepare(result.options, target, result.design)
    assert result.design.points >= 2
