"""A small rational interval library: outward rounding, sqrt, exp and log with proven errors.

An interval is a pair ``(lo, hi)`` of Fractions with lo <= hi that encloses the true value.
Every result is rounded outward to ``BITS`` significant bits, so rationals never explode.
Error bounds (all elementary):

* sqrt: ``isqrt`` of the scaled value gives s <= sqrt(q 4^k) < s + 1.
* exp(x), 0 <= x <= 1/2: Taylor terms in fixed point (each term floored, so the sum is low by at
  most N ulps) plus the tail bound x^N/N! * e^x <= 2 x^N / N!; exp(x) = exp(x / 2^j)^(2^j);
  exp(-x) = 1 / exp(x).
* log(y), y > 0: y = 2^k m with m in [1, 2); log m = 2 atanh(z), z = (m-1)/(m+1) in [0, 1/3),
  tail <= z^(2N+1) / ((2N+1)(1 - z^2)); log 2 = 2 atanh(1/3).
"""

from __future__ import annotations

import math
from fractions import Fraction

BITS = 330  # significant bits kept by outward rounding (~99 decimal digits)
#: exp refuses |x| above this (a ValueError, i.e. "cannot re-derive"): e^(2^20) ~ 2^1512775 is
#: still cheap, and certify records no value beyond 2^65536 anyway (docs/conventions.md).
MAX_EXP_ARG = Fraction(1 << 20)
_W = BITS + 40  # fixed-point bits inside the series

Iv = tuple[Fraction, Fraction]


def rdn(q: Fraction) -> Fraction:
    """The largest number with BITS significant bits that is <= q; short rationals stay exact."""
    n, d = q.numerator, q.denominator
    if n == 0 or (abs(n).bit_length() <= BITS and d.bit_length() <= BITS):
        return q
    s = BITS - (abs(n).bit_length() - d.bit_length())
    if s >= 0:
        return Fraction((n << s) // d, 1 << s)
    return Fraction((n // (d << -s)) << -s)


def rup(q: Fraction) -> Fraction:
    return -rdn(-q)


def iv(q: Fraction | int) -> Iv:
    return (Fraction(q), Fraction(q))


def _sqrt_dn(q: Fraction) -> Fraction:
    """A rational <= sqrt(q) with about BITS correct bits."""
    if q <= 0:
        return Fraction(0)
    k = max(0, BITS + 2 - (q.numerator.bit_length() - q.denominator.bit_length()) // 2)
    return Fraction(math.isqrt(q.numerator * (1 << (2 * k)) // q.denominator), 1 << k)


def _sqrt_exact(q: Fraction) -> Fraction | None:
    if q < 0:
        return None
    a, b = math.isqrt(q.numerator), math.isqrt(q.denominator)
    return Fraction(a, b) if a * a == q.numerator and b * b == q.denominator else None


def sqrt_up(q: Fraction) -> Fraction:
    """A rational >= sqrt(q), q >= 0."""
    e = _sqrt_exact(q)
    if e is not None:
        return e
    lo = _sqrt_dn(q)
    return rup(q / lo) if lo > 0 else rup(lo + Fraction(1, 1 << BITS))


def isqrt_iv(a: Iv) -> Iv:
    if a[0] < 0:
        raise ValueError("sqrt of an interval reaching below 0")
    e = _sqrt_exact(a[0])
    return (e if e is not None else _sqrt_dn(a[0]), sqrt_up(a[1]))


def _exp_small(x: Fraction) -> Iv:
    """Enclosure of e^x for 0 <= x <= 1/2 (fixed point, W fractional bits).

    With floors, each computed term is below the exact one (lower bound) and, for y <= 1/2, at
    most 2 ulps below it; the loop stops at a term < 2 ulps, whose tail is < 4 ulps.
    """
    one = 1 << _W
    X = x.numerator * one // x.denominator  # X <= x 2^W < X + 1
    sums = []
    for Y in (X, X + 1):
        term, s, i = one, one, 0
        while term > 0:
            i += 1
            term = term * Y // (i << _W)
            s += term
        sums.append((s, i))
    (lo, _), (hi, n) = sums
    return (rdn(Fraction(lo, one)), rup(Fraction(hi + 3 * n + 6, one)))


def exp_pt(x: Fraction) -> Iv:
    """Enclosure of e^x for a rational x."""
    if x == 0:
        return iv(1)
    if abs(x) > MAX_EXP_ARG:
        raise ValueError("exp of an argument beyond 2^20")
    if x < 0:
        lo, hi = exp_pt(-x)
        return (rdn(1 / hi), rup(1 / lo))
    j = 0
    while x > Fraction(1, 2) * (1 << j):
        j += 1
    r = _exp_small(x / (1 << j))
    for _ in range(j):  # squaring a positive interval
        r = (rdn(r[0] * r[0]), rup(r[1] * r[1]))
    return r


def exp_lower(x: Fraction) -> Fraction:
    """A rational <= e^x: e^(2^20) beyond 2^20 (> anything recorded: refutes phi < 1)."""
    if abs(x) <= MAX_EXP_ARG:
        return exp_pt(x)[0]
    return exp_pt(MAX_EXP_ARG)[0] if x > 0 else Fraction(0)


def _atanh2(z: Fraction) -> Iv:
    """Enclosure of 2 atanh(z) = 2 sum z^(2i+1)/(2i+1) for 0 <= z <= 1/3 (fixed point).

    Floors give lower bounds; each floored power and quotient is < 4 ulps low, and the tail
    after the first power that floors to 0 is < 4 ulps.
    """
    one = 1 << _W
    Z = z.numerator * one // z.denominator
    sums = []
    for Y in (Z, Z + 1):
        Y2 = Y * Y >> _W
        p, s, i = Y, 0, 0
        while p > 0:
            s += p // (2 * i + 1)
            p = p * Y2 >> _W
            i += 1
        sums.append((s, i))
    (lo, _), (hi, n) = sums
    return (rdn(Fraction(2 * lo, one)), rup(Fraction(2 * (hi + 4 * n + 4), one)))


_LN2: Iv = _atanh2(Fraction(1, 3))


def log_pt(y: Fraction) -> Iv:
    if y <= 0:
        raise ValueError("log of a non-positive number")
    k = y.numerator.bit_length() - y.denominator.bit_length()
    m = y / Fraction(2) ** k
    while m >= 2:
        m, k = m / 2, k + 1
    while m < 1:
        m, k = m * 2, k - 1
    r = _atanh2((m - 1) / (m + 1)) if m != 1 else iv(0)
    lo, hi = (k * _LN2[0], k * _LN2[1]) if k >= 0 else (k * _LN2[1], k * _LN2[0])
    return (rdn(r[0] + lo), rup(r[1] + hi))


class I:  # noqa: E742 - the interval type reads best as a single letter in the formulas
    """An interval [lo, hi] with outward-rounded operators, so formulas read as in the paper."""

    __slots__ = ("v",)

    def __init__(self, lo: Fraction | int, hi: Fraction | int | None = None) -> None:
        self.v: Iv = (Fraction(lo), Fraction(lo if hi is None else hi))

    def _points(self, o: I) -> bool:
        """Exact operands stay exact under + - * / (what certify records exactly, e.g. |X0| +
        |u0| = 1e399 + 10 or delta = sigma eps / (1 + eps), is re-derived exactly, not rounded)."""
        return self.v[0] == self.v[1] and o.v[0] == o.v[1]

    def __add__(self, o: I) -> I:
        if self._points(o):
            return I(self.v[0] + o.v[0])
        return I(rdn(self.v[0] + o.v[0]), rup(self.v[1] + o.v[1]))

    def __sub__(self, o: I) -> I:
        if self._points(o):
            return I(self.v[0] - o.v[0])
        return I(rdn(self.v[0] - o.v[1]), rup(self.v[1] - o.v[0]))

    def __mul__(self, o: I) -> I:
        p = [x * y for x in self.v for y in o.v]
        return I(p[0]) if self._points(o) else I(rdn(min(p)), rup(max(p)))

    def __truediv__(self, o: I) -> I:
        if o.v[0] <= 0 <= o.v[1]:
            raise ZeroDivisionError("interval division by an interval containing 0")
        if self._points(o):
            return I(self.v[0] / o.v[0])
        return self * I(rdn(1 / o.v[1]), rup(1 / o.v[0]))

    def __neg__(self) -> I:
        return I(-self.v[1], -self.v[0])


def exp(a: I) -> I:
    return I(exp_pt(a.v[0])[0], exp_pt(a.v[1])[1])


def log(a: I) -> I:
    if a.v[0] <= 0:
        raise ValueError("log of an interval reaching 0 or below")
    return I(log_pt(a.v[0])[0], log_pt(a.v[1])[1])


def sqrt(a: I) -> I:
    return I(*isqrt_iv(a.v))


def bmax(a: I, b: I) -> I:
    return I(max(a.v[0], b.v[0]), max(a.v[1], b.v[1]))


def bmin(a: I, b: I) -> I:
    return I(min(a.v[0], b.v[0]), min(a.v[1], b.v[1]))
