"""The ``drop`` analysis of a sweep: ``lgdyn drop``'s drop test at each point of a design.

A drop file (``[drop]``, ``[strut]``, ``[tire]``; :mod:`lgdyn.io.drop_file`) is no model
configuration, so a drop sweep reads its keys from the file (:class:`DropTarget`):
``drop.KEY`` a numeric key of the condition (``mass``, ``unsprung_mass``, ``sink_speed``,
``lift_ratio``, ``wing_loading``, ``gravity``), ``strut.KEY`` a parameter of the
:class:`~lgdyn.components.strut.OleoStrut`, ``tire.KEY`` one of the tire's.  A point sets
its values in the file's tables (SI) and reads the file again, so that each point is
exactly the drop ``lgdyn drop FILE --set KEY=VALUE ...`` runs; a key the file leaves out
has the condition's or the block's default as its nominal value.

The record holds the figures of merit of ``lgdyn drop`` (``docs/drop_test.md``): the peak
vertical load and its time, the peak strut force, the stroke, the tire deflection, the
energy absorbed, the efficiencies, the load factor and whether the strut bottomed.  A drop
the solver could not finish is recorded with its ``run_status`` and NaN figures; a point
whose values the blocks refuse (a gas pressure below the atmosphere's) is ``failed``.
"""

from __future__ import annotations

import copy
import functools
import json
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.io.drop_file import (
    CONDITION_KEYS,
    RUN_KEYS,
    DropCase,
    block_keys,
    drop_case,
    quantity,
)
from lgdyn.io.drop_file import override as apply_drop_override
from lgdyn.sweeps.records import (
    FAILED,
    RUN_CODES,
    Field,
    Prepared,
    SweepAnalysis,
    check_options,
    empty_records,
    failed_field,
    point_values,
)
from lgdyn.sweeps.spec import Design

#: The sections whose keys a drop sweep sets.
SECTIONS = ("drop", "strut", "tire")


@dataclass(frozen=True)
class DropFile:
    """A drop file read once: its tables (overrides applied, SI where read) and its case."""

    data: dict[str, Any]
    case: DropCase

    @property
    def title(self) -> str:
        """The file's title."""
        return self.case.title

    def as_json(self) -> str:
        """The file's tables as JSON (the store's provenance)."""
        return json.dumps(self.data, sort_keys=True, ensure_ascii=True, default=str)


@functools.lru_cache(maxsize=8)
def load_drop_text(text: str, overrides: tuple[str, ...]) -> DropFile:
    """The drop file of TOML ``text`` with its ``--set`` overrides (read once per process)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ParameterError("config", f"not valid TOML: {error}") from None
    for item in overrides:
        apply_drop_override(data, item)
    return DropFile(data=data, case=drop_case(data))


@dataclass(frozen=True)
class DropTarget:
    """A drop file, as text, and the keys a sweep sets in it (``SECTION.KEY``)."""

    text: str
    overrides: tuple[str, ...] = ()

    @property
    def config(self) -> DropFile:
        """The loaded file (cached per process)."""
        return load_drop_text(self.text, self.overrides)

    def is_speed(self, path: str) -> bool:
        """A drop has no forward speed."""
        return False

    def is_data_key(self, path: str) -> bool:
        """Every key is set in the file's tables."""
        return True

    def _split(self, path: str) -> tuple[str, str]:
        section, dot, key = path.partition(".")
        if section not in SECTIONS or not dot or not key or "." in key:
            raise ParameterError(path, "a drop sweep's key is SECTION.KEY of the file's "
                                       f"tables {', '.join(SECTIONS)} (such as "
                                       "strut.gas_pressure)")
        return section, key

    def unit(self, path: str) -> str:
        """The SI unit of ``path``; a :class:`ParameterError` naming it if no drop sweep can
        set it (an unknown key, a text key, a table, the run's own options)."""
        section, key = self._split(path)
        if section == "drop":
            if key in RUN_KEYS:
                raise ParameterError(path, "a key of the run, not of the drop: set it in the "
                                           "file")
            unit = CONDITION_KEYS.get(key)
            if unit is None:
                raise ParameterError(path, "not a number that a sweep can set; numeric keys: "
                                     + ", ".join(k for k, u in CONDITION_KEYS.items() if u))
            return unit
        block = self.config.case.strut if section == "strut" else self.config.case.tire
        specs, tables, _ = block_keys(type(block))
        if key not in specs:
            reason = "a table (its values are not swept one by one)" if key in tables \
                else "no parameter of the block"
            raise ParameterError(path, f"{reason}; parameters: {', '.join(specs)}")
        return str(specs[key].unit)

    def nominal(self, path: str) -> float:
        """The file's value of ``path`` [SI], else the condition's or the block's default."""
        unit = self.unit(path)
        section, key = self._split(path)
        given = self.config.data.get(section, {})
        if key in given:
            return float(quantity(given[key], unit, path))
        case = self.config.case
        owner = case.condition if section == "drop" else (
            case.strut if section == "strut" else case.tire)
        value = getattr(owner, key, None)
        if value is None:
            raise ParameterError(path, "has no value in the file: give its nominal value in "
                                       "the spec")
        return float(value)

    def model(self, values: Mapping[str, float]) -> DropCase:
        """The drop with ``values`` [SI] set in the file's tables, read again."""
        data = copy.deepcopy(self.config.data)
        for path, value in values.items():
            section, key = self._split(path)
            data[section][key] = float(value)
        return drop_case(data)


def _prepare(options: Mapping[str, Any], target: DropTarget, design: Design) -> Prepared:
    check_options(options, (), "drop")
    fields = (
        failed_field(),
        Field("run_status", "1", "the solver's outcome of the drop", dtype="int8",
              flags=RUN_CODES),
        Field("peak_vertical_load", "N", "largest ground force on the tire"),
        Field("peak_vertical_load_time", "s", "when the ground force peaks"),
        Field("peak_strut_force", "N", "largest axial strut force"),
        Field("stroke", "m", "largest stroke"),
        Field("tire_deflection", "m", "largest tire deflection"),
        Field("energy_absorbed", "J", "work done on the strut and the tire up to the lowest "
              "point"),
        Field("efficiency", "1", "energy absorbed over peak load x (stroke + tire "
              "deflection): the whole gear"),
        Field("strut_efficiency", "1", "strut energy over peak strut force x stroke"),
        Field("load_factor", "1", "n = F_peak / W + L (14 CFR 23.725(e))"),
        Field("bottomed", "1", "whether the strut reached its full stroke", dtype="int8",
              flags={"failed": FAILED, "no": 0, "yes": 1}),
    )
    return Prepared("drop", {}, fields)


#: A record's field and the :class:`~lgdyn.analysis.drop.DropTest` attribute it holds.
FIGURES = {"peak_vertical_load": "peak_vertical_load",
           "peak_vertical_load_time": "peak_vertical_load_time",
           "peak_strut_force": "peak_strut_force", "stroke": "max_stroke",
           "tire_deflection": "max_tire_deflection", "energy_absorbed": "energy_absorbed",
           "efficiency": "efficiency", "strut_efficiency": "strut_efficiency",
           "load_factor": "load_factor"}


def _evaluate(prepared: Prepared, target: DropTarget, paths: tuple[str, ...],
              values: FloatArray) -> dict[str, np.ndarray]:
    from lgdyn.analysis.drop import drop_test

    out = empty_records(prepared, values.shape[0])
    for i, row in enumerate(values):
        try:
            case = target.model(point_values(paths, row))
            result = drop_test(case.strut, case.tire, case.condition, **case.run_options)
        except ParameterError:
            out["failed"][i] = 1
            out["run_status"][i] = FAILED
            continue
        out["failed"][i] = 0
        out["run_status"][i] = RUN_CODES[result.status]
        for name, attribute in FIGURES.items():
            out[name][i] = float(getattr(result, attribute))
        out["bottomed"][i] = int(result.bottomed) if result.status == "ok" else FAILED
    return out


#: The registry entry (:data:`lgdyn.sweeps.analyses.ANALYSES`).
DROP = SweepAnalysis("drop", "a drop test in the CS/FAR conditions (lgdyn drop) on a drop "
                     "file's [drop], [strut] and [tire] keys", 1, _prepare, _evaluate,
                     target=DropTarget)
