"""Three-valued truth for decisions taken from enclosures.

TRUE only when the whole enclosure satisfies the claim, FALSE only when the whole enclosure
violates it, UNKNOWN otherwise.  ``bool(truth)`` raises: a Truth cannot be used in an ``if`` by
accident, and there is no negation, so UNKNOWN can never turn into FALSE.
"""

from __future__ import annotations

import enum

__all__ = ["Truth"]


class Truth(enum.Enum):
    TRUE = "true"
    FALSE = "false"
    UNKNOWN = "unknown"

    def __bool__(self) -> bool:  # pragma: no cover - guarded by a test
        raise TypeError("Truth is three-valued: compare with Truth.TRUE explicitly")

    @staticmethod
    def from_exact(value: bool) -> Truth:
        """A decision taken in exact (rational) arithmetic."""
        return Truth.TRUE if value else Truth.FALSE
