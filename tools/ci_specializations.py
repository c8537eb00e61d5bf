"""List the jitted functions that numba compiled for more than one signature.

Each signature of a ``@numba.njit(cache=True)`` function is a compile of its own,
paid once per fresh install (CI's clean clone pays every one of them).  Two
signatures that differ only in a flag (a read-only array against a writable one,
``C`` against ``A`` layout) compile the same code twice.  This reads numba's
cache indexes (``*.nbi``) under the given folders, after a test run has filled
them, and prints each function cached with more than one signature, with the
argument positions where its signatures differ.

Usage: ``python tools/ci_specializations.py [FOLDER ...]`` (default: ``src/lgdyn``
and ``$LGDYN_CACHE_DIR`` if set).  Exit status 0; it reports, it does not judge.
"""

from __future__ import annotations

import argparse
import os
import pickle
import sys
from pathlib import Path
from typing import Any


def signatures(index: Path) -> list[tuple[Any, ...]]:
    """The argument types of each overload in a numba cache index file."""
    with index.open("rb") as stream:
        pickle.load(stream)  # numba's version stamp
        _, overloads = pickle.loads(stream.read())
    # a jitted function's key starts with its argument types; a cfunc's with its Signature
    return [tuple(getattr(key[0], "args", key[0])) for key in overloads]


def differences(found: list[tuple[Any, ...]]) -> list[str]:
    """``position: type | type ...`` for each argument position where the signatures differ."""
    lines = []
    for position, types in enumerate(zip(*found, strict=False)):
        names = [str(t) for t in types]
        if len(set(names)) > 1:
            lines.append(f"    argument {position}: " + " | ".join(names))
    if len({len(s) for s in found}) > 1:
        lines.append("    (the signatures have different numbers of arguments)")
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="*", type=Path)
    args = parser.parse_args(argv)
    folders = args.folders or [Path("src/lgdyn")] + (
        [Path(os.environ["LGDYN_CACHE_DIR"])] if os.environ.get("LGDYN_CACHE_DIR") else [])
    total = 0
    for folder in folders:
        for index in sorted(folder.rglob("*.nbi")):
            try:
                found = signatures(index)
            except (OSError, pickle.UnpicklingError, EOFError, ValueError, TypeError,
                    ImportError) as error:  # a generated module not importable here
                print(f"{index}: unreadable ({error})", file=sys.stderr)
                continue
            if len(found) > 1:
                total += 1
                print(f"{index}: {len(found)} signatures")
                print("\n".join(differences(found)))
    print(f"{total} function(s) cached with more than one signature")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
