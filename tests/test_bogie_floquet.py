"""The Floquet analysis about the truck's chatter orbit (``lgdyn.analysis.bogie``:
``magnus_monodromy``, ``chatter_orbit``, ``orbit_floquet``; docs/bogie_chatter.md, "A
parametric resonance?").

* **Mathieu's equation** ``y'' + (a - 2 q cos 2t) y = 0`` (period pi), against its
  characteristic values (``scipy.special.mathieu_a``, ``mathieu_b``): on the boundaries
  of the first tongue, ``a = b_1(q)`` and ``a = a_1(q)``, a solution is pi-antiperiodic,
  so the monodromy's trace is -2; on ``a = a_0(q)`` one is pi-periodic, trace +2 (2e-6
  with 100 Magnus steps at ``q = 1``: 1.0e-6 found; the error falls 16-fold per halved
  step, fourth order, checked from 50 steps); inside
  the tongue a multiplier lies outside the unit circle, outside it both lie on it (the
  determinant is 1: no damping).  A constant matrix gives ``expm(A T)`` (1e-12).
* **The chatter orbit** of the symmetric truck with Moreland's footprint spring: the
  orbit ``x_0 + A Re(v e^{i w t})`` solves the equations to first order in ``A``, so the
  residual ``x' - f(x)`` along it shrinks as ``A^2`` (halving ``A`` divides it by 4,
  within 2 %); at ``A = 0`` the multipliers are ``exp(s T)`` of the frozen roots
  (1e-10); at the Fig 11 run's amplitude the symmetric orbit keeps the sideways group
  apart (the monodromy's cross blocks below 1e-9 of its largest entry).
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import scipy.linalg
import scipy.special

from lgdyn.analysis.bogie import (
    chatter_orbit,
    halved_damping,
    magnus_monodromy,
    orbit_floquet,
)
from lgdyn.io.blocks import parse_general

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "bogie_chatter.toml"
MIDPOINT = 0.5 * 4.4704  # the 10 mph stop's midpoint [m/s]
MAGNUS_TOLERANCE = 2e-6


def _mathieu(a: float, q: float, steps: int = 100) -> np.ndarray:
    def jacobians(times: np.ndarray) -> np.ndarray:
        out = np.zeros((len(times), 2, 2))
        out[:, 0, 1] = 1.0
        out[:, 1, 0] = -(a - 2.0 * q * np.cos(2.0 * times))
        return out

    return magnus_monodromy(jacobians, np.pi, steps)


def test_magnus_monodromy_on_mathieus_equation() -> None:
    q = 1.0
    for value, trace in ((scipy.special.mathieu_b(1, q), -2.0),
                         (scipy.special.mathieu_a(1, q), -2.0),
                         (scipy.special.mathieu_a(0, q), 2.0)):
        phi = _mathieu(float(value), q)
        assert abs(np.trace(phi) - trace) < MAGNUS_TOLERANCE
        assert abs(np.linalg.det(phi) - 1.0) < MAGNUS_TOLERANCE
    a_0 = float(scipy.special.mathieu_a(0, q))
    coarse = abs(np.trace(_mathieu(a_0, q, 50)) - 2.0)
    assert 12.0 < coarse / abs(np.trace(_mathieu(a_0, q)) - 2.0) < 20.0
    # a trace-free exponent keeps the determinant 1 at any step: 25 steps suffice here
    inside = 0.5 * (scipy.special.mathieu_a(1, q) + scipy.special.mathieu_b(1, q))
    assert np.max(np.abs(np.linalg.eigvals(_mathieu(float(inside), q, 25)))) > 1.0 + 1e-3
    outside = scipy.special.mathieu_a(1, q) + 0.3
    assert np.max(np.abs(np.linalg.eigvals(_mathieu(float(outside), q, 25)))) \
        == pytest.approx(1.0, abs=MAGNUS_TOLERANCE)


def test_magnus_monodromy_of_a_constant_matrix() -> None:
    matrix = np.array([[-0.3, 2.0, 0.0], [-2.0, -0.1, 0.5], [0.0, 0.2, -4.0]])
    phi = magnus_monodromy(lambda times: np.broadcast_to(matrix, (len(times), 3, 3)), 1.7, 5)
    np.testing.assert_allclose(phi, scipy.linalg.expm(1.7 * matrix), rtol=0, atol=1e-12)


@pytest.fixture(scope="module")
def orbit() -> Any:
    data = tomllib.loads(EXAMPLE.read_text())
    for table in data["block"]:
        if table["name"] in ("forward_tire", "aft_tire"):
            table["type"] = "moreland_braking_footprint_tire"
            table["lateral_stiffness"] = 2.0e6
        if table["name"] == "gear":
            table["bending_coupling"] = 0.0
    model, _, _ = parse_general(data)
    return chatter_orbit(halved_damping(model, -0.007), MIDPOINT)


def test_the_chatter_orbit_solves_the_equations_to_first_order(orbit: Any) -> None:
    assert 6.5 < abs(orbit.eigenvalue.imag) / (2 * np.pi) < 8.0
    times = np.linspace(0.0, orbit.period, 9)[:-1]
    w = abs(orbit.eigenvalue.imag)
    sigma = orbit.eigenvalue.real

    def residual(amplitude: float) -> float:
        states = orbit.orbit(amplitude, times)
        # the orbit's own rate: the mode's ring, its slow decay sigma included
        ring = amplitude * np.real(orbit.vector[:, None] * (sigma + 1j * w)
                                   * np.exp(1j * w * times))
        f = orbit.evaluator.evaluate(0.0, states).derivatives[orbit.free]
        return float(np.max(np.abs(ring - f)) / np.max(np.abs(ring)))

    ratio = residual(2e-3) / residual(1e-3)
    assert ratio == pytest.approx(2.0, rel=0.02)  # relative residual ~ A: absolute ~ A^2


def test_floquet_multipliers_about_the_orbit(orbit: Any) -> None:
    frozen = orbit_floquet(orbit, 0.0, steps=8)
    expected = np.exp(np.linalg.eigvals(orbit.matrix) * orbit.period)
    for value in frozen.multipliers[np.abs(frozen.multipliers) > 1e-6]:
        assert np.min(np.abs(expected - value)) < 1e-10
    floquet = orbit_floquet(orbit, 2.92e-3, steps=48)
    chatter = floquet.least_stable(sideways=False)
    assert floquet.names[chatter] == "fore-aft"
    assert abs(floquet.multipliers[chatter]) == pytest.approx(
        np.exp(orbit.eigenvalue.real * orbit.period), rel=1e-4)
    side = floquet.least_stable(sideways=True)
    assert floquet.sideways[side] > 0.99 and abs(floquet.multipliers[side]) < 1.0
    assert floquet.depth == pytest.approx(2.92e-3 * abs(orbit.eigenvalue.imag) / MIDPOINT)


def test_the_symmetric_orbit_keeps_the_sideways_group_apart(orbit: Any) -> None:
    phi = magnus_monodromy(lambda times: orbit.jacobians(2.92e-3, times), orbit.period, 24)
    names = orbit.state_names
    sideways = [k for k, n in enumerate(names)
                if any(c in n for c in ("lateral", "roll", "yaw", "footprint"))]
    others = [k for k in range(len(names)) if k not in sideways]
    scale = np.max(np.abs(phi))
    assert np.max(np.abs(phi[np.ix_(sideways, others)])) < 1e-9 * scale
    assert np.max(np.abs(phi[np.ix_(others, sideways)])) < 1e-9 * scale
