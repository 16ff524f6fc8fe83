"""Thin, explicit layer over python-flint's Arb balls.

Every function here is sound: conversions from exact rationals enclose the rational, comparisons
are three-valued (:class:`~certify.numeric.truth.Truth`), max/min are Arb's own.  No function takes
a Python float.  Precision is never set globally here; callers run inside
``flint.ctx.workprec(p)`` (see :func:`workprec`).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from fractions import Fraction

from flint import arb, ctx, fmpq, fmpz

from certify.numeric.truth import Truth

__all__ = [
    "workprec",
    "ball",
    "lt",
    "le",
    "gt",
    "ge",
    "positive",
    "bmax",
    "bmin",
    "lower_q",
    "upper_q",
    "is_finite",
    "rel_width",
    "decimal_down",
    "decimal_up",
    "round_decimal",
]


@contextlib.contextmanager
def workprec(bits: int) -> Iterator[None]:
    """Scope a working precision (in bits) for Arb; restores the caller's on exit."""
    with ctx.workprec(bits):
        yield


def ball(q: Fraction | int) -> arb:
    """An Arb ball enclosing the exact rational ``q`` (exact when q is dyadic and fits)."""
    if isinstance(q, int):
        return arb(fmpz(q))
    return arb(fmpq(q.numerator, q.denominator))


def is_finite(a: arb) -> bool:
    """True when ``a`` has a finite midpoint and radius (a NaN or infinite ball decides nothing)."""
    return bool(a.is_finite())


def lt(a: arb, b: arb) -> Truth:
    """Decide a < b: TRUE iff every point of a is below every point of b."""
    if not (is_finite(a) and is_finite(b)):
        return Truth.UNKNOWN
    if a < b:
        return Truth.TRUE
    if a >= b:
        return Truth.FALSE
    return Truth.UNKNOWN


def le(a: arb, b: arb) -> Truth:
    """Decide a <= b."""
    if not (is_finite(a) and is_finite(b)):
        return Truth.UNKNOWN
    if a <= b:
        return Truth.TRUE
    if a > b:
        return Truth.FALSE
    return Truth.UNKNOWN


def gt(a: arb, b: arb) -> Truth:
    return lt(b, a)


def ge(a: arb, b: arb) -> Truth:
    return le(b, a)


def positive(a: arb) -> Truth:
    return lt(arb(0), a)


def bmax(*xs: arb) -> arb:
    """Enclosure of the maximum, with Arb's own max (never Python's)."""
    out = xs[0]
    for x in xs[1:]:
        out = out.max(x)
    return out


def bmin(*xs: arb) -> arb:
    out = xs[0]
    for x in xs[1:]:
        out = out.min(x)
    return out


def _exact_to_fraction(e: arb) -> Fraction:
    """An exact Arb value (a dyadic number) as a Fraction."""
    man, exp = e.man_exp()
    m = int(man)
    x = int(exp)
    if x >= 0:
        return Fraction(m * (1 << x))
    return Fraction(m, 1 << (-x))


def _mid_rad(a: arb) -> tuple[Fraction, Fraction]:
    """Exact midpoint and radius (``arb.lower()`` would round to the *current* precision)."""
    if not is_finite(a):
        raise ArithmeticError("endpoint of a non-finite ball")
    return _exact_to_fraction(a.mid()), _exact_to_fraction(a.rad())


def lower_q(a: arb) -> Fraction:
    """The exact lower endpoint mid - rad of a finite ball, whatever the current precision."""
    m, r = _mid_rad(a)
    return m - r


def upper_q(a: arb) -> Fraction:
    """The exact upper endpoint mid + rad of a finite ball, whatever the current precision."""
    m, r = _mid_rad(a)
    return m + r


def rel_width(a: arb) -> Fraction | None:
    """(upper - lower) / |mid|, exactly; None when the ball contains 0 or is not finite."""
    if not is_finite(a):
        return None
    lo, hi = lower_q(a), upper_q(a)
    if lo <= 0 <= hi:
        return None if hi != lo else Fraction(0)
    mid = (lo + hi) / 2
    return (hi - lo) / abs(mid)


def round_decimal(q: Fraction, digits: int, up: bool) -> tuple[bool, int, int]:
    """Directed rounding of a nonzero ``q`` to ``digits`` significant decimal digits.

    Returns (negative, n, e) with 10^(digits-1) <= n < 10^digits and the rounded value
    (-1)^negative n 10^(e - digits + 1), rounded toward +inf when ``up`` else toward -inf.
    """
    neg = q < 0
    a = abs(q)
    # exponent e with 10^e <= a < 10^(e+1)
    e = len(str(a.numerator)) - len(str(a.denominator))
    while Fraction(10) ** e > a:
        e -= 1
    while Fraction(10) ** (e + 1) <= a:
        e += 1
    scaled = a * Fraction(10) ** (digits - 1 - e)
    n = scaled.numerator // scaled.denominator
    if (up != neg) and n != scaled:  # away from zero for |q|
        n += 1
    if n == 10**digits:  # carry: 9.99.. rounded up
        n, e = 10 ** (digits - 1), e + 1
    return neg, n, e


def _decimal(q: Fraction, digits: int, up: bool) -> str:
    """``q`` rounded to ``digits`` significant decimal digits, down (toward -inf) or up."""
    if q == 0:
        return "0"
    neg, n, e = round_decimal(q, digits, up)
    s = str(n)
    mant = s.rstrip("0") or "0"
    exp10 = e - (digits - 1) + len(s) - len(mant)
    return ("-" if neg else "") + _render(mant, exp10)


def _render(mant: str, exp10: int) -> str:
    """int(mant) * 10**exp10 as a plain decimal when short, else as d.ddd e N (exact)."""
    sci = exp10 + len(mant) - 1
    if -6 <= sci <= 20:
        if exp10 >= 0:
            return mant + "0" * exp10
        point = len(mant) + exp10
        if point > 0:
            return mant[:point] + "." + mant[point:]
        return "0." + "0" * (-point) + mant
    body = mant[0] + ("." + mant[1:] if len(mant) > 1 else "")
    return f"{body}e{sci}"


def decimal_down(q: Fraction, digits: int = 40) -> str:
    """A decimal string whose value is <= q (rounded toward -inf)."""
    return _decimal(q, digits, up=False)


def decimal_up(q: Fraction, digits: int = 40) -> str:
    """A decimal string whose value is >= q (rounded toward +inf)."""
    return _decimal(q, digits, up=True)
