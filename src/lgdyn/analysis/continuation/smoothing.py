"""Non-smooth laws in continuation: their smoothing parameter, and the convergence of
cycles and cycle folds as the smoothing vanishes (issue 12 item 4).

A law with a corner or a jump (a saturation, a clearance, Coulomb friction) makes the
right-hand side non-differentiable where it switches.  The collocation then converges
at first order across the switch, and the trivial Floquet multiplier, exactly 1 for
the exact orbit, is only within 1e-3 to 1e-2 of it.  lgdyn's blocks smooth such laws
with a parameter of their own, set by its path like any other value: the torsion
gear's Coulomb friction ``-T sign(psi')`` is ``-T tanh(psi'/w_s)`` with
``gear.friction_smoothing_rate = w_s`` [rad/s] (:mod:`lgdyn.components.nonlinear.steering`);
the lateral tires' saturation, seed 001's cubic knee and Somieski's aligning cut-off are
rounded over ``tire.saturation_smoothing = w`` [rad] of slip angle, the exact law at a
smoothly clipped slip (:mod:`lgdyn.components.tires._smoothing`, within ``L w ln 2``);
the steering freeplay is rounded over ``gear.freeplay_smoothing`` (within ``k w ln 2``)
and the steering clearance's step over ``gear.clearance_smoothing`` [rad]
(:mod:`lgdyn.components.nonlinear.smoothing`).
A smoothed law is a different model, so its answers are trusted once they converge as
the smoothing vanishes, which this module measures on a field of two parameters, the
first (a speed) held and the second the smoothing parameter:

* :func:`cycles_as_smoothing_vanishes`: one cycle followed through decreasing
  smoothing values at the fixed first parameter (Newton at fixed parameters from the
  previous value's cycle, the mesh re-equidistributed on it twice per value, and the
  step in the smoothing halved, in its logarithm, where Newton fails);
* :func:`folds_as_smoothing_vanishes`: a cycle fold followed the same way, located at
  each value by :func:`~.cycle_fold.locate_cycle_fold` (the first parameter free);
* :func:`fixed_cycle`: one cycle at given parameters (the exact law's, at smoothing 0).

Each row carries the cycle's amplitudes, period, the first parameter (the fold's
location) and the trivial multiplier's distance from 1.  What it cannot do: as the
smoothing vanishes the switch in time narrows (``w_s / |psi''|``), and the adapted mesh
must resolve it; a value where Newton still fails after the halvings ends the rows
there (the result is shorter than the values given, and says nothing beyond).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from lgdyn.analysis.continuation.collocation import Collocation, Direction, Orbit
from lgdyn.analysis.continuation.cycle_fold import locate_cycle_fold
from lgdyn.analysis.continuation.field import VectorField
from lgdyn.analysis.continuation.floquet import floquet
from lgdyn.analysis.continuation.mesh import equidistributed, remeshed
from lgdyn.core.errors import ParameterError

#: Mesh re-equidistributions at each smoothing value.
ADAPTATIONS = 2
#: Most halvings (in the logarithm) of one step in the smoothing.
HALVINGS = 6


@dataclass(frozen=True)
class SmoothingRow:
    """A converged cycle (or fold) at one smoothing value.

    Attributes
    ----------
    smoothing
        The smoothing parameter's value [SI].
    parameter
        The first parameter [SI]: held for a cycle, located for a fold.
    amplitude
        Largest ``|x_i|`` over the cycle by state name [SI].
    period
        [s].
    trivial_error
        ``|mu_trivial - 1|`` of the cycle's Floquet multipliers.
    orbit
        The converged orbit itself (to go on from, e.g. to the exact law).
    """

    smoothing: float
    parameter: float
    amplitude: dict[str, float]
    period: float
    trivial_error: float
    orbit: Orbit | None = None


def fixed_cycle(field: VectorField, orbit: Orbit, tolerance: float = 1e-10) -> Orbit | None:
    """The cycle at ``orbit``'s parameters by Newton from it, the mesh re-equidistributed
    on it :data:`ADAPTATIONS` times (``None`` where Newton fails): also the exact law's
    cycle, with the smoothing parameter set to 0, for the last row of a study."""
    pin = Direction(np.zeros_like(orbit.nodes), 0.0, 1.0)
    for _ in range(ADAPTATIONS + 1):
        collocation = Collocation(field, orbit.mesh, 0)
        result = collocation.correct(orbit, orbit.nodes, orbit, pin, 0.0, tolerance=tolerance)
        if not result.converged:
            return None
        orbit = result.orbit
        mesh = equidistributed(orbit.mesh, orbit.nodes)
        orbit = Orbit(mesh, remeshed(orbit.mesh, orbit.nodes, mesh), orbit.period,
                      orbit.parameters)
        pin = Direction(np.zeros_like(orbit.nodes), 0.0, 1.0)
    final = Collocation(field, orbit.mesh, 0).correct(orbit, orbit.nodes, orbit, pin, 0.0,
                                                      tolerance=tolerance)
    return final.orbit if final.converged else None


def _located(field: VectorField, orbit: Orbit, tolerance: float) -> Orbit | None:
    """The cycle fold nearest ``orbit`` at its second parameter, the mesh adapted on it."""
    for _ in range(ADAPTATIONS + 1):
        found = locate_cycle_fold(field, orbit)
        if found is None:
            return None
        mesh = equidistributed(found.mesh, found.nodes)
        orbit = Orbit(mesh, remeshed(found.mesh, found.nodes, mesh), found.period,
                      found.parameters)
    return locate_cycle_fold(field, orbit)


def _followed(field: VectorField, start: Orbit, values: Sequence[float],
              solve: Callable[[VectorField, Orbit, float], Orbit | None],
              tolerance: float) -> tuple[SmoothingRow, ...]:
    """``start`` carried through ``values`` by ``solve``, a failed step halved in the
    smoothing's logarithm (at most :data:`HALVINGS` times in a row); a row per value."""
    if len(field.parameter_names) != 2:
        raise ParameterError("field", "needs two parameters: the held one and the smoothing")
    if any(not v > 0.0 for v in values):
        raise ParameterError("values", "smoothing values must be positive")
    rows: list[SmoothingRow] = []
    orbit = start
    pending = [float(v) for v in values]
    wanted = set(pending)
    halvings = 0
    while pending:
        target = pending[0]
        parameters = orbit.parameters.copy()
        parameters[1] = target
        reached = solve(field, Orbit(orbit.mesh, orbit.nodes, orbit.period, parameters),
                        tolerance)
        if reached is None:
            halvings += 1
            if halvings > HALVINGS:
                break
            pending.insert(0, float(np.sqrt(float(orbit.parameters[1]) * target)))
            continue
        halvings = 0
        pending.pop(0)
        orbit = reached
        if target in wanted:
            rows.append(_row(field, orbit))
    return tuple(rows)


def _row(field: VectorField, orbit: Orbit) -> SmoothingRow:
    multipliers = floquet(Collocation(field, orbit.mesh, 0), orbit)
    return SmoothingRow(float(orbit.parameters[1]), float(orbit.parameters[0]),
                        dict(zip(field.state_names, map(float, orbit.amplitude), strict=True)),
                        float(orbit.period), multipliers.trivial_error, orbit)


def cycles_as_smoothing_vanishes(field: VectorField, cycle: Orbit, values: Sequence[float],
                                 tolerance: float = 1e-10) -> tuple[SmoothingRow, ...]:
    """``cycle`` (an orbit of the two-parameter ``field``) followed through the smoothing
    ``values`` [SI], its first parameter held (module docstring)."""
    return _followed(field, cycle, values, fixed_cycle, tolerance)


def folds_as_smoothing_vanishes(field: VectorField, fold: Orbit, values: Sequence[float],
                                tolerance: float = 1e-10) -> tuple[SmoothingRow, ...]:
    """The cycle fold at (or near) ``fold`` followed through the smoothing ``values``,
    located in the first parameter at each (module docstring)."""
    return _followed(field, fold, values, lambda f, o, _: _located(f, o, tolerance),
                     tolerance)
