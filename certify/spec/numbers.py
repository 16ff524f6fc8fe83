"""Exact numbers from text: JSON number literals and rational strings, never through float.

Limits (:mod:`certify.spec.limits`) are checked on the text before any arithmetic, so a hostile
literal (``1e999999``, a 10-byte exponent, a million digits) costs microseconds, not seconds.
Only ASCII digits are accepted (Python's ``int`` would also read Arabic-Indic or full-width ones).
"""

from __future__ import annotations

import re
from fractions import Fraction
from typing import Final

from certify.spec.limits import MAX_EXPONENT, MAX_NUMBER_CHARS

__all__ = ["MAX_NUMBER_CHARS", "MAX_EXPONENT", "NumberText", "NonFinite", "parse_exact"]

_DECIMAL: Final = re.compile(r"([+-]?)([0-9]+)(?:\.([0-9]+))?(?:[eE]([+-]?[0-9]+))?", re.ASCII)
_RATIONAL: Final = re.compile(r"([+-]?[0-9]+) */ *([+-]?[0-9]+)", re.ASCII)


class NumberText(str):
    """The literal text of a JSON number, kept so that it is read exactly."""

    __slots__ = ()


class NonFinite(str):
    """A non-standard JSON constant (NaN, Infinity, -Infinity), kept to be rejected with its
    JSON pointer rather than inside the JSON parser."""

    __slots__ = ()


def parse_exact(text: str) -> Fraction | str:
    """The exact rational value of ``text``, or a message saying why it is not a number.

    Accepts decimal literals (``0.5``, ``5e-1``, ``-12``) and rationals ``p/q`` (spaces around
    the slash allowed); surrounding ASCII spaces are ignored.
    """
    t = text.strip(" ")
    if len(t) > MAX_NUMBER_CHARS:
        return f"a number of at most {MAX_NUMBER_CHARS} characters (got {len(t)})"
    m = _RATIONAL.fullmatch(t)
    if m:
        num, den = int(m.group(1)), int(m.group(2))
        if den == 0:
            return "a rational with a non-zero denominator"
        return Fraction(num, den)
    m = _DECIMAL.fullmatch(t)
    if not m:
        return "a decimal number (e.g. 0.5, 5e-1) or a rational string (e.g. \"1/2\")"
    sign, whole, frac, exp = m.groups()
    # The exponent's digits are bounded by MAX_NUMBER_CHARS, so int() is cheap; its value is
    # checked before it is used as a power of ten.
    e = int(exp) if exp is not None else 0
    if abs(e) > MAX_EXPONENT:
        return f"a decimal exponent of magnitude at most {MAX_EXPONENT} (got {exp})"
    frac = frac or ""
    n = int(whole + frac)
    e -= len(frac)
    value = Fraction(n * 10**e) if e >= 0 else Fraction(n, 10 ** (-e))
    return -value if sign == "-" else value
