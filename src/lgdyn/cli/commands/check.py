"""``lgdyn check``: static and modal model checks against ground tests."""

from __future__ import annotations

import argparse

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.core.errors import ParameterError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """No options beyond the configuration."""


def run(args: argparse.Namespace) -> None:
    from lgdyn.analysis.model_check import model_check

    config = arguments.load(args)
    if not config.checks:
        raise ParameterError("check", "the configuration has no [[check]] tables")
    result = model_check(config.model, config.checks)
    arguments.emit(args, result.to_dict(), result.to_text())


COMMAND = Command("check", "static and modal model checks against ground tests "
                  "([[check]] tables; seed 001 Tables 1-2)", add_arguments, run)
