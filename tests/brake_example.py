"""The brake chatter example as a model, read from ``examples/brake_chatter.toml``.

The general configuration form (``[[block]]``, ``[[connection]]``,
``[operating_point]``, ``[run]``) is read here by a few lines over the public
pieces (``block_types``, the parameters' declared units, ``BlockModel``) until
``lgdyn.io.config`` reads it; the tests and ``docs/brake_chatter.py`` use this.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from lgdyn.components import block_types
from lgdyn.io.quantities import parse_quantity
from lgdyn.system.model import BlockModel, Operating

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "brake_chatter.toml"


def load_example(path: Path = EXAMPLE, **changes: Any) -> tuple[BlockModel, float, str]:
    """The model, the run's speed [m/s] and the title; ``changes`` set ``block.parameter``
    values [SI] before the model is built."""
    data = tomllib.loads(path.read_text())
    types = block_types()
    blocks = {}
    for table in data["block"]:
        cls = types[table["type"]]
        specs = cls.parameter_specs()
        values = {key: parse_quantity(value, specs[key].unit, f"{table['name']}.{key}")
                  for key, value in table.items() if key not in ("name", "type")}
        for path_, value in changes.items():
            block, _, name = path_.partition(".")
            if block == table["name"]:
                values[name] = value
        blocks[table["name"]] = cls(**values)
    connections = tuple((c["from"], c["to"]) for c in data.get("connection", ()))
    point = data.get("operating_point", {})
    operating = Operating(hold=tuple(point.get("hold", ())),
                          adjust=tuple(point.get("adjust", ())),
                          targets=dict(point.get("targets", {})))
    speed = parse_quantity(data["run"]["speed"], "m/s", "run.speed")
    return BlockModel(blocks=blocks, connections=connections, operating=operating), speed, \
        data["title"]
