"""Numbers in reports: exact rationals and outward-rounded enclosures, as Markdown or LaTeX.

Every endpoint is rounded outward (lower toward -inf, upper toward +inf) from the exact
rational, so a printed interval always contains the rigorous enclosure it stands for.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Final

from certify.numeric.balls import round_decimal

__all__ = ["DIGITS", "Decimal", "directed", "exact_decimal", "Interval", "interval",
           "rational"]

#: Significant digits of a reported enclosure endpoint.
DIGITS: Final = 10
#: Plain positional notation for 10^-4 <= |x| < 10^6; scientific notation outside.
_SCI_LOW: Final = -4
_SCI_HIGH: Final = 6


@dataclass(frozen=True)
class Decimal:
    """A decimal number mant * 10^exp10 (mant an integer string), rendered per format."""

    negative: bool
    mant: str  # digits without trailing zeros ("0" for zero)
    exp10: int

    def _parts(self) -> tuple[str, int | None]:
        if self.mant == "0":
            return "0", None
        sci = self.exp10 + len(self.mant) - 1
        sign = "-" if self.negative else ""
        if _SCI_LOW <= sci < _SCI_HIGH:
            if self.exp10 >= 0:
                return sign + self.mant + "0" * self.exp10, None
            point = len(self.mant) + self.exp10
            if point > 0:
                return f"{sign}{self.mant[:point]}.{self.mant[point:]}", None
            return f"{sign}0.{'0' * (-point)}{self.mant}", None
        body = self.mant[0] + ("." + self.mant[1:] if len(self.mant) > 1 else "")
        return sign + body, sci

    @property
    def md(self) -> str:
        """As written in plain text: ``1.618033988``, ``4.888838351e13``."""
        body, sci = self._parts()
        return body if sci is None else f"{body}e{sci}"

    @property
    def tex(self) -> str:
        """LaTeX math: ``1.618033988``, ``4.888838351\\times 10^{13}``."""
        body, sci = self._parts()
        return body if sci is None else f"{body}\\times 10^{{{sci}}}"


def directed(q: Fraction, up: bool, digits: int = DIGITS) -> Decimal:
    """``q`` rounded to ``digits`` significant digits toward +inf (``up``) or -inf."""
    if q == 0:
        return Decimal(False, "0", 0)
    neg, n, e = round_decimal(q, digits, up)
    s = str(n)
    mant = s.rstrip("0") or "0"
    return Decimal(neg, mant, e - (digits - 1) + len(s) - len(mant))


def exact_decimal(q: Fraction) -> Decimal | None:
    """``q`` as a decimal when it has a short exact one (at most ``DIGITS`` digits), else None."""
    lo, hi = directed(q, False), directed(q, True)
    return lo if lo == hi else None


@dataclass(frozen=True)
class Interval:
    """An outward-rounded enclosure [lo, hi]; ``point`` when both endpoints print the same."""

    lo: Decimal
    hi: Decimal

    @property
    def point(self) -> bool:
        return self.lo == self.hi

    @property
    def md(self) -> str:
        return self.lo.md if self.point else f"[{self.lo.md}, {self.hi.md}]"

    @property
    def tex(self) -> str:
        return self.lo.tex if self.point else f"[{self.lo.tex},\\ {self.hi.tex}]"


def interval(lo: Fraction, hi: Fraction, digits: int = DIGITS) -> Interval:
    return Interval(directed(lo, False, digits), directed(hi, True, digits))


@dataclass(frozen=True)
class Rational:
    """An exact rational: integer, short fraction p/q, or a short exact decimal."""

    q: Fraction

    @property
    def md(self) -> str:
        d = exact_decimal(self.q)
        if self.q.denominator == 1 or (d is None and _short(self.q)):
            return str(self.q)
        return d.md if d is not None else f"{directed(self.q, False).md}…"

    @property
    def tex(self) -> str:
        q = self.q
        d = exact_decimal(q)
        if q.denominator == 1:
            return str(q)
        if d is None and _short(q):
            sign = "-" if q < 0 else ""
            return f"{sign}\\tfrac{{{abs(q.numerator)}}}{{{q.denominator}}}"
        return d.tex if d is not None else f"{directed(q, False).tex}\\ldots"


def _short(q: Fraction) -> bool:
    return len(str(q.numerator)) + len(str(q.denominator)) <= 12


def rational(q: Fraction) -> Rational:
    return Rational(q)
