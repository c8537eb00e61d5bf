"""Parameter layouts: which slot of a compiled kernel's parameter vector holds ``block.name``.

The compiled right-hand side (:mod:`lgdyn.system.codegen`) reads one flat
vector ``p`` per run.  A :class:`ParameterLayout` is the only thing that
knows where each block's parameter lies in it: the generated code is
written from the layout, and :meth:`ParameterLayout.vectors` fills the
vectors from the blocks, so no kernel reads a hand-written index.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from lgdyn.components.block import Block, Table
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray


@dataclass(frozen=True)
class ParameterSlot:
    """Where one parameter lies: ``offset`` and, for a :class:`Table`, its ``shape``."""

    block: str
    name: str
    offset: int
    shape: tuple[int, ...] = ()

    @property
    def size(self) -> int:
        """Number of entries."""
        return int(np.prod(self.shape)) if self.shape else 1

    @property
    def path(self) -> str:
        """``block.name``."""
        return f"{self.block}.{self.name}"


@dataclass(frozen=True)
class ParameterLayout:
    """The slots of every block's parameters, in block order."""

    slots: tuple[ParameterSlot, ...]

    @property
    def size(self) -> int:
        """Length of the parameter vector."""
        return sum(s.size for s in self.slots)

    def slot(self, path: str) -> ParameterSlot:
        """The slot of ``block.name``."""
        for s in self.slots:
            if s.path == path:
                return s
        raise ParameterError(path, "no such kernel parameter")

    def of_block(self, block: str) -> tuple[ParameterSlot, ...]:
        """The slots of one block, in its record's field order."""
        return tuple(s for s in self.slots if s.block == block)

    def vectors(self, blocks: Mapping[str, Block]) -> FloatArray:
        """The parameter vectors ``(*batch, P)`` of ``blocks`` (swept values broadcast)."""
        columns: list[tuple[ParameterSlot, object]] = []
        shapes = []
        for name, block in blocks.items():
            values = block.parameter_values()
            for s in self.of_block(name):
                value = values[s.name]
                columns.append((s, value))
                if not isinstance(value, Table):
                    shapes.append(np.shape(value))
        batch = np.broadcast_shapes(*shapes)
        out = np.empty((*batch, self.size))
        for s, value in columns:
            if isinstance(value, Table):
                out[..., s.offset:s.offset + s.size] = value.values.ravel()
            else:
                out[..., s.offset] = value
        return out


def parameter_layout(blocks: Mapping[str, Block]) -> ParameterLayout:
    """The layout of ``blocks``' parameters: each block's record fields in order."""
    slots = []
    offset = 0
    for name, block in blocks.items():
        for field, value in block.parameter_values().items():
            shape = value.values.shape if isinstance(value, Table) else ()
            slot = ParameterSlot(block=name, name=field, offset=offset, shape=shape)
            slots.append(slot)
            offset += slot.size
    return ParameterLayout(slots=tuple(slots))
