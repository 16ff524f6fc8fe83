"""The checker's rational interval library against 150-digit mpmath references."""

from __future__ import annotations

from fractions import Fraction

import mpmath
import pytest

from certify.checker import rational as R  # noqa: N812 - R is the interval library, as in the docs


@pytest.fixture(autouse=True)
def _digits() -> object:
    with mpmath.workdps(150):  # local: never change mpmath's global precision for other tests
        yield

def _mp(q: Fraction) -> mpmath.mpf:
    return mpmath.mpf(q.numerator) / q.denominator


def _encloses(iv: tuple[Fraction, Fraction], ref: mpmath.mpf) -> bool:
    return _mp(iv[0]) <= ref <= _mp(iv[1])


def _rel(iv: tuple[Fraction, Fraction], ref: mpmath.mpf) -> mpmath.mpf:
    return (_mp(iv[1]) - _mp(iv[0])) / abs(ref)


XS = [Fraction(1, 3), Fraction(-7, 2), Fraction(10), Fraction(1, 10**20), Fraction(-50),
      Fraction(123456789, 1000), Fraction(1, 2), Fraction(-1, 2**40)]


@pytest.mark.parametrize("x", XS)
def test_exp_encloses_and_is_narrow(x: Fraction) -> None:
    iv = R.exp_pt(x)
    ref = mpmath.exp(_mp(x))
    assert _encloses(iv, ref)
    assert _rel(iv, ref) < mpmath.mpf(10) ** -90  # 330 bits ~ 99 digits, minus squarings


@pytest.mark.parametrize("y", [Fraction(2), Fraction(1, 3), Fraction(10**30), Fraction(7, 10**25),
                               Fraction(3, 2), Fraction(1) + Fraction(1, 2**60)])
def test_log_encloses_and_is_narrow(y: Fraction) -> None:
    iv = R.log_pt(y)
    ref = mpmath.log(_mp(y))
    assert _encloses(iv, ref)
    assert _rel(iv, ref) < mpmath.mpf(10) ** -80


@pytest.mark.parametrize("q", [Fraction(2), Fraction(10**40 + 1), Fraction(5, 7),
                               Fraction(1, 10**31)])
def test_sqrt_encloses(q: Fraction) -> None:
    iv = R.isqrt_iv(R.iv(q))
    assert _encloses(iv, mpmath.sqrt(_mp(q)))
    assert _rel(iv, mpmath.sqrt(_mp(q))) < mpmath.mpf(10) ** -90


def test_exact_values_stay_exact() -> None:
    assert R.exp_pt(Fraction(0)) == (1, 1)
    assert R.log_pt(Fraction(1)) == (0, 0)
    assert R.isqrt_iv(R.iv(Fraction(9, 4))) == (Fraction(3, 2), Fraction(3, 2))
    third = R.I(1) / R.I(3)
    assert third.v == (Fraction(1, 3), Fraction(1, 3))  # short rationals are not rounded


def test_rounding_is_outward_and_bounded() -> None:
    q = Fraction(10**200 + 1, 3**300)
    lo, hi = R.rdn(q), R.rup(q)
    assert lo <= q <= hi and lo < hi
    assert max(hi.numerator.bit_length(), hi.denominator.bit_length()) < 2 * R.BITS + 700
    assert (hi - lo) / q < Fraction(1, 2 ** (R.BITS - 2))


def test_operations_enclose() -> None:
    a, b = R.I(Fraction(-1, 3), Fraction(2, 7)), R.I(Fraction(5, 11), Fraction(6, 11))
    for op, f in ((R.I.__mul__, lambda x, y: x * y), (R.I.__truediv__, lambda x, y: x / y),
                  (R.I.__sub__, lambda x, y: x - y)):
        r = op(a, b)
        for x in (a.v[0], a.v[1], Fraction(1, 10)):
            for y in (b.v[0], b.v[1]):
                assert r.v[0] <= f(x, y) <= r.v[1]
    with pytest.raises(ZeroDivisionError):
        R.I(1) / R.I(-1, 1)
    with pytest.raises(ValueError):
        R.log(R.I(0, 1))


def test_exact_points_stay_exact_however_long() -> None:
    """What certify records exactly (e.g. 1e399 + 10, or eps / (1 + eps) for eps = 1e-400) is
    re-derived exactly: + - * / of two points is never rounded to BITS."""
    big, tiny = R.I(Fraction(10) ** 399), R.I(Fraction(1, 10**400))
    assert (big + R.I(10)).v == (10**399 + 10,) * 2
    assert (big - R.I(10)).v == (10**399 - 10,) * 2
    assert (big * tiny).v == (Fraction(1, 10),) * 2
    q = tiny / (R.I(1) + tiny)
    assert q.v == (Fraction(1, 10**400 + 1),) * 2
    wide = R.I(Fraction(1, 3), Fraction(1, 2))  # a non-point operand is still rounded outward
    r = wide * big
    assert r.v[0] <= Fraction(10**399, 3) and r.v[1] >= Fraction(10**399, 2)
    assert r.v[1].denominator.bit_length() + r.v[1].numerator.bit_length() < 2 * 1330 + R.BITS


def test_exp_refuses_arguments_beyond_its_limit() -> None:
    """e^(2^20) is still computed (~2^1.5e6, kept to BITS significant bits); beyond, exp raises
    ValueError (the checker then "cannot re-derive"), instead of building 2^(10^11)-bit ints."""
    lo, hi = R.exp_pt(R.MAX_EXP_ARG)
    assert lo <= hi and hi.numerator.bit_length() > 1_500_000
    for x in (R.MAX_EXP_ARG + 1, -(R.MAX_EXP_ARG + 1), Fraction(10) ** 11):
        with pytest.raises(ValueError, match="beyond"):
            R.exp_pt(x)
