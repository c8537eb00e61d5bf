"""Floquet multipliers of a collocated periodic orbit, from the condensed blocks.

The monodromy matrix is the transition matrix of the variational equation
``z' = T A(t) z`` over one period.  The collocation equations linearised in
the node values *are* that equation's collocation on the same mesh; on
interval ``j`` they relate the start node, the interior nodes and the end
node, ``B_0 z_0 + B_int z_int + B_1 z_1 = 0``.  Eliminating the interior nodes
(AUTO's condensation of parameters; Doedel, Govaerts & Kuznetsov, SIAM J.
Numer. Anal. 41, 2003) gives the end node from the start node,
``z_1 = M_j z_0``, and the monodromy is ``M = M_(NTST-1) ... M_0``.

Why this rather than integrating the variational equation: it uses the very
matrices Newton already formed, at the collocation's own accuracy (the
transition matrix at mesh points converges as ``h^(2 NCOL)``, like the orbit),
and needs no integrator tolerance.  The trivial multiplier is exactly 1 for
the exact orbit (``f(x(t))`` is a periodic solution of the variational
equation); its distance from 1 here is the discretisation's and is reported.
The plain product loses the *smallest* multipliers to rounding relative to
the largest (a strongly contracting mode reads as ``~1e-16 |M|``) but keeps
those near the unit circle, which decide stability; a product that overflows
(an orbit unstable by more than ``1e300``) is reported as non-finite.

Deflation: the multiplier nearest 1 is taken as the trivial one and removed;
stability reads the others, ``|mu| < 1``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgdyn.analysis.continuation.collocation import Collocation, Orbit
from lgdyn.core.types import ComplexArray, FloatArray

#: A multiplier counts as on the unit circle's real axis when its imaginary part is below
#: this (relative): to tell a real multiplier through -1 or +1 from a complex pair.
REAL_TOLERANCE = 1e-8


@dataclass(frozen=True)
class Floquet:
    """Multipliers of one orbit, the trivial one deflated."""

    multipliers: ComplexArray        # the n - 1 nontrivial ones, by decreasing modulus
    trivial: complex                 # the one taken as trivial (nearest 1)

    @property
    def trivial_error(self) -> float:
        """``|mu_trivial - 1|``: the discretisation's error on the trivial multiplier."""
        return float(abs(self.trivial - 1.0))

    @property
    def stable(self) -> bool:
        """Every nontrivial multiplier inside the unit circle."""
        return bool(np.all(np.abs(self.multipliers) < 1.0))

    @property
    def all_multipliers(self) -> ComplexArray:
        """The trivial one first, then the others."""
        return np.concatenate([[self.trivial], self.multipliers])

    def real_mask(self) -> np.ndarray:
        """Which nontrivial multipliers are real."""
        mu = self.multipliers
        return np.abs(mu.imag) <= REAL_TOLERANCE * np.maximum(1.0, np.abs(mu))

    @property
    def fold_test(self) -> float:
        """``prod (mu_i - 1)`` over the nontrivial ones: changes sign where a real
        multiplier passes +1 (complex pairs contribute ``|mu - 1|^2 > 0``)."""
        return float(np.real(np.prod(self.multipliers - 1.0)))

    @property
    def period_doubling_test(self) -> float:
        """``prod (mu_i + 1)``: changes sign where a real multiplier passes -1."""
        return float(np.real(np.prod(self.multipliers + 1.0)))

    @property
    def torus_test(self) -> float:
        """``prod_(i<j) (mu_i mu_j - 1)``: changes sign where a complex pair passes
        ``|mu| = 1`` (also, spuriously, where two real ones have product 1: a neutral
        saddle, which the caller rejects by checking the located pair is complex)."""
        mu = self.multipliers
        i, j = np.triu_indices(mu.size, k=1)
        return float(np.real(np.prod(mu[i] * mu[j] - 1.0))) if i.size else 1.0

    def unstable_counts(self) -> tuple[int, int, int]:
        """Nontrivial multipliers outside the unit circle: real ``> 1``, real ``< -1``,
        and complex (counted singly)."""
        mu = self.multipliers
        outside = np.abs(mu) > 1.0
        real = self.real_mask()
        return (int(np.sum(outside & real & (mu.real > 0))),
                int(np.sum(outside & real & (mu.real < 0))),
                int(np.sum(outside & ~real)))


def monodromy(collocation: Collocation, orbit: Orbit) -> FloatArray:
    """The monodromy matrix ``(n, n)`` from the condensed collocation blocks (the same
    condensation as Newton's solves, :meth:`~.collocation.Collocation.transfers`)."""
    transfer = collocation.transfers(orbit)
    n = orbit.nodes.shape[0]
    if transfer is None:
        return np.full((n, n), np.nan)
    out = np.eye(n)
    for step in transfer:
        out = step @ out
    return out


def floquet(collocation: Collocation, orbit: Orbit) -> Floquet:
    """Floquet multipliers of a converged ``orbit``, the trivial one deflated."""
    m = monodromy(collocation, orbit)
    if not np.all(np.isfinite(m)):
        mu = np.full(m.shape[0], np.nan + 0j)
        return Floquet(mu[1:], complex(mu[0]))
    mu = np.linalg.eigvals(m).astype(complex)
    trivial = int(np.argmin(np.abs(mu - 1.0)))
    others = np.delete(mu, trivial)
    others = others[np.argsort(-np.abs(others), kind="stable")]
    return Floquet(others, complex(mu[trivial]))
