"""lgdyn cite: every block type has a BibTeX entry, and the output parses as BibTeX."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

import lgdyn  # noqa: F401 -- registers every block type
from lgdyn.cli.main import main
from lgdyn.components.catalogue import block_types
from lgdyn.report.citations import bibliography, entries, keys_for_method, keys_for_source

ROOT = Path(__file__).resolve().parents[1]
ENTRY = re.compile(r"@(\w+)\{([A-Za-z0-9_:-]+),\s*")
FIELD = re.compile(r"([a-z]+)\s*=\s*\{")


def parse_bibtex(text: str) -> dict[str, dict[str, str]]:
    """A strict reader of the subset lgdyn writes: ``@type{key, field = {value}, ...}``,
    braces balanced; any other text is an error."""
    found: dict[str, dict[str, str]] = {}
    position = 0
    while True:
        while position < len(text) and text[position].isspace():
            position += 1
        if position == len(text):
            return found
        head = ENTRY.match(text, position)
        assert head, f"no entry at {text[position:position + 40]!r}"
        key = head.group(2)
        assert key not in found, f"{key} twice"
        fields: dict[str, str] = {}
        position = head.end()
        while text[position] != "}":
            item = FIELD.match(text, position)
            assert item, f"{key}: no field at {text[position:position + 40]!r}"
            depth, start = 1, item.end()
            position = start
            while depth:
                assert position < len(text), f"{key}: unbalanced braces"
                depth += {"{": 1, "}": -1}.get(text[position], 0)
                position += 1
            fields[item.group(1)] = text[start:position - 1]
            while text[position] in ", \n":
                position += 1
        found[key] = fields
        position += 1


def test_every_block_type_of_the_catalogue_has_an_entry() -> None:
    for name, cls in block_types().items():
        assert keys_for_source(cls.source), f"{name}: {cls.source!r} names no entry"
    assert len(block_types()) > 40


def test_the_registry_parses_and_every_entry_has_a_title() -> None:
    parsed = parse_bibtex(bibliography(list(entries())))
    assert sorted(parsed) == sorted(entries())
    for key, fields in parsed.items():
        assert fields.get("title"), key
    for method in ("eig", "simulate", "sobol", "monte_carlo", "report"):
        assert set(keys_for_method(method)) <= set(entries())


def test_cite_a_configuration_with_its_sweep(tmp_path: Path, capsys) -> None:
    config = ROOT / "examples/tire_data_nlg.toml"
    assert main(["cite", str(config), "--methods", "eig,simulate"]) in (0, None)
    parsed = parse_bibtex(capsys.readouterr().out)
    # the template's torsion gear (Somieski; seed 001's steering laws) and schlippe tire
    assert {"somieski1997", "seed001", "seed000", "hairer1996"} <= set(parsed)
    assert main(["cite", str(config), "--json"]) in (0, None)
    data = json.loads(capsys.readouterr().out)
    assert data["used_by"]["tire (schlippe)"][0] == "seed000"
    assert main(["cite", str(config), "--methods", "eig,nonsense"]) == 2
    assert capsys.readouterr().err.strip().splitlines()[-1].startswith(
        "lgdyn: error: --methods:")


@pytest.mark.parametrize("source", ["seed 004 sec. 2.4", "Somieski (1997)", "a constant source"])
def test_sources_find_their_works(source: str) -> None:
    assert keys_for_source(source)


def test_every_method_a_study_may_name_has_its_works() -> None:
    from lgdyn.cli.commands.cite import METHODS
    from lgdyn.sweeps.analyses import ANALYSES

    assert {name for name in ANALYSES} <= set(METHODS)  # a sweep's analysis is cited
    assert all(keys_for_method(method) for method in METHODS)
    assert keys_for_method("brake") == ["seed004", "hairer1996"]
