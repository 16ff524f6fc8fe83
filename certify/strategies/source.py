"""Where a generator's randomness comes from: a hypothesis ``draw`` or a seeded numpy ``rng``.

Every generator in :mod:`certify.strategies` is written once, against the small
:class:`Source` protocol, and runs from either source:

- :class:`DrawSource` wraps hypothesis's ``draw`` (inside ``@st.composite``): hypothesis then
  explores, shrinks and replays the choices, and ``target()`` can steer them;
- :class:`RngSource` wraps ``numpy.random.default_rng([seed, index])``: the value is a pure
  function of ``(seed, index)``, which is what a campaign needs to shard and resume.

The protocol asks only for integers, floats in a range and a choice from a sequence, so both
sources make the same kind of decisions and a generator never depends on which one it runs on.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol, TypeVar

import numpy as np

__all__ = ["Source", "DrawSource", "RngSource", "rng_source"]

T = TypeVar("T")


class Source(Protocol):
    """The decisions a generator may ask for."""

    def integer(self, lo: int, hi: int) -> int:
        """An integer in [lo, hi] (both included)."""
        ...

    def real(self, lo: float, hi: float) -> float:
        """A float in [lo, hi] (used for log-magnitudes and mixing weights, never as data)."""
        ...

    def choice(self, options: Sequence[T]) -> T:
        """One element of a non-empty sequence."""
        ...


class DrawSource:
    """Decisions taken by hypothesis (``draw`` of an ``@st.composite`` strategy)."""

    def __init__(self, draw: Callable[[Any], Any]) -> None:
        self._draw = draw

    def integer(self, lo: int, hi: int) -> int:
        from hypothesis import strategies as st

        return int(self._draw(st.integers(lo, hi)))

    def real(self, lo: float, hi: float) -> float:
        from hypothesis import strategies as st

        return float(self._draw(st.floats(lo, hi, allow_nan=False, allow_infinity=False)))

    def choice(self, options: Sequence[T]) -> T:
        from hypothesis import strategies as st

        return options[int(self._draw(st.integers(0, len(options) - 1)))]


class RngSource:
    """Decisions taken by a numpy ``Generator`` (deterministic given its seed)."""

    def __init__(self, rng: np.random.Generator) -> None:
        self._rng = rng

    def integer(self, lo: int, hi: int) -> int:
        return int(self._rng.integers(lo, hi + 1))

    def real(self, lo: float, hi: float) -> float:
        return float(self._rng.uniform(lo, hi))

    def choice(self, options: Sequence[T]) -> T:
        return options[int(self._rng.integers(0, len(options)))]


def rng_source(seed: int, index: int) -> RngSource:
    """The source of case ``index`` of a campaign with ``seed``: ``default_rng([seed, index])``,
    so case i does not depend on how many cases came before it or on which worker runs it."""
    return RngSource(np.random.default_rng([seed, index]))
