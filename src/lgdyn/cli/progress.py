"""A tqdm progress bar behind the ``progress(done, total)`` callbacks of the analyses."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager

from tqdm import tqdm


@contextmanager
def progress_bar(description: str, enabled: bool = True) -> Iterator[Callable[[int, int], None]]:
    """Yield a callback that moves a bar on standard error to ``done`` of ``total``."""
    bar = tqdm(desc=description, total=1, disable=not enabled, leave=False, unit="step",
               delay=0.5)

    def update(done: int, total: int) -> None:
        if bar.total != total:
            bar.total = total
        bar.n = done
        bar.refresh()

    try:
        yield update
    finally:
        bar.close()
