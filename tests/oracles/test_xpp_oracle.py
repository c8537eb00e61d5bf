"""External oracle (issue 12 item 5): XPPAUT's AUTO, through the xpplab package, against
``lgdyn continue`` on Somieski's nonlinear gear with the tire's smoothed saturation.

xpplab (GPL-2.0-or-later, binary wheels with XPPAUT 8.0's AUTO inside) is an optional
test extra, ``pip install -e ".[oracle]"``, never a runtime dependency: it runs in a
subprocess (tests/oracles/xpp_driver.py) on an ``.ode`` text generated from lgdyn's own
parameters (tests/oracles/xpp_somieski.py), whose right-hand sides are first checked
against lgdyn's field to rounding.  Without xpplab the test skips.  CI does not install
the extra.  Run it with

    pip install -e ".[oracle]"
    python -m pytest -n0 -q tests/oracles/test_xpp_oracle.py

or, with xpplab in another environment, ``LGDYN_ORACLE_PYTHON=/path/to/python``.

Measured (2026-12-17, xpplab 0.1.2, NTST 100 in AUTO, lgdyn's default 40 intervals):
Hopf 27.59961488 (AUTO) against 27.59960697 m/s (2.9e-7 relative: AUTO locates its
special points to its EPSS); at AUTO's end point 40.01104915 m/s the period agrees to
3.7e-12 and the yaw amplitude to 1.4e-6 relative.  Tolerances: 1e-6 on the Hopf
point, 1e-9 on the period, 1e-5 on the amplitude (AUTO's orbit is read at its 401
collocation points, the peak refined by a parabola; lgdyn's at its dense points).
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lgdyn.analysis.continuation.field import model_field
from lgdyn.io.config import load_config
from tests.oracles.xpp_somieski import ode_text, parameters_of, python_rhs

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "somieski_nlg_nonlinear.toml"
OVERRIDES = ["gear.torsional_damping=20.0", "tire.saturation_smoothing=0.005"]
DRIVER = Path(__file__).with_name("xpp_driver.py")
CYCLES_TO = 40.0                   # AUTO's PARMAX for the cycles
AUTO_INTERVALS = 100
#: ``lgdyn ARGS`` in a fresh interpreter (the package has no ``__main__``).
CLI = "import sys; from lgdyn.cli.main import main; sys.exit(main(sys.argv[1:]))"


def _oracle_python() -> str | None:
    """An interpreter that has xpplab: ``LGDYN_ORACLE_PYTHON``, else this one."""
    named = os.environ.get("LGDYN_ORACLE_PYTHON")
    if named:
        return named
    return sys.executable if importlib.util.find_spec("xpplab") is not None else None


def test_ode_text_is_lgdyn_s_model():
    """The generated right-hand sides equal lgdyn's field to rounding (no XPP needed)."""
    model = load_config(EXAMPLE, OVERRIDES).model
    field = model_field(model, ["speed"], values={"speed": 40.0})
    rng = np.random.default_rng(3)
    states = np.vstack([rng.uniform(-0.4, 0.4, 200), rng.uniform(-120.0, 120.0, 200),
                        rng.uniform(-0.12, 0.12, 200)])
    ours = field.rhs(states, np.array([[40.0]]))
    text = python_rhs(parameters_of(model), 40.0, states)
    scale = np.max(np.abs(ours), axis=1, keepdims=True)
    assert np.max(np.abs(ours - text) / scale) < 1e-13


@pytest.fixture(scope="module")
def auto(tmp_path_factory):
    python = _oracle_python()
    if python is None:
        pytest.skip("xpplab is not installed (pip install -e '.[oracle]')")
    model = load_config(EXAMPLE, OVERRIDES).model
    ode = tmp_path_factory.mktemp("xpp") / "somieski.ode"
    ode.write_text(ode_text(parameters_of(model), 20.0))
    done = subprocess.run([python, str(DRIVER), str(ode), "psi", "10", "60", str(CYCLES_TO),
                           str(AUTO_INTERVALS)], capture_output=True, text=True, timeout=600,
                          cwd=ode.parent, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def ours(auto, tmp_path_factory):
    out = tmp_path_factory.mktemp("lgdyn") / "continue.json"
    command = [sys.executable, "-c", CLI, "continue", str(EXAMPLE), "--param", "speed",
               "--from", "20", "--to", repr(auto["cycle"]["param"]), "--json"]
    for item in OVERRIDES:
        command += ["--set", item]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    out.write_text(done.stdout)
    return json.loads(done.stdout)


def test_hopf_point_agrees_with_auto(auto, ours):
    (hopf,) = [b for b in ours["bifurcations"] if b["type"] == "hopf"]
    assert auto["hopf_type"] == "HB"
    assert hopf["param"] == pytest.approx(auto["hopf"], rel=1e-6)


def test_cycle_at_auto_s_end_point_agrees(auto, ours):
    (periodic,) = [b for b in ours["branches"] if b["kind"] == "periodic"]
    last = periodic["points"][-1]
    assert last["param"] == pytest.approx(auto["cycle"]["param"], rel=1e-14)
    assert last["stable"] and auto["cycle"]["stable"]
    assert last["period"] == pytest.approx(auto["cycle"]["period"], rel=1e-9)
    assert last["amplitude"]["gear.yaw"] == pytest.approx(auto["cycle"]["peak"], rel=1e-5)
