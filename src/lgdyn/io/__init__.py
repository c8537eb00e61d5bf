"""The edge: configuration files with units, result files.

The names below are imported on first use (PEP 562), so that importing one
of them does not load the others (``parse_option`` needs no model).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from lgdyn.io.config import Config, load_config, parse_config
    from lgdyn.io.files import save_dataset
    from lgdyn.io.quantities import parse_option, parse_quantity, parse_range

_HOMES = {
    "Config": "lgdyn.io.config",
    "load_config": "lgdyn.io.config",
    "parse_config": "lgdyn.io.config",
    "save_dataset": "lgdyn.io.files",
    "parse_option": "lgdyn.io.quantities",
    "parse_quantity": "lgdyn.io.quantities",
    "parse_range": "lgdyn.io.quantities",
}

__all__ = [
    "Config",
    "load_config",
    "parse_config",
    "parse_option",
    "parse_quantity",
    "parse_range",
    "save_dataset",
]


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOMES[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_HOMES])
