"""The collocation mesh of a periodic orbit, and its adaptation as in AUTO.

A periodic orbit of period ``T`` is written on the scaled time ``t in [0, 1]``
(Doedel, Keller & Kernevez 1991; Kuznetsov, *Elements of Applied Bifurcation
Theory*, 3rd ed., sec. 10.3).  The mesh ``0 = t_0 < t_1 < ... < t_NTST = 1``
cuts it into ``NTST`` intervals; on each, the orbit is the polynomial of degree
``NCOL`` through ``NCOL + 1`` equally spaced nodes (the end nodes shared with the
neighbours: continuity).  The orbit is stored as its node values, ``(n, N)`` with
``N = NTST NCOL + 1`` nodes.

Adaptation (Russell & Christiansen, SIAM J. Numer. Anal. 15, 1978; AUTO's
``IAD``): the error of collocation on an interval of width ``h`` is of order
``h^(NCOL+1) |x^(NCOL+1)|`` in the interior.  The ``NCOL``-th derivative of each
interval's polynomial is a constant; the jumps of it between neighbouring
intervals, divided by their mean width, estimate ``x^(NCOL+1)``.  The new mesh
equidistributes ``|x^(NCOL+1)|^(1/(NCOL+1))``: each new interval holds the same
share of its integral, so that every interval carries about the same error.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache, cached_property
from math import factorial

import numpy as np

from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray

#: A density floor, as a fraction of the mean density: keeps intervals finite where the
#: orbit's high derivative vanishes (a straight stretch), as AUTO's equidistribution does.
DENSITY_FLOOR = 0.05


@dataclass(frozen=True)
class Mesh:
    """Mesh points on the scaled period ``[0, 1]`` and the polynomial degree per interval."""

    points: FloatArray
    ncol: int

    def __post_init__(self) -> None:
        p = np.asarray(self.points, dtype=float)
        if p.ndim != 1 or p.size < 3 or p[0] != 0.0 or p[-1] != 1.0 or np.any(np.diff(p) <= 0):
            raise ParameterError("mesh", "needs at least 2 increasing intervals from 0 to 1")
        if not 1 <= self.ncol <= 7:
            raise ParameterError("ncol", f"must be 1 to 7 (got {self.ncol})")

    @classmethod
    def uniform(cls, ntst: int, ncol: int = 4) -> Mesh:
        """``ntst`` equal intervals."""
        if ntst < 2:
            raise ParameterError("ntst", f"must be at least 2 (got {ntst})")
        return cls(np.linspace(0.0, 1.0, ntst + 1), ncol)

    @property
    def ntst(self) -> int:
        """Number of intervals."""
        return int(self.points.size - 1)

    @cached_property
    def widths(self) -> FloatArray:
        """Interval widths ``h_j`` (scaled time), ``(ntst,)`` (computed once, read-only)."""
        return _read_only(np.diff(self.points))

    @property
    def node_count(self) -> int:
        """``N = ntst ncol + 1`` nodes, the first and last both at the orbit's start."""
        return self.ntst * self.ncol + 1

    @property
    def node_times(self) -> FloatArray:
        """Scaled times of the nodes, ``(N,)``."""
        local = np.arange(self.ncol) / self.ncol
        inner = self.points[:-1, None] + self.widths[:, None] * local[None, :]
        return np.append(inner.ravel(), 1.0)

    @cached_property
    def interval_nodes(self) -> np.ndarray:
        """Node index of each interval's ``ncol + 1`` nodes, ``(ntst, ncol + 1)`` (computed
        once, read-only)."""
        return _read_only(np.arange(self.ntst)[:, None] * self.ncol
                          + np.arange(self.ncol + 1)[None, :])


def _read_only(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


@cache
def lagrange_on_nodes(ncol: int) -> tuple[FloatArray, FloatArray]:
    """The equally spaced local nodes ``k/ncol`` and the weights of the ``ncol``-th
    derivative of their Lagrange polynomials, ``l_k^(ncol) = ncol!/prod_(m!=k)(s_k-s_m)``."""
    s = np.arange(ncol + 1) / ncol
    weights = np.array([factorial(ncol) / np.prod([s[k] - s[m] for m in range(ncol + 1) if m != k])
                        for k in range(ncol + 1)])
    return s, weights


def lagrange_matrices(ncol: int, local_times: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Values and first derivatives of the ``ncol + 1`` local Lagrange polynomials at
    ``local_times`` in ``[0, 1]``: two ``(len(local_times), ncol + 1)`` matrices."""
    s, _ = lagrange_on_nodes(ncol)
    z = np.asarray(local_times, dtype=float)
    values = np.ones((z.size, ncol + 1))
    slopes = np.zeros((z.size, ncol + 1))
    for k in range(ncol + 1):
        others = [m for m in range(ncol + 1) if m != k]
        denominator = np.prod([s[k] - s[m] for m in others])
        for m in others:
            values[:, k] *= (z - s[m])
        for skip in others:
            term = np.ones(z.size)
            for m in others:
                if m != skip:
                    term *= (z - s[m])
            slopes[:, k] += term
        values[:, k] /= denominator
        slopes[:, k] /= denominator
    return values, slopes


def evaluate(mesh: Mesh, nodes: FloatArray, times: FloatArray) -> FloatArray:
    """The piecewise polynomial through ``nodes`` ``(n, N)`` at scaled ``times``, ``(n, len)``."""
    t = np.mod(np.asarray(times, dtype=float), 1.0)
    t[np.isclose(np.asarray(times, dtype=float), 1.0)] = 1.0
    interval = np.clip(np.searchsorted(mesh.points, t, side="right") - 1, 0, mesh.ntst - 1)
    local = (t - mesh.points[interval]) / mesh.widths[interval]
    values, _ = lagrange_matrices(mesh.ncol, local)                  # (len, ncol + 1)
    grouped = nodes[:, mesh.interval_nodes[interval]]                # (n, len, ncol + 1)
    return np.einsum("npk,pk->np", grouped, values)


def highest_derivative(mesh: Mesh, nodes: FloatArray) -> FloatArray:
    """The constant ``ncol``-th derivative (in scaled time) of each interval's polynomial,
    ``(n, ntst)``."""
    _, weights = lagrange_on_nodes(mesh.ncol)
    grouped = nodes[:, mesh.interval_nodes]            # (n, ntst, ncol + 1)
    return grouped @ weights / mesh.widths[None, :] ** mesh.ncol


def error_density(mesh: Mesh, nodes: FloatArray) -> FloatArray:
    """``|x^(ncol+1)|^(1/(ncol+1))`` on each interval (max over components), ``(ntst,)``.

    The ``(ncol+1)``-th derivative at mesh point ``t_j`` is the jump of the
    ``ncol``-th derivative there over half the two widths around it (periodic
    wrap at ``t = 0 = 1``); an interval takes the mean of its two end values.
    """
    d = highest_derivative(mesh, nodes)
    h = mesh.widths
    jump = d - np.roll(d, 1, axis=1)                     # at the start of each interval
    mean_width = 0.5 * (h + np.roll(h, 1))
    at_points = np.max(np.abs(jump), axis=0) / mean_width
    on_intervals = 0.5 * (at_points + np.roll(at_points, -1))
    return on_intervals ** (1.0 / (mesh.ncol + 1))


def error_estimate(mesh: Mesh, nodes: FloatArray) -> float:
    """Estimated largest error of the node values, ``max_j h_j^(ncol+1) |x^(ncol+1)|_j``
    (scaled time; the order of collocation in an interval's interior, Russell &
    Christiansen 1978), in the units of the states."""
    density = error_density(mesh, nodes)
    return float(np.max((mesh.widths * density) ** (mesh.ncol + 1)))


def equidistributed(mesh: Mesh, nodes: FloatArray, ntst: int | None = None) -> Mesh:
    """A new mesh of ``ntst`` intervals (default: as many) equidistributing the error density."""
    count = mesh.ntst if ntst is None else ntst
    density = error_density(mesh, nodes)
    mean = float(np.sum(density * mesh.widths))
    if not np.isfinite(mean) or mean <= 0.0:
        return Mesh.uniform(count, mesh.ncol)
    density = density + DENSITY_FLOOR * mean
    cumulative = np.concatenate([[0.0], np.cumsum(density * mesh.widths)])
    targets = np.linspace(0.0, cumulative[-1], count + 1)
    points = np.interp(targets, cumulative, mesh.points)
    points[0], points[-1] = 0.0, 1.0
    return Mesh(points, mesh.ncol)


def remeshed(mesh: Mesh, nodes: FloatArray, new_mesh: Mesh) -> FloatArray:
    """The orbit ``nodes`` on ``mesh`` interpolated onto ``new_mesh``'s nodes."""
    return evaluate(mesh, nodes, new_mesh.node_times)
