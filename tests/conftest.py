"""Shared fixtures: the published gears the tests check against."""

from __future__ import annotations

import pytest
from hypothesis import Phase, settings

from lgdyn import GearModel, Relaxation, Rigid, Swivel, Torsion

# Hypothesis traces every line it runs (sys.settrace before Python 3.12) to explain a
# failure; that slows the property tests several times over.  A failure is still shrunk
# and reported with its minimal example; only the line-level explanation is left out.
settings.register_profile("lgdyn", phases=[p for p in Phase if p is not Phase.explain])
settings.load_profile("lgdyn")


def somieski(torsional_damping: float = 50.0) -> GearModel:
    """Somieski (1997) nose gear, the set of docs/validation (shared/design/validation-cases.md)."""
    return GearModel(
        gear=Torsion(yaw_inertia=1.0, torsional_stiffness=1.0e5,
                     torsional_damping=torsional_damping, caster=0.1),
        tire=Relaxation(cornering_stiffness=20.0 * 9000.0, aligning_stiffness=2.0 * 9000.0,
                        relaxation_length=0.3, half_contact_length=0.1,
                        tread_width_moment=270.0),
    )


def swivel(**changes: float) -> GearModel:
    """A swivelling wheel (seed 003, section 2) on the rigid wheel, with dampers."""
    values = dict(mass=60.0, radius_of_gyration=0.12, cg_offset=0.10, caster=0.25,
                  lateral_stiffness=2.0e5, yaw_stiffness=5.0e3, lateral_damping=200.0,
                  yaw_damping=20.0)
    values.update(changes)
    return GearModel(gear=Swivel(**values), tire=Rigid())


@pytest.fixture
def somieski_model() -> GearModel:
    return somieski()
