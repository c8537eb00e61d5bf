"""Orthogonal collocation of periodic orbits, as in AUTO.

A periodic orbit of ``x' = f(x; lam)`` with period ``T`` solves, on the scaled
time ``t in [0, 1]`` (Doedel, Keller & Kernevez, Int. J. Bif. Chaos 1, 1991;
Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., sec. 10.3):

    x'(t) = T f(x(t); lam),                   (collocation at Gauss points)
    x(1) = x(0),                              (periodicity)
    int_0^1 <x(t), x_ref'(t)> dt = 0,         (integral phase condition)
    int_0^1 <x - x_p, x_t> dt + (T - T_p) T_t + (lam - lam_p) lam_t = ds
                                              (pseudo-arclength condition)

with ``x`` piecewise polynomial on the mesh (:mod:`.mesh`: ``NCOL + 1`` nodes per
interval, continuity by shared end nodes) and collocated at the ``NCOL``
Gauss-Legendre points of each interval.  The phase condition (against the
previous orbit ``x_ref``) picks, of all time shifts of the orbit, the one
closest to the previous one; the arclength condition (previous point ``p``,
tangent ``t``) fixes the step along the branch.  Unknowns: the node values,
``T`` and the active parameter.

The Newton matrix is exact: the field's value and both Jacobians at every
collocation point of an orbit come from one vectorised evaluation
(:func:`~lgdyn.analysis.continuation.field.linearised`: for a lgdyn model, one
walk over the block diagram with all complex-step directions side by side).
Its ``NCOL n`` by ``(NCOL+1) n`` interval blocks are condensed as in AUTO: each
interval's interior and end nodes are eliminated by one batched LU of its square
block, leaving ``n (NTST + 1) + 2`` equations in the mesh points, the period and
the parameter, solved densely (:meth:`Collocation.solve`); the same condensed
blocks give the Floquet multipliers (:mod:`.floquet`).  Where an interval's block
is singular the whole matrix is assembled as a ``scipy.sparse`` matrix and
factorised by ``splu`` instead.  At mesh points the collocation solution
converges as ``h^(2 NCOL)`` (superconvergence; de Boor & Swartz 1973).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from functools import cache

import numpy as np
import scipy.linalg as scipy_linalg
import scipy.sparse as sparse
import scipy.sparse.linalg as sparse_linalg

from lgdyn.analysis.continuation.field import VectorField, linearised
from lgdyn.analysis.continuation.mesh import Mesh, lagrange_matrices
from lgdyn.core.types import FloatArray


@cache
def gauss_legendre(ncol: int) -> tuple[FloatArray, FloatArray]:
    """Gauss-Legendre points and weights on ``[0, 1]``."""
    z, w = np.polynomial.legendre.leggauss(ncol)
    return 0.5 * (z + 1.0), 0.5 * w


@cache
def collocation_matrices(ncol: int) -> tuple[FloatArray, FloatArray]:
    """Values and slopes of the local Lagrange polynomials at the Gauss points,
    ``(ncol, ncol + 1)`` each."""
    z, _ = gauss_legendre(ncol)
    return lagrange_matrices(ncol, z)


#: Points per interval at which amplitudes are read (6 per node spacing of NCOL = 4: the
#: maximum of a smooth polynomial between them is missed by O((h/24)^2 x''), 1e-5 relative
#: on 40 intervals of a sine).
DENSE_POINTS = 24


@cache
def dense_matrix(ncol: int) -> tuple[FloatArray, FloatArray]:
    """The local Lagrange polynomials at ``DENSE_POINTS`` evenly spaced local times."""
    return lagrange_matrices(ncol, np.arange(DENSE_POINTS) / DENSE_POINTS)


@dataclass(frozen=True)
class Orbit:
    """A point of a cycle branch: node values ``(n, N)``, period [s], parameters ``(k,)``."""

    mesh: Mesh
    nodes: FloatArray
    period: float
    parameters: FloatArray

    def pack(self, active: int) -> FloatArray:
        """The unknown vector: nodes node by node, then ``T``, then the active parameter."""
        return np.concatenate([self.nodes.T.ravel(), [self.period, self.parameters[active]]])

    def unpacked(self, u: FloatArray, active: int) -> Orbit:
        """The orbit of unknown vector ``u`` (the other parameters held)."""
        n = self.nodes.shape[0]
        parameters = self.parameters.copy()
        parameters[active] = u[-1]
        return Orbit(self.mesh, u[:-2].reshape(-1, n).T.copy(), float(u[-2]), parameters)

    def dense(self) -> FloatArray:
        """The collocation polynomials at ``DENSE_POINTS`` evenly spaced local times per
        interval (the nodes among them), ``(n, ntst DENSE_POINTS)``."""
        values, _ = dense_matrix(self.mesh.ncol)
        grouped = self.nodes[:, self.mesh.interval_nodes]
        return np.einsum("pk,njk->njp", values, grouped).reshape(self.nodes.shape[0], -1)

    @property
    def amplitude(self) -> FloatArray:
        """Largest ``|x_i|`` over the cycle, per state (the contract's amplitude), read
        from the collocation polynomials, not only at the nodes."""
        return np.max(np.abs(self.dense()), axis=1)

    @property
    def peak_to_peak(self) -> FloatArray:
        """``max x_i - min x_i`` over the cycle, per state."""
        return np.ptp(self.dense(), axis=1)


@dataclass(frozen=True)
class Direction:
    """A tangent of the branch: node part ``(n, N)``, period and parameter parts."""

    nodes: FloatArray
    period: float
    parameter: float


@dataclass(frozen=True)
class Weights:
    """Weights of the period and parameter in the arclength norm (AUTO's ``THU``/``THL``)."""

    period: float = 1.0
    parameter: float = 1.0


@dataclass(frozen=True)
class Linearisation:
    """The collocation equations of one orbit and their exact derivatives.

    ``f`` ``(n, ntst, ncol)`` is the field at the collocation points; ``blocks``
    ``(ntst, ncol n, (ncol+1) n)`` the derivatives of each interval's rows (point by
    point, component fastest) in its nodes (node by node); ``period_column`` and
    ``parameter_column`` ``(ntst, ncol n)`` those in ``T`` and the active parameter.
    """

    f: FloatArray
    blocks: FloatArray
    period_column: FloatArray
    parameter_column: FloatArray


@dataclass(frozen=True)
class Borders:
    """The two dense rows of the Newton matrix: the phase condition's gradient over the
    nodes ``(n, N)`` (no ``T`` or parameter part) and the arclength condition's, with its
    ``T`` and parameter entries.  They depend on the reference orbit and the tangent only,
    so one Newton correction builds them once."""

    phase: FloatArray
    arclength: FloatArray
    period: float
    parameter: float


@dataclass(frozen=True)
class _Condensed:
    """Each interval's interior and end nodes eliminated (AUTO's condensation of
    parameters): ``y_j = c_j - P_j z_j - Q_j w`` from ``R_j y_j = r_j - S_j z_j - G_j w``,
    with ``z_j`` the interval's start node, ``w = (dT, dlam)`` and ``R_j`` the square block
    of the interior and end nodes (the collocated initial-value problem on one interval:
    nonsingular for the A-stable Gauss collocation unless ``h_j T A`` is strongly
    unstable).  ``transfer`` is ``P_j`` ``(ntst, ncol n, n)``, ``border`` ``Q_j``
    ``(ntst, ncol n, 2)`` and ``particular`` ``c_j`` ``(ntst, ncol n)`` for the right-hand
    side it was built with."""

    transfer: FloatArray
    border: FloatArray
    particular: FloatArray


@dataclass(frozen=True)
class _ReducedLayout:
    """The condensed system in the mesh points ``z_0 .. z_ntst`` and ``w = (dT, dlam)``:
    the constant entries (the continuity identities and the periodicity) and the flat
    indices of the transfer blocks and the border columns."""

    template: FloatArray
    transfer_index: np.ndarray
    border_index: np.ndarray

    @classmethod
    def of(cls, ntst: int, n: int) -> _ReducedLayout:
        size = n * (ntst + 1) + 2
        template = np.zeros((size, size))
        rows = np.arange(ntst)[:, None] * n + np.arange(n)[None, :]      # (ntst, n)
        template[rows.ravel(), rows.ravel() + n] = 1.0                   # z_(j+1)
        periodic = ntst * n + np.arange(n)
        template[periodic, ntst * n + np.arange(n)] = 1.0
        template[periodic, np.arange(n)] = -1.0
        transfer_index = (rows[:, :, None] * size + rows[:, None, :]).ravel()
        border_index = (rows[:, :, None] * size + size - 2 + np.arange(2)[None, None, :]).ravel()
        return cls(template, transfer_index, border_index)


@dataclass
class Collocation:
    """The collocation system of one field on one mesh, for one active parameter.

    The mesh's constant matrices are built once; the field is evaluated once per orbit
    (value and both Jacobians from one call, :func:`~.field.linearised`), and the Newton
    matrix is solved by condensing each interval onto its mesh points, leaving a
    system of ``n (ntst + 1) + 2`` unknowns (:meth:`solve`)."""

    field: VectorField
    mesh: Mesh
    active: int = 0
    weights: Weights = dataclass_field(default_factory=Weights)
    _linearisation_of: tuple[Orbit, Linearisation] | None = dataclass_field(
        default=None, init=False, repr=False)
    _condensed_of: tuple[Orbit, _Condensed | None] | None = dataclass_field(
        default=None, init=False, repr=False)
    _layout: _ReducedLayout | None = dataclass_field(default=None, init=False, repr=False)
    _stand_in: tuple[Orbit, Orbit] | None = dataclass_field(default=None, init=False,
                                                            repr=False)

    def __post_init__(self) -> None:
        values, slopes = collocation_matrices(self.mesh.ncol)
        _, w = gauss_legendre(self.mesh.ncol)
        self._values = values
        self._slopes = slopes
        self._nodes_of = self.mesh.interval_nodes
        self._quadrature = self.mesh.widths[:, None] * w[None, :]          # (ntst, ncol)
        n = len(self.field.state_names)
        ncol = self.mesh.ncol
        # the orbit-independent part of the blocks: D[i,k]/h_j delta_ca
        self._slope_blocks = np.einsum("ik,j,ca->jicka", slopes, 1.0 / self.mesh.widths,
                                       np.eye(n)).reshape(self.mesh.ntst, ncol * n,
                                                          (ncol + 1) * n)

    # ------------------------------------------------------------------ evaluation
    def at_gauss_points(self, nodes: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Values ``x`` and scaled-time slopes ``x'`` at every collocation point,
        ``(n, ntst, ncol)`` each."""
        grouped = nodes[:, self._nodes_of]                                  # (n, ntst, ncol+1)
        x = grouped @ self._values.T
        dx = (grouped @ self._slopes.T) / self.mesh.widths[None, :, None]
        return x, dx

    def inner(self, a: FloatArray, b: FloatArray) -> float:
        """``int_0^1 <a(t), b(t)> dt`` of two orbits' node values, by Gauss quadrature."""
        xa = a[:, self._nodes_of] @ self._values.T
        xb = b[:, self._nodes_of] @ self._values.T
        return float(np.sum(xa * xb * self._quadrature[None]))

    def inner_gradient(self, b: FloatArray) -> FloatArray:
        """Gradient of ``a -> inner(a, b)`` over the nodes of ``a``, ``(n, N)``."""
        xb = b[:, self._nodes_of] @ self._values.T
        return self._scatter(xb)

    def phase_gradient(self, reference: FloatArray) -> FloatArray:
        """Gradient of ``x -> int <x, x_ref'> dt`` over the nodes, ``(n, N)`` (linear)."""
        slope = (reference[:, self._nodes_of] @ self._slopes.T) / self.mesh.widths[None, :, None]
        return self._scatter(slope)

    def _scatter(self, at_points: FloatArray) -> FloatArray:
        per_node = (at_points * self._quadrature[None]) @ self._values     # (n, ntst, ncol+1)
        out = np.zeros((at_points.shape[0], self.mesh.node_count))
        ncol = self.mesh.ncol
        # a start or interior node belongs to one interval; an end node is also the next
        # interval's start node (the last one is the orbit's end)
        out[:, :-1] = per_node[:, :, :ncol].reshape(out.shape[0], -1)
        out[:, ncol::ncol] += per_node[:, :, ncol]
        return out

    def norm_squared(self, direction: Direction) -> float:
        """The arclength norm of a direction."""
        return (self.inner(direction.nodes, direction.nodes)
                + self.weights.period * direction.period ** 2
                + self.weights.parameter * direction.parameter ** 2)

    def borders(self, reference: FloatArray, tangent: Direction) -> Borders:
        """The phase row (against ``reference``) and the arclength row (along ``tangent``)."""
        return Borders(self.phase_gradient(reference), self.inner_gradient(tangent.nodes),
                       self.weights.period * tangent.period,
                       self.weights.parameter * tangent.parameter)

    def linearisation(self, orbit: Orbit) -> Linearisation:
        """The field at every collocation point of ``orbit``, with both Jacobians, from one
        vectorised evaluation, and the collocation blocks built from them (kept for the
        same orbit: its residual, Newton matrix, tangent and multipliers all read it)."""
        if self._linearisation_of is not None and self._linearisation_of[0] is orbit:
            return self._linearisation_of[1]
        x, _ = self.at_gauss_points(orbit.nodes)
        n, ntst, ncol = x.shape
        flat = x.reshape(n, ntst * ncol)
        lam = np.repeat(orbit.parameters[:, None], ntst * ncol, axis=1)
        f, a, b = linearised(self.field, flat, lam)
        f = f.reshape(n, ntst, ncol)
        a = a.reshape(n, n, ntst, ncol)
        b = b[:, self.active, :].reshape(n, ntst, ncol)
        # d r[j, i, c] / d x[a, node (j, k)] = D[i,k]/h_j delta_ca - T A[c,a](j,i) L[i,k]
        coupling = np.einsum("caji,ik->jicka", a, self._values).reshape(
            self._slope_blocks.shape)
        blocks = self._slope_blocks - orbit.period * coupling
        period_column = -f.transpose(1, 2, 0).reshape(ntst, ncol * n)
        parameter_column = -orbit.period * b.transpose(1, 2, 0).reshape(ntst, ncol * n)
        result = Linearisation(f, blocks, period_column, parameter_column)
        self._linearisation_of = (orbit, result)
        return result

    def interval_blocks(self, orbit: Orbit) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The exact derivatives of the collocation equations (:class:`Linearisation`):
        the node blocks, the period column and the active parameter's column."""
        lin = self.linearisation(orbit)
        return lin.blocks, lin.period_column, lin.parameter_column

    def transfers(self, orbit: Orbit) -> FloatArray | None:
        """Each interval's transfer of the variational equation from its start node to its
        end node, ``z_(j+1) = M_j z_j`` ``(ntst, n, n)``, from the condensed blocks (those of
        the orbit's last solve where there was one; ``None`` where a block is singular)."""
        stand_in = self._stand_in[1] if self._stand_in is not None \
            and self._stand_in[0] is orbit else orbit
        if self._condensed_of is not None and self._condensed_of[0] is stand_in:
            condensed = self._condensed_of[1]
        else:
            condensed = self._condensed(orbit, None)
        if condensed is None:
            return None
        n = orbit.nodes.shape[0]
        return -condensed.transfer[:, -n:, :]

    def _condensed(self, orbit: Orbit, intervals: FloatArray | None) -> _Condensed | None:
        """The condensation of ``orbit``'s blocks for the collocation rows' right-hand side
        ``intervals`` ``(ntst, ncol n)`` (zero: ``None``), by one batched LU solve.

        For an orbit that Newton accepted after an update below its tolerance, the blocks
        are those of the iterate before it (:meth:`correct`): within the tolerance of the
        accepted orbit, as AUTO takes its tangent and multipliers from its last Newton
        matrix, and one evaluation of the field cheaper."""
        if self._stand_in is not None and self._stand_in[0] is orbit:
            orbit = self._stand_in[1]
        lin = self.linearisation(orbit)
        n = orbit.nodes.shape[0]
        ntst, rows, _ = lin.blocks.shape
        right = np.empty((ntst, rows, n + 3))
        right[:, :, :n] = lin.blocks[:, :, :n]
        right[:, :, n] = lin.period_column
        right[:, :, n + 1] = lin.parameter_column
        right[:, :, n + 2] = 0.0 if intervals is None else intervals
        result: _Condensed | None
        try:
            solved = np.asarray(np.linalg.solve(lin.blocks[:, :, n:], right), dtype=float)
        except np.linalg.LinAlgError:
            result = None
        else:
            result = _Condensed(solved[:, :, :n], solved[:, :, n:n + 2], solved[:, :, n + 2])
            if not np.all(np.isfinite(solved)):
                result = None
        self._condensed_of = (orbit, result)
        return result

    def residual(self, orbit: Orbit, reference: FloatArray, previous: Orbit,
                 tangent: Direction, step: float) -> FloatArray:
        """Collocation, periodicity, phase and arclength residuals, ``(n N + 2,)``."""
        return self._residual(orbit, self.borders(reference, tangent), previous, step)

    def _residual(self, orbit: Orbit, borders: Borders, previous: Orbit,
                  step: float) -> FloatArray:
        _, dx = self.at_gauss_points(orbit.nodes)
        f = self.linearisation(orbit).f
        collocation = (dx - orbit.period * f).transpose(1, 2, 0).ravel()
        periodicity = orbit.nodes[:, -1] - orbit.nodes[:, 0]
        phase = float(np.sum(borders.phase * orbit.nodes))
        arclength = (float(np.sum(borders.arclength * (orbit.nodes - previous.nodes)))
                     + borders.period * (orbit.period - previous.period)
                     + borders.parameter * (orbit.parameters[self.active]
                                            - previous.parameters[self.active]) - step)
        return np.concatenate([collocation, periodicity, [phase, arclength]])

    def matrix(self, orbit: Orbit, reference: FloatArray, tangent: Direction) -> sparse.csc_matrix:
        """The Newton matrix, block-sparse, ``(n N + 2)`` square (what :meth:`solve` solves
        by condensation; assembled only where an interval's block is singular)."""
        return self._matrix(orbit, self.borders(reference, tangent))

    def _matrix(self, orbit: Orbit, borders: Borders) -> sparse.csc_matrix:
        blocks, period_column, parameter_column = self.interval_blocks(orbit)
        n = orbit.nodes.shape[0]
        ntst, rows_per, cols_per = blocks.shape
        size = n * self.mesh.node_count + 2
        row_base = np.arange(ntst)[:, None, None] * rows_per
        col_base = np.arange(ntst)[:, None, None] * (self.mesh.ncol * n)
        rows = np.broadcast_to(row_base + np.arange(rows_per)[None, :, None], blocks.shape)
        cols = np.broadcast_to(col_base + np.arange(cols_per)[None, None, :], blocks.shape)
        collocation_rows = np.arange(ntst * rows_per)
        border_rows = ntst * rows_per + np.arange(n)
        phase_row, arclength_row = size - 2, size - 1
        node_columns = np.arange(n * self.mesh.node_count)
        all_rows = np.concatenate([
            rows.ravel(), collocation_rows, collocation_rows,
            border_rows, border_rows,
            np.full(node_columns.size, phase_row),
            np.full(node_columns.size, arclength_row), [arclength_row, arclength_row]])
        all_cols = np.concatenate([
            cols.ravel(), np.full(collocation_rows.size, size - 2),
            np.full(collocation_rows.size, size - 1),
            (self.mesh.node_count - 1) * n + np.arange(n), np.arange(n),
            node_columns, node_columns, [size - 2, size - 1]])
        all_values = np.concatenate([
            blocks.ravel(), period_column.ravel(), parameter_column.ravel(),
            np.ones(n), -np.ones(n), borders.phase.T.ravel(), borders.arclength.T.ravel(),
            [borders.period, borders.parameter]])
        return sparse.csc_matrix((all_values, (all_rows, all_cols)), shape=(size, size))

    def solve(self, orbit: Orbit, borders: Borders, rhs: FloatArray) -> FloatArray:
        """The Newton matrix of ``orbit`` with ``borders`` solved for ``rhs`` ``(n N + 2,)``.

        Each interval's ``ncol n`` collocation rows give its interior and end nodes from
        its start node and ``w = (dT, dlam)`` (:class:`_Condensed`); substituted into the
        end-node continuity, the periodicity and the two border rows, they leave
        ``n (ntst + 1) + 2`` equations in the mesh points and ``w`` (a cyclic block
        bidiagonal system with two dense rows and columns), solved densely by LU with
        partial pivoting; the eliminated nodes follow by back-substitution.  That is
        Gaussian elimination of the same matrix in another order, so it gives the same
        solution to rounding at a fraction of the cost of a general sparse LU
        (``scipy.sparse.linalg.splu`` of the whole matrix), which is kept for an
        interval whose block is singular."""
        n = orbit.nodes.shape[0]
        ntst, ncol = self.mesh.ntst, self.mesh.ncol
        rows_per = ncol * n
        condensed = self._condensed(orbit, rhs[:ntst * rows_per].reshape(ntst, rows_per))
        if condensed is None:
            return self._sparse_solve(orbit, borders, rhs)
        layout = self._reduced_layout(n)
        size = layout.template.shape[0]
        transfer, border, c = condensed.transfer, condensed.border, condensed.particular
        reduced = layout.template.copy()
        # continuity: z_(j+1) + P_end,j z_j + Q_end,j w = c_end,j (the identities in the
        # template, with the periodicity z_ntst - z_0)
        reduced.flat[layout.transfer_index] = transfer[:, -n:, :].ravel()
        reduced.flat[layout.border_index] = border[:, -n:, :].ravel()
        right = np.empty(size)
        right[:ntst * n] = c[:, -n:].ravel()
        right[ntst * n:ntst * n + n] = rhs[ntst * rows_per:ntst * rows_per + n]
        # the phase and arclength rows, the interior nodes substituted
        interior_rows = (ncol - 1) * n
        rows = np.stack([borders.phase, borders.arclength])              # (2, n, N)
        grouped = rows[:, :, self._nodes_of].transpose(0, 2, 3, 1)       # (2, ntst, ncol+1, n)
        interior = grouped[:, :, 1:ncol, :].reshape(2, ntst, interior_rows)
        coefficients = rows[:, :, ::ncol].transpose(0, 2, 1).copy()     # (2, ntst+1, n)
        coefficients[:, :-1] -= np.einsum("rja,jab->rjb", interior,
                                          transfer[:, :interior_rows, :])
        reduced[size - 2:, :size - 2] = coefficients.reshape(2, -1)
        reduced[size - 2:, size - 2:] = np.array([[0.0, 0.0],
                                                  [borders.period, borders.parameter]]) \
            - np.einsum("rja,jab->rb", interior, border[:, :interior_rows, :])
        right[size - 2:] = rhs[-2:] - np.einsum("rja,ja->r", interior, c[:, :interior_rows])
        with warnings.catch_warnings():
            # an exactly singular matrix gives non-finite values, which the callers report
            warnings.simplefilter("ignore", scipy_linalg.LinAlgWarning)
            factors = scipy_linalg.lu_factor(reduced, check_finite=False)
            v = scipy_linalg.lu_solve(factors, right, check_finite=False)
        z = v[:size - 2].reshape(ntst + 1, n)
        w = v[size - 2:]
        y = c - np.einsum("jab,jb->ja", transfer, z[:-1]) - border @ w   # (ntst, ncol n)
        return np.concatenate([z[0], y.ravel(), w])

    def _reduced_layout(self, n: int) -> _ReducedLayout:
        """The reduced system's constant entries and where its blocks go (built once)."""
        if self._layout is None:
            self._layout = _ReducedLayout.of(self.mesh.ntst, n)
        return self._layout

    def _sparse_solve(self, orbit: Orbit, borders: Borders, rhs: FloatArray) -> FloatArray:
        try:
            return np.asarray(sparse_linalg.splu(self._matrix(orbit, borders)).solve(rhs))
        except RuntimeError:
            return np.full(rhs.shape, np.nan)

    # ------------------------------------------------------------------ solution
    def correct(self, guess: Orbit, reference: FloatArray, previous: Orbit, tangent: Direction,
                step: float, tolerance: float = 1e-10, max_iterations: int = 12) -> Correction:
        """Newton's method from ``guess``; converged when the error left in the unknowns
        is below ``tolerance`` relative to them (infinity norm): the error after an update
        ``du_k`` is bounded by ``|du_k|`` itself once Newton converges, and by
        ``theta/(1 - theta) |du_k|`` with ``theta = |du_k|/|du_(k-1)| < 1`` the observed
        contraction (Hairer & Wanner, *Solving ODE II*, sec. IV.8: the sum of the remaining
        updates of a sequence that contracts at least that fast).  The second test
        saves the last, confirming iteration that the first alone needs (on a
        quadratically converging step the estimate lies far above the true error)."""
        orbit = guess
        borders = self.borders(reference, tangent)
        u = orbit.pack(self.active)
        last_size = np.inf
        for iteration in range(1, max_iterations + 1):
            r = self._residual(orbit, borders, previous, step)
            if not np.all(np.isfinite(r)):
                return Correction(orbit, False, iteration, "non-finite residual")
            du = self.solve(orbit, borders, -r)
            if not np.all(np.isfinite(du)):
                return Correction(orbit, False, iteration, "singular Newton matrix")
            u = u + du
            iterate, orbit = orbit, orbit.unpacked(u, self.active)
            size = float(np.max(np.abs(du)))
            allowed = tolerance * (1.0 + float(np.max(np.abs(u))))
            theta = size / last_size      # 0 on the first iteration: no contraction seen
            if size <= allowed:
                # the last Newton matrix lies within the tolerance of the orbit: its tangent
                # and multipliers read that one (:meth:`_condensed`)
                self._stand_in = (orbit, iterate)
                return Correction(orbit, True, iteration, "")
            if 0.0 < theta < 1.0 and theta / (1.0 - theta) * size <= allowed:
                return Correction(orbit, True, iteration, "", saved=1)
            last_size = size
        return Correction(orbit, False, max_iterations, "Newton did not converge")

    def tangent(self, orbit: Orbit, reference: FloatArray, previous: Direction) -> Direction:
        """The unit tangent of the branch at a converged ``orbit``, oriented along
        ``previous`` (the null vector of the collocation, periodicity and phase rows)."""
        rhs = np.zeros(orbit.nodes.size + 2)
        rhs[-1] = 1.0
        t = self.solve(orbit, self.borders(reference, previous), rhs)
        n = orbit.nodes.shape[0]
        direction = Direction(t[:-2].reshape(-1, n).T.copy(), float(t[-2]), float(t[-1]))
        scale = 1.0 / np.sqrt(self.norm_squared(direction))
        return Direction(direction.nodes * scale, direction.period * scale,
                         direction.parameter * scale)


@dataclass(frozen=True)
class Correction:
    """Newton's outcome: the orbit, whether it converged, iterations, and why not.

    ``saved`` is 1 where the contraction estimate accepted the orbit one confirming
    iteration before the update itself fell below the tolerance: ``effort``
    (``iterations + saved``) is the count the step control reads, so that the branch
    steps as it did when every correction ran that iteration."""

    orbit: Orbit
    converged: bool
    iterations: int
    reason: str
    saved: int = 0

    @property
    def effort(self) -> int:
        """The iterations the plain criterion (update below the tolerance) would take."""
        return self.iterations + self.saved
