"""lgdyn report's verification evidence for every block type, and the input pedigree's trace
of tire parameters to the ``[tire_data]`` keys they rest on.

The evidence is found in the tests and documents by the block's name (its class in a test's
code, its type in a configuration a test writes or an example it reads, a heading or table
row of a document): checked on a small repository whose files say exactly what should and
should not count, and on lgdyn's own, where every registered block type must have a test.
The trace is checked against the closed forms of the tire readers (seed 000 eq 20; the
relaxation tire's straight tangent ``sigma = L / a_1 + h``).
"""

from __future__ import annotations

from pathlib import Path

import pytest

import lgdyn  # noqa: F401 -- registers every block type
from lgdyn.components.catalogue import block_types
from lgdyn.io.config import apply_override, parse_config, read_toml
from lgdyn.report.evidence import ROOT, block_evidence, found_evidence
from lgdyn.report.pedigree import pedigree

TIRE_DATA = ROOT / "examples/tire_data_nlg.toml"


def test_every_block_type_has_a_test() -> None:
    untested = [name for name, cls in block_types().items()
                if not any(e.kind == "test" for e in block_evidence(name, cls.__name__))]
    assert untested == []


def _write(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(text, encoding="utf-8")


def test_evidence_is_found_by_the_code_and_the_configurations_not_the_prose(
        tmp_path: Path) -> None:
    _write(tmp_path, {
        "tests/test_builds.py": '"""Builds it."""\nfrom pkg import FooBlock\n\nFooBlock()\n',
        "tests/test_prose.py": '"""Only says FooBlock and foo_block in prose."""\nx = 1\n',
        "tests/test_config.py": '"""Writes it."""\nTEXT = \'type = "foo_block"\'\n',
        "tests/test_example.py": '"""Reads the example."""\nPATH = "examples/rig.toml"\n',
        "examples/rig.toml": '[[block]]\nname = "a"\ntype = "foo_block"\n',
        "docs/blocks.md": "# Blocks\n\n| block | what |\n|---|---|\n| `foo_block` (file) | it |"
                          "\n\n## Other\n\ntext `foo_block` in prose\n\n## The `foo_block` rig\n",
    })
    found = found_evidence("foo_block", "FooBlock", tmp_path)
    tests = {e.location: e.summary for e in found if e.kind == "test"}
    # the tests that build it; one that only reads an example with it counts where none does
    assert tests == {"tests/test_builds.py": "Builds it.", "tests/test_config.py": "Writes it."}
    only_example = tmp_path / "only_example"
    _write(only_example, {name: (tmp_path / name).read_text() for name in (
        "tests/test_example.py", "tests/test_prose.py", "examples/rig.toml")})
    tests = {e.location: e.summary for e in found_evidence("foo_block", "FooBlock",
                                                           only_example) if e.kind == "test"}
    assert tests == {"tests/test_example.py": "Reads the example. (through examples/rig.toml)"}
    documents = [(e.location, e.summary) for e in found if e.kind == "document"]
    assert documents == [("docs/blocks.md", "Blocks"), ("docs/blocks.md", "The `foo_block` rig")]
    assert found_evidence("bar_block", "BarBlock", tmp_path) == ()


def _rows(tire_type: str) -> dict[str, object]:
    raw = read_toml(TIRE_DATA)
    apply_override(raw, f"tire.type={tire_type}")
    raw["tire"].pop("pade_order")
    config = parse_config(raw)
    return {row.path: row for row in pedigree(config, raw)}


def test_tire_parameters_are_traced_to_their_tire_data_keys() -> None:
    rows = _rows("relaxation")
    k1, length, a1, h = 6e5, 0.2, 0.9, 0.1   # examples/tire_data_nlg.toml
    cornering = rows["tire.cornering_stiffness"]
    assert float(cornering.value) == pytest.approx(k1 * (length / a1 + h), rel=1e-5)
    assert cornering.origin == ("from [tire_data]: lateral_stiffness, relaxation_length, "
                                "decay_constant, half_contact_length")
    assert rows["tire.aligning_stiffness"].origin == "from [tire_data]: torsional_stiffness"
    assert not cornering.estimated
    assert rows["tire.tire_mass"].origin == "the model's default (not given)"


def test_a_parameter_on_an_estimated_key_says_so_with_its_rule() -> None:
    rows = _rows("moreland")
    k1, length, a1, h = 6e5, 0.2, 0.9, 0.1
    c_lambda = a1 / length
    coefficient = rows["tire.yaw_coefficient"]
    assert float(coefficient.value) == pytest.approx(c_lambda / (k1 * (1 + h * c_lambda)),
                                                     rel=1e-5)  # seed 000 eq 20
    assert coefficient.estimated
    assert coefficient.origin == ("from [tire_data]: yaw_coefficient (estimated: seed 000 eq "
                                  "20 from K_1, L, a_1, h)")
    assert rows["tire.yaw_time_constant"].estimated
    assert not rows["tire.lateral_stiffness"].estimated
