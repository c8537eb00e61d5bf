"""A narrow band of instability: two Hopf points closer than one continuation step
(issue 12 item 1; Somieski's gear on the Schlippe tire at 6.635 and 7.447 m/s, a step of
1.2 m/s on the table's run from 5 to 100 m/s).

The field is the Hopf normal form about a moving centre with growth
``g(mu) = -C (mu - LOW) (mu - HIGH)``: unstable exactly between its two Hopf points.  A
step that brackets only one of them, with the real part of the pair turning inside the
step, puts the linear interpolation's guess nearer the other one, and Newton on the
augmented system converged there, outside the step: the Hopf point was detected but not
located.  The step is now bisected until Newton converges inside it.
"""

from __future__ import annotations

import numpy as np
import pytest

from lgdyn.analysis.continuation import equilibria
from lgdyn.analysis.continuation.arclength import ArclengthOptions
from lgdyn.analysis.continuation.equilibria import continue_equilibria

#: The band's ends and the growth's curvature.
LOW, HIGH, CURVATURE = 0.30, 0.36, 4.0
#: A largest step of 0.1 of the range from 0 to 1 (the table's 0.02 of 5..100 m/s, 1.9 m/s,
#: against the Schlippe band's 0.81 m/s).
OPTIONS = ArclengthOptions(step=0.01, max_step=0.1)


class NarrowBand:
    """``u' = g u - (1 + mu) v - u r^2``, ``v' = (1 + mu) u + g v - v r^2`` about the
    centre ``c(mu) = (sin mu, mu^2)``, ``(u, v) = x - c``: Hopf points at ``LOW`` and
    ``HIGH`` with ``omega = 1 + mu``, the centre the equilibrium."""

    state_names = ("x", "y")
    parameter_names = ("mu",)

    def _f(self, x, lam):
        mu = lam[0]
        u, v = x[0] - np.sin(mu), x[1] - mu**2
        g = -CURVATURE * (mu - LOW) * (mu - HIGH)
        r2 = u * u + v * v
        return np.stack([g * u - (1 + mu) * v - u * r2, (1 + mu) * u + g * v - v * r2])

    def rhs(self, x, lam):
        return self._f(x, lam)

    def jacobian(self, x, lam):
        n, m = x.shape
        stepped = np.broadcast_to(x[:, None, :], (n, n, m)).astype(complex)
        stepped[np.arange(n), np.arange(n)] += 1e-20j
        return self._f(stepped, lam[:, None, :]).imag / 1e-20

    def parameter_jacobian(self, x, lam):
        k, m = lam.shape
        stepped = np.broadcast_to(lam[:, None, :], (k, k, m)).astype(complex)
        stepped[np.arange(k), np.arange(k)] += 1e-20j
        return self._f(x[:, None, :], stepped).imag / 1e-20


def test_both_hopf_points_of_a_band_narrower_than_a_step_are_located():
    result = continue_equilibria(NarrowBand(), 0.0, 1.0, options=OPTIONS)
    assert result.notes == ()
    hopf = sorted(b.parameter for b in result.bifurcations if b.type == "hopf")
    assert hopf == pytest.approx([LOW, HIGH], rel=1e-10)
    frequencies = sorted(b.frequency_hz for b in result.bifurcations)
    assert 2 * np.pi * np.array(frequencies) == pytest.approx([1 + LOW, 1 + HIGH], rel=1e-10)
    # the pair's real part turns inside the step that holds the first end: the step's
    # linear interpolation lies nearer the second end
    parameters = result.branches[0].parameters
    step = np.searchsorted(parameters, LOW)
    a, b = parameters[step - 1], parameters[step]
    growth_a, growth_b = (-CURVATURE * (p - LOW) * (p - HIGH) for p in (a, b))
    guess = a + growth_a / (growth_a - growth_b) * (b - a)
    assert abs(guess - HIGH) < abs(guess - LOW)


def test_without_the_bisection_the_first_end_is_detected_but_not_located(monkeypatch):
    monkeypatch.setattr(equilibria, "BISECTIONS", 0)
    result = continue_equilibria(NarrowBand(), 0.0, 1.0, options=OPTIONS)
    assert any("detected but not located" in note for note in result.notes)
