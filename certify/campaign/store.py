"""``DIR/cases.jsonl``: one complete JSON line per case, appended and fsynced as cases finish.

Crash safety: the rows of a shard (which arrive together) are written with a single ``write``
of their full bytes (each line ending in a newline) followed by one ``fsync``, so after a
``kill -9`` the file holds complete rows and at most one torn last line (no newline, or not
valid JSON).  :func:`load_rows` reads the complete rows and
:func:`repair` truncates the file to them, so ``--resume`` appends after the last good row.
A row whose index was already logged is never written twice (the resumed campaign skips it).
When a campaign completes, the file is rewritten atomically with the rows sorted by index,
so the final file does not depend on the order in which workers finished.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from typing import Any

from certify.errors import OutputError

__all__ = ["Row", "CaseLog", "load_rows", "repair", "row_bytes", "sorted_rows", "CASES_FILE"]

Row = dict[str, Any]
CASES_FILE = "cases.jsonl"


def row_bytes(row: Row) -> bytes:
    """The deterministic one-line encoding of a row (sorted keys, no NaN)."""
    return (json.dumps(row, sort_keys=True, separators=(",", ":"), allow_nan=False)
            + "\n").encode("utf-8")


def _complete_lines(data: bytes) -> tuple[list[Row], int]:
    """Rows of every complete, valid line, and the byte length they occupy."""
    rows: list[Row] = []
    good = 0
    pos = 0
    while True:
        nl = data.find(b"\n", pos)
        if nl < 0:
            break
        try:
            row = json.loads(data[pos:nl])
        except ValueError:
            break  # a torn line followed by later writes cannot happen (one writer); stop
        if not isinstance(row, dict) or not isinstance(row.get("index"), int):
            break
        rows.append(row)
        pos = nl + 1
        good = pos
    return rows, good


def _read_log(path: str) -> bytes:
    """The case log's bytes (empty when there is none yet); OutputError if unreadable."""
    try:
        with open(path, "rb") as f:
            return f.read()
    except FileNotFoundError:
        return b""
    except OSError as exc:
        raise OutputError(f"cannot read {path}: {exc.strerror}") from None


def load_rows(path: str) -> list[Row]:
    """The complete rows of a case log (a torn last line is ignored)."""
    return _complete_lines(_read_log(path))[0]


def repair(path: str) -> list[Row]:
    """Truncate a case log to its complete rows (dropping a torn last line); return them."""
    data = _read_log(path)
    rows, good = _complete_lines(data)
    if good != len(data):
        try:
            with open(path, "r+b") as f:
                f.truncate(good)
                f.flush()
                os.fsync(f.fileno())
        except OSError as exc:
            raise OutputError(f"cannot repair {path}: {exc.strerror}") from None
    return rows


class CaseLog:
    """Append-only writer of rows (one ``write`` + ``fsync`` per batch of rows)."""

    def __init__(self, path: str) -> None:
        self.path = path
        try:
            self._fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_APPEND
                               | getattr(os, "O_CLOEXEC", 0), 0o644)
        except OSError as exc:
            raise OutputError(f"cannot open {path}: {exc.strerror}") from None

    def append(self, row: Row) -> None:
        self.extend([row])

    def extend(self, rows: Iterable[Row]) -> None:
        """Append ``rows`` durably: one write of all their lines, one fsync."""
        data = b"".join(row_bytes(r) for r in rows)
        if not data:
            return
        try:
            written = os.write(self._fd, data)
            while written < len(data):  # a short write (signal, full pipe): finish the line
                written += os.write(self._fd, data[written:])
            os.fsync(self._fd)
        except OSError as exc:
            raise OutputError(f"cannot write {self.path}: {exc.strerror}") from None

    def close(self) -> None:
        os.close(self._fd)

    def __enter__(self) -> CaseLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def sorted_rows(rows: Iterable[Row]) -> list[Row]:
    """Rows by index, the first of any duplicate index kept."""
    seen: dict[int, Row] = {}
    for r in rows:
        seen.setdefault(int(r["index"]), r)
    return [seen[i] for i in sorted(seen)]
