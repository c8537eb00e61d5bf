"""A measured runway profile (a CSV of distance and height) in the general form.

A ``rough_polytropic`` block takes ``profile_file = "x.csv"`` (relative to the
configuration's folder), read at the edge by lgdyn.io.profile_csv: the units stated in
the header (converted to metres), the distance increasing, every value finite; bad files
are one error naming the block's key.  The profile read is the block's table, and the
ground height under the axle is that table's linear interpolation.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from lgdyn.components.runway import RoughGroundTire
from lgdyn.components.runway.ground import ground_height
from lgdyn.core.errors import ParameterError
from lgdyn.io.config import load_config
from lgdyn.io.profile_csv import read_profile

EXAMPLE = Path(__file__).parents[1] / "examples" / "rough_runway_braking.toml"
KEY = "main_vertical.profile_file"


def _config(tmp_path: Path, csv_text: str, name: str = "survey.csv") -> Path:
    """The braked-roll example with a measured profile instead of its bump."""
    (tmp_path / name).write_text(csv_text)
    text = EXAMPLE.read_text()
    text = text.replace('bump_height = "20 mm"', f'profile_file = "{name}"')
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


def test_the_block_reads_its_profile_in_the_stated_units(tmp_path: Path) -> None:
    path = _config(tmp_path, "# surveyed, 2026\ndistance [m],height [mm]\n0,0\n14.9,0\n"
                             "15.0,12.5\n15.2,-3\n40,0\n")
    block = load_config(path).model.blocks["main_vertical"]
    assert isinstance(block, RoughGroundTire)
    assert block.profile_distance == (0.0, 14.9, 15.0, 15.2, 40.0)
    assert block.profile_height == pytest.approx((0.0, 0.0, 0.0125, -0.003, 0.0), rel=1e-15)
    values = block.record()
    # the ground under the axle: the table, linear between its samples
    for x, want in ((15.1, 0.5 * (0.0125 - 0.003)), (14.95, 0.00625),
                    (30.0, -0.003 * 10.0 / 24.8), (45.0, 0.0)):
        assert float(ground_height(np.array(x), values)) == pytest.approx(want, abs=1e-15)


def test_feet_and_inches_are_converted(tmp_path: Path) -> None:
    path = tmp_path / "p.csv"
    path.write_text("distance (ft),height (in)\n0,0\n10,1\n")
    distance, height = read_profile(path, KEY, require_units=True)
    assert distance == pytest.approx((0.0, 3.048), rel=1e-12)
    assert height == pytest.approx((0.0, 0.0254), rel=1e-12)
    path.write_text("distance_m,height_m\n0,0\n1,0.01\n")
    assert read_profile(path, KEY, require_units=True) == ((0.0, 1.0), (0.0, 0.01))


@pytest.mark.parametrize(("csv_text", "words"), [
    ("distance,height\n0,0\n1,0.01\n", "state the units"),
    ("0,0\n1,0.01\n", "state the units"),
    ("distance [m],height [s]\n0,0\n1,0.01\n", "height"),
    ("distance [m],height [mm]\n0,0\n1,2\n0.5,1\n", "must increase"),
    ("distance [m],height [mm]\n0,0\n1,nan\n", "finite"),
    ("distance [m],height [mm]\n0,0\n1,2,3\n", "two numbers"),
])
def test_bad_profiles_name_the_key(tmp_path: Path, csv_text: str, words: str) -> None:
    with pytest.raises(ParameterError) as error:
        load_config(_config(tmp_path, csv_text))
    assert error.value.key.startswith(KEY) and words in str(error.value), str(error.value)


def test_a_missing_file_names_the_key(tmp_path: Path) -> None:
    path = _config(tmp_path, "distance [m],height [m]\n0,0\n1,0\n")
    path.write_text(path.read_text().replace("survey.csv", "missing.csv"))
    with pytest.raises(ParameterError) as error:
        load_config(path)
    assert error.value.key == KEY and "no such file" in str(error.value)
