"""The record of one practicality note (kept free of imports so that results can hold it)."""

from __future__ import annotations

from certify.record import Record, field

__all__ = ["PracticalNote"]


class PracticalNote(Record):
    """One practical remark on a verdict: what it means, with its numbers and what to change.

    ``numbers`` holds the float estimates the message quotes (finite floats or +-inf), keyed by
    short names (``"Delta"``, ``"decay_time"``, ...), for the JSON output.
    """

    id: str
    message: str
    numbers: dict[str, float] = field(default_factory=dict)
