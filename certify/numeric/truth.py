"""Three-valued truth for decisions taken from enclosures.

TRUE only when the whole enclosure satisfies the claim, FALSE only when the whole enclosure
violates it, UNKNOWN otherwise.  There is deliberately no ``__bool__``: a Truth cannot be used
in an ``if`` by accident, and UNKNOWN can never turn into FALSE by negation.
"""

from __future__ import annotations

import enum

__all__ = ["Truth", "all_of"]


class Truth(enum.Enum):
    TRUE = "true"
    FALSE = "false"
    UNKNOWN = "unknown"

    def __bool__(self) -> bool:  # pragma: no cover - guarded by a test
        raise TypeError("Truth is three-valued: compare with Truth.TRUE explicitly")

    @property
    def is_true(self) -> bool:
        return self is Truth.TRUE

    @property
    def is_false(self) -> bool:
        return self is Truth.FALSE

    def negate(self) -> Truth:
        """Logical not, which keeps UNKNOWN unknown."""
        if self is Truth.TRUE:
            return Truth.FALSE
        if self is Truth.FALSE:
            return Truth.TRUE
        return Truth.UNKNOWN

    def and_(self, other: Truth) -> Truth:
        if self is Truth.FALSE or other is Truth.FALSE:
            return Truth.FALSE
        if self is Truth.TRUE and other is Truth.TRUE:
            return Truth.TRUE
        return Truth.UNKNOWN

    @staticmethod
    def from_exact(value: bool) -> Truth:
        """A decision taken in exact (rational) arithmetic."""
        return Truth.TRUE if value else Truth.FALSE


def all_of(*truths: Truth) -> Truth:
    out = Truth.TRUE
    for t in truths:
        out = out.and_(t)
    return out
