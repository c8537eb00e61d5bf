"""Quantities with units, converted once to SI at the edge.

A quantity is either a plain number, taken as SI, or a string
``"<number> <unit>"`` such as ``"120 kn"``, ``"2000 lbf"`` or
``"1e5 N*m/rad"``.  Only that form is read: the number by a regular
expression and the unit by pint's unit parser, so nothing in a
configuration is evaluated as an expression.
"""

from __future__ import annotations

import functools
import math
import re
from typing import Any

import pint

from lgdyn.core.errors import ParameterError

_NUMBER = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$")


@functools.cache
def registry() -> pint.UnitRegistry:
    """The one unit registry (pint's defaults: ``kn``, ``lbf``, ``in``, ``deg``...)."""
    return pint.UnitRegistry()


def parse_quantity(value: Any, unit: str, key: str) -> float:
    """Convert a configuration value to a float in ``unit``.

    Parameters
    ----------
    value
        A number (SI) or a ``"<number> <unit>"`` string.
    unit
        The SI unit the parameter is declared in.
    key
        Dotted key, for messages.

    Raises
    ------
    ParameterError
        For a wrong, missing or unknown unit, or a value that is not a quantity.
    """
    example = f"'1 {unit}'"
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise ParameterError(key, f"expected a number in {unit} or a string like {example} "
                                  f"(got {value!r})")
    if not isinstance(value, str):
        number = float(value)
        if not math.isfinite(number):
            raise ParameterError(key, f"must be finite (got {value!r})")
        return number
    match = _NUMBER.match(value)
    if match is None:
        raise ParameterError(key, f"cannot read {value!r}: write a number and a unit, "
                                  f"like {example}")
    number_text, unit_text = match.groups()
    if not unit_text:
        raise ParameterError(key, f"{value!r} has no unit: write it like {example}, "
                                  "or give a plain number in SI")
    ureg = registry()
    try:
        parsed = ureg.parse_units(unit_text)
    except Exception:  # pint's parser raises many types (even AssertionError) on bad text
        raise ParameterError(key, f"unknown unit {unit_text!r} in {value!r}; "
                                  f"expected something convertible to {unit}") from None
    try:
        converted = ureg.Quantity(float(number_text), parsed).to(unit).magnitude
    except pint.errors.DimensionalityError:
        raise ParameterError(key, f"unit {unit_text!r} cannot be converted to {unit}; "
                                  f"write it like {example}") from None
    result = float(converted)
    if not math.isfinite(result):
        raise ParameterError(key, f"must be finite (got {value!r})")
    return result


def parse_range(text: str, unit: str, key: str, *, with_count: bool) -> tuple[float, float, int]:
    """Read ``START:STOP`` or ``START:STOP:N`` with optional units on the bounds.

    Returns
    -------
    start, stop, count
        Bounds in ``unit`` with ``start < stop``, and ``N`` (0 without count).
    """
    parts = text.split(":")
    shape = "START:STOP:N" if with_count else "START:STOP"
    if len(parts) != (3 if with_count else 2):
        raise ParameterError(key, f"expected {shape}, such as "
                                  f"{'5:80:40' if with_count else '5:80'} (got {text!r})")
    start, stop = (parse_option(p, unit, key) for p in parts[:2])
    if not start < stop:
        raise ParameterError(key, f"empty or inverted range {text!r}: need START < STOP")
    count = 0
    if with_count:
        try:
            count = int(parts[2])
        except ValueError:
            raise ParameterError(key, f"N must be a whole number (got {parts[2]!r})") from None
        if count < 2:
            raise ParameterError(key, f"N must be at least 2 (got {count})")
        if count > 4000:
            raise ParameterError(key, f"N must be at most 4000 (got {count})")
    return start, stop, count


def parse_option(text: str, unit: str, key: str) -> float:
    """Read a command-line quantity: a bare number is SI, else ``"<number> <unit>"``."""
    text = text.strip()
    try:
        number = float(text)
    except ValueError:
        return parse_quantity(text, unit, key)
    return parse_quantity(number, unit, key)
