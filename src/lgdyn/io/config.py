"""TOML configuration of a gear study.

Layout::

    title = "optional text"
    [gear]
    type = "torsion"          # a registered structure
    caster = "0.1 m"          # each parameter: SI number or "<number> <unit>"
    [tire]
    type = "relaxation"       # a registered tire model
    [tire_data]               # optional: seed 000's tire list; fills [tire]'s missing keys
    [dual_wheels]             # optional: two wheels and the corotation moment
    [fuselage]                # optional, with [[fuselage.modes]]: the airframe
    [run]
    speed = "80 m/s"          # optional default speed

The general form (``[[block]]`` and ``[[connection]]`` tables) is read by
:mod:`lgdyn.io.blocks` into a :class:`~lgdyn.system.model.BlockModel`; a
file is in one form or the other.

Every key is checked: unknown keys, missing parameters, wrong units and
invalid values end in a :class:`~lgdyn.core.errors.ParameterError` that
names the key.  Units are converted to SI once, here.
"""

from __future__ import annotations

import json
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

from lgdyn.components import STRUCTURES, TIRES
from lgdyn.components.base import Component
from lgdyn.components.elements import DualWheels, Fuselage, FuselageMode
from lgdyn.components.parameters import required_of
from lgdyn.components.registry import Registry
from lgdyn.components.tires.data import TireData, tire_parameters
from lgdyn.core.errors import ParameterError
from lgdyn.io.blocks import is_general, override_target, parse_general, refuse_mixed
from lgdyn.io.quantities import NOT_DECIMAL as _NOT_DECIMAL
from lgdyn.io.quantities import parse_quantity
from lgdyn.system import SPEED, GearModel
from lgdyn.system.model import BlockModel

if TYPE_CHECKING:
    from lgdyn.analysis.model_check import CheckCase

_SECTIONS = ("gear", "tire", "tire_data", "run", "dual_wheels", "fuselage")
_RUN_KEYS = {"speed": SPEED}


@dataclass(frozen=True)
class Config:
    """A loaded configuration.

    Attributes
    ----------
    model
        The gear and tire (the template form), or the blocks and their connections (the
        general form).
    speed
        ``[run] speed`` [m/s], or ``None``.
    title
        Optional title.
    si
        The configuration with every quantity in SI, JSON-ready.
    """

    model: GearModel | BlockModel
    speed: float | None
    title: str
    si: dict[str, Any]
    checks: tuple[CheckCase, ...] = ()
    #: The configuration as its file gives it, before the ``--set`` overrides (``None``
    #: where there were none), made on demand: a braking point that Newton cannot reach
    #: from the guess under the overrides is carried over from that one's
    #: (:func:`lgdyn.cli.operating.point_at`).
    unmodified: Callable[[], Config] | None = field(default=None, compare=False, repr=False)

    def as_json(self) -> str:
        """The SI configuration as one ASCII JSON string (for file attributes)."""
        return json.dumps(self.si, sort_keys=True, ensure_ascii=True)

    @property
    def general(self) -> bool:
        """Whether the configuration is in the general form (blocks and connections)."""
        return isinstance(self.model, BlockModel)

    def template(self, command: str) -> GearModel:
        """The template's model, for a command that needs its slots (``[gear]``, ``[tire]``)."""
        if not isinstance(self.model, GearModel):
            raise ParameterError(command, "needs the [gear]/[tire] form of the "
                                          "configuration (it reads the template's slots); "
                                          "this one lists [[block]] tables")
        return self.model


def read_toml(path: str | Path) -> dict[str, Any]:
    """The parsed TOML file ``path``; one line naming the file where it cannot be read."""
    path = Path(path)
    try:
        # utf-8-sig: a byte-order mark, which some Windows editors write, is skipped.
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as error:
        raise ParameterError(str(path), f"cannot read the configuration: not UTF-8 text "
                                        f"(byte {error.start}: {error.reason})") from None
    except OSError as error:
        raise ParameterError(str(path), "cannot read the configuration: "
                                        f"{error.strerror or error}") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ParameterError(str(path), f"not valid TOML: {error}") from None


def load_config(path: str | Path, overrides: list[str] | tuple[str, ...] = ()) -> Config:
    """Read a TOML file, apply ``PATH=VALUE`` overrides and build the model."""
    data = read_toml(path)
    for item in overrides:
        apply_override(data, item)
    config = parse_config(data, Path(path).parent)
    if overrides:
        # a partial of this module's function, not a lambda: the Config still pickles
        config = replace(config, unmodified=partial(load_config, path))
    return config


def apply_override(data: dict[str, Any], item: str) -> None:
    """Set ``section.key`` in ``data`` from ``PATH=VALUE`` (VALUE read as TOML, else text)."""
    path, sep, raw = item.partition("=")
    path = path.strip()
    if not sep or not path:
        raise ParameterError(
            "--set", f"an override is PATH=VALUE, such as gear.caster=0.12 (got {item!r})"
        )
    section, dot, key = path.partition(".")
    if not dot or not key or "." in key:
        raise ParameterError(path, "an override path is SECTION.KEY, such as gear.caster")
    general = is_general(data)
    if not general and section not in _SECTIONS:
        raise ParameterError(
            path, f"unknown section {section!r}; use one of {', '.join(_SECTIONS)}"
        )
    raw = raw.strip()
    if _NOT_DECIMAL.match(raw):
        # TOML would read 0x10 or 1_000 as an integer; a quantity is written in decimal.
        raise ParameterError(path, f"cannot read {raw!r}: write a decimal number, such as "
                                   "1000, 0.25 or 1e3")
    try:
        value: Any = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    table = (override_target(data, path, section, key) if general
             else data.setdefault(section, {}))
    if not isinstance(table, dict):
        raise ParameterError(section, "must be a table")
    table[key] = value


def parse_config(data: dict[str, Any], folder: Path | None = None) -> Config:
    """Build a :class:`Config` from parsed TOML data; files it names are relative to
    ``folder`` (the configuration's)."""
    refuse_mixed(data)
    title = data.get("title", "")
    if not isinstance(title, str):
        raise ParameterError("title", "must be a string")
    if is_general(data):
        blocks, speed, si = parse_general(data, folder)
        return Config(model=blocks, speed=speed, title=title, si={"title": title, **si},
                      checks=_checks(data.get("check", []), blocks))
    for key in data:
        if key not in (*_SECTIONS, "title", "check"):
            raise ParameterError(
                key, f"unknown top-level key; use {', '.join(_SECTIONS)} or title "
                "(or the general form's [[block]] and [[connection]] tables)"
            )
    gear, gear_si = _component(data, "gear", STRUCTURES)
    tire_data, tire_data_si = _tire_data(data)
    tire, tire_si = _component(
        data, "tire", TIRES,
        None if tire_data is None else lambda kind: tire_parameters(tire_data, kind))
    run = _table(data, "run", required=False)
    run_si: dict[str, Any] = {}
    kinematics = run.get("kinematics", "small_angle")
    for key, value in run.items():
        if key == "kinematics":
            continue
        if key not in _RUN_KEYS:
            raise ParameterError(
                f"run.{key}", f"unknown key; valid: {', '.join([*_RUN_KEYS, 'kinematics'])}"
            )
        spec = _RUN_KEYS[key]
        number = parse_quantity(value, spec.unit, f"run.{key}")
        try:
            run_si[key] = spec.check(number)
        except ParameterError as error:
            raise error.within("run") from None
    dual, dual_si = _dual(data)
    fuselage, fuselage_si = _fuselage(data)
    model = GearModel(gear=gear, tire=tire, kinematics=kinematics,  # type: ignore[arg-type]
                      dual=dual, fuselage=fuselage)
    if "kinematics" in run:
        run_si["kinematics"] = kinematics
    si = {"title": title, "gear": gear_si, "tire": tire_si, "run": run_si}
    if dual is not None:
        si["dual_wheels"] = dual_si
    if fuselage is not None:
        si["fuselage"] = fuselage_si
    if tire_data is not None:
        si["tire_data"] = tire_data_si
    speed = run_si.get("speed")
    checks = _checks(data.get("check", []), model)
    return Config(model=model, speed=None if speed is None else float(speed), title=title, si=si,
                  checks=checks)


_CHECK_KEYS = {"label", "kind", "quantity", "test", "lateral_force", "yaw_moment", "set"}


def _checks(entries: Any, model: GearModel | BlockModel) -> tuple[CheckCase, ...]:
    """``[[check]]`` tables: model checks against ground tests (seed 001, section 2.7)."""
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        raise ParameterError("check", "write model checks as [[check]] tables")
    if not entries:
        return ()
    from lgdyn.analysis.model_check import CheckCase  # and scipy.linalg: only for checks

    cases = []
    for number, entry in enumerate(entries, start=1):
        key = f"check[{number}]"
        unknown = set(entry) - _CHECK_KEYS
        if unknown:
            raise ParameterError(f"{key}.{sorted(unknown)[0]}",
                                 f"unknown key; valid: {', '.join(sorted(_CHECK_KEYS))}")
        kind, quantity = entry.get("kind"), entry.get("quantity")
        if kind not in ("static", "modal") or not isinstance(quantity, str):
            raise ParameterError(key, "needs kind = 'static' or 'modal' and a quantity")
        if "test" not in entry:
            raise ParameterError(f"{key}.test", "missing: the measured value")
        unit = "Hz" if kind == "modal" else ("rad" if quantity == "yaw" else "m")
        changes = entry.get("set", {})
        if not isinstance(changes, dict):
            raise ParameterError(f"{key}.set", "must be a table of PATH = VALUE")
        cases.append(CheckCase(
            label=str(entry.get("label", key)), kind=kind, quantity=quantity,
            test=parse_quantity(entry["test"], unit, f"{key}.test"),
            lateral_force=parse_quantity(entry.get("lateral_force", 0.0), "N",
                                         f"{key}.lateral_force"),
            yaw_moment=parse_quantity(entry.get("yaw_moment", 0.0), "N*m", f"{key}.yaw_moment"),
            changes={path: parse_quantity(value, model.spec(path).unit, f"{key}.set.{path}")
                     for path, value in changes.items()},
        ))
    return tuple(cases)


def _element(table: dict[str, Any], key: str, cls: type[Component],
             extra: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
    """One element from a table of quantities, every key checked against its specs."""
    specs = cls.parameter_specs()
    values: dict[str, Any] = {}
    for name, raw in table.items():
        if name not in specs:
            raise ParameterError(f"{key}.{name}", f"unknown key; valid: {', '.join(specs)}")
        values[name] = parse_quantity(raw, specs[name].unit, f"{key}.{name}")
    missing = [name for name in required_of(cls) if name not in values]
    if missing:
        raise ParameterError(f"{key}.{missing[0]}", f"missing; [{key}] needs "
                             + ", ".join(f"{m} [{specs[m].unit}]" for m in missing))
    try:
        element = cls(**values, **(extra or {}))
    except ParameterError as error:
        raise error.within(key.split("[")[0]) from None
    return element, {k: getattr(element, k) for k in specs}


def _dual(data: dict[str, Any]) -> tuple[DualWheels | None, dict[str, Any]]:
    """``[dual_wheels]``: two wheels on one axle and the corotation moment (seed 000 eq 28)."""
    table = _table(data, "dual_wheels", required=False)
    if "dual_wheels" not in data:
        return None, {}
    dual, si = _element(table, "dual_wheels", DualWheels)
    return dual, si


def _tire_data(data: dict[str, Any]) -> tuple[TireData | None, dict[str, Any]]:
    """``[tire_data]``: seed 000's tire parameter list, with its estimates."""
    if "tire_data" not in data:
        return None, {}
    given, _ = _element(_table(data, "tire_data", required=False), "tire_data", TireData)
    full, sources = given.estimated()
    values = {f: getattr(full, f) for f in TireData.parameter_specs()
              if getattr(full, f) is not None}
    return given, {**values, "estimated": sources}


def _fuselage(data: dict[str, Any]) -> tuple[Fuselage | None, dict[str, Any]]:
    """``[fuselage]`` and its ``[[fuselage.modes]]``: seed 000 eqs 22-24."""
    table = dict(_table(data, "fuselage", required=False))
    if "fuselage" not in data:
        return None, {}
    entries = table.pop("modes", [])
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        raise ParameterError("fuselage.modes", "write each mode as a [[fuselage.modes]] table "
                                               "(modal_mass, modal_stiffness, shape_lateral, "
                                               "shape_yaw, shape_roll)")
    modes, modes_si = [], []
    for number, entry in enumerate(entries, start=1):
        mode, mode_si = _element(entry, f"fuselage.modes[{number}]", FuselageMode)
        modes.append(mode)
        modes_si.append(mode_si)
    fuselage, si = _element(table, "fuselage", Fuselage, {"modes": tuple(modes)})
    return fuselage, {**si, "modes": modes_si}


def _table(data: dict[str, Any], name: str, *, required: bool) -> dict[str, Any]:
    table = data.get(name)
    if table is None:
        if required:
            raise ParameterError(name, f"missing section [{name}]")
        return {}
    if not isinstance(table, dict):
        raise ParameterError(name, f"must be a table [{name}]")
    return table


def _component(
    data: dict[str, Any], section: str, registry: Registry[Any],
    defaults: Callable[[str], dict[str, float]] | None = None,
) -> tuple[Component, dict[str, Any]]:
    """One registered component; ``defaults(type)`` fills the keys the table leaves out."""
    table = _table(data, section, required=True)
    if "type" not in table:
        raise ParameterError(f"{section}.type", f"missing; choose one of {', '.join(registry)}")
    try:
        cls = registry.get(table["type"])
    except ParameterError as error:
        raise error.within(section) from None
    specs = cls.parameter_specs()
    options = cls.option_specs()
    values: dict[str, Any] = {}
    for key, raw in table.items():
        if key == "type":
            continue
        if key in options:
            try:
                values[key] = options[key].check(raw)
            except ParameterError as error:
                raise error.within(section) from None
            continue
        if key not in specs:
            valid = ", ".join([*specs, *options]) or "none"
            raise ParameterError(
                f"{section}.{key}", f"unknown key for {section} type {table['type']!r}; "
                f"valid: {valid}"
            )
        values[key] = parse_quantity(raw, specs[key].unit, f"{section}.{key}")
    if defaults is not None:
        try:
            filled = defaults(table["type"])
        except ParameterError:
            # The data cannot give this model its parameters: that matters only
            # where the table itself leaves a required one out.
            if any(name not in values for name in required_of(cls)):
                raise
            filled = {}
        for key, value in filled.items():
            values.setdefault(key, value)
    missing = [name for name in required_of(cls) if name not in values]
    if missing:
        raise ParameterError(
            f"{section}.{missing[0]}",
            f"missing; {section} type {table['type']!r} needs "
            + ", ".join(f"{m} [{specs[m].unit}]" for m in missing),
        )
    try:
        component = cls(**values)
    except ParameterError as error:
        raise error.within(section) from None
    si = {"type": table["type"],
          **{k: getattr(component, k) for k in [*specs, *options]
             if getattr(component, k) is not None}}
    return component, si
