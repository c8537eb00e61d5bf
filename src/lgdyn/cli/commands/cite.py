"""``lgdyn cite``: BibTeX for every model and method a study used."""

from __future__ import annotations

import argparse

from lgdyn.cli.commands import Command

#: The analyses whose methods a study may name.
METHODS = ("eig", "critical-speed", "critical-damping", "map", "simulate", "brake", "drop",
           "sobol", "monte_carlo", "report")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--methods", default="eig,critical-speed,critical-damping",
                        help="the analyses the study ran, comma-separated, from "
                             + ", ".join(METHODS) + " (default eig,critical-speed,"
                             "critical-damping)")
    parser.add_argument("--sweep", metavar="RESULT.zarr",
                        help="a sweep's store: its analysis and design are cited too")


def run(args: argparse.Namespace) -> None:
    from lgdyn.cli import arguments
    from lgdyn.core.errors import ParameterError
    from lgdyn.io.files import json_text
    from lgdyn.report.citations import bibliography, keys_for_method, keys_for_source
    from lgdyn.report.pedigree import components

    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    for method in methods:
        if method not in METHODS:
            raise ParameterError("--methods", f"unknown method {method!r}; choose from "
                                              + ", ".join(METHODS))
    if args.sweep is not None:
        from lgdyn.sweeps.store import read_store

        attributes = read_store(args.sweep).attributes
        methods.append(str(attributes.get("analysis")))
        design = str(attributes.get("design"))
        methods += {"monte_carlo": ["monte_carlo"], "sobol_indices": ["sobol"]}.get(design, [])
    config = arguments.load(args)
    keys: list[str] = []
    used: dict[str, list[str]] = {}
    for prefix, block in components(config).items():
        source = str(getattr(type(block), "source", "") or "")
        found = keys_for_source(source)
        if not found:
            raise ParameterError(prefix, f"the source of block type {type(block).type_name!r} "
                                         f"({source!r}) names no work of lgdyn's registry")
        used[f"{prefix} ({type(block).type_name})"] = found
        keys += found
    for method in methods:
        if method in METHODS:
            found = keys_for_method(method)
            used[f"method {method}"] = found
            keys += found
    text = bibliography(keys)
    if args.json:
        print(json_text({"keys": list(dict.fromkeys(keys)), "used_by": used, "bibtex": text}))
    else:  # as it is: not through emit, which names the seeds by author in prose
        print(text, end="")


COMMAND = Command("cite", "BibTeX for every model and method a study used", add_arguments,
                  run)
