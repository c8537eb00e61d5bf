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


def test_demo_makes_its_folder_and_leaves_no_temporary_file(tmp_path: Path, capsys) -> None:
    out = tmp_path / "made"
    assert main(["demo", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert f"files in {out}/ (made)" in text
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["stability_map.nc", "stability_map.png", "critical_damping.nc",
         "critical_damping.png", "critical_damping.json", "root_locus.nc", "root_locus.png",
         "critical_speeds.png", "summary.txt"])
    assert (out / "summary.txt").read_text() == text
    with xr.open_dataset(out / "root_locus.nc", engine="scipy") as ds:
        assert ds.attrs["Conventions"] == "CF-1.8"
        assert ds.attrs["case"].startswith("Somieski")


def test_an_interrupted_demo_leaves_nothing(tmp_path: Path, monkeypatch, capsys) -> None:
    import lgdyn.plotting

    def interrupted(*args, **kwargs):  # type: ignore[no-untyped-def]
        raise KeyboardInterrupt

    monkeypatch.setattr(lgdyn.plotting, "root_locus_plot", interrupted)
    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out)]) == 130
    assert capsys.readouterr().err.strip() == "lgdyn: interrupted"
    assert not out.exists()  # its files were only staged, and the folder it made is gone
