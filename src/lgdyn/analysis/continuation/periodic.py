"""Continuation of periodic orbits (limit cycles) in one parameter, as in AUTO.

:func:`continue_cycles` follows a branch of cycles of a
:class:`~lgdyn.analysis.continuation.collocation.VectorField` by
pseudo-arclength continuation of their orthogonal collocation
(:mod:`.collocation`), from a Hopf point or from a simulated cycle, with

* Floquet multipliers at every point (:mod:`.floquet`: from the condensed
  collocation blocks, the trivial one deflated and its ``|mu - 1|`` kept);
* detection of cycle folds (the parameter component of the tangent changes
  sign), period doubling (a real multiplier through -1) and torus
  bifurcations (a complex pair through ``|mu| = 1``), each located by bisection
  on the arclength between the two points that bracket it;
* mesh adaptation every few points (:mod:`.mesh`, AUTO's equidistribution);
* a non-triviality check: a cycle whose peak-to-peak amplitude falls below a
  threshold (it collapses onto the equilibrium, as at a Hopf point) or whose
  period jumps ends the branch with that reason, never silently.

What it can miss: a bifurcation whose test function changes sign twice between
two points (two folds within one step; a torus pair that enters and leaves);
the step control keeps steps small where Newton labours, not where test
functions turn.  A real multiplier through +1 without a fold (a symmetry-breaking
branch point) is reported as ``"branch_point"`` but not followed.

Starting from a Hopf point ``(x_0, lam_0)`` with critical eigenvalue ``i omega``
and eigenvector ``v``: the first cycle is ``x_0 + a Re(v e^(2 pi i t))``,
``T = 2 pi/omega``, with the amplitude ``a`` set by the first step ``ds`` (the
branch's tangent there is the eigen-direction; Kuznetsov sec. 10.3.3), grown tenfold
where that first cycle does not converge (:func:`_first_cycle`: a step small for the
field's scales leaves the cycle's parameter to rounding).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Protocol

import numpy as np

from lgdyn.analysis.continuation.branch import (
    BIFURCATION_TYPES,
    Bifurcation,
    Branch,
    BranchPoint,
)
from lgdyn.analysis.continuation.collocation import (
    Collocation,
    Correction,
    Direction,
    Orbit,
    Weights,
)
from lgdyn.analysis.continuation.field import VectorField
from lgdyn.analysis.continuation.floquet import Floquet, floquet
from lgdyn.analysis.continuation.mesh import Mesh, equidistributed, error_estimate, remeshed
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray
from lgdyn.simulation.history import TimeHistory

#: Why a branch ended.
REACHED_END = "reached_end"
COLLAPSED = "collapsed_to_equilibrium"
PERIOD_JUMP = "period_jump"
STEP_TOO_SMALL = "step_too_small"
MAX_POINTS = "max_points"
FLOQUET_INACCURATE = "floquet_inaccurate"
START_FAILED = "start_failed"
#: A Hopf start's state must be an equilibrium, and its critical eigenvalue on the
#: imaginary axis, to this relative tolerance (issue 12 item 1 locates them to 1e-8).
HOPF_TOLERANCE = 1e-6
#: Most false-position steps in locating one bifurcation.
LOCATE_ITERATIONS = 60
#: Mesh adaptations of the first cycle before the branch starts (AUTO adapts from the start).
START_ADAPTATIONS = 2
#: A first cycle from a Hopf point that does not converge is tried again with its step
#: (its amplitude) grown by this factor, at most this many times (:func:`_first_cycle`).
START_GROWTH = 10.0
START_GROWTHS = 3


@dataclass(frozen=True)
class CycleOptions:
    """Settings of :func:`continue_cycles` (AUTO's names in brackets).

    ``amplitude_threshold`` [SI of the states] must be well below the first
    step's amplitude from a Hopf point; ``period_jump`` is the largest relative
    change of the period from one point to the next.
    """

    ntst: int = 40                       # mesh intervals [NTST]
    ncol: int = 4                        # Gauss points per interval [NCOL]
    step: float = 1e-2                   # first arclength step [DS]
    min_step: float = 1e-8               # [DSMIN]
    max_step: float = 1.0                # [DSMAX]
    max_points: int = 400                # [NMX]
    tolerance: float = 1e-10             # Newton, relative [EPSU]
    adapt_every: int = 3                 # mesh adaptation [IAD]
    weights: Weights = field(default_factory=Weights)
    amplitude_threshold: float = 1e-8
    period_jump: float = 0.5
    trivial_tolerance: float = 1e-3      # largest |mu_trivial - 1| accepted
    locate: bool = True
    locate_tolerance: float = 1e-9       # relative, on the bracketing arclength
    parameter_index: int = 0             # the active parameter of the field

    def __post_init__(self) -> None:
        if self.step <= 0 or self.min_step <= 0 or self.max_step < self.step:
            raise ParameterError("step", "needs 0 < min_step, 0 < step <= max_step")
        if self.adapt_every < 0:
            raise ParameterError("adapt_every", "must be >= 0 (0: never adapt)")


@dataclass(frozen=True)
class CyclePoint:
    """One converged cycle with its multipliers and its mesh's error estimate."""

    orbit: Orbit
    floquet: Floquet
    tangent_parameter: float         # the parameter component of the unit tangent
    error_estimate: float            # the mesh's, mesh.error_estimate [SI of the states]
    parameter: float                 # the active parameter [SI]

    @property
    def stable(self) -> bool:
        """All nontrivial multipliers inside the unit circle."""
        return self.floquet.stable


@dataclass(frozen=True)
class CycleBifurcation:
    """A located bifurcation of cycles."""

    type: str                # "cycle_fold" | "period_doubling" | "torus" | "branch_point"
    parameter: float
    point: CyclePoint
    after: int               # index of the branch point just before it


@dataclass(frozen=True)
class CycleBranch:
    """A branch of cycles, its bifurcations, and why it ended."""

    parameter_name: str
    state_names: tuple[str, ...]
    points: tuple[CyclePoint, ...]
    bifurcations: tuple[CycleBifurcation, ...]
    end_reason: str
    message: str

    @property
    def parameters(self) -> FloatArray:
        """The active parameter of every point [SI]."""
        return np.array([p.parameter for p in self.points])

    @property
    def periods(self) -> FloatArray:
        """The period of every point [s]."""
        return np.array([p.orbit.period for p in self.points])

    def to_branch(self, index: int) -> tuple[Branch, tuple[Bifurcation, ...]]:
        """The contract's result objects (:mod:`.branch`): the ``"periodic"`` branch and its
        bifurcations, ``index`` being this branch's place in the
        ``ContinuationResult``.  A ``"branch_point"`` (not a contract type) is left out."""
        def converted(point: CyclePoint) -> BranchPoint:
            return BranchPoint(point.parameter, point.orbit.nodes[:, 0].copy(),
                               dict(zip(self.state_names, map(float, point.orbit.amplitude),
                                        strict=True)),
                               point.orbit.period, point.stable,
                               point.floquet.all_multipliers)
        branch = Branch("periodic", (self.parameter_name,),
                        tuple(converted(p) for p in self.points), self.message)
        found = tuple(Bifurcation(b.type, b.parameter, index, None,
                                  b.point.orbit.nodes[:, 0].copy())
                      for b in self.bifurcations if b.type in BIFURCATION_TYPES)
        return branch, found

    def amplitudes(self, state: str) -> FloatArray:
        """Largest ``|x|`` of ``state`` over each cycle [SI]."""
        i = self.state_names.index(state)
        return np.array([p.orbit.amplitude[i] for p in self.points])


@dataclass(frozen=True)
class SimulatedCycle:
    """A time history that has settled onto a cycle: times ``(T,)`` [s], states
    ``(n, T)`` [SI], and the field's parameters ``(k,)``."""

    times: FloatArray
    states: FloatArray
    parameters: FloatArray

    @classmethod
    def from_history(cls, history: TimeHistory, field: VectorField, parameters: Sequence[float],
                     window: float, run: tuple[int, ...] = ()) -> SimulatedCycle:
        """The last ``window`` seconds of run ``run`` of a
        :func:`lgdyn.simulation.simulate` history, its states in the field's order."""
        missing = [name for name in field.state_names if name not in history.state_names]
        if missing:
            raise ParameterError("start", f"the history lacks the field's states {missing}")
        if str(np.asarray(history.status)[run]) != "ok":
            raise ParameterError("start", f"the simulation did not finish ({history.status})")
        order = [history.state_names.index(name) for name in field.state_names]
        keep = history.times >= history.times[-1] - window
        states = np.asarray(history.states)[run][keep][:, order].T
        return cls(history.times[keep], states, np.asarray(parameters, dtype=float))


class HopfStart(Protocol):
    """What a cycle branch needs of a Hopf point (a ``branch.Bifurcation``)."""

    @property
    def parameter(self) -> float | tuple[float, float]: ...
    @property
    def state(self) -> FloatArray | None: ...
    @property
    def frequency_hz(self) -> float | None: ...


# ---------------------------------------------------------------------------- starts
def hopf_cycle(field: VectorField, state: FloatArray, parameters: FloatArray,
               frequency_hz: float | None, mesh: Mesh) -> tuple[Orbit, Direction]:
    """The equilibrium at the Hopf point as a constant orbit, and the branch's first
    tangent: the critical eigenvector's ``Re(v e^(2 pi i t))``, unit in the arclength norm."""
    x0 = np.asarray(state, dtype=float)
    lam = np.asarray(parameters, dtype=float)
    a = field.jacobian(x0[:, None], lam[:, None])[:, :, 0]
    residual = np.max(np.abs(field.rhs(x0[:, None], lam[:, None])))
    if not residual <= HOPF_TOLERANCE * max(1.0, float(np.max(np.abs(a))) * max(
            1.0, float(np.max(np.abs(x0))))):
        raise ParameterError("start", f"the Hopf point's state is no equilibrium "
                             f"(|f| = {residual:.3g})")
    eigenvalues, vectors = np.linalg.eig(a)
    upper = np.flatnonzero(eigenvalues.imag > 0)
    if upper.size == 0:
        raise ParameterError("start", "has no complex eigenvalue pair at the Hopf point")
    if frequency_hz is None:
        pick = upper[np.argmin(np.abs(eigenvalues[upper].real))]
    else:
        pick = upper[np.argmin(np.abs(eigenvalues[upper] - 2j * np.pi * frequency_hz))]
    if not abs(eigenvalues[pick].real) <= HOPF_TOLERANCE * abs(eigenvalues[pick]):
        raise ParameterError("start", f"is no Hopf point: its critical eigenvalue "
                             f"{eigenvalues[pick]:.6g} is off the imaginary axis")
    omega = float(eigenvalues[pick].imag)
    v = vectors[:, pick]
    t = mesh.node_times
    shape = np.real(v[:, None] * np.exp(2j * np.pi * t)[None, :])
    nodes = np.repeat(x0[:, None], mesh.node_count, axis=1)
    return (Orbit(mesh, nodes, 2.0 * np.pi / omega, lam.copy()),
            Direction(shape, 0.0, 0.0))


def simulated_cycle(cycle: SimulatedCycle, mesh: Mesh, section_state: int = 0) -> Orbit:
    """One period of a settled time history, cut by the upward crossings of its mean
    by state ``section_state`` (the last two), resampled on the mesh's nodes.

    The crossings are located by linear interpolation between samples; the
    result is only Newton's first guess: the converged cycle does not depend on
    the sampling.
    """
    t = np.asarray(cycle.times, dtype=float)
    x = np.asarray(cycle.states, dtype=float)
    s = x[section_state] - np.mean(x[section_state, t >= t[0] + 0.5 * (t[-1] - t[0])])
    up = np.flatnonzero((s[:-1] < 0.0) & (s[1:] >= 0.0))
    if up.size < 2:
        raise ParameterError("start", "the simulated history crosses its mean fewer than "
                             "twice: no cycle to cut (simulate longer, or it has decayed)")
    crossings = t[up] - s[up] * (t[up + 1] - t[up]) / (s[up + 1] - s[up])
    start, end = crossings[-2], crossings[-1]
    period = end - start
    times = start + period * mesh.node_times
    nodes = np.array([np.interp(times, t, row) for row in x])
    nodes[:, -1] = nodes[:, 0]
    return Orbit(mesh, nodes, float(period), np.asarray(cycle.parameters, dtype=float).copy())


# ---------------------------------------------------------------------------- stepping
@dataclass
class _Stepper:
    collocation: Collocation
    options: CycleOptions

    def point(self, orbit: Orbit, tangent: Direction) -> CyclePoint:
        multipliers = floquet(self.collocation, orbit)
        return CyclePoint(orbit, multipliers, tangent.parameter,
                          error_estimate(orbit.mesh, orbit.nodes),
                          float(orbit.parameters[self.options.parameter_index]))

    def step(self, orbit: Orbit, tangent: Direction, ds: float) -> Correction:
        guess = Orbit(orbit.mesh, orbit.nodes + ds * tangent.nodes,
                      orbit.period + ds * tangent.period, orbit.parameters.copy())
        guess.parameters[self.options.parameter_index] += ds * tangent.parameter
        return self.collocation.correct(guess, orbit.nodes, orbit, tangent, ds,
                                        tolerance=self.options.tolerance)

    def tangent(self, orbit: Orbit, previous: Direction) -> Direction:
        return self.collocation.tangent(orbit, orbit.nodes, previous)

    def pinned(self, before: Orbit, after: Orbit, value: float) -> Orbit | None:
        """The cycle at the active parameter ``value`` between two cycles, by Newton at that
        fixed parameter from their linear interpolation (``None`` if it fails)."""
        i = self.options.parameter_index
        span = after.parameters[i] - before.parameters[i]
        w = (value - before.parameters[i]) / span if span else 1.0
        parameters = after.parameters.copy()
        parameters[i] = value
        guess = Orbit(after.mesh, (1 - w) * before.nodes + w * after.nodes,
                      (1 - w) * before.period + w * after.period, parameters)
        pin = Direction(np.zeros_like(guess.nodes), 0.0, 1.0)
        result = self.collocation.correct(guess, before.nodes, guess, pin, 0.0,
                                          tolerance=self.options.tolerance)
        return result.orbit if result.converged else None

    def remesh(self, orbit: Orbit, tangent: Direction) -> tuple[Orbit, Direction]:
        new_mesh = equidistributed(orbit.mesh, orbit.nodes)
        self.collocation = Collocation(self.collocation.field, new_mesh,
                                       self.collocation.active, self.collocation.weights)
        new_orbit = Orbit(new_mesh, remeshed(orbit.mesh, orbit.nodes, new_mesh),
                          orbit.period, orbit.parameters)
        new_direction = Direction(remeshed(orbit.mesh, tangent.nodes, new_mesh),
                                  tangent.period, tangent.parameter)
        scale = 1.0 / np.sqrt(self.collocation.norm_squared(new_direction))
        return new_orbit, Direction(new_direction.nodes * scale, new_direction.period * scale,
                                    new_direction.parameter * scale)


#: Test functions of the bifurcations located on a cycle branch.
_TESTS: dict[str, Callable[[CyclePoint], float]] = {
    "cycle_fold": lambda p: p.tangent_parameter,
    "period_doubling": lambda p: p.floquet.period_doubling_test,
    "torus": lambda p: p.floquet.torus_test,
    "branch_point": lambda p: p.floquet.fold_test,
}


def _detected(a: CyclePoint, b: CyclePoint) -> list[str]:
    """The bifurcations between two consecutive points, by their test functions and
    their multiplier counts."""
    found = []
    fold = np.sign(a.tangent_parameter) != np.sign(b.tangent_parameter)
    if fold:
        found.append("cycle_fold")
    ca, cb = a.floquet.unstable_counts(), b.floquet.unstable_counts()
    if ca[0] != cb[0] and not fold:
        found.append("branch_point")
    if ca[1] != cb[1]:
        found.append("period_doubling")
    if ca[2] != cb[2]:
        found.append("torus")
    return found


def _locate(stepper: _Stepper, kind: str, a: CyclePoint, tangent: Direction,
            ds: float, b: CyclePoint) -> CyclePoint | None:
    """The zero of the test function of ``kind`` on the arclength from ``a`` (along its
    tangent) over ``(0, ds)``, by the Illinois false position (a bracketing secant,
    superlinear on a smooth test function, never leaving the bracket); ``None`` where the
    test has no sign change (a count change without one: two multipliers at once)."""
    test = _TESTS[kind]
    low, high = 0.0, ds
    f_low, f_high = test(a), test(b)
    if not (np.isfinite(f_low) and np.isfinite(f_high)) or np.sign(f_low) == np.sign(f_high):
        return None
    best = b
    side = 0
    for _ in range(LOCATE_ITERATIONS):
        if abs(high - low) <= stepper.options.locate_tolerance * abs(ds):
            break
        middle = (low * f_high - high * f_low) / (f_high - f_low)
        if not min(low, high) < middle < max(low, high):
            middle = 0.5 * (low + high)
        correction = stepper.step(a.orbit, tangent, middle)
        if not correction.converged:
            return best
        best = stepper.point(correction.orbit, stepper.tangent(correction.orbit, tangent))
        f_middle = test(best)
        if f_middle == 0.0:
            break
        if np.sign(f_middle) == np.sign(f_low):
            low, f_low = middle, f_middle
            if side == -1:
                f_high *= 0.5
            side = -1
        else:
            high, f_high = middle, f_middle
            if side == 1:
                f_low *= 0.5
            side = 1
        if abs(f_middle) <= 1e-13 * max(abs(test(a)), abs(test(b))):
            break
    return best


def continue_cycles(field: VectorField, start: HopfStart | SimulatedCycle, to: float,
                    options: CycleOptions | None = None) -> CycleBranch:
    """Follow the branch of cycles from ``start`` until its active parameter passes
    ``to`` [SI], or it ends for a stated reason (:class:`CycleBranch.end_reason`).

    ``start`` is a Hopf point (anything with ``parameter``, ``state`` and
    ``frequency_hz``, as ``branch.Bifurcation``; a second parameter of a
    two-parameter field is held at its value) or a :class:`SimulatedCycle`.
    """
    opts = CycleOptions() if options is None else options
    k = len(field.parameter_names)
    if not 0 <= opts.parameter_index < k:
        raise ParameterError("parameter_index", f"must name one of {field.parameter_names}")
    mesh = Mesh.uniform(opts.ntst, opts.ncol)
    collocation = Collocation(field, mesh, opts.parameter_index, opts.weights)
    stepper = _Stepper(collocation, opts)
    active = opts.parameter_index
    name = field.parameter_names[active]
    names = tuple(field.state_names)

    def ended(points: list[CyclePoint], found: list[CycleBifurcation], reason: str,
              message: str) -> CycleBranch:
        return CycleBranch(name, names, tuple(points), tuple(found), reason, message)

    first_step = opts.step
    if isinstance(start, SimulatedCycle):
        guess = simulated_cycle(start, mesh)
        frozen = Direction(np.zeros_like(guess.nodes), 0.0, 1.0)
        # a fixed-parameter correction: the arclength row pins the parameter
        first = collocation.correct(guess, guess.nodes, guess, frozen, 0.0,
                                    tolerance=opts.tolerance)
        if not first.converged:
            return ended([], [], START_FAILED, f"the simulated cycle did not converge to a "
                         f"periodic orbit ({first.reason})")
        orbit = first.orbit
        tangent = stepper.tangent(orbit, Direction(np.zeros_like(orbit.nodes), 0.0,
                                                   float(np.sign(to - orbit.parameters[active])
                                                         or 1.0)))
        # orient toward ``to``
        if np.sign(tangent.parameter) != np.sign(to - orbit.parameters[active]):
            tangent = Direction(-tangent.nodes, -tangent.period, -tangent.parameter)
    else:
        if start.state is None:
            raise ParameterError("start", "the Hopf point carries no state")
        lam = np.atleast_1d(np.asarray(start.parameter, dtype=float))
        if lam.size != k:
            raise ParameterError("start", f"has {lam.size} parameters, the field {k}")
        equilibrium, eigen_direction = hopf_cycle(field, np.asarray(start.state), lam,
                                                  start.frequency_hz, mesh)
        scale = 1.0 / np.sqrt(collocation.norm_squared(eigen_direction))
        tangent = replace(eigen_direction, nodes=eigen_direction.nodes * scale)
        first, first_step = _first_cycle(collocation, equilibrium, tangent, opts)
        if not first.converged:
            return ended([], [], START_FAILED, f"the first cycle from the Hopf point did not "
                         f"converge ({first.reason}) at first steps from {opts.step:g} to "
                         f"{first_step:g}")
        orbit = first.orbit
        tangent = stepper.tangent(orbit, tangent)

    # a simulated cycle's mesh is adapted before the branch starts (at the fixed parameter:
    # from a Hopf point that problem is singular, and the first cycle is a sine anyway)
    adaptations = START_ADAPTATIONS if opts.adapt_every and isinstance(start, SimulatedCycle) \
        else 0
    for _ in range(adaptations):
        adapted, adapted_tangent = stepper.remesh(orbit, tangent)
        pinned = Direction(np.zeros_like(adapted.nodes), 0.0, 1.0)
        again = stepper.collocation.correct(adapted, adapted.nodes, adapted, pinned, 0.0,
                                            tolerance=opts.tolerance)
        if not again.converged:
            return ended([], [], START_FAILED, f"the first cycle did not converge on the "
                         f"adapted mesh ({again.reason})")
        orbit = again.orbit
        tangent = stepper.tangent(orbit, adapted_tangent)
    points = [stepper.point(orbit, tangent)]
    found: list[CycleBifurcation] = []
    ds = first_step
    initial_side = np.sign(to - points[0].parameter)
    while True:
        if len(points) >= opts.max_points:
            return ended(points, found, MAX_POINTS, f"{opts.max_points} points")
        last = points[-1]
        correction = stepper.step(last.orbit, tangent, ds)
        if not correction.converged:
            ds *= 0.5
            if ds < opts.min_step:
                return ended(points, found, STEP_TOO_SMALL,
                             f"Newton failed at every step down to {opts.min_step:g} "
                             f"({correction.reason}) after {name} = {last.parameter:.9g}")
            continue
        orbit = correction.orbit
        if abs(orbit.period - last.orbit.period) > opts.period_jump * last.orbit.period:
            if ds > 4 * opts.min_step:
                ds *= 0.5
                continue
            return ended(points, found, PERIOD_JUMP,
                         f"the period jumps from {last.orbit.period:.6g} s to "
                         f"{orbit.period:.6g} s at {name} = {last.parameter:.9g}")
        new_tangent = stepper.tangent(orbit, tangent)
        point = stepper.point(orbit, new_tangent)
        through = _through_equilibrium(stepper.collocation, last.orbit, orbit)
        if through is not None:
            crossing = last.parameter + through * (orbit.parameters[active] - last.parameter)
            return ended(points, found, COLLAPSED,
                         f"the cycles shrink onto the equilibrium and pass through it (the "
                         f"next cycle is the last one's reflection) near {name} = "
                         f"{crossing:.6g}")
        if np.max(orbit.peak_to_peak) < opts.amplitude_threshold:
            return ended(points, found, COLLAPSED,
                         f"the cycle collapses onto the equilibrium (peak-to-peak below "
                         f"{opts.amplitude_threshold:g}) at {name} = {point.parameter:.9g}")
        if not point.floquet.trivial_error <= opts.trivial_tolerance:
            return ended(points, found, FLOQUET_INACCURATE,
                         f"|mu_trivial - 1| = {point.floquet.trivial_error:.3g} at "
                         f"{name} = {point.parameter:.9g}: refine the mesh (ntst)")
        if opts.locate:
            for kind in _detected(last, point):
                located = _locate(stepper, kind, last, tangent, ds, point)
                if located is not None and _genuine(kind, located):
                    found.append(CycleBifurcation(kind, located.parameter, located,
                                                  len(points) - 1))
        if np.sign(to - point.parameter) != initial_side:
            final = stepper.pinned(last.orbit, orbit, to)
            if final is None:
                points.append(point)
                return ended(points, found, REACHED_END, f"{name} passed {to:g} (the cycle at "
                             f"{to:g} itself did not converge)")
            points.append(stepper.point(final, stepper.tangent(final, new_tangent)))
            return ended(points, found, REACHED_END, f"{name} reached {to:g}")
        points.append(point)
        tangent = new_tangent
        if correction.effort <= 3:
            ds = min(ds * 1.5, opts.max_step)
        elif correction.effort >= 7:
            ds *= 0.7
        if opts.adapt_every and len(points) % opts.adapt_every == 0:
            orbit, tangent = stepper.remesh(point.orbit, tangent)
            points[-1] = replace(point, orbit=orbit)


def _first_cycle(collocation: Collocation, equilibrium: Orbit, tangent: Direction,
                 options: CycleOptions) -> tuple[Correction, float]:
    """The first cycle from a Hopf point, one arclength step along the eigen-direction
    ``tangent`` from the ``equilibrium`` (the phase reference is the eigen-direction itself),
    and the step that gave it.

    The step is ``options.step``, grown by :data:`START_GROWTH` up to
    :data:`START_GROWTHS` times where Newton fails.  The Hopf point is where the cycles
    meet the equilibria (a branch point of the collocation equations): the Newton matrix's
    condition grows as the inverse of the first cycle's amplitude, and the cycle's
    parameter, which departs from the Hopf point's as the amplitude squared, is fixed by
    residuals proportional to the amplitude.  A step that is small for the field's
    scales (in the SI norm, 0.3 is an oscillation of 0.4 N/s in a brake force's rate of a
    2.5 kN force, 1e-6 of it: examples/gear_walk.toml) leaves that parameter to the
    residuals' rounding, and Newton wanders there, above its tolerance, without
    converging.  A larger first cycle is better conditioned; one too large for Newton's
    first guess (the eigen-direction) fails too, and the start then fails, saying so."""
    for growth in range(START_GROWTHS + 1):
        step = options.step * START_GROWTH ** growth
        guess = Orbit(equilibrium.mesh, equilibrium.nodes + step * tangent.nodes,
                      equilibrium.period, equilibrium.parameters.copy())
        first = collocation.correct(guess, tangent.nodes, equilibrium, tangent, step,
                                    tolerance=options.tolerance)
        if first.converged:
            return first, step
    return first, step


def _through_equilibrium(collocation: Collocation, last: Orbit, new: Orbit) -> float | None:
    """Where between two cycles the branch passed through the equilibrium, as a fraction of
    the step, or ``None``.

    A branch of cycles that meets its equilibrium (a Hopf point) continues,
    on the collocation equations, as the same cycles shifted by half a period:
    ``x_0 - a phi`` for ``x_0 + a phi``.  So the two cycles' deviations from
    their means point against each other; the amplitude at the crossing is
    interpolated linearly through zero.
    """
    a = last.nodes - np.mean(last.nodes, axis=1, keepdims=True)
    b = new.nodes - np.mean(new.nodes, axis=1, keepdims=True)
    overlap = collocation.inner(a, b)
    if overlap >= 0.0:
        return None
    size_a, size_b = np.sqrt(collocation.inner(a, a)), np.sqrt(collocation.inner(b, b))
    return float(size_a / (size_a + size_b))


def _genuine(kind: str, point: CyclePoint) -> bool:
    """A located torus needs a complex pair on the unit circle (not a neutral saddle)."""
    if kind != "torus":
        return True
    mu = point.floquet.multipliers
    complex_pairs = mu[~point.floquet.real_mask()]
    return bool(complex_pairs.size and np.min(np.abs(np.abs(complex_pairs) - 1.0)) < 1e-3)
