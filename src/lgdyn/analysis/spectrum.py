"""Eigenvalues of an assembled system, without the deflated constraint roots."""

from __future__ import annotations

import numpy as np

from lgdyn.core.types import ComplexArray
from lgdyn.system import LinearSystem


def _keep(values: ComplexArray, system: LinearSystem) -> np.ndarray:
    """Indices of the physical eigenvalues: all but the k nearest ``-beta``."""
    distance = np.abs(values + system.deflation_rate[..., None])
    return np.argsort(distance, axis=-1, kind="stable")[..., system.constraint_count :]


def spectrum(system: LinearSystem) -> ComplexArray:
    """Physical eigenvalues [1/s], shape ``(*batch, N - k)``, one batched solve."""
    from lgdyn.core import small_eig  # here: numba loads only for a batched solve (start-up)

    values = small_eig.eigvals(system.matrix)
    if not system.constraint_count:
        return values
    return np.take_along_axis(values, _keep(values, system), axis=-1)


def eigensystem(system: LinearSystem) -> tuple[ComplexArray, ComplexArray]:
    """Physical eigenvalues and right eigenvectors (columns) of an unbatched system."""
    if system.matrix.ndim != 2:
        raise ValueError("eigensystem takes one system, not a batch")
    values, vectors = np.linalg.eig(system.matrix)
    values = values.astype(complex)
    vectors = vectors.astype(complex)
    if system.constraint_count:
        keep = _keep(values, system)
        values, vectors = values[keep], vectors[:, keep]
    return values, vectors
