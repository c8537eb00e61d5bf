"""Result files: NetCDF (classic format, readable by every NetCDF tool) and JSON.

Every file is written atomically: into a temporary file beside its target,
renamed over the target only once complete, so an interrupted run leaves
either the old file or the new one, never half of one.  Folders are not
created: a missing one is an error that names the path.
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from lgdyn.core.errors import ParameterError

if TYPE_CHECKING:
    import xarray as xr


def resolve_input(raw: object, key: str, folder: Path | None, example: str) -> Path:
    """The input file a configuration names at ``key``, relative to its ``folder``.

    ``example`` is a file name the message offers (``'runway.csv'``)."""
    if not isinstance(raw, str) or not raw:
        raise ParameterError(key, f"give the file name as a string, such as {example!r}")
    path = Path(raw)
    if not path.is_absolute() and folder is not None:
        path = folder / path
    if not path.is_file():
        raise ParameterError(key, f"no such file {str(path)!r} (a path is relative to the "
                                  "configuration's folder)")
    return path


def check_writable(path: str | Path, key: str | None = None) -> Path:
    """Check, before any work, that ``path`` can be written; return it.

    The folder must exist and take a new file (tried by creating and removing
    one), and ``path`` must not be a folder, a device or a read-only file.

    Raises
    ------
    ParameterError
        Naming ``key`` (default: the path) and what is wrong.
    """
    path = Path(path)
    key = key or str(path)
    folder = path.parent
    if folder.exists() and not folder.is_dir():
        raise ParameterError(key, f"{str(folder)!r} is not a folder")
    if not folder.is_dir():
        raise ParameterError(key, f"the folder {str(folder)!r} does not exist "
                                  "(lgdyn creates no folders: make it first)")
    if path.is_dir():
        raise ParameterError(key, f"{str(path)!r} is a folder, not a file")
    if path.exists() and not path.is_file():
        raise ParameterError(key, f"{str(path)!r} exists and is not a regular file")
    if path.exists() and not os.access(path, os.W_OK):
        raise ParameterError(key, f"{str(path)!r} exists and is read-only")
    probe = temporary_sibling(path)
    try:
        probe.touch(exist_ok=False)
    except OSError as error:
        raise ParameterError(key, f"cannot write in {str(folder)!r}: "
                                  f"{error.strerror or error}") from None
    probe.unlink()
    return path


def temporary_sibling(path: Path) -> Path:
    """A new hidden name beside ``path``, with its suffix (matplotlib reads the format there)."""
    return path.with_name(f".{path.name}.{secrets.token_hex(4)}.part{path.suffix}")


@contextlib.contextmanager
def atomic_path(path: str | Path, key: str | None = None) -> Iterator[Path]:
    """Yield a temporary path to write; on success it replaces ``path``, else it is removed."""
    path = Path(path)
    temporary = temporary_sibling(path)
    try:
        yield temporary
        if not temporary.exists():
            raise ParameterError(key or str(path), "the writer produced no file")
        os.replace(temporary, path)
    except OSError as error:
        raise ParameterError(key or str(path), f"cannot write: {error.strerror or error}") \
            from None
    finally:
        temporary.unlink(missing_ok=True)


def save_dataset(
    dataset: xr.Dataset, path: str | Path, attrs: Mapping[str, Any] | None = None,
    *, key: str | None = None, state_units: Mapping[str, str] | None = None,
    analysis: str | None = None,
) -> Path:
    """Write ``dataset`` to NetCDF, following the CF conventions, atomically.

    The path is checked first (:func:`check_writable`); see
    :func:`write_netcdf` for the file.
    """
    path = Path(path)
    check_writable(path, key)
    with atomic_path(path, key) as temporary:
        write_netcdf(dataset, temporary, attrs, state_units=state_units, analysis=analysis)
    return path


def write_netcdf(
    dataset: xr.Dataset, path: str | Path, attrs: Mapping[str, Any] | None = None,
    *, state_units: Mapping[str, str] | None = None, analysis: str | None = None,
) -> None:
    """Write ``dataset`` to ``path`` as CF NetCDF (not atomic: see :func:`save_dataset`).

    The file is NetCDF-3 (64-bit offset) written by SciPy, which ncdump,
    MATLAB, R, Julia and every netCDF library read without HDF5.  It carries
    the provenance of :func:`lgdyn.analysis.provenance.describe` (conventions,
    history, creation time, lgdyn version), a ``long_name`` and ``units`` on
    every variable, and ``attrs``; text is stored as text (NetCDF characters,
    UTF-8), never as bytes.

    Parameters
    ----------
    state_units
        SI unit of each state, for a time history: its ``state_value`` array
        (one unit per state, which no single CF ``units`` attribute can say)
        is then written as one variable per state, ``state_value.<state>``,
        each with its own ``units``.
    analysis
        What made the data, for ``title`` and ``source`` where the dataset
        does not say (default: its title).
    """
    from lgdyn.analysis.provenance import describe

    made_by = analysis or str(dataset.attrs.get("title", "result")).removeprefix("lgdyn ")
    out = describe(dataset, made_by)
    if state_units is not None and "state_value" in out and "state" in out.coords:
        out = _split_states(out, state_units)
    out.attrs = {k: _attr(v) for k, v in {**out.attrs, **(attrs or {})}.items()}
    out.to_netcdf(path, engine="scipy", format="NETCDF3_64BIT")


def _split_states(dataset: xr.Dataset, state_units: Mapping[str, str]) -> xr.Dataset:
    """``state_value`` over ``state`` as one variable per state, each with its unit."""
    values = dataset["state_value"]
    out = dataset.drop_vars(["state_value", "state"])
    out.attrs.pop("note", None)  # it said the units by state name: each variable has its own
    for name in values["state"].values.tolist():
        out[f"state_value.{name}"] = values.sel(state=name).drop_vars("state").assign_attrs(
            long_name=f"state {name}", units=state_units.get(name, "1"))
    return out


def _attr(value: Any) -> Any:
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, int | float | str):
        return value
    return json.dumps(value, ensure_ascii=True)


def without_negative_zeros(value: Any) -> Any:
    """``value`` (nested dicts, lists and tuples) with every ``-0.0`` as ``0.0``.

    A signed zero is an artefact of rounding (``-1.0 * 0.0``), not a result:
    ``x + 0.0`` is ``0.0`` for ``x = -0.0`` and ``x`` for every other float
    (IEEE 754 addition rounding to nearest), NaN and infinities included.
    """
    if isinstance(value, float):
        return value + 0.0
    if isinstance(value, dict):
        return {key: without_negative_zeros(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [without_negative_zeros(item) for item in value]
    return value


def json_text(data: Any, indent: int | None = None) -> str:
    """``data`` as JSON text, no ``-0.0`` anywhere (:func:`without_negative_zeros`)."""
    return json.dumps(without_negative_zeros(data), indent=indent)


def write_json(data: dict[str, Any], path: str | Path, key: str | None = None) -> Path:
    """Write ``data`` as indented JSON (no ``-0.0``), atomically."""
    path = Path(path)
    check_writable(path, key)
    with atomic_path(path, key) as temporary:
        temporary.write_text(json_text(data, indent=2) + "\n", encoding="utf-8")
    return path
