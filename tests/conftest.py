"""Shared fixtures: the published gears the tests check against."""

from __future__ import annotations

import os

import pytest
from hypothesis import Phase, settings
from threadpoolctl import threadpool_limits

from lgdyn import GearModel, Relaxation, Rigid, Swivel, Torsion

# pytest-xdist runs one worker per core; OpenBLAS's own threads on top of them only spin on
# this suite's small matrices.  Measured (stop 20, a loaded 2-core machine): scipy's expm on
# 200 2 x 2 matrices 0.65 s of CPU threaded against 0.004 s on one thread; the dense-scan
# tests of tests/test_tracking.py 101.9 s against 90.6 s wall; tests/test_bogie_floquet.py
# 13.0 s against 3.7 s.  NumPy is loaded before this
# file (pytest imports it for the ComplexWarning filter), so the limit is set at run time;
# the environment variable carries it to the CLI subprocesses.  A value the caller set wins.
if "OPENBLAS_NUM_THREADS" not in os.environ:
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    threadpool_limits(1, user_api="blas")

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
