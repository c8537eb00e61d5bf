"""The jumping phenomenon: truncated delay series against Pade and the exact delay."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from lgdyn import ParameterError
from lgdyn.analysis.delay import SpuriousRootWarning, delay_study, exact_roots
from lgdyn.analysis.exact import newton_radius
from lgdyn.analysis.spectrum import spectrum
from lgdyn.io import load_config
from tests.conftest import somieski

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "schlippe_nlg.toml"


def test_series_adds_unstable_spurious_roots_while_pade_converges() -> None:
    # Seed 003, section 5 (Brosinger 1981): raising the series order makes roots
    # "jump" in.  On this gear orders 4 and up bring unstable roots the exact model
    # does not have, while the [n/n] Pade roots close on the exact ones (measured
    # 9e-4, 5e-6, 1e-8, 1e-11 for n = 1..4, then rounding).
    model = load_config(EXAMPLE).model
    with pytest.warns(SpuriousRootWarning):
        study = delay_study(model, 60.0, range(1, 9))
    ds = study.to_xarray()
    unstable = ds["unstable_spurious_series_roots"].values
    assert np.all(unstable[:3] == 0) and np.all(unstable[3:] > 0)
    assert ds["spurious_series_roots"].values[-1] > ds["spurious_series_roots"].values[1]
    error = ds["pade_critical_root_error"].values
    assert np.all(np.diff(error[:4]) < 0) and error[4] < 1e-12
    # Every exact root is a root of the exact quasi-polynomial (Newton's residual) and
    # the critical one is stable: the instability of the series is spurious.
    assert study.exact.real.max() < 0


def test_exact_roots_satisfy_the_quasi_polynomial_and_no_warning_for_low_orders() -> None:
    model = load_config(EXAMPLE).model
    with warnings.catch_warnings():
        warnings.simplefilter("error", SpuriousRootWarning)
        study = delay_study(model, 60.0, [1, 2, 3])
    again = exact_roots(model, 60.0, study.exact * (1 + 1e-6))
    for root in study.exact:
        assert np.min(np.abs(again - root)) < 1e-9 * abs(root)


def test_delay_study_needs_the_schlippe_tire() -> None:
    with pytest.raises(ParameterError, match="schlippe"):
        delay_study(somieski(), 60.0, [1, 2])
    with pytest.raises(ParameterError, match="orders"):
        delay_study(load_config(EXAMPLE).model, 60.0, [0])


def test_series_roots_match_within_their_own_error_estimate() -> None:
    # The order-1 series roots lie 1.0 % and 2.8 % from the exact ones, beyond the old
    # fixed 1e-2: they were counted spurious.  Each is matched within its Kantorovich
    # radius (2 |delta_1|; measured distance/|delta_1| = 1.00 and 1.12, so the estimate is
    # also not loose), and the spurious
    # roots of order 3 and up have no radius (Newton contracts by 0.5 to 1 per step).
    model = load_config(EXAMPLE).model
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SpuriousRootWarning)
        study = delay_study(model, 60.0, range(1, 6))
    counts = [study.spurious_taylor(i).size for i in range(5)]
    assert counts == [0, 0, 1, 2, 3]
    for i in range(2):
        roots, radius = study.taylor[i], study.taylor_radius[i]
        distance = np.array([np.min(np.abs(study.exact - r)) for r in roots])
        assert np.all(distance <= radius) and np.all(distance >= 0.4 * radius)
    assert np.all(np.isnan(study.taylor_radius[4][np.isin(study.taylor[4],
                                                          study.spurious_taylor(4))]))


def test_newton_radius_bounds_the_distance_to_a_root() -> None:
    # On a state-space gear (no delay) the roots are eigenvalues: a point moved off a root
    # by d has a radius between |d| and about 2 |d|; far from every root there is none.
    model = somieski()
    roots = spectrum(model.linearise(30.0))
    for root in roots:
        for offset in (1e-3, 1e-1 * (1 + 1j), 1.0):
            radius = newton_radius(model, 30.0, np.array([root + offset]))[0]
            assert abs(offset) * (1 - 1e-6) <= radius <= 2.5 * abs(offset)
    assert np.isnan(newton_radius(model, 30.0, np.array([1e6 + 1e6j]))[0])


def test_the_cached_characteristic_matrix_is_the_systems() -> None:
    # exact.py assembles the structure once per model and speed; it must be the matrix
    # of lgdyn.system.transfer.characteristic_matrix, including tire inertia.
    from lgdyn.analysis.exact import _Characteristic
    from lgdyn.system.transfer import characteristic_matrix

    model = load_config(EXAMPLE).model.with_values({"tire.tire_mass": 12.0,
                                                    "tire.tire_yaw_inertia": 0.4})
    s = np.array([0.0, 3.0 + 40.0j, -200.0 - 1.0j])
    np.testing.assert_allclose(_Characteristic(model, 45.0)(s),
                               characteristic_matrix(model, 45.0, s), rtol=1e-15, atol=0)
