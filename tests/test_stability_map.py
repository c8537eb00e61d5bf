"""Stability maps: pointwise agreement, files with units, the boundary."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from lgdyn import ParameterError, Sweep, eigen_analysis, stability_map
from lgdyn.core import modal
from lgdyn.io import save_dataset
from tests.conftest import somieski


def test_map_matches_pointwise_eigen_analysis() -> None:
    model = somieski()
    x = Sweep.linspace("speed", 5.0, 80.0, 6)
    y = Sweep.linspace("gear.torsional_damping", 0.0, 120.0, 5)
    result = stability_map(model, x, y, chunk_points=7)  # several chunks
    for i, v in enumerate(x.values):
        for j, c in enumerate(y.values):
            e = eigen_analysis(model.with_values({y.path: c}), v)
            growth, zeta, freq = modal.least_damped_summary(e.eigenvalues)
            assert result.max_growth_rate[i, j] == pytest.approx(growth, rel=1e-9, abs=1e-9)
            assert result.min_damping_ratio[i, j] == pytest.approx(zeta, rel=1e-9, abs=1e-12)
            assert result.least_damped_frequency_hz[i, j] == pytest.approx(freq, rel=1e-9)


def test_map_over_two_structural_parameters_at_fixed_speed() -> None:
    model = somieski()
    result = stability_map(model, Sweep.linspace("gear.caster", -0.1, 0.3, 5),
                           Sweep.linspace("tire.relaxation_length", 0.1, 0.5, 4), speed=60.0)
    assert result.max_growth_rate.shape == (5, 4)
    assert result.speed == 60.0
    # each cell is the pointwise eigen-analysis of its gear at 60 m/s
    for i, caster in enumerate(np.linspace(-0.1, 0.3, 5)):
        for j, length in enumerate(np.linspace(0.1, 0.5, 4)):
            gear = model.with_values({"gear.caster": caster, "tire.relaxation_length": length})
            growth, zeta, _ = modal.least_damped_summary(eigen_analysis(gear, 60.0).eigenvalues)
            assert result.max_growth_rate[i, j] == pytest.approx(growth, rel=1e-9, abs=1e-9)
            assert result.min_damping_ratio[i, j] == pytest.approx(zeta, rel=1e-9, abs=1e-12)
    with pytest.raises(ParameterError, match="speed"):
        stability_map(model, Sweep.linspace("gear.caster", 0.0, 0.3, 3),
                      Sweep.linspace("tire.relaxation_length", 0.1, 0.5, 3))


def test_netcdf_round_trip_keeps_units_and_attributes(tmp_path) -> None:
    result = stability_map(somieski(), Sweep.linspace("speed", 5.0, 80.0, 8),
                           Sweep.linspace("gear.caster", 0.05, 0.2, 6))
    path = save_dataset(result.to_xarray(), tmp_path / "map.nc",
                        {"config": json.dumps({"gear": {"type": "torsion"}})})
    with xr.open_dataset(path, engine="scipy") as ds:
        assert ds["max_growth_rate"].dims == ("speed", "gear.caster")
        assert ds["max_growth_rate"].attrs["units"] == "1/s"
        assert ds["least_damped_frequency"].attrs["units"] == "Hz"
        assert ds["gear.caster"].attrs["units"] == "m"
        assert ds["speed"].attrs["units"] == "m/s"
        assert json.loads(ds.attrs["config"])["gear"]["type"] == "torsion"
        assert ds.attrs["lgdyn_version"]
        assert np.array_equal(ds["max_growth_rate"].values, result.max_growth_rate)


def test_map_rejects_same_axis_twice() -> None:
    with pytest.raises(ParameterError):
        stability_map(somieski(), Sweep.linspace("speed", 1, 2, 2),
                      Sweep.linspace("speed", 1, 2, 2))


@pytest.mark.parametrize("start, stop, num", [(5.0, 5.0, 3), (8.0, 5.0, 3), (1.0, 2.0, 1)])
def test_sweep_rejects_empty_inverted_or_single(start: float, stop: float, num: int) -> None:
    with pytest.raises(ParameterError):
        Sweep.linspace("speed", start, stop, num)
