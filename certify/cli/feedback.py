"""Feedback on long work: a status line (or a tqdm bar) on a terminal, nothing on a pipe.

``with status("certify verify: checking"):`` writes the line to stderr when stderr is a
terminal (or ``force``), and on exit rewrites it with the elapsed time; on a pipe or a file it
writes nothing, so captured output stays clean.  ``bar(iterable, ...)`` is tqdm on a terminal
and the bare iterable otherwise.
"""

from __future__ import annotations

import contextlib
import sys
import time
from collections.abc import Iterable, Iterator
from typing import TypeVar

__all__ = ["status", "bar", "on_terminal"]

T = TypeVar("T")


def on_terminal(force: bool = False) -> bool:
    if force:
        return True
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):  # closed or replaced stream
        return False


@contextlib.contextmanager
def status(text: str, force: bool = False) -> Iterator[None]:
    """A one-line status for the duration of the block, on a terminal only."""
    show = on_terminal(force)
    t0 = time.monotonic()
    if show:
        sys.stderr.write(f"{text} ...")
        sys.stderr.flush()
    try:
        yield
    finally:
        if show:
            sys.stderr.write(f" done ({time.monotonic() - t0:.1f} s)\n")
            sys.stderr.flush()


def bar(items: Iterable[T], desc: str, total: int | None = None,
        force: bool = False) -> Iterable[T]:
    """``tqdm(items)`` on a terminal, the items unchanged otherwise."""
    if not on_terminal(force):
        return items
    from tqdm import tqdm

    wrapped: Iterable[T] = tqdm(items, desc=desc, total=total, file=sys.stderr, leave=False)
    return wrapped
