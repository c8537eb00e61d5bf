"""docs/seed001_tables.md: the gears built from seed 001's data and the closed form behind them."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from lgdyn.analysis.critical_damping import critical_damping
from lgdyn.io import load_config

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("seed001_tables",
                                              ROOT / "docs" / "seed001_tables.py")
assert _spec is not None and _spec.loader is not None
tables = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(tables)


def test_neutral_damping_closed_form_is_lgdyns() -> None:
    # The Hurwitz closed form that explains the trends (docs/seed001_tables.md) against
    # lgdyn's critical damping for zeta = 0, on both gears and Somieski's (without its
    # tread-width moment), at speeds on both sides of V_0.
    somieski = load_config(ROOT / "examples" / "somieski_nlg.toml").model.with_values(
        {"tire.tread_width_moment": 0.0})
    for model in (tables.locked_gear(), tables.castoring_gear(), somieski):
        bare = model.with_values({"gear.torsional_damping": 0.0})
        speeds = np.array([10.0, 40.0, 150.0])
        found = critical_damping(bare, "gear.torsional_damping", speeds,
                                 target_damping_ratio=0.0)
        for speed, point in zip(speeds, found.points, strict=True):
            assert point.critical_value == pytest.approx(tables.neutral_damping(bare, speed),
                                                         rel=1e-7)


def test_regimes_and_the_high_speed_asymptote() -> None:
    # V_0 = sigma sqrt((k + K_t (e - a))/I): 70.2 m/s for the locked gear, 94.9 m/s for
    # Somieski's, none for the castoring gear (k = 0, e < a).  Far above V_0 the neutral
    # damping falls like C_Falpha (e + t)(sigma - e + a)/V.
    assert tables.regime_speed(tables.locked_gear()) == pytest.approx(70.23, abs=0.01)
    somieski = load_config(ROOT / "examples" / "somieski_nlg.toml").model
    assert tables.regime_speed(somieski) == pytest.approx(94.87, abs=0.01)
    castoring = tables.castoring_gear()
    assert math.isnan(tables.regime_speed(castoring))
    asymptote = 8e5 * (0.05 + 0.12264) * (0.24342 - 0.05 + 0.1)
    for speed in (1e3, 1e4):
        assert tables.neutral_damping(castoring, speed) * speed == pytest.approx(
            asymptote, rel=50.0 / speed)


def test_castoring_gear_needs_no_damper_above_42_mps() -> None:
    # The gear's own damping is set so that seed 001's criterion holds at 42 m/s without
    # a damper; below, the damper's share falls with speed (611 N m s/rad at 10 m/s, 10.1
    # at 40 m/s), the shape of seed 001's Fig 11.
    model = tables.castoring_gear()
    own = float(model.value("gear.torsional_damping"))
    damper = tables.damper_critical(model, own, np.array([10.0, 25.0, 40.0, 42.0, 50.0]))
    assert damper[:3] == pytest.approx([611.3, 128.8, 10.1], abs=0.1)
    assert np.all(np.diff(damper[:4]) < 0) and damper[3] < 0.01 and damper[4] == 0.0


def test_the_quoted_ratios() -> None:
    # The 10 and 40 m/s rows of the page's tables (factors 0.8, 0.9, 1.1, 1.2).
    speeds = np.array([10.0, 40.0])
    locked, castoring = tables.locked_gear(), tables.castoring_gear()
    own = float(castoring.value("gear.torsional_damping"))
    expected = {
        (0, "tire.aligning_stiffness"): [[0.89, 0.94, 1.06, 1.12], [0.88, 0.94, 1.06, 1.12]],
        (0, "tire.relaxation_length"): [[1.25, 1.10, 0.92, 0.86], [1.11, 1.06, 0.95, 0.90]],
        (1, "tire.aligning_stiffness"): [[0.77, 0.89, 1.11, 1.23], [0.00, 0.00, 3.47, 5.89]],
        (1, "tire.relaxation_length"): [[0.95, 0.98, 1.02, 1.05], [0.00, 0.22, 1.69, 2.31]],
    }
    for (gear, path), rows in expected.items():
        model, inherent = (locked, 0.0) if gear == 0 else (castoring, own)
        table = tables.ratio_table(model, inherent, path, speeds)
        np.testing.assert_allclose(table.T, rows, atol=0.0051)
