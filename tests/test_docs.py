"""The docs stay true: the nomenclature is current and every TOML block loads."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest

from lgdyn import eigen_analysis
from lgdyn.io import parse_config
from lgdyn.io.nomenclature import nomenclature_markdown

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def test_nomenclature_page_is_current() -> None:
    assert (ROOT / "docs" / "nomenclature.md").read_text() == nomenclature_markdown()


def toml_blocks() -> list[tuple[str, str]]:
    out = []
    for page in PAGES:
        for block in re.findall(r"```toml\n(.*?)```", page.read_text(), flags=re.S):
            out.append((page.name, block))
    return out


@pytest.mark.parametrize("page, block", toml_blocks())
def test_toml_examples_in_docs_load_and_solve(page: str, block: str) -> None:
    data = tomllib.loads(block)
    config = parse_config(data)
    assert eigen_analysis(config.model, config.speed or 10.0).eigenvalues.size > 0


def python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), flags=re.S)


@pytest.mark.parametrize("block", python_blocks())
def test_readme_python_examples_run(block: str, tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    exec(compile(block, "README.md", "exec"), {})
