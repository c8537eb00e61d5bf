"""Equilibrium branches in one parameter, their stability, Hopf points and folds.

:func:`continue_equilibria` follows ``f(x, lam) = 0`` from ``lam = start`` to
``stop`` by pseudo-arclength continuation (:mod:`.arclength`) in the scaled
parameter ``mu = (lam - start) / (stop - start)``, from the equilibrium Newton
finds at ``start`` (from ``x0``, default the origin).  At every point the
eigenvalues of the exact Jacobian give the stability (stable: every real part
negative).

Between neighbouring points the eigenvalues are paired by the assignment that
moves them least (:func:`scipy.optimize.linear_sum_assignment`):

* a complex pair whose real part changes sign is a Hopf point, located by Newton
  on the standard augmented system (:class:`.augmented.HopfSystem`) from the
  linear interpolation of the crossing;
* a sign change of the tangent's parameter component is a fold, located on
  :class:`.augmented.FoldSystem`.

Both are converged to a relative ``1e-11`` in the unknowns, so the parameter is
exact to well below the issue's relative ``1e-8`` for a smooth field.

What it can miss: a pair that crosses and returns within one step (the band of
changed stability narrower than the step: at most ``max_step`` of the range,
2 % by default); a real eigenvalue through zero without a fold (a branch point,
where branches cross: not detected, the branch continues through it); and
anything off the branch followed (other equilibria).  A candidate that does not
converge, or converges outside the step it was found in, is reported in
:attr:`~.branch.ContinuationResult.notes`, never as a point.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from scipy.optimize import linear_sum_assignment

from lgdyn.analysis.continuation.arclength import ArclengthOptions, Box, Path, follow, newton
from lgdyn.analysis.continuation.augmented import FoldSystem, HopfSystem, Scaling
from lgdyn.analysis.continuation.branch import (
    Bifurcation,
    Branch,
    BranchPoint,
    ContinuationResult,
)
from lgdyn.analysis.continuation.field import VectorField
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import ComplexArray, FloatArray

#: Slack [scaled parameter] by which a located point may lie outside its step.
_SLACK = 1e-9
#: Most bisections of a step whose Hopf point Newton does not locate within it.
BISECTIONS = 20


@runtime_checkable
class StartingPoint(Protocol):
    """A field that says where its equilibrium search starts (``None``: the origin)."""

    @property
    def start_state(self) -> FloatArray | None: ...


@dataclass(frozen=True)
class EquilibriumSystem:
    """``F(x, mu) = f(x, lam(mu))`` over ``z = (x, mu)`` for one free parameter."""

    field: VectorField
    scaling: Scaling

    def residual(self, z: FloatArray) -> FloatArray:
        """``f`` ``(n,)``."""
        lam = self.scaling.parameters(z[-1:])
        return self.field.rhs(z[:-1, None], lam[:, None])[:, 0]

    def jacobian(self, z: FloatArray) -> FloatArray:
        """``[J | f_lam scale]`` ``(n, n + 1)``."""
        lam = self.scaling.parameters(z[-1:])
        jac = self.field.jacobian(z[:-1, None], lam[:, None])[:, :, 0]
        fl = self.field.parameter_jacobian(z[:-1, None], lam[:, None])[:, :, 0]
        return np.hstack([jac, fl * self.scaling.scale])


def continue_equilibria(field: VectorField, start: float, stop: float,
                        x0: FloatArray | None = None,
                        options: ArclengthOptions | None = None) -> ContinuationResult:
    """The equilibrium branch of a one-parameter field from ``start`` to ``stop`` [SI],
    with its Hopf points and folds located (module docstring).  Newton starts from
    ``x0``, else from the field's ``start_state`` where it has one (a braking model's
    operating point: :class:`StartingPoint`), else from the origin.

    Raises
    ------
    ParameterError
        ``from``: no equilibrium found at ``start`` from ``x0``; ``parameters``: the
        field has more than one parameter.
    """
    if len(field.parameter_names) != 1:
        raise ParameterError("parameters", "an equilibrium branch follows one parameter; "
                             f"the field has {len(field.parameter_names)}")
    if not (np.isfinite(start) and np.isfinite(stop)) or start == stop:
        raise ParameterError("to", f"the range must have two different ends, got {start} "
                                   f"and {stop}")
    options = options or ArclengthOptions()
    n = len(field.state_names)
    scaling = Scaling(origin=np.array([float(start)]), scale=np.array([float(stop - start)]))
    system = EquilibriumSystem(field, scaling)
    if x0 is not None:
        guess = np.asarray(x0, dtype=float)
    elif isinstance(field, StartingPoint) and field.start_state is not None:
        guess = np.asarray(field.start_state, dtype=float)      # a braking operating point
    else:
        guess = np.zeros(n)
    first = _equilibrium_at(system, guess, options)
    direction = np.zeros(n + 1)
    direction[-1] = 1.0
    box = Box(index=(n,), lower=(0.0,), upper=(1.0,))
    path = follow(system.residual, system.jacobian, first, direction, box, options)
    eigenvalues = [np.linalg.eigvals(matrix[:, :n]).astype(complex) for matrix in path.jacobians]
    points = tuple(_point(field, scaling, z, values) for z, values
                   in zip(path.points, eigenvalues, strict=True))
    bifurcations, notes = _bifurcations(field, scaling, path, eigenvalues, options)
    branch = Branch(kind="equilibrium", parameter_names=tuple(field.parameter_names),
                    points=points, end=path.end)
    return ContinuationResult(branches=(branch,), bifurcations=tuple(bifurcations),
                              state_names=tuple(field.state_names), notes=tuple(notes))


def stable(eigenvalues: ComplexArray) -> bool:
    """Whether every eigenvalue has a negative real part."""
    return bool(np.all(np.real(eigenvalues) < 0.0))


def _equilibrium_at(system: EquilibriumSystem, guess: FloatArray, options: ArclengthOptions
                    ) -> FloatArray:
    """The equilibrium at ``mu = 0`` by Newton from ``guess``, as ``z``."""
    n = len(guess)

    def residual(x: FloatArray) -> FloatArray:
        return system.residual(np.append(x, 0.0))

    def jacobian(x: FloatArray) -> FloatArray:
        return system.jacobian(np.append(x, 0.0))[:, :n]

    x, converged, _, _ = newton(residual, jacobian, guess, options)
    if not converged:
        raise ParameterError("from", "no equilibrium found at the start of the range by "
                                     "Newton from the given state")
    return np.append(x, 0.0)


def _point(field: VectorField, scaling: Scaling, z: FloatArray, values: ComplexArray
           ) -> BranchPoint:
    x = np.array(z[:-1])
    return BranchPoint(parameter=float(scaling.parameters(z[-1:])[0]), state=x,
                       amplitude={name: float(abs(v)) for name, v
                                  in zip(field.state_names, x, strict=True)},
                       period=None, stable=stable(values),
                       multipliers_or_eigenvalues=np.sort_complex(values))


def _bifurcations(field: VectorField, scaling: Scaling, path: Path,
                  eigenvalues: list[ComplexArray], options: ArclengthOptions
                  ) -> tuple[list[Bifurcation], list[str]]:
    found: list[Bifurcation] = []
    notes: list[str] = []
    for i in range(len(path.points) - 1):
        a, b = path.points[i], path.points[i + 1]
        for fraction, value_a, value_b in _complex_crossings(eigenvalues[i], eigenvalues[i + 1]):
            located = _hopf_in_step(field, scaling, (a, b), (value_a, value_b), fraction,
                                    options)
            if located is None:
                notes.append(f"a Hopf point between {_lam(scaling, a)} and {_lam(scaling, b)} "
                             "was detected but not located")
                continue
            x, omega, mu = located
            found.append(Bifurcation("hopf", float(scaling.parameters(mu)[0]), 0,
                                     frequency_hz=omega / (2 * np.pi), state=x))
        if path.tangents[i][-1] * path.tangents[i + 1][-1] < 0:
            folded = locate_fold(field, scaling, path, i, eigenvalues, options)
            # the turning point lies beyond both points in the parameter: it must lie
            # within the step's length of them
            reach = np.linalg.norm(b - a) + _SLACK
            if folded is None or min(np.linalg.norm(np.append(*folded) - a),
                                     np.linalg.norm(np.append(*folded) - b)) > reach:
                notes.append(f"a fold between {_lam(scaling, a)} and {_lam(scaling, b)} was "
                             "detected but not located")
                continue
            x, mu = folded
            found.append(Bifurcation("fold", float(scaling.parameters(mu)[0]), 0, state=x))
    return found, notes


def _hopf_in_step(field: VectorField, scaling: Scaling, step: tuple[FloatArray, FloatArray],
                  pair: tuple[complex, complex], fraction: float, options: ArclengthOptions
                  ) -> tuple[FloatArray, float, FloatArray] | None:
    """The Hopf point where the eigenvalue ``pair[0]`` at ``step[0]`` crosses the imaginary
    axis as ``pair[1]`` at ``step[1]`` (at ``fraction`` of the step by linear interpolation),
    located within the step, or ``None``.

    Newton on the augmented system starts from the step's interpolated point.  Where its
    real part turns within the step (the pair crosses back soon after, a narrow band of
    instability: Somieski's gear on the Schlippe tire at 6.635 and 7.447 m/s, a step of
    1.2 m/s), that guess can lie nearer the next crossing, outside the step, and Newton
    converges there.  Then the step is bisected: the equilibrium at its middle parameter by
    Newton from the chord, the half where the pair's real part changes sign kept, and
    Newton started again from that half's interpolation, at most :data:`BISECTIONS` times."""
    a, b = step
    value_a, value_b = pair
    for _ in range(BISECTIONS + 1):
        low, high = sorted((a[-1], b[-1]))
        guess = a + fraction * (b - a)
        omega = abs((1 - fraction) * value_a.imag + fraction * value_b.imag)
        located = locate_hopf(field, scaling, guess[:-1], guess[-1:], omega, (0,), options)
        if located is not None and low - _SLACK <= located[2][0] <= high + _SLACK:
            return located
        middle = _equilibrium_near(field, scaling, 0.5 * (a + b), options)
        if middle is None:
            return None
        lam = scaling.parameters(middle[-1:])
        values = np.linalg.eigvals(field.jacobian(middle[:-1, None], lam[:, None])[:, :, 0])
        value_m = _paired(np.array([value_a, value_b]), values.astype(complex))
        if value_m is None:
            return None
        if (value_m.real < 0.0) != (value_a.real < 0.0):
            b, value_b = middle, value_m
        else:
            a, value_a = middle, value_m
        fraction = float(value_a.real / (value_a.real - value_b.real))
    return None


def _equilibrium_near(field: VectorField, scaling: Scaling, z: FloatArray,
                      options: ArclengthOptions) -> FloatArray | None:
    """The equilibrium at ``z``'s parameter by Newton from ``z``'s state (``None``: none)."""
    system = EquilibriumSystem(field, scaling)
    n = len(z) - 1
    mu = z[-1]

    def residual(x: FloatArray) -> FloatArray:
        return system.residual(np.append(x, mu))

    def jacobian(x: FloatArray) -> FloatArray:
        return system.jacobian(np.append(x, mu))[:, :n]

    x, converged, _, _ = newton(residual, jacobian, z[:-1], options)
    return np.append(x, mu) if converged else None


def _paired(pair: ComplexArray, values: ComplexArray) -> complex | None:
    """The eigenvalue of ``values`` that continues the pair between its two ends (the
    one nearest the pair's mean, in the upper half-plane), or ``None``."""
    upper = values[values.imag > 0.0]
    if upper.size == 0:
        return None
    return complex(upper[np.argmin(np.abs(upper - np.mean(pair)))])


def _lam(scaling: Scaling, z: FloatArray) -> str:
    return f"{float(scaling.parameters(z[-1:])[0]):.6g}"


def _complex_crossings(before: ComplexArray, after: ComplexArray
                       ) -> list[tuple[float, complex, complex]]:
    """Upper-half-plane eigenvalues whose real part changes sign between two points,
    paired by the least total movement: ``(fraction where Re = 0, before, after)``."""
    rows, columns = linear_sum_assignment(np.abs(before[:, None] - after[None, :]))
    out = []
    for r, c in zip(rows, columns, strict=True):
        one, two = before[r], after[c]
        if one.imag <= 0.0 or two.imag <= 0.0:
            continue
        if (one.real < 0.0) == (two.real < 0.0):
            continue
        out.append((float(one.real / (one.real - two.real)), complex(one), complex(two)))
    return out


def critical_vector(matrix: FloatArray, target: complex) -> tuple[complex, np.ndarray]:
    """The eigenvalue of ``matrix`` nearest ``target`` and its unit eigenvector."""
    values, vectors = np.linalg.eig(matrix)
    index = int(np.argmin(np.abs(values - target)))
    vector = vectors[:, index]
    return complex(values[index]), vector / np.linalg.norm(vector)


def locate_hopf(field: VectorField, scaling: Scaling, x: FloatArray, mu: FloatArray,
                omega: float, free: tuple[int, ...], options: ArclengthOptions
                ) -> tuple[FloatArray, float, FloatArray] | None:
    """Newton on the Hopf system from a guess ``(x, mu, omega)`` with the parameters
    ``free`` (one) free: the located ``(x, omega, mu)`` (all parameters, scaled), or
    ``None`` where Newton fails or ``omega`` falls to zero."""
    lam = scaling.parameters(mu)
    jac = field.jacobian(x[:, None], lam[:, None])[:, :, 0]
    value, vector = critical_vector(jac, 1j * omega)
    system = HopfSystem(field, scaling, vector, free, np.array(mu, dtype=float),
                        frequency_scale=abs(value.imag))
    z0 = system.start(x, vector, abs(value.imag), lam)
    z, converged, _, _ = newton(system.residual, system.jacobian, z0, options)
    if not converged or z[system.size - 1] <= 0.0:
        return None
    state, _, _, frequency, _ = system.split(z)
    scaled = np.array(mu, dtype=float)
    scaled[list(free)] = z[system.size:]
    return state, frequency, scaled


def locate_fold(field: VectorField, scaling: Scaling, path: Path, index: int,
                eigenvalues: list[ComplexArray], options: ArclengthOptions
                ) -> tuple[FloatArray, FloatArray] | None:
    """Newton on the fold system from the point of ``index, index + 1`` nearer the
    turn: the located ``(x, mu)``, or ``None``."""
    nearer = index if abs(path.tangents[index][-1]) < abs(path.tangents[index + 1][-1]) \
        else index + 1
    z = path.points[nearer]
    n = len(z) - 1
    jac = path.jacobians[nearer][:, :n]
    values, vectors = np.linalg.eig(jac)
    smallest = int(np.argmin(np.abs(values)))
    vector = np.real(vectors[:, smallest])
    vector = vector / np.linalg.norm(vector)
    system = FoldSystem(field, scaling, vector, (0,), z[-1:].copy())
    located, converged, _, _ = newton(system.residual, system.jacobian,
                                      system.start(z[:n], vector, scaling.parameters(z[-1:])),
                                      options)
    if not converged:
        return None
    return located[:n], located[2 * n:]
