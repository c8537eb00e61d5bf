"""Result files: NetCDF (classic format, readable by every NetCDF tool) and JSON."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import xarray as xr

from lgdyn._version import __version__
from lgdyn.core.errors import ParameterError


def save_dataset(
    dataset: xr.Dataset, path: str | Path, attrs: dict[str, Any] | None = None
) -> Path:
    """Write ``dataset`` to NetCDF with the lgdyn version and ``attrs`` as attributes.

    The file is NetCDF-3 (64-bit offset) written by SciPy, which ncdump,
    MATLAB, R, Julia and every netCDF library read without HDF5.
    """
    path = Path(path)
    out = dataset.copy()
    out.attrs = {**out.attrs, **(attrs or {}), "lgdyn_version": __version__}
    out.attrs = {k: _attr(v) for k, v in out.attrs.items()}
    for name in list(out.data_vars) + list(out.coords):
        if out[name].dtype.kind in "OU":
            out[name] = out[name].astype("S")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        out.to_netcdf(path, engine="scipy", format="NETCDF3_64BIT")
    except OSError as error:
        raise ParameterError(str(path), f"cannot write: {error}") from None
    return path


def _attr(value: Any) -> Any:
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, int | float | str):
        return value
    return json.dumps(value, ensure_ascii=True)


def write_json(data: dict[str, Any], path: str | Path) -> Path:
    """Write ``data`` as indented JSON."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    return path
