"""``lgdyn blocks``: every block type of the general form, or one, with its signals."""

from __future__ import annotations

import argparse

from lgdyn.cli.commands import Command


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("type", nargs="?", metavar="TYPE",
                        help="one block type (default: every one)")
    parser.add_argument("--json", action="store_true", help="print one JSON object in SI")


def run(args: argparse.Namespace) -> None:
    import json

    from lgdyn.io.catalogue import describe, describe_all, describe_text
    from lgdyn.io.papers import cite

    # The sources and descriptions cite the papers by name (cite), in text and JSON alike.
    if args.type is not None:
        entry = describe(args.type)
        print(cite(json.dumps(entry) if args.json else describe_text(entry)))
        return
    entries = describe_all()
    if args.json:
        print(cite(json.dumps(entries)))
        return
    print(cite("\n\n".join(describe_text(entry) for entry in entries.values())))


COMMAND = Command("blocks", "every block type (or one): states, inputs, outputs, parameters",
                  add_arguments, run, with_config=False)
