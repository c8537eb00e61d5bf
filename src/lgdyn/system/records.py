"""Records: the named tuples through which block equations read states, inputs and parameters.

One record type per list of field names, made once (``x.deflection``,
``u.contact_vy``, ``p.caster``).  NumPy evaluation fills them with arrays
over a batch; the generated compiled code (:mod:`lgdyn.system.codegen`)
declares its own record types of the same fields for numba.
"""

from __future__ import annotations

import functools
from collections import namedtuple
from typing import Any


@functools.cache
def record_type(fields: tuple[str, ...]) -> Any:
    """The named-tuple type with ``fields``, made once per field list."""
    return namedtuple("Record", fields)


def record(fields: tuple[str, ...], values: tuple[Any, ...] | list[Any]) -> Any:
    """A record of ``values`` under ``fields``."""
    return record_type(tuple(fields))(*values)
