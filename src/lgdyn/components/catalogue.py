"""The registries: gear structures and tire models by configuration type, and every block.

``STRUCTURES`` and ``TIRES`` hold what the ``[gear]`` and ``[tire]`` tables may
name.  :func:`block_types` gives every block type by its ``type_name`` (what a
``[[block]]`` table of the general form may name): each concrete subclass of
:class:`~lgdyn.components.block.Block` that declares one.
"""

from __future__ import annotations

from lgdyn.components.base import Structure, Tire
from lgdyn.components.block import Block
from lgdyn.components.registry import Registry

STRUCTURES: Registry[type[Structure]] = Registry("structure")
TIRES: Registry[type[Tire]] = Registry("tire")


def block_types() -> dict[str, type[Block]]:
    """Every block type by its ``type_name``, sorted; a name used twice is an error."""
    found: dict[str, type[Block]] = {}
    pending = list(Block.__subclasses__())
    while pending:
        cls = pending.pop()
        pending.extend(cls.__subclasses__())
        name = cls.__dict__.get("type_name") or ""
        if not name or cls.__name__.startswith("_"):
            continue
        if name in found and found[name] is not cls:
            raise ValueError(f"block type {name!r} is declared by {found[name].__name__} "
                             f"and {cls.__name__}")
        found[name] = cls
    return dict(sorted(found.items()))
