"""Registries of component types, keyed by the configuration's ``type``."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

from lgdyn.core.errors import ParameterError

T = TypeVar("T", bound=type)


class Registry(Generic[T]):
    """Name-to-class map for one kind of component.

    Parameters
    ----------
    kind
        What the registry holds, for messages (``"structure"``, ``"tire"``).
    """

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._classes: dict[str, T] = {}

    def register(self, name: str) -> Callable[[T], T]:
        """Class decorator that registers a component under ``name``."""

        def add(cls: T) -> T:
            if name in self._classes:
                raise ValueError(f"{self.kind} type {name!r} is registered twice")
            self._classes[name] = cls
            cls.type_name = name  # type: ignore[attr-defined]
            return cls

        return add

    def get(self, name: object) -> T:
        """The class registered as ``name``; a :class:`ParameterError` if none is."""
        if not isinstance(name, str) or name not in self._classes:
            raise ParameterError(
                "type", f"unknown {self.kind} type {name!r}; choose one of {', '.join(self)}"
            )
        return self._classes[name]

    def __iter__(self) -> Iterator[str]:
        return iter(sorted(self._classes))

    def __contains__(self, name: object) -> bool:
        return name in self._classes
