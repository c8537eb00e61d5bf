"""``lgdyn continue`` with limit cycles: the periodic branch from the Hopf point of the
nonlinear Somieski gear, in the command's JSON, against a long simulation (NumPy only)."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import pytest

from lgdyn.cli.main import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
NONLINEAR = str(EXAMPLES / "somieski_nlg_nonlinear.toml")
LINEAR = str(EXAMPLES / "somieski_nlg.toml")
DAMPING = "gear.torsional_damping=20 N*m*s/rad"
#: `lgdyn simulate examples/somieski_nlg_nonlinear.toml --set "gear.torsional_damping=20
#: N*m*s/rad" --speed 40 --t-end 4 --initial gear.yaw=0.3`: its located yaw peaks settle at
#: 0.31554046562823 rad (tests/test_continuation_periodic.py, which holds the core to 5e-5).
YAW_AT_40 = 0.31554046562823
HOPF = 27.5996063445  # the equilibrium branch's located Hopf speed [m/s]


def test_continue_reports_the_cycles_from_the_hopf_point(capsys, tmp_path):
    png = tmp_path / "cycles.png"
    assert main(["continue", NONLINEAR, "--param", "speed", "--from", "20", "--to", "40",
                 "--set", DAMPING, "--max-step", "0.1", "--json", "--png", str(png)]) == 0
    data = json.loads(capsys.readouterr().out)
    (hopf,) = data["bifurcations"]      # no cycle fold, period doubling or torus up to 40
    assert hopf["type"] == "hopf" and hopf["param"] == pytest.approx(HOPF, rel=1e-9)
    equilibrium, periodic = data["branches"]
    assert equilibrium["kind"] == "equilibrium" and periodic["kind"] == "periodic"
    assert data["cycles"] == [{"hopf_param": hopf["param"], "branch": 1,
                               "end": "reached_end: speed reached 40"}]
    points = periodic["points"]
    # the cycles exist above the (supercritical) Hopf point, grow, and are stable
    assert all(HOPF < p["param"] <= 40.0 for p in points)
    assert points[-1]["param"] == 40.0
    assert all(p["stable"] for p in points)
    last = points[-1]
    # 5e-5 relative: the core's measured spread on 40 intervals across the tire laws' kinks
    assert last["amplitude"]["gear.yaw"] == pytest.approx(YAW_AT_40, rel=5e-5)
    assert 1 / last["period"] == pytest.approx(51.2, rel=0.02)   # near the Hopf frequency
    assert png.stat().st_size > 10_000


def test_a_linear_model_has_no_limit_cycle_and_says_so(capsys):
    assert main(["continue", LINEAR, "--param", "speed", "--from", "10", "--to", "40",
                 "--set", "gear.torsional_damping=10", "--max-step", "0.1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    (run,) = data["cycles"]
    assert run["branch"] is None and "linear" in run["end"]
    assert [b["kind"] for b in data["branches"]] == ["equilibrium"]
    assert any("linear" in note for note in data["notes"])


@pytest.mark.parametrize(("argv", "key"), [(["--intervals", "2"], "--intervals"),
                                           (["--trivial-tolerance", "0"], "--trivial-tolerance"),
                                           (["--max-cycles", "0"], "--max-cycles")])
def test_cycle_options_are_checked_before_the_work(capsys, argv, key):
    assert main(["continue", NONLINEAR, "--param", "speed", "--from", "20", "--to", "40",
                 *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key in err[0]


def test_second_parameter_follows_the_cycle_fold_of_a_hysteretic_gear(capsys, tmp_path):
    """examples/subcritical_nlg.toml in (speed, viscous damping): the Hopf curve and the
    cycle-fold curve bound the hysteretic band (a coarse mesh, 10 intervals, for the
    test's time: its fold at 18 N m s/rad, 29.1316 m/s, is 1.1e-3 m/s from 40 intervals')."""
    png = tmp_path / "hysteresis.png"
    assert main(["continue", str(EXAMPLES / "subcritical_nlg.toml"), "--param", "speed",
                 "--from", "27", "--to", "55", "--second", "gear.torsional_damping=18:22",
                 "--max-step", "0.5", "--intervals", "10", "--trivial-tolerance", "0.5",
                 "--json", "--png", str(png)]) == 0
    data = json.loads(capsys.readouterr().out)
    kinds = [b["kind"] for b in data["branches"]]
    assert kinds == ["equilibrium", "hopf_curve", "periodic", "cycle_fold_curve"]
    hopf, fold = data["bifurcations"]
    assert hopf["type"] == "hopf" and fold["type"] == "cycle_fold"
    assert fold["param"][1] == hopf["param"][1] == 18.0
    assert fold["param"][0] == pytest.approx(29.13, abs=0.05)
    (run,) = data["cycles"]
    assert run["branch"] == 2 and run["end"].startswith("reached_end")
    hopf_curve, curve = data["branches"][1], data["branches"][3]
    assert curve["end"] == "reached the end of the range"
    speeds = [p["param"][0] for p in curve["points"]]
    dampings = [p["param"][1] for p in curve["points"]]
    # from the located fold (refined by Newton on the fold system) to the box's top face
    assert speeds[0] == pytest.approx(fold["param"][0], rel=1e-6) and dampings[0] == 18.0
    assert dampings[-1] == pytest.approx(22.0, abs=1e-12)
    assert all(b > a for a, b in itertools.pairwise(dampings))
    assert all(b > a for a, b in itertools.pairwise(speeds))   # more damping: later folds
    hopf_speeds = sorted((p["param"][1], p["param"][0]) for p in hopf_curve["points"])
    for speed, damping in zip(speeds, dampings, strict=True):  # the band lies below the Hopf curve
        # (which leaves the box at 55 m/s near 21.2 N m s/rad: beyond, the box's face)
        above = next((s for d, s in hopf_speeds if d >= damping - 1e-9), 55.0)
        assert speed < above - 10.0
    assert all(p["stable"] for p in curve["points"])  # a stable cycle meets an unstable one
    assert png.stat().st_size > 10_000
