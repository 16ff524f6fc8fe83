"""The certificate's grammar: JSON Schema (proofs/certificate.schema.json) and number texts."""

from __future__ import annotations

import json
import re
from fractions import Fraction

import jsonschema
import pytest
from hypothesis import given
from hypothesis import strategies as st
from test_certificate_roundtrip import EXAMPLES, GENERATED, ROOT, certificate

from certify.certificate.writer import DIGITS, _endpoint, _reround, decimal_text
from certify.numeric.balls import round_decimal

SCHEMA = json.loads((ROOT / "proofs" / "certificate.schema.json").read_text())
DEC = re.compile(SCHEMA["$defs"]["decimal"]["pattern"])


def test_schema_is_valid() -> None:
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


@pytest.mark.parametrize("key", EXAMPLES + ["n2_certified", "n1_input", "n3_state", "n2_expr_u0",
                                            "n2_oscillatory"])
def test_certificates_match_the_schema(key: str) -> None:
    assert key in GENERATED or key in EXAMPLES
    jsonschema.validate(json.loads(certificate(key)), SCHEMA)


def test_schema_rejects_a_broken_certificate() -> None:
    cert = json.loads(certificate("n2_certified"))
    cert["constants"]["M1"]["lower"] = "4.5"  # not the normalized decimal form
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(cert, SCHEMA)


@pytest.mark.parametrize("q", [Fraction(2, 3), Fraction(-2, 3), Fraction(1, 100), Fraction(200),
                               Fraction(9999, 1000), Fraction(-1, 7 * 10**40), Fraction(0)])
def test_decimal_text_is_outward_and_in_grammar(q: Fraction) -> None:
    for digits in (1, 3, DIGITS):
        lo, hi = decimal_text(q, False, digits), decimal_text(q, True, digits)
        assert DEC.fullmatch(lo) and DEC.fullmatch(hi), (lo, hi)
        assert Fraction(lo) <= q <= Fraction(hi)
        mant = lo.lstrip("-").split("e")[0].replace(".", "")
        assert len(mant) <= digits


_NONZERO = st.fractions(max_denominator=10**40).filter(lambda q: q != 0) | st.builds(
    lambda n, k, s: Fraction(s * n, 10**k) if k >= 0 else Fraction(s * n * 10**-k),
    st.integers(1, 10**36), st.integers(-60, 60), st.sampled_from([1, -1]))


@given(q=_NONZERO, digits=st.integers(1, DIGITS), up=st.booleans())
def test_round_decimal_is_the_directed_rounding(q: Fraction, digits: int, up: bool) -> None:
    """The integer-only rounding: digits significant digits, directed, nearest on its side."""
    neg, n, e = round_decimal(q, digits, up)
    assert neg is (q < 0) and 10 ** (digits - 1) <= n < 10**digits
    value = (-1 if neg else 1) * n * Fraction(10) ** (e - digits + 1)
    ulp = Fraction(10) ** (e - digits + 1)
    if up:
        assert q <= value < q + ulp
    else:
        assert q - ulp < value <= q


@given(q=_NONZERO, digits=st.integers(1, DIGITS), up=st.booleans())
def test_rerounding_the_full_rounding_is_rounding_directly(q: Fraction, digits: int,
                                                           up: bool) -> None:
    """The writer rounds each endpoint once at DIGITS and re-rounds that for fewer digits."""
    full = round_decimal(q, DIGITS, up)
    assert _reround(full, digits, up) == round_decimal(q, digits, up)


@given(a=_NONZERO, b=_NONZERO, up=st.booleans())
def test_endpoint_is_the_most_digits_on_which_the_ball_agrees(a: Fraction, b: Fraction,
                                                              up: bool) -> None:
    lo, hi = min(a, b), max(a, b)
    agree = [d for d in range(1, DIGITS + 1)
             if decimal_text(lo, up, d) == decimal_text(hi, up, d)]
    want = decimal_text(hi if up else lo, up, max(agree, default=1) if lo != hi else DIGITS)
    assert _endpoint(lo, hi, up) == want
