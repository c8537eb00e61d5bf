"""``lgdyn``: shimmy stability from a TOML file.

Every number printed with ``--json`` is in SI (m, s, rad; frequencies in Hz).
Bad input ends with a one-line message naming the key and exit status 2.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Sequence
from typing import NoReturn

from lgdyn._version import __version__
from lgdyn.cli.arguments import add_config_arguments
from lgdyn.cli.commands import registry
from lgdyn.core.errors import ParameterError

USAGE_ERROR = 2


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(USAGE_ERROR, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``lgdyn`` argument parser: one sub-parser per registered command."""
    parser = _Parser(prog="lgdyn", description=__doc__,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"lgdyn {__version__}")
    subparsers = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for command in registry().values():
        sub = subparsers.add_parser(command.name, help=command.help, description=command.help)
        if command.with_config:
            add_config_arguments(sub)
        command.add_arguments(sub)
        sub.set_defaults(run=command.run)
    return parser


def _warning_line(message: Warning | str, category: type[Warning], filename: str,
                  lineno: int, line: str | None = None) -> str:
    return f"lgdyn: warning: {message}\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``lgdyn`` console script."""
    warnings.formatwarning = _warning_line  # one line per warning, no source echo
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        args.run(args)
    except ParameterError as error:
        print(f"lgdyn: error: {error}", file=sys.stderr)
        return USAGE_ERROR
    except KeyboardInterrupt:
        print("lgdyn: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader (e.g. `| head`) stopped early: not an error of ours
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
