"""certify.numeric.balls: exact endpoints, and values too large or small to record exactly."""

from __future__ import annotations

from fractions import Fraction

import pytest
from flint import arb, ctx

from certify.numeric.balls import (
    MAX_RECORD_BITS,
    ball,
    decimal_down,
    decimal_up,
    lower_q,
    round_decimal,
    unrecorded_reason,
    upper_q,
)


def test_endpoints_are_exact_and_enclose() -> None:
    with ctx.workprec(64):
        b = ball(Fraction(1, 3))
        lo, hi = lower_q(b), upper_q(b)
    assert lo < Fraction(1, 3) < hi and hi - lo < Fraction(1, 2**60)
    assert unrecorded_reason(b) == ""


@pytest.mark.parametrize("make, word", [
    (lambda: arb(2) ** (MAX_RECORD_BITS + 1), "above"),
    (lambda: arb(10) ** 10**6, "above"),
    (lambda: arb(2e11).exp(), "above"),  # e^(2e11): 2^(2.9e11), would need 36 GB as a Fraction
    (lambda: (-arb(2e11)).exp(), "below"),
    (lambda: arb(2) ** -(MAX_RECORD_BITS + 2), "below"),
])
def test_huge_and_tiny_values_are_refused_not_built(make: object, word: str) -> None:
    with ctx.workprec(128):
        b = make()  # type: ignore[operator]
    why = unrecorded_reason(b)
    assert word in why and str(MAX_RECORD_BITS) in why
    with pytest.raises(ArithmeticError):
        lower_q(b)
    with pytest.raises(ArithmeticError):
        upper_q(b)


def test_the_largest_recorded_value_is_exact() -> None:
    with ctx.workprec(64):
        b = arb(2) ** (MAX_RECORD_BITS - 1)
    assert unrecorded_reason(b) == "" and lower_q(b) == upper_q(b) == 2 ** (MAX_RECORD_BITS - 1)


def test_a_tiny_midpoint_with_a_normal_radius_widens_soundly() -> None:
    with ctx.workprec(64):
        b = arb(2) ** -(MAX_RECORD_BITS + 10) + arb(0, 2.0**-20)  # mid 2^-65546, radius 2^-20
    assert unrecorded_reason(b) == ""
    lo, hi = lower_q(b), upper_q(b)
    assert lo < 0 < hi and lo <= -Fraction(1, 2**20) and hi >= Fraction(1, 2**20)


def test_not_finite_is_reported() -> None:
    assert unrecorded_reason(arb("nan")) == "not finite at this precision"


@pytest.mark.parametrize("q", [Fraction(10) ** 564 * 17 / 10, Fraction(1, 10**600) * 3,
                               Fraction(2) ** 65000 / 3, Fraction(-7, 10**19000)])
def test_decimals_of_numbers_with_thousands_of_digits(q: Fraction) -> None:
    """str() of an int over 4300 digits raises in Python 3.11+: the exponent comes from bit
    lengths instead, and the rounding stays directed."""
    lo, hi = Fraction(decimal_down(q, 20)), Fraction(decimal_up(q, 20))
    assert lo <= q <= hi and (hi - lo) <= abs(q) / 10**18
    neg, n, e = round_decimal(q, 20, up=True)
    assert neg is (q < 0) and 10**19 <= n < 10**20
