"""``lgdyn demo``: the bundled nose-gear study, end to end."""

from __future__ import annotations

import argparse
from pathlib import Path

from lgdyn.cli import arguments
from lgdyn.cli.commands import Command
from lgdyn.io.papers import SOMIESKI_1997


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default="lgdyn-demo", metavar="FOLDER",
                        help="output folder, made if missing (its parent must exist; "
                             "default lgdyn-demo)")
    arguments.add_progress(parser)


def run(args: argparse.Namespace) -> None:
    from lgdyn.cli.demo import check_folder, run_demo

    folder = check_folder(Path(args.out), "--out")
    run_demo(folder, progress=arguments.progress(args, "lgdyn demo"))


COMMAND = Command("demo", f"run the bundled nose-gear study ({SOMIESKI_1997})", add_arguments,
                  run, with_config=False)
