"""Cycle folds in two parameters: the curve along which a branch of limit cycles turns back.

A cycle fold (a limit point of cycles, AUTO's ``LP``) is where two cycles, one
stable and one unstable, meet and vanish: in a gear with a subcritical Hopf point
it bounds the hysteretic region, where straight running is stable and yet a large
disturbance ends in shimmy.  :func:`cycle_fold_curve` follows it in two
parameters, by pseudo-arclength continuation of the *minimally augmented* system
(Govaerts, *Numerical Methods for Bifurcations of Dynamical Equilibria*, SIAM
2000, sec. 10.2; Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed.,
sec. 10.3.3):

    G(x, T, lam_1, lam_2) = 0      (collocation, periodicity, phase: :mod:`.collocation`)
    g(x, T, lam_1, lam_2) = 0      (the fold condition)

``A = dG/d(x, T)`` is square (the phase condition fixes the time shift), and at a
cycle fold it is singular (the branch's tangent has no parameter component).
``g`` is the last component of the solution of the bordered system

    [A  b] [w]   [0]
    [c' 0] [g] = [1],

with ``b`` and ``c`` approximate left and right null vectors of ``A`` (updated
after every point to the last ``v`` and ``w``), so ``g = 0`` exactly where ``A`` is
singular.  Its gradient is ``g_z = -v' (A_z w)``, with ``v`` the solution of the
transposed bordered system; ``v' A_z(z) w`` is the gradient of ``v' G`` along ``w``,
taken as a central difference of the exact Jacobian ``dG/dz`` at ``z +- eps w``
(relative step 1e-6): it only steers Newton, which converges on the exact ``G``
and ``g``.  One parameter held, the system is square and Newton *locates* the fold
(it refines the false-position location of :func:`~.periodic.continue_cycles`);
both free, it is followed in the scaled unknowns (states by the fold cycle's
amplitude, nodes weighted so their Euclidean norm is the orbit's RMS, the period by
its value, each parameter by its range), until the curve leaves the box.

Each point's ``stable`` says whether every Floquet multiplier but the trivial one
and the fold's (the two nearest 1) lies inside the unit circle: where it does, the
fold joins a stable cycle to an unstable one, and the curve bounds a region of
coexisting stable cycles.

What it can miss or where it ends (the end reason says which): the mesh of the
starting fold is kept along the whole curve (no adaptation: raise ``ntst`` where
the cycle's shape changes much along it); the curve ends where the cycles shrink
onto the equilibrium (a Bautin point, where it meets the Hopf curve: the collocation
is singular there), where Newton fails at the smallest step, or at ``max_points``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sparse
import scipy.sparse.linalg as sparse_linalg

from lgdyn.analysis.continuation.branch import Branch, BranchPoint
from lgdyn.analysis.continuation.collocation import Collocation, Direction, Orbit
from lgdyn.analysis.continuation.field import VectorField
from lgdyn.analysis.continuation.floquet import floquet
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray

#: Relative step of the central difference of the Jacobian along the null vector.
DIFFERENCE = 1e-6
#: Why a cycle-fold curve ended.
REACHED_END = "reached the end of the range"
STEP_TOO_SMALL = "Newton failed at the smallest step"
MAX_POINTS = "stopped after the largest number of points"
COLLAPSED = "the cycles shrink onto the equilibrium (a Bautin point, on the Hopf curve)"
LOCATE_FAILED = "the fold did not converge at the second parameter's start value"


@dataclass(frozen=True)
class CycleFoldOptions:
    """Step control of :func:`cycle_fold_curve` (steps in the scaled unknowns)."""

    step: float = 0.01
    min_step: float = 1e-6
    max_step: float = 0.05
    tolerance: float = 1e-11
    max_iterations: int = 12
    max_points: int = 400
    #: A fold cycle whose largest peak-to-peak amplitude falls below this fraction of the
    #: starting one's ends the curve (:data:`COLLAPSED`).
    collapse_fraction: float = 1e-3

    def __post_init__(self) -> None:
        if not 0 < self.min_step <= self.step <= self.max_step:
            raise ParameterError("step", "needs 0 < min_step <= step <= max_step")


@dataclass
class _FoldSystem:
    """The minimally augmented cycle-fold system on one mesh, over the unknowns
    ``y = (nodes node by node, T, lam_1, lam_2)`` in SI, and its scaling."""

    field: VectorField
    collocation: Collocation
    reference: FloatArray          # the phase condition's reference orbit (nodes)
    border_b: FloatArray           # ~ left null vector of A
    border_c: FloatArray           # ~ right null vector of A
    scale: FloatArray              # y = scale * (scaled unknowns)

    @property
    def size(self) -> int:
        """``n N + 1``: the rows of ``G`` and the unknowns ``(x, T)``."""
        return self.reference.size + 1

    def orbit(self, y: FloatArray) -> Orbit:
        """The orbit of ``y``."""
        n = self.reference.shape[0]
        return Orbit(self.collocation.mesh, y[:-3].reshape(-1, n).T.copy(), float(y[-3]),
                     np.array(y[-2:], dtype=float))

    def residual_g(self, orbit: Orbit) -> FloatArray:
        """``G``: collocation, periodicity and phase ``(n N + 1,)``."""
        idle = Direction(np.zeros_like(orbit.nodes), 0.0, 0.0)
        return self.collocation.residual(orbit, self.reference, orbit, idle, 0.0)[:-1]

    def jacobian_g(self, orbit: Orbit) -> sparse.csc_matrix:
        """``dG/dy`` ``(n N + 1, n N + 3)``: the collocation's Newton matrix without its
        arclength row, and the second parameter's column."""
        idle = Direction(np.zeros_like(orbit.nodes), 0.0, 0.0)
        first = self.collocation.matrix(orbit, self.reference, idle)[:-1, :]
        x, _ = self.collocation.at_gauss_points(orbit.nodes)
        n, ntst, ncol = x.shape
        flat = x.reshape(n, ntst * ncol)
        lam = np.repeat(orbit.parameters[:, None], ntst * ncol, axis=1)
        b = self.field.parameter_jacobian(flat, lam)[:, 1, :].reshape(n, ntst, ncol)
        column = np.zeros(first.shape[0])
        column[:ntst * ncol * n] = -orbit.period * b.transpose(1, 2, 0).ravel()
        return sparse.hstack([first, sparse.csc_matrix(column[:, None])], format="csc")

    def bordered(self, matrix: sparse.csc_matrix) -> sparse_linalg.SuperLU:
        """The factorised bordered matrix ``[[A, b], [c', 0]]``."""
        size = self.size
        a = matrix[:, :size]
        top = sparse.hstack([a, sparse.csc_matrix(self.border_b[:, None])])
        bottom = sparse.csc_matrix(np.append(self.border_c, 0.0)[None, :])
        return sparse_linalg.splu(sparse.vstack([top, bottom], format="csc"))

    def test_function(self, y: FloatArray) -> tuple[FloatArray, float, FloatArray,
                                                    sparse.csc_matrix, FloatArray, FloatArray]:
        """``G``, ``g``, ``dg/dy``, ``dG/dy``, and the null vectors ``w`` and ``v``."""
        orbit = self.orbit(y)
        value = self.residual_g(orbit)
        matrix = self.jacobian_g(orbit)
        lu = self.bordered(matrix)
        rhs = np.zeros(self.size + 1)
        rhs[-1] = 1.0
        right = lu.solve(rhs)
        left = lu.solve(rhs, trans="T")
        w, g = right[:-1], float(right[-1])
        v = left[:-1]
        along = np.concatenate([w, [0.0, 0.0]])
        eps = DIFFERENCE * (1.0 + np.max(np.abs(y[:-2]))) / max(np.max(np.abs(w)), 1e-300)
        plus = self.jacobian_g(self.orbit(y + eps * along)).T @ v
        minus = self.jacobian_g(self.orbit(y - eps * along)).T @ v
        gradient = -(plus - minus) / (2.0 * eps)
        return value, g, gradient, matrix, w, v

    def full(self, y: FloatArray) -> tuple[FloatArray, sparse.csc_matrix, FloatArray,
                                           FloatArray]:
        """``(G, g)`` and its Jacobian ``(n N + 2, n N + 3)``, and ``w``, ``v``."""
        value, g, gradient, matrix, w, v = self.test_function(y)
        jacobian = sparse.vstack([matrix, sparse.csr_matrix(gradient[None, :])], format="csc")
        return np.append(value, g), jacobian, w, v

    def newton(self, y: FloatArray, row: FloatArray, target: float,
               options: CycleFoldOptions) -> tuple[FloatArray, bool, int]:
        """Newton on ``(G, g) = 0`` and the linear condition ``row . (y / scale) = target``."""
        y = np.array(y, dtype=float)
        for iteration in range(1, options.max_iterations + 1):
            value, jacobian, _, _ = self.full(y)
            extra = float(row @ (y / self.scale)) - target
            residual = np.append(value, extra)
            if not np.all(np.isfinite(residual)):
                return y, False, iteration
            scaled = jacobian @ sparse.diags(self.scale)
            system = sparse.vstack([scaled, sparse.csr_matrix(row[None, :])], format="csc")
            try:
                update = sparse_linalg.splu(system).solve(-residual)
            except RuntimeError:
                return y, False, iteration
            if not np.all(np.isfinite(update)):
                return y, False, iteration
            y = y + self.scale * update
            if np.max(np.abs(update)) <= options.tolerance * (
                    1.0 + np.max(np.abs(y / self.scale))):
                return y, True, iteration
        return y, False, options.max_iterations

    def tangent(self, y: FloatArray, previous: FloatArray) -> FloatArray:
        """The unit tangent of the curve in the scaled unknowns, oriented along ``previous``."""
        _, jacobian, _, _ = self.full(y)
        scaled = jacobian @ sparse.diags(self.scale)
        system = sparse.vstack([scaled, sparse.csr_matrix(previous[None, :])], format="csc")
        rhs = np.zeros(system.shape[0])
        rhs[-1] = 1.0
        t = sparse_linalg.splu(system).solve(rhs)
        t = t / np.linalg.norm(t)
        return t if t @ previous >= 0 else -t

    def update_borders(self, y: FloatArray) -> None:
        """``b``, ``c`` and the phase reference from the converged point ``y``."""
        _, _, _, _, w, v = self.test_function(y)
        self.border_c = w / np.linalg.norm(w)
        self.border_b = v / np.linalg.norm(v)
        self.reference = self.orbit(y).nodes


def _null_vectors(matrix: sparse.csc_matrix, size: int) -> tuple[FloatArray, FloatArray]:
    """Right and left null vectors of the (nearly singular) square ``A``, by two steps of
    inverse iteration from a fixed, generic start."""
    a = matrix[:, :size].tocsc()
    try:
        lu = sparse_linalg.splu(a)
    except RuntimeError:
        lu = sparse_linalg.splu(a + sparse.identity(size, format="csc") * 1e-12 *
                                abs(a).max())
    generic = np.cos(np.arange(size) * 1.618) + 0.1
    right, left = generic.copy(), generic.copy()
    for _ in range(2):
        right = lu.solve(right)
        right /= np.linalg.norm(right)
        left = lu.solve(left, trans="T")
        left /= np.linalg.norm(left)
    return right, left


def _located(field: VectorField, fold: Orbit, ranges: tuple[float, float],
             options: CycleFoldOptions) -> tuple[_FoldSystem, FloatArray | None]:
    """The fold system about ``fold`` (its scaling from the cycle's peak-to-peak amplitudes,
    its period and the parameters' ``ranges``), and the fold converged from ``fold``
    with the second parameter held (``None``: Newton failed)."""
    n, count = fold.nodes.shape
    amplitude = np.maximum(np.ptp(fold.nodes, axis=1), 1e-12 * max(1.0, np.ptp(fold.nodes)))
    scale = np.concatenate([np.tile(amplitude * np.sqrt(count), count),
                            [fold.period, ranges[0], ranges[1]]])
    system = _FoldSystem(field, Collocation(field, fold.mesh, 0), fold.nodes.copy(),
                         np.zeros(n * count + 1), np.zeros(n * count + 1), scale)
    system.border_c, system.border_b = _null_vectors(system.jacobian_g(fold), system.size)
    y = np.concatenate([fold.nodes.T.ravel(), [fold.period], fold.parameters[:2]])
    held = np.zeros(len(y))
    held[-1] = 1.0
    y, converged, _ = system.newton(y, held, float(y[-1] / scale[-1]), options)
    if not converged:
        return system, None
    system.update_borders(y)
    return system, y


def locate_cycle_fold(field: VectorField, guess: Orbit,
                      options: CycleFoldOptions | None = None) -> Orbit | None:
    """The cycle fold in the first parameter nearest ``guess`` (a cycle near a fold, on a
    two-parameter field), the second parameter held at ``guess``'s value: Newton on the
    minimally augmented system (module docstring); ``None`` where it does not converge."""
    if len(field.parameter_names) != 2:
        raise ParameterError("guess", "locating a cycle fold needs a field of two parameters")
    ranges = (max(1.0, abs(float(guess.parameters[0]))), max(1.0, abs(float(guess.parameters[1]))))
    system, y = _located(field, guess, ranges, options or CycleFoldOptions())
    return None if y is None else system.orbit(y)


def cycle_fold_curve(field: VectorField, fold: Orbit, first: tuple[float, float],
                     second: tuple[float, float], direction: float = 1.0,
                     options: CycleFoldOptions | None = None) -> Branch:
    """The cycle-fold curve through the box ``first x second`` [SI] from a fold cycle.

    ``fold`` is a cycle at (or near) a fold of a branch in the first parameter, the
    second held (a located ``cycle_fold``'s ``point.orbit`` from
    :func:`~.periodic.continue_cycles` on a two-parameter field); it is first converged
    onto the fold with the second parameter held, then followed with both free, the
    second parameter moving along ``direction`` first, until the curve leaves the box.
    The result's kind is ``"cycle_fold_curve"``, its points ``(lam_1, lam_2)``.
    """
    if len(field.parameter_names) != 2:
        raise ParameterError("second", "a cycle-fold curve needs a field of two parameters; "
                             f"this one has {len(field.parameter_names)}")
    opts = options or CycleFoldOptions()
    for key, (low, high) in (("from", first), ("second", second)):
        if not (np.isfinite(low) and np.isfinite(high)) or low == high:
            raise ParameterError(key, f"the range must have two different ends, got {low} "
                                      f"and {high}")
    system, y = _located(field, fold, (abs(first[1] - first[0]), abs(second[1] - second[0])),
                         opts)
    name = tuple(field.parameter_names)
    if y is None:
        return Branch("cycle_fold_curve", name, (), LOCATE_FAILED)
    collocation = system.collocation
    scale = system.scale
    amplitude = scale[:fold.nodes.shape[0]] / np.sqrt(fold.nodes.shape[1])
    held = np.zeros(len(y))
    held[-1] = 1.0
    start_size = float(np.max(np.ptp(system.orbit(y).nodes, axis=1) / amplitude))
    t = system.tangent(y, np.sign(direction or 1.0) * held)
    points = [_point(field, collocation, system.orbit(y))]
    lower = np.array([min(first), min(second)])
    upper = np.array([max(first), max(second)])
    step = opts.step
    end = MAX_POINTS
    while len(points) < opts.max_points:
        predicted = y / scale + step * t
        candidate, converged, iterations = system.newton(predicted * scale, t,
                                                         float(t @ predicted), opts)
        if converged:
            parameters = candidate[-2:]
            outside = np.flatnonzero((parameters < lower) | (parameters > upper))
            if outside.size:
                face = int(outside[0])
                bound = lower[face] if parameters[face] < lower[face] else upper[face]
                row = np.zeros(len(y))
                row[len(y) - 2 + face] = 1.0
                fraction = (bound - y[-2 + face]) / (candidate[-2 + face] - y[-2 + face])
                guess = y + fraction * (candidate - y)
                last, ok, _ = system.newton(guess, row, bound / scale[len(y) - 2 + face], opts)
                if ok:
                    points.append(_point(field, collocation, system.orbit(last)))
                    end = REACHED_END
                    break
                converged = False
        if not converged:
            step /= 2
            if step < opts.min_step:
                end = STEP_TOO_SMALL
                break
            continue
        size = float(np.max(np.ptp(system.orbit(candidate).nodes, axis=1) / amplitude))
        if size < opts.collapse_fraction * start_size:
            end = COLLAPSED
            break
        y = candidate
        system.update_borders(y)
        t = system.tangent(y, t)
        points.append(_point(field, collocation, system.orbit(y)))
        if iterations <= 3:
            step = min(step * 1.3, opts.max_step)
    return Branch("cycle_fold_curve", name, tuple(points), end)


def _point(field: VectorField, collocation: Collocation, orbit: Orbit) -> BranchPoint:
    """A point of the curve: both parameters, the fold cycle's amplitudes and period, and
    whether every multiplier but the two nearest 1 lies inside the unit circle."""
    multipliers = floquet(collocation, orbit).all_multipliers
    near_one = np.argsort(np.abs(multipliers - 1.0))[:2]
    others = np.delete(multipliers, near_one)
    return BranchPoint(
        parameter=(float(orbit.parameters[0]), float(orbit.parameters[1])),
        state=orbit.nodes[:, 0].copy(),
        amplitude={name: float(a) for name, a in zip(field.state_names, orbit.amplitude,
                                                     strict=True)},
        period=float(orbit.period), stable=bool(np.all(np.abs(others) < 1.0)),
        multipliers_or_eigenvalues=multipliers)
