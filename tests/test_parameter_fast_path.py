"""A plain float's parameter check (decided without NumPy, for a speed search's hundreds of
checks) against the same check through NumPy (an ``np.float64`` takes that path): the same
value back, or the same error, at and around every bound."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lgdyn.components.parameters import MAX_MAGNITUDE, MIN_MAGNITUDE, Bound, ParameterSpec
from lgdyn.core.errors import ParameterError

EDGES = (MIN_MAGNITUDE, MAX_MAGNITUDE)
VALUES = [0.0, -0.0, 1.0, -1.0, 80.0, math.inf, -math.inf, math.nan,
          *(s * v for v in EDGES for s in (1.0, -1.0)),
          *(s * math.nextafter(v, 0.0) for v in EDGES for s in (1.0, -1.0)),
          *(s * math.nextafter(v, math.inf) for v in EDGES for s in (1.0, -1.0))]


def _outcome(spec: ParameterSpec, value: object) -> tuple[str, object]:
    try:
        checked = spec.check(value)
    except ParameterError as error:
        return "error", str(error)
    return type(checked).__name__, checked


@pytest.mark.parametrize("bound", list(Bound), ids=lambda b: b.name)
def test_plain_float_check_is_the_numpy_check(bound: Bound) -> None:
    spec = ParameterSpec(name="speed", unit="m/s", bound=bound, description="", symbol="V")
    for value in VALUES:
        fast, slow = _outcome(spec, value), _outcome(spec, np.float64(value))
        assert fast[0] == slow[0], value
        if fast[0] == "error":  # the same message (the value's repr aside)
            assert fast[1] == str(slow[1]).replace(repr(np.float64(value)), repr(value))
        else:
            assert math.copysign(1.0, fast[1]) == math.copysign(1.0, slow[1])  # type: ignore[arg-type]
            assert fast[1] == slow[1]
