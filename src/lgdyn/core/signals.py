"""Named, unit-carrying signals and states: how blocks declare what they read and write.

A block (:mod:`lgdyn.components.block`) lists its states, inputs and outputs
as :class:`Signal` declarations.  A signal's name is local to its block, with
dots for grouping (``contact.vy``); the interconnection
(:mod:`lgdyn.system.diagram`) joins an output to inputs of the same unit.

Two kinds of input, after the acausal modelling languages' potential and
flow variables (Modelica Language Specification 3.6, section 9.2):

* a **potential** input (kinematics, a speed, a command) takes exactly one
  driver, or its declared default;
* a **flow** input (a force or a moment applied to a structure) sums every
  output connected to it, and is zero with none.

Units are SI strings in the form used by the parameter declarations
(``"N*m"``, ``"m/s"``, ``"rad"``); :func:`same_unit` compares them.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Signal:
    """One named quantity of a block.

    Attributes
    ----------
    name
        Local name, a dotted identifier such as ``contact.vy`` or ``deflection``.
    unit
        SI unit, such as ``"m/s"``.
    description
        One line: what it is, with its sign convention.
    flow
        For an input: summed over all its drivers, zero with none.
    default
        For a potential input: the value [SI] it takes with no driver
        (``None``: a driver is required).
    size
        For a state: its number of components (a vector state, such as a
        delay line's memory); signals are scalars.
    vector
        For a state: a vector (components first) even with one component,
        such as a delay line of order 1; a state with ``size > 1`` is one.
    """

    name: str
    unit: str
    description: str
    flow: bool = False
    default: float | None = None
    size: int = 1
    vector: bool = False

    def __post_init__(self) -> None:
        parts = self.name.split(".")
        if not all(part.isidentifier() for part in parts):
            raise ValueError(f"signal name {self.name!r} is not a dotted identifier")
        if self.size < 1:
            raise ValueError(f"signal {self.name!r}: size must be at least 1")
        if self.flow and self.default is not None:
            raise ValueError(f"flow signal {self.name!r} sums its drivers; it takes no default")

    @property
    def is_vector(self) -> bool:
        """Whether a state arrives as a vector (``(size, *batch)``), not a scalar."""
        return self.vector or self.size > 1

    @property
    def field(self) -> str:
        """The name as an identifier, dots replaced by underscores (``contact_vy``)."""
        return self.name.replace(".", "_")


def canonical_unit(unit: str) -> str:
    """A unit string with spaces, ``**`` and ``^`` written one way, for comparison."""
    text = unit.replace(" ", "").replace("^", "**")
    return "1" if text in ("", "1", "-") else text


def same_unit(a: str, b: str) -> bool:
    """Whether two SI unit strings name the same unit as written (``"N*m"`` = ``"N * m"``)."""
    return canonical_unit(a) == canonical_unit(b)
