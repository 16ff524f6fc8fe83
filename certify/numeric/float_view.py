"""A float view of an exact number that never raises (estimates and steering only).

A magnitude beyond binary64 is +-inf, one below it 0.0 (what ``float`` gives), never an
OverflowError; no decision is ever taken from the result.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # numpy is imported by the two array views, not by safe_float's users
    import numpy as np

__all__ = ["safe_float", "float_matrix", "float_vector"]


def safe_float(q: Fraction | int | float) -> float:
    """``float(q)``, with +-inf for magnitudes beyond binary64 instead of OverflowError."""
    try:
        return float(q)
    except OverflowError:
        return math.inf if q > 0 else -math.inf


def float_matrix(m: Sequence[Sequence[Fraction]]) -> np.ndarray:
    """The exact matrix as float64 estimates (:func:`safe_float` of every entry): each entry
    the correctly rounded quotient of its numerator and denominator, as ``float(Fraction)``
    computes it, without a call per entry; +-inf beyond float range."""
    import numpy as np

    try:
        values = [[x.numerator / x.denominator for x in row] for row in m]
    except OverflowError:
        values = [[safe_float(x) for x in row] for row in m]
    return np.array(values, dtype=float)


def float_vector(v: Sequence[Fraction]) -> np.ndarray:
    """:func:`float_matrix` of a vector."""
    out: np.ndarray = float_matrix([v])[0]
    return out
