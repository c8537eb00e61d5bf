"""``lgdyn runway`` on a general-form braking model: the braked roll over the profile.

The roll itself (lgdyn.analysis.runway.braked_roll) compiles this model's kernel, which
takes 20-36 min on the shared machine, more than the CI budget allows: its figures are
quoted in docs/rough_runway.md from a run of the command.  Here, NumPy and the command's
own checks only: bad input is one line naming the key, exit 2, before any work (the
output paths too); and the command hands its options to ``braked_roll`` and writes what
that returns (the JSON, the NetCDF's histories, the figure), with ``braked_roll`` replaced
by a recorder returning a :class:`~lgdyn.analysis.runway.BrakedRoll` of known histories.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import xarray as xr

from lgdyn.analysis import runway
from lgdyn.cli.main import main

EXAMPLES = Path(__file__).parents[1] / "examples"
BRAKED = EXAMPLES / "rough_runway_braking.toml"


def _error(capsys: pytest.CaptureFixture[str], config: Path, *argv: str) -> str:
    try:
        code = main(["runway", str(config), *argv])
    except SystemExit as exit_:
        code = exit_.code
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


@pytest.mark.parametrize(("argv", "key"), [
    ((), "--t-end"),
    (("--t-end", "-1"), "--t-end"),
    (("--t-end", "0.6", "--samples", "1"), "--samples"),
    (("--t-end", "0.6", "--samples", "many"), "--samples"),
    (("--t-end", "0.6", "--png", "/no/such/folder/roll.png"), "--png"),
    (("--t-end", "0.6", "--out", "/no/such/folder/roll.nc"), "--out"),
])
def test_bad_braked_roll_input_names_the_key(argv: tuple[str, ...], key: str,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    assert key in _error(capsys, BRAKED, *argv)


def test_the_rolling_rig_refuses_the_braked_roll_options(
        capsys: pytest.CaptureFixture[str]) -> None:
    err = _error(capsys, EXAMPLES / "rough_runway.toml", "--t-end", "0.6")
    assert "--t-end" in err and "braked roll" in err


def _roll(speed: float, t_end: float, samples: int) -> runway.BrakedRoll:
    """A roll of known histories: a load that peaks at the middle."""
    times = np.linspace(0.0, t_end, samples)
    distance = speed * times
    load = 4.0e4 + 1.0e4 * np.sin(np.pi * times / t_end)
    histories = {name: np.zeros(samples) for name in runway.BRAKED_UNITS}
    histories.update(distance=distance, vertical_load=load, speed=np.full(samples, speed))
    return runway.BrakedRoll(
        status="ok", message="", rough_tire="main_vertical", slip_tire="tire",
        static_vertical_load=4.0e4, peak_vertical_load=5.0e4,
        peak_vertical_distance=float(speed * t_end / 2), least_vertical_load=4.0e4,
        peak_drag_load=0.0, peak_forward_load=0.0, steps=7, state_names=("a", "b"),
        times=times, states=np.zeros((samples, 2)), histories=histories,
        state_units={"a": "m", "b": "rad"})


def test_the_command_runs_the_braked_roll_and_writes_it(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    calls: list[dict[str, Any]] = []

    def recorder(model: Any, *, speed: float, t_end: float, samples: int) -> runway.BrakedRoll:
        calls.append({"blocks": set(model.blocks), "speed": speed, "t_end": t_end,
                      "samples": samples})
        return _roll(speed, t_end, samples)

    monkeypatch.setattr(runway, "braked_roll", recorder)
    figure, data_file = tmp_path / "roll.png", tmp_path / "roll.nc"
    assert main(["runway", str(BRAKED), "--t-end", "300 ms", "--samples", "31",
                 "--speed", "50", "--json", "--png", str(figure),
                 "--out", str(data_file)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert calls == [{"blocks": calls[0]["blocks"], "speed": 50.0, "t_end": 0.3,
                      "samples": 31}]
    assert {"main_vertical", "runway", "tire", "aircraft"} <= calls[0]["blocks"]
    assert data["peak_vertical_load"] == 5.0e4 and data["speed"] == 50.0
    assert data["files"] == [str(data_file), str(figure)]
    with xr.open_dataset(data_file) as dataset:
        assert dataset["vertical_load"].attrs["units"] == "N"
        # CF: every variable has its units, the states too
        assert [dataset[f"state_{n}"].attrs["units"] for n in "ab"] == ["m", "rad"]
        np.testing.assert_allclose(dataset["distance"].values, 50.0 * np.linspace(0, 0.3, 31))
        assert dataset.attrs["peak_vertical_load"] == 5.0e4
    assert figure.stat().st_size > 10_000
