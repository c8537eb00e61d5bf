"""The input pedigree of a configuration: each parameter's value, unit, meaning, the
model's source, and where the value came from (given in the configuration, computed from
seed 000's tire list, or the model's default), and the tire list's estimated keys.

A tire parameter computed from the ``[tire_data]`` list is traced to the list's keys it
rests on (:func:`tire_data_keys`): each key of the full list (given and estimated) is
perturbed in turn and the tire type's own reader of the list
(:data:`lgdyn.components.tires.data.FROM_DATA`) run again; the parameters that move rest
on that key.  Where one of those keys was estimated by seed 000's rules (not measured),
the parameter's origin says so, with the rule, and the row is marked estimated.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from lgdyn.components.tires.data import FROM_DATA, TireData
from lgdyn.io.config import Config

GIVEN = "given in the configuration"
DEFAULT = "the model's default (not given)"
#: The opening of the origin of a tire parameter computed from the [tire_data] list.
FROM_TIRE_DATA = "from [tire_data]"
#: The relative step of the trace (and the absolute one of a key whose value is zero).
TRACE_STEP = 1e-6
TIRE_DATA = "tire_data"
#: The template form's sections that hold a model.
SECTIONS = ("gear", "tire", "dual_wheels", "fuselage")


@dataclass(frozen=True)
class Row:
    """One parameter of the pedigree."""

    path: str
    value: str
    unit: str
    description: str
    model: str
    source: str
    origin: str
    estimated: bool = False

    @property
    def from_tire_data(self) -> bool:
        """Whether the value was computed from the tire list rather than given."""
        return self.origin.startswith(FROM_TIRE_DATA)


def components(config: Config) -> dict[str, Any]:
    """The model's components (blocks) by their path prefix."""
    model = config.model
    if config.general:
        return dict(model.blocks)  # type: ignore[union-attr]
    return {name: getattr(model, name) for name in SECTIONS
            if getattr(model, name, None) is not None}


def _given(raw: dict[str, Any], config: Config, prefix: str) -> set[str]:
    if config.general:
        for table in raw.get("block", ()):
            if isinstance(table, dict) and table.get("name") == prefix:
                return set(table)
        return set()
    table = raw.get(prefix, {})
    return set(table) if isinstance(table, dict) else set()


def _shown(value: Any) -> str:
    try:
        number = float(value)
    except (TypeError, ValueError):
        return str(value)
    return f"{number:.6g}"


def tire_data_keys(config: Config, type_name: str) -> dict[str, tuple[str, ...]]:
    """The ``[tire_data]`` keys each parameter of tire type ``type_name`` rests on (see the
    module's description), in the list's order."""
    values = {k: v for k, v in config.si.get(TIRE_DATA, {}).items() if k != "estimated"}
    reader = FROM_DATA[type_name]
    base = reader(TireData(**values))
    found: dict[str, list[str]] = {name: [] for name in base}
    for key, value in values.items():
        step = TRACE_STEP * abs(float(value)) or TRACE_STEP
        moved = reader(TireData(**{**values, key: float(value) + step}))
        for name, before in base.items():
            if not np.isclose(moved[name], before, rtol=1e-12, atol=0.0):
                found[name].append(key)
    return {name: tuple(keys) for name, keys in found.items()}


def _traced(keys: tuple[str, ...], rules: dict[str, str]) -> tuple[str, bool]:
    """The origin of a parameter resting on ``keys`` of the list, and whether one of them
    was estimated (``rules``: the estimated keys and their rules)."""
    named = [f"{k} (estimated: {rules[k]})" if k in rules else k for k in keys]
    return (f"{FROM_TIRE_DATA}: " + (", ".join(named) if named else
                                     "the list lacks it (the tire reader's zero)"),
            any(k in rules for k in keys))


def pedigree(config: Config, raw: dict[str, Any]) -> list[Row]:
    """Every parameter of the configuration's model; ``raw`` is its TOML as read."""
    rows = []
    from_data = TIRE_DATA in raw
    rules = estimates(config)
    for prefix, block in components(config).items():
        given = _given(raw, config, prefix)
        cls = type(block)
        traced = tire_data_keys(config, cls.type_name) if (
            from_data and prefix == "tire" and cls.type_name in FROM_DATA) else {}
        for name, spec in cls.parameter_specs().items():
            value = getattr(block, name, None)
            if value is None:
                continue
            estimated = False
            if name in given:
                origin = GIVEN
            elif name in traced:
                origin, estimated = _traced(traced[name], rules)
            else:
                origin = DEFAULT
            rows.append(Row(path=f"{prefix}.{name}", value=_shown(value), unit=spec.unit,
                            description=spec.description, model=cls.type_name,
                            source=str(getattr(cls, "source", "") or "not recorded"),
                            origin=origin, estimated=estimated))
    return rows


def estimates(config: Config) -> dict[str, str]:
    """Seed 000's estimates of the ``[tire_data]`` list: each estimated key and its rule."""
    data = config.si.get(TIRE_DATA, {})
    return dict(data.get("estimated", {})) if isinstance(data, dict) else {}
