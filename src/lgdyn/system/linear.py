"""Linear systems with named states, and the exact elimination of rolling constraints.

A linearisation ``x' = A0 x + B lambda`` with velocity constraints
``L x = 0`` (the rigid wheel; ``lambda`` their Lagrange multipliers) is
index 2.  The multipliers are eliminated exactly with the differentiated
constraint ``L x' = 0``: ``lambda = Lambda x`` with ``Lambda = -(L B)^-1 L A0``
and ``A = A0 + B Lambda``.  That leaves one spurious eigenvalue at zero per
constraint, with left eigenvector ``L`` (``L A = 0``).  By Brauer's theorem
``A - beta L^T (L L^T)^-1 L`` moves exactly those eigenvalues to ``-beta``
and keeps every other eigenvalue and its right eigenvector.  ``beta`` is set
above the Gershgorin bound of ``A``, so the moved eigenvalues never mix with
the physical ones; analyses drop them (:mod:`lgdyn.analysis.spectrum`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import numpy as np

from lgdyn.core.errors import ParameterError
from lgdyn.core.types import FloatArray


@dataclass(frozen=True, kw_only=True)
class LinearSystem:
    """``x' = A x`` about straight running, with named states.

    Attributes
    ----------
    matrix
        ``A`` [SI], shape ``(*batch, N, N)``.
    state_names
        ``component.state`` names of the N states.
    constraint_count
        Number of eigenvalues moved to ``-deflation_rate`` that are not physical.
    deflation_rate
        ``beta`` [1/s], shape ``batch``; meaningless where ``constraint_count`` is 0.
    constraint_rows
        ``L`` ``(*batch, k, N)``: the differentiated constraints ``L x = 0``.
        The deflated ``A`` keeps that set invariant (``L A = -beta L``), so a
        state on it stays on it and ``x' = A x`` is the constrained motion.
    multipliers
        ``Lambda`` ``(*batch, k, N)``: the constraint reactions ``lambda = Lambda x``.
    """

    matrix: FloatArray
    state_names: tuple[str, ...]
    constraint_count: int
    deflation_rate: FloatArray
    constraint_rows: FloatArray | None = None
    multipliers: FloatArray | None = None


def eliminate_constraints(a0: FloatArray, rows: FloatArray, b: FloatArray
                          ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Remove the multipliers of ``x' = a0 x + b lambda``, ``rows x = 0``, then deflate.

    Shapes ``(*batch, N, N)``, ``(*batch, k, N)``, ``(*batch, N, k)``.  Returns
    the deflated matrix, ``beta`` ``(*batch,)`` and the multiplier map
    ``Lambda`` ``(*batch, k, N)``; see the module docstring.

    Raises
    ------
    ParameterError
        Where the constraints cannot act (``L B`` singular): the contact
        point cannot move the way the constraint needs.
    """
    lb = rows @ b
    scale = np.linalg.norm(rows, axis=(-2, -1)) * np.linalg.norm(b, axis=(-2, -1))
    smallest = np.linalg.svd(lb, compute_uv=False)[..., -1]
    if np.any(~(smallest > 1e-10 * scale)):
        raise ParameterError(
            "tire.type",
            "the rolling constraint cannot act: the contact point of this gear cannot move "
            "sideways (a torsion gear with zero caster?); use a caster != 0 or an elastic tire",
        )
    multipliers = cast(FloatArray, -np.linalg.solve(lb, rows @ a0))
    a = a0 + b @ multipliers
    beta = 1.0 + 2.0 * np.abs(a).sum(axis=-1).max(axis=-1)
    projector = np.swapaxes(rows, -1, -2) @ np.linalg.solve(
        rows @ np.swapaxes(rows, -1, -2), rows
    )
    return a - beta[..., None, None] * projector, beta, multipliers


def eliminated_derivative(a0: FloatArray, da0: FloatArray, b: FloatArray, db: FloatArray,
                          rows: FloatArray, drows: FloatArray, beta: FloatArray) -> FloatArray:
    """``dA/dtheta`` of :func:`eliminate_constraints`' matrix, given the derivatives of its
    inputs, with ``beta`` held fixed (product rule on ``A0 + B Lambda - beta P``)."""
    lb = rows @ b
    multipliers = -np.linalg.solve(lb, rows @ a0)
    dlb = drows @ b + rows @ db
    dmultipliers = -np.linalg.solve(lb, dlb @ multipliers + drows @ a0 + rows @ da0)
    gram = rows @ np.swapaxes(rows, -1, -2)
    dgram = drows @ np.swapaxes(rows, -1, -2) + rows @ np.swapaxes(drows, -1, -2)
    inverse = np.linalg.inv(gram)
    dinverse = -inverse @ dgram @ inverse
    rt = np.swapaxes(rows, -1, -2)
    drt = np.swapaxes(drows, -1, -2)
    dprojector = drt @ inverse @ rows + rt @ dinverse @ rows + rt @ inverse @ drows
    return da0 + db @ multipliers + b @ dmultipliers - beta[..., None, None] * dprojector
