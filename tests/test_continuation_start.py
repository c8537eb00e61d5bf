"""The first cycle from a Hopf point on a badly scaled field (issue 12 item 8, gear walk).

examples/gear_walk.toml's Hopf point in the anti-skid's proportional gain (24653 N) has a
critical eigenvector dominated by the brake force's rate (N/s): the first arclength step
of 0.3 in the SI norm is an oscillation of 3 mN in a 2.5 kN brake force, and the cycle's
parameter, which departs from the Hopf point's as the amplitude squared and is fixed by
residuals proportional to the amplitude, is left to the residuals' rounding: Newton
wandered there (by 1e-4 N) above its tolerance and the cycles did not start.  This
test builds the same situation from the Hopf normal form, whose cycles are known in
closed form, so that it runs in a second: one state scaled by 1e6 (a rate in N/s), the
parameter by 1e4 (a gain in N), and a cancellation of terms of 100 in the scaled state's
rate (the brake filter's ``omega^2 (F - y)``) that puts a rounding floor of 1e-14 on it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from lgdyn.analysis.continuation import periodic
from lgdyn.analysis.continuation.periodic import START_FAILED, CycleOptions, continue_cycles

#: The normal form's frequency [rad/s] (the gear walk's 22.2-22.5 Hz).
OMEGA = 141.0
#: Scales: the second state's unit, the parameter's, and the Hopf point's parameter.
STATE_SCALE, PARAMETER_SCALE, HOPF = 1e6, 1e4, 3e4
#: The normal form's cubic coefficient (supercritical): r^2 = -mu / A1.
A1 = -1e4
#: The size of the terms that cancel in the scaled state's rate.
CANCELLED = 100.0


@dataclass(frozen=True)
class HopfPoint:
    parameter: float
    state: np.ndarray
    frequency_hz: float | None


class BadlyScaledNormalForm:
    """``r' = r (mu + A1 r^2)``, ``theta' = OMEGA`` in ``(x, S y)`` with
    ``mu = (k - HOPF) / G``: the Hopf point at ``k = HOPF``, cycles of radius
    ``r = sqrt(-mu / A1)`` (in the unscaled ``x``) for ``k > HOPF``."""

    state_names = ("x", "scaled_y")
    parameter_names = ("k",)

    def _unscaled(self, x: np.ndarray, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray,
                                                                  np.ndarray]:
        u, v = x[0], x[1] / STATE_SCALE
        mu = (lam[0] - HOPF) / PARAMETER_SCALE
        return u, v, mu + A1 * (u * u + v * v)

    def rhs(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        u, v, h = self._unscaled(x, lam)
        rate = OMEGA * u + v * h
        return np.array([u * h - OMEGA * v, STATE_SCALE * ((rate + CANCELLED) - CANCELLED)])

    def jacobian(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        u, v, h = self._unscaled(x, lam)
        unscaled = np.array([[h + 2 * A1 * u * u, -OMEGA + 2 * A1 * u * v],
                             [OMEGA + 2 * A1 * u * v, h + 2 * A1 * v * v]])
        d = np.array([1.0, STATE_SCALE])
        return np.asarray(unscaled * d[:, None, None] / d[None, :, None])

    def parameter_jacobian(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        u, v, _ = self._unscaled(x, lam)
        return np.array([u, STATE_SCALE * v])[:, None, :] / PARAMETER_SCALE


def _first(growths: int, monkeypatch: pytest.MonkeyPatch) -> periodic.CycleBranch:
    monkeypatch.setattr(periodic, "START_GROWTHS", growths)
    start = HopfPoint(HOPF, np.zeros(2), OMEGA / (2 * np.pi))
    return continue_cycles(BadlyScaledNormalForm(), start, HOPF + 1.0,
                           CycleOptions(ntst=20, step=0.3, max_step=0.3, max_points=1))


def test_first_cycle_of_a_badly_scaled_field_starts_and_is_right(
        monkeypatch: pytest.MonkeyPatch) -> None:
    branch = _first(periodic.START_GROWTHS, monkeypatch)
    assert branch.points, branch.message
    cycle = branch.points[0]
    radius = cycle.orbit.amplitude[0]
    shift = cycle.parameter - HOPF
    # the parameter shift against the closed form G (-A1) r^2 (1.8e-3 here, against
    # Newton's noise ~1e-6 on it: 1e-2 relative is well above that, far below a wrong
    # branch); the period is exactly 2 pi / OMEGA on the normal form
    assert shift > 0.0
    assert shift == pytest.approx(PARAMETER_SCALE * -A1 * radius**2, rel=1e-2)
    assert cycle.orbit.period == pytest.approx(2 * np.pi / OMEGA, rel=1e-9)
    assert cycle.stable  # supercritical


def test_first_cycle_at_the_si_step_alone_fails_there(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without the grown first step the start fails, and says so (what the gear walk did)."""
    branch = _first(0, monkeypatch)
    assert branch.end_reason == START_FAILED
    assert "did not converge" in branch.message
