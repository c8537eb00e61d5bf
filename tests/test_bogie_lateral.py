"""The truck tire pair's asymmetries and Moreland's footprint spring (docs/bogie_chatter.md,
"Fig 11's lateral mix"), against closed forms and the stateless block.

* ``toe_angle``, ``friction_split`` and ``cornering_drag_reduction`` of
  ``moreland_braking_tire``: the steady side force of a toe, the yaw moment of a split
  friction and the ellipse's side force, each by its closed form (1e-12: the same
  arithmetic in another order); all zero by default, which leaves the seed's law.
* ``moreland_braking_footprint_tire``: the footprint's lag root ``-V C K_1`` and side
  force ``2 K_1 Delta`` (complex step, 1e-12); with the stiffest footprint spring the
  parameter accepts (1e12 N/m) the example's roots below 60 Hz equal the stateless
  block's (the spring in series with the tread's damper ``1/(C V)`` moves them by about
  ``omega C V / K_1`` and ``k_y / K_1``, both a few 1e-6 at 40 Hz; 6e-7 found; tolerance
  1e-5), and with a K_1 of 1e6 N/m the chatter mode at 10 mph carries more lateral
  motion than without (the lateral mode comes down from 36 Hz, docs/bogie_chatter.md).
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from lgdyn.analysis.bogie import halved_damping, modes_at
from lgdyn.components.tires.moreland_braking import (
    MorelandBrakingFootprintTire,
    footprint_derivatives,
    footprint_outputs,
    moreland_braking_outputs,
)
from lgdyn.io.blocks import parse_general
from lgdyn.system.records import record

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "bogie_chatter.toml"
TIRES = ("forward_tire", "aft_tire")
SPEED = 50.0
STOP_SPEED = 4.4704


def _model(lateral_stiffness: float | None = None) -> Any:
    data = tomllib.loads(EXAMPLE.read_text())
    for table in data["block"]:
        if lateral_stiffness is not None and table["name"] in TIRES:
            table["type"] = "moreland_braking_footprint_tire"
            table["lateral_stiffness"] = lateral_stiffness
    model, _, _ = parse_general(data)
    return model


@pytest.fixture(scope="module")
def example() -> Any:
    return _model()


def _inputs(**values: float) -> Any:
    base = {"contact_vx": SPEED, "contact_vy": 0.0, "contact_yaw": 0.0, "contact_yaw_rate": 0.0,
            "contact_camber": 0.0, "contact_camber_rate": 0.0, "spin_rate": SPEED / 0.59}
    base.update(values)
    return record(tuple(base), tuple(np.asarray(v, dtype=complex) for v in base.values()))


def _parameters(model: Any, **changes: float) -> Any:
    values = model.blocks["forward_tire"].parameter_values() | changes
    return record(tuple(values), tuple(values.values()))


def _states(deflection: complex) -> Any:
    return record(("footprint_deflection",), (np.asarray(deflection, dtype=complex),))


def test_the_asymmetries_closed_forms(example: Any) -> None:
    """Free rolling (``s = 0``): a toe ``psi_0`` gives ``2 S tanh(psi_0/(C S))``,
    ``S = mu_psi_m F_z``, and the aligning moment ``-2 mu_1 psi_0``.  At 5 % slip a split
    ``e`` gives the yaw moment ``t/2 (D(1+e) - D(1-e))``, ``D(f) = f mu_x F_z
    tanh(C_w s/(f mu_x F_z))``; the ellipse in force (``w = 1``) the side force
    ``2 sqrt(1 - (D/(mu_x F_z))^2) S tanh(psi_0/(C S))``; the defaults change nothing."""
    p = _parameters(example)
    q = {k: float(np.real(getattr(p, k))) for k in (
        "yaw_coefficient", "lateral_friction_peak", "vertical_load", "torsional_stiffness",
        "friction_limit", "slip_stiffness", "tire_spacing", "rolling_radius")}
    toe = np.radians(1.0)
    side_cap = q["lateral_friction_peak"] * q["vertical_load"]
    free = side_cap * np.tanh(toe / (q["yaw_coefficient"] * side_cap))
    out = moreland_braking_outputs(0.0, None, _inputs(), _parameters(example, toe_angle=toe))
    assert out[1].real == pytest.approx(2.0 * free, rel=1e-12)
    assert out[4].real == pytest.approx(-2.0 * q["torsional_stiffness"] * toe, rel=1e-12)
    slip = 0.05
    braked = _inputs(spin_rate=SPEED * (1.0 - slip) / q["rolling_radius"])

    def drag(factor: float) -> float:
        cap = factor * q["friction_limit"] * q["vertical_load"]
        return float(cap * np.tanh(q["slip_stiffness"] * slip / cap))

    split = 0.25
    out = moreland_braking_outputs(0.0, None, braked, _parameters(example, friction_split=split))
    assert out[4].real == pytest.approx(
        0.5 * q["tire_spacing"] * (drag(1.0 + split) - drag(1.0 - split)), rel=1e-12)
    assert out[0].real == pytest.approx(-(drag(1.0 + split) + drag(1.0 - split)), rel=1e-12)
    out = moreland_braking_outputs(0.0, None, braked,
                                   _parameters(example, toe_angle=toe,
                                               cornering_drag_reduction=1.0))
    used = drag(1.0) / (q["friction_limit"] * q["vertical_load"])
    assert out[1].real == pytest.approx(2.0 * np.sqrt(1.0 - used**2) * free, rel=1e-12)
    default = moreland_braking_outputs(0.0, None, braked, _parameters(example))
    explicit = moreland_braking_outputs(0.0, None, braked, _parameters(
        example, toe_angle=0.0, friction_split=0.0, cornering_drag_reduction=0.0))
    assert [complex(v) for v in default] == [complex(v) for v in explicit]


def test_the_footprint_closed_forms() -> None:
    """``d Delta'/d Delta = -V C K_1`` (the lag of relaxation length ``1/(C K_1)``),
    ``d Delta'/d v_y = -1``, the pair's side force ``2 K_1 Delta``; the drag and loads are
    the stateless block's (same inputs, no deflection)."""
    k_1 = 1.5e6
    model = _model(k_1)
    assert isinstance(model.blocks["forward_tire"], MorelandBrakingFootprintTire)
    p = _parameters(model)
    c = float(np.real(p.yaw_coefficient))
    h = 1e-30
    rate = footprint_derivatives(0.0, _states(1j * h), _inputs(), p)[0]
    assert rate.imag / h == pytest.approx(-SPEED * c * k_1, rel=1e-12)
    rate = footprint_derivatives(0.0, _states(0.0), _inputs(contact_vy=1j * h), p)[0]
    assert rate.imag / h == pytest.approx(-1.0, rel=1e-12)
    out = footprint_outputs(0.0, _states(1j * h), _inputs(), p)
    assert out[1].imag / h == pytest.approx(2.0 * k_1, rel=1e-12)
    braked = _inputs(spin_rate=SPEED * 0.96 / 0.59)
    stateless = moreland_braking_outputs(0.0, None, braked, _parameters(_model()))
    footprint = footprint_outputs(0.0, _states(0.0), braked, p)
    for k in (0, 2, 5, 6, 7):
        assert footprint[k].real == pytest.approx(stateless[k].real, rel=1e-14)


def test_a_stiff_footprint_is_the_stateless_law(example: Any) -> None:
    """K_1 = 1e12 N/m: the roots under 60 Hz at the braking point equal the stateless
    block's to 1e-5 (module docstring)."""
    def low(model: Any) -> np.ndarray:
        return np.array(sorted((m.eigenvalue for m in modes_at(model, SPEED)
                                if m.frequency_hz < 60.0), key=lambda v: v.imag))

    stateless, stiff = low(example), low(_model(1e12))
    assert stiff.size == stateless.size >= 4
    gap = np.max(np.abs(stiff - stateless) / np.abs(stateless))
    assert gap < 1e-5, gap


def test_the_footprint_spring_brings_the_lateral_mode_down(example: Any) -> None:
    """At 10 mph under Fig 11's conditions the stateless law's lowest sideways mode lies
    near 36 Hz and the chatter's |y/x| below 0.01; with K_1 = 1e6 N/m it lies between 9 and
    14 Hz and |y/x| is more than 5 times larger (docs/bogie_chatter.md's table)."""
    def mix(model: Any) -> tuple[float, float]:
        modes = modes_at(halved_damping(model, -0.007), STOP_SPEED)
        chatter = next(m for m in modes if 5.0 < m.frequency_hz < 10.0
                       and m.name == "fore-aft")
        sideways = min(m.frequency_hz for m in modes if m.name in ("lateral", "roll", "yaw"))
        return abs(chatter.shape["lateral"] / chatter.shape["fore_aft"]), sideways

    ratio, frequency = mix(example)
    assert 30.0 < frequency < 40.0 and ratio < 0.01
    soft_ratio, soft_frequency = mix(_model(1e6))
    assert 9.0 < soft_frequency < 14.0 and soft_ratio > 5.0 * ratio
