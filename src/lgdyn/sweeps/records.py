"""The pieces every sweep analysis is made of: a record's :class:`Field` s, the
:class:`Prepared` analysis a worker receives, the :class:`SweepAnalysis` registry entry,
and the option readers they share (:mod:`lgdyn.sweeps.analyses` registers the analyses)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from lgdyn.analysis.spectrum import STATUS_CODES
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.io.quantities import parse_option
from lgdyn.sweeps.spec import Design
from lgdyn.sweeps.target import SweepTarget, Target

#: ``stability`` of a point whose parameters the model refused.
FAILED = -1
STABILITY_FLAGS = {"failed": FAILED, **STATUS_CODES}
#: ``run_status`` codes: the solver's outcome of each point's run.
RUN_CODES = {"failed_point": FAILED, "ok": 0, "diverged": 1, "failed": 2, "stopped": 3}


@dataclass(frozen=True)
class Field:
    """One array of a record: its name, unit, meaning, type and extra dimension.

    ``dim``/``size``: the record's extra dimension (``mode``, ``crossing``) and
    its length, fixed for the sweep; ``dim`` ``None`` for one value a point.
    ``flags``: the meanings of an integer code (CF ``flag_values``/``flag_meanings``).
    """

    name: str
    units: str
    long_name: str
    dtype: str = "float64"
    dim: str | None = None
    size: int = 0
    flags: Mapping[str, int] = field(default_factory=dict)

    @property
    def fill(self) -> Any:
        """The value of a point not computed, or failed."""
        return np.nan if self.dtype.startswith("float") else FAILED

    def empty(self, points: int) -> np.ndarray:
        """This field's array for ``points`` points, every value :attr:`fill`."""
        shape = (points,) if self.dim is None else (points, self.size)
        return np.full(shape, self.fill, dtype=self.dtype)


@dataclass(frozen=True)
class Prepared:
    """An analysis with its options read: what a worker needs besides the points."""

    analysis: str
    options: Mapping[str, Any]
    fields: tuple[Field, ...]


@dataclass(frozen=True)
class SweepAnalysis:
    """An analysis a sweep can run: its name (the command's), its default task size,
    its option reader, its evaluation of a task's points, the kind of file it reads
    (``target``: a model configuration, :class:`~lgdyn.sweeps.target.Target`, or a drop
    file, made from the file's text and its ``--set`` overrides), and what its unstable
    points are."""

    name: str
    description: str
    points_per_task: int
    prepare: Callable[[Mapping[str, Any], Any, Design], Prepared]
    evaluate: Callable[[Prepared, Any, tuple[str, ...], FloatArray], dict[str, np.ndarray]]
    target: Callable[[str, tuple[str, ...]], SweepTarget] = Target
    #: What an unstable point is, for a Monte Carlo's probability ("the probability of ...").
    outcome: str = "shimmy (an unstable point)"


def check_options(options: Mapping[str, Any], valid: tuple[str, ...], analysis: str) -> None:
    """Refuse an option ``analysis`` does not take, naming it."""
    for key in options:
        if key not in valid:
            raise ParameterError(f"options.{key}", f"unknown option of {analysis}; valid: "
                                                   f"{', '.join(valid) or 'none'}")


def option_text(options: Mapping[str, Any], key: str) -> str | None:
    """Option ``key`` as the text of a quantity (a bare number as its repr), or ``None``."""
    value = options.get(key)
    if value is None:
        return None
    if isinstance(value, bool):
        raise ParameterError(f"options.{key}", f"expected a number or a quantity (got {value!r})")
    return value if isinstance(value, str) else repr(float(value))


def speed_option(options: Mapping[str, Any], target: Target, design: Design) -> float | None:
    """``options.speed`` [m/s], or the configuration's ``[run] speed``; ``None`` where the
    design sweeps the speed."""
    swept = [p for p in design.paths if target.is_speed(p)]
    text = option_text(options, "speed")
    if swept:
        if text is not None:
            raise ParameterError("options.speed", f"the design sweeps the speed ({swept[0]}): "
                                                  "leave options.speed out")
        return None
    if text is not None:
        value = parse_option(text, "m/s", "options.speed")
    elif target.config.speed is not None:
        value = target.config.speed
    else:
        raise ParameterError("options.speed", "give options.speed, set [run] speed in the "
                                              "configuration, or sweep \"speed\"")
    if not value > 0.0:
        raise ParameterError("options.speed", f"must be > 0 m/s (got {value:g})")
    return float(value)


def count_option(options: Mapping[str, Any], key: str, default: int, low: int, high: int) -> int:
    """Whole-number option ``key`` in ``[low, high]`` (``default`` if not given)."""
    value = options.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ParameterError(f"options.{key}", f"a whole number from {low} to {high} "
                                               f"(got {value!r})")
    return int(value)


def point_values(paths: tuple[str, ...], row: FloatArray) -> dict[str, float]:
    """One point's values by key."""
    return {path: float(value) for path, value in zip(paths, row, strict=True)}


def model_and_speed(target: Target, options: Mapping[str, Any], point: dict[str, float]
                    ) -> tuple[Any, float]:
    """The model at ``point`` and its speed (swept, else ``options["speed"]``)."""
    speeds = [v for p, v in point.items() if target.is_speed(p)]
    speed = speeds[0] if speeds else options["speed"]
    return target.model(point), float(speed)


def failed_field() -> Field:
    """Every record's ``failed`` flag."""
    return Field("failed", "1", "whether the model refused this point's parameters",
                 dtype="int8", flags={"computed": 0, "failed": 1})


def empty_records(prepared: Prepared, points: int) -> dict[str, np.ndarray]:
    """A task's records, every value its field's fill."""
    return {f.name: f.empty(points) for f in prepared.fields}
