"""``lgdyn demo`` runs end to end and writes readable files."""

from __future__ import annotations

import json
from pathlib import Path

import xarray as xr

from lgdyn.cli.main import main


def test_demo_writes_every_artefact(tmp_path: Path, capsys) -> None:
    assert main(["demo", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "critical" in out and "15.259" in out  # undamped critical speed, see test_somieski
    for name in ("stability_map.nc", "stability_map.png", "critical_damping.nc",
                 "critical_damping.png", "critical_damping.json", "root_locus.nc",
                 "root_locus.png", "critical_speeds.png", "summary.txt"):
        assert (tmp_path / name).stat().st_size > 0, name
    with xr.open_dataset(tmp_path / "stability_map.nc", engine="scipy") as ds:
        assert set(ds.dims) == {"speed", "gear.torsional_damping"}
        assert "config" in ds.attrs and "lgdyn_version" in ds.attrs
    points = json.loads((tmp_path / "critical_damping.json").read_text())["points"]
    assert len(points) == 50
