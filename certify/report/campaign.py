"""The report's campaign section: the summary of a ``certify campaign`` output directory."""

from __future__ import annotations

import json
import os
import re
from typing import Any

from certify.errors import SpecError
from certify.report.escape import Trusted
from certify.report.model import Figure, Section

__all__ = ["campaign_section"]

_PLOT = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,80}\.(png|pdf)")


def _scalar(v: Any) -> str | None:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int | float | str):
        return f"{v:.6g}" if isinstance(v, float) else str(v)
    return None


def _show(s: str) -> str:
    return json.dumps(s, ensure_ascii=True)


def _why(exc: Exception) -> str:
    return exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)[:200]


def _plots(path: str, sub: str) -> list[str]:
    return [f"{sub}/{n}" if sub else n for n in os.listdir(path) if _PLOT.fullmatch(n)]


def _flatten(d: dict[str, Any], prefix: str = "", depth: int = 0) -> list[tuple[str, str]]:
    """Scalars of a nested summary as (dotted key, value) rows (three levels at most)."""
    out: list[tuple[str, str]] = []
    for k, v in sorted(d.items()):
        key = f"{prefix}{k}"
        if isinstance(v, dict) and depth < 2:
            out += _flatten(v, key + ".", depth + 1)
        elif isinstance(v, list):
            out.append((key, f"{len(v)} entries"))
        elif (s := _scalar(v)) is not None:
            out.append((key, s))
    return out


def _read_plain(path: str) -> bytes:
    """A regular file's bytes; a symlink is refused (a report copies only the campaign's own
    plots)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW)
        with os.fdopen(fd, "rb") as f:
            return f.read()
    except OSError as exc:
        raise SpecError("--campaign", "", _show(path), f"cannot read it: {_why(exc)}") from None


def campaign_section(directory: str, vector: bool) -> tuple[Section, dict[str, bytes]]:
    """Scalars of DIR/summary.json as a table, and DIR's plots (copied under new names)."""
    path = os.path.join(directory, "summary.json")
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except (OSError, ValueError) as exc:
        raise SpecError("--campaign", "", _show(directory),
                        f"cannot read summary.json: {_why(exc)}") from None
    if not isinstance(summary, dict):
        raise SpecError(f"{_show(path)}", "", type(summary).__name__,
                        "the campaign summary must be a JSON object")
    rows = tuple(_flatten({k: v for k, v in summary.items() if k != "campaign"}))
    want = "pdf" if vector else "png"
    files: dict[str, bytes] = {}
    figures: list[Figure] = []
    names = sorted(n for sub in ("", "plots") if os.path.isdir(os.path.join(directory, sub))
                   for n in _plots(os.path.join(directory, sub), sub))
    for name in names:
        stem, ext = name.rsplit(".", 1)
        base = name.rsplit("/", 1)[-1]
        if ext != want and f"{stem}.{want}" in names:
            continue
        if not vector and ext == "pdf":
            continue  # Markdown shows PNG only
        new = f"campaign-{len(figures) + 1}"
        files[f"{new}.{ext}"] = _read_plain(os.path.join(directory, name))
        figures.append(Figure(Trusted(new), f"Campaign plot {base}", Trusted(ext)))
    lead = (f"Campaign directory {directory}: summary.json and its plots.",)
    return Section("Campaign", lead, ("key", "value"), (Trusted("4cm"), Trusted("12cm")),
                   rows, tuple(figures)), files
