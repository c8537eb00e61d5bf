"""Exact roots of a gear whose tire is only approximated by its state space.

A delay tire (``schlippe`` with ``delay = "exact"``) or the exact string has
an infinite-dimensional characteristic equation, ``det K(s) = 0`` with
``K(s)`` of :func:`lgdyn.system.transfer.characteristic_matrix`.  Its roots
are found by Newton's method, started from the eigenvalues of the tire's
realisation: the step is ``-1 / tr(K(s)^-1 K'(s))`` (Jacobi's formula), with
``K'`` by a central difference of step ``1e-6 |s|`` (its error only slows the
last iteration; the root itself solves the exact equation).  A root is
accepted when the correction falls below ``tolerance |s|`` and ``K(s)`` is
singular to a relative 1e-9 (:func:`residual`); that last correction is
reported as its error, which bounds the distance to the exact
root once Newton converges quadratically.  Starting values whose iteration
wanders off (the realisation's far, unresolved memory roots) are dropped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgdyn.analysis.spectrum import spectrum
from lgdyn.core.errors import ParameterError
from lgdyn.core.types import ComplexArray, FloatArray
from lgdyn.system import GearModel
from lgdyn.system.transfer import model_transfer

#: Newton iterations at most.
ITERATIONS = 60
#: A converged root must lie within this relative distance of its starting value.
CAPTURE = 0.25
#: And make ``K(s)`` singular to this relative size (see :func:`residual`).
RESIDUAL = 1e-9


@dataclass(frozen=True)
class ExactRoots:
    """Refined roots of the exact characteristic equation.

    Attributes
    ----------
    roots
        Roots [1/s], in the order of the starting values that found them.
    errors
        Last relative Newton correction of each root [-].
    sources
        Index of the starting value of each root.
    dropped
        Number of starting values that found no new root.
    """

    roots: ComplexArray
    errors: FloatArray
    sources: np.ndarray
    dropped: int


class _Characteristic:
    """``K(s)`` of one model at one speed, its structure assembled once.

    The same matrix as :func:`lgdyn.system.transfer.characteristic_matrix`
    (tested), which rebuilds the structure matrices at every call; a Newton
    iteration or a contour evaluates ``K`` hundreds of times.
    """

    def __init__(self, model: GearModel, speed: float) -> None:
        sm = model.structure_matrices()
        if np.ndim(sm.mass) != 2:
            raise ParameterError("parameters", "the exact characteristic matrix takes one "
                                               "model, not a batch")
        self.model, self.speed = model, speed
        self.mass, self.damping, self.stiffness = (np.asarray(m, float) for m in
                                                   (sm.mass, sm.damping, sm.stiffness))
        self.loads = np.stack([np.asarray(sm.contact, float), np.asarray(sm.yaw, float)],
                              axis=-1)

    def __call__(self, s: ComplexArray) -> ComplexArray:
        s = np.asarray(s, dtype=complex)[..., None, None]
        transfer = model_transfer(self.model, self.speed, s[..., 0, 0])
        out: ComplexArray = (self.mass * s**2 + self.damping * s + self.stiffness
                             - self.loads @ transfer @ self.loads.T)
        return out


def _step(model: GearModel | _Characteristic, speed: float, s: ComplexArray) -> ComplexArray:
    """Newton corrections ``1 / tr(K^-1 K')`` at ``s``."""
    k_of = model if isinstance(model, _Characteristic) else _Characteristic(model, speed)
    delta = 1e-6 * np.maximum(np.abs(s), 1e-3)
    with np.errstate(all="ignore"):  # far left, e^(-z) overflows: the step is NaN, dropped
        k, ahead, behind = k_of(np.stack([s, s + delta, s - delta]))
        slope = (ahead - behind) / (2.0 * delta)[..., None, None]
        trace = np.trace(np.linalg.solve(k, slope), axis1=-2, axis2=-1)
        return np.where(np.isfinite(trace), 1.0 / trace, np.nan)


def _single_step(model: GearModel | _Characteristic, speed: float, s: complex) -> complex:
    """The Newton correction at one ``s``; 0 where ``K(s)`` is exactly singular (a root)."""
    try:
        return complex(_step(model, speed, np.array([s]))[0])
    except np.linalg.LinAlgError:
        return 0j


#: Kantorovich: Newton converges from a start where ``h = 2 |delta_2| / |delta_1| <= 1/2``.
CONTRACTION = 0.25


def newton_radius(model: GearModel, speed: float, s: ComplexArray) -> FloatArray:
    """Error estimate of approximate roots ``s`` [1/s]: how far the exact root can lie.

    Two Newton corrections ``delta_1``, ``delta_2`` on the exact characteristic
    function ``f = det K`` from each point.  Kantorovich's theorem: with
    ``h = M |delta_1| / |f'|`` (``M`` bounding ``|f''|`` nearby) at most 1/2, a
    root of ``f`` lies within ``2 |delta_1|`` of the start and Newton converges
    to it.  One step gives ``|delta_2| ~ h |delta_1| / 2``, so ``h`` is estimated
    by ``2 |delta_2| / |delta_1|``: where it is at most 1/2
    (``|delta_2| <= |delta_1| / 4``) the radius is ``2 |delta_1|``, elsewhere
    NaN (no estimate: the point is not near a root by this test).  A floor of
    ``1e-12 max(|s|, 1)``, the refined roots' own accuracy, is added.
    """
    s = np.asarray(s, dtype=complex)
    first = _corrections(model, speed, s)
    second = _corrections(model, speed, s - first)
    size1, size2 = np.abs(first), np.abs(second)
    contracts = np.isfinite(size1) & np.isfinite(size2) & (size2 <= CONTRACTION * size1)
    floor = 1e-12 * np.maximum(np.abs(s), 1.0)  # the exact roots' own accuracy
    return np.asarray(np.where(contracts, 2.0 * size1 + floor, np.nan))


def _corrections(model: GearModel, speed: float, s: ComplexArray) -> ComplexArray:
    """Newton corrections at each of ``s``, 0 where ``K(s)`` is exactly singular."""
    k_of = _Characteristic(model, speed)
    out = np.empty(s.shape, dtype=complex)
    for index, point in np.ndenumerate(s):
        out[index] = _single_step(k_of, speed, complex(point))
    return out


def residual(model: GearModel, speed: float, s: ComplexArray) -> FloatArray:
    """Smallest singular value of ``K(s)`` over the size of its terms [-]: 0 at a root."""
    s = np.asarray(s, dtype=complex)
    k_of = _Characteristic(model, speed)
    k = k_of(s)
    mass, damping, stiffness = k_of.mass, k_of.damping, k_of.stiffness
    magnitude = (np.linalg.norm(mass, 2) * np.abs(s) ** 2
                 + np.linalg.norm(damping, 2) * np.abs(s) + np.linalg.norm(stiffness, 2)
                 + np.linalg.norm(k - (mass * s[..., None, None] ** 2
                                       + damping * s[..., None, None] + stiffness),
                                  2, axis=(-2, -1)))
    return np.asarray(np.linalg.svd(k, compute_uv=False)[..., -1] / magnitude)


def refine_roots(model: GearModel, speed: float, guesses: ComplexArray,
                 tolerance: float = 1e-12) -> ExactRoots:
    """Newton from each of ``guesses`` [1/s] to a root of the exact equation at ``speed``.

    Raises
    ------
    ParameterError
        When no starting value converges.
    """
    if not (np.isfinite(speed) and speed > 0):
        raise ParameterError("speed", "must be > 0 m/s")
    k_of = _Characteristic(model, speed)
    start = np.asarray(guesses, dtype=complex).ravel()
    s = start.copy()
    error = np.full(s.shape, np.inf)
    active = np.ones(s.shape, dtype=bool)
    for _ in range(ITERATIONS):
        if not active.any():
            break
        try:
            step = _step(k_of, speed, s[active])
        except np.linalg.LinAlgError:  # K exactly singular at one s (a root): the others
            step = np.array([_single_step(k_of, speed, x) for x in s[active]])  # still move
        s[active] = s[active] - step
        size = np.abs(step) / np.maximum(np.abs(s[active]), 1e-3)
        error[active] = size
        done = np.zeros(s.shape, dtype=bool)
        done[active] = size < tolerance
        lost = np.zeros(s.shape, dtype=bool)
        lost[active] = ~np.isfinite(size)
        active &= ~done & ~lost
    real = np.abs(s.imag) <= 1e-12 * np.abs(s)
    s = np.where(real, s.real + 0j, s)
    good = (error < tolerance) & (np.abs(s - start) <= CAPTURE * np.maximum(np.abs(start), 1.0))
    if good.any():
        good[good] = residual(model, speed, s[good]) < RESIDUAL
    roots: list[complex] = []
    errors: list[float] = []
    sources: list[int] = []
    for i in np.argsort(np.where(good, np.abs(s - start), np.inf)):
        if not good[i]:
            continue
        if any(abs(s[i] - r) <= 1e-8 * max(abs(r), 1e-3) for r in roots):
            continue
        roots.append(complex(s[i]))
        errors.append(float(error[i]))
        sources.append(int(i))
    if not roots:
        raise ParameterError("speed", "Newton found no root of the exact characteristic "
                                      "equation from the realisation's roots at this speed; "
                                      "raise the tire's pade_order")
    order = np.argsort(sources)
    return ExactRoots(roots=np.array(roots)[order], errors=np.array(errors)[order],
                      sources=np.array(sources)[order], dropped=start.size - len(roots))


def exact_spectrum(model: GearModel, speeds: FloatArray) -> ComplexArray:
    """Exact roots at each of ``speeds`` [m/s], ``(speeds, N)``.

    Each row starts from the realisation's eigenvalues; where fewer exact roots
    are found than the realisation has, the row is padded with its most
    damped root, which leaves the count of unstable roots and the largest real
    parts unchanged.
    """
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    seeds = spectrum(model.linearise(speeds))
    out = np.empty(seeds.shape, dtype=complex)
    for i, speed in enumerate(speeds):
        roots = refine_roots(model, float(speed), seeds[i]).roots
        out[i, : roots.size] = roots
        out[i, roots.size :] = roots[np.argmin(roots.real)]
    return out


#: Largest phase step [rad] between neighbouring contour points after refinement.
PHASE_STEP = 1.0
#: Contour points at most.
CONTOUR_POINTS = 400_000


def growing_root_count(model: GearModel, speed: float, radius: float,
                       shift: float = 0.0) -> int:
    """Number of roots of ``det K(s)`` with ``Re s > shift`` and ``|s - shift| < radius``.

    The argument principle on the half-disc right of ``Re s = shift``: the
    winding number of ``det K`` along its boundary, sampled until no two
    neighbouring points differ in phase by more than 1 rad.  ``K`` has no
    poles there for a tire whose own realisation is stable (its poles, and
    the ``s + V/L`` of the leading point, lie left of the axis), so the
    winding number counts zeros.

    Raises
    ------
    ParameterError
        When the contour passes through a root (the count is undefined) or
        does not resolve within :data:`CONTOUR_POINTS` points.
    """
    theta = np.linspace(-0.5 * np.pi, 0.5 * np.pi, 801)
    arc = shift + radius * np.exp(1j * theta)
    line = shift + 1j * radius * np.linspace(1.0, -1.0, 4001)[1:]
    points = np.concatenate([arc, line])

    k_of = _Characteristic(model, speed)

    def phase(s: ComplexArray) -> FloatArray:
        sign, _ = np.linalg.slogdet(k_of(s))
        if np.any(sign == 0):
            raise ParameterError("speed", "a root lies on the counting contour; move it")
        return np.asarray(np.angle(sign))

    values = phase(points)
    for _ in range(40):
        steps = np.angle(np.exp(1j * np.diff(values)))
        coarse = np.abs(steps) > PHASE_STEP
        if not coarse.any():
            return round(float(np.sum(steps)) / (2.0 * np.pi))
        if points.size + int(coarse.sum()) > CONTOUR_POINTS:
            break
        where = np.nonzero(coarse)[0]
        middle = 0.5 * (points[where] + points[where + 1])
        points = np.insert(points, where + 1, middle)
        values = np.insert(values, where + 1, phase(middle))
    raise ParameterError("speed", "the root count did not resolve: a root lies too near "
                                  "the imaginary axis at this speed")
