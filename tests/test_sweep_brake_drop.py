"""lgdyn sweep's brake and drop analyses, NumPy only (no compiled model).

* ``brake`` with ``method = "linear"``: a two-draw Monte Carlo of the probability of gear
  walk on seed 004's gear (``examples/gear_walk.toml`` with Table 2's NoFlex gains, whose
  gear-walk root at 60 m/s is +1.97 1/s at 22.32 Hz, docs/gear_walk.md) over a lognormal
  scatter of the attachment stiffness.  The walking point's gear-walk root is checked
  against the full eigenvalue analysis of ``lgdyn eig`` at the same values (the speed a
  state there: within 1e-3 of |s|, the tolerance by which ``lgdyn eig`` names the root),
  each verdict against its root's sign, and the probability's Clopper-Pearson bounds
  against the beta quantiles.
* ``drop``: a drop file's keys, units and nominal values (the file's, else the condition's
  or the block's default), bad keys named, and a point the strut refuses recorded as
  failed.  The drops themselves are compiled runs: ``benchmarks/bench_sweep.py --parts 4``
  checks a drop sweep's point against ``lgdyn drop`` bit for bit (docs/sweeps.md).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.stats import beta

from lgdyn.analysis.eigen import eigen_analysis
from lgdyn.core.errors import ParameterError
from lgdyn.sweeps.analyses import ANALYSES, Field
from lgdyn.sweeps.brake import BRAKE_STABILITY, UNDETERMINED
from lgdyn.sweeps.drop import DropTarget
from lgdyn.sweeps.engine import run_in_process
from lgdyn.sweeps.plan import open_result, plan_sweep, summarise
from lgdyn.sweeps.sensitivity import outputs
from lgdyn.sweeps.spec import parse_spec
from lgdyn.sweeps.store import open_dataset
from lgdyn.sweeps.target import Target

ROOT = Path(__file__).resolve().parents[1]
WALK = ROOT / "examples/gear_walk.toml"
DROP = ROOT / "examples/drop_test.toml"
NOFLEX = ("antiskid.gains=noflex",)
#: Draws 4.34e6 and 5.53e6 N m/rad (seed 63): both sides of the NoFlex boundary (the
#: recalibrated example's, docs/gear_walk.md: walking at 4.34e6, decaying at 5.53e6).
WALK_SPEC = ('analysis = "brake"\npoints_per_task = 2\n[options]\nmethod = "linear"\n'
             'speed = "60 m/s"\nroles = { walk_state = "airframe.bending" }\n'
             '[monte_carlo]\nsamples = 2\nseed = 63\n'
             '[monte_carlo.parameters."airframe.attachment_stiffness"]\n'
             'distribution = "lognormal"\nrelative_std = 0.15\n')


@pytest.fixture(scope="module")
def walk_sweep(tmp_path_factory: pytest.TempPathFactory) -> tuple[object, dict]:
    folder = tmp_path_factory.mktemp("walk")
    spec = folder / "walk.toml"
    spec.write_text(WALK_SPEC)
    plan = plan_sweep(WALK, NOFLEX, spec, folder / "walk.zarr", resume=False)
    store, tasks = open_result(plan, "test")
    run_in_process(plan.job, plan.spec.design.values, store, tasks)
    return open_dataset(folder / "walk.zarr"), summarise(store)


def test_the_gear_walk_root_is_lgdyn_eigs(walk_sweep: tuple[object, dict]) -> None:
    data, _ = walk_sweep
    target = Target(WALK.read_text(), NOFLEX)
    stiffness = np.asarray(data["airframe.attachment_stiffness"])
    assert stiffness == pytest.approx([4.340e6, 5.526e6], rel=1e-3)
    assert str(data["gear_walk_growth_rate"].attrs["units"]) == "1/s"
    growth = np.asarray(data["gear_walk_growth_rate"])
    frequency = np.asarray(data["gear_walk_frequency"])
    # the walking draw: the docs' +1.97 1/s at 22.32 Hz (3.9e6 N m/rad) moved by it
    k = 0
    roots = eigen_analysis(target.model({"airframe.attachment_stiffness": stiffness[k]}),
                           60.0).eigenvalues
    root = complex(growth[k], 2 * np.pi * frequency[k])
    assert np.min(np.abs(roots - root)) <= 1e-3 * abs(root)
    assert 21.0 < frequency[k] < 24.0
    stability = np.asarray(data["stability"])
    assert set(stability) == {BRAKE_STABILITY["stable"], BRAKE_STABILITY["unstable"]}
    assert np.array_equal(stability == BRAKE_STABILITY["unstable"], growth > 0)
    assert np.all(np.asarray(data["failed"]) == 0)


def test_the_probability_of_gear_walk_has_clopper_pearson_bounds(
        walk_sweep: tuple[object, dict]) -> None:
    data, summary = walk_sweep
    unstable = int(np.sum(np.asarray(data["gear_walk_growth_rate"]) > 0))
    chance = summary["probability_unstable"]
    assert (chance["successes"], chance["trials"]) == (unstable, 2)
    low, high = chance["clopper_pearson"]
    assert low == pytest.approx(beta.ppf(0.025, unstable, 2 - unstable + 1), rel=1e-12)
    assert high == pytest.approx(beta.ppf(0.975, unstable + 1, 2 - unstable), rel=1e-12)


def _brake_prepare(options: str, overrides: tuple[str, ...] = NOFLEX) -> None:
    target = Target(WALK.read_text(), overrides)
    text = (f'analysis = "brake"\n[options]\n{options}'
            '[grid]\n"airframe.attachment_damping" = "100:200:2"\n')
    spec = parse_spec(text, target, tuple(ANALYSES))
    ANALYSES["brake"].prepare(spec.options, target, spec.design)


@pytest.mark.parametrize(("options", "key"), [
    ('method = "nonlinear"\n', "options.method"),
    ('method = "linear"\nt_end = "2 s"\n', "options.t_end"),
    ('t_end = "-1 s"\n', "options.t_end"),
    ('roles = { antiskid = "nowhere" }\n', "options.roles.antiskid"),
    ('speeds = "1:2"\n', "options.speeds"),
])
def test_bad_brake_options_are_named(options: str, key: str) -> None:
    with pytest.raises(ParameterError) as caught:
        _brake_prepare('roles = { walk_state = "airframe.bending" }\n' + options
                       if "roles" not in options else options)
    assert caught.value.key == key


def test_brake_needs_a_braking_model() -> None:
    target = Target((ROOT / "src/lgdyn/data/nose_gear_demo.toml").read_text())
    spec = parse_spec('analysis = "brake"\n[options]\nspeed = "60 m/s"\n[grid]\n'
                      '"gear.torsional_damping" = "1:2:2"\n', target, tuple(ANALYSES))
    with pytest.raises(ParameterError) as caught:
        ANALYSES["brake"].prepare(spec.options, target, spec.design)
    assert caught.value.key == "analysis" and "forward_motion" in caught.value.problem


def test_an_undetermined_verdict_is_no_draw() -> None:
    """A run whose walk is not resolved is neither stable nor unstable: no value of the
    gear-walk indicator (the probability and the Sobol indices leave it out)."""
    fields = (Field("stability", "1", "verdict", dtype="int8", flags=BRAKE_STABILITY),)
    codes = np.array([0, 2, UNDETERMINED, -1, 1], dtype=np.int8)
    indicator = outputs(fields, {"stability": codes})["unstable"]
    assert indicator[[0, 1, 4]].tolist() == [0.0, 1.0, 0.0]
    assert np.all(np.isnan(indicator[[2, 3]]))


# --- drop ---------------------------------------------------------------------------------

def test_drop_keys_units_and_nominal_values() -> None:
    target = DropTarget(DROP.read_text())
    assert target.unit("strut.gas_pressure") == "Pa"
    assert target.nominal("strut.gas_pressure") == pytest.approx(2.7e6)
    assert target.unit("drop.sink_speed") == "m/s"
    # not in the file: cs25_limit's 10 ft/s
    assert target.nominal("drop.sink_speed") == pytest.approx(3.048)
    assert target.nominal("tire.damping") == pytest.approx(2000.0)
    case = target.model({"strut.gas_pressure": 3.0e6, "drop.sink_speed": 2.0})
    assert float(case.strut.gas_pressure) == 3.0e6 and case.condition.sink_speed == 2.0
    assert target.config.case.condition.sink_speed == pytest.approx(3.048)  # unchanged


@pytest.mark.parametrize(("path", "words"), [
    ("strut.nothing", "no parameter"),
    ("strut.metering_pin_area", "a table"),
    ("drop.condition", "not a number"),
    ("drop.t_end", "key of the run"),
    ("gear.caster", "SECTION.KEY"),
])
def test_bad_drop_keys_are_named(path: str, words: str) -> None:
    spec = f'analysis = "drop"\n[grid]\n"{path}" = "1:2:2"\n'
    with pytest.raises(ParameterError) as caught:
        parse_spec(spec, DropTarget(DROP.read_text()), tuple(ANALYSES))
    assert caught.value.key == path and words in caught.value.problem


def test_a_refused_drop_point_is_failed_and_the_spec_reads_through_plan(
        tmp_path: Path) -> None:
    spec = tmp_path / "drop.toml"
    # 50 kPa absolute: below the atmosphere, which the strut refuses (no drop is run)
    spec.write_text('analysis = "drop"\n[grid]\n"strut.gas_pressure" = "50 kPa:60 kPa:2"\n')
    plan = plan_sweep(DROP, (), spec, tmp_path / "drop.zarr", resume=False)
    assert [f.units for f in plan.prepared.fields if f.name == "peak_vertical_load"] == ["N"]
    records = ANALYSES["drop"].evaluate(plan.prepared, plan.target, plan.spec.design.paths,
                                        plan.spec.design.values)
    assert records["failed"].tolist() == [1, 1]
    assert np.all(np.isnan(records["peak_vertical_load"]))
    with pytest.raises(ParameterError) as caught:
        spec.write_text('analysis = "drop"\n[options]\nspeed = 3\n[grid]\n'
                        '"strut.gas_pressure" = "2 MPa:3 MPa:2"\n')
        plan_sweep(DROP, (), spec, tmp_path / "other.zarr", resume=False)
    assert caught.value.key == "options.speed"
