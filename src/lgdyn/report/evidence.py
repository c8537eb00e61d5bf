"""The verification evidence per model and the credibility factors, read from
``evidence.toml`` and from the files it names (each test's docstring, each document's
heading), and found in the tests and documents themselves for every block type.

Found evidence (:func:`found_evidence`) is what the repository shows of a block type by
its name, never a guess:

* a test file that builds the type: its class in the code (imported, called or
  subclassed: the names its compiled code uses, not its prose) or ``type = "NAME"`` in a
  configuration it writes; where no test does, a test that reads an example
  configuration (``examples/X.toml`` named in it) that lists the type;
* a document section whose heading names the type in backquotes, or whose table has a
  row for it (``| `NAME` |``).

The curated entries of ``evidence.toml`` come first; found items that repeat them are
left out.
"""

from __future__ import annotations

import ast
import functools
import re
import tomllib
from collections.abc import Iterable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from types import CodeType
from typing import Any

#: The repository's root, where tests/ and docs/ are (a source checkout).
ROOT = Path(__file__).resolve().parents[3]
#: The levels of NASA-STD-7009A's credibility assessment scale.
LEVELS = range(5)


@dataclass(frozen=True)
class Evidence:
    """One item of evidence for a model: a test file or a document section, with what it
    says it checks (its docstring's first paragraph, or the section's heading)."""

    kind: str
    location: str
    summary: str


@dataclass(frozen=True)
class Credibility:
    """One NASA-STD-7009A factor: the level lgdyn's evidence supports, and why."""

    factor: str
    level: int
    evidence: str
    gaps: str


@functools.cache
def _data() -> dict[str, Any]:
    text = resources.files("lgdyn.report").joinpath("evidence.toml").read_text("utf-8")
    return tomllib.loads(text)


def test_summary(path: Path) -> str:
    """The first paragraph of a test module's docstring (``""`` where it has none)."""
    docstring = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
    return " ".join(docstring.split("\n\n")[0].split())


def _heading(path: Path, heading: str) -> bool:
    return any(line.lstrip("#").strip() == heading
               for line in path.read_text(encoding="utf-8").splitlines()
               if line.startswith("#"))


def _first_heading(path: Path) -> str:
    return next((line.lstrip("#").strip() for line in path.read_text(encoding="utf-8")
                 .splitlines() if line.startswith("#")), path.name)


def model_evidence(type_name: str, root: Path = ROOT) -> tuple[Evidence, ...]:
    """The evidence recorded for block type ``type_name`` (empty where none is)."""
    entry = _data()["models"].get(type_name, {})
    found = []
    for name in entry.get("tests", ()):
        path = root / "tests" / name
        summary = test_summary(path) if path.is_file() else "(file missing in this install)"
        found.append(Evidence("test", f"tests/{name}", summary))
    for reference in entry.get("docs", ()):
        file, _, heading = reference.partition("#")
        path = root / file
        if not path.is_file():
            found.append(Evidence("document", reference, "(file missing in this install)"))
        elif heading:
            found.append(Evidence("document", file, heading if _heading(path, heading)
                                  else f"{heading} (heading not found)"))
        else:
            found.append(Evidence("document", file, _first_heading(path)))
    return tuple(found)


#: ``type = "NAME"`` in a configuration (TOML text, or a dict's ``"type": "NAME"``).
_TYPE = re.compile(r"""["']?type["']?\s*[=:]\s*\\?["']([a-z0-9_]+)\\?["']""")
#: An example configuration a test reads.
_EXAMPLE = re.compile(r"""([A-Za-z0-9_]+)\.toml""")
#: A table row or a heading that names a block type in backquotes.
_NAMED = re.compile(r"`([a-z0-9_]+)`")


@dataclass(frozen=True)
class _TestFile:
    path: str
    summary: str
    names: frozenset[str]      # names its code uses (classes imported, called)
    types: frozenset[str]      # block types in the configurations it writes
    examples: frozenset[str]   # example configurations it names (stems)


def _identifiers(code: CodeType) -> set[str]:
    """The names a module's code uses (globals, attributes, imports: ``co_names`` of it and
    of every function and class in it), never its strings or docstrings."""
    names = set(code.co_names) | set(code.co_varnames)
    for constant in code.co_consts:
        if isinstance(constant, CodeType):
            names |= _identifiers(constant)
    return names


@functools.cache
def _test_files(root: Path) -> tuple[_TestFile, ...]:
    found = []
    for path in sorted((root / "tests").glob("test_*.py")):
        text = path.read_text(encoding="utf-8")
        try:
            code = compile(text, str(path), "exec", dont_inherit=True)
        except SyntaxError:
            continue
        found.append(_TestFile(path=f"tests/{path.name}", summary=test_summary(path),
                               names=frozenset(_identifiers(code)),
                               types=frozenset(_TYPE.findall(text)),
                               examples=frozenset(_EXAMPLE.findall(text))))
    return tuple(found)


@functools.cache
def _example_types(root: Path) -> dict[str, frozenset[str]]:
    return {path.stem: frozenset(_TYPE.findall(path.read_text(encoding="utf-8")))
            for path in sorted((root / "examples").glob("*.toml"))}


@functools.cache
def _doc_sections(root: Path) -> tuple[tuple[str, str, frozenset[str]], ...]:
    """``(file, heading, types named in the heading or in its table rows)`` of each
    section of ``docs/*.md``."""
    sections = []
    for path in sorted((root / "docs").glob("*.md")):
        heading, named = "", set[str]()
        for line in [*path.read_text(encoding="utf-8").splitlines(), "# end"]:
            if line.startswith("#"):
                if heading and named:
                    sections.append((f"docs/{path.name}", heading, frozenset(named)))
                heading = line.lstrip("#").strip()
                named = set(_NAMED.findall(heading))
            elif line.lstrip().startswith("|"):
                first = line.strip().strip("|").split("|")[0].strip()
                match = _NAMED.match(first)  # the row's first cell opens with the name
                if match:
                    named.add(match.group(1))
    return tuple(sections)


def found_evidence(type_name: str, class_name: str, root: Path = ROOT
                   ) -> tuple[Evidence, ...]:
    """The tests and document sections that name block type ``type_name`` (class
    ``class_name``); see the module's description."""
    examples = _example_types(root) if (root / "examples").is_dir() else {}
    found, through = [], []
    if (root / "tests").is_dir():
        for test in _test_files(root):
            via = [stem for stem in sorted(test.examples) if type_name in examples.get(stem, ())]
            if class_name in test.names or type_name in test.types:
                found.append(Evidence("test", test.path, test.summary))
            elif via:
                through.append(Evidence("test", test.path, f"{test.summary} (through "
                                        f"examples/{via[0]}.toml)"))
    # a test that only runs an example holding the type is evidence where no test builds it
    if not found:
        found = through
    if (root / "docs").is_dir():
        for file, heading, named in _doc_sections(root):
            if type_name in named:
                found.append(Evidence("document", file, heading))
    return tuple(found)


def block_evidence(type_name: str, class_name: str, root: Path = ROOT
                   ) -> tuple[Evidence, ...]:
    """The curated evidence of ``type_name`` (``evidence.toml``), then what the tests and
    documents show of it (:func:`found_evidence`), each file or section once."""
    curated = model_evidence(type_name, root)
    return curated + _new(curated, found_evidence(type_name, class_name, root))


def _new(known: Iterable[Evidence], found: Iterable[Evidence]) -> tuple[Evidence, ...]:
    seen = {(e.location, e.summary) for e in known} | {e.location for e in known
                                                       if e.kind == "test"}
    return tuple(e for e in found if e.location not in seen
                 and (e.location, e.summary) not in seen)


def recorded_types() -> tuple[str, ...]:
    """The block types that ``evidence.toml`` lists."""
    return tuple(_data()["models"])


def model_references(type_name: str) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The raw ``tests`` and ``docs`` entries of ``type_name``."""
    entry = _data()["models"].get(type_name, {})
    return tuple(entry.get("tests", ())), tuple(entry.get("docs", ()))


def credibility() -> tuple[Credibility, ...]:
    """The NASA-STD-7009A factors with lgdyn's levels."""
    return tuple(Credibility(factor=item["factor"], level=int(item["level"]),
                             evidence=item["evidence"], gaps=item["gaps"])
                 for item in _data()["credibility"])
