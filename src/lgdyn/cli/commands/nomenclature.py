"""``lgdyn nomenclature``: every parameter with its unit and meaning, as Markdown."""

from __future__ import annotations

import argparse

from lgdyn.cli.commands import Command


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """No options."""


def run(args: argparse.Namespace) -> None:
    from lgdyn.io.nomenclature import nomenclature_markdown

    print(nomenclature_markdown(), end="")


COMMAND = Command("nomenclature", "every parameter with unit and meaning (Markdown)",
                  add_arguments, run, with_config=False)
