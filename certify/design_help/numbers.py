"""Float views of exact or enclosed values that never raise (huge, tiny, missing).

Advice and notes are estimates: a value too large for binary64 is ``inf``, one too small is
``0.0``, a meaningless constant is ``None``.  ``log10_q`` works on exact rationals of any size.
"""

from __future__ import annotations

import math
from fractions import Fraction

from certify.numeric.float_view import safe_float
from certify.result import CheckResult

__all__ = ["safe_float", "log10_q", "const_mid", "const_log10", "fmt_g", "sci"]


def log10_q(q: Fraction) -> float:
    """log10 of a positive rational of any size (-inf for 0 or negative)."""
    if q <= 0:
        return -math.inf
    return math.log10(q.numerator) - math.log10(q.denominator)


def const_mid(r: CheckResult, name: str) -> float | None:
    """The float mid of a meaningful constant (inf when it overflows), else None."""
    c = r.constants.get(name)
    if c is None or not c.meaningful or c.upper is None or c.lower is None:
        return None
    if c.mid is not None and math.isfinite(c.mid):
        return c.mid
    return safe_float((c.lower + c.upper) / 2)


def const_log10(r: CheckResult, name: str) -> float | None:
    """log10 of a meaningful positive constant (from its exact upper end), else None."""
    c = r.constants.get(name)
    if c is None or not c.meaningful or c.upper is None or c.upper <= 0:
        return None
    return log10_q(c.upper)


def fmt_g(x: float, digits: int = 3) -> str:
    """A float estimate for a message: ``6e-10``, ``1.14e+03`` -> ``1140``, inf as ``inf``."""
    if not math.isfinite(x):
        return "inf" if x > 0 else ("-inf" if x < 0 else "nan")
    return f"{x:.{digits}g}"


def sci(log10: float) -> str:
    """10**log10 as text, also beyond binary64 (``1e+564``)."""
    if not math.isfinite(log10):
        return "inf" if log10 > 0 else "0"
    if abs(log10) < 300:
        return fmt_g(10.0**log10)
    e = math.floor(log10)
    return f"{10.0 ** (log10 - e):.3g}e{e:+d}"
