"""A measured runway profile from a CSV file: distance and height per row.

Two comma-separated columns; a first row that does not parse as numbers is a header
and is skipped, as are blank lines and lines starting with ``#``.  The header may state
each column's unit, in brackets or parentheses or after the last underscore
(``distance [m],height [mm]``, ``distance (ft),height (in)``, ``distance_m,height_m``),
any length unit pint knows; the values are converted to metres.  A file without units
in its header is in metres, unless the units are required (the general form's
``profile_file``: :func:`read_profile_fields`), where it is refused.  The distances must
increase strictly and every value be finite.  Errors name the key the file was given
under and the line.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path
from typing import Any

import numpy as np

from lgdyn.core.errors import ParameterError
from lgdyn.io.files import resolve_input

#: A unit in a header cell: ``name [unit]``, ``name (unit)`` or ``name_unit``.
_UNIT = re.compile(r"\[\s*([^\]]+?)\s*\]|\(\s*([^)]+?)\s*\)|_([A-Za-z]+)\s*$")
#: The columns, in order.
COLUMNS = ("distance", "height")


def read_profile(path: Path, key: str, require_units: bool = False
                 ) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """``(distances, heights)`` [m] from ``path``; a :class:`ParameterError` naming
    ``key`` if the file cannot be read, does not parse, its units are not lengths (or
    not stated where ``require_units``) or its distance does not increase."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as error:
        raise ParameterError(key, f"cannot read the profile {str(path)!r}: "
                                  f"{error.strerror or error}") from None
    distances: list[float] = []
    heights: list[float] = []
    scales: tuple[float, float] | None = None
    rows = [(number, row) for number, row in enumerate(csv.reader(text.splitlines()), 1)
            if row and "".join(row).strip() and not row[0].lstrip().startswith("#")]
    for position, (number, row) in enumerate(rows):
        try:
            if len(row) != 2:
                raise ValueError
            distance, height = float(row[0]), float(row[1])
        except ValueError:
            if position == 0:  # a header
                scales = _header_scales(row, path, number, key)
                continue
            raise ParameterError(key, f"{path.name} line {number}: give two numbers, "
                                      f"distance and height (got {','.join(row)!r})"
                                 ) from None
        if not (np.isfinite(distance) and np.isfinite(height)):
            raise ParameterError(key, f"{path.name} line {number}: the values must be finite")
        if distances and distance <= distances[-1]:
            raise ParameterError(key, f"{path.name} line {number}: the distance must increase"
                                      f" (got {distance:g} after {distances[-1]:g})")
        distances.append(distance)
        heights.append(height)
    if len(distances) < 2:
        raise ParameterError(key, f"{path.name}: give at least two rows of distance, height")
    if scales is None:
        if require_units:
            raise ParameterError(key, f"{path.name}: state the units in a header row, such "
                                      "as 'distance [m],height [mm]'")
        scales = (1.0, 1.0)
    return (tuple(float(d) * scales[0] for d in distances),
            tuple(float(h) * scales[1] for h in heights))


def _header_scales(row: list[str], path: Path, number: int, key: str
                   ) -> tuple[float, float] | None:
    """Metres per unit of each column, from a header row; ``None`` where it states none."""
    from lgdyn.io.quantities import parse_quantity

    if len(row) != 2:
        raise ParameterError(key, f"{path.name} line {number}: a header of two columns, "
                                  f"distance and height (got {','.join(row)!r})")
    units = []
    for cell in row:
        found = _UNIT.search(cell.strip())
        units.append(next((g for g in found.groups() if g), None) if found else None)
    if units == [None, None]:
        return None
    scales = []
    for column, unit in zip(COLUMNS, units, strict=True):
        if unit is None:
            raise ParameterError(key, f"{path.name} line {number}: state the unit of both "
                                      f"columns (none for the {column})")
        scales.append(parse_quantity(f"1 {unit}", "m", f"{key} ({path.name} line {number}, "
                                                        f"the {column}'s unit)"))
    return scales[0], scales[1]


def resolve_profile(raw: object, key: str, folder: Path | None) -> Path:
    """The profile file a configuration names at ``key``, relative to its ``folder``."""
    return resolve_input(raw, key, folder, "runway.csv")


def read_profile_fields(path: Path, key: str) -> dict[str, Any]:
    """The ``profile_distance`` and ``profile_height`` fields of a rough-ground tire
    (:class:`~lgdyn.components.runway.RoughGroundTire`) from its CSV file, the units
    stated in its header."""
    distance, height = read_profile(path, key, require_units=True)
    return {"profile_distance": distance, "profile_height": height}
