"""Report numbers: endpoints rounded outward from the exact rational, fixed digits."""

from __future__ import annotations

from fractions import Fraction

from hypothesis import given
from hypothesis import strategies as st

from certify.report.numbers import directed, interval, rational


def _value(text: str) -> Fraction:
    if "e" in text:
        m, e = text.split("e")
        return Fraction(m) * Fraction(10) ** int(e)
    return Fraction(text)


@given(st.fractions(min_value=-10**30, max_value=10**30), st.integers(1, 12))
def test_directed_rounding_brackets_the_exact_value(q: Fraction, digits: int) -> None:
    lo, hi = directed(q, False, digits), directed(q, True, digits)
    assert _value(lo.md) <= q <= _value(hi.md)


def test_interval_formats() -> None:
    i = interval(Fraction(48888383505, 1000) * 10**6, Fraction(48888383506, 1000) * 10**6)
    assert i.md == "[4.88883835e13, 4.888838351e13]"
    assert i.tex == r"[4.88883835\times 10^{13},\ 4.888838351\times 10^{13}]"
    assert interval(Fraction(3), Fraction(3)).md == "3"
    assert interval(Fraction(1, 3), Fraction(1, 3)).md == "[0.3333333333, 0.3333333334]"


def test_rationals() -> None:
    assert rational(Fraction(1, 50)).md == "0.02"
    assert rational(Fraction(1, 3)).md == "1/3"
    assert rational(Fraction(-1, 3)).tex == r"-\tfrac{1}{3}"
    assert rational(Fraction(3162, 10**13)).tex == r"3.162\times 10^{-10}"
