"""A float view of an exact number that never raises (estimates and steering only).

A magnitude beyond binary64 is +-inf, one below it 0.0 (what ``float`` gives), never an
OverflowError; no decision is ever taken from the result.
"""

from __future__ import annotations

import math
from fractions import Fraction

__all__ = ["safe_float"]


def safe_float(q: Fraction | int | float) -> float:
    """``float(q)``, with +-inf for magnitudes beyond binary64 instead of OverflowError."""
    try:
        return float(q)
    except OverflowError:
        return math.inf if q > 0 else -math.inf
