"""The two registries: gear structures and tire models."""

from __future__ import annotations

from lgdyn.components.base import Structure, Tire
from lgdyn.components.registry import Registry

STRUCTURES: Registry[type[Structure]] = Registry("structure")
TIRES: Registry[type[Tire]] = Registry("tire")
