"""What each block type reads, writes and needs: the data of ``lgdyn blocks``.

For every type of :func:`~lgdyn.components.catalogue.block_types`: its states,
inputs (potential or flow, with defaults), outputs, parameters (unit, bound,
default, description, symbol), options, settings and source.  Signals that
depend on the instance (a Pade order, the heave of a dual-wheel axle) are
read from the type's default instance: its defaults, and 1 in SI for each
required parameter.  They are compared with the instance at 2 in SI; where
the signals differ, they depend on the parameter values and are marked so.
"""

from __future__ import annotations

import dataclasses
import inspect
from typing import Any

from lgdyn.components.base import Component
from lgdyn.components.block import Block
from lgdyn.components.catalogue import block_types
from lgdyn.components.parameters import required_of, settings_of
from lgdyn.core.errors import ParameterError
from lgdyn.core.signals import Signal
from lgdyn.io.blocks import NESTED


def block_type(name: str) -> type[Block]:
    """The block type called ``name``, or an error that lists them."""
    types = block_types()
    if name not in types:
        raise ParameterError("TYPE", f"unknown block type {name!r}; choose one of "
                                     f"{', '.join(types)}")
    return types[name]


def _instance(cls: type[Block], value: float) -> Block | None:
    """The type with its defaults and ``value`` for each required parameter, if valid."""
    try:
        return cls(**{name: value for name in required_of(cls)})
    except (ParameterError, TypeError, ValueError):
        return None


def _signals(block: Block | type[Block]) -> tuple[tuple[Signal, ...], ...]:
    if isinstance(block, Block):
        return block.state_signals(), block.input_signals(), block.output_signals()
    return block.state_declarations, block.input_declarations, block.output_declarations


def _signal(signal: Signal, role: str) -> dict[str, Any]:
    entry: dict[str, Any] = {"name": signal.name, "unit": signal.unit,
                             "description": signal.description}
    if role == "input":
        entry["kind"] = "flow" if signal.flow else "potential"
        entry["default"] = signal.default
    if role == "state" and (signal.size > 1 or signal.vector):
        entry["size"] = signal.size
    return entry


def describe(name: str) -> dict[str, Any]:
    """One block type as JSON-ready data (SI)."""
    cls = block_type(name)
    one, two = _instance(cls, 1.0), _instance(cls, 2.0)
    signals = _signals(one if one is not None else cls)
    if one is None:
        signals_from = "the type's declarations (no default instance could be built)"
    elif two is not None and _signals(two) != signals:
        signals_from = ("the instance with every default and 1 in SI for each required "
                        "parameter; they depend on the parameter values")
    else:
        signals_from = "the default instance"
    parameters = _parameters(cls)
    nested = {}
    if cls in NESTED:
        field_name, nested_cls = NESTED[cls]
        nested[field_name] = {"type": nested_cls.type_name,
                              "parameters": _parameters(nested_cls)}
    options = {key: {"choices": list(o.choices), "default": o.choices[0],
                     "description": o.description} for key, o in cls.option_specs().items()}
    settings = {key: {"choices": list(o.choices), "default": o.choices[0],
                      "description": o.description} for key, o in settings_of(cls).items()}
    states, inputs, outputs = signals
    doc = inspect.getdoc(cls) or ""
    return {"type": name, "class": f"{cls.__module__}.{cls.__qualname__}",
            "summary": doc.split("\n\n")[0].replace("\n", " "),
            "source": cls.source, "signals_from": signals_from,
            "states": [_signal(s, "state") for s in states],
            "inputs": [_signal(s, "input") for s in inputs],
            "outputs": [_signal(s, "output") for s in outputs],
            "multiplier_outputs": list(cls.multiplier_outputs),
            "feedthrough": cls.feedthrough,
            "parameters": parameters, "nested": nested, "options": options,
            "settings": settings}


def _parameters(cls: type[Component]) -> dict[str, dict[str, Any]]:
    fields = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    out = {}
    for key, spec in cls.parameter_specs().items():
        default = fields[key].default
        out[key] = {
            "unit": spec.unit, "bound": spec.bound.value, "description": spec.description,
            "symbol": spec.symbol, "optional": spec.optional,
            "default": None if default is dataclasses.MISSING else default,
            "required": key in required_of(cls)}
    return out


def describe_all() -> dict[str, dict[str, Any]]:
    """Every block type, by name."""
    return {name: describe(name) for name in block_types()}


def _number(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float | int) else str(value)


def _parameter_lines(parameters: dict[str, dict[str, Any]], indent: str) -> list[str]:
    lines = []
    for key, p in parameters.items():
        status = ("required" if p["required"] else "optional" if p["optional"]
                  else f"default {_number(p['default'])}")
        symbol = f" ({p['symbol']})" if p["symbol"] else ""
        lines.append(f"{indent}{key} [{p['unit']}] {p['bound']}, {status}: "
                     f"{p['description']}{symbol}")
    return lines


def describe_text(entry: dict[str, Any]) -> str:
    """One block type as text."""
    lines = [f"{entry['type']}  ({entry['class']})", f"  {entry['summary']}"]
    if entry["source"]:
        lines.append(f"  source: {entry['source']}")
    lines.append(f"  signals of {entry['signals_from']}:")
    for title, role in (("states", "states"), ("inputs", "inputs"), ("outputs", "outputs")):
        if not entry[role]:
            lines.append(f"  {title}: none")
            continue
        lines.append(f"  {title}:")
        for s in entry[role]:
            extra = ""
            if role == "inputs":
                extra = " flow (sums its drivers, 0 without)" if s["kind"] == "flow" else (
                    " potential, required" if s["default"] is None
                    else f" potential, default {_number(s['default'])}")
            if "size" in s:
                extra = f" vector of {s['size']}"
            if s["name"] in entry["multiplier_outputs"]:
                extra = " (a constraint multiplier)"
            lines.append(f"    {s['name']} [{s['unit']}]{extra}: {s['description']}")
    lines.append("  parameters:" if entry["parameters"] else "  parameters: none")
    lines += _parameter_lines(entry["parameters"], "    ")
    for key, table in entry["nested"].items():
        lines.append(f"  [[block.{key}]] tables, each a {table['type']}:")
        lines += _parameter_lines(table["parameters"], "    ")
    for title, kind in (("options", "options"), ("settings ([run])", "settings")):
        if entry[kind]:
            lines.append(f"  {title}:")
            for key, o in entry[kind].items():
                lines.append(f"    {key}: {' | '.join(o['choices'])} (default "
                             f"{o['default']}): {o['description']}")
    return "\n".join(lines)
