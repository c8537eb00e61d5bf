"""What a sweep varies: configuration keys, their units and nominal values, and the model
at each point.

A swept key is a parameter path of the configuration's model (``gear.caster``,
``tire.relaxation_length``, ``BLOCK.PARAMETER`` in the general form) or the
speed (``speed``, ``run.speed``): those are set on the loaded model directly
(:meth:`~lgdyn.system.GearModel.with_values`, arrays for a batch).  A key of
the template's ``[tire_data]`` table (seed 000's tire list, from which the
tire's missing parameters are estimated) is set in the configuration itself,
which is then read again at that point: the estimates follow it.

The configuration travels as its TOML text and its ``--set`` overrides, so
that a worker on another machine needs no copy of the file;
:func:`load_text` reads it once per process.
"""

from __future__ import annotations

import functools
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Protocol

from lgdyn.components.tires.data import TireData
from lgdyn.core.errors import ParameterError
from lgdyn.io.config import Config, apply_override, parse_config
from lgdyn.system import SPEED
from lgdyn.system.assembly import SPEED_PATHS

#: The template's table whose keys are set in the configuration, not on the model.
TIRE_DATA = "tire_data"


@functools.lru_cache(maxsize=8)
def load_text(text: str, overrides: tuple[str, ...]) -> Config:
    """The configuration of TOML ``text`` with its ``--set`` overrides (read once per
    process: each worker loads it on its first task)."""
    return parse_config(_data(text, overrides))


def _data(text: str, overrides: tuple[str, ...]) -> dict[str, Any]:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ParameterError("config", f"not valid TOML: {error}") from None
    for item in overrides:
        apply_override(data, item)
    return data


class SweepTarget(Protocol):
    """What a sweep's spec and store read of the file it sweeps: a model configuration
    (:class:`Target`) or a drop-test file (:class:`lgdyn.sweeps.drop.DropTarget`)."""

    @property
    def text(self) -> str:
        """The file's text."""

    @property
    def overrides(self) -> tuple[str, ...]:
        """Its ``--set`` overrides."""

    @property
    def config(self) -> Any:
        """The loaded file: ``title`` and ``as_json()`` (the store's provenance)."""

    def is_speed(self, path: str) -> bool:
        """Whether ``path`` is the forward speed."""

    def is_data_key(self, path: str) -> bool:
        """Whether ``path`` is set in the file's text (read again at each point)."""

    def unit(self, path: str) -> str:
        """The SI unit of key ``path``, or a ParameterError naming it."""

    def nominal(self, path: str) -> float:
        """The file's value of ``path`` [SI]."""


@dataclass(frozen=True)
class Target:
    """A configuration, as text, and the keys a sweep sets in it."""

    text: str
    overrides: tuple[str, ...] = ()

    @property
    def config(self) -> Config:
        """The loaded configuration (cached per process)."""
        return load_text(self.text, self.overrides)

    def is_speed(self, path: str) -> bool:
        """Whether ``path`` is the forward speed."""
        return path in SPEED_PATHS

    def is_data_key(self, path: str) -> bool:
        """Whether ``path`` is set in the configuration text (``tire_data.NAME``)."""
        return path.partition(".")[0] == TIRE_DATA and not self.config.general

    def unit(self, path: str) -> str:
        """The SI unit of key ``path``; a :class:`ParameterError` naming it if it is no key
        that a sweep can set."""
        if self.is_speed(path):
            return SPEED.unit
        if self.is_data_key(path):
            name = path.partition(".")[2]
            if TIRE_DATA not in self.config.si:
                raise ParameterError(path, "the configuration has no [tire_data] table to set "
                                           "it in")
            specs = TireData.parameter_specs()
            if name not in specs:
                raise ParameterError(path, f"[tire_data] has no key {name!r}; valid: "
                                           + ", ".join(specs))
            return specs[name].unit
        if path.partition(".")[0] == TIRE_DATA:
            raise ParameterError(path, "[tire_data] belongs to the [gear]/[tire] form; this "
                                       "configuration lists [[block]] tables")
        return self.config.model.spec(path).unit

    def nominal(self, path: str) -> float:
        """The configuration's value of ``path`` [SI]."""
        self.unit(path)  # names a path that is no key
        if self.is_speed(path):
            if self.config.speed is None and not self.config.general:
                raise ParameterError(path, "no nominal speed: set [run] speed, or give the "
                                           "parameter a nominal value")
            return float(self.config.speed if self.config.speed is not None
                         else self.config.model.value(path))
        if self.is_data_key(path):
            value = self.config.si.get(TIRE_DATA, {}).get(path.partition(".")[2])
        else:
            value = self.config.model.value(path)
        if value is None:
            raise ParameterError(path, "has no value in the configuration: give its nominal "
                                       "value in the spec")
        return float(value)

    def model(self, values: Mapping[str, Any]) -> Any:
        """The model with ``values`` set (SI; scalars, or arrays that broadcast for a batch),
        the speed left out (a caller passes it to the analysis)."""
        data_keys = {p: v for p, v in values.items() if self.is_data_key(p)}
        model_keys = {p: v for p, v in values.items()
                      if not self.is_data_key(p) and not self.is_speed(p)}
        config = self.config
        if data_keys:
            overrides = tuple(f"{path}={float(value)!r}" for path, value in data_keys.items())
            config = load_text(self.text, (*self.overrides, *overrides))
        return config.model.with_values(model_keys) if model_keys else config.model
