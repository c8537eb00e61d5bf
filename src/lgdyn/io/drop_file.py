"""A drop-test file (``lgdyn drop``, ``docs/drop_test.md``): its ``[drop]``, ``[strut]`` and
``[tire]`` tables read into the condition, the strut, the tire and the run's options.

The same reader serves ``lgdyn drop`` and a sweep of drops (``lgdyn sweep`` with
``analysis = "drop"``, :mod:`lgdyn.sweeps.drop`), so that a sweep's point is exactly the
drop the command runs with those values.

* ``[drop]``: ``condition`` (``cs25_limit``, ``cs25_takeoff``, ``cs25_reserve``,
  ``cs23_limit`` or ``custom``), ``mass`` (the static weight on the unit over g),
  ``unsprung_mass``, and where the condition does not set them or to override it
  ``sink_speed``, ``lift_ratio``, ``lift_method`` (``force`` or ``effective_mass``),
  ``wing_loading`` (``cs23_limit``), ``gravity``; the run's ``t_end``, ``samples``
  and ``solver``;
* ``[strut]``: the :class:`~lgdyn.components.strut.OleoStrut`'s keys;
* ``[tire]``: ``type`` (a block type on the contact interface with an
  ``outer_radius``: ``vertical_table``) and its keys.

Quantities are SI numbers or strings with units; table keys (``metering_pin_stroke``,
``loads``, ...) are lists of them.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from typing import Any

from lgdyn.core.errors import ParameterError

#: ``[drop]`` keys: the condition's (SI unit; ``None`` for text) and the run's.
CONDITION_KEYS = {"condition": None, "mass": "kg", "unsprung_mass": "kg",
                  "sink_speed": "m/s", "lift_ratio": "1", "lift_method": None,
                  "wing_loading": "N/m**2", "gravity": "m/s**2"}
RUN_KEYS = {"t_end": "s", "samples": None, "solver": None}
SECTIONS = ("title", "drop", "strut", "tire")


@dataclass(frozen=True)
class DropCase:
    """A drop file read: the condition, the strut and tire blocks, the run's options."""

    condition: Any
    strut: Any
    tire: Any
    run_options: dict[str, Any]
    title: str


def check_sections(data: dict[str, Any]) -> None:
    """Refuse a table a drop file does not have, or a missing one."""
    for key in data:
        if key not in SECTIONS:
            raise ParameterError(key, f"unknown table for a drop test; give {', '.join(SECTIONS)}")
    for section in SECTIONS[1:]:
        if not isinstance(data.get(section), dict):
            raise ParameterError(section, f"give a [{section}] table")


def override(data: dict[str, Any], item: str, sections: tuple[str, ...] = SECTIONS[1:]) -> None:
    """Set ``section.key`` from ``--set PATH=VALUE`` (VALUE read as TOML, else as text),
    ``section`` one of ``sections`` (the drop file's tables by default; ``lgdyn runway``
    passes its own)."""
    path, sep, raw = item.partition("=")
    section, dot, key = path.strip().partition(".")
    if not sep or not dot or not key or "." in key:
        raise ParameterError("--set", f"an override is SECTION.KEY=VALUE, such as "
                                      f"strut.gas_pressure=2.7MPa (got {item!r})")
    if section not in sections:
        raise ParameterError(path.strip(), f"unknown table; use one of "
                                           f"{', '.join(sections)}")
    try:
        value: Any = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    table = data.setdefault(section, {})
    if not isinstance(table, dict):
        raise ParameterError(section, "must be a table")
    table[key] = value


def quantity(value: Any, unit: str | None, key: str) -> Any:
    """``value`` in SI ``unit`` (``None``: text, as given)."""
    from lgdyn.io.quantities import parse_quantity

    if unit is None:
        return value
    return parse_quantity(value, unit, key)


def block_keys(cls: type) -> tuple[dict[str, Any], dict[str, str], Any]:
    """A block type's parameter specs, table fields' units and options."""
    from lgdyn.components.parameters import options_of, specs_of

    return specs_of(cls), getattr(cls, "table_units", {}), options_of(cls)


def block(cls: type, table: dict[str, Any], section: str) -> Any:
    """A block from its table: parameters by their declared units, table fields as lists."""
    from lgdyn.components.parameters import required_of

    specs, tables, options = block_keys(cls)
    values: dict[str, Any] = {}
    for key, value in table.items():
        path = f"{section}.{key}"
        if key in specs:
            values[key] = quantity(value, specs[key].unit, path)
        elif key in tables:
            if not isinstance(value, list):
                raise ParameterError(path, "give a list of values")
            values[key] = tuple(quantity(v, tables[key], f"{path}[{i}]")
                                for i, v in enumerate(value))
        elif key in options:
            values[key] = value
        else:
            known = [*specs, *tables, *options]
            raise ParameterError(path, f"unknown key; {section} keys: {', '.join(known)}")
    for key in required_of(cls):
        if key not in values:
            raise ParameterError(f"{section}.{key}", f"must be given in "
                                                     f"[{specs[key].unit}]")
    try:
        return cls(**values)
    except ParameterError as error:
        raise error.within(section) from None


def condition(table: dict[str, Any]) -> tuple[Any, dict[str, Any]]:
    """The ``[drop]`` table's condition and its run keys (SI)."""
    from lgdyn.analysis.drop import drop_condition

    values: dict[str, Any] = {}
    run: dict[str, Any] = {}
    for key, value in table.items():
        path = f"drop.{key}"
        if key in CONDITION_KEYS:
            values[key] = quantity(value, CONDITION_KEYS[key], path)
        elif key in RUN_KEYS:
            run[key] = quantity(value, RUN_KEYS[key], path)
        else:
            raise ParameterError(path, "unknown key; drop keys: "
                                       f"{', '.join([*CONDITION_KEYS, *RUN_KEYS])}")
    for key in ("mass", "unsprung_mass"):
        if key not in values:
            raise ParameterError(f"drop.{key}", "must be given in [kg]")
    regulation = values.pop("condition", "custom")
    try:
        return drop_condition(regulation, **values), run
    except ParameterError as error:
        raise error.within("drop") from None


def run_options(run: dict[str, Any]) -> dict[str, Any]:
    """The keyword options of :func:`lgdyn.analysis.drop.drop_test` from the run keys."""
    options: dict[str, Any] = {}
    if "t_end" in run:
        options["t_end"] = run["t_end"]
    if "samples" in run:
        samples = run["samples"]
        if isinstance(samples, bool) or not isinstance(samples, int) or not 2 <= samples <= 100_000:
            raise ParameterError("drop.samples", f"must be a whole number from 2 to 100000 "
                                                 f"(got {samples!r})")
        options["samples"] = samples
    if "solver" in run:
        options["solver"] = run["solver"]
    return options


def tire_type(table: dict[str, Any]) -> type:
    """The block type named by ``[tire] type``: one on the contact interface with an
    ``outer_radius``."""
    from lgdyn.components.catalogue import block_types

    name = table.get("type")
    types = block_types()
    if name not in types or "outer_radius" not in getattr(types[name],
                                                          "__dataclass_fields__", {}):
        fitting = [n for n, c in types.items()
                   if "outer_radius" in getattr(c, "__dataclass_fields__", {})]
        raise ParameterError("tire.type", f"give a tire with an outer radius on the "
                                          f"contact interface: {', '.join(fitting)} "
                                          f"(got {name!r})")
    return types[name]


def drop_case(data: dict[str, Any]) -> DropCase:
    """The drop a file's tables (overrides applied, sections checked) describe."""
    from lgdyn.components.strut import OleoStrut

    check_sections(data)
    drop, run = condition(data["drop"])
    strut = block(OleoStrut, data["strut"], "strut")
    tire_table = dict(data["tire"])
    cls = tire_type(tire_table)
    tire_table.pop("type")
    tire = block(cls, tire_table, "tire")
    return DropCase(condition=drop, strut=strut, tire=tire, run_options=run_options(run),
                    title=str(data.get("title", "")))
