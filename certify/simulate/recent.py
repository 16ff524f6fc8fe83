"""The last few prepared simulations, found again by the identity of the arguments.

:func:`certify.simulate.run.simulate` called again and again with the same plant objects and
settings (a benchmark, a campaign over initial conditions) would rebuild the key of
:func:`certify.simulate.run.prepare`'s memo each time: the plants' matrices as bytes, a tuple of
every argument, hashed afresh (~4 us, as much as a short run).  :class:`IdentityMemo` keys on
``id()`` of the plant and constants objects instead, keeps those objects alive (an id is never
reused while its entry exists) and, because a plant's arrays can be changed in place, compares
their contents with those the entry was made from on every hit (a change is a miss: the slow,
content-keyed path decides).
"""

from __future__ import annotations

import contextlib
from collections.abc import Sequence
from typing import Any, Generic, NamedTuple, TypeVar

from certify.simulate.discretize import FloatPlant

__all__ = ["IdentityMemo", "LastCall", "plant_contents"]

T = TypeVar("T")


def plant_contents(fps: Sequence[FloatPlant]) -> tuple[bytes, ...]:
    """The bytes of every plant's A, B and K (what an in-place change would alter)."""
    if len(fps) == 1:  # the common case, without a generator (~0.3 us in all)
        fp = fps[0]
        return (fp.A.tobytes(), fp.B.tobytes(), fp.K.tobytes())
    return tuple(b for fp in fps for b in (fp.A.tobytes(), fp.B.tobytes(), fp.K.tobytes()))


class _Entry(NamedTuple, Generic[T]):
    value: T
    pinned: tuple[object, ...]  # the objects whose ids are in the key
    contents: tuple[bytes, ...]


class IdentityMemo(Generic[T]):
    """At most ``size`` values, the oldest dropped first."""

    def __init__(self, size: int) -> None:
        self.size = size
        self._d: dict[tuple[object, ...], _Entry[T]] = {}

    def get(self, key: tuple[object, ...], fps: Sequence[FloatPlant]) -> T | None:
        """The value stored under ``key`` if the plants still hold the same numbers."""
        hit = self._d.get(key)
        if hit is None:
            return None
        if hit.contents != plant_contents(fps):
            self._d.pop(key, None)  # another thread may have dropped it already
            return None
        return hit.value

    def put(self, key: tuple[object, ...], fps: Sequence[FloatPlant],
            pinned: tuple[object, ...], value: T) -> None:
        if len(self._d) >= self.size:
            # emptied or resized by another thread: nothing to drop
            with contextlib.suppress(StopIteration, RuntimeError):
                self._d.pop(next(iter(self._d)), None)
        self._d[key] = _Entry(value, tuple(fps) + pinned, plant_contents(fps))

    def clear(self) -> None:
        self._d.clear()


class LastCall(Generic[T]):
    """The value of the last call with one plant, and what it was made from: the law member,
    the plant object (kept alive, so compared by identity), the other settings (compared by
    value: immutable tuples, the caller's sequences copied into them) and the bytes of the
    plant's A, B and K at that call.  Its caller reads :attr:`entry` once and compares these
    with its own arguments field by field (cheaper than building and hashing a key: the whole
    point, a short run costs a few us); an in-place change of A, B or K is a miss, as in
    :class:`IdentityMemo`.  The entry is one tuple, replaced whole, so a reader on another
    thread sees one call's fields and value, never a mixture."""

    __slots__ = ("entry",)

    def __init__(self) -> None:
        self.entry: tuple[object, FloatPlant | None, tuple[Any, ...] | None, bytes, bytes,
                          bytes, T | None] = _EMPTY

    def put(self, law: object, fp: FloatPlant, settings: tuple[Any, ...], value: T) -> None:
        A, B, K = plant_contents((fp,))
        self.entry = (law, fp, settings, A, B, K, value)

    def clear(self) -> None:
        self.entry = _EMPTY


# before the first put: a law nobody passes
_EMPTY: tuple[object, None, None, bytes, bytes, bytes, None] = (object(), None, None, b"", b"",
                                                               b"", None)
