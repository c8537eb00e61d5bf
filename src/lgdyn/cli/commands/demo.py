"""``lgdyn demo``: the bundled nose-gear study, end to end."""

from __future__ import annotations

import argparse
from pathlib import Path

from lgdyn.cli.commands import Command


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default="lgdyn-demo", help="output folder (default lgdyn-demo)")


def run(args: argparse.Namespace) -> None:
    from lgdyn.cli.demo import run_demo

    run_demo(Path(args.out))


COMMAND = Command("demo", "run the bundled nose-gear study", add_arguments, run,
                  with_config=False)
