"""Cycle-fold curves in two parameters (issue 12 item 3), on the Hopf normal form with a
quintic term, whose fold curve is known in closed form.

``r' = r (mu + b r^2 - r^4)``, ``theta' = omega``: for ``b > 0`` the Hopf point at
``mu = 0`` is subcritical and the cycles ``mu = -b r^2 + r^4`` turn back at the cycle
fold ``mu = -b^2/4``, ``r^2 = b/2`` (inner cycles unstable, outer stable).  On 20
intervals of degree 4 the circle is collocated to ~1e-11, so the curve is held to
1e-8 (the issue's figure).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from lgdyn.analysis.continuation.cycle_fold import (
    REACHED_END,
    CycleFoldOptions,
    cycle_fold_curve,
)
from lgdyn.analysis.continuation.periodic import CycleOptions, continue_cycles
from lgdyn.core.errors import ParameterError


@dataclass(frozen=True)
class HopfPoint:
    """What continue_cycles reads of a located Hopf point."""

    parameter: tuple[float, float]
    state: np.ndarray
    frequency_hz: float | None


class QuinticNormalForm:
    """``r' = r (mu + b r^2 - r^4)``, ``theta' = omega`` in Cartesian form; parameters
    ``(mu, b)``."""

    state_names = ("x", "y")
    parameter_names = ("mu", "b")

    def __init__(self, omega: float) -> None:
        self.omega = omega

    def rhs(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        r2 = x[0] ** 2 + x[1] ** 2
        h = lam[0] + lam[1] * r2 - r2**2
        return np.array([x[0] * h - self.omega * x[1], self.omega * x[0] + x[1] * h])

    def jacobian(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        r2 = x[0] ** 2 + x[1] ** 2
        h = lam[0] + lam[1] * r2 - r2**2
        dh = lam[1] - 2.0 * r2
        X, Y = x
        return np.array([[h + 2 * X * X * dh, -self.omega + 2 * X * Y * dh],
                         [self.omega + 2 * X * Y * dh, h + 2 * Y * Y * dh]])

    def parameter_jacobian(self, x: np.ndarray, lam: np.ndarray) -> np.ndarray:
        r2 = x[0] ** 2 + x[1] ** 2
        return np.stack([x, x * r2], axis=1)


@pytest.fixture(scope="module")
def fold_start():
    """The cycle branch at b = 0.8 from the subcritical Hopf point, and its located fold."""
    field = QuinticNormalForm(1.5)
    branch = continue_cycles(field, HopfPoint((0.0, 0.8), np.zeros(2), None), 0.2,
                             CycleOptions(ntst=20, step=1e-2, max_step=0.05))
    (fold,) = [b for b in branch.bifurcations if b.type == "cycle_fold"]
    return field, fold


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_cycle_fold_curve_is_mu_equal_minus_b_squared_over_four(fold_start, direction):
    field, fold = fold_start
    box = ((-0.5, 0.2), (0.4, 1.2))
    curve = cycle_fold_curve(field, fold.point.orbit, *box, direction=direction,
                             options=CycleFoldOptions(step=0.02, max_step=0.1))
    assert curve.kind == "cycle_fold_curve" and curve.end == REACHED_END
    parameters = curve.parameters
    mu, b = parameters[:, 0], parameters[:, 1]
    assert len(mu) >= 5
    # it runs from b = 0.8 to the face it is heading for, and lies exactly on it
    assert b[0] == pytest.approx(0.8, abs=1e-12)
    assert b[-1] == pytest.approx(1.2 if direction > 0 else 0.4, abs=1e-12)
    assert np.all(np.sign(np.diff(b)) == direction)
    np.testing.assert_allclose(mu, -b**2 / 4, rtol=0, atol=1e-8)
    amplitude = np.array([p.amplitude["x"] for p in curve.points])
    np.testing.assert_allclose(amplitude, np.sqrt(b / 2), rtol=1e-6)
    np.testing.assert_allclose([p.period for p in curve.points], 2 * np.pi / 1.5, rtol=1e-9)
    # the fold joins a stable and an unstable cycle: no other multiplier outside
    assert all(p.stable for p in curve.points)


def test_cycle_fold_curve_needs_two_parameters(fold_start):
    _, fold = fold_start

    class OneParameter(QuinticNormalForm):
        parameter_names = ("mu",)

    with pytest.raises(ParameterError, match="two parameters"):
        cycle_fold_curve(OneParameter(1.5), fold.point.orbit, (-0.5, 0.2), (0.4, 1.2))


def _point(parameter, stable):
    from lgdyn.analysis.continuation.branch import BranchPoint

    return BranchPoint(parameter, np.zeros(1), {"a": 0.0}, None, stable, np.zeros(1))


def test_two_parameter_diagram_hatches_the_hysteretic_band():
    """Hopf curve at speed = 0.6 + 0.2 d, cycle-fold curve at 0.2 + 0.2 d over the unit
    box, the cycles (at d = 0) between them: the band between the curves is hatched, the
    stable region left of the fold and the unstable one right of the Hopf curve are not."""
    from matplotlib.contour import ContourSet

    from lgdyn.analysis.continuation.branch import Bifurcation, Branch, ContinuationResult
    from lgdyn.plotting.continuation import two_parameter_diagram

    d = np.linspace(0.0, 1.0, 6)
    equilibrium = Branch("equilibrium", ("speed",),
                         tuple(_point(v, v < 0.6) for v in np.linspace(0, 1, 11)))
    hopf = Branch("hopf_curve", ("speed", "d"), tuple(_point((0.6 + 0.2 * x, x), True)
                                                      for x in d))
    cycles = Branch("periodic", ("speed",), tuple(_point(v, v > 0.3)
                                                  for v in np.linspace(0.58, 0.25, 5)))
    folds = Branch("cycle_fold_curve", ("speed", "d"), tuple(_point((0.2 + 0.2 * x, x), True)
                                                             for x in d))
    result = ContinuationResult(
        (equilibrium, hopf, cycles, folds),
        (Bifurcation("hopf", (0.6, 0.0), 0, 1.0, np.zeros(1)),
         Bifurcation("cycle_fold", (0.2, 0.0), 2)), ("a",))
    ax = two_parameter_diagram(result, ((0.0, 1.0), (0.0, 1.0)))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(label.startswith("hysteretic") for label in labels)
    assert "cycle-fold curve" in labels
    (band,) = [c for c in ax.collections if isinstance(c, ContourSet)]
    paths = band.get_paths()
    inside = any(p.contains_point((0.5, 0.5)) for p in paths)       # between the curves
    left = any(p.contains_point((0.1, 0.5)) for p in paths)         # straight running only
    right = any(p.contains_point((0.95, 0.3)) for p in paths)       # unstable
    assert inside and not left and not right
