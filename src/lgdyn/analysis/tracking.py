"""Every zero crossing of every root branch along one positive parameter.

The searches for critical speeds (:mod:`lgdyn.analysis.critical_speed`) and
critical dampers (:mod:`lgdyn.analysis.critical_damping`) ask the same
question: where does a *margin* ``g(s)`` of some root ``s`` change sign as a
parameter ``p`` (the speed, a damper coefficient) runs over ``[start, stop]``?
The margin is ``Re s`` for a critical speed and ``zeta(s) - zeta*`` for a
critical damper.  :func:`track` answers it by following every root branch:

1. **Grid.** The roots are solved on a geometric grid whose ratio between
   neighbours is at most ``1 + resolution`` (one batched solve).
2. **Branches.** The roots at neighbouring samples are paired by an
   optimal assignment (Hungarian method) to a linear prediction from the
   branch's previous step, so that each branch ``s_b(p)`` is a continuous
   sequence of roots, smooth except where two roots meet.
3. **Step control.** On each interval the change of each branch's margin is
   measured: its curvature ``g''`` (second divided differences in ``ln p``,
   over the samples either side) bounds the distance between the margin
   and its linear interpolant by ``E = h^2 |g''| / 8`` (``h`` the step in
   ``ln p``).  The interval is split at its geometric mean, in batched
   rounds, while ``E`` exceeds ``THETA`` times the margin's smaller distance
   to zero at the two ends (or its larger distance, where the sign changes
   once), unless ``E`` is within the root's own neutral tolerance or the
   step is below ``SMALLEST_STEP``.  Near zero the steps therefore shrink
   with the distance to zero; far from it they stay at the grid's.
4. **Crossings.** A branch whose margin changes sign between two samples
   (beyond its neutral tolerance on both sides) crosses zero there; Brent's
   method on that branch (the root nearest its interpolant at each trial
   value) finds the crossing to ``rtol``.  A conjugate pair is one crossing
   of multiplicity 2.  A branch that reaches its neutral band and returns
   is a *touch* (marginal there), not a crossing; one that starts (ends) the
   range in its neutral band and leaves it crosses where it leaves.

Every root set is solved once: solves are cached by parameter value and
counted.

What it can and cannot miss
---------------------------
* **Guaranteed:** any interval of ``p`` on which the number of roots with a
  positive margin differs from its surroundings, and whose ends differ by
  more than the factor ``1 + resolution``, contains a grid sample, so both
  of its crossings are found.  This needs nothing of the roots but that
  they be continuous in ``p``.
* **Found when the branch is smooth on the scale of the step:** a narrower
  band, including one where a root pokes through zero and back between two
  grid samples.  The band shows as a branch bending towards zero, the step
  control splits the intervals around it until the linear interpolant is
  within ``THETA`` of its distance to zero, and the band appears between
  samples.  It can be missed only if the branch's margin has a feature
  narrower than the local step that leaves its values at the samples on
  either side, and their curvature, unchanged (tested against dense scans:
  ``tests/test_tracking.py``).
* **Not resolved:** two crossings closer than ``SMALLEST_STEP`` (relative)
  to each other, and roots that the solver does not return (for an exact
  tire: roots its realisation does not seed, see the solver's notes).
  Intervals still asking to be split when the samples reach ``SPLIT_BUDGET``
  times the first grid (rounding noise beyond the roots' tolerances does
  that) are returned as ``unresolved``, never silently passed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
from scipy.optimize import linear_sum_assignment

from lgdyn.core.errors import ParameterError
from lgdyn.core.roots import bracketed_root
from lgdyn.core.types import ComplexArray, FloatArray

#: Default largest relative step between grid samples, the searches' shared resolution.
RESOLUTION = 0.05
#: Smallest relative step into which an interval is split [-].
SMALLEST_STEP = 1e-6
#: Fraction of the margin's distance to zero that the interpolation error may reach.
THETA = 0.5
#: Interpolation errors up to this many neutral tolerances count as rounding.
NOISE = 4.0
#: A root appearing or vanishing within this fraction of its scale of zero margin is
#: followed by splitting the interval (exact tires only: finite systems keep their roots).
RELEVANT = 0.1
#: Rounds of splitting at most, and samples at most (bounds memory and time).
ROUNDS = 80
MAX_SAMPLES = 200_000
#: Splitting adds at most this many times the first grid's samples (or SPLIT_FLOOR):
#: smooth branches need a few per cent more; only noise (a matrix whose roots rounding
#: scatters beyond their tolerances) asks for more, and is reported as unresolved.
SPLIT_BUDGET = 10
SPLIT_FLOOR = 2000
#: Crossings located at most; brackets beyond are reported as unresolved.
MAX_EVENTS = 1000
#: Smallest resolution accepted.
SMALLEST_RESOLUTION = 1e-4


@dataclass(frozen=True)
class RootSet:
    """The roots at one parameter value, each with its neutral tolerance [same units]."""

    values: ComplexArray
    tolerances: FloatArray


#: ``solve(parameters, seeds)``: the roots at each parameter value.  ``seeds[i]`` are
#: roots known near ``parameters[i]`` (its neighbours'), empty on the first grid; a
#: solver that continues roots (exact tires) starts from them, an eigen-solver ignores them.
Solver = Callable[[FloatArray, Sequence[ComplexArray]], list[RootSet]]
#: ``margin(values, tolerances) -> (g, g_tolerance, scale)``: the margin of each root,
#: the band within which its sign is undetermined, and its natural size (``|s|`` for
#: ``Re s``, 1 for a damping ratio).
Margin = Callable[[ComplexArray, FloatArray], tuple[FloatArray, FloatArray, FloatArray]]


@dataclass(frozen=True)
class Event:
    """A branch whose margin crosses zero.

    Attributes
    ----------
    parameter
        Where [units of the parameter].
    root
        The crossing root (the one with ``Im s >= 0`` of a pair).
    direction
        +1 where the margin rises through zero as the parameter rises, else -1.
    multiplicity
        2 for a conjugate pair, 1 for a real root.
    """

    parameter: float
    root: complex
    direction: int
    multiplicity: int


@dataclass(frozen=True)
class Track:
    """Result of :func:`track`.

    Attributes
    ----------
    parameters
        The samples, increasing.
    branches
        Root of each branch at each sample, ``(sample, branch)``; NaN where absent.
    margins, margin_tolerances
        The branches' margins and their neutral bands, same shape.
    events
        The crossings, in increasing parameter.
    touches
        Parameters at which a branch is neutral between samples of one sign.
    unresolved
        Parameters of intervals left unsplit by the limits on rounds and samples,
        or where a root near zero margin appeared or vanished at the smallest step.
    solves
        Root sets solved, each parameter value once.
    """

    parameters: FloatArray = field(repr=False)
    branches: ComplexArray = field(repr=False)
    margins: FloatArray = field(repr=False)
    margin_tolerances: FloatArray = field(repr=False)
    events: tuple[Event, ...]
    touches: tuple[float, ...]
    unresolved: tuple[float, ...]
    solves: int

    def positive(self, index: int) -> int:
        """Roots with a margin beyond their band above zero at sample ``index``."""
        g, t = self.margins[index], self.margin_tolerances[index]
        return int(np.sum(np.where(np.isnan(g), False, g > t)))

    def neutral(self, index: int) -> npt.NDArray[np.intp]:
        """Branches within their neutral band at sample ``index``."""
        g, t = self.margins[index], self.margin_tolerances[index]
        return np.flatnonzero(np.where(np.isnan(g), False, np.abs(g) <= t))


class _Cache:
    """Root sets by parameter value: each value solved once, and counted."""

    def __init__(self, solve: Solver) -> None:
        self._solve = solve
        self._sets: dict[float, RootSet] = {}

    @property
    def solves(self) -> int:
        return len(self._sets)

    def __call__(self, parameters: FloatArray, seeds: Sequence[ComplexArray]) -> list[RootSet]:
        keys = [float(p) for p in parameters]
        unsolved = [i for i, k in enumerate(keys) if k not in self._sets]
        if unsolved:
            found = self._solve(np.array([keys[i] for i in unsolved]), [seeds[i] for i in unsolved])
            for i, roots in zip(unsolved, found, strict=True):
                self._sets[keys[i]] = roots
        return [self._sets[k] for k in keys]


def _link(before: ComplexArray, predicted: ComplexArray, after: ComplexArray,
          gate: bool) -> npt.NDArray[np.intp]:
    """Index in ``after`` of each root of ``before`` (-1: none), by optimal assignment."""
    out = np.full(before.size, -1, dtype=np.intp)
    if before.size == 0 or after.size == 0:
        return out
    cost = np.abs(predicted[:, None] - after[None, :])
    rows, cols = linear_sum_assignment(cost)
    if gate:  # sets of changing size: a far pairing is a root lost and another found
        size = np.maximum(np.abs(predicted[rows]), np.abs(after[cols]))
        keep = cost[rows, cols] <= 0.5 * size
        rows, cols = rows[keep], cols[keep]
    out[rows] = cols
    return out


class _Samples:
    """The sorted samples, their root sets and the links between neighbours."""

    def __init__(self, parameters: FloatArray, sets: list[RootSet]) -> None:
        self.parameters = [float(p) for p in parameters]
        self.sets = sets
        self.gate = len({s.values.size for s in sets}) > 1
        self.links: list[npt.NDArray[np.intp]] = []
        clear = self._clear_links()
        for k in range(len(sets) - 1):
            known = clear[k]
            self.links.append(known if known is not None else self._make_link(k))

    def _clear_links(self) -> list[npt.NDArray[np.intp] | None]:
        """Links that need no assignment: each root's nearest root at the next sample
        is nearer than half its second nearest, and they form a one-to-one map."""
        out: list[npt.NDArray[np.intp] | None] = [None] * (len(self.sets) - 1)
        if self.gate or len(self.sets) < 2 or self.sets[0].values.size < 2:
            return out
        stacked = np.stack([r.values for r in self.sets])
        distance = np.abs(stacked[:-1, :, None] - stacked[1:, None, :])  # (k, i, j)
        order = np.argsort(distance, axis=-1)
        nearest = np.take_along_axis(distance, order[..., :1], axis=-1)[..., 0]
        second = np.take_along_axis(distance, order[..., 1:2], axis=-1)[..., 0]
        chosen = order[..., 0]
        size = stacked.shape[1]
        one_to_one = np.all(np.sort(chosen, axis=-1) == np.arange(size), axis=-1)
        clear = one_to_one & np.all(nearest < 0.5 * second, axis=-1)
        for k in np.flatnonzero(clear):
            out[k] = chosen[k].astype(np.intp)
        return out

    def _previous(self, k: int) -> npt.NDArray[np.intp]:
        """Index at ``k - 1`` of each root at ``k`` (-1: none)."""
        out = np.full(self.sets[k].values.size, -1, dtype=np.intp)
        if k == 0:
            return out
        link = self.links[k - 1]
        has = link >= 0
        out[link[has]] = np.flatnonzero(has)
        return out

    def _make_link(self, k: int) -> npt.NDArray[np.intp]:
        here = self.sets[k].values
        predicted = here.copy()
        previous = self._previous(k)
        if k > 0:
            has = previous >= 0
            u = np.log(self.parameters[k - 1 : k + 2])
            ratio = (u[2] - u[1]) / (u[1] - u[0])
            before = self.sets[k - 1].values[previous[has]]
            predicted[has] = here[has] + (here[has] - before) * ratio
        return _link(here, predicted, self.sets[k + 1].values, self.gate)

    def insert(self, k: int, parameter: float, roots: RootSet) -> None:
        """Put ``roots`` at ``parameter`` between samples ``k`` and ``k + 1``."""
        self.parameters.insert(k + 1, parameter)
        self.sets.insert(k + 1, roots)
        self.gate = self.gate or roots.values.size != self.sets[k].values.size
        self.links[k : k + 1] = [np.empty(0, dtype=np.intp), np.empty(0, dtype=np.intp)]
        self.links[k] = self._make_link(k)
        self.links[k + 1] = self._make_link(k + 1)

    def branch_table(self) -> npt.NDArray[np.intp]:
        """Root index of each branch at each sample, ``(sample, branch)``; -1 where absent."""
        size = self.sets[0].values.size
        if not self.gate and all(link.size == size and link.min(initial=0) >= 0
                                 for link in self.links):
            table = np.empty((len(self.sets), size), dtype=np.intp)
            table[0] = np.arange(size)
            for k, link in enumerate(self.links):
                table[k + 1] = link[table[k]]
            return table
        columns: list[list[int]] = []
        current = {i: i for i in range(self.sets[0].values.size)}  # root index -> column
        for i in range(self.sets[0].values.size):
            columns.append([i])
        for k, link in enumerate(self.links):
            following: dict[int, int] = {}
            for root, column in current.items():
                nxt = int(link[root])
                if nxt >= 0:
                    following[nxt] = column
            for j in range(self.sets[k + 1].values.size):
                if j not in following:
                    following[j] = len(columns)
                    columns.append([-1] * (k + 1))
            for j, column in following.items():
                columns[column].append(j)
            for column in range(len(columns)):
                if len(columns[column]) < k + 2:
                    columns[column].append(-1)
            current = following
        return np.array(columns, dtype=np.intp).T.reshape(len(self.sets), len(columns))


def follow(parameters: FloatArray, values: ComplexArray) -> ComplexArray:
    """The roots ``(sample, root)`` at increasing ``parameters`` (> 0), reordered so that
    each column is one branch (step 2 of the module docstring)."""
    sets = [RootSet(v, np.zeros(v.shape)) for v in np.asarray(values)]
    samples = _Samples(np.asarray(parameters, float), sets)
    index = samples.branch_table()
    if index.shape != np.shape(values) or index.min(initial=0) < 0:  # cannot happen: sizes
        raise ValueError("every sample needs the same number of roots")  # are all equal
    return np.take_along_axis(np.asarray(values), index, axis=1)


def _table(samples: _Samples, index: npt.NDArray[np.intp], margin: Margin
           ) -> tuple[ComplexArray, FloatArray, FloatArray, FloatArray]:
    m, b = index.shape
    if index.min(initial=0) >= 0 and len({r.values.size for r in samples.sets}) == 1:
        stacked = np.stack([r.values for r in samples.sets])
        tolerances = np.stack([r.tolerances for r in samples.sets])
        values = np.take_along_axis(stacked, index, axis=1)
        g, tol, scale = margin(values, np.take_along_axis(tolerances, index, axis=1))
        return values, np.asarray(g, float), np.asarray(tol, float), np.asarray(scale, float)
    values = np.full((m, b), np.nan + 0j)
    g = np.full((m, b), np.nan)
    tol = np.full((m, b), np.nan)
    scale = np.full((m, b), np.nan)
    for k, roots in enumerate(samples.sets):
        present = index[k] >= 0
        if not present.any():
            continue
        gk, tk, sk = margin(roots.values, roots.tolerances)
        values[k, present] = roots.values[index[k, present]]
        g[k, present] = gk[index[k, present]]
        tol[k, present] = tk[index[k, present]]
        scale[k, present] = sk[index[k, present]]
    return values, g, tol, scale


def _to_split(u: FloatArray, g: FloatArray, tol: FloatArray, scale: FloatArray,
              gated: bool) -> npt.NDArray[np.bool_]:
    """Which intervals the step control splits (module docstring, step 3)."""
    h = np.diff(u)[:, None]
    with np.errstate(all="ignore"):
        slope = np.diff(g, axis=0) / h                                   # (m-1, b)
        second = 2.0 * np.diff(slope, axis=0) / (u[2:, None] - u[:-2, None])  # at samples 1..m-2
    pad = np.full((1, g.shape[1]), np.nan)
    curvature = np.abs(np.vstack([pad, second, pad]))                     # at each sample
    c = np.fmax(curvature[:-1], curvature[1:])                           # either end of interval
    f0, f1 = g[:-1], g[1:]
    t0, t1 = tol[:-1], tol[1:]
    with np.errstate(invalid="ignore"):
        error = np.where(np.isnan(c), np.abs(f1 - f0), h ** 2 * c / 8.0)
        near = np.minimum(np.abs(f0), np.abs(f1))
        far = np.maximum(np.abs(f0), np.abs(f1))
        crossing = (np.abs(f0) > t0) & (np.abs(f1) > t1) & (f0 * f1 < 0.0)
        allowed = np.where(crossing, THETA * far, np.maximum(THETA * near, NOISE * np.fmax(t0, t1)))
        split = np.any(error > allowed, axis=1)  # NaN (a branch absent at an end) compares False
        if gated:  # a root near zero margin that appears or vanishes: look closer
            one = np.isnan(f0) ^ np.isnan(f1)
            present = np.where(np.isnan(f0), f1, f0)
            size = np.where(np.isnan(f0), scale[1:], scale[:-1])
            split |= np.any(one & (np.abs(present) <= RELEVANT * size), axis=1)
    return np.asarray(split & (h[:, 0] > SMALLEST_STEP))


def _grid(start: float, stop: float, resolution: float, min_samples: int) -> FloatArray:
    if not (np.isfinite(resolution) and SMALLEST_RESOLUTION <= resolution <= 1.0):
        raise ParameterError("resolution", f"must lie in [{SMALLEST_RESOLUTION:g}, 1] "
                             f"(got {resolution:g})")
    if min_samples > MAX_SAMPLES:
        raise ParameterError("samples", f"at most {MAX_SAMPLES} (got {min_samples})")
    count = max(3, min_samples,
                math.ceil(math.log(stop / start) / math.log1p(resolution)) + 1)
    if count > MAX_SAMPLES:
        raise ParameterError("resolution", f"the range {start:g}..{stop:g} at this resolution "
                             f"needs {count} samples, more than {MAX_SAMPLES}")
    grid = np.geomspace(start, stop, count)
    grid[0], grid[-1] = start, stop
    return grid


def track(solve: Solver, margin: Margin, start: float, stop: float, *,
          resolution: float = RESOLUTION, rtol: float = 1e-9, min_samples: int = 0,
          progress: Callable[[int, int], None] | None = None) -> Track:
    """Every sign change of every root branch's margin over ``[start, stop]``.

    Parameters
    ----------
    solve
        The roots at given parameter values (:data:`Solver`).
    margin
        Each root's margin (:data:`Margin`).
    start, stop
        The range, ``0 < start < stop``.
    resolution
        Largest relative step of the first grid, in ``[1e-4, 1]``: any band wider
        than the factor ``1 + resolution`` is found whatever the roots do.
    rtol
        Relative tolerance of each crossing.
    min_samples
        At least this many samples on the first grid.
    progress
        Optional callback ``progress(done, total)`` over the rounds of splitting.
    """
    if not (np.isfinite(start) and np.isfinite(stop) and 0.0 < start < stop):
        raise ParameterError("range", f"need 0 < start < stop (got {start:g} to {stop:g})")
    cache = _Cache(solve)
    grid = _grid(start, stop, resolution, min_samples)
    samples = _Samples(grid, cache(grid, [np.empty(0, complex)] * grid.size))
    budget = min(MAX_SAMPLES, grid.size + max(SPLIT_BUDGET * grid.size, SPLIT_FLOOR))
    unresolved: list[float] = []
    for round_ in range(ROUNDS):
        index = samples.branch_table()
        _, g, tol, scale = _table(samples, index, margin)
        u = np.log(np.array(samples.parameters))
        split = np.flatnonzero(_to_split(u, g, tol, scale, samples.gate))
        if progress is not None:
            progress(round_ + 1, round_ + 1 + int(split.size > 0))
        if split.size == 0:
            break
        if len(samples.parameters) + split.size > budget or round_ == ROUNDS - 1:
            unresolved += [samples.parameters[k] for k in split]
            break
        middles = np.sqrt(np.array(samples.parameters)[split]
                          * np.array(samples.parameters)[split + 1])
        seeds = [np.concatenate([samples.sets[k].values, samples.sets[k + 1].values])
                 for k in split]
        found = cache(middles, seeds)
        for k, middle, roots in sorted(zip(split, middles, found, strict=True),
                                       key=lambda item: -item[0]):
            samples.insert(int(k), float(middle), roots)
    index = samples.branch_table()
    values, g, tol, scale = _table(samples, index, margin)
    parameters = np.array(samples.parameters)
    if samples.gate:
        unresolved += _lost_near_zero(parameters, g, scale)
    events, touches, skipped = _events(cache, margin, parameters, values, g, tol, rtol)
    unresolved += skipped
    return Track(parameters=parameters, branches=values, margins=g, margin_tolerances=tol,
                 events=tuple(events), touches=tuple(touches),
                 unresolved=tuple(sorted(set(unresolved))), solves=cache.solves)


def _lost_near_zero(parameters: FloatArray, g: FloatArray, scale: FloatArray) -> list[float]:
    """Where a branch near zero margin begins or ends inside the range."""
    out: list[float] = []
    present = ~np.isnan(g)
    for b in range(g.shape[1]):
        rows = np.flatnonzero(present[:, b])
        for k in (rows[0], rows[-1]):
            if 0 < k < parameters.size - 1 and abs(g[k, b]) <= RELEVANT * scale[k, b]:
                out.append(float(parameters[k]))
    return out


def _events(cache: _Cache, margin: Margin, parameters: FloatArray, values: ComplexArray,
            g: FloatArray, tol: FloatArray, rtol: float
            ) -> tuple[list[Event], list[float], list[float]]:
    """Crossings, touches, and the brackets beyond :data:`MAX_EVENTS`, of every branch.

    A branch within its neutral band at either end of the range that leaves it
    inside the range crosses there too: it starts (or ends) on the axis.
    """
    events: list[Event] = []
    touches: set[float] = set()
    skipped: list[float] = []
    located = 0
    last_sample = parameters.size - 1
    with np.errstate(invalid="ignore"):
        sign = np.where(np.abs(g) <= tol, 0.0, np.sign(g))  # NaN where the branch is absent
    for b in range(g.shape[1]):
        present = np.flatnonzero(~np.isnan(sign[:, b]))
        significant = present[sign[present, b] != 0.0]
        if significant.size == 0:
            continue
        brackets: list[tuple[int, int, int]] = []  # (first, last, direction)
        if present[0] == 0 and significant[0] > 0:  # on the axis at the start
            brackets.append((int(significant[0]) - 1, int(significant[0]),
                             int(sign[significant[0], b])))
        before, after = significant[:-1], significant[1:]
        changes = sign[before, b] != sign[after, b]
        brackets += [(int(i), int(j), int(sign[j, b]))
                     for i, j in zip(before[changes], after[changes], strict=True)]
        if present[-1] == last_sample and significant[-1] < last_sample:  # on it at the stop
            brackets.append((int(significant[-1]), int(significant[-1]) + 1,
                             -int(sign[significant[-1], b])))
        for first, last, direction in brackets:
            if located >= MAX_EVENTS:
                skipped.append(float(parameters[first]))
                continue
            located += 1
            event = _locate(cache, margin, parameters, values[:, b], g[:, b], first, last,
                            direction, rtol)
            if event is not None:
                events.append(event)
        gaps = ~changes & (after - before > 1)
        touches.update(float(parameters[k + 1]) for k in before[gaps])
    events.sort(key=lambda e: e.parameter)
    return events, sorted(touches), skipped


def _locate(cache: _Cache, margin: Margin, parameters: FloatArray, branch: ComplexArray,
            g: FloatArray, first: int, last: int, direction: int, rtol: float) -> Event | None:
    """The crossing of one branch between samples ``first`` and ``last`` (at the neutral
    end where the margins there share their sign); None for the lower member of a
    conjugate pair (its partner reports it)."""
    for k in range(first, last):  # the first pair of neighbours whose raw margins differ
        if g[k] * g[k + 1] <= 0.0:
            break
    a, b = parameters[k], parameters[k + 1]
    sa, sb = branch[k], branch[k + 1]
    dominant = sa if abs(sa.imag) >= abs(sb.imag) else sb
    if dominant.imag < 0.0:
        return None
    multiplicity = 1 if sa.imag == 0.0 and sb.imag == 0.0 else 2
    ua, ub = math.log(a), math.log(b)

    def root(p: float) -> complex:
        w = (math.log(p) - ua) / (ub - ua)
        guess = sa + w * (sb - sa)
        roots = cache(np.array([p]), [np.array([guess])])[0]
        return complex(roots.values[np.argmin(np.abs(roots.values - guess))])

    def value(p: float) -> float:
        s = root(p)
        return float(margin(np.array([s]), np.zeros(1))[0][0])

    p = bracketed_root(value, float(a), float(b), rtol)
    s = root(p)
    if s.imag < 0.0:
        s = s.conjugate()
    return Event(parameter=float(p), root=s, direction=direction, multiplicity=multiplicity)
