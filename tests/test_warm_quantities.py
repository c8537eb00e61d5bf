"""pint's conversions kept on disk (io/quantities.ConversionCache): the same floats, no pint.

A warm configuration load must not import pint (its import and registry cost about 1.3 s
of CPU in every command), and every value must be pint's own float to the last bit.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from lgdyn.core.errors import ParameterError
from lgdyn.io import quantities

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "somieski_nlg_nonlinear.toml"
TEXTS = [("3 deg", "rad"), ("80 kn", "m/s"), ("45000 lb*ft^2", "kg*m^2"), ("2.5 in", "m"),
         ("-12.5 degC", "K"), ("1e3 lbf", "N")]


@pytest.fixture
def cache_directory(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("LGDYN_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv(quantities.ConversionCache.VARIABLE, raising=False)
    monkeypatch.setattr(quantities, "CONVERSIONS", quantities.ConversionCache())
    return tmp_path


def test_kept_conversions_are_pints_floats_to_the_last_bit(cache_directory: Path) -> None:
    first = [quantities.parse_quantity(text, unit, "k") for text, unit in TEXTS]
    files = list(cache_directory.glob("quantities-pint-*.json"))
    assert len(files) == 1
    # a new process's cache (a new table read from the file) gives the same floats
    quantities.CONVERSIONS = quantities.ConversionCache()
    again = [quantities.parse_quantity(text, unit, "k") for text, unit in TEXTS]
    assert again == first
    assert all(quantities.CONVERSIONS.get(*quantities._NUMBER.match(text).groups(), unit)
               is not None for text, unit in TEXTS)  # type: ignore[union-attr]
    # pint itself, uncached: bit for bit
    direct = [quantities._convert(*quantities._NUMBER.match(text).groups(), unit, text, "k")
              for text, unit in TEXTS]  # type: ignore[union-attr]
    assert [v.hex() for v in direct] == [v.hex() for v in first]


def test_what_pint_refuses_is_refused_again_and_never_kept(cache_directory: Path) -> None:
    for _ in range(2):
        with pytest.raises(ParameterError, match="cannot be converted"):
            quantities.parse_quantity("3 kg", "m", "gear.length")
        with pytest.raises(ParameterError, match="unknown unit"):
            quantities.parse_quantity("3 furlongz", "m", "gear.length")
    table = quantities.CONVERSIONS._load()
    assert not any("kg" in key or "furlongz" in key for key in table)


def test_a_damaged_file_is_ignored_and_replaced(cache_directory: Path) -> None:
    quantities.parse_quantity("3 deg", "rad", "k")
    path = next(cache_directory.glob("quantities-pint-*.json"))
    path.write_text("{not json")
    quantities.CONVERSIONS = quantities.ConversionCache()
    assert quantities.parse_quantity("3 deg", "rad", "k") == pytest.approx(0.05235987755982988,
                                                                           rel=1e-15)
    assert json.loads(path.read_text())  # rewritten whole


def test_a_warm_configuration_load_does_not_import_pint(cache_directory: Path) -> None:
    probe = ("import sys\nfrom lgdyn.io.config import load_config\n"
             f"load_config({str(EXAMPLE)!r})\nprint('pint' in sys.modules)\n")
    done = [subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                           check=True, timeout=300).stdout.split()[-1] for _ in range(2)]
    assert done == ["True", "False"]  # the first fills the cache; the second needs no pint
