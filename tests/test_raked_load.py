"""The load-dependent stretched-string tire (``load_relaxation``) on the raked nose gear
(examples/raked_nlg_load.toml), for the (speed, vertical load) stability map.

Each test holds the block against a calculation of its own: its load laws written out
here in closed form, and the raked gear on the library's ``relaxation`` tire with those
values at one load (the gear's own ``vertical_load`` set to the same load, where the
load tire drives it through the port instead).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lgdyn.cli.main import main
from lgdyn.components.tires.load_relaxation import LoadRelaxation
from lgdyn.core.errors import ParameterError
from lgdyn.io.config import load_config

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
LOAD = str(EXAMPLES / "raked_nlg_load.toml")
RAKED = str(EXAMPLES / "raked_nlg.toml")
#: The example's tire values (examples/raked_nlg_load.toml).
COEFFICIENT, PEAK, LATERAL, RADIUS, VERTICAL, TRAIL, TREAD = (
    25.0, 18000.0, 6e5, 0.3, 524558.0, 1.0, 0.03)
#: Rounding: roots of a 5x5 matrix whose entries are products of a few parameters agree
#: to ~1e-13 of |s|; 1e-9 leaves four decades.
ROOT_TOLERANCE = 1e-9


def _closed_form(load: float) -> dict[str, float]:
    """The load laws of the module docstring, written out independently: the Magic
    Formula's sine form of the cornering stiffness, the chord of the deflected circle."""
    cornering = 0.5 * COEFFICIENT * PEAK * np.sin(2.0 * np.arctan(load / PEAK))
    deflection = load / VERTICAL
    half = np.sqrt(RADIUS**2 - (RADIUS - deflection) ** 2)
    return {"cornering_stiffness": cornering, "relaxation_length": cornering / LATERAL,
            "half_contact_length": half, "aligning_stiffness": TRAIL * half * cornering,
            "tread_width_moment": TREAD * load}


def _roots(path: str, speed: float, overrides: list[str]) -> np.ndarray:
    system = load_config(path, overrides).model.linearise(speed)  # type: ignore[union-attr]
    roots = np.linalg.eigvals(np.asarray(system.matrix))
    return roots[np.lexsort((roots.imag, roots.real))]


@pytest.mark.parametrize("load", [1000.0, 9000.0, 18000.0, 40000.0])
def test_the_coefficients_follow_the_closed_forms(load: float) -> None:
    """``coefficients()`` (the rational form ``c F_z/(1 + (F_z/F_p)^2)``, the chord
    ``sqrt(2 R delta - delta^2)``) against the sine form and the circle's geometry, 1e-12;
    at the peak load the cornering stiffness is ``c F_p/2``."""
    tire = LoadRelaxation(vertical_load=load, cornering_coefficient=COEFFICIENT,
                          peak_load=PEAK, lateral_stiffness=LATERAL, unloaded_radius=RADIUS,
                          vertical_stiffness=VERTICAL, trail_ratio=TRAIL,
                          tread_width_coefficient=TREAD)
    got = tire.coefficients()
    for key, value in _closed_form(load).items():
        assert float(got[key]) == pytest.approx(value, rel=1e-12), key
    if load == PEAK:
        assert float(got["cornering_stiffness"]) == pytest.approx(COEFFICIENT * PEAK / 2,
                                                                  rel=1e-14)


@pytest.mark.parametrize("load", [3000.0, 9000.0, 30000.0])
@pytest.mark.parametrize("speed", [5.0, 80.0])
def test_at_one_load_the_gear_is_the_raked_gear_on_the_relaxation_tire(load: float,
                                                                      speed: float) -> None:
    """The gear on the load tire at ``F_z`` (which drives the port's ``fz``) has the roots
    of examples/raked_nlg.toml with the gear's ``vertical_load = F_z`` and the relaxation
    tire's values from the closed forms, to 1e-9: the laws, and the load reaching the
    weight term through the port, both enter."""
    values = _closed_form(load)
    ours = _roots(LOAD, speed, [f"tire.vertical_load={load}"])
    reference = _roots(RAKED, speed, [f"gear.vertical_load={load}",
                                      *(f"tire.{k}={float(v)!r}" for k, v in values.items())])
    assert np.abs(ours - reference).max() <= ROOT_TOLERANCE * np.abs(reference).max()


def test_the_weight_term_comes_through_the_port() -> None:
    """The same gear with the load tire's ``fz`` cut off (the load tire at 9000 N against
    the relaxation tire at 9000 N's values but the gear's ``vertical_load`` 0) differs:
    the previous test would pass without the weight term only if it were negligible."""
    values = _closed_form(9000.0)
    ours = _roots(LOAD, 80.0, [])
    unloaded = _roots(RAKED, 80.0, ["gear.vertical_load=0",
                                    *(f"tire.{k}={float(v)!r}" for k, v in values.items())])
    assert np.abs(ours - unloaded).max() > 1e-6 * np.abs(unloaded).max()


def test_the_load_moves_the_torsional_boundary() -> None:
    """With Somieski's damper, at 80 m/s: stable at 5 kN, torsional shimmy at 20 kN
    (the map of docs/raked_nlg.md; its boundary lies near 9.5 kN at this speed)."""
    light = _roots(LOAD, 80.0, ["tire.vertical_load=5000"])
    heavy = _roots(LOAD, 80.0, ["tire.vertical_load=20000"])
    assert light.real.max() < 0.0
    unstable = heavy[heavy.real > 0.0]
    assert unstable.size == 2 and 45.0 < abs(unstable[0].imag) / (2 * np.pi) < 60.0


def test_a_load_beyond_the_diameter_is_refused() -> None:
    with pytest.raises(ParameterError, match="vertical_load"):
        LoadRelaxation(vertical_load=4e5, cornering_coefficient=COEFFICIENT, peak_load=PEAK,
                       lateral_stiffness=LATERAL, unloaded_radius=RADIUS,
                       vertical_stiffness=VERTICAL)


@pytest.mark.parametrize("setting", ["tire.vertical_load=-1 N", "tire.peak_load=0 N",
                                     "tire.lateral_stiffnes=1"])
def test_bad_keys_give_one_line_and_exit_2(capsys: pytest.CaptureFixture[str],
                                           setting: str) -> None:
    assert main(["eig", LOAD, "--set", setting]) == 2
    error = capsys.readouterr().err.strip()
    assert "\n" not in error and setting.split("=")[0].split(".")[1] in error
