"""The implicit Radau IIA step of order 5, for stiff models, with the model's Jacobian.

Three-stage Radau IIA collocation (order 5, L-stable, stiffly accurate) as
Hairer & Wanner develop it in *Solving Ordinary Differential Equations II*,
2nd ed., section IV.8:

* the stage increments ``Z`` solve ``Z = h (A x I) F(x + Z)`` by simplified
  Newton iterations with one Jacobian ``J`` per step; the transformation
  ``T`` that brings ``A^-1`` to ``diag(gamma, [[alpha, beta], [-beta, alpha]])``
  splits each iteration into one real ``n x n`` system, ``(gamma/h - J)``, and
  one complex one, ``((alpha - i beta)/h - J)`` (eq IV.8.15-8.18);
* the iterations stop by the contraction rate test of eq IV.8.10-8.13
  (at most 6, tolerance ``max(10 eps/rtol, min(0.03, rtol^0.5))``), the first
  one with the last step's rate relaxed, ``eta = max(eta_old, eps)^0.8``
  (ibid. p. 121, Hairer's ``FACCON``), so that a well-predicted step converges
  in one iteration; where they do not converge the Jacobian is refreshed, then
  the step halved;
* the error estimate of order 3 is ``(gamma/h - J)^-1 (f(x0) + sum e_i Z_i / h)``,
  ``e = (-13 - 7 sqrt 6, -13 + 7 sqrt 6, -1) / 3``, filtered once more after a
  rejection (eq IV.8.19-8.20);
* the dense output is the collocation polynomial, whose extrapolation also
  starts the next step's iterations;
* the factorisations are kept while the step size holds (a growth of less
  than 20 % is not made, :data:`KEEP_STEP`) and the Jacobian while the
  iterations contract faster than :data:`JACOBIAN_RATE` (across switches and
  time events too; a reset of the state renews it).

The Jacobian comes from the model's ``jac`` cfunc; without one it is formed
by forward differences of ``rhs`` (a fallback, counted in the statistics).
"""

from __future__ import annotations

import math

import numpy as np

from lgdyn.core.lazy_jit import njit as lazy_njit
from lgdyn.core.solvers.control import error_norm
from lgdyn.core.solvers.linalg import lu_factor, lu_solve

ERROR_ORDER = 3
RECORD_ROWS = 4
NEWTON_MAX_ITERATIONS = 6
#: Contraction rate of the simplified Newton iterations above which the Jacobian is
#: renewed after a step: Hairer's ``THET``, whose default 0.001 his code's documentation
#: raises to 0.1 "if Jacobian evaluations are costly" (here one costs the right-hand side
#: ``n`` times over, in complex arithmetic).
JACOBIAN_RATE = 0.1
#: Step-size changes by a factor in ``[1, KEEP_STEP)`` are not made, so that the
#: factorisations are kept (Hairer's ``QUOT1 = 1``, ``QUOT2 = 1.2``).
KEEP_STEP = 1.2
# Newton outcomes.
CONVERGED, RETRY_WITH_NEW_JACOBIAN, NOT_CONVERGED = 0, 1, 2

SQRT6 = math.sqrt(6.0)
#: Nodes and coefficients of the Radau IIA tableau (ibid. Table IV.5.6).
NODES = np.array([(4.0 - SQRT6) / 10.0, (4.0 + SQRT6) / 10.0, 1.0])
COEFFICIENTS = np.array([
    [(88.0 - 7.0 * SQRT6) / 360.0, (296.0 - 169.0 * SQRT6) / 1800.0, (-2.0 + 3.0 * SQRT6) / 225.0],
    [(296.0 + 169.0 * SQRT6) / 1800.0, (88.0 + 7.0 * SQRT6) / 360.0, (-2.0 - 3.0 * SQRT6) / 225.0],
    [(16.0 - SQRT6) / 36.0, (16.0 + SQRT6) / 36.0, 1.0 / 9.0],
])
ERROR_WEIGHTS = np.array([-13.0 - 7.0 * SQRT6, -13.0 + 7.0 * SQRT6, -1.0]) / 3.0


def _transformation() -> tuple[np.ndarray, np.ndarray, float, complex]:
    """``T``, ``T^-1``, ``gamma`` and ``alpha - i beta`` from the eigenvectors of ``A^-1``.

    Each eigenvector is scaled to a last component of 1, Hairer's normalisation.
    """
    values, vectors = np.linalg.eig(np.linalg.inv(COEFFICIENTS))
    real = int(np.argmin(np.abs(values.imag)))
    upper = int(np.argmax(values.imag))
    v_real = (vectors[:, real] / vectors[2, real]).real
    v_complex = vectors[:, upper] / vectors[2, upper]
    t = np.column_stack([v_real, v_complex.real, v_complex.imag])
    return t, np.linalg.inv(t), float(values[real].real), complex(values[upper].conjugate())


TRANSFORM, TRANSFORM_INVERSE, GAMMA, MU_COMPLEX = _transformation()
_MU_RE, _MU_IM = MU_COMPLEX.real, MU_COMPLEX.imag
#: Collocation polynomial: ``Z_s = sum_j Q_j c_s^(j+1)``, so ``Q = V^-1 Z``.
_VANDERMONDE_INVERSE = np.linalg.inv(np.array([[c, c * c, c ** 3] for c in NODES]))
_T = np.ascontiguousarray(TRANSFORM)
_TI = np.ascontiguousarray(TRANSFORM_INVERSE)


@lazy_njit(cache=True)
def jacobian(rhs, jac, has_jacobian, t, x, p, f0, matrix, scratch, column, rtol,
             atol, stats):
    """The model's Jacobian at ``(t, x)``, or forward differences of ``rhs`` about ``f0``."""
    n = x.size
    stats[1] += 1
    if has_jacobian:
        jac(t, x.ctypes, p.ctypes, matrix.ctypes, n, p.size)
        return
    stats[3] += 1
    for j in range(n):
        for i in range(n):
            scratch[i] = x[i]
        delta = 1.4901161193847656e-08 * max(abs(x[j]), atol / rtol)
        scratch[j] = x[j] + delta
        delta = scratch[j] - x[j]
        rhs(t, scratch.ctypes, p.ctypes, column.ctypes, n, p.size)
        stats[0] += 1
        for i in range(n):
            matrix[i, j] = (column[i] - f0[i]) / delta


@lazy_njit(cache=True)
def factor(matrix, h, lu_real, lu_complex, pivots, stats):
    """Factor ``gamma/h - J`` and ``(alpha - i beta)/h - J``; ``False`` if singular."""
    n = matrix.shape[0]
    stats[2] += 1
    for i in range(n):
        for j in range(n):
            lu_real[i, j] = -matrix[i, j]
            lu_complex[i, j] = -matrix[i, j]
        lu_real[i, i] += GAMMA / h
        lu_complex[i, i] += complex(_MU_RE, _MU_IM) / h
    return lu_factor(lu_real, pivots[0]) and lu_factor(lu_complex, pivots[1])


@lazy_njit(cache=True)
def dense(record, theta, out):
    """The collocation polynomial at ``t + theta h``."""
    for i in range(out.size):
        out[i] = record[0, i] + theta * (record[1, i] + theta * (record[2, i]
                                                                + theta * record[3, i]))


@lazy_njit(cache=True)
def attempt(rhs, t, h, x, p, f0, lu_real, lu_complex, pivots, stage, vectors, cvectors,
            guess, guess_record, guess_t0, guess_h, xn, record, rtol, atol, rejected,
            stats, result):
    """One trial step from ``(t, x)`` with ``f0 = f(t, x)`` and current factorisations.

    ``stage`` holds ``Z``, ``W`` and ``F`` (rows 0-2, 3-5, 6-8); the Newton
    iterations start from the extrapolated ``guess_record`` when ``guess``.
    Writes ``xn`` and the dense ``record``; ``result`` gets the Newton
    outcome, the error norm, the iterations and the contraction rate, and its
    entry 4 carries the contraction estimate from one step to the next.
    """
    n = x.size
    n_p = p.size
    xs, scale, error, ze = vectors[0], vectors[1], vectors[2], vectors[3]
    real_rhs = vectors[4]
    complex_rhs = cvectors[0]
    for i in range(n):
        scale[i] = atol + rtol * abs(x[i])
    for s in range(3):
        if guess:
            dense(guess_record, (t + NODES[s] * h - guess_t0) / guess_h, xs)
            for i in range(n):
                stage[s, i] = xs[i] - x[i]
        else:
            for i in range(n):
                stage[s, i] = 0.0
    for r in range(3):
        for i in range(n):
            stage[3 + r, i] = (_TI[r, 0] * stage[0, i] + _TI[r, 1] * stage[1, i]
                               + _TI[r, 2] * stage[2, i])
    eps = 2.220446049250313e-16
    tolerance = max(10.0 * eps / rtol, min(0.03, math.sqrt(rtol)))
    # The last step's contraction estimate, relaxed (Hairer's FACCON): a good start
    # converges in one iteration.
    contraction = max(result[4], eps) ** 0.8
    converged = False
    old = -1.0
    rate = -1.0
    iterations = 0
    for iteration in range(NEWTON_MAX_ITERATIONS):
        iterations = iteration + 1
        finite = True
        for s in range(3):
            for i in range(n):
                xs[i] = x[i] + stage[s, i]
            rhs(t + NODES[s] * h, xs.ctypes, p.ctypes, stage[6 + s].ctypes, n, n_p)
            for i in range(n):
                if not math.isfinite(stage[6 + s, i]):
                    finite = False
        stats[0] += 3
        if not finite:
            break
        for i in range(n):
            f1, f2, f3 = stage[6, i], stage[7, i], stage[8, i]
            real_rhs[i] = (_TI[0, 0] * f1 + _TI[0, 1] * f2 + _TI[0, 2] * f3
                           - GAMMA / h * stage[3, i])
            complex_rhs[i] = (complex(_TI[1, 0] * f1 + _TI[1, 1] * f2 + _TI[1, 2] * f3,
                                      _TI[2, 0] * f1 + _TI[2, 1] * f2 + _TI[2, 2] * f3)
                              - complex(_MU_RE, _MU_IM) / h
                              * complex(stage[4, i], stage[5, i]))
        lu_solve(lu_real, pivots[0], real_rhs)
        lu_solve(lu_complex, pivots[1], complex_rhs)
        size = 0.0
        for i in range(n):
            size += ((real_rhs[i] / scale[i]) ** 2 + (complex_rhs[i].real / scale[i]) ** 2
                     + (complex_rhs[i].imag / scale[i]) ** 2)
        size = math.sqrt(size / (3 * n))
        if not math.isfinite(size):
            break
        if old > 0.0:
            rate = size / old
        if rate >= 0.0 and (rate >= 1.0 or rate ** (NEWTON_MAX_ITERATIONS - iteration)
                            / (1.0 - rate) * size > tolerance):
            break
        if rate >= 0.0:
            contraction = rate / (1.0 - rate)
        for i in range(n):
            stage[3, i] += real_rhs[i]
            stage[4, i] += complex_rhs[i].real
            stage[5, i] += complex_rhs[i].imag
        for r in range(3):
            for i in range(n):
                stage[r, i] = (_T[r, 0] * stage[3, i] + _T[r, 1] * stage[4, i]
                               + _T[r, 2] * stage[5, i])
        if size == 0.0 or contraction * size < tolerance:
            converged = True
            break
        old = size
    result[2] = iterations
    result[3] = rate
    result[4] = contraction
    if not converged:
        result[0] = NOT_CONVERGED
        result[1] = math.nan
        return
    for i in range(n):
        xn[i] = x[i] + stage[2, i]
        ze[i] = (ERROR_WEIGHTS[0] * stage[0, i] + ERROR_WEIGHTS[1] * stage[1, i]
                 + ERROR_WEIGHTS[2] * stage[2, i]) / h
        error[i] = f0[i] + ze[i]
    lu_solve(lu_real, pivots[0], error)
    err = error_norm(error, x, xn, rtol, atol)
    if rejected and err > 1.0:
        for i in range(n):
            xs[i] = x[i] + error[i]
        rhs(t, xs.ctypes, p.ctypes, error.ctypes, n, n_p)
        stats[0] += 1
        for i in range(n):
            error[i] += ze[i]
        lu_solve(lu_real, pivots[0], error)
        err = error_norm(error, x, xn, rtol, atol)
    for i in range(n):
        record[0, i] = x[i]
        for j in range(3):
            record[1 + j, i] = (_VANDERMONDE_INVERSE[j, 0] * stage[0, i]
                                + _VANDERMONDE_INVERSE[j, 1] * stage[1, i]
                                + _VANDERMONDE_INVERSE[j, 2] * stage[2, i])
    result[0] = CONVERGED
    result[1] = err if math.isfinite(err) else math.nan
