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
from typing import Final

from flint import arb, ctx, fmpq, fmpz

from certify.numeric.truth import Truth

__all__ = [
    "MAX_RECORD_BITS",
    "workprec",
    "ball",
    "lt",
    "le",
    "bmax",
    "bmin",
    "lower_q",
    "upper_q",
    "is_finite",
    "unrecorded_reason",
    "decimal_down",
    "decimal_up",
    "round_decimal",
]

#: Largest binary magnitude of a value recorded exactly (as a Fraction): a finite ball whose
#: midpoint or radius is at least 2^MAX_RECORD_BITS (about 10^19728), or whose nonzero midpoint
#: is below 2^-MAX_RECORD_BITS, is not turned into a Fraction (2^(2^38) would need 32 GiB).
#: Such a constant is reported as not recorded (docs/conventions.md, "Magnitudes").
MAX_RECORD_BITS: Final = 65536
#: A nonzero radius below 2^-_RAD_FLOOR_BITS is rounded up to it (outward, so still sound).
_RAD_FLOOR_BITS: Final = 4 * MAX_RECORD_BITS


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


def _magnitude_bits(e: arb) -> int | None:
    """For an exact nonzero ``e`` = m 2^x: the bit position of its leading bit (None for 0)."""
    man, exp = e.man_exp()
    m = int(man)
    return None if m == 0 else int(exp) + m.bit_length()


def unrecorded_reason(a: arb) -> str:
    """Why ``a`` cannot be recorded as exact Fraction endpoints ("" when it can)."""
    if not is_finite(a):
        return "not finite at this precision"
    mid_bits, rad_bits = _magnitude_bits(a.mid()), _magnitude_bits(a.rad())
    huge = max(b for b in (mid_bits, rad_bits, 0) if b is not None) > MAX_RECORD_BITS
    tiny = mid_bits is not None and mid_bits < -MAX_RECORD_BITS and (
        rad_bits is None or rad_bits < -MAX_RECORD_BITS)
    if not (huge or tiny):
        return ""
    size = a.mid().str(3, radius=False) if mid_bits is not None else a.rad().str(3, radius=False)
    bound = "above" if huge else "below"
    sign = "" if huge else "-"
    return (f"about {size}, {bound} 2^{sign}{MAX_RECORD_BITS} in magnitude: not recorded as an "
            f"exact rational")


def _exact_to_fraction(e: arb, *, radius: bool = False) -> Fraction:
    """An exact Arb value (a dyadic number) as a Fraction; ``radius`` rounds a tiny one up."""
    man, exp = e.man_exp()
    m = int(man)
    x = int(exp)
    if m == 0:
        return Fraction(0)
    top = x + m.bit_length()
    if top > MAX_RECORD_BITS or (not radius and top < -MAX_RECORD_BITS):
        raise ArithmeticError(f"a value of magnitude 2^{top} is not recorded exactly")
    if radius and top < -_RAD_FLOOR_BITS:
        return Fraction(1, 1 << _RAD_FLOOR_BITS)  # >= the radius: the enclosure only widens
    if x >= 0:
        return Fraction(m << x)
    return Fraction(m, 1 << (-x))


def _mid_rad(a: arb) -> tuple[Fraction, Fraction]:
    """Exact midpoint and radius (``arb.lower()`` would round to the *current* precision).

    Raises ArithmeticError for a ball that :func:`unrecorded_reason` refuses.
    """
    if not is_finite(a):
        raise ArithmeticError("endpoint of a non-finite ball")
    rad = _exact_to_fraction(a.rad(), radius=True)
    top = _magnitude_bits(a.mid())
    if top is not None and top < -MAX_RECORD_BITS:  # a tiny midpoint: widen to centre 0
        if unrecorded_reason(a):
            raise ArithmeticError(f"a value of magnitude 2^{top} is not recorded exactly")
        return Fraction(0), rad + Fraction(1, 1 << MAX_RECORD_BITS)
    return _exact_to_fraction(a.mid()), rad


def lower_q(a: arb) -> Fraction:
    """The exact lower endpoint mid - rad of a finite ball, whatever the current precision."""
    m, r = _mid_rad(a)
    return m - r


def upper_q(a: arb) -> Fraction:
    """The exact upper endpoint mid + rad of a finite ball, whatever the current precision."""
    m, r = _mid_rad(a)
    return m + r


def round_decimal(q: Fraction, digits: int, up: bool) -> tuple[bool, int, int]:
    """Directed rounding of a nonzero ``q`` to ``digits`` significant decimal digits.

    Returns (negative, n, e) with 10^(digits-1) <= n < 10^digits and the rounded value
    (-1)^negative n 10^(e - digits + 1), rounded toward +inf when ``up`` else toward -inf.
    Integer arithmetic only (the certificate writer rounds every endpoint several times).
    """
    neg = q < 0
    p, d = abs(q.numerator), q.denominator
    e = _decimal_exponent(p, d)
    s = digits - 1 - e
    n, rem = divmod(p * 10**s, d) if s >= 0 else divmod(p, d * 10**-s)
    if (up != neg) and rem:  # away from zero for |q|
        n += 1
    if n == 10**digits:  # carry: 9.99.. rounded up
        n, e = 10 ** (digits - 1), e + 1
    return neg, n, e


def _decimal_exponent(p: int, d: int) -> int:
    """The e with 10^e <= p/d < 10^(e+1) (p, d > 0), from bit lengths and exact integer
    comparisons (str() of a 5000-digit int raises)."""
    e = ((p.bit_length() - d.bit_length()) * 30103) // 100000

    def at_least(k: int) -> bool:  # p/d >= 10^k
        return bool(p >= d * 10**k) if k >= 0 else bool(p * 10**-k >= d)  # ints, exact

    while not at_least(e):
        e -= 1
    while at_least(e + 1):
        e += 1
    return e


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
