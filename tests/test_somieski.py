"""Somieski (1997) nose gear: published eigenvalues and a closed-form critical speed.

Source: G. Somieski, Aerospace Science and Technology 1(8), 1997; values as
collected in shared/design/validation-cases.md.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from lgdyn import critical_speeds, eigen_analysis
from tests.conftest import somieski


def test_published_eigenvalues_at_80_m_s() -> None:
    # Published to three decimals: -318.685 and -0.678 +/- 337.343i (1/s), so the
    # tolerance is half a unit in the last printed digit.
    result = eigen_analysis(somieski(), 80.0)
    published = np.array([-0.678 + 337.343j, -0.678 - 337.343j, -318.685])
    assert result.eigenvalues == pytest.approx(published, abs=5e-4)
    assert result.state_names == ("gear.yaw", "gear.yaw_rate", "tire.deflection")
    assert result.stable


def hurwitz(speed: float, damping: float) -> float:
    """a2 a1 - a0 of the monic cubic of Somieski's linear model.

    With c = c_psi + kappa/V, Q = e C_Fa + C_Ma and x = (psi, psi', lambda):
    s^3 + (c + V/sigma) s^2 + (c V/sigma + Q (e - a)/sigma + k) s + V (k + Q)/sigma.
    """
    k, e, a, sigma, kappa = 1.0e5, 0.1, 0.1, 0.3, 270.0
    q = e * 180000.0 + 18000.0
    c = damping + kappa / speed
    a2 = c + speed / sigma
    a1 = c * speed / sigma + q * (e - a) / sigma + k
    a0 = speed * (k + q) / sigma
    return a2 * a1 - a0


def test_undamped_critical_speed_matches_hurwitz_root() -> None:
    # An independent method: Brent on the closed-form Hurwitz determinant.
    exact = brentq(hurwitz, 1.0, 100.0, args=(0.0,), xtol=1e-14, rtol=1e-14)
    result = critical_speeds(somieski(torsional_damping=0.0), 1.0, 100.0)
    assert len(result.crossings) == 1
    crossing = result.crossings[0]
    assert crossing.direction == "destabilising"
    assert crossing.speed == pytest.approx(exact, rel=1e-6)
    assert result.eigen_solves < 200


def test_nominal_damper_is_stable_throughout() -> None:
    result = critical_speeds(somieski(), 1.0, 100.0)
    assert result.crossings == ()
    assert result.stable_at_start
    # Routh-Hurwitz of the closed-form cubic, an independent verdict at each speed: it
    # must be stable (a2 a1 > a0) where lgdyn's roots all decay, and lgdyn's must decay.
    for v in np.linspace(1.0, 100.0, 50):
        growth = eigen_analysis(somieski(), v).eigenvalues.real.max()
        assert hurwitz(v, 50.0) > 0 and growth < 0, (v, growth)
    # and the verdicts agree where the undamped gear is unstable (above 15.26 m/s)
    for v in (10.0, 20.0, 60.0):
        growth = eigen_analysis(somieski(torsional_damping=0.0), v).eigenvalues.real.max()
        assert (hurwitz(v, 0.0) > 0) == (growth < 0), (v, growth)
