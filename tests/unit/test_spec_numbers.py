"""Exact numbers from text (certify.spec.numbers): never through float, limits before work."""

from __future__ import annotations

from fractions import Fraction

import pytest

from certify.spec.limits import MAX_EXPONENT, MAX_NUMBER_CHARS
from certify.spec.numbers import parse_exact


@pytest.mark.parametrize(("text", "value"), [
    ("0.1", Fraction(1, 10)),
    ("5e-1", Fraction(1, 2)),
    ("5E-1", Fraction(1, 2)),
    ("1.25e+2", Fraction(125)),
    ("-12", Fraction(-12)),
    ("+3", Fraction(3)),
    ("-0", Fraction(0)),
    ("007", Fraction(7)),
    ("1/3", Fraction(1, 3)),
    ("-2/4", Fraction(-1, 2)),
    ("1 / -3", Fraction(-1, 3)),
    (" 2/3 ", Fraction(2, 3)),
    ("0.30000000000000004", Fraction(30000000000000004, 10**17)),
    ("1e-400", Fraction(1, 10**400)),
    ("123456789012345678901234567890", Fraction(123456789012345678901234567890)),
])
def test_exact_values(text: str, value: Fraction) -> None:
    assert parse_exact(text) == value


@pytest.mark.parametrize(("text", "fragment"), [
    ("1/0", "non-zero denominator"),
    ("0/0", "non-zero denominator"),
    ("1e999999", "exponent of magnitude"),
    ("1e-999999999", "exponent of magnitude"),
    ("1e" + "9" * 10, "exponent of magnitude"),  # a 10-byte exponent: refused before any power
    ("nan", "a decimal number"),
    ("inf", "a decimal number"),
    ("Infinity", "a decimal number"),
    ("0x10", "a decimal number"),
    ("1_000", "a decimal number"),
    ("1.", "a decimal number"),
    (".5", "a decimal number"),
    ("1/2/3", "a decimal number"),
    ("1.5/2", "a decimal number"),
    ("", "a decimal number"),
    ("\u0661\u0662", "a decimal number"),  # Arabic-Indic digits: int() would accept them
    ("\uff11", "a decimal number"),  # full-width 1
    ("1\n", "a decimal number"),
    ("\t1", "a decimal number"),
    ("--1", "a decimal number"),
    ("auto", "a decimal number"),
])
def test_refused(text: str, fragment: str) -> None:
    r = parse_exact(text)
    assert isinstance(r, str) and fragment in r


def test_digit_limit_at_and_past() -> None:
    at = "1" + "0" * (MAX_NUMBER_CHARS - 1)
    assert parse_exact(at) == Fraction(10 ** (MAX_NUMBER_CHARS - 1))
    past = parse_exact(at + "0")
    assert isinstance(past, str) and f"at most {MAX_NUMBER_CHARS} characters" in past
    huge = parse_exact("1" * 10**6)  # a million digits: refused on its length alone
    assert isinstance(huge, str)


def test_rational_limit_at_and_past() -> None:
    half = (MAX_NUMBER_CHARS - 1) // 2
    at = "7" * half + "/" + "3" * (MAX_NUMBER_CHARS - 1 - half)
    assert len(at) == MAX_NUMBER_CHARS and isinstance(parse_exact(at), Fraction)
    assert isinstance(parse_exact(at + "3"), str)


def test_exponent_limit_at_and_past() -> None:
    assert parse_exact(f"1e{MAX_EXPONENT}") == Fraction(10**MAX_EXPONENT)
    assert parse_exact(f"1e-{MAX_EXPONENT}") == Fraction(1, 10**MAX_EXPONENT)
    for t in (f"1e{MAX_EXPONENT + 1}", f"1e-{MAX_EXPONENT + 1}"):
        r = parse_exact(t)
        assert isinstance(r, str) and f"at most {MAX_EXPONENT}" in r
