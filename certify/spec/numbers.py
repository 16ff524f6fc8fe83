"""Exact numbers from text: JSON number literals and rational strings, never through float."""

from __future__ import annotations

import re
from fractions import Fraction
from typing import Final

__all__ = ["MAX_NUMBER_CHARS", "MAX_EXPONENT", "NumberText", "parse_exact"]

#: Longest number literal accepted (characters).  Longer texts are rejected before any arithmetic.
MAX_NUMBER_CHARS: Final = 400
#: Largest |decimal exponent| accepted; 1e999999 is rejected, never turned into inf.
MAX_EXPONENT: Final = 400

_DECIMAL = re.compile(r"^([+-]?)(\d+)(?:\.(\d+))?(?:[eE]([+-]?\d+))?$")
_RATIONAL = re.compile(r"^([+-]?\d+)\s*/\s*([+-]?\d+)$")


class NumberText(str):
    """The literal text of a JSON number, kept so that it is read exactly."""

    __slots__ = ()


def parse_exact(text: str) -> Fraction | str:
    """The exact rational value of ``text``, or a message saying why it is not a number.

    Accepts decimal literals (``0.5``, ``5e-1``, ``-12``) and rationals ``p/q``.
    """
    t = text.strip()
    if len(t) > MAX_NUMBER_CHARS:
        return f"a number of at most {MAX_NUMBER_CHARS} characters (got {len(t)})"
    m = _RATIONAL.match(t)
    if m:
        num, den = int(m.group(1)), int(m.group(2))
        if den == 0:
            return "a rational with a non-zero denominator"
        return Fraction(num, den)
    m = _DECIMAL.match(t)
    if not m:
        return "a decimal number (e.g. 0.5, 5e-1) or a rational string (e.g. \"1/2\")"
    sign, whole, frac, exp = m.groups()
    e = int(exp) if exp is not None else 0
    if abs(e) > MAX_EXPONENT:
        return f"a decimal exponent of magnitude at most {MAX_EXPONENT}"
    digits = whole + (frac or "")
    e -= len(frac or "")
    n = int(digits)
    value = Fraction(n * 10**e) if e >= 0 else Fraction(n, 10 ** (-e))
    return -value if sign == "-" else value
