"""Progress bars behind the ``progress(done, total)`` callbacks of the analyses.

A bar is drawn only where someone watches: on a terminal, or where asked
with ``--progress``.  On a terminal it is erased when done; elsewhere its
last state stays, ended by a newline, so that whatever is written next
(an error, a warning, the result) starts on its own line.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager


def wanted(requested: bool, quiet: bool = False) -> bool:
    """Whether to draw a bar: asked for, or standard error is a terminal and not ``quiet``."""
    return requested or (not quiet and sys.stderr.isatty())


@contextmanager
def progress_bar(description: str, enabled: bool = True) -> Iterator[Callable[[int, int], None]]:
    """Yield a callback that moves a bar on standard error to ``done`` of ``total``."""
    if not enabled:
        yield _ignore
        return
    from tqdm import tqdm

    bar = tqdm(desc=description, total=1, leave=not sys.stderr.isatty(), unit="step",
               delay=0.5, file=sys.stderr)

    def update(done: int, total: int) -> None:
        if bar.total != total:
            bar.total = total
        bar.update(done - bar.n)  # update, not refresh: it keeps the delay and the final line

    try:
        yield update
    finally:
        bar.close()


def _ignore(done: int, total: int) -> None:
    """The callback of a bar that is not drawn."""


def write_line(text: str) -> None:
    """Write ``text`` (one line) to standard error, on its own line even under a bar."""
    tqdm_module = sys.modules.get("tqdm")
    if tqdm_module is not None and getattr(tqdm_module.tqdm, "_instances", None):
        tqdm_module.tqdm.write(text.rstrip("\n"), file=sys.stderr)
    else:
        sys.stderr.write(text if text.endswith("\n") else text + "\n")
